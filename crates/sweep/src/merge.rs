//! Assembling the files of a map from its units' checkpoints: roots.csv
//! and/or roots.parquet, bands.json, rates.csv and summary.json.

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::{Mutex, PoisonError};
use std::time::Instant;

use judder_io::{AtomicFile, ParamsDocument};
use judder_model::{ThermalRates, natural_modes};
use judder_results::{
    BANDS_JSON, BandsFile, CRITICAL_SPEEDS_CSV, Counts, FileEntry, GROWTH_MAP_CSV, HashingWriter,
    NaturalModeDoc, PEAKS_CSV, RATES_CSV, ROOTS_CSV, RateRow, RootRow, RootsFormat, RootsParquetWriter, Row,
    RunInfo, SENSITIVITIES_JSON, SUMMARY_JSON, SWEEP_RUN, Summary, SweepInfo, UnitResult, WorkStats,
    begin_run, finish_run, rows_block, to_json_text,
};

use crate::bands::BandAnalysis;
use crate::plan::{Plan, UnitId};
use crate::store::Store;
use crate::{RatesSpec, SweepError};

/// How the run that produced the checkpoints went, for summary.json's `run`.
#[derive(Debug, Clone)]
pub struct RunContext {
    /// When the run started.
    pub started: Instant,
    /// Seconds spent computing the units.
    pub grid_s: f64,
    /// Worker threads.
    pub threads: usize,
    /// Units taken from checkpoints.
    pub resumed_units: usize,
    /// The shards of a sharded run, by index (`judder merge`); None for an
    /// unsharded run.
    pub shards: Option<Vec<judder_results::ShardRunInfo>>,
    /// Which roots files to write: roots.csv, roots.parquet or both.
    pub roots: RootsFormat,
}

/// What a map's merge wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct MapReport {
    /// The summary written to summary.json.
    pub summary: Summary,
    /// The bands written to bands.json.
    pub bands: BandsFile,
}

/// Checks that every unit of map `map` has a valid checkpoint in `store`,
/// then streams the units in order: their row blocks into roots.csv, their
/// cells into the band analysis, their rates into rates.csv (thermal-rates
/// mode). Memory holds one unit at a time, whatever the grid. The bands are
/// refined and bands.json and summary.json written last. Nothing is
/// written when a unit is missing.
pub fn merge_map(
    plan: &Plan,
    map: usize,
    store: &Store,
    out: &Path,
    run: RunContext,
) -> Result<MapReport, SweepError> {
    merge_map_with(plan, map, store, out, run, &[])
}

/// As [`merge_map`], also writing (and recording in the manifest) the files
/// `extra` (name, bytes), e.g. a study set's own sweep file.
pub fn merge_map_with(
    plan: &Plan,
    map: usize,
    store: &Store,
    out: &Path,
    run: RunContext,
    extra: &[(&str, Vec<u8>)],
) -> Result<MapReport, SweepError> {
    let mut merger = MapMerger::create(plan, map, out, run.roots)?;
    merger.merge_rest(store, BTreeMap::new())?;
    merger.finish(out, run, extra)
}

/// A map's merge under way: the streamed files (roots, growth map, rates)
/// open as temporary files and the band analysis, fed the units strictly
/// in order ([`Self::consume`]), then finished into the committed files
/// and the manifest ([`Self::finish`]). [`merge_map`] feeds it from the
/// checkpoints; a sweep run feeds it the units its workers compute as they
/// come in order ([`MergeBeside`]), so that the merge's serial work
/// runs beside the grid instead of after it. Either way the files are the
/// same bytes: a unit's rows come from the same result.
pub struct MapMerger<'a> {
    plan: &'a Plan,
    map: usize,
    roots_file: Option<HashedFile>,
    parquet_file: Option<RootsParquetWriter>,
    map_file: HashedFile,
    rates_file: Option<HashedFile>,
    analysis: BandAnalysis<'a>,
    work: WorkStats,
    roots: u64,
    /// Local index of the next unit to consume.
    next: usize,
    /// Units consumed since the syncing thread was last told.
    unsynced: usize,
    /// Tells the syncing thread that a batch was written; it ends with an
    /// error or when this is dropped.
    batch_written: Option<std::sync::mpsc::Sender<()>>,
    syncing: Option<std::thread::JoinHandle<Result<(), SweepError>>>,
}

