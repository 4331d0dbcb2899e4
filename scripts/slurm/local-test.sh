#!/usr/bin/env bash
# local-test.sh - end-to-end test of scripts/slurm/ on a throwaway one-node
# Slurm cluster on 127.0.0.1 (Debian/Ubuntu packages slurm-wlm and munge,
# installed with apt-get if missing). Run as root:   sudo scripts/slurm/local-test.sh
#
# 1. starts munged (unless one already answers), slurmctld and slurmd with a
#    private configuration (SLURM_CONF in the work directory, own ports, own
#    state and spool directories: a system Slurm, if any, is left alone);
# 2. computes a small parameter study (2 x 2 sets) unsharded (the reference),
#    then through scripts/slurm/submit.sh as 4 array shards + the dependent
#    merge job;
# 3. waits for both jobs (bounded), checks that every shard task and the merge
#    ran and succeeded, and that the merged directory holds exactly the
#    reference's files (study.json, study.csv, worst.csv, every
#    sets/NNNN/{roots.csv,bands.json,...}) byte for byte, but summary.json
#    without its "run" object and manifest.json without summary.json's entry;
# 4. stops the daemons it started (on failure too), printing the logs' tails
#    on failure. Prints one PASS or FAIL line.
# Exit status: 0 PASS, 1 FAIL, 2 cannot run (not root). Safe to run again.
#
# Environment:
#   JUDDER                     judder binary to test. Default: build it with
#                              'cargo build --release -p judder' in the repository
#                              and use target/release/judder.
#   JUDDER_SLURM_TEST_DIR      work directory: configuration, state, logs, results
#                              (default: ${TMPDIR:-/tmp}/judder-slurm-test)
#   JUDDER_SLURM_TEST_TIMEOUT  upper bound in seconds of every wait (default 180)
#   JUDDER_SLURM_TEST_PORT     slurmctld port; slurmd uses the next one (default 16817)
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/../.." && pwd)
W=$(realpath -m -- "${JUDDER_SLURM_TEST_DIR:-${TMPDIR:-/tmp}/judder-slurm-test}")
T=${JUDDER_SLURM_TEST_TIMEOUT:-180}
PORT=${JUDDER_SLURM_TEST_PORT:-16817}
SHARDS=4
CONF=$W/slurm.conf
OUT=$W/out
REF=$W/ref
SWEEP=$W/slurm-test.json

log() { echo "[local-test $(date +%T)] $*" >&2; }
REASON=
fail() { REASON=$*; exit 1; }

if [ "$(id -u)" != 0 ]; then
    echo "local-test: FAIL: must run as root (e.g. sudo $0)" >&2
    exit 2
fi
[[ $T =~ ^[1-9][0-9]*$ ]] || { echo "local-test: FAIL: JUDDER_SLURM_TEST_TIMEOUT must be a positive integer" >&2; exit 2; }
[[ $PORT =~ ^[1-9][0-9]*$ ]] || { echo "local-test: FAIL: JUDDER_SLURM_TEST_PORT must be a positive integer" >&2; exit 2; }

# Nothing from an enclosing job or the caller's Slurm defaults may leak in: a
# stray SLURM_ARRAY_TASK_ID would shard the reference run, SBATCH_PARTITION
# would name a partition this cluster lacks, SLURM_CONF another cluster.
while read -r v; do unset "$v"; done < <(compgen -e | grep -E '^(SLURM|SBATCH|SQUEUE|SCONTROL)_' || true)
export SLURM_CONF=$CONF

# ---------------------------------------------------------------- daemons
pidfile() { echo "$W/pids/$1.pid"; }
# The PID of daemon $1 if this script started it and it still runs, else fails.
our_pid() {
    local p
    p=$(cat "$(pidfile "$1")" 2>/dev/null) || return 1
    [[ $p =~ ^[0-9]+$ ]] && [ "$(cat "/proc/$p/comm" 2>/dev/null)" = "$1" ] && echo "$p"
}
wait_gone() { timeout "$2" tail --pid="$1" -f /dev/null 2>/dev/null; }

