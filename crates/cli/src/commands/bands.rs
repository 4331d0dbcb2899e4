//! `judder bands`: the bands and peaks of a finished sweep.

use std::path::{Path, PathBuf};

use judder_results::{
    Band, BandsFile, STUDY_CSV, STUDY_JSON, STUDY_RUN, StudyDoc, StudyRow, read_study_table, verify_run,
};

use super::print_json;
use crate::failure::{Failure, InputContext};
use crate::table::Table;

/// Unstable speed bands and growth peaks of a sweep, most dangerous first.
///
/// Reads DIR/bands.json and lists every (hot-spot number, series) ordered by
/// its peak growth rate σω (1/s), largest first: the unstable speed intervals
/// (critical speeds; "start"/"end" where an interval runs to the edge of the
/// grid) and the peak with its judder frequency. The series "rightmost" is
/// the strip's verdict (its rightmost root, whatever its label).
/// On a study's directory: each set's most dangerous bands (--set N: one
/// set's whole table).
#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    /// Results directory of `judder sweep` (a sweep or a study).
    #[arg(value_name = "DIR")]
    dir: PathBuf,
    /// Print bands.json's content, sorted the same way, as JSON.
    #[arg(long)]
    json: bool,
    /// Show only the first N rows (of a study: per set; default 3).
    #[arg(long, value_name = "N")]
    top: Option<usize>,
    /// Of a study: the whole table of set N (the index in study.csv).
    #[arg(long = "set", value_name = "N")]
    set: Option<usize>,
}

fn sorted(file: &BandsFile) -> BandsFile {
    let mut bands = file.bands.clone();
    bands.sort_by(|a, b| {
        let g = |x: &Band| x.peak.map_or(f64::NEG_INFINITY, |p| p.growth_per_s);
        g(b).total_cmp(&g(a)).then(a.hot_spots.cmp(&b.hot_spots)).then(a.branch.cmp(&b.branch))
    });
    BandsFile { bands, ..file.clone() }
}

/// Prints the bands as a table, most dangerous first.
pub fn print_bands(file: &BandsFile, top: Option<usize>) {
    let file = sorted(file);
    let mut table = Table::new(&[
        "N",
        "branch",
        "peak growth 1/s",
        "at speed Hz",
        "judder Hz",
        "unstable speed bands Hz",
    ]);
    let limit = top.unwrap_or(usize::MAX);
    for band in file.bands.iter().take(limit) {
        let bands: Vec<String> = band
            .unstable
            .iter()
            .map(|i| {
                let edge = |x: Option<f64>, open: &str| x.map_or(open.to_owned(), |v| format!("{v:.6}"));
                format!("{}..{}", edge(i.from_hz, "start"), edge(i.to_hz, "end"))
            })
            .collect();
        let (growth, speed, freq) = band.peak.map_or(("-".into(), "-".into(), "-".into()), |p| {
            (format!("{:.5}", p.growth_per_s), format!("{:.5}", p.speed_hz), format!("{:.2}", p.frequency_hz))
        });
        table.row(vec![
            band.hot_spots.to_string(),
            band.branch.clone(),
            growth,
            speed,
            freq,
            if bands.is_empty() { "stable".into() } else { bands.join(", ") },
        ]);
    }
    print!("{}", table.render());
    if file.bands.len() > limit {
        println!("… {} more (judder bands DIR lists all)", file.bands.len() - limit);
    }
}

pub fn run(args: &Args) -> Result<(), Failure> {
    if args.dir.join(STUDY_JSON).exists() {
        verify_run(&args.dir, STUDY_RUN, &[STUDY_JSON, STUDY_CSV]).input()?;
        let doc = StudyDoc::read(&args.dir).input()?;
        let Some(index) = args.set else {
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
    judder_results::verify_run(&args.dir, judder_results::SWEEP_RUN, &[judder_results::BANDS_JSON])
        .input()?;
    let file = BandsFile::read(&args.dir).input()?;
    if args.json {
        let mut sorted = sorted(&file);
        if let Some(n) = args.top {
            sorted.bands.truncate(n);
        }
        return print_json(&sorted);
    }
    print_bands(&file, args.top);
    Ok(())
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
        cells.extend(row.values.iter().map(|v| format!("{v}")));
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
    print!("{}", table.render());
    println!(
        "(the {top} most dangerous bands of each set; judder bands {} --set N lists one set)",
        dir.display()
    );
    Ok(())
}

/// Prints worst.csv of a finished study: each set's most dangerous band.
pub fn print_study_worst(dir: &Path) -> Result<(), anyhow::Error> {
    let doc = StudyDoc::read(dir)?;
    print_study(dir, &doc, 1, false).map_err(|f| match f {
        Failure::Input(e) | Failure::Runtime(e) => e,
    })
}
