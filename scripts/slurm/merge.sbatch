#!/bin/bash
# merge.sbatch - merge the shards of a judder sweep or study into OUT: the
# files one unsharded run writes (roots.csv, bands.json, summary.json, the CSV
# exports, manifest.json; of a study sets/NNNN/..., study.json, study.csv,
# worst.csv), byte for byte (summary.json differs only in its "run" object,
# which records the shards).
#
# Submitted by scripts/slurm/submit.sh with --dependency=afterok:<array job>
# and --kill-on-invalid-dep=yes: it runs only if every shard succeeded, and is
# cancelled (not left pending) if one failed. Environment, set by submit.sh:
#   JUDDER  absolute path of the judder binary (as seen from the compute nodes)
#   OUT     absolute path of the output directory holding OUT/shards/0..N-1/
# `judder merge` exits 2 naming a missing, incomplete or foreign shard.
#
#SBATCH --job-name=judder-merge
#
# The merge streams the units in order (checking and reading them on its
# worker threads, = the CPUs of the job) and refines the bands in parallel.
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=2
#
# It holds a few units per worker thread at a time, whatever the grid; 1G is
# plenty for the paper sweep and far beyond.
#SBATCH --mem=1G
#
# Seconds: the paper sweep (270k cells, 57 MB of roots.csv) merges in about
# one second.
#SBATCH --time=00:30:00
#
# Log: %j = job id (submit.sh puts it under OUT/slurm/; this default is
# relative to the submission directory).
#SBATCH --output=judder-merge-%j.out

set -euo pipefail
me=merge.sbatch
for v in JUDDER OUT; do
    if [ -z "${!v:-}" ]; then
        echo "$me: error: $v is not set (submit with scripts/slurm/submit.sh FILE N)" >&2
        exit 2
    fi
done

echo "judder merge: job ${SLURM_JOB_ID:-?} on $(hostname), $(date '+%F %T')"
echo "judder merge: $JUDDER merge $OUT"
exec "$JUDDER" merge "$OUT"
