"""Times froth's Python API against `froth bench` on the same foams, in the same process
conditions (one core each, alternating, median of repeats), and prints a Markdown table.

    python python/bench/speed.py --froth target/release/froth [--peer-labels assets/peers/init_labels.npy]

Workloads, as `froth bench` defines them (src/bench.rs):
  study-63   the study's protocol on a hexagonal foam of 63-site bubbles, T = 2, λ = 2,
             3 cycles (2400 MCS), no snapshots: `Simulation.run()` against `froth bench --workload study-63`;
  peer-foam  the peers' start state, periodic, 2nd-neighbour energy, T = 1: 1000 MCS
             untimed, then 2000 MCS by `Simulation.run_mcs` against `froth bench --workload peer-foam`.
"""

import argparse
import json
import statistics
import subprocess
import time

import froth


SAMPLER = "auto"


def study_config():
    c = froth.Config()
    c["engine.sampler"] = SAMPLER
    c.update({
        "foam.init": "hexagonal",
        "protocol.temperature": 2.0,
        "model.lambda_bubble": 2.0,
        "foam.bubble_area": 63,
        "protocol.cycles": 3,
        # `froth bench` steps the experiment without writing snapshots; so does this.
        "output.snapshot_every": 0,
    })
    return c


def peer_config(labels):
    c = froth.Config()
    c["engine.sampler"] = SAMPLER
    c.update({
        "model.boundary_y": "periodic",
        "model.neighbor_order": 2,
        "model.copy_order": 2,
        "model.j_bubble_bubble": 1.0,
        "model.j_bubble_cavity": 1.0,
        "model.lambda_bubble": 1.0,
        "model.lambda_cavity": 0.0,
        "foam.init": {"from_npy": str(labels)},
        "foam.bubble_area": 63,
        "protocol.temperature": 1.0,
    })
    return c


def python_study():
    sim = froth.Simulation(study_config())
    t = time.perf_counter()
    sim.run()
    return sim.mcs * sim.lattice.size / (time.perf_counter() - t)


def python_peer(labels):
    sim = froth.Simulation(peer_config(labels))
    sim.run_mcs(1000, 1.0)
    t = time.perf_counter()
    sim.run_mcs(2000, 1.0)
    return 2000 * sim.lattice.size / (time.perf_counter() - t)


def cli(froth_bin, workload, labels):
    args = [froth_bin, "bench", "--workload", workload, "--mcs", "2000", "--json", "--sampler", SAMPLER]
    if labels:
        args += ["--peer-labels", str(labels)]
    out = subprocess.run(args, capture_output=True, text=True, check=True).stdout
    return json.loads(out.strip().splitlines()[-1])["attempts_per_second"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--froth", required=True, help="the froth binary")
    ap.add_argument("--peer-labels", help="the peers' start state (peer-foam workload)")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--sampler", default="auto", help="engine.sampler for both (auto, naive, skip)")
    a = ap.parse_args()
    global SAMPLER
    SAMPLER = a.sampler
    work = [("study-63", python_study)]
    if a.peer_labels:
        work.append(("peer-foam", lambda: python_peer(a.peer_labels)))
    print(f"sampler: {SAMPLER}; median of {a.repeat} runs each, alternating (range in brackets)\n")
    print("| workload | froth bench (attempts/s) | Python (attempts/s) | Python / bench |")
    print("|---|---|---|---|")
    for name, py in work:
        b, p = [], []
        for _ in range(a.repeat):
            b.append(cli(a.froth, name, a.peer_labels))
            p.append(py())
        mb, mp = statistics.median(b), statistics.median(p)
        print(f"| {name} | {mb:.3g} ({min(b):.3g}–{max(b):.3g}) | {mp:.3g} ({min(p):.3g}–{max(p):.3g}) | {mp / mb:.3f} |")


if __name__ == "__main__":
    main()
