#!/bin/bash
# merge.sbatch - merge the shards of a judder sweep into OUT/roots.csv,
# OUT/bands.json and OUT/summary.json, byte for byte what one unsharded run
# writes (summary.json differs only in its "run" object).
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
# Merging is single-threaded.
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#
# The merge holds the roots of the whole grid: about 200 bytes per cell
# (speeds x hot-spot numbers); 4G covers ~20 million cells.
#SBATCH --mem=4G
#
# Reading the shards and writing the results takes seconds to minutes.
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
