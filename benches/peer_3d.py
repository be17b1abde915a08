#!/usr/bin/env python3
"""froth's 3D speed beside glazier 0.3.0 in 3D on the same foam (issue 25, item 6).

    PY=$(bash ../shared/peers/setup.sh)       # a venv with glazier 0.3.0 (PyPI), numpy, scipy
    $PY benches/peer_3d.py [--pairs 5] [--mcs 100] [--check-stencil] [--froth target/release/froth]

The model, the same description for both codes: a dry foam on 64³ = 262 144 sites, every axis
periodic, started from the `foam-3d` bench workload's start (src/bench.rs: 2048 Voronoi cells
of 128 sites, healed 2 + 2 MCS; froth writes it as `lattice_0.npy`, a (D, H, W) uint32 array,
which glazier reads as `initial.labels` with `depth` = 64), no medium (every site in a cell,
labels 1..2048, one type), J = 1 for every unlike pair, T = 0.5, the 26 neighbours of the
3×3×3 cube for the energy *and* the copy source (froth `neighbor_order = copy_order = 3`,
glazier `neighbour_order = 3`, its largest in 3D: it refuses 4 and above), no connectivity
rule, froth's naive sampler (one uniform site and one uniform stencil neighbour per attempt,
as glazier). One MCS is one copy attempt per site in both. Two volume constraints:

  λ = 0  the workload's (no volume constraint; glazier is given target 128, lambda_volume 0).
         The chains differ here: glazier 0.3.0 never empties a cell (its cells shrink to one
         site and stay: after 400 MCS 1874 of the 2048 are single sites), froth lets a cell
         vanish (about 850 cells are left after the 100 timed MCS), so the work diverges.
  λ = 1  target 128 for every cell: no cell comes near vanishing in either code, so this is
         the same Markov chain in both (the script prints both codes' unlike pairs per site and cells
         after each timed run).

The workload itself copies from the 6 face neighbours (copy order 1), which glazier cannot
express (its copy source is drawn from the energy's stencil), so the froth side is `froth run`
of the config `froth_config` writes (26 copy neighbours), its speed read from the run's
`meta.json` (attempts over the wall time of the run's MCS loop, its one end-of-run
measurement and snapshot included). `froth bench --workload foam-3d` (copy order 1) and the 2D
`froth bench --workload peer-foam` (168² periodic, 8 neighbours, λ = 1, T = 1; with froth's
auto sampler, skip, and with naive) run in each pair too, for froth's 3D-vs-2D figure per site.

glazier is timed as ../shared/peers/glazier_bench.py times it: its Python binding builds a
simulation from the description on every `run`, so the start is equilibrated once for 20 MCS
(the workload's warm-up) per λ and written to .npy, and every timed run of either code
restarts from those labels (glazier's setup + 1 MCS is printed: a tenth of a second).
Each pair runs glazier λ 0, froth λ 0, glazier λ 1, froth λ 1, froth foam-3d, froth peer-foam
(auto, naive) in turn; the script prints each pair with the 1-minute load average before and
after it, and the medians of attempts/s.

`--check-stencil` first runs both codes at orders 1, 2, 3 (copy = energy, λ = 0) from the same
labels and prints the unlike 26-neighbour pairs per site (H/site at λ = 0): glazier's order n matches froth's order n (6, 18, 26
neighbours) and no other.

Without glazier installed for this Python the script says so and exits 0: nothing else
(no test) depends on it.
"""

import argparse
import json
import os
import platform
import resource
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SIDE = 64
SITES = SIDE ** 3
CELLS = 2048
TARGET = 128
T = 0.5
ORDER = 3  # 26 neighbours in both codes
WARMUP = 20
LAMBDAS = (0.0, 1.0)


def say(message):
    print(message, flush=True)


try:
    import numpy as np
    import glazier._native as glazier
except ImportError as e:
    say(f"peer_3d: SKIPPED: glazier is not installed for this Python ({e}); "
        "install it with `bash ../shared/peers/setup.sh` and run this script with the Python it prints")
    sys.exit(0)


