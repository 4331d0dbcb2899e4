//! Comparing two finished runs (`judder diff OLD NEW`): two sweeps, or two
//! studies, read through their manifests.
//!
//! What is compared, and how things are matched:
//! - **Parameters**: every registry key of the resolved parameters in
//!   summary.json (the fixed rates α, β as `rates.alpha`, `rates.beta`);
//!   any difference at all counts. A rates mode that is not fixed on both
//!   sides is compared as a whole (`rates`).
//! - **Grid**: the number of speeds, the first and last speed, the speed
//!   grid as the sweep file gives it, and the hot-spot numbers of bands.json.
//! - **Series**: each (hot-spot number, series) of bands.json, the series
//!   `anti-phase`, `in-phase` or `rightmost` (the verdict). A series in one
//!   run only is `added` or `removed`.
//! - **Unstable intervals** of a series present in both: an old and a new
//!   interval that overlap (or touch; `null` edges being the grid's ends)
//!   and overlap no other are the same
//!   interval; an edge (critical speed) that moved more than the speed
//!   tolerance, or became or stopped being the grid's end, makes it
//!   `moved`. An interval without a partner `appeared` or `vanished`; so
//!   does each interval of a split or a merger (several old intervals
//!   overlapping new ones in a chain).
//! - **Peaks** of a series present in both: the interior local maxima are
//!   paired nearest in speed first; a pair is `moved` when its speed moved
//!   more than the speed tolerance or its growth changed more than the
//!   growth tolerance, an unpaired peak `appeared` or `vanished`. The global
//!   peak is compared the same way, unless it is an interior peak in both
//!   runs and those two are paired (then that pair is marked `global`).
//!   A series absent from a run (another hot-spot range) has nothing to
//!   compare; it is `added` or `removed`, which counts as a change.
//! - **Studies**: a set is identified by the values of every parameter
//!   varied in either study, read from its own summary.json; sets of the
//!   two studies match when each of those values agrees to 1e-9 relative.
//!   Sets in one study only are `added` or `removed`; each matched pair is
//!   compared as two sweeps.
//!
//! The results (series, intervals, peaks, and a study's sets) decide
//! whether two runs differ ([`DiffReport::changed`]); the inputs
//! (parameters, settings, grid) are reported as the likely cause but do not
//! count by themselves, so that a changed parameter whose effect stays
//! within the tolerances is no change. Nothing here does numerics beyond
//! differences: the comparison is exact but for the two tolerances.

use std::path::{Component, Path, PathBuf};

use judder_model::{Group, ParamKey};
use serde::Serialize;

use crate::format::engineering;
use crate::{
    BANDS_JSON, Band, BandsFile, Interval, Peak, RatesSpec, ResultsError, STUDY_JSON, STUDY_RUN,
    SUMMARY_JSON, SWEEP_RUN, SetDoc, StudyDoc, Summary, verify_run,
};

/// Version of the `judder diff --json` layout.
pub const DIFF_SCHEMA_VERSION: u32 = 1;

/// Relative agreement at which two studies' sets count as the same set.
pub const SET_MATCH_REL: f64 = 1e-9;

/// How much a number may change before it counts as a difference.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Tolerances {
    /// Critical speeds and peak speeds, Hz (a change of more than this counts).
    pub hz: f64,
    /// Peak growth rates σω, 1/s.
    pub growth_per_s: f64,
}

impl Tolerances {
    /// The defaults of `judder diff`: 1e-6 Hz and 1e-6 1/s.
    pub const DEFAULT: Tolerances = Tolerances { hz: 1e-6, growth_per_s: 1e-6 };
}

/// A finished sweep, verified against its manifest.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepRun {
    /// Its directory.
    pub dir: PathBuf,
    /// bands.json.
    pub bands: BandsFile,
    /// summary.json.
    pub summary: Summary,
}

impl SweepRun {
    /// Reads the sweep in `dir`: bands.json and summary.json, checked
    /// against the manifest's sweep run.
    pub fn read(dir: &Path) -> Result<Self, ResultsError> {
        verify_run(dir, SWEEP_RUN, &[BANDS_JSON, SUMMARY_JSON])?;
        Ok(Self { dir: dir.to_owned(), bands: BandsFile::read(dir)?, summary: Summary::read(dir)? })
    }
}

/// A finished study: study.json and each set's sweep, verified.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyRun {
    /// Its directory.
    pub dir: PathBuf,
    /// study.json.
    pub doc: StudyDoc,
    /// Each set's entry and its sweep, by index.
    pub sets: Vec<(SetDoc, SweepRun)>,
}

/// What `judder diff` compares: a sweep or a study directory.
#[derive(Debug, Clone, PartialEq)]
pub enum Run {
    /// A sweep directory (bands.json, summary.json).
    Sweep(Box<SweepRun>),
    /// A study directory (study.json, sets/NNNN/).
    Study(Box<StudyRun>),
}

