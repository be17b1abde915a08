#!/usr/bin/env bash
# Side-by-side speed figures for docs/performance.md: glazier (the fastest peer) and froth on
# the same machine, one after the other. Run on a quiet machine:  bash benches/compare.sh
# Needs ../shared/peers (glazier's setup.sh and glazier_bench.py) beside the checkout; froth's
# own side needs nothing there (the peer foam's start state is built into froth).
# Shared machines drift by ±15 % from run to run, so froth's one-thread figures are repeated
# (REPS, default 7) and reported as best and median.
set -euo pipefail
cd "$(dirname "$0")/.."
PEERS=../shared/peers
REPS=${REPS:-7}
[ -f "$PEERS/setup.sh" ] && [ -f "$PEERS/glazier_bench.py" ] || {
  echo "no peer benchmark at $PEERS (glazier's setup.sh and glazier_bench.py); froth alone: froth bench --repeat 7" >&2
  exit 2
}
cargo build --release --quiet --bin froth --example scaling
echo "## glazier 0.3.0 (peer-foam, 4000 timed MCS, median of 3)"
PY=$(bash "$PEERS/setup.sh")
(cd "$PEERS" && PEERS_TMP=/tmp "$PY" glazier_bench.py 4000 3 | tail -1)
echo "## glazier and froth alternated, one run each, ALTERNATE (default 8) times"
for _ in $(seq "${ALTERNATE:-8}"); do
  g=$(cd "$PEERS" && PEERS_TMP=/tmp "$PY" glazier_bench.py 4000 1 | grep RESULT | awk '{print $NF}')
  f=$(./target/release/froth bench --workload peer-foam --mcs 4000 | tail -1 | awk '{print $7}')
  echo "glazier $g froth $f ratio $(python3 -c "print(f'{$f / $g:.1f}')")"
done
summarise() {
  python3 -c '
import sys, json, collections
runs = collections.defaultdict(list)
for line in sys.stdin:
    d = json.loads(line)
    runs[(d["workload"], d["sampler"])].append(d["attempts_per_second"])
for (w, s), v in runs.items():
    v.sort()
    print(f"{w:10s} {s:6s} runs {len(v)}  best {v[-1]:.3e}  median {v[len(v)//2]:.3e}  worst {v[0]:.3e} attempts/s")
'
}
echo "## froth bench, one thread (auto, the default; then skip and naive)"
for sampler in auto skip naive; do
  for _ in $(seq "$REPS"); do
    ./target/release/froth bench --mcs 2000 --workload peer-foam --workload study-63 \
      --workload study-99 --sampler "$sampler" --json
  done | summarise
done
echo "## froth bench, 4096² lattice: stripes on 1 and 2 threads, auto"
for t in 1 2; do
  /usr/bin/time -f "peak RSS %M KiB" ./target/release/froth bench --workload large --mcs 500 --sampler stripes --threads "$t"
done
/usr/bin/time -f "peak RSS %M KiB" ./target/release/froth bench --workload large --mcs 200
echo "## scaling"
./target/release/examples/scaling
