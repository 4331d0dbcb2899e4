//! Fault injection (issue 10): sweeps killed by SIGKILL or SIGINT at random
//! points (computing, writing roots.csv, after its rename) and resumed,
//! concurrent writers, injected write errors, orphan temporary files, and the
//! issue's reproducers. The full disk is `scripts/faults.sh`, which needs a
//! private mount namespace (root).
//!
//! What the manifest guarantees, and what every check here asserts: a reader
//! (`bands`, `plot`, `report`) exits 0 exactly when the directory's manifest
//! records a finished sweep whose files are whole, and then those files are
//! one run's; otherwise it exits 2 with one line naming the file.

mod common;

use common::{checkpoints, judder, ok, read, write};

use std::os::unix::fs::MetadataExt;
use std::os::unix::process::ExitStatusExt;
use std::path::Path;
use std::process::{Child, Command, ExitStatus, Output, Stdio};
use std::sync::{Mutex, MutexGuard, PoisonError};
use std::time::{Duration, Instant};

/// The kill-and-resume sweep: 4001 speeds × 12 hot-spot numbers, 63 units,
/// ~1.5 s on two cores; its merge writes a 10 MB roots.csv.
const LOOP: &str = r#"{"name": "faults-loop", "speed_hz": {"from": 20.0, "to": 60.0, "step": 0.01}, "hot_spots": {"from": 1, "to": 12}}"#;
/// Units of [`LOOP`] (64 speeds each).
const LOOP_UNITS: usize = 63;
/// A sweep of ~0.3 s.
const SWEEP_A: &str = r#"{"name": "sweep-a", "speed_hz": {"from": 20.0, "to": 30.0, "step": 0.01}, "hot_spots": {"from": 1, "to": 10}}"#;
/// A different sweep of ~0.6 s whose band analysis (between the rename of
/// roots.csv and the write of bands.json) takes ~0.3 s.
const SWEEP_B: &str = r#"{"name": "sweep-b", "speed_hz": {"from": 10.0, "to": 100.0, "step": 0.25}, "hot_spots": {"from": 1, "to": 30}}"#;
/// A sweep of two units, for the write errors.
const SMALL: &str = r#"{"name": "small", "speed_hz": {"from": 39.0, "to": 44.0, "step": 0.05}, "hot_spots": {"from": 9, "to": 11}}"#;

const POLL: Duration = Duration::from_micros(500);
/// Held by every test here: they time signals against a running sweep's
/// phases, and side by side on a small machine they would slow each other
/// unevenly (a reference run measured under load, then a run alone finishing
/// before its kill).
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

/// Waits for the other tests of this file to finish (a panicked test's lock
/// is taken all the same).
fn one_at_a_time() -> MutexGuard<'static, ()> {
    ONE_AT_A_TIME.lock().unwrap_or_else(PoisonError::into_inner)
}
/// No run of this file takes near this long; a watch that does is a hang.
const HANG: Duration = Duration::from_secs(120);

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

// ---------------------------------------------------------------- processes

/// Starts `judder args` with stdout discarded and stderr captured.
fn spawn(args: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_judder"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// How long a run took to its first checkpoint, and how long it ran on
/// after roots.csv appeared: its last steps (the other renames, the
/// manifest, removing the checkpoints; zero when it ended within one poll
/// of the rename).
struct RunTimes {
    first_checkpoint: Duration,
    after_roots: Duration,
}

/// Runs `judder args`, which must succeed writing into `dir` (fresh), and
/// returns its [`RunTimes`].
fn run_times(args: &[&str], dir: &Path) -> RunTimes {
    let started = Instant::now();
    let mut child = spawn(args);
    let mut first_checkpoint: Option<Duration> = None;
    let mut renamed_at: Option<Instant> = None;
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let stderr = child.wait_with_output().unwrap().stderr;
            assert!(status.success(), "{args:?}: {}", String::from_utf8_lossy(&stderr));
            let after_roots = renamed_at.map_or(Duration::ZERO, |t| t.elapsed());
            let first_checkpoint = first_checkpoint.unwrap_or(started.elapsed());
            return RunTimes { first_checkpoint, after_roots };
        }
        if first_checkpoint.is_none() && checkpoints(dir) > 0 {
            first_checkpoint = Some(started.elapsed());
        }
        if renamed_at.is_none() && dir.join("roots.csv").exists() {
            renamed_at = Some(Instant::now());
        }
        assert!(started.elapsed() < HANG, "{args:?} did not finish");
        std::thread::sleep(POLL);
    }
}

/// How a run is stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Signal {
    /// SIGKILL (`Child::kill`).
    Kill,
    /// SIGINT (`kill -INT PID`).
    Interrupt,
}

impl Signal {
    fn number(self) -> i32 {
        match self {
            Signal::Kill => 9,
            Signal::Interrupt => 2,
        }
    }

    /// Sends the signal. The child is not reaped before (no `try_wait` has
    /// seen it exit), so its pid cannot have been reused.
    fn send(self, child: &mut Child) {
        match self {
            // Ok also when the child has exited but is not reaped yet.
            Signal::Kill => child.kill().unwrap(),
            Signal::Interrupt => {
                assert!(
                    !interrupt_ignored(),
                    "SIGINT is ignored in this process, and so in the sweeps it starts (a \
                     non-interactive shell ignores it in commands it puts in the background): \
                     run the tests where SIGINT is delivered"
                );
                let status = Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
                assert!(status.success(), "kill -INT {}", child.id());
            }
        }
    }
}

