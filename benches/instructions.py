#!/usr/bin/env python3
"""The instruction-count check: fixed short workloads of `froth bench` under callgrind,
compared with the counts committed in benches/instructions.json. A count more than 3 % above
its baseline fails the check (exit 1); one more than 3 % below is reported, for the baseline to
be updated in the commit that made it faster (`--update`).

    python3 benches/instructions.py [FROTH] [--update]

Counts are deterministic for one binary (runs differ by a few thousand instructions in 1e9),
but depend on the instruction-set level the loops run at, which froth picks at run time: the
check pins the baseline level (FROTH_BASELINE_CPU=1), so it answers alike on every host. They
also depend on the compiler: a baseline made by another rustc than the one that built FROTH is
not compared (the check says so and passes; run --update after a toolchain change). Needs
valgrind (Debian's `valgrind`). Timings are never asserted anywhere: instructions are.
"""

import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BASELINE = os.path.join(ROOT, "benches", "instructions.json")
TOLERANCE = 0.03

# name: arguments of `froth bench` (each has its own warm-up before the timed MCS).
WORKLOADS = {
    "peer-foam": ["--workload", "peer-foam", "--mcs", "200"],
    "peer-foam-naive": ["--workload", "peer-foam", "--mcs", "200", "--sampler", "naive"],
    "study-63": ["--workload", "study-63", "--mcs", "400"],
    "study-99": ["--workload", "study-99", "--mcs", "200"],
}


def fail(message, code=2):
    print(f"instructions: {message}", file=sys.stderr)
    sys.exit(code)


def rustc_version():
    try:
        return subprocess.run(["rustc", "--version"], capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def count(froth, args, work):
    out = os.path.join(work, "callgrind.out")
    env = dict(os.environ, FROTH_BASELINE_CPU="1")
    p = subprocess.run(
        ["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", froth, "bench", *args],
        capture_output=True, text=True, env=env,
    )
    if p.returncode != 0:
        fail(f"froth bench {' '.join(args)} under callgrind failed ({p.returncode}):\n{p.stderr[-2000:]}", 1)
    with open(out, encoding="utf-8") as f:
        for line in f:
            m = re.match(r"^totals:\s+(\d+)", line)
            if m:
                return int(m.group(1))
    fail(f"no totals line in callgrind's output for {' '.join(args)}", 1)


def main(argv):
    update = "--update" in argv
    rest = [a for a in argv if a != "--update"]
    if len(rest) > 1 or any(a.startswith("-") for a in rest):
        fail("usage: python3 benches/instructions.py [FROTH] [--update]")
    froth = rest[0] if rest else os.path.join(ROOT, "target", "release", "froth")
    if not (os.path.isfile(froth) and os.access(froth, os.X_OK)):
        fail(f"no froth binary at {froth} (cargo build --release first, or pass its path)")
    if shutil.which("valgrind") is None:
        fail("valgrind is not installed (Debian: apt-get install valgrind)")
    rustc = rustc_version()
    with tempfile.TemporaryDirectory() as work:
        counts = {name: count(froth, args, work) for name, args in WORKLOADS.items()}
    if update:
        with open(BASELINE, "w", encoding="utf-8") as f:
            json.dump({"rustc": rustc, "level": "baseline (FROTH_BASELINE_CPU=1)",
                       "tolerance": TOLERANCE, "workloads": {n: {"args": WORKLOADS[n], "instructions": c}
                                                             for n, c in counts.items()}}, f, indent=2)
            f.write("\n")
        for n, c in counts.items():
            print(f"{n:18} {c:>15,}")
        print(f"instructions: wrote {os.path.relpath(BASELINE, ROOT)} ({rustc})")
        return 0
    try:
        with open(BASELINE, encoding="utf-8") as f:
            base = json.load(f)
    except (OSError, ValueError) as e:
        fail(f"cannot read {BASELINE}: {e} (make it with --update)")
    if base.get("rustc") != rustc:
        print(f"instructions: SKIPPED — the baseline was counted with {base.get('rustc')}, this is {rustc}; "
              "run benches/instructions.py --update with this toolchain")
        return 0
    worse = []
    print(f"{'workload':18} {'baseline':>15} {'now':>15} {'now/base':>9}")
    for name, c in counts.items():
        entry = base["workloads"].get(name)
        if entry is None or entry.get("args") != WORKLOADS[name]:
            fail(f"the baseline has no count for {name} {' '.join(WORKLOADS[name])} (run --update)")
        b = entry["instructions"]
        ratio = c / b
        note = ""
        if ratio > 1 + TOLERANCE:
            note = f"  MORE than {100 * TOLERANCE:.0f} % above the baseline"
            worse.append(name)
        elif ratio < 1 - TOLERANCE:
            note = "  below the baseline: update it (--update) in this commit"
        print(f"{name:18} {b:>15,} {c:>15,} {ratio:>9.4f}{note}")
    if worse:
        print(f"instructions: FAILED — {', '.join(worse)} rose by more than {100 * TOLERANCE:.0f} %")
        return 1
    print(f"instructions: passed ({len(counts)} workloads within +{100 * TOLERANCE:.0f} % of the baseline)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