impl Run {
    /// Reads the sweep or study in `dir` (a study when it holds
    /// study.json), every file checked against its manifest.
    pub fn read(dir: &Path) -> Result<Self, ResultsError> {
        if !dir.exists() {
            let reason = "no such results directory".to_owned();
            return Err(ResultsError::Missing { path: dir.to_owned(), reason });
        }
        if let Err(source) = std::fs::read_dir(dir) {
            return Err(ResultsError::Read { path: dir.to_owned(), source });
        }
        if !dir.join(STUDY_JSON).exists() {
            return SweepRun::read(dir).map(|s| Run::Sweep(Box::new(s)));
        }
        verify_run(dir, STUDY_RUN, &[STUDY_JSON])?;
        let doc = StudyDoc::read(dir)?;
        let mut sets = Vec::with_capacity(doc.sets.len());
        for set in &doc.sets {
            let relative = Path::new(&set.dir);
            let inside = !relative.as_os_str().is_empty()
                && relative.components().all(|c| matches!(c, Component::Normal(_)));
            if !inside {
                let message =
                    format!("set {}: directory {:?} is not a path inside the study", set.index, set.dir);
                return Err(ResultsError::malformed(dir.join(STUDY_JSON), message));
            }
            sets.push((set.clone(), SweepRun::read(&dir.join(relative))?));
        }
        Ok(Run::Study(Box::new(StudyRun { dir: dir.to_owned(), doc, sets })))
    }

    /// `sweep` or `study`.
    pub fn kind(&self) -> &'static str {
        match self {
            Run::Sweep(_) => "sweep",
            Run::Study(_) => "study",
        }
    }

    /// Its directory.
    pub fn dir(&self) -> &Path {
        match self {
            Run::Sweep(s) => &s.dir,
            Run::Study(s) => &s.dir,
        }
    }
}

/// A parameter whose value differs (`None`: the run does not have it, e.g.
/// `rates.alpha` of a thermal-rates sweep).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParamChange {
    /// Registry key, `mechanical.ki`.
    pub key: String,
    /// Old value, SI.
    pub old: Option<f64>,
    /// New value, SI.
    pub new: Option<f64>,
}

/// A difference of the grid or of a setting compared as a whole.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ValueChange {
    /// `speeds` (count), `speed_range_hz`, `speed_grid` (the sweep file's
    /// `speed_hz`), `hot_spots` (the list), or `rates`.
    pub what: String,
    /// Old value.
    pub old: serde_json::Value,
    /// New value.
    pub new: serde_json::Value,
}

/// How an interval or a peak changed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Change {
    /// In the new run only.
    Appeared,
    /// In the old run only.
    Vanished,
    /// In both, beyond tolerance.
    Moved,
}

impl Change {
    /// Its name, as in the JSON.
    pub fn name(self) -> &'static str {
        match self {
            Change::Appeared => "appeared",
            Change::Vanished => "vanished",
            Change::Moved => "moved",
        }
    }
}

/// A (hot-spot number, series) in one run only.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeriesChange {
    /// Hot-spot number.
    pub hot_spots: u32,
    /// `anti-phase`, `in-phase` or `rightmost`.
    pub branch: String,
    /// `added` (new run only) or `removed` (old run only).
    pub change: &'static str,
}

/// An unstable interval that appeared, vanished or whose edges moved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IntervalChange {
    /// Hot-spot number.
    pub hot_spots: u32,
    /// Series.
    pub branch: String,
    /// What happened.
    pub change: Change,
    /// The old interval.
    pub old: Option<Interval>,
    /// The new interval.
    pub new: Option<Interval>,
    /// New − old lower critical speed, Hz, where both are finite.
    pub from_delta_hz: Option<f64>,
    /// New − old upper critical speed, Hz, where both are finite.
    pub to_delta_hz: Option<f64>,
}

/// A growth peak that appeared, vanished or moved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PeakChange {
    /// Hot-spot number.
    pub hot_spots: u32,
    /// Series.
    pub branch: String,
    /// What happened.
    pub change: Change,
    /// Whether it is the series' global peak (in the run(s) it is in).
    pub global: bool,
    /// Whether the old peak sits at the old grid's first or last speed (a
    /// global maximum there is no refined peak: the growth may rise further
    /// outside the grid).
    pub old_at_grid_edge: bool,
    /// Whether the new peak sits at the new grid's first or last speed.
    pub new_at_grid_edge: bool,
    /// The old peak.
    pub old: Option<Peak>,
    /// The new peak.
    pub new: Option<Peak>,
    /// New − old speed, Hz.
    pub speed_delta_hz: Option<f64>,
    /// New − old growth σω, 1/s.
    pub growth_delta_per_s: Option<f64>,
}

