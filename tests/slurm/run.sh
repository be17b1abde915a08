#!/usr/bin/env bash
# A real one-node Slurm cluster on this machine, and froth's documented array job on it:
# submit examples/slurm/sweep-array.sh, scancel it mid-way, resubmit, and check the result is
# byte-identical to a local `froth sweep --jobs 2`. Needs root (it installs Debian's slurm-wlm
# and munge when missing and starts munged, slurmctld and slurmd itself: no systemd). Every
# daemon is stopped by its PID file on exit. Usage: tests/slurm/run.sh [path/to/froth]
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
FROTH=$(realpath "${1:-$ROOT/target/release/froth}")
[ -x "$FROTH" ] || { echo "no froth binary at $FROTH (cargo build --release first)" >&2; exit 2; }
WORK=$(mktemp -d /tmp/froth-slurm.XXXXXX)
chmod 755 "$WORK"
say() { echo "[slurm test $(date +%T)] $*"; }

if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
    say "installing slurm-wlm and munge"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null
fi

stop_daemons() {
    for pid_file in "$WORK/slurmd.pid" "$WORK/slurmctld.pid" "$WORK/munged.pid"; do
        if [ -s "$pid_file" ]; then kill "$(cat "$pid_file")" 2>/dev/null || true; fi
    done
    sleep 1
}
on_exit() {
    local rc=$?
    if [ $rc -ne 0 ]; then
        say "FAILED (exit $rc); logs follow"
        for f in "$WORK"/*.log "$WORK"/jobs/*.log; do
            [ -f "$f" ] && { echo "== $f"; tail -n 30 "$f"; }
        done
    fi
    command -v scancel >/dev/null && scancel --user=root 2>/dev/null || true
    stop_daemons
    [ $rc -eq 0 ] && rm -rf "$WORK"
    exit $rc
}
trap on_exit EXIT

# --- munge: its own key, run as user munge ---------------------------------------------------
mkdir -p "$WORK/munge"
dd if=/dev/urandom of="$WORK/munge/munge.key" bs=1024 count=1 status=none
chown -R munge:munge "$WORK/munge"
chmod 700 "$WORK/munge"
chmod 400 "$WORK/munge/munge.key"
SOCKET="$WORK/munge/munge.socket"
runuser -u munge -- /usr/sbin/munged --key-file="$WORK/munge/munge.key" --socket="$SOCKET" \
    --pid-file="$WORK/munge/munged.pid" --log-file="$WORK/munge/munged.log" \
    --seed-file="$WORK/munge/munged.seed" --force
cp "$WORK/munge/munged.pid" "$WORK/munged.pid"

# --- slurm.conf from this node's own description --------------------------------------------
NODE_LINE=$(slurmd -C | head -n 1)
NODE=$(echo "$NODE_LINE" | sed -E 's/^NodeName=([^ ]+).*/\1/')
mkdir -p "$WORK/state" "$WORK/spool" "$WORK/jobs"
cat > "$WORK/slurm.conf" <<CONF
ClusterName=froth-test
SlurmctldHost=$NODE(127.0.0.1)
SlurmUser=root
AuthType=auth/munge
AuthInfo=socket=$SOCKET
CredType=cred/munge
StateSaveLocation=$WORK/state
SlurmdSpoolDir=$WORK/spool
SlurmctldPidFile=$WORK/slurmctld.pid
SlurmdPidFile=$WORK/slurmd.pid
SlurmctldLogFile=$WORK/slurmctld.log
SlurmdLogFile=$WORK/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
KillWait=30
MinJobAge=5
$NODE_LINE NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$WORK/slurm.conf"
/usr/sbin/slurmctld -i
/usr/sbin/slurmd
for _ in $(seq 60); do
    sinfo -h -o %t 2>/dev/null | grep -qE '^idle' && break
    sleep 0.5
done
sinfo -h -o %t | grep -qE '^idle' || { say "node never became idle: $(sinfo -h 2>&1)"; exit 1; }
say "cluster up: $(sinfo -h -o '%P %D %t %c CPUs')"

# --- the sweep: 8 runs of a few seconds each (long enough that a SIGTERM lands inside a run's
# shear cycles, not in its last moments, where the run completes instead of checkpointing) -----
cat > "$WORK/sweep.toml" <<'SWEEP'
replicates = 4
seed = 21
[set]
"protocol.cycles" = 150
"protocol.hot_mcs" = 60
"protocol.cold_mcs" = 60
foam = { bubbles_x = 10, bubbles_y = 10, bubble_area = 40 }
"cavity.area_ratio" = 5
"output.checkpoint_every" = 1
[grid]
"protocol.max_angle_deg" = [9, 18]
SWEEP
mkdir -p "$WORK/bin"
ln -s "$FROTH" "$WORK/bin/froth"
export PATH="$WORK/bin:$PATH"
say "local reference sweep"
froth sweep "$WORK/sweep.toml" --out "$WORK/local" --jobs 2 2>"$WORK/local.log"

# --- the documented array script, as written, with the machine's size on the command line ----
SCRIPT="$ROOT/examples/slurm/sweep-array.sh"
submit() {
    (cd "$WORK/jobs" && sbatch --parsable --array=1-4 --cpus-per-task=1 \
        --export=ALL,SWEEP="$WORK/sweep.toml",OUT="$WORK/cluster" "$SCRIPT")
}
jobs_left() { { squeue -h -j "$1" 2>/dev/null || true; } | wc -l; }
# Files named $1 in the cluster sweep's run directories.
count_files() { find "$WORK/cluster/runs" -mindepth 2 -maxdepth 2 -name "$1" 2>/dev/null | wc -l; }
complete_runs() { count_files meta.json; }

JOB=$(submit)
say "submitted array job $JOB; waiting for it to be part-way"
# Part-way: two runs complete and another one under way (its checkpoint written, so it is past
# its start-up).
for _ in $(seq 480); do
    [ "$(complete_runs)" -ge 2 ] && [ "$(count_files checkpoint.bin)" -ge 1 ] && break
    sleep 0.25
done
RUNNING=$(squeue -h -j "$JOB" -t RUNNING | wc -l)
say "$(complete_runs) of 8 runs complete, $RUNNING tasks running; scancel"
[ "$RUNNING" -ge 1 ] || { say "no task was running when cancelled"; exit 1; }
scancel "$JOB"
for _ in $(seq 120); do [ "$(jobs_left "$JOB")" -eq 0 ] && break; sleep 0.5; done
[ "$(jobs_left "$JOB")" -eq 0 ] || { say "cancelled tasks did not end"; exit 1; }
grep -q "SIGTERM: finishing the sub-step" "$WORK"/jobs/froth-"$JOB"_*.log \
    || { say "no task saw SIGTERM"; exit 1; }
INTERRUPTED=$(cat "$WORK"/jobs/froth-"$JOB"_*.log | grep -c "[1-9][0-9]* interrupted" || true)
CHECKPOINTS=$(count_files checkpoint.bin)
LOCKS=$(count_files run.lock)
say "after scancel: $(complete_runs) complete, $INTERRUPTED tasks interrupted, $CHECKPOINTS runs checkpointed, $LOCKS locks left"
[ "$INTERRUPTED" -ge 1 ] && [ "$CHECKPOINTS" -ge 1 ] && [ "$LOCKS" -eq 0 ] \
    || { say "SIGTERM did not checkpoint cleanly"; exit 1; }
if froth sweep "$WORK/sweep.toml" --out "$WORK/cluster" --aggregate-only --require-complete 2>"$WORK/agg.log"; then
    say "--require-complete passed on an incomplete sweep"; exit 1
fi
grep -q "missing:" "$WORK/agg.log" || { say "missing runs not named"; exit 1; }

JOB2=$(submit)
say "resubmitted as $JOB2"
for _ in $(seq 600); do [ "$(jobs_left "$JOB2")" -eq 0 ] && break; sleep 0.5; done
[ "$(jobs_left "$JOB2")" -eq 0 ] || { say "resubmitted tasks did not end"; exit 1; }
froth sweep "$WORK/sweep.toml" --out "$WORK/cluster" --aggregate-only --require-complete 2>"$WORK/agg.log" \
    || { cat "$WORK/agg.log"; say "the resubmitted sweep is not complete"; exit 1; }
for f in sweep.csv groups.csv sweep.json; do
    cmp "$WORK/local/$f" "$WORK/cluster/$f" || { say "$f differs from the local sweep"; exit 1; }
done
diff -r --exclude=meta.json "$WORK/local/runs" "$WORK/cluster/runs" \
    || { say "run directories differ from the local sweep"; exit 1; }
say "passed: cancelled and resubmitted array = local sweep, byte for byte (every file but meta.json)"
