#!/usr/bin/env bash
# Fault injection with a full disk (issue 10), as root: in a private mount
# namespace, a small tmpfs is filled up and judder writes into it.
#
#   scripts/faults.sh                      # builds the release binary
#   JUDDER=path/to/judder scripts/faults.sh
#
# Shows that a sweep, `thermal --out` and `simulate --out` into a full disk
# exit 1 with one line "No space left on device" (no panic), leave no
# temporary file and no result file other than whole ones of the run, that
# no reader takes an unfinished run, that an earlier result directory on the
# same disk is untouched and still verifies, and that once space is freed
# `judder sweep --resume` (and a rerun of the others) ends with the same
# bytes as a run on another disk. Prints PASS, or FAIL with the check that
# failed (exit 1). Needs nothing outside the repository but bash, coreutils
# and util-linux (unshare, mount, fallocate).
set -Eeuo pipefail

fail() {
    echo "faults.sh: FAIL: $*" >&2
    exit 1
}

if [[ "${JUDDER_FAULTS_NAMESPACE:-}" != 1 ]]; then
    self=$(realpath "$0")
    if [[ -n "${JUDDER:-}" ]]; then
        JUDDER=$(realpath "$JUDDER") || fail "JUDDER=$JUDDER does not exist"
    fi
    cd "$(dirname "$self")/.."
    [[ $(id -u) == 0 ]] || fail "run as root (a private mount namespace and a tmpfs are needed)"
    command -v unshare >/dev/null || fail "unshare (util-linux) is missing"
    if [[ -z "${JUDDER:-}" ]]; then
        echo "faults.sh: building the release binary"
        cargo build --release -p judder --quiet || fail "cargo build --release -p judder"
        JUDDER="${CARGO_TARGET_DIR:-target}/release/judder"
    fi
    [[ -x "$JUDDER" ]] || fail "JUDDER=$JUDDER is not an executable"
    JUDDER=$(realpath "$JUDDER")
    export JUDDER JUDDER_FAULTS_NAMESPACE=1
    exec unshare --mount --propagation private -- bash "$self" "$@"
fi

# ---------------------------------------------------------------- inside the namespace

started=$SECONDS
work=$(mktemp -d /tmp/judder-faults.XXXXXX)
disk="$work/disk"
cleanup() {
    umount "$work/inodes" 2>/dev/null || true
    umount "$disk" 2>/dev/null || true
    rm -rf "$work"
}
trap cleanup EXIT
trap 'echo "faults.sh: FAIL: unexpected error at line $LINENO: $BASH_COMMAND" >&2' ERR
mkdir "$disk"
mount -t tmpfs -o size=24m,mode=0755 judder-faults "$disk" || fail "cannot mount a tmpfs on $disk"
checks=0
pass() {
    checks=$((checks + 1))
    echo "  ok: $*"
}

# A sweep of 801 speeds x 12 hot-spot numbers (13 units; roots.csv ~2 MB,
# checkpoints ~4 MB) and a small one for the earlier result directory.
sweep="$work/disk-sweep.json"
cat >"$sweep" <<'EOF'
{"name": "full-disk", "speed_hz": {"from": 20.0, "to": 60.0, "step": 0.05}, "hot_spots": {"from": 1, "to": 12}}
EOF
old_sweep="$work/old-sweep.json"
cat >"$old_sweep" <<'EOF'
{"name": "earlier", "speed_hz": {"from": 39.0, "to": 44.0, "step": 0.05}, "hot_spots": {"from": 9, "to": 11}}
EOF
thermal_args=(thermal --speed-hz 40 --duration 10)
simulate_args=(simulate --speed-hz 41.39 --duration 2)

# Leaves exactly (up to a page) $1 bytes free on the tmpfs.
leave_free() {
    rm -f "$disk/filler"
    local avail
    avail=$(df -B1 --output=avail "$disk" | tail -1 | tr -d ' ')
    if ((avail > $1)); then
        fallocate -l $((avail - $1)) "$disk/filler" || fail "cannot fill the tmpfs"
    fi
}

# Runs judder with the remaining arguments; sets $rc, $stderr.
run() {
    rc=0
    "$JUDDER" "$@" >"$work/stdout" 2>"$work/stderr" || rc=$?
    stderr=$(cat "$work/stderr")
}

# The last run failed while running because the disk is full: exit 1, one
# line, no panic.
expect_disk_full() {
    [[ $rc == 1 ]] || fail "$1: exit $rc, expected 1: $stderr"
    [[ $(wc -l <"$work/stderr") == 1 ]] || fail "$1: not one line on stderr: $stderr"
    [[ $stderr == *"No space left on device"* ]] || fail "$1: stderr does not say the disk is full: $stderr"
    [[ $stderr != *panicked* ]] || fail "$1: panicked: $stderr"
}

