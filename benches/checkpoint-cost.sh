#!/usr/bin/env bash
# What checkpoints cost a long run: benches/checkpoint_cost.toml with its checkpoints
# (checkpoint_every = 4 and the default checkpoint_seconds / checkpoint_budget) and with
# checkpoint_every = 0, at the same time on two cores (single runs on a VM drift by up to 20 %
# over minutes), then again with the cores swapped. Usage: benches/checkpoint-cost.sh [FROTH_BINARY] [--set KEY=VALUE ...]
# (the --set arguments go to every run, e.g. `--set protocol.cycles=600` for a shorter one)
# Any run that fails stops the script with its output and a non-zero exit.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
# The binary: the argument, else the checkout's release build, else `froth` on the PATH.
FROTH=
if [ $# -gt 0 ] && [ "${1#--}" = "$1" ]; then FROTH=$1; shift; fi
EXTRA=("$@")
if [ -z "$FROTH" ]; then
    FROTH=$ROOT/target/release/froth
    [ -x "$FROTH" ] || FROTH=$(command -v froth || echo "$FROTH")
fi
[ -x "$FROTH" ] || { echo "no froth binary at $FROTH (cargo install --locked --path . or cargo build --release first, or pass its path)" >&2; exit 2; }
CFG="$ROOT/benches/checkpoint_cost.toml"
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
for pair in "4 0" "0 4"; do
    read -r first second <<<"$pair"
    pids=()
    for core in 0 1; do
        every=$([ $core = 0 ] && echo "$first" || echo "$second")
        taskset -c $core /usr/bin/time -o "$WORK/time_$core" \
            -f "checkpoint_every=$every core $core: %e s wall, %U s user" \
            "$FROTH" run "$CFG" ${EXTRA[@]+"${EXTRA[@]}"} --set output.checkpoint_every=$every --out "$WORK/c${every}_$core" \
            >"$WORK/log_$core" 2>&1 &
        pids+=($!)
    done
    for core in 0 1; do
        if ! wait "${pids[$core]}"; then
            kill "${pids[@]}" 2>/dev/null || true
            echo "the run on core $core failed:" >&2
            cat "$WORK/log_$core" >&2
            exit 1
        fi
        cat "$WORK/time_$core"
    done
    rm -rf "$WORK"/c*
done
