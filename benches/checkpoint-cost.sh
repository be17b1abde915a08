#!/usr/bin/env bash
# What checkpoints cost a long run: benches/checkpoint_cost.toml with its checkpoints
# (checkpoint_every = 4 and the default checkpoint_seconds / checkpoint_budget) and with
# checkpoint_every = 0, at the same time on two cores (single runs on a VM drift by up to 20 %
# over minutes), then again with the cores swapped. Usage: benches/checkpoint-cost.sh [froth]
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
FROTH=${1:-$ROOT/target/release/froth}
CFG="$ROOT/benches/checkpoint_cost.toml"
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
for pair in "4 0" "0 4"; do
    set -- $pair
    for core in 0 1; do
        every=$([ $core = 0 ] && echo "$1" || echo "$2")
        taskset -c $core /usr/bin/time -f "checkpoint_every=$every core $core: %e s wall, %U s user" \
            "$FROTH" run "$CFG" --set output.checkpoint_every=$every --out "$WORK/c${every}_$core" \
            2>&1 | tail -n 1 &
    done
    wait
    rm -rf "$WORK"/c*
done
