#!/usr/bin/env python3
"""The README, run as a new user runs it.

Copies this checkout (tracked and untracked-not-ignored files) into a fresh temporary folder
with no ../shared beside it, installs the binary as the README says (`cargo install --path .`,
into a prefix of its own, put first on the PATH), then executes every command of README.md in
order: each line of every ```sh block, the commands of the Examples table, and the ```python
blocks (with --python). A command that is long runs reduced by extra arguments (--set,
--shard, --mcs) appended to the README's own text, so a command broken in the README breaks
here too. A command that is not run is listed in SKIP with the reason. After each command the
files it promises (a run directory's meta.json marked complete, plots, reports, sweep tables)
must exist. Exits 1 on any non-zero exit or missing file; the last line reads
"readme: N passed, N failed, N skipped".

Usage: tests/readme/run.py [--target-dir DIR] [--python PY] [--keep]
  --target-dir  cargo's target directory to build in (default: this checkout's target/), so
                the install reuses the dependencies already built
  --python      a Python with froth's package installed, to run the ```python blocks
                (without it they are skipped, and said so)
"""

import argparse
import glob
import json
import os
import re
import shlex
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import urllib.request

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# Commands not run, each with why. Matched (re.search) against the command without its comment.
SKIP = [
    (r"^cargo test --release$",
     "the test suite: .ci/run runs it itself just before this script"),
    (r"\$EDITOR", "interactive: opens an editor"),
    (r"paper --out docs --runs runs/paper --jobs", "the full study (~14 min on 2 cores); the "
     "`paper --quick` line runs the same code reduced"),
    (r"paper --figure 3", "draws from the full study's runs (runs/paper), which the line above "
     "makes; tests/paper.rs checks --figure on the quick runs"),
    (r"calibrate --out docs", "the full regime map (~30 min on 2 cores); the `calibrate --quick` "
     "line runs the same code reduced"),
    (r"^cargo bench", "criterion's benches time the kernel for minutes and test nothing; "
     "clippy --all-targets in .ci/run compiles them"),
    (r"--example scaling", "times ~10^8 attempts for each of 28 cells (minutes); clippy "
     "--all-targets in .ci/run compiles it"),
    (r"^sbatch ", "needs a Slurm cluster: tests/slurm/run.sh submits the same script to a "
     "one-node cluster in .ci/run"),
    (r"jupyter notebook", "interactive; python/tests executes the notebook with nbclient"),
    (r"^pip install \./python", "the package is built and installed by .ci/run, from this "
     "checkout, into the Python given by --python"),
    (r"^pip (install|wheel)", "the package is built and installed by .ci/run, from this "
     "checkout, into the Python given by --python"),
]

# Long commands run reduced: these arguments are appended to the README's command.
REDUCE = [
    (r"run examples/coarsening\.toml", "--set protocol.stop_bubbles=8000"),
    (r"sweep examples/coarsening_2048\.toml",
     "--shard 1/2 --set foam.width=256 --set foam.height=256 --set foam.bubbles=1024 "
     "--set protocol.stop_bubbles=300"),
    (r"sweep examples/open_question\.toml", "--set protocol.cycles=2"),
    (r"sweep examples/angle_sweep\.toml", "--shard 1/6 --set protocol.cycles=2"),
    (r"sweep examples/aggregate_sweep\.toml", "--shard 1/9 --set protocol.mcs=4000"),
    (r"sweep examples/regime/map\.toml", "--shard 1/208 --set protocol.cycles=2"),
    (r"sweep examples/wet_foams/rigidity\.toml",
     "--shard 1/8 --set foam.width=128 --set foam.height=128 --set foam.bubbles=64"),
    (r"run examples/wet_foams/coarsening\.toml",
     "--set foam.width=256 --set foam.height=256 --set foam.bubbles=1024 "
     "--set protocol.stop_bubbles=100"),
    (r"sweep examples/wet_foams/coarsening_sweep\.toml",
     "--shard 1/5 --set foam.width=256 --set foam.height=256 --set foam.bubbles=1024 "
     "--set protocol.stop_bubbles=100"),
    (r"sweep examples/obstacle_flow_(sweep|wet)\.toml",
     "--shard 1/4 --set protocol.mcs=2400 --set protocol.measurements=48 --set flow.from_mcs=1200 "
     "--set flow.blocks=3 --set output.snapshot_every=12"),
    (r"bench --repeat", "--workload study-63 --mcs 20"),
    (r"bench --workload large", "--mcs 10"),
    # The small workloads: `large` is run by the `--workload large` line below, and the 4096²
    # and 2048² starts of `large` and `coarsening` take most of a minute to build.
    (r"bench(\s|$)", "--mcs 20 --workload peer-foam --workload cell-sorting --workload study-63 "
     "--workload study-99"),
    (r"checkpoint-cost\.sh", "--set protocol.cycles=300"),
]