/// Every difference between two sweeps.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct SweepDiff {
    /// Parameters that differ, in registry order.
    pub parameters: Vec<ParamChange>,
    /// Settings compared as a whole (a rates mode that is not fixed).
    pub settings: Vec<ValueChange>,
    /// Grid differences.
    pub grid: Vec<ValueChange>,
    /// Series in one run only.
    pub series: Vec<SeriesChange>,
    /// Unstable intervals that changed, by hot-spot number and series.
    pub intervals: Vec<IntervalChange>,
    /// Peaks that changed, by hot-spot number and series.
    pub peaks: Vec<PeakChange>,
}

impl SweepDiff {
    /// Whether the results differ beyond tolerance: a series, an unstable
    /// interval or a peak (what sets `judder diff`'s exit code).
    pub fn changed(&self) -> bool {
        !(self.series.is_empty() && self.intervals.is_empty() && self.peaks.is_empty())
    }

    /// Whether the inputs differ: parameters, settings or grid (reported,
    /// as the likely cause, but no result change by themselves).
    pub fn inputs_changed(&self) -> bool {
        !(self.parameters.is_empty() && self.settings.is_empty() && self.grid.is_empty())
    }

    /// Number of differences, inputs and results.
    pub fn count(&self) -> usize {
        self.parameters.len()
            + self.settings.len()
            + self.grid.len()
            + self.series.len()
            + self.intervals.len()
            + self.peaks.len()
    }

    /// The hot-spot numbers whose intervals, peaks or series changed,
    /// increasing.
    pub fn changed_hot_spots(&self) -> Vec<u32> {
        let mut n: Vec<u32> = (self.series.iter().map(|s| s.hot_spots))
            .chain(self.intervals.iter().map(|i| i.hot_spots))
            .chain(self.peaks.iter().map(|p| p.hot_spots))
            .collect();
        n.sort_unstable();
        n.dedup();
        n
    }
}

/// A set of a study, by its index and the values that identify it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SetRef {
    /// Its index in its study.
    pub index: usize,
    /// The value of each matching key ([`StudyDiff::keys`]), SI.
    pub values: Vec<f64>,
}

/// A pair of matched sets that differ.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SetDiff {
    /// Index of the set in the old study.
    pub old_index: usize,
    /// Index of the set in the new study.
    pub new_index: usize,
    /// The value of each matching key, SI (the old set's).
    pub values: Vec<f64>,
    /// Their differences.
    pub diff: SweepDiff,
}

/// Every difference between two studies.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct StudyDiff {
    /// The registry keys sets are matched by: those varied in either study.
    pub keys: Vec<String>,
    /// Sets in the new study only.
    pub added: Vec<SetRef>,
    /// Sets in the old study only.
    pub removed: Vec<SetRef>,
    /// Sets in both.
    pub matched: usize,
    /// Matched sets whose inputs or results differ, by old index.
    pub sets: Vec<SetDiff>,
}

impl StudyDiff {
    /// Whether the results differ beyond tolerance: a set added or
    /// removed, or a matched set's results ([`SweepDiff::changed`]).
    pub fn changed(&self) -> bool {
        !(self.added.is_empty() && self.removed.is_empty()) || self.sets.iter().any(|s| s.diff.changed())
    }

    /// Whether a matched set's inputs differ.
    pub fn inputs_changed(&self) -> bool {
        self.sets.iter().any(|s| s.diff.inputs_changed())
    }
}

/// The result of `judder diff`, as `--json` prints it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DiffReport {
    /// [`DIFF_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// `sweep` or `study`.
    pub kind: &'static str,
    /// The old run's directory.
    pub old: String,
    /// The new run's directory.
    pub new: String,
    /// The tolerances applied.
    pub tolerances: Tolerances,
    /// Whether the results differ beyond tolerance (series, unstable
    /// intervals, peaks; of studies also sets added or removed): exit code 1.
    pub changed: bool,
    /// Whether the inputs differ (parameters, settings, grid), reported as
    /// the likely cause; by itself no change of the results.
    pub inputs_changed: bool,
    /// Of two sweeps: their differences.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sweep: Option<SweepDiff>,
    /// Of two studies: their differences.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub study: Option<StudyDiff>,
}

/// Two runs that cannot be compared.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{old} is a {old_kind} and {new} a {new_kind}: judder diff compares two sweeps or two studies")]
pub struct KindMismatch {
    /// The old directory.
    pub old: String,
    /// `sweep` or `study`.
    pub old_kind: &'static str,
    /// The new directory.
    pub new: String,
    /// `sweep` or `study`.
    pub new_kind: &'static str,
}

