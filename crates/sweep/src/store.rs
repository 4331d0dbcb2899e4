//! The checkpoint store of a run: one checkpoint per finished unit, in a
//! directory (`DIR/.partial`).
//!
//! A checkpoint's presence marks its unit done. It is renamed into place
//! but not fsynced: a checkpoint lost to a power cut is recomputed, and a
//! damaged one fails its checks and is recomputed. The roots.csv rows of a
//! unit taken from its checkpoint (a resumed run, the merge of shards) are
//! formatted again from its cells, which is about as fast as reading them
//! back would be, and checked against the row count and checksum the
//! checkpoint carries.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use judder_model::Branch;
use judder_results::{Checkpoint, RootRow, RootRowsWriter, UnitResult};

use crate::SweepError;
use crate::plan::{Plan, UnitId};

/// Name of the checkpoint directory inside an output directory.
pub const CHECKPOINT_DIR: &str = ".partial";

/// Largest work counter (`WorkStats` field) a checkpoint may hold: merge
/// adds them up over every unit of a map, at most 2^24 (a billion speeds
/// in units of 64), and 2^39 × 2^24 fits in a u64. A real unit counts
/// ~10^2 evaluations per cell over at most 640 000 cells.
pub const MAX_UNIT_WORK: u64 = 1 << 39;

/// Name of the directory of a sharded run's shards inside an output
/// directory: shard I is `DIR/shards/I/`.
pub const SHARDS_DIR: &str = "shards";

/// What a run knows of one unit's checkpoint after writing or checking it:
/// the XXH3-128 digest of the file. A later read in the same process that
/// sees the same bytes again skips the checks ([`Store::with_verified`]):
/// the checkpoint's shape and the formatting of its rows, not only its
/// checksums.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct VerifiedUnit {
    checkpoint: u128,
}

// The XXH3-128 digest of a checkpoint file's bytes (`VerifiedUnit`).
use judder_results::xxh3_128 as digest;

/// A directory of unit checkpoints, or the view of a sharded run's shards
/// as one store (for the merge).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Store {
    dir: PathBuf,
    /// The shard count of a view of `dir` = `DIR/shards`: unit k lies in
    /// the store of shard k mod N, `DIR/shards/(k mod N)/.partial`.
    shards: Option<usize>,
    /// The digests of each unit's files (by global index) as this process
    /// wrote them or found them valid: a file with these bytes is not
    /// checked again ([`Self::with_verified`]).
    verified: Option<Arc<Vec<Option<VerifiedUnit>>>>,
}

fn write_error(path: &Path, source: std::io::Error) -> SweepError {
    SweepError::Io(judder_io::IoError::Write { path: path.to_owned(), source })
}

impl Store {
    /// The store of the output directory `out`: `out/.partial`.
    pub fn in_dir(out: &Path) -> Self {
        Self { dir: out.join(CHECKPOINT_DIR), shards: None, verified: None }
    }

    /// The directory of shard `index` of a sharded run into `out`:
    /// `out/shards/index/` (its store is [`Store::in_dir`] of it).
    pub fn shard_dir(out: &Path, index: usize) -> PathBuf {
        out.join(SHARDS_DIR).join(index.to_string())
    }

    /// The stores of the `count` shards of a sharded run into `out` seen as
    /// one: unit k is read from the store of shard k mod `count`. For the merge;
    /// [`Self::prepare`] and [`Self::remove`] are not for a view.
    pub fn sharded(out: &Path, count: usize) -> Self {
        Self { dir: out.join(SHARDS_DIR), shards: Some(count.max(1)), verified: None }
    }

    /// The checkpoint directory (of a view: `DIR/shards`).
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The checkpoint directory that holds the unit with global index
    /// `global`.
    pub fn unit_dir(&self, global: usize) -> PathBuf {
        match self.shards {
            None => self.dir.clone(),
            Some(count) => {
                self.dir.join(crate::plan::Shard::owner(global, count).to_string()).join(CHECKPOINT_DIR)
            }
        }
    }

    /// Path of the checkpoint of the unit with global index `global`.
    pub fn checkpoint_path(&self, global: usize) -> PathBuf {
        self.unit_dir(global).join(format!("unit-{global:06}.ckpt"))
    }

    /// Makes the store ready for a run: with `resume`, keeps what is there;
    /// otherwise a store holding checkpoints is refused unless `restart`
    /// (finished work is never thrown away by accident), and emptied.
    pub fn prepare(&self, resume: bool, restart: bool) -> Result<(), SweepError> {
        if !resume && self.dir.exists() {
            let checkpoints = std::fs::read_dir(&self.dir).map_err(|e| write_error(&self.dir, e))?.count();
            if checkpoints > 0 && !restart {
                return Err(SweepError::Interrupted { dir: self.dir.clone(), checkpoints });
            }
            std::fs::remove_dir_all(&self.dir).map_err(|e| write_error(&self.dir, e))?;
        }
        std::fs::create_dir_all(&self.dir).map_err(|e| write_error(&self.dir, e))
    }

