#!/usr/bin/env bash
# Side-by-side speed figures for docs/performance.md: glazier (the fastest peer) and froth on
# the same machine, one after the other. Run on a quiet machine:  bash benches/compare.sh
# Needs ../shared/peers (the peer benchmark and its start state) beside the checkout.
set -euo pipefail
cd "$(dirname "$0")/.."
PEERS=../shared/peers
cargo build --release --quiet --bin froth --example scaling
echo "## glazier 0.3.0 (peer-foam, 4000 timed MCS, median of 3)"
PY=$(bash "$PEERS/setup.sh")
(cd "$PEERS" && PEERS_TMP=/tmp "$PY" glazier_bench.py 4000 3 | tail -1)
echo "## froth bench (one thread)"
./target/release/froth bench --mcs 4000 --workload peer-foam --workload study-63 --workload study-99
./target/release/froth bench --mcs 4000 --workload peer-foam --workload study-63 --sampler skip
echo "## froth bench, 4096² lattice, stripes sampler, 1 and 2 threads"
for t in 1 2; do
  /usr/bin/time -f "peak RSS %M KiB" ./target/release/froth bench --workload large --mcs 500 --sampler stripes --threads "$t"
done
./target/release/froth bench --workload large --mcs 200 --sampler naive
echo "## scaling"
./target/release/examples/scaling
