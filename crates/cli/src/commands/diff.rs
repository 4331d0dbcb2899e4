//! `judder diff`: what changed between two sweeps or two studies.

use std::path::PathBuf;

use judder_results::format::engineering;
use judder_results::{DiffReport, Run, StudyDiff, SweepDiff, Tolerances, diff_runs};

use super::print_json;
use crate::failure::{Failure, InputContext};
use crate::output::{out, outln};
use crate::table::Table;

/// What changed between two finished sweeps, or two studies.
///
/// Compares OLD with NEW (two `judder sweep` directories, or two study
/// directories, each checked against its manifest) and lists: unstable
/// intervals of each (hot-spot number, series) that appeared or vanished,
/// critical speeds (interval edges) that moved more than --tol-hz, peaks
/// whose growth changed more than --tol-growth or that moved more than
/// --tol-hz, differences of the grid (speeds, hot-spot numbers) and of the
/// parameters (by registry key). The series "rightmost" is the verdict.
/// Of two studies: sets are matched by the values of the parameters either
/// study varies; sets added or removed, then each matched set's
/// differences.
///
/// Exit codes: 0 the results agree within the tolerances (differences of
/// the parameters or the grid alone are listed, but do not count), 1 the
/// results differ (or a study's sets), 2 bad input (a missing or unfinished
/// directory, a sweep against a study).
#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    /// The old results directory (a sweep or a study).
    #[arg(value_name = "OLD")]
    old: PathBuf,
    /// The new results directory, of the same kind.
    #[arg(value_name = "NEW")]
    new: PathBuf,
    /// Speed tolerance, Hz: a critical speed or a peak that moved by more counts.
    #[arg(long, value_name = "X", default_value_t = 1e-6, value_parser = parse_tolerance, allow_negative_numbers = true)]
    tol_hz: f64,
    /// Growth tolerance, 1/s: a peak whose growth rate σω changed by more counts.
    #[arg(long, value_name = "Y", default_value_t = 1e-6, value_parser = parse_tolerance, allow_negative_numbers = true)]
    tol_growth: f64,
    /// Print every difference, with old and new values, as JSON.
    #[arg(long)]
    json: bool,
    /// Also write a self-contained HTML page: the differences and, for each
    /// changed hot-spot number, its growth curves (Fig. 6) old vs new.
    #[arg(long, value_name = "FILE")]
    html: Option<PathBuf>,
}

fn parse_tolerance(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(x) if x.is_finite() && x >= 0.0 => Ok(x),
        _ => Err(format!("{text:?} is not a tolerance ≥ 0")),
    }
}

pub fn run(args: &Args) -> Result<(), Failure> {
    let old = Run::read(&args.old).input()?;
    let new = Run::read(&args.new).input()?;
    let tolerances = Tolerances { hz: args.tol_hz, growth_per_s: args.tol_growth };
    let report = diff_runs(&old, &new, tolerances).input()?;
    if let Some(path) = &args.html {
        let program = format!("judder {}", env!("CARGO_PKG_VERSION"));
        judder_charts::write_diff_page(path, &old, &new, &report, &program)
            .map_err(|e| if e.is_input() { Failure::Input(e.into()) } else { Failure::Runtime(e.into()) })?;
    }
    if args.json {
        print_json(&report)?;
    } else {
        print_report(&report)?;
    }
    if report.changed { Err(Failure::Differs) } else { Ok(()) }
}

fn print_report(report: &DiffReport) -> Result<(), Failure> {
    let tol = report.tolerances;
    let tolerances = format!("{} Hz, {} 1/s", engineering(tol.hz, 3), engineering(tol.growth_per_s, 3));
    let verdict = match (report.changed, report.inputs_changed) {
        (true, _) => format!("the results differ beyond {tolerances}"),
        (false, true) => format!("the inputs differ; the results agree within {tolerances}"),
        (false, false) => format!("no differences beyond {tolerances}"),
    };
    let kind = if report.kind == "study" { "studies" } else { "sweeps" };
    outln!("{} → {} (two {kind}): {verdict}", report.old, report.new)?;
    if let Some(d) = &report.sweep {
        print_sweep(d, tol.hz)?;
    }
    if let Some(d) = &report.study {
        print_study(d, tol.hz)?;
    }
    Ok(())
}

fn print_study(d: &StudyDiff, tol_hz: f64) -> Result<(), Failure> {
    let values = |v: &[f64]| -> String {
        let pairs: Vec<String> =
            d.keys.iter().zip(v).map(|(k, x)| format!("{k}={}", engineering(*x, 6))).collect();
        pairs.join(", ")
    };
    outln!(
        "\n{} sets matched (by {}), {} of them differ; {} added, {} removed",
        d.matched,
        if d.keys.is_empty() { "no varied parameter".to_owned() } else { d.keys.join(", ") },
        d.sets.len(),
        d.added.len(),
        d.removed.len()
    )?;
    for s in &d.removed {
        outln!("removed: set {} ({})", s.index, values(&s.values))?;
    }
    for s in &d.added {
        outln!("added: set {} ({})", s.index, values(&s.values))?;
    }
    for s in &d.sets {
        outln!("\nset {} → set {} ({}):", s.old_index, s.new_index, values(&s.values))?;
        print_sweep(&s.diff, tol_hz)?;
    }
    Ok(())
}

fn print_sweep(d: &SweepDiff, tol_hz: f64) -> Result<(), Failure> {
    if !d.parameters.is_empty() {
        outln!("\nParameters:")?;
        let mut table = Table::new(&["key", "old", "new", "change"]);
        for p in &d.parameters {
            let value = |x: Option<f64>| x.map_or("-".to_owned(), |v| engineering(v, 7));
            table.row(vec![p.key.clone(), value(p.old), value(p.new), p.change_text()]);
        }
        out!("{}", table.render())?;
    }
    if !(d.grid.is_empty() && d.settings.is_empty()) {
        outln!("\nGrid and settings:")?;
        let mut table = Table::new(&["what", "old", "new"]);
        for g in d.grid.iter().chain(&d.settings) {
            table.row(vec![g.what.clone(), g.old_text(), g.new_text()]);
        }
        out!("{}", table.render())?;
    }
    let rows = d.band_rows(tol_hz);
    if !rows.is_empty() {
        outln!("\nBands and peaks:")?;
        let mut table = Table::new(&["N", "branch", "difference", "old", "new", "change"]);
        for r in rows {
            table.row(vec![r.hot_spots.to_string(), r.branch, r.what, r.old, r.new, r.change]);
        }
        out!("{}", table.render())?;
    }
    Ok(())
}