    /// Saves a finished unit: its checkpoint, with the row count `count` and
    /// the checksum of its rows block `rows` (the roots.csv rows of
    /// [`unit_rows`]). Returns the digest of the file, for
    /// [`Self::with_verified`].
    pub fn save(
        &self,
        plan: &Plan,
        unit: UnitId,
        result: &UnitResult,
        rows: &[u8],
        count: u64,
    ) -> Result<VerifiedUnit, SweepError> {
        let map = &plan.maps()[unit.map];
        let global = map.first_unit() + unit.index;
        let dir = self.unit_dir(global);
        std::fs::create_dir_all(&dir).map_err(|e| write_error(&dir, e))?;
        let rows_checksum = Checkpoint::rows_checksum_of(rows);
        let bytes = Checkpoint::file_bytes(map.fingerprint(), result, rows_checksum, count);
        judder_io::atomic_write_unsynced(&self.checkpoint_path(global), &bytes)?;
        Ok(VerifiedUnit { checkpoint: digest(&bytes) })
    }

    /// The checkpoint of `unit` if it exists, is intact (its checksum), belongs
    /// to this plan's map (fingerprint) and has the unit's shape (index,
    /// cells, speeds, hot-spot numbers, roots in the σ region sorted by σ,
    /// rates), work counts that agree with its cells and stay below
    /// [`MAX_UNIT_WORK`], and the row count and rows-block checksum of its
    /// cells, formatted again (the checksum covers `unit` only, and merge
    /// adds up `rows`); None otherwise, so that the unit is recomputed.
    /// Never panics on a damaged file.
    pub fn load(&self, plan: &Plan, unit: UnitId) -> Option<Checkpoint> {
        self.load_with_digest(plan, unit).map(|(checkpoint, _)| checkpoint)
    }

    /// [`Self::load`] with the digest of the checkpoint file, for
    /// [`Self::with_verified`].
    pub fn load_with_digest(&self, plan: &Plan, unit: UnitId) -> Option<(Checkpoint, VerifiedUnit)> {
        let global = plan.maps()[unit.map].first_unit() + unit.index;
        let bytes =
            judder_io::read_capped(&self.checkpoint_path(global), judder_results::MAX_CHECKPOINT_BYTES)
                .ok()?;
        let verified = VerifiedUnit { checkpoint: digest(&bytes) };
        if self.verified_unit(global, verified.checkpoint).is_some() {
            return Checkpoint::from_bytes(&bytes).map(|checkpoint| (checkpoint, verified));
        }
        Self::check(plan, unit, &bytes).map(|(checkpoint, _)| (checkpoint, verified))
    }

    /// What is known of unit `global` if `checkpoint` is the digest of its
    /// verified checkpoint file.
    fn verified_unit(&self, global: usize, checkpoint: u128) -> Option<VerifiedUnit> {
        let known = (*self.verified.as_ref()?.get(global)?)?;
        (known.checkpoint == checkpoint).then_some(known)
    }

    /// [`Self::load`] with the unit's rows block ([`unit_rows`] of its
    /// cells): the block the checks formatted, or for a checkpoint verified
    /// before ([`Self::with_verified`]) the block formatted without them.
    /// None when the unit has no valid checkpoint.
    pub fn load_with_rows(&self, plan: &Plan, unit: UnitId) -> Option<(Checkpoint, Vec<u8>)> {
        let global = plan.maps()[unit.map].first_unit() + unit.index;
        let bytes =
            judder_io::read_capped(&self.checkpoint_path(global), judder_results::MAX_CHECKPOINT_BYTES)
                .ok()?;
        if self.verified_unit(global, digest(&bytes)).is_some() {
            let checkpoint = Checkpoint::from_bytes(&bytes)?;
            let (rows, _) = unit_rows(plan, unit, &checkpoint.unit);
            return Some((checkpoint, rows));
        }
        Self::check(plan, unit, &bytes)
    }

    /// As [`Self::load`], returning the digest of the valid checkpoint's
    /// file instead, for [`Self::with_verified`].
    pub fn verify(&self, plan: &Plan, unit: UnitId) -> Option<VerifiedUnit> {
        let global = plan.maps()[unit.map].first_unit() + unit.index;
        let bytes =
            judder_io::read_capped(&self.checkpoint_path(global), judder_results::MAX_CHECKPOINT_BYTES)
                .ok()?;
        Self::check(plan, unit, &bytes).map(|_| VerifiedUnit { checkpoint: digest(&bytes) })
    }

    /// The same store, trusting the files whose digests are
    /// `digests[global index]`, as found by [`Self::verify`] or returned by
    /// [`Self::save`] (one per unit of the plan, None for a unit not
    /// verified): [`Self::load`] then only parses a checkpoint, and a rows
    /// file with a known digest is taken as it is. A merge checks every
    /// unit once before it writes anything (or takes the digests of the
    /// files its own run wrote), and does not pay for the checks again; a
    /// file changed since is checked in full.
    pub fn with_verified(mut self, digests: Vec<Option<VerifiedUnit>>) -> Self {
        self.verified = Some(Arc::new(digests));
        self
    }