/// Whether this process ignores SIGINT (bit 1 of the SigIgn mask in
/// /proc/self/status): its children inherit that across exec, and a sweep
/// sent SIGINT would then run on to the end.
fn interrupt_ignored() -> bool {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    let mask = status.lines().find_map(|line| line.strip_prefix("SigIgn:")).map(str::trim);
    mask.and_then(|hex| u64::from_str_radix(hex, 16).ok()).is_some_and(|mask| mask & (1 << 1) != 0)
}

/// Asserts that a stopped run either finished (exit 0) or died of `signal`,
/// and never panicked. Returns whether it finished.
fn finished_or_killed(output: &Output, signal: Signal, context: &str) -> bool {
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!stderr.contains("panicked"), "{context}: {stderr}");
    if output.status.success() {
        return true;
    }
    assert_eq!(output.status.signal(), Some(signal.number()), "{context}: {:?} {stderr}", output.status);
    false
}

/// Asserts exit code 2, one line on stderr naming `needle`, no panic.
fn assert_refused(output: &Output, needle: &str, context: &str) {
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{context}: {stderr}");
    assert!(stderr.contains(needle), "{context}: {stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "{context}: one line: {stderr}");
    assert!(!stderr.contains("panicked"), "{context}: {stderr}");
}

/// Asserts exit code 1 (a failure while running), one line on stderr
/// naming `needle`, no panic.
fn assert_runtime_failure(output: &Output, needle: &str, context: &str) {
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{context}: {stderr}");
    assert!(stderr.contains(needle), "{context}: {stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "{context}: one line: {stderr}");
    assert!(!stderr.contains("panicked"), "{context}: {stderr}");
}

/// The pid of a process that has exited (for temporary files as a killed
/// run leaves them).
fn dead_pid() -> u32 {
    let mut child = Command::new("true").spawn().unwrap();
    let pid = child.id();
    child.wait().unwrap();
    pid
}

// ---------------------------------------------------------------- directories

/// The files in `dir/.partial`.
fn store_files(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir.join(".partial"))
        .map(|entries| {
            entries.filter_map(Result::ok).map(|e| e.file_name().to_string_lossy().into_owned()).collect()
        })
        .unwrap_or_default()
}

/// The names and bytes of the files directly in `dir` but its lock file.
fn top_files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(Result::ok)
        .filter(|e| e.file_type().unwrap().is_file() && e.file_name() != ".lock")
        .map(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            let bytes = read_bytes(dir, &name);
            (name, bytes)
        })
        .collect();
    files.sort();
    files
}

/// Temporary files (`.NAME.tmp-PID`) in `dir`, `dir/.partial` and
/// `dir/charts`, as paths relative to `dir`.
fn temporaries(dir: &Path) -> Vec<String> {
    let mut found = Vec::new();
    for sub in ["", ".partial", "charts"] {
        let Ok(entries) = std::fs::read_dir(dir.join(sub)) else { continue };
        for entry in entries.filter_map(Result::ok) {
            let name = entry.file_name().to_string_lossy().into_owned();
            if name.starts_with('.') && name.contains(".tmp-") {
                found.push(if sub.is_empty() { name } else { format!("{sub}/{name}") });
            }
        }
    }
    found.sort();
    found
}

/// The pid a temporary file name carries.
fn temporary_pid(name: &str) -> u32 {
    name.rsplit(".tmp-").next().and_then(|pid| pid.parse().ok()).unwrap_or_else(|| panic!("{name}"))
}

/// The inode of `dir/name`, if it exists (a rename into place changes it).
fn inode(dir: &Path, name: &str) -> Option<u64> {
    std::fs::metadata(dir.join(name)).ok().map(|m| m.ino())
}

/// The sweep entry of `dir/manifest.json`, if any. The manifest is written
/// atomically, so it is always whole JSON.
fn sweep_entry(dir: &Path) -> Option<serde_json::Value> {
    let text = std::fs::read_to_string(dir.join("manifest.json")).ok()?;
    let manifest: serde_json::Value = serde_json::from_str(&text)
        .unwrap_or_else(|e| panic!("manifest.json is not whole JSON ({e}): {text}"));
    manifest["runs"].get("sweep").cloned()
}

/// summary.json without its `run` object (the only part that differs
/// between runs of one sweep).
fn without_run(summary: &str) -> String {
    let mut kept = String::new();
    let mut skipping = false;
    let mut found = false;
    for line in summary.lines() {
        if line == "  \"run\": {" {
            skipping = true;
            found = true;
        } else if skipping {
            skipping = !line.starts_with("  }");
        } else {
            kept.push_str(line);
            kept.push('\n');
        }
    }
    assert!(found && !skipping, "summary.json has no top-level run object: {summary}");
    kept
}

fn read_bytes(dir: &Path, name: &str) -> Vec<u8> {
    std::fs::read(dir.join(name)).unwrap_or_else(|e| panic!("{}: {e}", dir.join(name).display()))
}

/// The files of a finished sweep, to compare other directories with: every
/// file its manifest records (roots.csv, bands.json, summary.json and what
/// else the sweep writes).
struct Finished {
    /// Name and bytes of each recorded file; summary.json without `run`.
    files: Vec<(String, Vec<u8>)>,
    /// `judder bands DIR` of it.
    table: String,
}

/// The recorded files of `dir`'s sweep (name, bytes; summary.json without
/// its `run` object).
fn recorded_files(dir: &Path, context: &str) -> Vec<(String, Vec<u8>)> {
    let entry = sweep_entry(dir).unwrap_or_else(|| panic!("{context}: no sweep in the manifest"));
    let mut files = Vec::new();
    for file in entry["files"].as_array().unwrap() {
        let name = file["name"].as_str().unwrap().to_owned();
        let bytes = read_bytes(dir, &name);
        assert_eq!(file["bytes"].as_u64(), Some(bytes.len() as u64), "{context}: {name}");
        let bytes = if name == "summary.json" {
            without_run(std::str::from_utf8(&bytes).unwrap()).into_bytes()
        } else {
            bytes
        };
        files.push((name, bytes));
    }
    files
}