impl<'a> MapMerger<'a> {
    /// Creates the streamed files of map `map` in `out` (as temporary files:
    /// nothing is in place before [`Self::finish`]) and writes their header
    /// lines; `roots` says which roots files.
    pub fn create(plan: &'a Plan, map: usize, out: &Path, roots: RootsFormat) -> Result<Self, SweepError> {
        let def = plan.maps()[map].def();
        let mut roots_file = if roots.csv() { Some(HashedFile::create(out, ROOTS_CSV)?) } else { None };
        let parquet_file = if roots.parquet() { Some(RootsParquetWriter::create(out)?) } else { None };
        let mut map_file = HashedFile::create(out, GROWTH_MAP_CSV)?;
        let header: Vec<String> = std::iter::once("speed_hz".to_owned())
            .chain(def.hot_spots().iter().map(|n| format!("n{n}")))
            .collect();
        map_file.write(format!("{}\n", header.join(",")).as_bytes(), 1)?;
        let thermal = matches!(def.rates(), RatesSpec::Thermal { .. });
        let mut rates_file = if thermal { Some(HashedFile::create(out, RATES_CSV)?) } else { None };
        if let Some(file) = roots_file.as_mut() {
            file.write(format!("{}\n", RootRow::header_line()).as_bytes(), 1)?;
        }
        if let Some(file) = rates_file.as_mut() {
            file.write(format!("{}\n", RateRow::header_line()).as_bytes(), 1)?;
        }
        // What each batch wrote goes to the disk on a thread of its own
        // (tens of ms for the paper sweep's 57 MB), so that the syncs
        // before the commit have only the last batch to wait for.
        let handles = roots_file
            .iter()
            .chain([&map_file])
            .chain(rates_file.iter())
            .map(HashedFile::sync_handle)
            .collect::<Result<Vec<_>, _>>()?;
        let (batch_written, batches_written) = std::sync::mpsc::channel::<()>();
        let syncing = std::thread::spawn(move || sync_while_written(&handles, &batches_written));
        Ok(Self {
            plan,
            map,
            roots_file,
            parquet_file,
            map_file,
            rates_file,
            analysis: BandAnalysis::new(def),
            work: WorkStats::default(),
            roots: 0,
            next: 0,
            unsynced: 0,
            batch_written: Some(batch_written),
            syncing: Some(syncing),
        })
    }

    /// The next unit to consume; None when all were.
    pub fn next_unit(&self) -> Option<UnitId> {
        (self.next < self.plan.maps()[self.map].units()).then_some(UnitId { map: self.map, index: self.next })
    }

    /// Writes the next unit's rows into the streamed files and its cells
    /// into the band analysis.
    ///
    /// # Panics
    /// When `loaded` is not the next unit ([`Self::next_unit`]).
    pub fn consume(&mut self, loaded: LoadedUnit) -> Result<(), SweepError> {
        let LoadedUnit { unit, result, rows, row_count, root_rows, growth_map } = loaded;
        assert_eq!(Some(unit), self.next_unit(), "units are merged in order");
        let m = &self.plan.maps()[self.map];
        let def = m.def();
        if let Some(file) = self.roots_file.as_mut() {
            file.write(&rows, row_count)?;
        }
        if let Some(file) = self.parquet_file.as_mut() {
            file.write_group(&root_rows)?;
        }
        self.map_file.write(&growth_map, m.unit_speeds(unit.index).len() as u64)?;
        self.roots += row_count;
        self.work.add(&result.stats);
        let strips = def.hot_spots().len();
        let per_strip = result.cells.len() / strips;
        let mut rate_rows = Vec::new();
        for (j, k) in m.unit_speeds(unit.index).enumerate() {
            let cells: Vec<&judder_results::Cell> =
                (0..strips).map(|strip| &result.cells[strip * per_strip + j]).collect();
            let rates = match def.rates() {
                RatesSpec::Fixed { alpha, beta } => ThermalRates { alpha, beta },
                RatesSpec::Thermal { .. } => {
                    let [alpha, beta] = result.rates[j];
                    rate_rows.push(RateRow { speed_hz: def.speeds().at(k), alpha, beta });
                    ThermalRates { alpha, beta }
                }
            };
            self.analysis.push(k, &cells, rates);
        }
        if let Some(file) = self.rates_file.as_mut() {
            file.write(&rows_block(&rate_rows), rate_rows.len() as u64)?;
        }
        self.next += 1;
        self.unsynced += 1;
        if self.unsynced >= LOAD_BATCH_PER_THREAD * rayon::current_num_threads() {
            self.unsynced = 0;
            if let Some(sender) = &self.batch_written {
                // The syncing thread only ends with an error, which
                // `finish` returns.
                let _ = sender.send(());
            }
        }
        Ok(())
    }