# Servers: started, asked for their page, then stopped.
SERVE = [r"(froth|--) view( |$)"]

TIMEOUT_S = 600


def log(msg):
    print(msg, flush=True)


def readme_commands(text):
    """(kind, command, line number) for every command the README gives, in order."""
    out = []
    lines = text.splitlines()
    fence = None
    block = []
    section = ""
    for no, line in enumerate(lines, 1):
        if fence is None:
            m = re.match(r"^```(\w*)\s*$", line)
            if m:
                fence, block, start = m.group(1), [], no
                continue
            if line.startswith("## "):
                section = line[3:].strip()
            # The Examples table: the last column's backticked command.
            if section == "Examples" and line.startswith("|") and "`" in line:
                cells = [c.strip() for c in line.strip().strip("|").split("|")]
                cmd = re.findall(r"`([^`]+)`", cells[-1])
                if cmd and not cells[0].startswith("example"):
                    out.append(("sh", cmd[0], no))
        else:
            if line.startswith("```"):
                if fence == "sh":
                    for k, l in enumerate(block):
                        if l.strip() and not l.strip().startswith("#"):
                            out.append(("sh", l, start + 1 + k))
                elif fence == "python":
                    out.append(("python", "\n".join(block), start + 1))
                fence = None
            else:
                block.append(line)
    return out


def strip_comment(cmd):
    """The command without its trailing `# comment` (bash's rule: a # that starts a word,
    outside quotes)."""
    quote = None
    for i, ch in enumerate(cmd):
        if quote:
            if ch == quote:
                quote = None
        elif ch in "'\"":
            quote = ch
        elif ch == "#" and (i == 0 or cmd[i - 1].isspace()):
            return cmd[:i].strip()
    return cmd.strip()


def promised_files(cmd):
    """Files the command promises, from its subcommand and --out (relative to the checkout)."""
    files = []
    for part in re.split(r"&&", cmd):
        words = shlex.split(part)
        if not words:
            continue
        if words[:3] == ["cargo", "run", "--release"] and "--" in words:
            words = ["froth"] + words[words.index("--") + 1:]
        if words[0] != "froth" or len(words) < 2:
            continue
        sub, args = words[1], words[2:]
        out = args[args.index("--out") + 1] if "--out" in args else None
        if sub == "run" and "--resume" not in args:
            files.append(("run", out))
        elif sub == "plot":
            target = [a for a in args if not a.startswith("-")][0]
            files.append(("plot", (target, out or os.path.join(target, "plots"))))
        elif sub == "paper" and out:
            files.append(("file", os.path.join(out, "reproduction.md")))
        elif sub == "calibrate" and out:
            files.append(("file", os.path.join(out, "regime.md")))
        elif sub == "sweep":
            files.append(("file", os.path.join(out, "sweep.csv") if out else None))
        elif sub == "effective-temperature" and out:
            files.append(("file", out))
        elif sub == "config" and ">" in part:
            files.append(("file", part.split(">")[1].split()[0]))
    return files


def run_dirs(work):
    base = os.path.join(work, "runs")
    if not os.path.isdir(base):
        return set()
    return {d for d in os.listdir(base) if os.path.isdir(os.path.join(base, d))}


