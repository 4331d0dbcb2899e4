//! `judder bands`: the bands and peaks of a finished sweep.

use std::path::PathBuf;

use judder_results::{Band, BandsFile};

use super::print_json;
use crate::failure::{Failure, InputContext};
use crate::table::Table;

/// Unstable speed bands and growth peaks of a sweep, most dangerous first.
///
/// Reads DIR/bands.json and lists every (hot-spot number, branch) ordered by
/// its peak growth rate σω (1/s), largest first: the unstable speed intervals
/// (critical speeds; "start"/"end" where an interval runs to the edge of the
/// grid) and the peak with its judder frequency.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Results directory of `judder sweep`.
    #[arg(value_name = "DIR")]
    dir: PathBuf,
    /// Print bands.json's content, sorted the same way, as JSON.
    #[arg(long)]
    json: bool,
    /// Show only the first N rows.
    #[arg(long, value_name = "N")]
    top: Option<usize>,
}

fn sorted(file: &BandsFile) -> BandsFile {
    let mut bands = file.bands.clone();
    bands.sort_by(|a, b| {
        let g = |x: &Band| x.peak.map_or(f64::NEG_INFINITY, |p| p.growth_per_s);
        g(b).total_cmp(&g(a)).then(a.hot_spots.cmp(&b.hot_spots)).then(a.branch.cmp(&b.branch))
    });
    BandsFile { schema_version: file.schema_version, bands }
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
