//! Assembling the files of a map from its units' checkpoints: roots.csv
//! and/or roots.parquet, bands.json, rates.csv and summary.json.

use std::path::Path;
use std::time::Instant;

use judder_io::{AtomicFile, ParamsDocument};
use judder_model::{ThermalRates, natural_modes};
use judder_results::{
    BANDS_JSON, BandsFile, CRITICAL_SPEEDS_CSV, Counts, FileEntry, GROWTH_MAP_CSV, HashingWriter,
    NaturalModeDoc, PEAKS_CSV, RATES_CSV, ROOTS_CSV, RateRow, RootRow, RootsFormat, RootsParquetWriter, Row,
    RunInfo, SENSITIVITIES_JSON, SUMMARY_JSON, SWEEP_RUN, Summary, SweepInfo, WorkStats, begin_run,
    finish_run, rows_block, to_json_text,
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
    let m = &plan.maps()[map];
    let def = m.def();
    let units: Vec<UnitId> = (0..m.units()).map(|index| UnitId { map, index }).collect();
    let strips = def.hot_spots().len();
    let thermal = matches!(def.rates(), RatesSpec::Thermal { .. });
    // Streamed into temporary files, renamed into place after the last
    // unit: a missing unit leaves the directory as it was.
    let mut roots_file = if run.roots.csv() { Some(HashedFile::create(out, ROOTS_CSV)?) } else { None };
    let mut parquet_file = if run.roots.parquet() { Some(RootsParquetWriter::create(out)?) } else { None };
    let mut map_file = HashedFile::create(out, GROWTH_MAP_CSV)?;
    let header: Vec<String> = std::iter::once("speed_hz".to_owned())
        .chain(def.hot_spots().iter().map(|n| format!("n{n}")))
        .collect();
    map_file.write(format!("{}\n", header.join(",")).as_bytes(), 1)?;
    let mut rates_file = if thermal { Some(HashedFile::create(out, RATES_CSV)?) } else { None };
    if let Some(file) = roots_file.as_mut() {
        file.write(format!("{}\n", RootRow::header_line()).as_bytes(), 1)?;
    }
    if let Some(file) = rates_file.as_mut() {
        file.write(format!("{}\n", RateRow::header_line()).as_bytes(), 1)?;
    }
    // Handles that sync the streamed files while the merge writes them.
    let handles = roots_file
        .iter()
        .chain([&map_file])
        .chain(rates_file.iter())
        .map(HashedFile::sync_handle)
        .collect::<Result<Vec<_>, _>>()?;
    let mut analysis = BandAnalysis::new(def);
    let mut work = WorkStats::default();
    let mut roots = 0;
    let mut consume = |loaded: Vec<LoadedUnit>| -> Result<(), SweepError> {
        for LoadedUnit { unit, checkpoint, rows, root_rows, growth_map } in loaded {
            if let Some(file) = roots_file.as_mut() {
                file.write(&rows, checkpoint.rows)?;
            }
            if let Some(file) = parquet_file.as_mut() {
                file.write_group(&root_rows)?;
            }
            map_file.write(&growth_map, m.unit_speeds(unit.index).len() as u64)?;
            roots += checkpoint.rows;
            let result = &checkpoint.unit;
            work.add(&result.stats);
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
                analysis.push(k, &cells, rates);
            }
            if let Some(file) = rates_file.as_mut() {
                file.write(&rows_block(&rate_rows), rate_rows.len() as u64)?;
            }
        }
        Ok(())
    };
    // Units are loaded (read, checked, growth-map rows formatted) a batch
    // at a time on the pool while the previous batch is written, so memory
    // holds two batches whatever the grid. What each batch wrote goes to the
    // disk on a thread of its own meanwhile (tens of ms for the paper
    // sweep's 57 MB), so that the syncs before the commit have only the
    // last batch to wait for.
    let batches: Vec<&[UnitId]> =
        units.chunks(LOAD_BATCH_PER_THREAD * rayon::current_num_threads()).collect();
    let (batch_written, batches_written) = std::sync::mpsc::channel::<()>();
    std::thread::scope(|scope| {
        let syncing = scope.spawn(move || sync_while_written(&handles, &batches_written));
        let mut next = match batches.first() {
            Some(batch) => load_units(plan, store, batch, run.roots.parquet())?,
            None => Vec::new(),
        };
        for k in 0..batches.len() {
            let current = std::mem::take(&mut next);
            let (written, loaded) = rayon::join(
                || consume(current),
                || {
                    batches
                        .get(k + 1)
                        .map_or(Ok(Vec::new()), |batch| load_units(plan, store, batch, run.roots.parquet()))
                },
            );
            written?;
            next = loaded?;
            // The syncing thread only ends with an error, returned below.
            let _ = batch_written.send(());
        }
        drop(batch_written);
        syncing.join().expect("syncing files does not panic")
    })?;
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

/// Units a merge loads at once per worker thread.
const LOAD_BATCH_PER_THREAD: usize = 2;

/// A unit read back for the merge.
struct LoadedUnit {
    unit: UnitId,
    checkpoint: judder_results::Checkpoint,
    /// Its block of roots.csv.
    rows: Vec<u8>,
    /// Its rows for roots.parquet (empty when none is written).
    root_rows: Vec<RootRow>,
    /// Its rows of growth_map.csv.
    growth_map: Vec<u8>,
}

/// Loads `batch` on the current pool, in order: each unit's valid
/// checkpoint, rows block and growth-map rows; the first unit (in order)
/// without a valid checkpoint is an error. With `parquet`, also each unit's
/// rows as structs.
fn load_units(
    plan: &Plan,
    store: &Store,
    batch: &[UnitId],
    parquet: bool,
) -> Result<Vec<LoadedUnit>, SweepError> {
    use rayon::prelude::*;
    let loaded: Vec<Result<LoadedUnit, SweepError>> = batch
        .par_iter()
        .with_max_len(1)
        .map(|&unit| {
            let m = &plan.maps()[unit.map];
            let global = m.first_unit() + unit.index;
            let (checkpoint, rows) = store
                .load_with_rows(plan, unit)?
                .ok_or_else(|| SweepError::MissingUnit { dir: store.unit_dir(global), unit: global })?;
            let strips = m.def().hot_spots().len();
            let cells = &checkpoint.unit.cells;
            let per_strip = cells.len() / strips;
            let mut growth_map = Vec::new();
            for (j, k) in m.unit_speeds(unit.index).enumerate() {
                let at: Vec<&judder_results::Cell> =
                    (0..strips).map(|strip| &cells[strip * per_strip + j]).collect();
                append_growth_map_row(&mut growth_map, m.def().speeds().at(k), &at);
            }
            let root_rows =
                if parquet { crate::store::unit_root_rows(plan, unit, &checkpoint.unit) } else { Vec::new() };
            Ok(LoadedUnit { unit, checkpoint, rows, root_rows, growth_map })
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