/// Compares two runs of the same kind.
pub fn diff_runs(old: &Run, new: &Run, tol: Tolerances) -> Result<DiffReport, KindMismatch> {
    let (sweep, study) = match (old, new) {
        (Run::Sweep(a), Run::Sweep(b)) => (Some(diff_sweeps(a, b, tol)), None),
        (Run::Study(a), Run::Study(b)) => (None, Some(diff_studies(a, b, tol))),
        _ => {
            return Err(KindMismatch {
                old: old.dir().display().to_string(),
                old_kind: old.kind(),
                new: new.dir().display().to_string(),
                new_kind: new.kind(),
            });
        }
    };
    let changed =
        sweep.as_ref().is_some_and(SweepDiff::changed) || study.as_ref().is_some_and(StudyDiff::changed);
    let inputs_changed = sweep.as_ref().is_some_and(SweepDiff::inputs_changed)
        || study.as_ref().is_some_and(StudyDiff::inputs_changed);
    Ok(DiffReport {
        schema_version: DIFF_SCHEMA_VERSION,
        kind: old.kind(),
        old: old.dir().display().to_string(),
        new: new.dir().display().to_string(),
        tolerances: tol,
        changed,
        inputs_changed,
        sweep,
        study,
    })
}

/// The value of every registry key of a sweep: its resolved parameters and,
/// with fixed rates, α and β. Registry order.
pub fn parameter_values(summary: &Summary) -> Vec<(ParamKey, f64)> {
    let rates = RatesSpec::of_definition(&summary.sweep.definition).ok();
    ParamKey::ALL
        .iter()
        .filter_map(|&key| {
            let value = match (key.group(), rates) {
                (Group::Rates, Some(RatesSpec::Fixed { alpha, beta })) => {
                    Some(if key == ParamKey::Alpha { alpha } else { beta })
                }
                (Group::Rates, _) => None,
                _ => summary.params.get(key),
            };
            value.map(|v| (key, v))
        })
        .collect()
}

fn value_of(values: &[(ParamKey, f64)], key: ParamKey) -> Option<f64> {
    values.iter().find(|(k, _)| *k == key).map(|&(_, v)| v)
}

/// Compares two sweeps.
pub fn diff_sweeps(old: &SweepRun, new: &SweepRun, tol: Tolerances) -> SweepDiff {
    let mut diff = SweepDiff::default();
    let (a, b) = (parameter_values(&old.summary), parameter_values(&new.summary));
    for &key in ParamKey::ALL {
        let (x, y) = (value_of(&a, key), value_of(&b, key));
        if x.map(f64::to_bits) != y.map(f64::to_bits) {
            diff.parameters.push(ParamChange { key: key.info().key.to_owned(), old: x, new: y });
        }
    }
    let rates = |s: &Summary| RatesSpec::of_definition(&s.sweep.definition).ok();
    let (ra, rb) = (rates(&old.summary), rates(&new.summary));
    let both_fixed = matches!((ra, rb), (Some(RatesSpec::Fixed { .. }), Some(RatesSpec::Fixed { .. })));
    if !both_fixed && ra != rb {
        let json = |r: Option<RatesSpec>| serde_json::to_value(r).unwrap_or_default();
        diff.settings.push(ValueChange { what: "rates".into(), old: json(ra), new: json(rb) });
    }
    diff.grid = grid_changes(old, new);
    diff_bands(&old.bands, &new.bands, tol, &mut diff);
    let at_edge =
        |p: Option<Peak>, s: &Summary| p.is_some_and(|p| s.sweep.speed_range_hz.contains(&p.speed_hz));
    for p in &mut diff.peaks {
        p.old_at_grid_edge = at_edge(p.old, &old.summary);
        p.new_at_grid_edge = at_edge(p.new, &new.summary);
    }
    diff
}

fn grid_changes(old: &SweepRun, new: &SweepRun) -> Vec<ValueChange> {
    let (a, b) = (&old.summary.sweep, &new.summary.sweep);
    let mut out = Vec::new();
    let mut push = |what: &str, x: serde_json::Value, y: serde_json::Value| {
        if x != y {
            out.push(ValueChange { what: what.to_owned(), old: x, new: y });
        }
    };
    push("speeds", a.speeds.into(), b.speeds.into());
    push("speed_range_hz", serde_json::json!(a.speed_range_hz), serde_json::json!(b.speed_range_hz));
    if a.speeds == b.speeds && a.speed_range_hz == b.speed_range_hz {
        // The same count and ends, but perhaps other speeds between them.
        let grid = |s: &crate::SweepInfo| s.definition.get("speed_hz").cloned().unwrap_or_default();
        push("speed_grid", grid(a), grid(b));
    }
    let hot_spots = |f: &BandsFile| {
        let mut n: Vec<u32> = f.bands.iter().map(|b| b.hot_spots).collect();
        n.dedup();
        serde_json::json!(n)
    };
    push("hot_spots", hot_spots(&old.bands), hot_spots(&new.bands));
    out
}