impl Finished {
    fn read(dir: &Path) -> Self {
        let files = recorded_files(dir, &dir.display().to_string());
        let names: Vec<&str> = files.iter().map(|(n, _)| n.as_str()).collect();
        for name in ["roots.csv", "bands.json", "summary.json"] {
            assert!(names.contains(&name), "{name} is not recorded: {names:?}");
        }
        Self { files, table: ok(&["bands", s(dir)]) }
    }

    /// The recorded bytes of `name`.
    fn bytes(&self, name: &str) -> &[u8] {
        &self.files.iter().find(|(n, _)| n == name).unwrap().1
    }

    /// Asserts that `dir` holds the same results, byte for byte (summary.json
    /// without `run`), each recorded in its manifest with its length.
    fn assert_same(&self, dir: &Path, context: &str) {
        let files = recorded_files(dir, context);
        let names = |f: &[(String, Vec<u8>)]| f.iter().map(|(n, _)| n.clone()).collect::<Vec<_>>();
        assert_eq!(names(&files), names(&self.files), "{context}: the recorded files");
        for ((name, bytes), (_, expected)) in files.iter().zip(&self.files) {
            assert!(bytes == expected, "{context}: {name} differs");
        }
    }
}

/// `judder bands DIR`: Ok(stdout) on exit 0; Err(stderr) on exit 2, which
/// must be one line naming manifest.json or bands.json. Nothing else.
fn bands(dir: &Path) -> Result<String, String> {
    let out = judder(&["bands", s(dir)]);
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!stderr.contains("panicked"), "{stderr}");
    match out.status.code() {
        Some(0) => Ok(String::from_utf8_lossy(&out.stdout).into_owned()),
        Some(2) => {
            assert_eq!(stderr.trim_end().lines().count(), 1, "one line: {stderr}");
            assert!(stderr.contains("manifest.json") || stderr.contains("bands.json"), "{stderr}");
            assert!(out.stdout.is_empty());
            Err(stderr)
        }
        other => panic!("judder bands exited {other:?}: {stderr}"),
    }
}

// ---------------------------------------------------------------- kill points

/// A fixed-seed generator (SplitMix64): the kill points are the same on
/// every run of the test.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in 0..n.
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }

    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Where a run is stopped.
#[derive(Debug, Clone, Copy)]
enum Target {
    /// This long after the start (checkpoints being loaded or computed).
    After(Duration),
    /// Once this many more checkpoints exist; with `restart`, once the old
    /// ones are gone and this many new ones exist.
    Units {
        /// New checkpoints.
        more: usize,
        /// The run discards the old checkpoints first (`--restart`).
        restart: bool,
    },
    /// This long after roots.csv's temporary file appeared (the merge
    /// starts with the grid: the units are merged as they come in order).
    WritingRoots(Duration),
    /// This long after the grid was done: `units` checkpoints and
    /// roots.csv's temporary file there (the merge of the units not merged
    /// during the grid, then the band analysis).
    Merging { units: usize, after: Duration },
    /// This long after roots.csv was renamed into place (the other
    /// renames, the manifest, removing the checkpoints; the band analysis
    /// comes before).
    AfterRoots(Duration),
}

/// What was seen of a run until its target.
struct Watch {
    /// The run ended before its target.
    exited: Option<ExitStatus>,
    /// Its merge began: its roots.csv temporary file was seen.
    merge_seen: bool,
    /// The checkpoints it started with were seen discarded (`--restart`).
    cleared: bool,
}

/// Polls `child` (writing into `dir`, which held `before` checkpoints)
/// until `target`.
fn watch(child: &mut Child, dir: &Path, before: usize, target: Target) -> Watch {
    let started = Instant::now();
    let roots_tmp = dir.join(format!(".roots.csv.tmp-{}", child.id()));
    let roots_inode = inode(dir, "roots.csv");
    let mut merge_at: Option<Instant> = None;
    let mut renamed_at: Option<Instant> = None;
    let mut merging_at: Option<Instant> = None;
    let mut cleared = false;
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            return Watch { exited: Some(status), merge_seen: merge_at.is_some(), cleared };
        }
        let count = checkpoints(dir);
        cleared |= count < before;
        if merge_at.is_none() && roots_tmp.exists() {
            merge_at = Some(Instant::now());
        }
        if merge_at.is_some() && renamed_at.is_none() && inode(dir, "roots.csv") != roots_inode {
            renamed_at = Some(Instant::now());
        }
        if let Target::Merging { units, .. } = target
            && merging_at.is_none()
            && merge_at.is_some()
            && count >= units
        {
            merging_at = Some(Instant::now());
        }
        let due = match target {
            Target::After(d) => started.elapsed() >= d,
            Target::Units { more, restart: false } => renamed_at.is_some() || count >= before + more,
            Target::Units { more, restart: true } => renamed_at.is_some() || (cleared && count >= more),
            Target::WritingRoots(d) => merge_at.is_some_and(|t| t.elapsed() >= d),
            Target::AfterRoots(d) => renamed_at.is_some_and(|t| t.elapsed() >= d),
            Target::Merging { after, .. } => {
                renamed_at.is_some() || merging_at.is_some_and(|t| t.elapsed() >= after)
            }
        };
        if due {
            return Watch { exited: None, merge_seen: merge_at.is_some(), cleared };
        }
        assert!(started.elapsed() < HANG, "the run did not reach {target:?}");
        std::thread::sleep(POLL);
    }
}