    /// Consumes every unit not consumed yet, in order: those in `pending`
    /// (by local index) as they are, the others loaded from `store` (read,
    /// checked, growth-map rows formatted) a batch at a time on the pool
    /// while the previous batch is written, so that memory holds two
    /// batches whatever the grid. The first unit without a valid
    /// checkpoint is an error.
    pub fn merge_rest(
        &mut self,
        store: &Store,
        mut pending: BTreeMap<usize, LoadedUnit>,
    ) -> Result<(), SweepError> {
        let map = self.map;
        let plan = self.plan;
        let parquet = self.parquet_file.is_some();
        let units: Vec<UnitId> =
            (self.next..plan.maps()[map].units()).map(|index| UnitId { map, index }).collect();
        let batches: Vec<&[UnitId]> =
            units.chunks(LOAD_BATCH_PER_THREAD * rayon::current_num_threads()).collect();
        // Each batch's units that wait in `pending`, by position.
        let mut take = |batch: &[UnitId]| -> Vec<Option<LoadedUnit>> {
            batch.iter().map(|unit| pending.remove(&unit.index)).collect()
        };
        let mut next = match batches.first() {
            Some(batch) => load_units(plan, store, batch, take(batch), parquet)?,
            None => Vec::new(),
        };
        for k in 0..batches.len() {
            let current = std::mem::take(&mut next);
            let after = batches.get(k + 1).map(|&batch| (batch, take(batch)));
            let (written, loaded) = rayon::join(
                || current.into_iter().try_for_each(|unit| self.consume(unit)),
                || {
                    after.map_or(Ok(Vec::new()), |(batch, taken)| {
                        load_units(plan, store, batch, taken, parquet)
                    })
                },
            );
            written?;
            next = loaded?;
        }
        Ok(())
    }