# No temporary file (.NAME.tmp-PID) anywhere under $1.
expect_no_temporaries() {
    local left
    left=$(find "$1" -name '.*.tmp-*' 2>/dev/null)
    [[ -z $left ]] || fail "$2: temporary files left: $left"
}

# summary.json without its run object (the only part that differs between runs).
without_run() {
    awk '/^  "run": \{/ { skip = 1; next } skip && /^  \}/ { skip = 0; next } !skip' "$1"
}

# The files a run of kind $2 recorded in the manifest of $1.
recorded() {
    [[ -f "$1/manifest.json" ]] || return 0
    awk -v kind="\"$2\": {" '
        index($0, kind) { inrun = 1; next }
        inrun && /"name":/ { gsub(/.*"name": "|",?$/, ""); print }
        inrun && /^    \}/ { inrun = 0 }' "$1/manifest.json"
}

# Every file present in $1 that the run in $2 recorded (kind $3) equals it
# (summary.json without its run object); with "all", every one must be there.
expect_same_files() {
    local name found=0
    for name in $(recorded "$2" "$3"); do
        if [[ ! -e "$1/$name" ]]; then
            [[ $4 != all ]] || fail "$5: $name is missing"
            continue
        fi
        found=$((found + 1))
        if [[ $name == summary.json ]]; then
            cmp -s <(without_run "$1/$name") <(without_run "$2/$name") || fail "$5: $name differs from the run elsewhere"
        else
            cmp -s "$1/$name" "$2/$name" || fail "$5: $name is not the whole file (it differs from the run elsewhere)"
        fi
    done
    [[ $4 != all || $found -gt 0 ]] || fail "$5: no recorded files to compare"
}

# The manifest of $1 records no run of kind $2.
expect_unrecorded() {
    [[ -z $(recorded "$1" "$2") ]] || fail "$3: the manifest records a $2 run that failed to write"
}

# The earlier result directory is as it was and still verifies.
snapshot() { (cd "$disk/old" && find . -type f -print0 | sort -z | xargs -0 sha256sum); }
expect_old_untouched() {
    cmp -s <(snapshot) "$work/old.sha256" || fail "$1: the earlier result directory changed"
    run bands "$disk/old"
    [[ $rc == 0 ]] || fail "$1: judder bands of the earlier result directory: exit $rc: $stderr"
    cmp -s "$work/stdout" "$work/old.bands" || fail "$1: judder bands of the earlier directory prints something else"
}

echo "faults.sh: $JUDDER"

# References, on another disk.
run sweep "$sweep" --out "$work/ref" --quiet
[[ $rc == 0 ]] || fail "reference sweep: $stderr"
run bands "$work/ref"
cp "$work/stdout" "$work/ref.bands"
run "${thermal_args[@]}" --out "$work/ref-thermal"
[[ $rc == 0 ]] || fail "reference thermal run: $stderr"
run "${simulate_args[@]}" --out "$work/ref-simulate"
[[ $rc == 0 ]] || fail "reference simulation: $stderr"

# An earlier complete result directory on the tmpfs.
run sweep "$old_sweep" --out "$disk/old" --quiet
[[ $rc == 0 ]] || fail "earlier sweep: $stderr"
snapshot >"$work/old.sha256"
run bands "$disk/old"
cp "$work/stdout" "$work/old.bands"

