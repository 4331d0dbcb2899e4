//! Computing the units of a plan into a checkpoint store.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};

use rayon::prelude::*;

use crate::SweepError;
use crate::compute::compute_unit;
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

/// Computes the units `selection` of `plan` on the current rayon pool and
/// saves each into `store` as soon as it is done; with `resume`, a unit with
/// a valid checkpoint is taken from it instead (its rows block checked
/// against the checkpoint's checksum, formatted again when it differs).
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
    let done = AtomicU64::new(0);
    let resumed = AtomicUsize::new(0);
    let digests: Vec<Option<(usize, VerifiedUnit)>> = selection
        .par_iter()
        .with_max_len(1)
        .map(|&unit| {
            if cancel.is_cancelled() {
                return Ok(None);
            }
            let map = &plan.maps()[unit.map];
            let global = map.first_unit() + unit.index;
            let (cells, digest) = match resume.then(|| store.load_with_digest(plan, unit)).flatten() {
                Some((checkpoint, digest)) => {
                    resumed.fetch_add(1, Ordering::Relaxed);
                    let rows = store.rows(plan, unit, &checkpoint)?;
                    (checkpoint.unit.cells.len() as u64, digest.with_rows(&rows))
                }
                None => {
                    let result = compute_unit(map, unit)?;
                    let (rows, count) = unit_rows(plan, unit, &result);
                    let digest = store.save(plan, unit, &result, &rows, count)?;
                    (result.cells.len() as u64, digest)
                }
            };
            progress(done.fetch_add(cells, Ordering::Relaxed) + cells);
            Ok::<_, SweepError>(Some((global, digest)))
        })
        .collect::<Result<_, _>>()?;
    let finished = digests.iter().flatten().count();
    if finished < selection.len() {
        return Err(SweepError::Cancelled {
            dir: store.dir().to_owned(),
            done: finished,
            units: selection.len(),
        });
    }
    let mut verified = vec![None; plan.unit_count()];
    for (global, digest) in digests.into_iter().flatten() {
        verified[global] = Some(digest);
    }
    let resumed_units = resumed.into_inner();
    Ok(ExecuteReport { computed_units: selection.len() - resumed_units, resumed_units, verified })
}
