//! Draws the charts and writes the report of a results directory with the
//! options the CLI does not pass yet, to look at them:
//!
//! `cargo run -p judder-charts --example render -- DIR [--threshold G]
//! [--units hz|rpm|kmh] [--set N] [--branches both|anti-phase|in-phase]
//! [--images png|svg] [--no-plot]`

use std::path::PathBuf;

use judder_charts::{Branches, ImageFormat, PlotOptions, ReportOptions, plot_directory, write_report};
use judder_results::SpeedUnit;

fn main() {
    let mut args = std::env::args().skip(1);
    let dir = PathBuf::from(args.next().expect("usage: render DIR [options]"));
    let mut plot = PlotOptions::default();
    let mut images = ImageFormat::Png;
    let mut draw = true;
    while let Some(flag) = args.next() {
        let mut value = || args.next().unwrap_or_else(|| panic!("{flag} needs a value"));
        match flag.as_str() {
            "--threshold" => plot.threshold_growth_per_s = Some(value().parse().expect("a number")),
            "--units" => {
                plot.speed_unit = match value().as_str() {
                    "hz" => SpeedUnit::Hz,
                    "rpm" => SpeedUnit::Rpm,
                    "kmh" => SpeedUnit::Kmh,
                    other => panic!("unknown unit {other}"),
                }
            }
            "--set" => plot.set = Some(value().parse().expect("a set index")),
            "--branches" => {
                plot.branches = match value().as_str() {
                    "both" => Branches::Both,
                    "anti-phase" => Branches::AntiPhase,
                    "in-phase" => Branches::InPhase,
                    other => panic!("unknown branches {other}"),
                }
            }
            "--images" => images = if value() == "svg" { ImageFormat::Svg } else { ImageFormat::Png },
            "--no-plot" => draw = false,
            other => panic!("unknown flag {other}"),
        }
    }
    if draw {
        match plot_directory(&dir, &plot) {
            Ok(outcome) => {
                println!("wrote {} files into {}", outcome.written.len(), outcome.charts_dir.display())
            }
            Err(e) => {
                eprintln!("plot: {e}");
                std::process::exit(2);
            }
        }
    }
    let options = ReportOptions { plot, images, program: "judder (charts example)".into() };
    match write_report(&dir, &options) {
        Ok(path) => println!("wrote {}", path.display()),
        Err(e) => {
            eprintln!("report: {e}");
            std::process::exit(2);
        }
    }
}
