#!/usr/bin/env bash
# Fuzzes judder's parsers with cargo-fuzz (libFuzzer) on the stable toolchain.
#
#   scripts/fuzz.sh TARGET SECONDS   run one target for SECONDS
#   scripts/fuzz.sh all SECONDS      run every target in turn, SECONDS each
#   scripts/fuzz.sh cmin TARGET|all  minimise fuzz/corpus/TARGET (with what past runs found)
#   scripts/fuzz.sh list             the targets
#
# Exits non-zero on a finding (panic, failed check, timeout, out-of-memory,
# overflow: targets build with debug assertions and overflow checks) and
# prints where the crashing input is (fuzz/artifacts/TARGET/) with the
# commands that reproduce and minimise it. Installs cargo-fuzz from
# crates.io when it is missing (`cargo install`, about 1.5 min on 2 cores);
# the first build of the fuzz crate takes 5-8 min, later ones seconds.
#
# The targets (fuzz/fuzz_targets/*.rs; each takes raw bytes, or, when the
# input starts with 0xFF, a document made by a structure-aware generator,
# fuzz/src/json.rs):
#   sweep_file   judder_sweep::parse_sweep, Plan::single, check_size: sweep
#                files, inline params, params_file relative to a base
#                directory holding good, malformed, oversized files
#   params_file  judder_io::document_from_json + resolve, and the written
#                document read back
#   setting      judder_io::parse_setting (--set KEY=VALUE), then
#                ParamKey::set_param / set_rate and a parameter document
#   results_dir  the files of sweep, thermal and simulate runs, recorded in
#                the manifest (finish_run) so the parsers are reached, read
#                by judder_charts::Results::load (plot, report),
#                verify_run + BandsFile::read (bands), Summary,
#                SimulationDoc and Manifest readers; the input is a
#                container of files (fuzz/src/container.rs)
#   manifest     manifest.json: Manifest::read, verify_run, begin_run,
#                finish_run
#   checkpoint   Store::load + Store::rows on DIR/.partial/unit-000000.ckpt
#                for two small plans (fixed and thermal rates)
#   report       what plot and report do with a directory that reads: every
#                chart (SVG, or PNG) and the HTML report (render_report);
#                the results_dir container
# Adding a target (e.g. study files): fuzz/fuzz_targets/NAME.rs, a [[bin]]
# in fuzz/Cargo.toml, seeds in fuzz/corpus/NAME/ (fuzz/examples/seeds.rs
# writes the current ones), NAME and its -max_len in TARGETS below.
#
# Environment: FUZZ_SANITIZER (none; address works too, ~2x slower),
# FUZZ_JOBS is not used: one fuzzer per call (the machine has 2 cores).
# Inputs found are kept in fuzz/target/work-corpus/TARGET (not committed);
# `cmin` folds them into fuzz/corpus/TARGET, keeping the minimised inputs
# of past findings (corpus/TARGET/regression-*) whatever their coverage.
set -euo pipefail

cd "$(dirname "$0")/../fuzz"

# target:max_len (bytes): room for the largest seed and for the size caps
# the parsers enforce (a --set value is refused past 256 bytes).
TARGETS=(
    sweep_file:16384
    params_file:8192
    setting:1024
    results_dir:65536
    manifest:8192
    checkpoint:16384
    report:65536
)

# Targets with an open finding outside the parsers (its minimised input in
# fuzz/findings/): `all` skips them, loudly, until the fix lands; run them
# by name. Remove the entry with the fix, and move the input into
# fuzz/corpus/TARGET/regression-*. An entry reads
#   [report]="fuzz/findings/report-1-NAME.txt: what fails, where"
# None is open (report finding 1, a chart overflow, was fixed in
# judder-charts: fuzz/corpus/report/regression-1-thin-column-y-overflow).
declare -A OPEN=()

SANITIZER="${FUZZ_SANITIZER:-none}"
# cargo-fuzz passes -Z flags; the stable compiler accepts them with this.
export RUSTC_BOOTSTRAP=1
export CARGO_TERM_COLOR=never

usage() {
    sed -n '2,7p' "$0" | sed 's/^# \{0,1\}//' >&2
    exit 2
}

names() {
    for t in "${TARGETS[@]}"; do echo "${t%%:*}"; done
}

max_len() {
    for t in "${TARGETS[@]}"; do
        if [ "${t%%:*}" = "$1" ]; then echo "${t##*:}"; return; fi
    done
    echo "unknown fuzz target '$1' (scripts/fuzz.sh list)" >&2
    exit 2
}

ensure_cargo_fuzz() {
    if ! cargo fuzz --version >/dev/null 2>&1; then
        echo "== installing cargo-fuzz (cargo install, about 1.5 min)"
        cargo install cargo-fuzz --version 0.13.2 --locked
    fi
}