fn diff_bands(old: &BandsFile, new: &BandsFile, tol: Tolerances, diff: &mut SweepDiff) {
    let find = |f: &'_ BandsFile, b: &Band| -> Option<usize> {
        f.bands.iter().position(|x| x.hot_spots == b.hot_spots && x.branch == b.branch)
    };
    for band in &old.bands {
        match find(new, band) {
            None => diff.series.push(SeriesChange {
                hot_spots: band.hot_spots,
                branch: band.branch.clone(),
                change: "removed",
            }),
            Some(k) => {
                let other = &new.bands[k];
                diff.intervals.extend(diff_intervals(band, other, tol));
                diff.peaks.extend(diff_peaks(band, other, tol));
            }
        }
    }
    for band in new.bands.iter().filter(|b| find(old, b).is_none()) {
        diff.series.push(SeriesChange {
            hot_spots: band.hot_spots,
            branch: band.branch.clone(),
            change: "added",
        });
    }
}

/// The ends of an interval, `null` edges at ∓∞.
fn ends(i: &Interval) -> (f64, f64) {
    (i.from_hz.unwrap_or(f64::NEG_INFINITY), i.to_hz.unwrap_or(f64::INFINITY))
}

fn overlap(a: &Interval, b: &Interval) -> bool {
    let ((a0, a1), (b0, b1)) = (ends(a), ends(b));
    a0 <= b1 && b0 <= a1
}

/// Whether an edge moved beyond tolerance (or became or stopped being the
/// grid's end), and its change where both are finite.
fn edge(old: Option<f64>, new: Option<f64>, tol_hz: f64) -> (bool, Option<f64>) {
    match (old, new) {
        (Some(x), Some(y)) => ((y - x).abs() > tol_hz, Some(y - x)),
        (None, None) => (false, None),
        _ => (true, None),
    }
}

fn diff_intervals(old: &Band, new: &Band, tol: Tolerances) -> Vec<IntervalChange> {
    let change = |change, o: Option<&Interval>, n: Option<&Interval>| {
        let (from_delta_hz, to_delta_hz) = match (o, n) {
            (Some(o), Some(n)) => (edge(o.from_hz, n.from_hz, tol.hz).1, edge(o.to_hz, n.to_hz, tol.hz).1),
            _ => (None, None),
        };
        IntervalChange {
            hot_spots: old.hot_spots,
            branch: old.branch.clone(),
            change,
            old: o.copied(),
            new: n.copied(),
            from_delta_hz,
            to_delta_hz,
        }
    };
    let partners = |i: &Interval, others: &[Interval]| -> Vec<usize> {
        (0..others.len()).filter(|&k| overlap(i, &others[k])).collect()
    };
    let mut out = Vec::new();
    // An old interval is paired when it overlaps exactly one new interval
    // that overlaps only it.
    let mut paired_new = vec![false; new.unstable.len()];
    for o in &old.unstable {
        let p = partners(o, &new.unstable);
        match p.as_slice() {
            [k] if partners(&new.unstable[*k], &old.unstable).len() == 1 => {
                paired_new[*k] = true;
                let n = &new.unstable[*k];
                let moved = edge(o.from_hz, n.from_hz, tol.hz).0 || edge(o.to_hz, n.to_hz, tol.hz).0;
                if moved {
                    out.push(change(Change::Moved, Some(o), Some(n)));
                }
            }
            _ => out.push(change(Change::Vanished, Some(o), None)),
        }
    }
    for (n, _) in new.unstable.iter().zip(&paired_new).filter(|(_, paired)| !**paired) {
        out.push(change(Change::Appeared, None, Some(n)));
    }
    out
}

fn diff_peaks(old: &Band, new: &Band, tol: Tolerances) -> Vec<PeakChange> {
    let moved = |a: &Peak, b: &Peak| {
        (b.speed_hz - a.speed_hz).abs() > tol.hz || (b.growth_per_s - a.growth_per_s).abs() > tol.growth_per_s
    };
    let change = |change, global, o: Option<Peak>, n: Option<Peak>| {
        let (speed_delta_hz, growth_delta_per_s) = match (o, n) {
            (Some(o), Some(n)) => (Some(n.speed_hz - o.speed_hz), Some(n.growth_per_s - o.growth_per_s)),
            _ => (None, None),
        };
        PeakChange {
            hot_spots: old.hot_spots,
            branch: old.branch.clone(),
            change,
            global,
            old_at_grid_edge: false,
            new_at_grid_edge: false,
            old: o,
            new: n,
            speed_delta_hz,
            growth_delta_per_s,
        }
    };
    // Nearest in speed first (ties: the lower old, then new index).
    let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
    for (i, a) in old.peaks.iter().enumerate() {
        for (j, b) in new.peaks.iter().enumerate() {
            pairs.push(((b.speed_hz - a.speed_hz).abs(), i, j));
        }
    }
    pairs.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)).then(x.2.cmp(&y.2)));
    let (mut old_of_new, mut new_of_old) = (vec![None; new.peaks.len()], vec![None; old.peaks.len()]);
    for (_, i, j) in pairs {
        if new_of_old[i].is_none() && old_of_new[j].is_none() {
            new_of_old[i] = Some(j);
            old_of_new[j] = Some(i);
        }
    }
    let global_old = old.peak.and_then(|p| old.peaks.iter().position(|q| *q == p));
    let global_new = new.peak.and_then(|p| new.peaks.iter().position(|q| *q == p));
    let global_paired = matches!((global_old, global_new), (Some(i), Some(j)) if new_of_old[i] == Some(j));
    let mut out = Vec::new();
    for (i, a) in old.peaks.iter().enumerate() {
        let global = global_old == Some(i);
        match new_of_old[i] {
            Some(j) if moved(a, &new.peaks[j]) => {
                out.push(change(
                    Change::Moved,
                    global || global_new == Some(j),
                    Some(*a),
                    Some(new.peaks[j]),
                ));
            }
            Some(_) => {}
            None => out.push(change(Change::Vanished, global, Some(*a), None)),
        }
    }
    for (j, b) in new.peaks.iter().enumerate().filter(|&(j, _)| old_of_new[j].is_none()) {
        out.push(change(Change::Appeared, global_new == Some(j), None, Some(*b)));
    }
    if !global_paired {
        match (old.peak, new.peak) {
            (Some(a), Some(b)) if moved(&a, &b) => out.push(change(Change::Moved, true, Some(a), Some(b))),
            (Some(a), None) => out.push(change(Change::Vanished, true, Some(a), None)),
            (None, Some(b)) => out.push(change(Change::Appeared, true, None, Some(b))),
            _ => {}
        }
    }
    out
}