echo "== a sweep into a full disk"
new="$disk/new"
leave_free 0
run sweep "$sweep" --out "$new" --quiet
expect_disk_full "sweep into a full disk"
message=${stderr#judder: error: }
expect_no_temporaries "$new" "sweep into a full disk"
left=$(find "$new" -mindepth 1 ! -name .lock)
[[ -z $left ]] || fail "sweep into a full disk left files: $left"
expect_old_untouched "sweep into a full disk"
pass "exit 1, one line ($message), nothing left but the lock file"

# Space for part of the checkpoints, then for a bit more each time: every
# run fails while computing (writing a checkpoint, or the roots merged
# beside the grid), until one fails in the final write phase.
units=13
phases=()
for attempt in $(seq 1 12); do
    leave_free $((1024 * 1024))
    run sweep "$sweep" --out "$new" --quiet --resume
    if [[ $rc == 0 ]]; then
        fail "sweep with 1 MiB free finished (attempt $attempt) before its final write phase hit the full disk"
    fi
    context="sweep with 1 MiB free (attempt $attempt)"
    expect_disk_full "$context"
    message=$stderr
    expect_no_temporaries "$new" "$context"
    expect_same_files "$new" "$work/ref" sweep some "$context"
    expect_unrecorded "$new" sweep "$context"
    run bands "$new"
    [[ $rc == 2 && $stderr == *"$new/"* && $stderr != *panicked* ]] || fail "$context: judder bands read it: exit $rc: $stderr"
    expect_old_untouched "$context"
    # The grid's phase ends when every unit has its checkpoint; until then
    # a run fails writing a checkpoint or the files merged beside the grid.
    checkpoints=$( (find "$new/.partial" -name 'unit-*.ckpt' 2>/dev/null || true) | wc -l)
    if (( checkpoints < units )); then
        phases+=(grid)
    else
        [[ $message != *"/.partial/"* ]] || fail "$context: a checkpoint failed with every checkpoint there: $message"
        phases+=(merge)
        break
    fi
done
[[ ${phases[*]} == *grid* ]] || fail "no run failed while computing the units: ${phases[*]}"
[[ ${phases[-1]} == merge ]] || fail "no run failed in the final write phase: ${phases[*]}"
pass "runs failed at: ${phases[*]}; each exit 1, one line, no temporary file, no partial result file, bands refuses"

echo "== free the space: --resume"
rm -f "$disk/filler"
run sweep "$sweep" --out "$new" --quiet --resume --json
[[ $rc == 0 ]] || fail "sweep --resume after freeing space: exit $rc: $stderr"
grep -q "\"resumed_units\": $units" "$work/stdout" || fail "the resumed sweep did not take its $units checkpoints: $(grep resumed_units "$work/stdout")"
expect_same_files "$new" "$work/ref" sweep all "resumed sweep"
cmp -s <(recorded "$new" sweep) <(recorded "$work/ref" sweep) || fail "the resumed sweep recorded other files"
run bands "$new"
[[ $rc == 0 ]] || fail "judder bands of the resumed sweep: $stderr"
cmp -s "$work/stdout" "$work/ref.bands" || fail "judder bands of the resumed sweep prints something else"
expect_no_temporaries "$new" "resumed sweep"
[[ ! -e "$new/.partial" ]] || fail "the resumed sweep kept its checkpoints"
expect_old_untouched "resumed sweep"
pass "resumed: every recorded file equals the run elsewhere (summary.json without run)"

echo "== plot and report of the sweep into a full disk"
for command in plot report; do
    leave_free 65536
    run "$command" "$new"
    expect_disk_full "$command into a full disk"
    expect_no_temporaries "$new" "$command into a full disk"
    [[ ! -e "$new/report.html" ]] || fail "$command into a full disk left report.html"
    expect_same_files "$new" "$work/ref" sweep all "the sweep after $command failed"
    run bands "$new"
    [[ $rc == 0 ]] || fail "judder bands after $command failed: $stderr"
    pass "$command: exit 1, one line, no temporary file; the sweep still verifies"
done
rm -f "$disk/filler"
run report "$new"
[[ $rc == 0 && -s "$new/report.html" ]] || fail "report after freeing space: exit $rc: $stderr"
pass "report after freeing space"

for kind in thermal simulation; do
    if [[ $kind == thermal ]]; then args=("${thermal_args[@]}"); else args=("${simulate_args[@]}"); fi
    echo "== ${args[0]} --out into a full disk"
    dir="$disk/${args[0]}"
    for free in 0 65536; do
        context="${args[0]} --out with $free bytes free"
        leave_free $free
        run "${args[@]}" --out "$dir"
        expect_disk_full "$context"
        expect_no_temporaries "$dir" "$context"
        expect_same_files "$dir" "$work/ref-${args[0]}" "$kind" some "$context"
        expect_unrecorded "$dir" "$kind" "$context"
        expect_old_untouched "$context"
        pass "$free bytes free: exit 1, one line, no temporary file, nothing recorded"
    done
    rm -f "$disk/filler"
    run "${args[@]}" --out "$dir"
    [[ $rc == 0 ]] || fail "${args[0]} --out after freeing space: exit $rc: $stderr"
    expect_same_files "$dir" "$work/ref-${args[0]}" "$kind" all "${args[0]} after freeing space"
    expect_no_temporaries "$dir" "${args[0]} after freeing space"
    pass "after freeing space: the same files as the run elsewhere"
done

echo "== no inode left: the output directory cannot be created"
inodes="$work/inodes"
mkdir "$inodes"
mount -t tmpfs -o size=1m,nr_inodes=16,mode=0755 judder-faults-inodes "$inodes" || fail "cannot mount a tmpfs on $inodes"
for i in $(seq 1 16); do touch "$inodes/f$i" 2>/dev/null || break; done
mkdir "$inodes/probe" 2>/dev/null && fail "the inode-limited tmpfs still has inodes"
for args in "sweep $sweep --quiet" "${thermal_args[*]}" "${simulate_args[*]}"; do
    read -ra argv <<<"$args"
    run "${argv[@]}" --out "$inodes/out"
    expect_disk_full "${argv[0]} --out into a directory that cannot be created"
    pass "${argv[0]}: exit 1, one line (${stderr#judder: error: })"
done
umount "$inodes"

echo "faults.sh: PASS ($checks checks, $((SECONDS - started)) s)"
