#!/usr/bin/env bash
# nightly.sh - the nightly regression run: every sweep and study in
# sweeps/nightly/, tonight's results compared with the most recent earlier
# night's.
#
#   scripts/nightly.sh [--slurm N [sbatch options...] --] [RESULTS_ROOT]
#
# Runs each sweeps/nightly/NAME.json into RESULTS_ROOT/<YYYY-MM-DD>/NAME/
# (default RESULTS_ROOT: results/nightly) on this machine, or, with
# --slurm N, as a Slurm job array of N shards plus a merge job through
# scripts/slurm/submit.sh (sbatch options up to `--` go to both jobs), waiting
# for the merge. Then, for each NAME, against the latest earlier night that
# has NAME:
#   judder diff OLD NEW --html NEW/diff.html --json > NEW/diff.json
# and writes NEW/report.html (judder report). Prints one line per NAME.
# Exit status: 0 nothing moved beyond the tolerances (JUDDER_TOL_HZ,
# JUDDER_TOL_GROWTH: default 1e-6 Hz and 1e-6 1/s), 1 something moved,
# 2 a run or a comparison failed. A night that already has NAME (complete)
# is not recomputed: rerunning the script the same day only compares again.
# Environment: JUDDER (the binary; default target/release/judder, built if
# missing), JUDDER_NIGHT (the date directory; default today, UTC),
# JUDDER_NIGHTLY_DIR (the sweep files; default sweeps/nightly/ of the
# repository).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/.." && pwd)
prog=${0##*/}
die() { echo "$prog: error: $1" >&2; exit 2; }

slurm=0
sbatch_options=()
if [ "${1:-}" = "--slurm" ]; then
    [ $# -ge 2 ] || die "--slurm needs the number of shards"
    slurm=$2
    shift 2
    [[ $slurm =~ ^[1-9][0-9]*$ ]] || die "--slurm needs a positive number of shards, got '$slurm'"
    if printf '%s\n' "$@" | grep -qx -- '--'; then
        while [ "$1" != "--" ]; do sbatch_options+=("$1"); shift; done
        shift
    fi
fi
[ $# -le 1 ] || die "usage: $prog [--slurm N [sbatch options...] --] [RESULTS_ROOT]"
root=${1:-results/nightly}
mkdir -p "$root"
root=$(cd "$root" && pwd)
night=${JUDDER_NIGHT:-$(date -u +%F)}
tol_hz=${JUDDER_TOL_HZ:-1e-6}
tol_growth=${JUDDER_TOL_GROWTH:-1e-6}

judder=${JUDDER:-$repo/target/release/judder}
if [ ! -x "$judder" ]; then
    (cd "$repo" && cargo build --release -q -p judder) || die "cannot build judder"
fi

shopt -s nullglob
sweeps=${JUDDER_NIGHTLY_DIR:-$repo/sweeps/nightly}
files=("$sweeps"/*.json)
[ ${#files[@]} -gt 0 ] || die "no sweep files in $sweeps/"

# Waits until Slurm job $1 has left the queue.
wait_job() {
    while squeue -h -j "$1" 2>/dev/null | grep -q .; do sleep 5; done
}

status=0
for file in "${files[@]}"; do
    name=$(basename "$file" .json)
    new=$root/$night/$name
    if ! "$judder" bands "$new" --top 1 >/dev/null 2>&1; then
        if [ "$slurm" -gt 0 ]; then
            ids=$(JUDDER="$judder" JUDDER_OUT="$new" "$repo/scripts/slurm/submit.sh" "$file" "$slurm" \
                ${sbatch_options[@]+"${sbatch_options[@]}"}) || { echo "$name: submission failed" >&2; status=2; continue; }
            merge_id=$(awk '$1 == "merge" {print $2}' <<<"$ids")
            wait_job "$merge_id"
        else
            mkdir -p "$root/$night"
            "$judder" sweep "$file" --out "$new" --quiet --resume 2>"$root/$night/$name.err" \
                || { echo "$name: the run failed: $(tail -1 "$root/$night/$name.err")" >&2; status=2; continue; }
            rm -f "$root/$night/$name.err"
        fi
    fi
    # Slurm reports some failed jobs as completed: trust the files only.
    if ! "$judder" bands "$new" --top 1 >/dev/null 2>&1; then
        echo "$name: no complete results in $new" >&2
        status=2
        continue
    fi
    "$judder" report "$new" >/dev/null || { echo "$name: the report failed" >&2; status=2; continue; }
    previous=""
    for dir in "$root"/*/; do
        d=$(basename "$dir")
        if [[ "$d" < "$night" ]] && [ -f "$root/$d/$name/manifest.json" ]; then
            previous=$root/$d/$name
        fi
    done
    if [ -z "$previous" ]; then
        echo "$name: first night ($new); nothing to compare with"
        continue
    fi
    set +e
    "$judder" diff "$previous" "$new" --tol-hz "$tol_hz" --tol-growth "$tol_growth" \
        --html "$new/diff.html" --json >"$new/diff.json"
    code=$?
    set -e
    case $code in
        0) echo "$name: unchanged since $(basename "$(dirname "$previous")")" ;;
        1) echo "$name: CHANGED since $(basename "$(dirname "$previous")"): $new/diff.html"
           [ "$status" -eq 2 ] || status=1 ;;
        *) echo "$name: the comparison with $previous failed" >&2; status=2 ;;
    esac
done
exit "$status"