    /// Refines the bands and commits every file of the map into `out`
    /// (plus `extra`, name and bytes), summary.json and the manifest last.
    ///
    /// # Panics
    /// When a unit was not consumed.
    pub fn finish(
        mut self,
        out: &Path,
        run: RunContext,
        extra: &[(&str, Vec<u8>)],
    ) -> Result<MapReport, SweepError> {
        assert_eq!(self.next_unit(), None, "every unit is merged before the files are committed");
        drop(self.batch_written.take());
        self.syncing
            .take()
            .expect("the syncing thread runs until finish")
            .join()
            .expect("syncing files does not panic")?;
        let MapMerger {
            plan,
            map,
            mut roots_file,
            parquet_file,
            mut map_file,
            mut rates_file,
            analysis,
            work,
            roots,
            ..
        } = self;
        let m = &plan.maps()[map];
        let def = m.def();
        let strips = def.hot_spots().len();
        begin_run(out, SWEEP_RUN)?;
        let mut files = Vec::with_capacity(extra.len() + 8);
        for (name, bytes) in extra {
            judder_io::atomic_write(&out.join(name), bytes)?;
            files.push(FileEntry::of_bytes(name, bytes));
        }
        // The streamed files go to the disk (their fsync, tens of ms for the
        // paper sweep's 57 MB) on another thread while the bands are refined.
        let (bands_output, bands_s, synced) = std::thread::scope(|scope| {
            let syncing = scope.spawn(|| {
                roots_file
                    .iter_mut()
                    .chain([&mut map_file])
                    .chain(rates_file.iter_mut())
                    .try_for_each(HashedFile::sync)
            });
            let bands_started = Instant::now();
            let bands_output = analysis.finish();
            let bands_s = bands_started.elapsed().as_secs_f64();
            (bands_output, bands_s, syncing.join().expect("syncing files does not panic"))
        });
        synced?;
        let crate::bands::BandsOutput { bands, stats: band_stats, sensitivities } = bands_output;
        if let Some(file) = roots_file {
            files.push(file.commit()?);
        }
        if let Some(file) = parquet_file {
            files.push(file.commit()?);
        }
        files.push(map_file.commit()?);
        if let Some(file) = rates_file {
            files.push(file.commit()?);
        }
        let bands_file = BandsFile::new(bands, def.threshold_growth_per_s());
        files.push(write_document(out, BANDS_JSON, &bands_file)?);
        if let Some(sensitivities) = &sensitivities {
            files.push(write_document(out, SENSITIVITIES_JSON, sensitivities)?);
        }
        let grid = [def.speeds().at(0), def.speeds().at(def.speeds().len() - 1)];
        files.push(write_table(out, CRITICAL_SPEEDS_CSV, &bands_file.critical_speed_rows())?);
        files.push(write_table(out, PEAKS_CSV, &bands_file.peak_rows(grid))?);
        let speeds = def.speeds();
        let summary = Summary {
            schema_version: judder_results::SCHEMA_VERSION,
            program: format!("judder {}", env!("CARGO_PKG_VERSION")),
            sweep: SweepInfo {
                name: def.name().to_owned(),
                file_sha256: def.file_sha256().to_owned(),
                definition: serde_json::to_value(def.file()).expect("sweep files serialise"),
                speeds: speeds.len(),
                speed_range_hz: [speeds.at(0), speeds.at(speeds.len() - 1)],
                hot_spot_numbers: strips,
                fingerprint: m.fingerprint().to_owned(),
            },
            params: ParamsDocument::full(def.params()),
            natural_modes: natural_modes(&def.params().mechanical)
                .iter()
                .map(|mode| NaturalModeDoc { frequency_hz: mode.frequency_hz, shape: mode.shape })
                .collect(),
            vehicle: def.vehicle().map(judder_io::VehicleSection),
            counts: Counts { roots, work, bands: band_stats },
            run: RunInfo {
                wall_time_s: run.started.elapsed().as_secs_f64(),
                // A merge computes nothing (its own grid_s is 0): the grid took
                // as long as its longest shard.
                grid_s: match &run.shards {
                    Some(shards) => shards.iter().map(|s| s.grid_s).fold(run.grid_s, f64::max),
                    None => run.grid_s,
                },
                bands_s,
                write_s: run.started.elapsed().as_secs_f64() - run.grid_s,
                threads: run.threads,
                resumed_units: run.resumed_units,
                shards: run.shards,
            },
        };
        files.push(write_document(out, SUMMARY_JSON, &summary)?);
        finish_run(out, SWEEP_RUN, m.fingerprint(), files)?;
        Ok(MapReport { summary, bands: bands_file })
    }
}

/// Units held at most by a [`MergeBeside`], per worker thread; beyond that
/// the one furthest ahead of the merge is left to its checkpoint (the
/// merge loads it from there), so that memory stays bounded when one unit
/// takes long.
pub const PENDING_PER_THREAD: usize = 4;

/// A map's merge run beside the execution of its units: the units offered
/// as they are computed, in whatever order ([`Self::offer`]), are merged in
/// order by whichever worker finds the merger free; the others go back to
/// computing. The streamed files are created when the first unit is
/// merged. [`Self::finish`] merges the rest from the store (units resumed
/// from checkpoints, units the merge fell behind on) and commits.
pub struct MergeBeside<'a> {
    plan: &'a Plan,
    map: usize,
    out: &'a Path,
    roots: RootsFormat,
    merger: Mutex<Option<MapMerger<'a>>>,
    /// Units offered and not merged yet, by local index.
    pending: Mutex<BTreeMap<usize, LoadedUnit>>,
}

impl<'a> MergeBeside<'a> {
    /// The merge of map `map` of `plan` into `out`, writing the roots files
    /// `roots`; nothing is created yet.
    pub fn new(plan: &'a Plan, map: usize, out: &'a Path, roots: RootsFormat) -> Self {
        Self { plan, map, out, roots, merger: Mutex::new(None), pending: Mutex::new(BTreeMap::new()) }
    }

