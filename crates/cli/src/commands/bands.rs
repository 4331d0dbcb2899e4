//! `judder bands`: the bands and peaks of a finished sweep.

use std::path::{Path, PathBuf};

use judder_results::format::engineering;
use judder_results::{
    BANDS_JSON, Band, BandsFile, Interval, STUDY_CSV, STUDY_JSON, STUDY_RUN, SUMMARY_JSON, SWEEP_RUN,
    SpeedScale, StudyDoc, StudyRow, Summary, read_study_table, verify_run,
};

use super::{UnitsArg, print_json};
use crate::failure::{Failure, InputContext};
use crate::output::{out, outln};
use crate::table::Table;

/// Unstable speed bands and growth peaks of a sweep, most dangerous first.
///
/// Reads DIR/bands.json and lists every (hot-spot number, series) ordered by
/// its peak growth rate σω (1/s), largest first: the unstable speed intervals
/// (critical speeds; "start"/"end" where an interval runs to the edge of the
/// grid) and the peak with its judder frequency ("grid edge" when the peak is
/// the first or last grid speed: the growth may rise further outside the
/// grid). The series "rightmost" is the strip's verdict (its rightmost root,
/// whatever its label). With a growth threshold (--threshold, or the sweep
/// file's "threshold_growth_per_s"), bands whose peak exceeds it are marked
/// dangerous.
/// On a study's directory: each set's most dangerous bands (--set N: one
/// set's whole table).
#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    /// Results directory of `judder sweep` (a sweep or a study).
    #[arg(value_name = "DIR")]
    dir: PathBuf,
    /// Print bands.json's content, sorted the same way, as JSON.
    #[arg(long, conflicts_with = "csv")]
    json: bool,
    /// Print the ranked table as CSV (RFC 4180, a header row, speeds in
    /// --units, numbers in full precision) for a spreadsheet.
    #[arg(long)]
    csv: bool,
    /// Show only the first N rows (of a study: per set; default 3).
    #[arg(long, value_name = "N")]
    top: Option<usize>,
    /// Of a study: the whole table of set N (the index in study.csv).
    #[arg(long = "set", value_name = "N")]
    set: Option<usize>,
    /// Growth rate σω above which a band is dangerous, 1/s. Default: the
    /// threshold the sweep was run with (bands.json; 0 unless the sweep file
    /// gives "threshold_growth_per_s").
    #[arg(long, value_name = "G", value_parser = super::parse_threshold, allow_negative_numbers = true)]
    threshold: Option<f64>,
    /// Unit of the speeds shown (files stay in Hz); km/h needs the sweep's
    /// "vehicle": {"rolling_radius_m": …}.
    #[arg(long, value_enum, default_value_t = UnitsArg::Hz)]
    units: UnitsArg,
}

fn sorted(file: &BandsFile) -> BandsFile {
    let mut bands = file.bands.clone();
    bands.sort_by(|a, b| {
        let g = |x: &Band| x.peak.map_or(f64::NEG_INFINITY, |p| p.growth_per_s);
        g(b).total_cmp(&g(a)).then(a.hot_spots.cmp(&b.hot_spots)).then(a.branch.cmp(&b.branch))
    });
    BandsFile { bands, ..file.clone() }
}

/// How a bands table is shown.
pub struct View<'a> {
    /// The results directory (named in the "… more" line).
    pub dir: &'a Path,
    /// Rows shown, None: all.
    pub top: Option<usize>,
    /// Unit of the speeds.
    pub scale: SpeedScale,
    /// Growth above which a band is dangerous, 1/s.
    pub threshold: f64,
    /// First and last grid speed, Hz (a peak there is at the grid edge).
    pub grid: [f64; 2],
}

impl View<'_> {
    /// The view of a finished sweep in `dir`: speeds in `units`, the
    /// threshold given or bands.json's.
    pub fn of<'a>(
        dir: &'a Path,
        summary: &Summary,
        bands: &BandsFile,
        top: Option<usize>,
        units: UnitsArg,
        threshold: Option<f64>,
    ) -> Result<View<'a>, Failure> {
        let scale = SpeedScale::new(units.unit(), summary.vehicle.map(|v| v.0))
            .map_err(|message| Failure::Input(anyhow::anyhow!("{}: {message}", dir.display())))?;
        let threshold = threshold.unwrap_or(bands.threshold_growth_per_s);
        Ok(View { dir, top, scale, threshold, grid: summary.sweep.speed_range_hz })
    }

    fn speed(&self, hz: f64) -> String {
        engineering(self.scale.of_hz(hz), 7)
    }

    fn intervals(&self, intervals: &[Interval]) -> String {
        let edge = |x: Option<f64>, open: &str| x.map_or(open.to_owned(), |v| self.speed(v));
        let text: Vec<String> = intervals
            .iter()
            .map(|i| format!("{}..{}", edge(i.from_hz, "start"), edge(i.to_hz, "end")))
            .collect();
        if text.is_empty() { "stable".to_owned() } else { text.join(", ") }
    }

    fn at_edge(&self, speed_hz: f64) -> bool {
        speed_hz == self.grid[0] || speed_hz == self.grid[1]
    }
}