# Scratch directories of fuzzer processes that are no longer running.
clean_scratch() {
    local dir pid
    for dir in /dev/shm/judder-fuzz-"$1"-* "${TMPDIR:-/tmp}"/judder-fuzz-"$1"-*; do
        [ -d "$dir" ] || continue
        pid="${dir##*-}"
        if ! kill -0 "$pid" 2>/dev/null; then rm -rf "$dir"; fi
    done
}

run_target() {
    local target="$1" seconds="$2" len work log artifacts before status
    len="$(max_len "$target")"
    work="target/work-corpus/$target"
    artifacts="artifacts/$target"
    log="target/logs/$target.log"
    mkdir -p "$work" "corpus/$target" "$artifacts" target/logs
    before="$(ls -A "$artifacts" | sort)"
    echo "== fuzz $target for ${seconds}s (log: fuzz/$log)"
    status=0
    cargo fuzz run --sanitizer "$SANITIZER" "$target" "$work" "corpus/$target" -- \
        -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len="$len" \
        -artifact_prefix="$artifacts/" -print_final_stats=1 \
        </dev/null >"$log" 2>&1 || status=$?
    clean_scratch "$target"
    local runs
    runs="$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | tail -1 | awk '{print $2}')"
    local found
    found="$(comm -13 <(echo "$before") <(ls -A "$artifacts" | sort) | sed '/^$/d')"
    if [ "$status" -ne 0 ] || [ -n "$found" ]; then
        echo "!! $target: FINDING (exit $status) after ${runs:-?} runs:"
        grep -m1 -A12 -E 'panicked at|ERROR: libFuzzer|==[0-9]+==ERROR|^error' "$log" ||
            grep -v -E '^#[0-9]+ +(NEW|REDUCE|pulse|INITED)' "$log" | tail -40
        if [ -n "$found" ]; then
            for f in $found; do
                echo "!! crashing input: fuzz/$artifacts/$f"
                echo "   reproduce: (cd fuzz && RUSTC_BOOTSTRAP=1 cargo fuzz run -s $SANITIZER $target $artifacts/$f)"
                echo "   minimise:  (cd fuzz && RUSTC_BOOTSTRAP=1 cargo fuzz tmin -s $SANITIZER $target $artifacts/$f)"
            done
        else
            echo "!! no crashing input was written (the build or the run failed): see fuzz/$log"
        fi
        return 1
    fi
    echo "   $target: ${runs:-?} runs, no finding"
}

minimise() {
    local target="$1" len merged
    len="$(max_len "$target")"
    merged="target/cmin/$target"
    rm -rf "$merged"
    mkdir -p "$merged" "target/work-corpus/$target"
    echo "== cmin $target"
    cargo fuzz run --sanitizer "$SANITIZER" "$target" "$merged" "corpus/$target" "target/work-corpus/$target" -- \
        -merge=1 -max_len="$len" -timeout=10 </dev/null >"target/logs/cmin-$target.log" 2>&1 || {
        tail -20 "target/logs/cmin-$target.log"
        return 1
    }
    clean_scratch "$target"
    # Minimised findings stay whatever their coverage (named regression-*).
    find "corpus/$target" -maxdepth 1 -name 'regression-*' -exec cp {} "$merged/" \;
    rm -rf "corpus/$target"
    mv "$merged" "corpus/$target"
    echo "   corpus/$target: $(ls "corpus/$target" | wc -l) inputs, $(du -sk "corpus/$target" | cut -f1) KB"
}

[ $# -ge 1 ] || usage
case "$1" in
    list)
        names
        ;;
    cmin)
        [ $# -eq 2 ] || usage
        ensure_cargo_fuzz
        mkdir -p target/logs
        if [ "$2" = all ]; then
            for t in $(names); do minimise "$t"; done
        else
            max_len "$2" >/dev/null
            minimise "$2"
        fi
        ;;
    *)
        [ $# -eq 2 ] || usage
        case "$2" in '' | *[!0-9]*) usage ;; esac
        ensure_cargo_fuzz
        if [ "$1" = all ]; then
            failed=()
            for t in $(names); do
                if [ -n "${OPEN[$t]:-}" ]; then
                    echo "!! skipping $t: open finding ${OPEN[$t]}"
                    continue
                fi
                run_target "$t" "$2" || failed+=("$t")
            done
            if [ ${#failed[@]} -gt 0 ]; then
                echo "!! findings in: ${failed[*]}"
                exit 1
            fi
            echo "== fuzz: every target ran ${2}s with no finding"
        else
            max_len "$1" >/dev/null
            run_target "$1" "$2"
        fi
        ;;
esac