/// Compares two studies: sets matched by the values of every parameter
/// varied in either, each matched pair as two sweeps.
pub fn diff_studies(old: &StudyRun, new: &StudyRun, tol: Tolerances) -> StudyDiff {
    let mut keys: Vec<ParamKey> = (old.doc.columns().iter().chain(new.doc.columns().iter()))
        .filter_map(|k| ParamKey::parse(k).ok())
        .collect();
    keys.sort_unstable();
    keys.dedup();
    let identity = |run: &SweepRun| -> Vec<f64> {
        let values = parameter_values(&run.summary);
        keys.iter().map(|&k| value_of(&values, k).unwrap_or(f64::NAN)).collect()
    };
    let same = |a: &[f64], b: &[f64]| {
        a.iter().zip(b).all(|(x, y)| (x - y).abs() <= SET_MATCH_REL * x.abs().max(y.abs()))
    };
    let old_ids: Vec<Vec<f64>> = old.sets.iter().map(|(_, r)| identity(r)).collect();
    let new_ids: Vec<Vec<f64>> = new.sets.iter().map(|(_, r)| identity(r)).collect();
    let mut used = vec![false; new.sets.len()];
    let mut diff =
        StudyDiff { keys: keys.iter().map(|k| k.info().key.to_owned()).collect(), ..Default::default() };
    for (k, (set, run)) in old.sets.iter().enumerate() {
        let partner = (0..new.sets.len()).find(|&j| !used[j] && same(&old_ids[k], &new_ids[j]));
        let Some(j) = partner else {
            diff.removed.push(SetRef { index: set.index, values: old_ids[k].clone() });
            continue;
        };
        used[j] = true;
        diff.matched += 1;
        let sweep = diff_sweeps(run, &new.sets[j].1, tol);
        if sweep.count() > 0 {
            diff.sets.push(SetDiff {
                old_index: set.index,
                new_index: new.sets[j].0.index,
                values: old_ids[k].clone(),
                diff: sweep,
            });
        }
    }
    for (j, (set, _)) in new.sets.iter().enumerate().filter(|&(j, _)| !used[j]) {
        diff.added.push(SetRef { index: set.index, values: new_ids[j].clone() });
    }
    diff
}

/// One row of the human table of band differences: a moved critical
/// speed, an interval that appeared or vanished, a changed peak, or a
/// series in one run only; numbers in engineering notation.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DiffRow {
    /// Hot-spot number.
    pub hot_spots: u32,
    /// Series.
    pub branch: String,
    /// What differs: `critical speed (onset)`, `peak (global) moved`, …
    pub what: String,
    /// The old value, `-` when none.
    pub old: String,
    /// The new value, `-` when none.
    pub new: String,
    /// New − old, `-` when not a number.
    pub change: String,
}

fn hz(x: f64) -> String {
    format!("{} Hz", engineering(x, 7))
}

fn signed(x: f64, digits: usize) -> String {
    let text = engineering(x, digits);
    if x > 0.0 { format!("+{text}") } else { text }
}

impl ParamChange {
    /// The relative change, `+5 %`, or `-` when a side is missing or zero.
    pub fn change_text(&self) -> String {
        match (self.old, self.new) {
            (Some(a), Some(b)) if a != 0.0 => format!("{} %", signed(100.0 * (b - a) / a, 4)),
            _ => "-".to_owned(),
        }
    }
}

impl ValueChange {
    /// The old value for people (`9..11`, `39 Hz – 44 Hz`).
    pub fn old_text(&self) -> String {
        compact(&self.old)
    }

