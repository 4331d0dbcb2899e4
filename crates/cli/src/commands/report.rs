//! `judder report`: one self-contained HTML report of a results directory.

use std::path::PathBuf;

use judder_charts::{ImageFormat, PlotOptions, ReportOptions, write_report};

use super::plot::{BranchesArg, ViewArgs, classify};
use crate::failure::Failure;
use crate::output::outln;

/// Write DIR/report.html: one self-contained HTML file of a results directory.
///
/// Contains the provenance (program versions, sweep file SHA-256, grid, dates,
/// wall time), the parameter table with the values that differ from the
/// paper's highlighted, every row of bands.json (unstable speed bands,
/// critical speeds, growth peaks), the simulation against the linear
/// analysis, and every chart `judder plot` draws, inlined (no file or network
/// reference: the report can be mailed or archived alone).
#[derive(Debug, clap::Args)]
#[command(verbatim_doc_comment)]
pub struct Args {
    /// Results directory (of judder sweep, thermal --out or simulate --out).
    #[arg(value_name = "DIR")]
    dir: PathBuf,
    /// How the charts are inlined: PNG (looks the same everywhere, prints as
    /// seen) or SVG (scalable).
    #[arg(long, value_enum, default_value_t = ImagesArg::Png)]
    images: ImagesArg,
    /// Thermal branches of the sweep charts.
    #[arg(long, value_enum, default_value_t = BranchesArg::Both)]
    branches: BranchesArg,
    #[command(flatten)]
    view: ViewArgs,
}

/// `--images`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ImagesArg {
    /// Base64 PNG images.
    Png,
    /// Inline SVG.
    Svg,
}

pub fn run(args: &Args) -> Result<(), Failure> {
    let options = ReportOptions {
        plot: args.view.apply(PlotOptions { branches: args.branches.branches(), ..PlotOptions::default() }),
        images: match args.images {
            ImagesArg::Png => ImageFormat::Png,
            ImagesArg::Svg => ImageFormat::Svg,
        },
        program: format!("judder {}", env!("CARGO_PKG_VERSION")),
    };
    // Lock only a directory that exists; otherwise reading it reports why.
    let _lock = if args.dir.is_dir() { Some(super::lock(&args.dir, "judder report")?) } else { None };
    let path = write_report(&args.dir, &options).map_err(classify)?;
    outln!("wrote {}", path.display())
}