# Stop what this script (this run or an earlier, interrupted one) started, and only that.
teardown() {
    local d p ids
    if our_pid slurmctld >/dev/null && [ -f "$CONF" ]; then
        # Cancel leftover jobs first: their slurmstepd outlives slurmd. Every
        # job of this private cluster is ours.
        mapfile -t ids < <(timeout 20 squeue -h -o %i 2>/dev/null || true)
        if [ "${#ids[@]}" -gt 0 ]; then
            timeout 20 scancel "${ids[@]}" 2>/dev/null || true
            # shellcheck disable=SC2016 # expanded by the inner bash
            timeout 60 bash -c 'while [ -n "$(squeue -h -o %i 2>/dev/null)" ]; do sleep 1; done' ||
                log "jobs still not drained after 60 s"
        fi
        timeout 20 scontrol shutdown >/dev/null 2>&1 || true
    fi
    for d in slurmctld slurmd munged; do
        p=$(our_pid "$d") || { rm -f "$(pidfile "$d")"; continue; }
        [ "$d" = munged ] && kill "$p" 2>/dev/null
        if ! wait_gone "$p" 30; then
            log "killing $d ($p)"
            kill "$p" 2>/dev/null || true
            wait_gone "$p" 15 || kill -9 "$p" 2>/dev/null || true
            wait_gone "$p" 15 || log "$d ($p) did not exit"
        fi
        rm -f "$(pidfile "$d")"
    done
}

install_packages() {
    local c missing=() pkgs=()
    for c in slurmctld slurmd sbatch squeue scontrol scancel sinfo munged munge unmunge mungekey; do
        command -v "$c" >/dev/null || missing+=("$c")
    done
    [ "${#missing[@]}" -eq 0 ] || pkgs+=(slurm-wlm munge)
    command -v python3 >/dev/null || pkgs+=(python3)
    [ "${#pkgs[@]}" -eq 0 ] && return
    log "installing ${pkgs[*]} with apt-get (missing: ${missing[*]:-} ${pkgs[*]})"
    timeout 600 apt-get update -qq || fail "apt-get update failed"
    DEBIAN_FRONTEND=noninteractive timeout 900 apt-get install -y -qq --no-install-recommends "${pkgs[@]}" \
        >/dev/null || fail "apt-get install ${pkgs[*]} failed"
}

start_munge() {
    if munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
        log "munged already answers; using it (and leaving it running)"
        return
    fi
    [ -s /etc/munge/munge.key ] || mungekey -c || fail "mungekey -c failed"
    chown munge:munge /etc/munge /etc/munge/munge.key
    chmod 700 /etc/munge
    chmod 400 /etc/munge/munge.key
    install -d -o munge -g munge -m 0755 /run/munge /var/lib/munge /var/log/munge
    rm -f /run/munge/munged.pid /run/munge/munge.socket.2*   # stale: nothing answers on them
    timeout 30 runuser -u munge -- munged || fail "munged did not start"
    cp /run/munge/munged.pid "$(pidfile munged)" || fail "munged wrote no /run/munge/munged.pid"
    munge -n | unmunge >/dev/null || fail "munge self-test failed"
}