    /// The new value for people.
    pub fn new_text(&self) -> String {
        compact(&self.new)
    }
}

impl SweepDiff {
    /// The band differences as table rows, ordered by hot-spot number, then
    /// series (anti-phase, in-phase, rightmost); an interval that moved
    /// gives a row per edge that moved beyond `tol_hz`.
    pub fn band_rows(&self, tol_hz: f64) -> Vec<DiffRow> {
        let mut rows: Vec<DiffRow> = Vec::new();
        let mut push = |n: u32, branch: &str, what: String, old: String, new: String, change: String| {
            rows.push(DiffRow { hot_spots: n, branch: branch.to_owned(), what, old, new, change });
        };
        for s in &self.series {
            let what = format!("series {} (in one run only)", s.change);
            push(s.hot_spots, &s.branch, what, "-".into(), "-".into(), "-".into());
        }
        for i in &self.intervals {
            interval_rows(i, tol_hz, &mut push);
        }
        for p in &self.peaks {
            let what = format!("{} {}", if p.global { "peak (global)" } else { "peak" }, p.change.name());
            let change = match (p.speed_delta_hz, p.growth_delta_per_s) {
                (Some(ds), Some(dg)) => format!("{} 1/s, {} Hz", signed(dg, 4), signed(ds, 4)),
                _ => "-".to_owned(),
            };
            let (old, new) = (
                peak_text(p.old.as_ref(), p.old_at_grid_edge),
                peak_text(p.new.as_ref(), p.new_at_grid_edge),
            );
            push(p.hot_spots, &p.branch, what, old, new, change);
        }
        // A stable sort keeps series, intervals, peaks in that order.
        rows.sort_by(|a, b| {
            a.hot_spots.cmp(&b.hot_spots).then(branch_rank(&a.branch).cmp(&branch_rank(&b.branch)))
        });
        rows
    }
}

fn branch_rank(branch: &str) -> usize {
    ["anti-phase", "in-phase", crate::RIGHTMOST].iter().position(|b| *b == branch).unwrap_or(3)
}

/// A grid value for people: `[9,10,11]` as `9..11` when consecutive.
fn compact(v: &serde_json::Value) -> String {
    if let Some(list) = v.as_array()
        && !list.is_empty()
        && list.iter().all(serde_json::Value::is_u64)
    {
        let n: Vec<u64> = list.iter().filter_map(serde_json::Value::as_u64).collect();
        if n.windows(2).all(|w| w[1] == w[0] + 1) {
            return format!("{}..{}", n[0], n[n.len() - 1]);
        }
    }
    if let Some(list) = v.as_array()
        && list.iter().all(serde_json::Value::is_f64)
    {
        let x: Vec<String> = list.iter().filter_map(serde_json::Value::as_f64).map(hz).collect();
        return x.join(" – ");
    }
    v.to_string()
}

fn interval_text(i: Option<&Interval>) -> String {
    let Some(i) = i else { return "-".to_owned() };
    let edge = |x: Option<f64>, open: &str| x.map_or(open.to_owned(), |v| engineering(v, 7));
    format!("{}..{} Hz", edge(i.from_hz, "start"), edge(i.to_hz, "end"))
}

fn peak_text(p: Option<&Peak>, at_grid_edge: bool) -> String {
    let edge = if at_grid_edge { " (grid edge)" } else { "" };
    p.map_or("-".to_owned(), |p| {
        format!("{} 1/s at {}{edge}", engineering(p.growth_per_s, 6), hz(p.speed_hz))
    })
}

