#!/bin/bash
# A froth sweep as a Slurm array job: one shard per array task, all writing into one --out on a
# shared file system. Submit from the directory holding the sweep file:
#   sbatch --export=ALL,SWEEP=angles.toml,OUT=$SCRATCH/angles sweep-array.sh
# Resubmit the same way after a time-out or scancel: complete runs are skipped, interrupted
# ones continue from their checkpoints, runs another task still holds are left to it.
#SBATCH --job-name=froth-sweep
#SBATCH --array=1-8
#SBATCH --cpus-per-task=16
#SBATCH --time=02:00:00
#SBATCH --signal=B:TERM@120
#SBATCH --output=froth-%A_%a.log
# --signal=B:TERM@120: SIGTERM to this script 120 s before the time limit. `exec` makes froth
# this script, so it receives the signal itself: every run in flight finishes its sub-step
# (or, after --grace seconds, its MCS), checkpoints, and froth exits 143.
# --shard auto: the task's shard from SLURM_ARRAY_TASK_ID/_MIN/_MAX/_COUNT, so the task count
# is the --array line's alone.
exec froth sweep "${SWEEP:?set SWEEP to the sweep file}" --out "${OUT:?set OUT to the output directory}" \
     --jobs "${SLURM_CPUS_PER_TASK:-1}" --shard auto