    /// Takes unit `loaded` (computed just now): it waits until the units
    /// before it are merged, and every unit that is next is merged now if
    /// the merger is free.
    pub fn offer(&self, loaded: LoadedUnit) -> Result<(), SweepError> {
        let lock = || self.pending.lock().unwrap_or_else(PoisonError::into_inner);
        {
            let mut pending = lock();
            pending.insert(loaded.unit.index, loaded);
            if pending.len() > PENDING_PER_THREAD * rayon::current_num_threads() {
                pending.pop_last();
            }
        }
        loop {
            // Busy: its holder merges what is next. Poisoned: the panic that
            // poisoned it ends the run.
            let Ok(mut merger) = self.merger.try_lock() else { return Ok(()) };
            let mut next = merger.as_ref().map_or(Some(0), |m| m.next_unit().map(|unit| unit.index));
            while let Some(index) = next {
                let Some(loaded) = lock().remove(&index) else { break };
                let merging = match merger.as_mut() {
                    Some(merging) => merging,
                    None => merger.insert(MapMerger::create(self.plan, self.map, self.out, self.roots)?),
                };
                merging.consume(loaded)?;
                next = merging.next_unit().map(|unit| unit.index);
            }
            drop(merger);
            // A unit that came in after the last look, while the merger was
            // held, would otherwise wait for the next unit to finish.
            match next {
                Some(index) if lock().contains_key(&index) => continue,
                _ => return Ok(()),
            }
        }
    }

    /// Merges the units not merged yet from `store` ([`MapMerger::merge_rest`])
    /// and commits the files ([`MapMerger::finish`]).
    pub fn finish(
        self,
        store: &Store,
        run: RunContext,
        extra: &[(&str, Vec<u8>)],
    ) -> Result<MapReport, SweepError> {
        let pending = self.pending.into_inner().unwrap_or_else(PoisonError::into_inner);
        let mut merger = match self.merger.into_inner().unwrap_or_else(PoisonError::into_inner) {
            Some(merger) => merger,
            None => MapMerger::create(self.plan, self.map, self.out, self.roots)?,
        };
        merger.merge_rest(store, pending)?;
        merger.finish(self.out, run, extra)
    }
}

/// Units a merge loads at once per worker thread.
const LOAD_BATCH_PER_THREAD: usize = 2;

/// A unit ready for the merge: its results, its block of roots.csv and its
/// rows of growth_map.csv.
pub struct LoadedUnit {
    unit: UnitId,
    result: UnitResult,
    /// Its block of roots.csv, of `row_count` rows.
    rows: Vec<u8>,
    row_count: u64,
    /// Its rows for roots.parquet (empty when none is written).
    root_rows: Vec<RootRow>,
    /// Its rows of growth_map.csv.
    growth_map: Vec<u8>,
}

impl LoadedUnit {
    /// A unit of `plan` just computed (`result`) with its block of
    /// roots.csv (`rows`, `row_count` rows): formats its growth-map rows,
    /// and with `parquet` its rows as structs.
    pub fn computed(
        plan: &Plan,
        unit: UnitId,
        result: UnitResult,
        rows: Vec<u8>,
        row_count: u64,
        parquet: bool,
    ) -> Self {
        let m = &plan.maps()[unit.map];
        let strips = m.def().hot_spots().len();
        let per_strip = result.cells.len() / strips;
        let mut growth_map = Vec::new();
        for (j, k) in m.unit_speeds(unit.index).enumerate() {
            let at: Vec<&judder_results::Cell> =
                (0..strips).map(|strip| &result.cells[strip * per_strip + j]).collect();
            append_growth_map_row(&mut growth_map, m.def().speeds().at(k), &at);
        }
        let root_rows = if parquet { crate::store::unit_root_rows(plan, unit, &result) } else { Vec::new() };
        Self { unit, result, rows, row_count, root_rows, growth_map }
    }
}

/// Loads `batch` on the current pool, in order: each unit's `taken` entry
/// where it has one, else its valid checkpoint and rows block from `store`
/// ([`LoadedUnit::computed`] from there); the first unit (in order) without
/// a valid checkpoint is an error.
fn load_units(
    plan: &Plan,
    store: &Store,
    batch: &[UnitId],
    taken: Vec<Option<LoadedUnit>>,
    parquet: bool,
) -> Result<Vec<LoadedUnit>, SweepError> {
    use rayon::prelude::*;
    let loaded: Vec<Result<LoadedUnit, SweepError>> = batch
        .par_iter()
        .zip(taken)
        .with_max_len(1)
        .map(|(&unit, taken)| {
            if let Some(loaded) = taken {
                return Ok(loaded);
            }
            let global = plan.maps()[unit.map].first_unit() + unit.index;
            let (checkpoint, rows) = store
                .load_with_rows(plan, unit)
                .ok_or_else(|| SweepError::MissingUnit { dir: store.unit_dir(global), unit: global })?;
            Ok(LoadedUnit::computed(plan, unit, checkpoint.unit, rows, checkpoint.rows, parquet))
        })
        .collect();
    loaded.into_iter().collect()
}