/// Where a stopped run was, judged from the directory afterwards.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Landed {
    /// Before its first new checkpoint (starting, loading checkpoints).
    Early,
    /// Computing units.
    Computing,
    /// Merging after the grid: every checkpoint there, roots.csv's
    /// temporary file left behind.
    WritingRoots,
    /// After roots.csv's rename, before the run finished.
    AfterRoots,
    /// It finished before the signal.
    Finished,
}

/// The kill-and-resume loop: 24 runs, each fresh, resumed or restarted,
/// stopped by SIGKILL or SIGINT (alternating) at a point drawn from a
/// fixed-seed generator, in turn: early (before the reference run's first
/// checkpoint), after a random number of new checkpoints, in the merge
/// after the grid, after roots.csv's rename (band analysis, the other
/// files, the manifest). Half-way the run is
/// finished, so that the second half stops fresh runs over a finished
/// directory. After every stop: `bands` exits 0 exactly when the manifest
/// records a finished sweep, and then every recorded file is the
/// reference's; a run stopped while writing roots.csv, or before anything
/// finished, leaves a directory `bands` refuses; temporary files of earlier
/// runs are gone once a later run got going; a plain rerun over checkpoints
/// is refused. Finally `--resume` ends with the reference's bytes, no
/// temporary file and no checkpoint.
#[test]
fn kill_and_resume_loop_ends_with_the_reference_bytes() {
    let _alone = one_at_a_time();
    let tmp = tempfile::tempdir().unwrap();
    let sweep = write(tmp.path(), "loop.json", LOOP);
    let reference_dir = tmp.path().join("reference");
    let times = run_times(&["sweep", &sweep, "--out", s(&reference_dir), "--quiet"], &reference_dir);
    let reference = Finished::read(&reference_dir);
    let summary: serde_json::Value = serde_json::from_str(&read(&reference_dir, "summary.json")).unwrap();
    let write_s = common::number(&summary, "/run/write_s");
    let bands_s = common::number(&summary, "/run/bands_s");

    let out = tmp.path().join("out");
    let mut rng = Rng(0x1d_0010_f417);
    // Whether `out` holds a finished, recorded run (the test's own account).
    let mut finished = false;
    let mut landed = Vec::new();
    let mut refusals = 0;
    for i in 0..24 {
        if i == 12 && !finished {
            // Half-way, finish the run, so that the second half stops fresh
            // runs over a finished directory.
            ok(&["sweep", &sweep, "--out", s(&out), "--quiet", "--resume"]);
            reference.assert_same(&out, "half-way");
            finished = true;
        }
        let signal = if (i + i / 4) % 2 == 0 { Signal::Kill } else { Signal::Interrupt };
        // The program refuses a plain run over any file in .partial (a
        // checkpoint's temporary file may be there without it).
        let resume = !store_files(&out).is_empty();
        let before = checkpoints(&out);
        let stale: Vec<String> = temporaries(&out);
        // The first time it can be tried, then at random (the draws, and so
        // which runs try it, depend on where earlier kills landed).
        if resume && stale.is_empty() && (refusals == 0 || rng.below(3) == 0) {
            // Without --resume, a directory holding checkpoints is refused
            // and keeps them.
            let plain = judder(&["sweep", &sweep, "--out", s(&out), "--quiet"]);
            assert_refused(&plain, "--resume", "a plain rerun over checkpoints");
            assert_eq!(checkpoints(&out), before);
            refusals += 1;
        }
        // A run computing units needs units left: otherwise it restarts.
        let remaining = LOOP_UNITS - before;
        let restart = i % 4 == 1 && remaining < 2;
        let target = match i % 4 {
            // Before the first checkpoint (a resumed run loads its
            // checkpoints first, so it is later still).
            0 => Target::After(times.first_checkpoint.mul_f64(0.8 * rng.unit())),
            1 if restart => Target::Units { more: 1 + rng.below(LOOP_UNITS - 1), restart },
            1 => Target::Units { more: 1 + rng.below(remaining - 1), restart },
            2 => Target::Merging {
                units: LOOP_UNITS,
                after: Duration::from_secs_f64(rng.unit() * 0.5 * (write_s - bands_s)),
            },
            _ => Target::AfterRoots(times.after_roots.mul_f64(0.5 * rng.unit())),
        };
        let mode = match (restart, resume) {
            (true, _) => Some("--restart"),
            (false, true) => Some("--resume"),
            (false, false) => None,
        };
        let context = format!("run {i} ({signal:?} at {target:?}, {mode:?}, {before} checkpoints)");
        let mut args = vec!["sweep", &sweep, "--out", s(&out), "--quiet"];
        args.extend(mode);
        let roots_inode = inode(&out, "roots.csv");
        let mut child = spawn(&args);
        let pid = child.id();
        let seen = watch(&mut child, &out, before, target);
        if seen.exited.is_none() {
            signal.send(&mut child);
        }
        let output = child.wait_with_output().unwrap();
        let done = finished_or_killed(&output, signal, &context);

        // Where it landed.
        let left = temporaries(&out);
        let computed =
            if restart { seen.cleared && checkpoints(&out) > 0 } else { checkpoints(&out) > before };
        let roots_orphan = left.contains(&format!(".roots.csv.tmp-{pid}"));
        let place = if done {
            Landed::Finished
        } else if roots_orphan && checkpoints(&out) >= LOOP_UNITS {
            Landed::WritingRoots
        } else if seen.merge_seen && inode(&out, "roots.csv") != roots_inode {
            Landed::AfterRoots
        } else if computed || seen.merge_seen {
            Landed::Computing
        } else {
            Landed::Early
        };
        landed.push(place);

        // What a reader sees: exactly what the manifest records.
        let entry = sweep_entry(&out);
        match bands(&out) {
            Ok(table) => {
                assert!(entry.is_some(), "{context}: bands read a directory with no recorded sweep");
                assert_eq!(table, reference.table, "{context}");
                reference.assert_same(&out, &context);
            }
            Err(stderr) => assert!(entry.is_none(), "{context}: a recorded sweep refused: {stderr}"),
        }
        if done {
            assert!(entry.is_some(), "{context}: a finished run is not recorded");
            assert!(!out.join(".partial").exists(), "{context}: checkpoints kept after the merge");
        }
        // Killed while writing roots.csv (into its temporary file): the
        // previous generation, if any, is still recorded and whole (checked
        // above); the manifest entry is removed only right before the
        // temporary files are renamed into place.
        if !finished && !done {
            // Nothing finished yet: a reader must refuse whatever is there.
            assert!(entry.is_none() || seen.merge_seen, "{context}: a run recorded without its merge");
        }
        finished = entry.is_some();

        // The temporary files of earlier runs are gone once this one got
        // past its start.
        let got_going = done || seen.merge_seen || computed;
        if got_going {
            let older: Vec<&String> = left.iter().filter(|t| temporary_pid(t) != pid).collect();
            assert!(
                older.is_empty(),
                "{context}: earlier runs' temporary files left: {older:?} (before: {stale:?})"
            );
        }
    }

    // Resume to completion.
    let last = checkpoints(&out);
    let resumed = judder(&["sweep", &sweep, "--out", s(&out), "--resume", "--json"]);
    assert!(resumed.status.success(), "{}", String::from_utf8_lossy(&resumed.stderr));
    let summary: serde_json::Value = serde_json::from_slice(&resumed.stdout).unwrap();
    assert_eq!(summary["run"]["resumed_units"].as_u64(), Some(last as u64), "{summary}");
    reference.assert_same(&out, "resumed to completion");
    assert_eq!(bands(&out).unwrap(), reference.table);
    assert_eq!(temporaries(&out), Vec::<String>::new());
    assert!(!out.join(".partial").exists());

    let count = |p: Landed| landed.iter().filter(|&&l| l == p).count();
    eprintln!("kill points landed: {landed:?}; plain reruns refused: {refusals}");
    assert!(count(Landed::Early) >= 3, "{landed:?}");
    assert!(count(Landed::Computing) >= 3, "{landed:?}");
    assert!(count(Landed::WritingRoots) >= 3, "{landed:?}");
    assert!(count(Landed::AfterRoots) >= 3, "{landed:?}");
    assert!(refusals >= 1);
}

