//! Computing the units of a plan into a checkpoint store.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};

use judder_results::UnitResult;

use crate::SweepError;
use crate::compute::{compute_unit, rate_interval, unit_rates};
use crate::plan::{Plan, UnitId};
use crate::store::{Store, VerifiedUnit, unit_rows};

/// A flag that stops a run between units: set it (from any thread, e.g. a
/// signal handler's or the Python module's on Ctrl-C) and the workers start
/// no further unit; the units being computed finish and are saved, and the
/// run returns [`SweepError::Cancelled`], so a later run with `resume`
/// continues from there. Clones share the flag.
#[derive(Debug, Clone, Default)]
pub struct Cancel(Arc<AtomicBool>);

impl Cancel {
    /// A flag not set.
    pub fn new() -> Self {
        Self::default()
    }

    /// Asks the run to stop.
    pub fn cancel(&self) {
        self.0.store(true, Ordering::SeqCst);
    }

    /// Whether the run was asked to stop.
    pub fn is_cancelled(&self) -> bool {
        self.0.load(Ordering::SeqCst)
    }
}

/// Two handles are equal when they share the flag.
impl PartialEq for Cancel {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }
}

/// What [`execute`] did.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct ExecuteReport {
    /// Units computed now.
    pub computed_units: usize,
    /// Units taken from valid checkpoints of an earlier run (`resume`).
    pub resumed_units: usize,
    /// The digests of every unit's files written or checked, by global unit
    /// index (None for a unit outside the selection), for
    /// [`Store::with_verified`]: the merge of the same run only parses them.
    pub verified: Vec<Option<VerifiedUnit>>,
}

/// What [`execute_with`] hands its caller of each unit it computed (not of
/// those resumed): the unit, its result and its block of roots.csv
/// (bytes, rows), after the checkpoint was saved. Called from any worker.
pub type OnComputed<'a> = dyn Fn(UnitId, UnitResult, Vec<u8>, u64) -> Result<(), SweepError> + Sync + 'a;

/// Computes the units `selection` of `plan` on the current rayon pool and
/// saves each into `store` as soon as it is done; with `resume`, a unit with
/// a valid checkpoint is taken from it instead (its rows formatted again
/// and checked against the checkpoint's row count and checksum).
/// Nothing is kept in memory.
/// `progress` is called with the number of cells done so far, from any
/// thread. Once `cancel` is set no further unit starts, and the run returns
/// [`SweepError::Cancelled`] after the units under way are saved.
pub fn execute(
    plan: &Plan,
    selection: &[UnitId],
    store: &Store,
    resume: bool,
    cancel: &Cancel,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<ExecuteReport, SweepError> {
    execute_with(plan, selection, store, resume, cancel, progress, &|_, _, _, _| Ok(()))
}

/// Runs the thermal model at the speeds the thermal rates of `selection`'s
/// units need (those without a checkpoint when resuming), one rate interval
/// per worker at a time. The four units of an interval share its runs
/// ([`crate::plan::MapPlan::thermal_runs`]); taken one after the other by
/// the workers, as the units are, all but the first would wait for the
/// runs the first started. A failed run is kept with the runs and reported by the
/// unit that needs it; the units find every run done.
fn prepare_rates(plan: &Plan, selection: &[UnitId], store: &Store, resume: bool, cancel: &Cancel) {
    let mut intervals: Vec<(usize, usize, UnitId)> = selection
        .iter()
        .filter(|unit| {
            !(resume && store.checkpoint_path(plan.maps()[unit.map].first_unit() + unit.index).exists())
        })
        .filter_map(|&unit| {
            rate_interval(&plan.maps()[unit.map], unit.index).map(|interval| (unit.map, interval, unit))
        })
        .collect();
    intervals.dedup_by_key(|&mut (map, interval, _)| (map, interval));
    if intervals.is_empty() {
        return;
    }
    let next = AtomicUsize::new(0);
    rayon::broadcast(|_| {
        while !cancel.is_cancelled() {
            let Some(&(map, _, unit)) = intervals.get(next.fetch_add(1, Ordering::Relaxed)) else { return };
            // The rates themselves are taken again, from the stored runs, by the units.
            let _ = unit_rates(&plan.maps()[map], unit.index);
        }
    });
}

/// What became of a unit: its global index and the digests of its files.
type UnitOutcome = Result<(usize, VerifiedUnit), SweepError>;

/// [`execute`], handing every unit computed to `on_computed` once it is
/// saved. The thermal model's runs come first (`prepare_rates`); then the
/// workers take the units of `selection` in order, each the next not
/// started, so that they finish nearly in order (a merge fed by
/// `on_computed` then rarely waits). An error of `on_computed` ends the
/// run like an error of the unit.
pub fn execute_with(
    plan: &Plan,
    selection: &[UnitId],
    store: &Store,
    resume: bool,
    cancel: &Cancel,
    progress: &(dyn Fn(u64) + Sync),
    on_computed: &OnComputed<'_>,
) -> Result<ExecuteReport, SweepError> {
    let done = AtomicU64::new(0);
    let resumed = AtomicUsize::new(0);
    let next = AtomicUsize::new(0);
    let run_unit = |unit: UnitId| -> UnitOutcome {
        let map = &plan.maps()[unit.map];
        let global = map.first_unit() + unit.index;
        let (cells, digest) = match resume.then(|| store.load_with_digest(plan, unit)).flatten() {
            Some((checkpoint, digest)) => {
                resumed.fetch_add(1, Ordering::Relaxed);
                (checkpoint.unit.cells.len() as u64, digest)
            }
            None => {
                let result = compute_unit(map, unit)?;
                let (rows, count) = unit_rows(plan, unit, &result);
                let digest = store.save(plan, unit, &result, &rows, count)?;
                let cells = result.cells.len() as u64;
                on_computed(unit, result, rows, count)?;
                (cells, digest)
            }
        };
        progress(done.fetch_add(cells, Ordering::Relaxed) + cells);
        Ok((global, digest))
    };
    prepare_rates(plan, selection, store, resume, cancel);
    // One slot per unit of the selection, filled by whichever worker took it.
    let slots: Vec<std::sync::Mutex<Option<UnitOutcome>>> =
        selection.iter().map(|_| std::sync::Mutex::new(None)).collect();
    rayon::broadcast(|_| {
        loop {
            if cancel.is_cancelled() {
                return;
            }
            let k = next.fetch_add(1, Ordering::Relaxed);
            let Some(&unit) = selection.get(k) else { return };
            let outcome = run_unit(unit);
            let failed = outcome.is_err();
            *slots[k].lock().unwrap_or_else(std::sync::PoisonError::into_inner) = Some(outcome);
            if failed {
                // No further unit starts.
                next.store(selection.len(), Ordering::Relaxed);
                return;
            }
        }
    });
    // The first error in the selection's order, else every unit finished
    // (all of them unless the run was cancelled).
    let mut digests = Vec::with_capacity(selection.len());
    for slot in slots {
        if let Some(outcome) = slot.into_inner().unwrap_or_else(std::sync::PoisonError::into_inner) {
            digests.push(outcome?);
        }
    }
    let finished = digests.len();
    if finished < selection.len() {
        return Err(SweepError::Cancelled {
            dir: store.dir().to_owned(),
            done: finished,
            units: selection.len(),
        });
    }
    let mut verified = vec![None; plan.unit_count()];
    for (global, digest) in digests {
        verified[global] = Some(digest);
    }
    let resumed_units = resumed.into_inner();
    Ok(ExecuteReport { computed_units: selection.len() - resumed_units, resumed_units, verified })
}