fn interval_rows(
    i: &IntervalChange,
    tol_hz: f64,
    push: &mut impl FnMut(u32, &str, String, String, String, String),
) {
    let (n, branch) = (i.hot_spots, i.branch.as_str());
    match i.change {
        Change::Appeared | Change::Vanished => {
            let what = format!("unstable interval {}", i.change.name());
            push(n, branch, what, interval_text(i.old.as_ref()), interval_text(i.new.as_ref()), "-".into());
        }
        Change::Moved => {
            let (Some(o), Some(m)) = (i.old, i.new) else { return };
            for (name, a, b, delta) in
                [("onset", o.from_hz, m.from_hz, i.from_delta_hz), ("end", o.to_hz, m.to_hz, i.to_delta_hz)]
            {
                let within = match delta {
                    Some(d) => d.abs() <= tol_hz,
                    None => a.is_none() && b.is_none(),
                };
                if within {
                    continue;
                }
                let edge = |x: Option<f64>| x.map_or("grid edge".to_owned(), hz);
                let change = delta.map_or("-".to_owned(), |d| format!("{} Hz", signed(d, 4)));
                push(n, branch, format!("critical speed ({name})"), edge(a), edge(b), change);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn interval(from: Option<f64>, to: Option<f64>) -> Interval {
        Interval { from_hz: from, to_hz: to }
    }

    fn peak(speed_hz: f64, growth_per_s: f64) -> Peak {
        Peak { speed_hz, growth_per_s, frequency_hz: 10.0 * speed_hz }
    }

    fn band(unstable: Vec<Interval>, peaks: Vec<Peak>, global: Option<Peak>) -> Band {
        Band {
            hot_spots: 10,
            branch: "anti-phase".into(),
            above_threshold: unstable.clone(),
            unstable,
            peak: global,
            peaks,
            unstable_fraction: 0.5,
        }
    }

    const TOL: Tolerances = Tolerances::DEFAULT;

    #[test]
    fn identical_bands_have_no_differences() {
        let b = band(
            vec![interval(None, Some(14.1)), interval(Some(39.9), None)],
            vec![peak(28.0, -0.07), peak(41.39, 1.69)],
            Some(peak(41.39, 1.69)),
        );
        assert!(diff_intervals(&b, &b, TOL).is_empty());
        assert!(diff_peaks(&b, &b, TOL).is_empty());
    }

    #[test]
    fn moved_edges_and_peaks_are_listed_with_old_and_new_values() {
        let old =
            band(vec![interval(Some(39.9), Some(44.0))], vec![peak(41.39, 1.69)], Some(peak(41.39, 1.69)));
        let new =
            band(vec![interval(Some(40.8), Some(44.0))], vec![peak(42.3, 1.75)], Some(peak(42.3, 1.75)));
        let intervals = diff_intervals(&old, &new, TOL);
        assert_eq!(intervals.len(), 1);
        assert_eq!(intervals[0].change, Change::Moved);
        assert!((intervals[0].from_delta_hz.unwrap() - 0.9).abs() < 1e-12);
        assert_eq!(intervals[0].to_delta_hz, Some(0.0));
        let peaks = diff_peaks(&old, &new, TOL);
        assert_eq!(peaks.len(), 1, "the global peak is the interior one: listed once");
        assert!(peaks[0].global);
        assert_eq!((peaks[0].old, peaks[0].new), (Some(peak(41.39, 1.69)), Some(peak(42.3, 1.75))));
        // Within tolerance: nothing.
        let wide = Tolerances { hz: 1.0, growth_per_s: 0.1 };
        assert!(diff_intervals(&old, &new, wide).is_empty());
        assert!(diff_peaks(&old, &new, wide).is_empty());
        // The growth alone beyond its tolerance.
        let speed_only = Tolerances { hz: 1.0, growth_per_s: 0.01 };
        assert_eq!(diff_peaks(&old, &new, speed_only).len(), 1);
    }

    #[test]
    fn intervals_appear_vanish_and_reach_the_grid_edge() {
        let old = band(vec![interval(None, Some(14.0)), interval(Some(30.0), Some(32.0))], vec![], None);
        let new = band(vec![interval(None, Some(14.0)), interval(Some(39.0), None)], vec![], None);
        let d = diff_intervals(&old, &new, TOL);
        let kinds: Vec<Change> = d.iter().map(|c| c.change).collect();
        assert_eq!(kinds, [Change::Vanished, Change::Appeared]);
        assert_eq!(d[0].old, Some(interval(Some(30.0), Some(32.0))));
        assert_eq!(d[1].new, Some(interval(Some(39.0), None)));
        // An edge that becomes the grid's end moves, whatever the tolerance.
        let open = band(vec![interval(None, Some(14.0)), interval(Some(30.0), None)], vec![], None);
        let d = diff_intervals(&old, &open, Tolerances { hz: 1e3, growth_per_s: 1e3 });
        assert_eq!(d.len(), 1);
        assert_eq!((d[0].change, d[0].to_delta_hz), (Change::Moved, None));
        // A split: the old interval vanished, both new ones appeared.
        let split = band(
            vec![
                interval(None, Some(14.0)),
                interval(Some(30.0), Some(30.5)),
                interval(Some(31.0), Some(32.0)),
            ],
            vec![],
            None,
        );
        let kinds: Vec<Change> = diff_intervals(&old, &split, TOL).iter().map(|c| c.change).collect();
        assert_eq!(kinds, [Change::Vanished, Change::Appeared, Change::Appeared]);
    }

    #[test]
    fn peaks_pair_nearest_first_and_a_global_peak_at_the_grid_edge_is_compared() {
        let old = band(vec![], vec![peak(28.0, -0.07), peak(41.39, 1.69)], Some(peak(44.0, 2.0)));
        let new = band(vec![], vec![peak(41.39, 1.69)], Some(peak(44.0, 2.5)));
        let d = diff_peaks(&old, &new, TOL);
        assert_eq!(d.len(), 2, "{d:?}");
        assert_eq!((d[0].change, d[0].old), (Change::Vanished, Some(peak(28.0, -0.07))));
        assert_eq!((d[1].change, d[1].global), (Change::Moved, true));
        assert_eq!(d[1].growth_delta_per_s, Some(0.5));
    }
}