// ---------------------------------------------------------------- writers

/// Two different sweeps started into one directory at the same moment:
/// exactly one finishes (its files verify and equal a solo run of it), the
/// other exits 2 naming the winner; never a mixed roots.csv. Both orders.
#[test]
fn two_sweeps_into_one_directory_one_wins_and_the_other_names_it() {
    let _alone = one_at_a_time();
    let tmp = tempfile::tempdir().unwrap();
    let sweeps = [
        ("sweep-a", write(tmp.path(), "a.json", SWEEP_A)),
        ("sweep-b", write(tmp.path(), "b.json", SWEEP_B)),
    ];
    let mut solo: [Option<Finished>; 2] = [None, None];
    for round in 0..2 {
        let out = tmp.path().join(format!("shared-{round}"));
        let order = if round == 0 { [0, 1] } else { [1, 0] };
        let mut children: Vec<Child> =
            order.iter().map(|&k| spawn(&["sweep", &sweeps[k].1, "--out", s(&out), "--quiet"])).collect();
        let pids: Vec<u32> = children.iter().map(Child::id).collect();
        let outputs: Vec<Output> = children.drain(..).map(|c| c.wait_with_output().unwrap()).collect();
        let winners: Vec<usize> = (0..2).filter(|&j| outputs[j].status.success()).collect();
        let context = format!("round {round}: {:?}", outputs.iter().map(|o| o.status).collect::<Vec<_>>());
        assert_eq!(winners.len(), 1, "{context}");
        let (w, l) = (winners[0], 1 - winners[0]);
        let holder = format!("judder sweep {} (pid {}", sweeps[order[w]].0, pids[w]);
        assert_refused(&outputs[l], &holder, &context);

        let winner = order[w];
        let reference = solo[winner].get_or_insert_with(|| {
            let dir = tmp.path().join(format!("solo-{winner}"));
            ok(&["sweep", &sweeps[winner].1, "--out", s(&dir), "--quiet"]);
            Finished::read(&dir)
        });
        reference.assert_same(&out, &context);
        assert_eq!(bands(&out).unwrap(), reference.table, "{context}");
        assert_eq!(temporaries(&out), Vec::<String>::new(), "{context}");
        assert!(!out.join(".partial").exists(), "{context}");
    }
}

