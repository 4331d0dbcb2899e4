#!/bin/bash
# sweep-array.sbatch - one shard of a judder sweep, as one task of a Slurm job array.
#
# Submit it through scripts/slurm/submit.sh, which sets --array=0-(N-1), the
# log file and the environment below, and queues the merge job after it:
#   JUDDER  absolute path of the judder binary (as seen from the compute nodes)
#   SWEEP   absolute path of the sweep file (JSON)
#   OUT     absolute path of the output directory; task I writes OUT/shards/I/
# judder takes its shard from the array itself (SLURM_ARRAY_TASK_ID, _MIN,
# _STEP, _COUNT) and its worker threads from SLURM_CPUS_PER_TASK.
#
# Every default below can be overridden on the command line, e.g.
#   scripts/slurm/submit.sh FILE 16 --partition=short --time=00:20:00 --mem=4G
#
#SBATCH --job-name=judder-sweep
#
# One process per shard; its worker threads = the CPUs of the task.
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=2
#
# Memory per shard. A shard holds one unit (64 speeds x every hot-spot
# number) per worker thread at a time, whatever the grid: the paper sweep
# (N = 1..30) needs well under 100 MB; 2G leaves room for thousands of
# hot-spot numbers.
#SBATCH --mem=2G
#
# Wall-time limit per shard. A cell costs ~30 us of one CPU with fixed rates
# (the paper sweep: ~4 s on 2 CPUs); thermal-rates sweeps cost more per speed.
#SBATCH --time=01:00:00
#
# Log of each task: %A = array job id, %a = task index (submit.sh puts it
# under OUT/slurm/; this default is relative to the submission directory).
#SBATCH --output=judder-sweep-%A_%a.out

set -euo pipefail
me=sweep-array.sbatch
for v in JUDDER SWEEP OUT; do
    if [ -z "${!v:-}" ]; then
        echo "$me: error: $v is not set (submit with scripts/slurm/submit.sh FILE N)" >&2
        exit 2
    fi
done
if [ -z "${SLURM_ARRAY_TASK_ID:-}" ] || [ -z "${SLURM_ARRAY_TASK_COUNT:-}" ]; then
    echo "$me: error: not a job-array task (submit with scripts/slurm/submit.sh FILE N)" >&2
    exit 2
fi

# Always --resume: a task requeued after a node failure or preemption, or an
# array submitted again after some shards failed, continues the units its
# shard already finished (each checkpoint is checked; one of another sweep is
# recomputed) instead of being refused by them. A fresh OUT starts from none.
resume=(--resume)

echo "judder sweep: array job ${SLURM_ARRAY_JOB_ID:-?} task $SLURM_ARRAY_TASK_ID" \
    "(min ${SLURM_ARRAY_TASK_MIN:-?}, step ${SLURM_ARRAY_TASK_STEP:-1}, count $SLURM_ARRAY_TASK_COUNT)" \
    "on $(hostname), ${SLURM_CPUS_PER_TASK:-?} CPUs, restart ${SLURM_RESTART_COUNT:-0}, $(date '+%F %T')"
echo "judder sweep: $JUDDER sweep $SWEEP --out $OUT --quiet${resume[*]:+ ${resume[*]}}"
exec "$JUDDER" sweep "$SWEEP" --out "$OUT" --quiet ${resume[@]+"${resume[@]}"}