/// Prints the bands as a table, most dangerous first.
pub fn print_bands(file: &BandsFile, view: &View) -> Result<(), Failure> {
    let file = sorted(file);
    let unit = view.scale.symbol();
    let speed_header = format!("at speed {unit}");
    let bands_header = format!("unstable speeds {unit}");
    let danger_header = format!("dangerous (> {} 1/s)", engineering(view.threshold, 4));
    let mut table = Table::new(&[
        "N",
        "branch",
        "peak growth 1/s",
        &speed_header,
        "judder Hz",
        &bands_header,
        &danger_header,
    ]);
    let limit = view.top.unwrap_or(usize::MAX);
    for band in file.bands.iter().take(limit) {
        let (growth, speed, freq, dangerous) = match band.peak {
            None => ("-".into(), "-".into(), "-".into(), "no"),
            Some(p) => (
                engineering(p.growth_per_s, 6),
                format!(
                    "{}{}",
                    view.speed(p.speed_hz),
                    if view.at_edge(p.speed_hz) { " (grid edge)" } else { "" }
                ),
                engineering(p.frequency_hz, 6),
                if p.growth_per_s > view.threshold { "yes" } else { "no" },
            ),
        };
        table.row(vec![
            band.hot_spots.to_string(),
            band.branch.clone(),
            growth,
            speed,
            freq,
            view.intervals(&band.unstable),
            dangerous.to_owned(),
        ]);
    }
    out!("{}", table.render())?;
    if file.bands.len() > limit {
        outln!("… {} more (judder bands {} lists all)", file.bands.len() - limit, view.dir.display())?;
    }
    Ok(())
}

/// The ranked table as RFC 4180 CSV: one row per band, most dangerous
/// first, numbers in their shortest round-trip form, speeds in the view's
/// unit, an empty cell for what a band lacks.
fn print_csv(file: &BandsFile, view: &View) -> Result<(), Failure> {
    let file = sorted(file);
    let unit = match view.scale.symbol() {
        "km/h" => "kmh",
        other => other,
    }
    .to_lowercase();
    let mut text = format!(
        "rank,hot_spots,branch,peak_growth_per_s,peak_speed_{unit},peak_frequency_hz,peak_at_grid_edge,\
         dangerous,unstable_speeds_{unit}\r\n"
    );
    let number = |x: f64| format!("{x:?}");
    for (rank, band) in file.bands.iter().take(view.top.unwrap_or(usize::MAX)).enumerate() {
        let intervals: Vec<String> = band
            .unstable
            .iter()
            .map(|i| {
                let edge = |x: Option<f64>| x.map_or(String::new(), |v| number(view.scale.of_hz(v)));
                format!("{}..{}", edge(i.from_hz), edge(i.to_hz))
            })
            .collect();
        let peak = band.peak;
        let cells = [
            (rank + 1).to_string(),
            band.hot_spots.to_string(),
            band.branch.clone(),
            peak.map_or(String::new(), |p| number(p.growth_per_s)),
            peak.map_or(String::new(), |p| number(view.scale.of_hz(p.speed_hz))),
            peak.map_or(String::new(), |p| number(p.frequency_hz)),
            peak.map_or(String::new(), |p| view.at_edge(p.speed_hz).to_string()),
            peak.is_some_and(|p| p.growth_per_s > view.threshold).to_string(),
            intervals.join(" "),
        ];
        let cells: Vec<String> = cells.iter().map(|c| csv_field(c)).collect();
        text.push_str(&cells.join(","));
        text.push_str("\r\n");
    }
    out!("{text}")
}

/// A CSV field, quoted when it holds a comma, a quote or a line break
/// (RFC 4180 §2).
fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\r', '\n']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_owned()
    }
}