/// A writer refused at the same moment another takes the lock names that
/// process: its command and pid, not an empty or an earlier holder's record.
/// Tiny sweeps into one directory, 60 rounds of two at once.
#[test]
fn a_writer_refused_at_the_same_moment_names_the_process_holding_the_lock() {
    let _alone = one_at_a_time();
    let tmp = tempfile::tempdir().unwrap();
    let one = write(
        tmp.path(),
        "one.json",
        r#"{"name": "tiny-one", "speed_hz": {"values": [40.0, 41.0]}, "hot_spots": {"from": 10, "to": 10}}"#,
    );
    let two = write(
        tmp.path(),
        "two.json",
        r#"{"name": "tiny-two", "speed_hz": {"values": [42.0, 43.0]}, "hot_spots": {"from": 10, "to": 10}}"#,
    );
    let out = tmp.path().join("out");
    let names = ["tiny-one", "tiny-two"];
    let mut collisions = 0;
    let mut wrong = Vec::new();
    for round in 0..60 {
        let children = [
            spawn(&["sweep", &one, "--out", s(&out), "--quiet"]),
            spawn(&["sweep", &two, "--out", s(&out), "--quiet"]),
        ];
        let pids = [children[0].id(), children[1].id()];
        let outputs = children.map(|c| c.wait_with_output().unwrap());
        for j in 0..2 {
            if outputs[j].status.success() {
                continue;
            }
            collisions += 1;
            let stderr = String::from_utf8_lossy(&outputs[j].stderr).into_owned();
            assert_eq!(outputs[j].status.code(), Some(2), "round {round}: {stderr}");
            assert!(stderr.contains("is being written by"), "round {round}: {stderr}");
            assert!(outputs[1 - j].status.success(), "round {round}: both refused");
            let holder = format!("judder sweep {} (pid {}", names[1 - j], pids[1 - j]);
            if !stderr.contains(&holder) {
                wrong.push(format!("round {round}: expected {holder}…, got: {}", stderr.trim_end()));
            }
        }
    }
    assert!(collisions >= 5, "only {collisions} collisions in 60 rounds: the test tested nothing");
    assert!(
        wrong.is_empty(),
        "{} of {collisions} refused writers named the wrong holder:\n{}",
        wrong.len(),
        wrong.join("\n")
    );
}

/// Waits until `dir/.lock` names `holder` with `pid` (the lock is taken).
fn wait_for_lock(dir: &Path, holder: &str, child: &mut Child) {
    let record = format!("{holder} (pid {}", child.id());
    let started = Instant::now();
    while !std::fs::read_to_string(dir.join(".lock")).is_ok_and(|t| t.starts_with(&record)) {
        assert!(child.try_wait().unwrap().is_none(), "{holder} ended before it was seen holding the lock");
        assert!(started.elapsed() < HANG);
        std::thread::sleep(POLL);
    }
}

/// While a sweep writes into a directory, `plot`, `report`, `thermal --out`
/// and `simulate --out` of it exit 2 naming the sweep; while `plot` or
/// `report` runs, a sweep into it exits 2 naming them; the refused commands
/// change nothing.
#[test]
fn a_writer_excludes_plot_report_and_the_other_writers() {
    let _alone = one_at_a_time();
    let tmp = tempfile::tempdir().unwrap();
    let sweep = write(tmp.path(), "loop.json", LOOP);
    let small = write(tmp.path(), "small.json", SMALL);
    let dir = tmp.path().join("out");
    ok(&["sweep", &small, "--out", s(&dir), "--quiet"]);
    let before = Finished::read(&dir);

    // A sweep holds the directory.
    let mut writer = spawn(&["sweep", &sweep, "--out", s(&dir), "--quiet"]);
    wait_for_lock(&dir, "judder sweep faults-loop", &mut writer);
    let holder = format!("judder sweep faults-loop (pid {}", writer.id());
    let d = s(&dir);
    let others: [&[&str]; 4] = [
        &["plot", d],
        &["report", d],
        &["thermal", "--speed-hz", "40", "--duration", "0.2", "--out", d],
        &["simulate", "--speed-hz", "41.39", "--duration", "0.2", "--out", d],
    ];
    for args in others {
        assert_refused(&judder(args), &holder, &format!("{args:?} while a sweep writes"));
    }
    assert!(writer.try_wait().unwrap().is_none(), "the sweep ended before the others were tried");
    let output = writer.wait_with_output().unwrap();
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    assert!(!dir.join("charts").exists() && !dir.join("report.html").exists());
    assert!(!dir.join("thermal.csv").exists() && !dir.join("waveform.csv").exists());
    let after = Finished::read(&dir);
    assert!(after.bytes("roots.csv") != before.bytes("roots.csv"));

    // plot, then report, holds the directory.
    for command in ["plot", "report"] {
        let mut reader = spawn(&[command, d]);
        wait_for_lock(&dir, &format!("judder {command}"), &mut reader);
        let holder = format!("judder {command} (pid {}", reader.id());
        let refused = judder(&["sweep", &small, "--out", d, "--quiet"]);
        assert_refused(&refused, &holder, &format!("a sweep while {command} runs"));
        assert!(reader.try_wait().unwrap().is_none(), "{command} ended before the sweep was tried");
        let output = reader.wait_with_output().unwrap();
        assert!(output.status.success(), "{command}: {}", String::from_utf8_lossy(&output.stderr));
        after.assert_same(&dir, &format!("after the sweep refused during {command}"));
    }
    assert!(dir.join("charts/fig6-growth.svg").exists() && dir.join("report.html").exists());
}

// ---------------------------------------------------------------- write errors