    /// The checkpoint in `bytes` if it is valid for `unit` (see
    /// [`Self::load`]), with its rows block.
    fn check(plan: &Plan, unit: UnitId, bytes: &[u8]) -> Option<(Checkpoint, Vec<u8>)> {
        let map = &plan.maps()[unit.map];
        let global = map.first_unit() + unit.index;
        let checkpoint = Checkpoint::from_bytes(bytes)?;
        let result = &checkpoint.unit;
        let def = map.def();
        let speeds = map.unit_speeds(unit.index);
        let strips = def.hot_spots();
        let (sigma_min, sigma_max) = def.sigma_range();
        let cell_ok = |i: usize, cell: &judder_results::Cell| {
            let (strip, k) = (i / speeds.len(), i % speeds.len());
            let n = f64::from(strips[strip]);
            cell.hot_spots == strips[strip]
                && cell.speed_index as usize == speeds.start + k
                && cell.roots.windows(2).all(|w| w[0].sigma >= w[1].sigma)
                && cell
                    .roots
                    .iter()
                    .all(|r| (sigma_min..=sigma_max).contains(&r.sigma) && (n - 0.5..n + 0.5).contains(&r.im))
        };
        let shape_ok = checkpoint.fingerprint == map.fingerprint()
            && checkpoint.intact()
            && result.index == global
            && result.cells.len() == speeds.len() * strips.len()
            && result.cells.iter().enumerate().all(|(i, cell)| cell_ok(i, cell))
            && match def.rates() {
                crate::RatesSpec::Fixed { .. } => result.rates.is_empty(),
                crate::RatesSpec::Thermal { .. } => {
                    result.rates.len() == speeds.len()
                        && result.rates.iter().flatten().all(|x| x.is_finite() && *x > 0.0)
                }
            };
        let stats = &result.stats;
        let work_ok = shape_ok
            && stats.cells == result.cells.len() as u64
            && [
                stats.uncertified_cells,
                stats.contour_refused_cells,
                stats.count_mismatch_cells,
                stats.depth_exceeded_cells,
                stats.missing_thermal_roots,
                stats.unlabelled_roots,
                stats.unstable_mechanical_cells,
                stats.newton_iterations,
                stats.newton_evaluations,
                stats.argument_principle_evaluations,
                stats.contour_moves,
                stats.subdivisions,
            ]
            .iter()
            .all(|&count| count <= MAX_UNIT_WORK);
        if !work_ok {
            return None;
        }
        let (rows, count) = unit_rows(plan, unit, result);
        (count == checkpoint.rows && Checkpoint::rows_checksum_of(&rows) == checkpoint.rows_checksum)
            .then_some((checkpoint, rows))
    }

    /// Removes the store and everything in it.
    pub fn remove(&self) -> Result<(), SweepError> {
        std::fs::remove_dir_all(&self.dir).map_err(|e| write_error(&self.dir, e))
    }
}

/// The rows of roots.csv of one unit, in file order (speed, then hot spots,
/// then branch: anti-phase, in-phase, unlabelled, mechanical; roots of one
/// branch by σ, largest first), and their number. A unit covers
/// consecutive speeds, so its rows are one contiguous block of the file.
pub fn unit_rows(plan: &Plan, unit: UnitId, result: &UnitResult) -> (Vec<u8>, u64) {
    let roots = result.cells.iter().map(|cell| cell.roots.len()).sum();
    let mut writer = RootRowsWriter::with_rows(roots);
    for_each_root_row(plan, unit, result, |row| writer.push(&row));
    writer.finish()
}

/// The rows of [`unit_rows`] as structs (for roots.parquet).
pub fn unit_root_rows(plan: &Plan, unit: UnitId, result: &UnitResult) -> Vec<RootRow> {
    let mut rows = Vec::with_capacity(result.cells.iter().map(|cell| cell.roots.len()).sum());
    for_each_root_row(plan, unit, result, |row| rows.push(row));
    rows
}

/// Calls `each` with the rows of [`unit_rows`], in file order.
fn for_each_root_row(plan: &Plan, unit: UnitId, result: &UnitResult, mut each: impl FnMut(RootRow)) {
    let def = plan.maps()[unit.map].def();
    let strips = def.hot_spots().len();
    let per_strip = result.cells.len() / strips.max(1);
    for j in 0..per_strip {
        for strip in 0..strips {
            let cell = &result.cells[strip * per_strip + j];
            let speed = def.speeds().at(cell.speed_index as usize);
            for branch in Branch::ALL {
                for root in cell.roots.iter().filter(|r| r.branch == branch) {
                    each(RootRow {
                        speed_hz: speed,
                        hot_spots: cell.hot_spots,
                        branch,
                        sigma: root.sigma,
                        im: root.im,
                        growth_per_s: root.sigma * std::f64::consts::TAU * speed,
                        frequency_hz: root.im * speed,
                        certified: cell.certified,
                    });
                }
            }
        }
    }
}
