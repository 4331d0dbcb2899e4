#!/usr/bin/env bash
# submit.sh - run a judder sweep on Slurm: a job array of N shards, then a
# merge job that starts only when every shard succeeded. See --help.
set -euo pipefail

prog=${0##*/}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/../.." && pwd)

usage() {
    cat <<EOF
Usage: $prog FILE N [sbatch options...]

Submit the judder sweep or study FILE (JSON) as a Slurm job array of N
shards (scripts/slurm/sweep-array.sbatch, --array=0-(N-1)), each running
'judder sweep FILE --out OUT --resume' on its share of the grid (judder takes
the shard from SLURM_ARRAY_TASK_*) into OUT/shards/I/, then the merge job
(scripts/slurm/merge.sbatch, --dependency=afterok on the array,
--kill-on-invalid-dep=yes) that runs 'judder merge OUT' and writes into OUT
exactly the files one unsharded 'judder sweep' writes (roots.csv, bands.json,
summary.json, ...; of a study sets/NNNN/..., study.json, ...). If any shard
fails, the merge job is cancelled; submitting again continues the shards.

Prints the two job ids on stdout, one line each:
  array <job id>
  merge <job id>

Arguments:
  FILE   sweep definition (JSON), readable
  N      number of shards, a positive integer (at most the cluster's
         MaxArraySize; see 'scontrol show config')
  sbatch options...
         passed unchanged to both sbatch calls, and overriding the defaults
         written in the #SBATCH lines of the two job scripts. The usual ones:
           -p, --partition=NAME    partition (queue) to run in
           -A, --account=NAME      account charged for the jobs
           -t, --time=HH:MM:SS     wall-time limit per job (defaults: 1 h per
                                   shard, 30 min for the merge)
           --mem=SIZE              memory per job (defaults: 2G per shard, 1G
                                   for the merge; neither grows with the grid)
           -c, --cpus-per-task=K   CPUs per job = judder's worker threads
                                   (defaults: 2 per shard, 2 for the merge)
           -q, --qos=NAME, --constraint=FEATURES, --mail-type=END,FAIL, ...
         Not allowed: --array, --dependency (set by this script). Keep the
         environment exported (no --export=NONE): the jobs read the variables
         below from it.

Environment:
  JUDDER             judder binary. Default: 'judder' on PATH, else
                     $repo/target/release/judder.
                     It must support 'sweep --shard' and 'merge'.
  JUDDER_OUT         output directory. Default: results/<FILE's base name
                     without .json>, relative to the current directory.
                     Slurm logs go to JUDDER_OUT/slurm/ (sweep-<array id>_<task>.out,
                     merge-<job id>.out).
  JUDDER_MAX_RUNNING at most this many shards at a time (--array=0-(N-1)%K).
                     Default: no limit.
  JUDDER_SKIP_CHECK  set to 1 to skip checking, on this machine, that JUDDER
                     runs and supports 'sweep --shard' and 'merge' (e.g. when
                     the binary is built for the compute nodes only).
Paths are made absolute before submission; they must be valid on the compute
nodes too (shared file system). Submitted to the jobs as JUDDER, SWEEP, OUT.

Exit status: 0 both jobs submitted; 1 submission failed (sbatch missing or
refusing; nothing is left queued); 2 bad arguments or input.

Example:
  $prog sweeps/resonance-zoom.json 16 --partition=short --time=00:20:00 --mem=1G
  JUDDER_OUT=/scratch/\$USER/zoom $prog sweeps/resonance-zoom.json 8 -A myproject
Then: squeue -u \$USER; the results are in JUDDER_OUT once the merge job is done.
EOF
}

die() { echo "$prog: error: $1 (see $prog --help)" >&2; exit 2; }
fail() { echo "$prog: error: $1" >&2; exit 1; }
# Absolute path, without resolving symbolic links (the link may be what the
# compute nodes see); the path need not exist.
absolute() { realpath -m -s -- "$1"; }

case ${1:-} in
    -h | --help) usage; exit 0 ;;