def blueprint(seed, steps, labels, lam, order=ORDER):
    """glazier's description of the model."""
    return json.dumps({
        "name": "foam-3d", "width": SIDE, "height": SIDE, "depth": SIDE,
        "types": [{"name": "Bubble", "target_volume": float(TARGET), "lambda_volume": lam}],
        "contact": [0.0, 1.0, 1.0, 1.0],
        "temperature": T, "neighbour_order": order, "seed": seed, "steps": steps, "dump_every": 0,
        "initial": {"side": 8, "nx": 1, "ny": 1, "labels": labels},
        "units": {"micron_per_site": 1.0, "minute_per_step": 1.0},
    })


def froth_config(init, mcs, lam, seed, order=ORDER, copy_order=ORDER, relax_mcs=0):
    """froth's config of the model; `init` a TOML value for foam.init. With init = "voronoi",
    copy order 1 and relax_mcs 2 it is the foam-3d workload's config (its start)."""
    bubbles = f"bubbles = {CELLS}\n" if init == '"voronoi"' else ""
    return f"""seed = {seed}
[model]
boundary_y = "periodic"
neighbor_order = {order}
copy_order = {copy_order}
lambda_bubble = {lam}
connectivity = false
[foam]
init = {init}
width = {SIDE}
height = {SIDE}
depth = {SIDE}
{bubbles}bubble_area = {TARGET}
relax_mcs = {relax_mcs}
[cavity]
area_ratio = 0.0
[protocol]
kind = "coarsening"
temperature = {T}
mcs = {mcs}
measurements = 1
first_mcs = {mcs}
[output]
snapshot_every = 0
checkpoint_every = 0
[engine]
sampler = "naive"
"""


def froth_run(froth, work, name, toml):
    path = os.path.join(work, name + ".toml")
    with open(path, "w") as f:
        f.write(toml)
    out = os.path.join(work, name)
    r = subprocess.run([froth, "run", path, "--out", out], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"peer_3d: froth run {path} failed: {r.stderr.strip()}")
    with open(os.path.join(out, "meta.json")) as f:
        return out, json.load(f)


def froth_bench(froth, workload, mcs, sampler="auto"):
    p = subprocess.run([froth, "bench", "--workload", workload, "--mcs", str(mcs), "--json",
                        "--sampler", sampler], capture_output=True, text=True, check=True)
    return json.loads(p.stdout.strip().splitlines()[-1])["attempts_per_second"]


def unlike_pairs(lab):
    """Unordered unlike 26-neighbour pairs per site, periodic (the model's H with J = 1, λ = 0)."""
    n = 0
    for d in [(dz, dy, dx) for dz in (-1, 0, 1) for dy in (-1, 0, 1) for dx in (-1, 0, 1)
              if (dz, dy, dx) > (0, 0, 0)]:
        n += int(np.count_nonzero(lab != np.roll(lab, d, axis=(0, 1, 2))))
    return n / lab.size


def state(lab):
    return f"{len(np.unique(lab))} cells, unlike pairs/site {unlike_pairs(lab):.3f}"


def glazier_labels(flat):
    # glazier returns the labels flat, x fastest and z slowest: a (D, H, W) array.
    return np.array(flat, dtype=np.uint32).reshape(SIDE, SIDE, SIDE)


def froth_labels(run_dir, mcs):
    return np.load(os.path.join(run_dir, "snapshots", f"lattice_{mcs}.npy"))


def check_stencil(froth, work, eq_path, mcs):
    """Both codes from the same labels at each order (copy = energy stencil, λ = 0)."""
    init = '{ from_npy = "%s" }' % eq_path
    for order in (1, 2, 3):
        g = glazier_labels(glazier.run(blueprint(11, mcs, eq_path, 0.0, order), mcs)[0])
        d, _ = froth_run(froth, work, f"check{order}", froth_config(init, mcs, 0.0, 11, order, order))
        say(f"# order {order}, {mcs} MCS, λ 0: glazier {state(g)}; froth (order {order}, copy order "
            f"{order}) {state(froth_labels(d, mcs))}")