write_conf() {
    local hw mem
    hw=$(slurmd -C | head -n 1) # NodeName=<host> CPUs=.. Boards=.. ... RealMemory=<MB>
    [[ $hw == NodeName=*RealMemory=* ]] || fail "unexpected 'slurmd -C' output: $hw"
    mem=${hw##*RealMemory=}
    hw=${hw% RealMemory=*}
    NODE=${hw%% *}
    NODE=${NODE#NodeName=}
    NODE_CPUS=$(sed -n 's/.* CPUs=\([0-9][0-9]*\).*/\1/p' <<<"$hw")
    cat >"$CONF" <<EOF
# written by judder's scripts/slurm/local-test.sh; removed by nothing, rewritten by every run
ClusterName=judder-test
SlurmctldHost=localhost
SlurmctldPort=$PORT
SlurmdPort=$((PORT + 1))
SlurmUser=root
AuthType=auth/munge
StateSaveLocation=$W/state
SlurmdSpoolDir=$W/spool
SlurmctldPidFile=$(pidfile slurmctld)
SlurmdPidFile=$(pidfile slurmd)
SlurmctldLogFile=$W/log/slurmctld.log
SlurmdLogFile=$W/log/slurmd.log
# proctrack/cgroup makes jobs silently never run (reported COMPLETED, exit 0) here
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
MailProg=/bin/true
MinJobAge=3600
# start array tasks and the dependent job at once, not every 3 s
SchedulerParameters=batch_sched_delay=0,sched_min_interval=0
$hw RealMemory=$((mem * 9 / 10)) NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
}

# Start daemon $1 (arguments follow) and wait for its pid file.
start_daemon() {
    local d=$1
    shift
    "$@" || fail "$d did not start"
    # shellcheck disable=SC2016 # expanded by the inner bash
    timeout 30 bash -c 'until [ -s "$1" ]; do sleep 0.2; done' _ "$(pidfile "$d")" ||
        fail "$d wrote no pid file"
    our_pid "$d" >/dev/null || fail "$d exited right after starting"
}

up() {
    mkdir -p "$W"/{pids,log,state,spool}
    rm -rf "${W:?}"/state/* "${W:?}"/spool/* "${W:?}"/log/*
    start_munge
    write_conf
    start_daemon slurmctld slurmctld -f "$CONF"
    start_daemon slurmd slurmd -f "$CONF" -N "$NODE"
    timeout "$T" bash -c 'until sinfo -h -N -o %T 2>/dev/null | grep -qx idle; do sleep 0.5; done' ||
        fail "node $NODE not idle after $T s: $(sinfo -h -N -o '%N %T %E' 2>&1)"
    log "up: node $NODE idle ($(sinfo -V))"
}

# ---------------------------------------------------------------- the test
# scontrol's one-line records of a job (every task of an array).
records() { scontrol -o show job "$1" 2>/dev/null || true; }
field() {
    local re="(^| )$1=([^ ]*)"
    if [[ $2 =~ $re ]]; then echo "${BASH_REMATCH[2]}"; fi
}
TERMINAL='^(COMPLETED|FAILED|CANCELLED|TIMEOUT|NODE_FAIL|OUT_OF_MEMORY|BOOT_FAIL|DEADLINE|PREEMPTED)$'
all_done() {
    local r s n=0
    while read -r r; do
        [ -n "$r" ] || continue
        s=$(field JobState "$r")
        [[ $s =~ $TERMINAL ]] || return 1
        n=$((n + 1))
    done <<<"$(records "$1")"
    [ "$n" -gt 0 ]
}

# Each record of job $2 must be COMPLETED with exit 0 and the time limit
# given to submit.sh; appends its array task ids to TASKS, and keeps the
# latest EndTime in LAST_END and the earliest StartTime in FIRST_START.
TASKS='' LAST_END='' FIRST_START=''
check_job() {
    local what=$1 id=$2 r s e l t
    while read -r r; do
        [ -n "$r" ] || continue
        s=$(field JobState "$r") e=$(field ExitCode "$r") l=$(field TimeLimit "$r") t=$(field ArrayTaskId "$r")
        [[ $s == COMPLETED && $e == 0:0 ]] ||
            fail "$what job $id${t:+ task $t (job $(field JobId "$r"))}: $s, exit $e ($(field Reason "$r"))"
        [ "$l" = 00:05:00 ] || fail "$what job $id: time limit $l, not the --time=5 given to submit.sh"
        TASKS+="$t "
        s=$(field StartTime "$r") e=$(field EndTime "$r") # ISO 8601: compare as strings
        if [[ -z $FIRST_START || $s < $FIRST_START ]]; then FIRST_START=$s; fi
        if [[ -z $LAST_END || $e > $LAST_END ]]; then LAST_END=$e; fi
    done <<<"$(records "$id")"
}

# The merged tree $2 must hold exactly the files of the reference tree $1
# (but the lock, the shards and the Slurm logs), byte for byte; summary.json
# without its "run" object, manifest.json without summary.json's entries.
compare_trees() {
    python3 - "$1" "$2" <<'PY'
import difflib, json, os, sys

ref_root, got_root = sys.argv[1], sys.argv[2]
SKIP = {".lock", "shards", "slurm", ".partial"}

def files(root):
    out = set()
    for d, dirs, names in os.walk(root):
        dirs[:] = [x for x in dirs if x not in SKIP]
        out.update(os.path.relpath(os.path.join(d, n), root) for n in names if n not in SKIP)
    return out

def normalised(path):
    with open(path, encoding="utf-8") as f:
        doc = json.load(f)
    name = os.path.basename(path)
    if name == "summary.json":
        if not isinstance(doc, dict) or "run" not in doc:
            sys.exit(f"{path}: no top-level \"run\" object")
        del doc["run"]
    if name == "manifest.json":
        for run in doc.get("runs", {}).values():
            run["files"] = [f for f in run["files"] if f["name"] != "summary.json"]
    return json.dumps(doc, indent=2, ensure_ascii=False).splitlines()  # keeps the key order

ref, got = files(ref_root), files(got_root)
if ref != got:
    sys.exit(f"different files: only in the reference {sorted(ref - got)}, only merged {sorted(got - ref)}")
if not any(n.endswith("roots.csv") for n in ref) or "study.json" not in ref:
    sys.exit(f"the reference holds no study: {sorted(ref)}")
for name in sorted(ref):
    a, b = os.path.join(ref_root, name), os.path.join(got_root, name)
    if os.path.basename(name) in ("summary.json", "manifest.json"):
        x, y = normalised(a), normalised(b)
        if x != y:
            print("\n".join(list(difflib.unified_diff(x, y, "reference", "merged", lineterm=""))[:40]))
            sys.exit(f"{name} differs (beyond summary.json's run)")
    else:
        with open(a, "rb") as f, open(b, "rb") as g:
            if f.read() != g.read():
                sys.exit(f"{name} differs")
print(f"{len(ref)} files equal")
PY
}

run_test() {
    local reply array_id merge_id tasks i f opts=(--time=5 --mem=500M)
    # sweep-array.sbatch asks for 2 CPUs per shard; a 1-CPU machine has fewer
    [ "${NODE_CPUS:-1}" -ge 2 ] || opts+=(--cpus-per-task=1)
    rm -rf "$OUT" "$REF"
    # 2 x 2 parameter sets x 501 speeds x 3 hot-spot numbers: 32 units, 8 per shard.
    cat >"$SWEEP" <<'EOF'
{"name": "slurm-test", "speed_hz": {"from": 39.0, "to": 44.0, "step": 0.01}, "hot_spots": {"from": 9, "to": 11},
 "vary": [{"param": "mechanical.ki", "values": [5e6, 8e6]},
          {"param": ["mechanical.ci", "mechanical.co"], "values": [30, 60]}]}
EOF
    "$JUDDER" sweep "$SWEEP" --out "$REF" --quiet || fail "reference run '$JUDDER sweep $SWEEP --out $REF' failed"
    for f in study.json study.csv worst.csv sets/0003/roots.csv sets/0003/summary.json; do
        [ -s "$REF/$f" ] || fail "reference run wrote no $REF/$f"
    done

    reply=$(JUDDER=$JUDDER JUDDER_OUT=$OUT "$here/submit.sh" "$SWEEP" "$SHARDS" "${opts[@]}") ||
        fail "submit.sh failed (exit $?)${reply:+: $reply}"
    array_id=$(sed -n 's/^array \([0-9][0-9]*\)$/\1/p' <<<"$reply")
    merge_id=$(sed -n 's/^merge \([0-9][0-9]*\)$/\1/p' <<<"$reply")
    [[ -n $array_id && -n $merge_id ]] || fail "submit.sh printed no 'array <id>' and 'merge <id>' lines: $reply"
    ARRAY_ID=$array_id MERGE_ID=$merge_id
    log "submitted: array job $array_id ($SHARDS shards), merge job $merge_id (afterok)"

    local deadline=$((SECONDS + T))
    until all_done "$array_id" && all_done "$merge_id"; do
        [ "$SECONDS" -lt "$deadline" ] || fail "jobs not finished after $T s"
        sleep 0.5
    done

    # Return codes alone prove nothing (a job that never ran can be reported
    # COMPLETED, exit 0): check states, then what each job wrote.
    TASKS='' LAST_END='' FIRST_START=''
    check_job array "$array_id"
    tasks=$(tr ' ' '\n' <<<"$TASKS" | sed '/^$/d' | sort -n | tr '\n' ' ')
    [ "$tasks" = "$(seq -s ' ' 0 $((SHARDS - 1))) " ] || fail "array job $array_id ran tasks '$tasks', not 0..$((SHARDS - 1))"
    local shards_end=$LAST_END
    FIRST_START=''
    check_job merge "$merge_id"
    [[ ! $FIRST_START < $shards_end ]] ||
        fail "merge job started at $FIRST_START, before the last shard ended ($shards_end): no afterok dependency"
    for ((i = 0; i < SHARDS; i++)); do
        f=$OUT/slurm/sweep-${array_id}_$i.out
        grep -q "^judder sweep: array job $array_id task $i (min 0, step 1, count $SHARDS)" "$f" 2>/dev/null ||
            fail "shard $i did not run sweep-array.sbatch (log $f)"
    done
    f=$OUT/slurm/merge-$merge_id.out
    grep -q "^judder merge: job $merge_id " "$f" 2>/dev/null || fail "the merge job did not run merge.sbatch (log $f)"

    for ((i = 0; i < SHARDS; i++)); do
        grep -q '"complete": true' "$OUT/shards/$i/shard.json" 2>/dev/null || fail "shard $i is not complete"
    done
    compare_trees "$REF" "$OUT" >&2 || fail "the merged study differs from the unsharded run"
}

# ---------------------------------------------------------------- report, cleanup
ARRAY_ID='' MERGE_ID=''
diagnostics() {
    local f id r k
    {
        for id in $ARRAY_ID $MERGE_ID; do
            echo "== scontrol show job $id"
            while read -r r; do
                [ -n "$r" ] || continue
                for k in JobId ArrayTaskId JobName JobState Reason ExitCode TimeLimit RunTime; do
                    printf '%s=%s ' "$k" "$(field "$k" "$r")"
                done
                echo
            done <<<"$(records "$id")"
        done
        for f in "$W"/log/*.log "$OUT"/slurm/*.out; do
            [ -f "$f" ] || continue
            echo "== $f (tail)"
            tail -n 15 "$f"
        done
    } >&2 2>/dev/null || true
}

on_exit() {
    local rc=$?
    trap - EXIT INT TERM HUP
    set +e
    if [ "$rc" -ne 0 ]; then
        diagnostics
    fi
    teardown
    if [ "$rc" -eq 0 ]; then
        echo "local-test: PASS: $SHARDS shards + merge through submit.sh equal the unsharded study (every file; summary.json without run) in ${SECONDS}s"
    else
        echo "local-test: FAIL: ${REASON:-exit status $rc} (work directory $W)"
    fi
    exit "$rc"
}
trap on_exit EXIT
trap 'REASON="interrupted"; exit 1' INT TERM HUP

mkdir -p "$W/pids"
teardown # whatever an earlier, interrupted run left running
install_packages

if [ -z "${JUDDER:-}" ]; then
    command -v cargo >/dev/null || fail "cargo not found: set JUDDER to a judder binary, or install Rust"
    log "building judder: cargo build --release -p judder"
    (cd "$repo" && cargo build --release -q -p judder) || fail "cargo build --release -p judder failed"
    JUDDER=$repo/target/release/judder
fi
JUDDER=$(realpath -m -s -- "$JUDDER")
[ -x "$JUDDER" ] || fail "JUDDER=$JUDDER is not an executable file"

up
run_test
