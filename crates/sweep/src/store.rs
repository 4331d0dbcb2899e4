//! The checkpoint store of a run: one checkpoint and one block of roots.csv
//! rows per finished unit, in a directory (`DIR/.partial`).
//!
//! A unit's rows are written first, then its checkpoint, whose presence
//! marks the unit done. Both are renamed into place but not fsynced: a
//! checkpoint lost to a power cut is recomputed, a damaged one fails its
//! checks and is recomputed, and the rows of a resumed unit are always
//! rewritten from its checkpoint's cells.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use sha2::{Digest, Sha256};

use judder_model::Branch;
use judder_results::{Checkpoint, RootRow, UnitResult, rows_block};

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

/// A directory of unit checkpoints, or the view of a sharded run's shards
/// as one store (for the merge).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Store {
    dir: PathBuf,
    /// The shard count of a view of `dir` = `DIR/shards`: unit k lies in
    /// the store of shard k mod N, `DIR/shards/(k mod N)/.partial`.
    shards: Option<usize>,
    /// SHA-256 of each unit's checkpoint file (by global index) as
    /// [`Self::verify`] found it valid: a file with these bytes is not
    /// checked again ([`Self::with_verified`]).
    verified: Option<Arc<Vec<Option<[u8; 32]>>>>,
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
    /// one: unit k is read from (and, when its rows file must be formatted
    /// again, written to) the store of shard k mod `count`. For the merge;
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
        self.unit_dir(global).join(format!("unit-{global:06}.json"))
    }

    /// Path of the roots.csv rows of the unit with global index `global`.
    pub fn rows_path(&self, global: usize) -> PathBuf {
        self.unit_dir(global).join(format!("unit-{global:06}.csv"))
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

    /// Saves a finished unit: its rows block (`count` rows), then its
    /// checkpoint with the checksums of both. Returns the SHA-256 of the
    /// checkpoint file, for [`Self::with_verified`].
    pub fn save(
        &self,
        plan: &Plan,
        unit: UnitId,
        result: &UnitResult,
        rows: &[u8],
        count: u64,
    ) -> Result<[u8; 32], SweepError> {
        let map = &plan.maps()[unit.map];
        let global = map.first_unit() + unit.index;
        let dir = self.unit_dir(global);
        std::fs::create_dir_all(&dir).map_err(|e| write_error(&dir, e))?;
        judder_io::atomic_write_unsynced(&self.rows_path(global), rows)?;
        let text = Checkpoint::text(map.fingerprint(), result, rows, count);
        judder_io::atomic_write_unsynced(&self.checkpoint_path(global), text.as_bytes())?;
        Ok(Sha256::digest(text.as_bytes()).into())
    }

    /// The checkpoint of `unit` if it exists, is intact (its checksum), belongs
    /// to this plan's map (fingerprint) and has the unit's shape (index,
    /// cells, speeds, hot-spot numbers, roots in the σ region sorted by σ,
    /// rates), work counts that agree with its cells and stay below
    /// [`MAX_UNIT_WORK`], and the row count and rows-block checksum of its
    /// cells (the checksum covers `unit` only, and merge adds up `rows` and
    /// copies a rows file whose SHA-256 matches); None otherwise, so that
    /// the unit is recomputed. Never panics on a damaged file.
    pub fn load(&self, plan: &Plan, unit: UnitId) -> Option<Checkpoint> {
        self.load_with_digest(plan, unit).map(|(checkpoint, _)| checkpoint)
    }

    /// [`Self::load`] with the SHA-256 of the checkpoint file, for
    /// [`Self::with_verified`].
    pub fn load_with_digest(&self, plan: &Plan, unit: UnitId) -> Option<(Checkpoint, [u8; 32])> {
        let global = plan.maps()[unit.map].first_unit() + unit.index;
        let bytes =
            judder_io::read_capped(&self.checkpoint_path(global), judder_results::MAX_JSON_BYTES).ok()?;
        let digest: [u8; 32] = Sha256::digest(&bytes).into();
        if self.is_verified(global, &digest) {
            return serde_json::from_slice(&bytes).ok().map(|checkpoint| (checkpoint, digest));
        }
        Self::check(plan, unit, &bytes).map(|(checkpoint, _)| (checkpoint, digest))
    }

    /// Whether `digest` is the verified digest of unit `global`'s checkpoint.
    fn is_verified(&self, global: usize, digest: &[u8; 32]) -> bool {
        self.verified
            .as_ref()
            .and_then(|verified| verified.get(global))
            .is_some_and(|d| d.as_ref() == Some(digest))
    }

    /// [`Self::load`] with the unit's rows block ([`Self::rows`]): the
    /// block formatted by the checks, or (for a checkpoint verified before)
    /// the rows file when its checksum matches. Ok(None) when the unit has
    /// no valid checkpoint.
    pub fn load_with_rows(
        &self,
        plan: &Plan,
        unit: UnitId,
    ) -> Result<Option<(Checkpoint, Vec<u8>)>, SweepError> {
        let global = plan.maps()[unit.map].first_unit() + unit.index;
        let Ok(bytes) = judder_io::read_capped(&self.checkpoint_path(global), judder_results::MAX_JSON_BYTES)
        else {
            return Ok(None);
        };
        if self.is_verified(global, &Sha256::digest(&bytes).into()) {
            let Ok(checkpoint) = serde_json::from_slice(&bytes) else {
                return Ok(None);
            };
            let rows = self.rows(plan, unit, &checkpoint)?;
            return Ok(Some((checkpoint, rows)));
        }
        Ok(Self::check(plan, unit, &bytes))
    }

    /// As [`Self::load`], returning the SHA-256 of the valid checkpoint's
    /// file instead, for [`Self::with_verified`].
    pub fn verify(&self, plan: &Plan, unit: UnitId) -> Option<[u8; 32]> {
        let global = plan.maps()[unit.map].first_unit() + unit.index;
        let bytes =
            judder_io::read_capped(&self.checkpoint_path(global), judder_results::MAX_JSON_BYTES).ok()?;
        Self::check(plan, unit, &bytes).map(|_| Sha256::digest(&bytes).into())
    }

    /// The same store, trusting the checkpoint files whose SHA-256 is
    /// `digests[global index]`, as found by [`Self::verify`] or returned by
    /// [`Self::save`] (one per unit of the plan, None for a unit not
    /// verified): [`Self::load`] then only parses them. A merge checks
    /// every unit once before it writes anything (or takes the digests of
    /// the checkpoints its own run wrote), and does not pay for the checks
    /// again; a file changed since is checked in full.
    pub fn with_verified(mut self, digests: Vec<Option<[u8; 32]>>) -> Self {
        self.verified = Some(Arc::new(digests));
        self
    }

    /// The checkpoint in `bytes` if it is valid for `unit` (see
    /// [`Self::load`]), with its rows block.
    fn check(plan: &Plan, unit: UnitId, bytes: &[u8]) -> Option<(Checkpoint, Vec<u8>)> {
        let map = &plan.maps()[unit.map];
        let global = map.first_unit() + unit.index;
        let checkpoint: Checkpoint = serde_json::from_slice(bytes).ok()?;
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
        (count == checkpoint.rows && judder_results::sha256_hex(&rows) == checkpoint.rows_sha256)
            .then_some((checkpoint, rows))
    }

    /// The rows block of a loaded unit: the file written with it when its
    /// checksum matches, else the block formatted again from the unit's
    /// (verified) cells, which is then written back.
    pub fn rows(&self, plan: &Plan, unit: UnitId, checkpoint: &Checkpoint) -> Result<Vec<u8>, SweepError> {
        let path = self.rows_path(checkpoint.unit.index);
        if let Ok(bytes) = std::fs::read(&path)
            && judder_results::sha256_hex(&bytes) == checkpoint.rows_sha256
        {
            return Ok(bytes);
        }
        let (bytes, _) = unit_rows(plan, unit, &checkpoint.unit);
        judder_io::atomic_write_unsynced(&path, &bytes)?;
        Ok(bytes)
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
    let rows = unit_root_rows(plan, unit, result);
    (rows_block(&rows), rows.len() as u64)
}

/// The rows of [`unit_rows`] as structs (for roots.parquet).
pub fn unit_root_rows(plan: &Plan, unit: UnitId, result: &UnitResult) -> Vec<RootRow> {
    let def = plan.maps()[unit.map].def();
    let strips = def.hot_spots().len();
    let per_strip = result.cells.len() / strips.max(1);
    let mut rows = Vec::with_capacity(result.cells.len() * 3);
    for j in 0..per_strip {
        for strip in 0..strips {
            let cell = &result.cells[strip * per_strip + j];
            let speed = def.speeds().at(cell.speed_index as usize);
            for branch in Branch::ALL {
                for root in cell.roots.iter().filter(|r| r.branch == branch) {
                    rows.push(RootRow {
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
    rows
}