def cpu():
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def load1():
    return os.getloadavg()[0]


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--pairs", type=int, default=5)
    p.add_argument("--mcs", type=int, default=100, help="timed 3D MCS per run (peer-foam runs 20×)")
    p.add_argument("--check-stencil", action="store_true",
                   help="first run both codes at orders 1-3 (copy = energy) for --mcs and compare")
    p.add_argument("--froth", help="the froth binary (default: cargo builds target/release/froth)")
    args = p.parse_args()
    if args.pairs < 1 or args.mcs < 1:
        p.error("--pairs and --mcs must be at least 1")
    froth = args.froth or os.path.join(ROOT, "target", "release", "froth")
    if not args.froth:
        subprocess.run(["cargo", "build", "--release", "--quiet", "--bin", "froth"], cwd=ROOT, check=True)
    with tempfile.TemporaryDirectory() as work:
        # The workload's start: its config run for 1 MCS; lattice_0.npy is the healed start.
        start_dir, _ = froth_run(froth, work, "start",
                                 froth_config('"voronoi"', 1, 0.0, 1, copy_order=1, relax_mcs=2))
        start = os.path.join(start_dir, "snapshots", "lattice_0.npy")
        lab = np.load(start)
        assert lab.shape == (SIDE, SIDE, SIDE) and lab.min() == 1 and len(np.unique(lab)) == CELLS
        say(f"# start: {state(lab)}")
        eq = {}
        for lam in LAMBDAS:
            eq[lam] = os.path.join(work, f"equil-{lam:g}.npy")
            e = glazier_labels(glazier.run(blueprint(7, WARMUP, start, lam), WARMUP)[0])
            np.save(eq[lam], e)
            say(f"# λ {lam:g}: after {WARMUP} MCS of glazier {state(e)}")
        t = time.perf_counter()
        glazier.run(blueprint(7, 1, eq[0.0], 0.0), 1)
        say(f"# glazier setup + 1 MCS: {time.perf_counter() - t:.4f} s")
        if args.check_stencil:
            check_stencil(froth, work, eq[0.0], args.mcs)
        rows = []
        for i in range(args.pairs):
            row, notes = {"load": load1()}, []
            for lam in LAMBDAS:
                c, t = cpu(), time.perf_counter()
                g = glazier_labels(glazier.run(blueprint(100 + i, args.mcs, eq[lam], lam), args.mcs)[0])
                wall, busy = time.perf_counter() - t, cpu() - c
                row[f"glazier λ{lam:g}"] = args.mcs * SITES / wall
                init = '{ from_npy = "%s" }' % eq[lam]
                d, meta = froth_run(froth, work, f"froth{i}-{lam:g}", froth_config(init, args.mcs, lam, 100 + i))
                row[f"froth λ{lam:g}"] = meta["attempts_per_second"]
                notes.append(f"λ {lam:g}: glazier cpu/wall {busy / wall:.2f}, "
                             f"{state(g)}; froth {state(froth_labels(d, args.mcs))}")
            row["froth foam-3d"] = froth_bench(froth, "foam-3d", 20 * args.mcs)
            row["froth peer-foam"] = froth_bench(froth, "peer-foam", 20 * args.mcs)
            row["froth peer-foam naive"] = froth_bench(froth, "peer-foam", 20 * args.mcs, "naive")
            row["load_end"] = load1()
            rows.append(row)
            say(f"pair {i + 1} (load {row['load']:.2f} → {row['load_end']:.2f}): attempts/s "
                + ", ".join(f"{k} {v:.3g}" for k, v in row.items() if not k.startswith("load"))
                + f"; after {args.mcs} MCS: " + "; ".join(notes))
    keys = [k for k in rows[0] if not k.startswith("load")]
    med = {k: statistics.median(r[k] for r in rows) for k in keys}
    say(f"RESULT {args.pairs} pairs of {args.mcs} MCS (3D) on {platform.node()}: median attempts/s "
        + ", ".join(f"{k} {med[k]:.3g}" for k in keys))
    for lam in LAMBDAS:
        f, g = f"froth λ{lam:g}", f"glazier λ{lam:g}"
        ratio = statistics.median(r[f] / r[g] for r in rows)
        say(f"RESULT λ {lam:g}: froth / glazier ratio of medians {med[f] / med[g]:.2f}, median of the "
            f"pairs' ratios {ratio:.2f}; froth 3D / froth 2D peer-foam naive {med[f] / med['froth peer-foam naive']:.3f}")


if __name__ == "__main__":
    main()