esac
[ $# -ge 2 ] || die "expected FILE N [sbatch options...]"
file=$1 n=$2
shift 2

if ! [[ $n =~ ^[0-9]{1,9}$ ]] || [ $((10#$n)) -lt 1 ]; then
    die "N must be a positive integer (at most 9 digits), got '$n'"
fi
n=$((10#$n))
[[ -f $file && -r $file ]] || die "cannot read sweep file '$file'"

throttle=
if [ -n "${JUDDER_MAX_RUNNING:-}" ]; then
    [[ $JUDDER_MAX_RUNNING =~ ^[1-9][0-9]{0,8}$ ]] ||
        die "JUDDER_MAX_RUNNING must be a positive integer, got '$JUDDER_MAX_RUNNING'"
    throttle=%$JUDDER_MAX_RUNNING
fi

for opt in "$@"; do
    case $opt in
        -a* | --ar*) die "--array is set by $prog (use JUDDER_MAX_RUNNING for a limit)" ;;
        -d* | --dep*) die "--dependency is set by $prog" ;;
    esac
done

# The binary: JUDDER (a path, or a name looked up on PATH), else judder on
# PATH, else the repository's release build.
judder=${JUDDER:-}
if [ -z "$judder" ]; then
    judder=$(command -v judder || true)
    [ -n "$judder" ] || judder=$repo/target/release/judder
elif [[ $judder != */* ]]; then
    judder=$(command -v -- "$judder" || true)
    [ -n "$judder" ] || die "JUDDER='$JUDDER' is not on PATH"
fi
[[ -f $judder && -x $judder ]] ||
    die "judder binary '$judder' not found or not executable (set JUDDER, or build it: cargo build --release -p judder)"
judder=$(absolute "$judder")
if [ "${JUDDER_SKIP_CHECK:-0}" != 1 ]; then
    help=$("$judder" sweep --help 2>/dev/null || true)
    if [[ $help != *--shard* ]] || ! "$judder" merge --help >/dev/null 2>&1; then
        die "'$judder' has no 'sweep --shard' or no 'merge' (an older judder?); set JUDDER to a newer build, or JUDDER_SKIP_CHECK=1"
    fi
fi

sweep=$(absolute "$file")
name=$(basename -- "$file")
name=${name%.json}
out=$(absolute "${JUDDER_OUT:-results/$name}")
logs=$out/slurm
command -v sbatch >/dev/null || fail "sbatch not found on PATH (run this on a Slurm submission host)"
mkdir -p -- "$logs" 2>/dev/null || die "cannot create the output directory '$logs'"

# The jobs get the submission environment (sbatch's default --export=ALL).
# SLURM_ARRAY_* left over from an enclosing job (submitting from inside an
# array task) would make the merge job look like a shard: drop them.
unset SLURM_ARRAY_JOB_ID SLURM_ARRAY_TASK_ID SLURM_ARRAY_TASK_MIN SLURM_ARRAY_TASK_MAX \
    SLURM_ARRAY_TASK_STEP SLURM_ARRAY_TASK_COUNT
export JUDDER=$judder SWEEP=$sweep OUT=$out

# sbatch --parsable prints "<job id>" or "<job id>;<cluster>".
reply=$(sbatch --parsable --export=ALL --array="0-$((n - 1))$throttle" \
    --output="$logs/sweep-%A_%a.out" "$@" "$here/sweep-array.sbatch") ||
    fail "sbatch refused the array job (see its message above)"
array_id=${reply%%;*}
[[ $array_id =~ ^[0-9]+$ ]] || fail "unexpected reply from sbatch: '$reply'"

merge_id=
if reply=$(sbatch --parsable --export=ALL --dependency="afterok:$array_id" --kill-on-invalid-dep=yes \
    --output="$logs/merge-%j.out" "$@" "$here/merge.sbatch"); then
    merge_id=${reply%%;*}
fi
if ! [[ $merge_id =~ ^[0-9]+$ ]]; then
    scancel "$array_id" 2>/dev/null || true
    fail "sbatch refused the merge job${reply:+ (reply: $reply)}; array job $array_id cancelled"
fi

echo "array $array_id"
echo "merge $merge_id"
echo "$prog: $name in $n shards -> $out (logs in $logs)" >&2