def check_promises(work, cmd, before_runs):
    problems = []
    for kind, path in promised_files(cmd):
        if kind == "run":
            if path is None:
                new = run_dirs(work) - before_runs
                if len(new) != 1:
                    problems.append(f"expected one new run directory under runs/, found {sorted(new)}")
                    continue
                path = os.path.join("runs", new.pop())
            meta = os.path.join(work, path, "meta.json")
            try:
                with open(meta) as f:
                    if not json.load(f).get("complete"):
                        problems.append(f"{path}/meta.json is not marked complete")
            except (OSError, ValueError) as e:
                problems.append(f"{path}/meta.json: {e}")
            for f in ("summary.json", "timeseries.csv", "config.toml"):
                if not os.path.isfile(os.path.join(work, path, f)):
                    problems.append(f"missing {path}/{f}")
        elif kind == "plot":
            # What froth plot draws depends on the directory: a sweep's (under sweeps/) its
            # groups figure, a 3D run's its coarsening figure and slices, any other run's the
            # timeseries.
            target, plots = path
            try:
                with open(os.path.join(work, target, "summary.json")) as f:
                    solid = json.load(f).get("dimensions") == 3
            except (OSError, ValueError):
                solid = False
            if target.startswith("sweeps/"):
                wanted = ["groups.png"]
            elif solid:
                slices = sorted(glob.glob(os.path.join(work, plots, "slices_*.png")))
                wanted = ["coarsening3d.png"] + [os.path.relpath(slices[0], os.path.join(work, plots)) if slices else "slices_<mcs>.png"]
            else:
                wanted = ["timeseries.png"]
            for name in wanted:
                full = os.path.join(work, plots, name)
                if not os.path.isfile(full) or os.path.getsize(full) == 0:
                    problems.append(f"missing or empty {os.path.join(plots, name)}")
        elif kind == "file":
            if path is None:
                continue
            full = os.path.join(work, path)
            if not os.path.exists(full) or (os.path.isfile(full) and os.path.getsize(full) == 0):
                problems.append(f"missing or empty {path}")
    return problems


def serve(cmd, env, work):
    """Start a `froth view`, fetch its page and its run list, stop it with SIGINT."""
    proc = subprocess.Popen(["bash", "-c", "exec " + cmd + " --port 0"], cwd=work, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            start_new_session=True)
    url, seen = None, []
    deadline = time.time() + 60
    while time.time() < deadline:
        line = proc.stdout.readline()
        if not line:
            break
        seen.append(line)
        m = re.search(r"http://127\.0\.0\.1:\d+/?", line)
        if m:
            url = m.group(0).rstrip("/")
            break
    problems = []
    if url is None:
        problems.append("no address printed: " + "".join(seen)[-500:])
    else:
        for path in ("/", "/api/runs"):
            try:
                with urllib.request.urlopen(url + path, timeout=30) as r:
                    if r.status != 200 or not r.read():
                        problems.append(f"GET {path}: status {r.status}")
            except Exception as e:  # noqa: BLE001 - any failure is the test's failure
                problems.append(f"GET {path}: {e}")
    os.killpg(proc.pid, signal.SIGINT)
    try:
        proc.wait(timeout=30)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        problems.append("did not stop within 30 s of SIGINT")
    return problems