pub fn run(args: &Args) -> Result<(), Failure> {
    if args.dir.join(STUDY_JSON).exists() {
        verify_run(&args.dir, STUDY_RUN, &[STUDY_JSON, STUDY_CSV]).input()?;
        let doc = StudyDoc::read(&args.dir).input()?;
        let Some(index) = args.set else {
            if args.csv || args.threshold.is_some() || args.units != UnitsArg::Hz {
                return Err(anyhow::anyhow!(
                    "{}: --csv, --threshold and --units show one sweep; of a study, pick a set with --set N",
                    args.dir.display()
                ))
                .input();
            }
            return print_study(&args.dir, &doc, args.top.unwrap_or(3), args.json);
        };
        let set = doc.sets.iter().find(|s| s.index == index).ok_or_else(|| {
            Failure::Input(anyhow::anyhow!(
                "{}: the study has sets 0 to {}, not {index}",
                args.dir.display(),
                doc.sets.len().saturating_sub(1)
            ))
        })?;
        return run(&Args { dir: args.dir.join(&set.dir), set: None, ..args.clone() });
    }
    if args.set.is_some() {
        return Err(anyhow::anyhow!(
            "{}: --set picks a set of a study, and this is a single sweep",
            args.dir.display()
        ))
        .input();
    }
    verify_run(&args.dir, SWEEP_RUN, &[BANDS_JSON]).input()?;
    let file = BandsFile::read(&args.dir).input()?;
    if args.json {
        let mut sorted = sorted(&file);
        if let Some(n) = args.top {
            sorted.bands.truncate(n);
        }
        return print_json(&sorted);
    }
    // The table needs the grid (peaks at its edge) and the vehicle (km/h).
    verify_run(&args.dir, SWEEP_RUN, &[SUMMARY_JSON]).input()?;
    let summary = Summary::read(&args.dir).input()?;
    let view = View::of(&args.dir, &summary, &file, args.top, args.units, args.threshold)?;
    if args.csv {
        return print_csv(&file, &view);
    }
    print_bands(&file, &view)
}

/// A study's rows of study.csv, by set: the `top` most dangerous of each.
fn print_study(dir: &Path, doc: &StudyDoc, top: usize, json: bool) -> Result<(), Failure> {
    let (columns, rows) = read_study_table(dir).input()?;
    let mut by_set: Vec<Vec<&StudyRow>> = vec![Vec::new(); doc.sets.len()];
    for row in &rows {
        if let Some(list) = by_set.get_mut(row.set) {
            list.push(row);
        }
    }
    for list in &mut by_set {
        list.sort_by(|a, b| {
            let g = |r: &StudyRow| r.peak_growth_per_s.unwrap_or(f64::NEG_INFINITY);
            g(b).total_cmp(&g(a)).then(a.hot_spots.cmp(&b.hot_spots)).then(a.branch.cmp(&b.branch))
        });
        list.truncate(top);
    }
    if json {
        let value: Vec<serde_json::Value> = by_set
            .iter()
            .flatten()
            .map(|r| {
                serde_json::json!({
                    "set": r.set,
                    "params": columns.iter().zip(&r.values).map(|(c, v)| (c.clone(), serde_json::json!(v))).collect::<serde_json::Map<_, _>>(),
                    "hot_spots": r.hot_spots,
                    "branch": r.branch,
                    "peak_speed_hz": r.peak_speed_hz,
                    "peak_growth_per_s": r.peak_growth_per_s,
                    "peak_frequency_hz": r.peak_frequency_hz,
                    "first_onset_hz": r.first_onset_hz,
                    "unstable_fraction": r.unstable_fraction,
                })
            })
            .collect();
        return print_json(&serde_json::json!({"schema_version": 1, "study": doc.name, "bands": value}));
    }
    let mut header: Vec<&str> = vec!["set"];
    header.extend(columns.iter().map(String::as_str));
    header.extend([
        "N",
        "branch",
        "peak growth 1/s",
        "at speed Hz",
        "judder Hz",
        "first onset Hz",
        "unstable",
    ]);
    let mut table = Table::new(&header);
    for row in by_set.iter().flatten() {
        let mut cells = vec![row.set.to_string()];
        cells.extend(row.values.iter().map(|v| engineering(*v, 6)));
        let num = |x: Option<f64>, digits: usize| x.map_or("-".to_owned(), |v| format!("{v:.digits$}"));
        cells.extend([
            row.hot_spots.to_string(),
            row.branch.clone(),
            num(row.peak_growth_per_s, 5),
            num(row.peak_speed_hz, 5),
            num(row.peak_frequency_hz, 2),
            num(row.first_onset_hz, 4),
            format!("{:.0} %", 100.0 * row.unstable_fraction),
        ]);
        table.row(cells);
    }
    out!("{}", table.render())?;
    outln!(
        "(the {top} most dangerous bands of each set; judder bands {} --set N lists one set)",
        dir.display()
    )
}

/// Prints worst.csv of a finished study: each set's most dangerous band.
pub fn print_study_worst(dir: &Path) -> Result<(), Failure> {
    let doc = StudyDoc::read(dir).input()?;
    print_study(dir, &doc, 1, false)
}
