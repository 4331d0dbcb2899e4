//! Assembling the files of a map from its units' checkpoints: roots.csv,
//! bands.json, rates.csv and summary.json.

use std::path::Path;
use std::time::Instant;

use judder_io::ParamsDocument;
use judder_model::{ThermalRates, natural_modes};
use judder_results::{
    BANDS_JSON, BandsFile, Counts, NaturalModeDoc, RATES_CSV, ROOTS_CSV, RateRow, RootRow, Row, RunInfo,
    SUMMARY_JSON, Summary, SweepInfo, WorkStats, write_csv, write_json,
};

use crate::bands::{self, Grid};
use crate::plan::{Plan, UnitId};
use crate::store::Store;
use crate::{RatesSpec, SweepError};

/// How the run that produced the checkpoints went, for summary.json's `run`.
#[derive(Debug, Clone, Copy)]
pub struct RunContext {
    /// When the run started.
    pub started: Instant,
    /// Seconds spent computing the units.
    pub grid_s: f64,
    /// Worker threads.
    pub threads: usize,
    /// Units taken from checkpoints.
    pub resumed_units: usize,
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
/// assembles the map's cells by unit index, analyses the bands and writes
/// roots.csv (the units' row blocks in unit order), bands.json, rates.csv
/// (thermal-rates mode) and summary.json into `out`. Nothing is written
/// when a unit is missing.
pub fn merge_map(
    plan: &Plan,
    map: usize,
    store: &Store,
    out: &Path,
    run: RunContext,
) -> Result<MapReport, SweepError> {
    let m = &plan.maps()[map];
    let def = m.def();
    let units: Vec<UnitId> = (0..m.units()).map(|index| UnitId { map, index }).collect();
    let strips = def.hot_spots().len();
    let mut cells = vec![Vec::with_capacity(def.speeds().len()); strips];
    let mut rates: Vec<ThermalRates> = Vec::with_capacity(def.speeds().len());
    let mut work = WorkStats::default();
    for &unit in &units {
        let result = store.load(plan, unit).ok_or_else(|| SweepError::MissingUnit {
            dir: store.dir().to_owned(),
            unit: m.first_unit() + unit.index,
        })?;
        work.add(&result.stats);
        let per_strip = result.cells.len() / strips;
        for (strip, chunk) in result.cells.chunks(per_strip).enumerate() {
            cells[strip].extend_from_slice(chunk);
        }
        match def.rates() {
            RatesSpec::Fixed { alpha, beta } => {
                rates.extend(std::iter::repeat_n(ThermalRates { alpha, beta }, per_strip));
            }
            RatesSpec::Thermal { .. } => {
                rates.extend(result.rates.iter().map(|&[alpha, beta]| ThermalRates { alpha, beta }));
            }
        }
    }
    let grid = Grid { def, rates: &rates, cells };
    // The band analysis (compute) overlaps writing roots.csv (I/O: the
    // units' row blocks, formatted by the workers, copied in order).
    let bands_started = Instant::now();
    let ((bands, band_stats, bands_s), rows) = rayon::join(
        || {
            let (bands, stats) = bands::analyse(&grid);
            (bands, stats, bands_started.elapsed().as_secs_f64())
        },
        || write_roots(&out.join(ROOTS_CSV), store, plan, &units),
    );
    let roots = rows?;
    let bands_file = BandsFile::new(bands);
    write_json(&out.join(BANDS_JSON), &bands_file)?;
    if matches!(def.rates(), RatesSpec::Thermal { .. }) {
        let rows: Vec<RateRow> = def
            .speeds()
            .iter()
            .zip(&rates)
            .map(|(speed_hz, r)| RateRow { speed_hz, alpha: r.alpha, beta: r.beta })
            .collect();
        write_csv(&out.join(RATES_CSV), &rows)?;
    }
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
        counts: Counts { roots, work, bands: band_stats },
        run: RunInfo {
            wall_time_s: run.started.elapsed().as_secs_f64(),
            grid_s: run.grid_s,
            bands_s,
            write_s: run.started.elapsed().as_secs_f64() - run.grid_s,
            threads: run.threads,
            resumed_units: run.resumed_units,
        },
    };
    write_json(&out.join(SUMMARY_JSON), &summary)?;
    Ok(MapReport { summary, bands: bands_file })
}

/// Writes roots.csv (atomically, durably): the header, then the row blocks
/// of `units` in order; returns the number of rows.
fn write_roots(path: &Path, store: &Store, plan: &Plan, units: &[UnitId]) -> Result<u64, SweepError> {
    let mut rows = 0;
    judder_io::atomic_write_with(path, |w| {
        writeln!(w, "{}", RootRow::header_line())?;
        for &unit in units {
            let global = plan.maps()[unit.map].first_unit() + unit.index;
            let bytes = std::fs::read(store.rows_path(global))?;
            rows += bytes.iter().filter(|&&b| b == b'\n').count() as u64;
            w.write_all(&bytes)?;
        }
        Ok(())
    })?;
    Ok(rows)
}