/// A result file written atomically while its length and SHA-256 are
/// taken, for the manifest.
struct HashedFile {
    name: &'static str,
    path: std::path::PathBuf,
    file: AtomicFile,
    hasher: HashingWriter<std::io::Sink>,
    lines: u64,
}

impl HashedFile {
    fn create(dir: &Path, name: &'static str) -> Result<Self, SweepError> {
        let path = dir.join(name);
        Ok(Self {
            name,
            file: AtomicFile::create(&path)?,
            path,
            hasher: HashingWriter::new(std::io::sink()),
            lines: 0,
        })
    }

    /// Appends `bytes`, which hold `lines` lines (the caller knows how many
    /// rows it formatted; counting the newlines again cost a tenth of a
    /// paper sweep's merge).
    fn write(&mut self, bytes: &[u8], lines: u64) -> Result<(), SweepError> {
        use std::io::Write as _;
        debug_assert_eq!(bytes.iter().filter(|&&b| b == b'\n').count() as u64, lines);
        self.hasher.write_all(bytes).expect("a sink accepts everything");
        self.lines += lines;
        self.file
            .writer()
            .write_all(bytes)
            .map_err(|source| SweepError::Io(judder_io::IoError::Write { path: self.path.clone(), source }))
    }

    /// [`AtomicFile::sync_handle`].
    fn sync_handle(&self) -> Result<judder_io::SyncHandle, SweepError> {
        Ok(self.file.sync_handle()?)
    }

    /// Syncs what was written so far ([`AtomicFile::sync`]).
    fn sync(&mut self) -> Result<(), SweepError> {
        Ok(self.file.sync()?)
    }

    fn commit(self) -> Result<FileEntry, SweepError> {
        let (sha256, bytes) = self.hasher.digest();
        self.file.commit()?;
        Ok(FileEntry { name: self.name.to_owned(), bytes, sha256, rows: Some(self.lines.saturating_sub(1)) })
    }
}

/// Syncs the files of `handles` each time a batch was written (once for
/// batches that came in while it synced), until the merge drops the sender.
fn sync_while_written(
    handles: &[judder_io::SyncHandle],
    batches_written: &std::sync::mpsc::Receiver<()>,
) -> Result<(), SweepError> {
    while batches_written.recv().is_ok() {
        while batches_written.try_recv().is_ok() {}
        for handle in handles {
            handle.sync_data()?;
        }
    }
    Ok(())
}

/// Writes a JSON document atomically and returns its manifest entry.
fn write_document<T: serde::Serialize>(dir: &Path, name: &str, value: &T) -> Result<FileEntry, SweepError> {
    let text = to_json_text(value);
    judder_io::atomic_write(&dir.join(name), text.as_bytes())?;
    Ok(FileEntry::of_bytes(name, text.as_bytes()))
}

/// Appends one row of growth_map.csv to `out`: the speed, then the growth
/// rate σω (1/s) of each strip's rightmost root, empty where the cell is not
/// certified or holds no root in the σ region; numbers in the shortest
/// round-trip text of every file ([`judder_results::format::write_shortest`]).
fn append_growth_map_row(out: &mut Vec<u8>, speed_hz: f64, cells: &[&judder_results::Cell]) {
    use judder_results::format::append_shortest;
    append_shortest(out, speed_hz);
    for cell in cells {
        out.push(b',');
        if cell.certified
            && let Some(root) = cell.roots.first()
        {
            append_shortest(out, root.sigma * std::f64::consts::TAU * speed_hz);
        }
    }
    out.push(b'\n');
}

/// Writes a CSV table atomically and returns its manifest entry.
fn write_table<R: Row>(dir: &Path, name: &str, rows: &[R]) -> Result<FileEntry, SweepError> {
    let mut bytes = format!("{}\n", R::header_line()).into_bytes();
    judder_results::write_rows(&mut bytes, rows).expect("writing to memory cannot fail");
    judder_io::atomic_write(&dir.join(name), &bytes)?;
    Ok(FileEntry::of_bytes(name, &bytes))
}