def copy_checkout(dest):
    files = subprocess.run(["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
                           cwd=ROOT, check=True, capture_output=True).stdout.split(b"\0")
    for f in files:
        if not f:
            continue
        src = os.path.join(ROOT, f.decode())
        if not os.path.isfile(src):
            continue  # deleted in the work tree, or a submodule
        dst = os.path.join(dest, f.decode())
        os.makedirs(os.path.dirname(dst), exist_ok=True)
        shutil.copy2(src, dst)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--target-dir", default=os.path.join(ROOT, "target"))
    ap.add_argument("--python", default=None)
    ap.add_argument("--keep", action="store_true", help="keep the temporary folder")
    a = ap.parse_args()
    if a.python and os.sep in a.python:
        a.python = os.path.abspath(a.python)  # the commands run in the copy, not here

    tmp = tempfile.mkdtemp(prefix="froth-readme-")
    work = os.path.join(tmp, "froth")  # no ../shared beside it
    prefix = os.path.join(tmp, "prefix")
    copy_checkout(work)
    env = dict(os.environ)
    env["CARGO_TARGET_DIR"] = os.path.abspath(a.target_dir)
    env["PATH"] = os.path.join(prefix, "bin") + os.pathsep + env["PATH"]
    env["CARGO_TERM_PROGRESS_WHEN"] = "never"
    log(f"readme: checkout copied to {work} (no ../shared beside it)")

    with open(os.path.join(work, "README.md")) as f:
        commands = readme_commands(f.read())
    install = [c for k, c, _ in commands if k == "sh" and "cargo install" in c]
    if not install:
        log("readme: FAIL the README gives no `cargo install` line")
        return 1

    passed, failed, skipped = 0, [], []
    for kind, raw, line in commands:
        label = f"README.md:{line}"
        if kind == "python":
            if a.python is None:
                skipped.append((label, "python block: no --python given"))
                continue
            code = raw.replace("runs/…/", "runs/my-first/")
            start = time.time()
            r = subprocess.run([a.python, "-c", code], cwd=work, env=env,
                               capture_output=True, text=True, timeout=TIMEOUT_S)
            ok = r.returncode == 0
            log(f"{'ok  ' if ok else 'FAIL'} {label} python block ({time.time() - start:.1f} s)")
            if ok:
                passed += 1
            else:
                failed.append((label, "python block", (r.stdout + r.stderr)[-2000:]))
            continue
        cmd = strip_comment(raw)
        reason = next((why for pat, why in SKIP if re.search(pat, cmd)), None)
        if reason:
            skipped.append((label, f"`{cmd}`: {reason}"))
            continue
        # Outputs the README sends to /tmp go to this run's own folder instead.
        cmd = re.sub(r"(?<=\s)/tmp/", tmp + "/", cmd)
        if "cargo install" in cmd:
            cmd = cmd + f" --root {shlex.quote(prefix)}"  # a prefix of its own, first on the PATH
        extra = next((ext for pat, ext in REDUCE if re.search(pat, cmd)), None)
        run_cmd = cmd
        if extra:
            # Appended to the command the flags belong to (before any `&&`).
            head, sep, tail = cmd.partition(" && ")
            run_cmd = f"{head} {extra}".rstrip() + (sep + tail if sep else "")
        before = run_dirs(work)
        start = time.time()
        if any(re.search(p, cmd) for p in SERVE):
            problems = serve(run_cmd, env, work)
            output = ""
        else:
            try:
                r = subprocess.run(["bash", "-o", "pipefail", "-c", run_cmd], cwd=work, env=env,
                                   capture_output=True, text=True, timeout=TIMEOUT_S)
                problems = [] if r.returncode == 0 else [f"exit code {r.returncode}"]
                output = (r.stdout + r.stderr)[-2000:]
            except subprocess.TimeoutExpired:
                problems, output = [f"still running after {TIMEOUT_S} s"], ""
            if not problems:
                problems = check_promises(work, cmd, before)
        shown = run_cmd if run_cmd == cmd else f"{cmd}  [reduced: {extra}]"
        log(f"{'ok  ' if not problems else 'FAIL'} {label} {shown} ({time.time() - start:.1f} s)")
        if problems:
            failed.append((label, shown, "; ".join(problems) + "\n" + output))
        else:
            passed += 1

    for label, why in skipped:
        log(f"skip {label} {why}")
    for label, cmd, detail in failed:
        log(f"\nFAILED {label}: {cmd}\n{detail}")
    if a.keep:
        log(f"readme: kept {tmp}")
    else:
        shutil.rmtree(tmp, ignore_errors=True)
    log(f"readme: {passed} passed, {len(failed)} failed, {len(skipped)} skipped")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