/// An injected write error (a result path that is a directory, so the
/// rename into place fails) while computing and in the final write phase:
/// exit 1 with one line naming the file, no temporary file left, nothing
/// recorded, the checkpoints kept; once the obstacle is gone, `--resume`
/// ends with the bytes of a clean run.
#[test]
fn an_injected_write_error_exits_1_and_resume_recovers() {
    let _alone = one_at_a_time();
    let tmp = tempfile::tempdir().unwrap();
    let sweep = write(tmp.path(), "small.json", SMALL);
    let clean = tmp.path().join("clean");
    ok(&["sweep", &sweep, "--out", s(&clean), "--quiet"]);
    let reference = Finished::read(&clean);

    // While computing: the second unit's checkpoint cannot be renamed into place.
    let out = tmp.path().join("computing");
    let obstacle = out.join(".partial/unit-000001.ckpt");
    std::fs::create_dir_all(obstacle.join("x")).unwrap();
    let failed = judder(&["sweep", &sweep, "--out", s(&out), "--quiet", "--resume"]);
    assert_runtime_failure(&failed, "unit-000001.ckpt", "a checkpoint that cannot be written");
    assert_eq!(temporaries(&out), Vec::<String>::new());
    assert!(!out.join("roots.csv").exists() && sweep_entry(&out).is_none());
    assert!(bands(&out).is_err());
    std::fs::remove_dir_all(&obstacle).unwrap();
    ok(&["sweep", &sweep, "--out", s(&out), "--quiet", "--resume"]);
    reference.assert_same(&out, "resumed after a checkpoint write error");

    // In the final write phase: summary.json cannot be renamed into place.
    let out = tmp.path().join("merging");
    std::fs::create_dir_all(out.join("summary.json/x")).unwrap();
    let failed = judder(&["sweep", &sweep, "--out", s(&out), "--quiet"]);
    assert_runtime_failure(&failed, "summary.json", "a summary.json that cannot be written");
    assert_eq!(temporaries(&out), Vec::<String>::new());
    assert!(sweep_entry(&out).is_none(), "a run that failed to write is recorded");
    assert!(checkpoints(&out) > 0, "the checkpoints were not kept");
    // roots.csv and bands.json were written, but no reader takes them.
    assert!(out.join("roots.csv").exists() && out.join("bands.json").exists());
    assert!(bands(&out).unwrap_err().contains("manifest.json"));
    assert_refused(&judder(&["plot", s(&out)]), "manifest.json", "plot after a write error");
    std::fs::remove_dir_all(out.join("summary.json")).unwrap();
    ok(&["sweep", &sweep, "--out", s(&out), "--quiet", "--resume"]);
    reference.assert_same(&out, "resumed after a summary.json write error");

    // thermal --out and simulate --out: the same contract.
    for (args, blocked) in [
        (&["thermal", "--speed-hz", "40", "--duration", "0.5"][..], "revolutions.csv"),
        (&["simulate", "--speed-hz", "41.39", "--duration", "0.5"][..], "simulation.json"),
    ] {
        let out = tmp.path().join(args[0]);
        std::fs::create_dir_all(out.join(blocked).join("x")).unwrap();
        let mut full = args.to_vec();
        full.extend(["--out", s(&out)]);
        let failed = judder(&full);
        assert_runtime_failure(&failed, blocked, &format!("{} with {blocked} blocked", args[0]));
        assert_eq!(temporaries(&out), Vec::<String>::new());
        let manifest: serde_json::Value = serde_json::from_str(&read(&out, "manifest.json")).unwrap();
        assert_eq!(manifest["runs"], serde_json::json!({}), "a run that failed to write is recorded");
        assert_refused(
            &judder(&["plot", s(&out)]),
            "manifest.json",
            &format!("plot after {} failed", args[0]),
        );
        std::fs::remove_dir_all(out.join(blocked)).unwrap();
        ok(&full);
        assert!(out.join(blocked).is_file());
    }
}

// ---------------------------------------------------------------- issue 10

/// Issue 10, reproducer 1: a sweep killed between the rename of its
/// roots.csv and the write of its summary.json, into a directory that held
/// another sweep, left the new roots.csv with the old bands.json and
/// summary.json, and `bands`/`report` read the mix with exit 0. Now they
/// (and `plot`) exit 2 naming manifest.json, and `--resume` finishes the
/// new sweep.
#[test]
fn issue_10_killed_after_roots_csv_into_another_sweeps_directory_is_refused() {
    let _alone = one_at_a_time();
    let tmp = tempfile::tempdir().unwrap();
    let a = write(tmp.path(), "a.json", SWEEP_A);
    let b = write(tmp.path(), "b.json", SWEEP_B);
    let dir = tmp.path().join("out");
    ok(&["sweep", &a, "--out", s(&dir), "--quiet"]);
    let old = top_files(&dir);
    let old_bytes = |name: &str| old.iter().find(|(n, _)| n == name).unwrap().1.clone();
    let (old_roots, old_bands, old_summary) =
        (old_bytes("roots.csv"), old_bytes("bands.json"), old_bytes("summary.json"));

    // The kill must land in the band analysis (~0.3 s); when it lands late,
    // put A's files back and try again.
    let mut reproduced = false;
    for attempt in 0..5 {
        let mode = if checkpoints(&dir) > 0 { "--resume" } else { "--restart" };
        let mut child = spawn(&["sweep", &b, "--out", s(&dir), "--quiet", mode]);
        let seen = watch(&mut child, &dir, 0, Target::AfterRoots(Duration::ZERO));
        if seen.exited.is_none() {
            Signal::Kill.send(&mut child);
        }
        let output = child.wait_with_output().unwrap();
        let context = format!("attempt {attempt}");
        let done = finished_or_killed(&output, Signal::Kill, &context);
        if done || read_bytes(&dir, "bands.json") != old_bands {
            for (name, _) in top_files(&dir) {
                std::fs::remove_file(dir.join(name)).unwrap();
            }
            for (name, bytes) in &old {
                std::fs::write(dir.join(name), bytes).unwrap();
            }
            continue;
        }
        // The mix: B's roots.csv, A's bands.json and summary.json.
        assert!(read_bytes(&dir, "roots.csv") != old_roots, "{context}");
        assert!(read_bytes(&dir, "summary.json") == old_summary, "{context}");
        assert!(sweep_entry(&dir).is_none(), "{context}: the mix is recorded as a finished sweep");
        for command in ["bands", "plot", "report"] {
            let out = judder(&[command, s(&dir)]);
            assert_refused(&out, "manifest.json", &format!("{context}: {command} of the mix"));
            assert!(out.stdout.is_empty(), "{command}");
        }
        assert!(!dir.join("charts").exists() && !dir.join("report.html").exists());
        let mixed_roots = read_bytes(&dir, "roots.csv");
        ok(&["sweep", &b, "--out", s(&dir), "--quiet", "--resume"]);
        assert!(read_bytes(&dir, "roots.csv") == mixed_roots, "B's roots.csv changed on resume");
        assert!(read_bytes(&dir, "bands.json") != old_bands);
        assert!(bands(&dir).is_ok());
        ok(&["report", s(&dir)]);
        reproduced = true;
        break;
    }
    assert!(reproduced, "no kill landed between roots.csv and bands.json in 5 attempts");
}

/// Issue 10, reproducer 2: the `.roots.csv.tmp-PID` of a run killed during
/// its merge was never removed. Now the next run removes it (and a killed
/// run's checkpoint temporaries), whether it was stopped by SIGKILL or
/// SIGINT.
#[test]
fn issue_10_orphan_temporary_files_are_removed_by_the_next_run() {
    let _alone = one_at_a_time();
    let tmp = tempfile::tempdir().unwrap();
    let sweep = write(tmp.path(), "b.json", SWEEP_B);
    let dir = tmp.path().join("out");
    let mut orphans = Vec::new();
    for (round, signal) in [Signal::Kill, Signal::Interrupt].into_iter().enumerate() {
        // The kill must land while roots.csv is written. Every run starts
        // over (--restart), so that this spans its grid (the units are
        // merged as they come in); a resumed run would only format the
        // checkpoints' rows, a window of a few milliseconds that a signal
        // sent through `kill` can miss. A run that got past it is run again.
        for attempt in 0..4 {
            let mut child = spawn(&["sweep", &sweep, "--out", s(&dir), "--quiet", "--restart"]);
            let pid = child.id();
            let seen = watch(&mut child, &dir, 0, Target::WritingRoots(Duration::ZERO));
            if seen.exited.is_none() {
                signal.send(&mut child);
            }
            let output = child.wait_with_output().unwrap();
            let context = format!("round {round}, attempt {attempt}");
            finished_or_killed(&output, signal, &context);
            // The killed run's temporary files stay; earlier runs' are gone.
            let left = temporaries(&dir);
            assert!(left.iter().all(|t| temporary_pid(t) == pid), "{context}: {left:?}");
            let orphan = format!(".roots.csv.tmp-{pid}");
            if left.contains(&orphan) {
                eprintln!("{signal:?} landed while roots.csv was written on attempt {attempt}");
                orphans.push(orphan);
                break;
            }
        }
        assert_eq!(orphans.len(), round + 1, "no kill landed while roots.csv was written in 4 attempts");
    }
    // A checkpoint temporary as a run killed while saving a unit leaves it.
    let unit_orphan = format!(".unit-000000.ckpt.tmp-{}", dead_pid());
    std::fs::write(dir.join(".partial").join(&unit_orphan), "{\"half").unwrap();
    assert!(temporaries(&dir).contains(&format!(".partial/{unit_orphan}")));
    ok(&["sweep", &sweep, "--out", s(&dir), "--quiet", "--resume"]);
    assert_eq!(temporaries(&dir), Vec::<String>::new(), "left: {orphans:?}, {unit_orphan}");
    assert!(bands(&dir).is_ok());
}

/// Found by this suite: `thermal --out`, `simulate --out`, `plot` and
/// `report` never removed the temporary files killed runs of theirs left
/// (`.thermal.csv.tmp-PID`, `charts/.fig6-growth.png.tmp-PID`, …). Each
/// writer removes them from the directories it writes.
#[test]
fn every_writer_removes_the_temporary_files_of_killed_runs() {
    let _alone = one_at_a_time();
    let tmp = tempfile::tempdir().unwrap();
    let small = write(tmp.path(), "small.json", SMALL);
    let dir = tmp.path().join("out");
    ok(&["sweep", &small, "--out", s(&dir), "--quiet", "--plot"]);
    let pid = dead_pid();
    let cases: [(&[&str], &[&str]); 4] = [
        (&["thermal", "--speed-hz", "40", "--duration", "0.2", "--out"], &[".thermal.csv", ".manifest.json"]),
        (
            &["simulate", "--speed-hz", "41.39", "--duration", "0.2", "--out"],
            &[".waveform.csv", ".simulation.json"],
        ),
        (&["plot"], &["charts/.fig6-growth.png", "charts/.campbell.svg"]),
        (&["report"], &[".report.html"]),
    ];
    for (command, names) in cases {
        let orphans: Vec<String> = names
            .iter()
            .map(|n| {
                let name = format!("{n}.tmp-{pid}");
                std::fs::write(dir.join(&name), "half-written").unwrap();
                name
            })
            .collect();
        let mut args = command.to_vec();
        args.push(s(&dir));
        ok(&args);
        let left: Vec<String> = temporaries(&dir).into_iter().filter(|t| orphans.contains(t)).collect();
        assert!(left.is_empty(), "{command:?} left the temporary files of a killed run: {left:?}");
    }
    assert!(bands(&dir).is_ok());
}
