//! `judder plot`: every chart a results directory allows, into DIR/charts/.

use std::path::{Path, PathBuf};

use judder_charts::{Branches, ChartError, Format, PlotOptions, plot_directory};

use super::UnitsArg;
use crate::failure::Failure;
use crate::output::outln;

/// Draw every chart the results in a directory allow, into DIR/charts/.
///
/// Reads whatever DIR holds and draws, as SVG and/or PNG (1000 × 640 px):
///   sweep (judder sweep)       fig6-growth      growth rate σω vs speed, one curve per n (Fig. 6)
///                              stability-map    speed × n coloured by growth, σ = 0 contour
///                              (and stability-map-anti-phase with both branches)
///                              campbell         judder frequency vs speed, orders n·f, Table 3 modes
///                              sweep-rates      α, β per speed (thermal-rates sweeps)
///   thermal (judder thermal)   fig2-surface-temperature, fig3-mean-temperature,
///                              fig4-thickness, thermal-rates
///   simulation (simulate)      fig7-waveform, fig8-spectrum, fig9-expansion, fig10-hot-spots
/// Every file is written atomically; the same results give the same bytes.
/// Text uses the DejaVu Sans font built into judder (no system fonts needed).
#[derive(Debug, clap::Args)]
#[command(verbatim_doc_comment)]
pub struct Args {
    /// Results directory (of judder sweep, thermal --out or simulate --out).
    #[arg(value_name = "DIR")]
    dir: PathBuf,
    /// Output format.
    #[arg(long, value_enum, default_value_t = FormatArg::Both)]
    format: FormatArg,
    /// Thermal branches of the sweep charts: anti-phase drawn solid,
    /// in-phase dashed.
    #[arg(long, value_enum, default_value_t = BranchesArg::Both)]
    branches: BranchesArg,
    #[command(flatten)]
    view: ViewArgs,
}

/// `--threshold`, `--units` and `--set N` of `judder plot` and `judder report`.
#[derive(Debug, Clone, clap::Args)]
pub struct ViewArgs {
    /// Growth rate σω above which a band is dangerous, 1/s: the threshold
    /// line of Fig. 6, where the red of the maps starts, the report's
    /// "dangerous" mark. Default: the threshold the sweep was run with
    /// (bands.json; 0 unless the sweep file gives "threshold_growth_per_s").
    #[arg(long, value_name = "G", value_parser = super::parse_threshold, allow_negative_numbers = true)]
    pub threshold: Option<f64>,
    /// Unit of every speed axis, title and table (files stay in Hz); km/h
    /// needs the results' "vehicle": {"rolling_radius_m": …}.
    #[arg(long, value_enum, default_value_t = UnitsArg::Hz)]
    pub units: UnitsArg,
    /// Of a study's directory: the charts of set N (sets/NNNN/, the index
    /// in study.csv), written into that set's directory.
    #[arg(long = "set", value_name = "N")]
    pub set: Option<usize>,
}

impl ViewArgs {
    /// The plot options with these applied.
    pub fn apply(&self, options: PlotOptions) -> PlotOptions {
        PlotOptions {
            threshold_growth_per_s: self.threshold,
            speed_unit: self.units.unit(),
            set: self.set,
            ..options
        }
    }
}

/// `--format`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum FormatArg {
    /// SVG only.
    Svg,
    /// PNG only.
    Png,
    /// SVG and PNG.
    Both,
}

/// `--branches`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum BranchesArg {
    /// Anti-phase and in-phase.
    Both,
    /// The anti-phase roots only (the ones the 400 Hz mode drives unstable).
    AntiPhase,
    /// The in-phase roots only.
    InPhase,
}

impl BranchesArg {
    /// The library's branch selection.
    pub fn branches(self) -> Branches {
        match self {
            BranchesArg::Both => Branches::Both,
            BranchesArg::AntiPhase => Branches::AntiPhase,
            BranchesArg::InPhase => Branches::InPhase,
        }
    }
}

pub fn run(args: &Args) -> Result<(), Failure> {
    let formats = match args.format {
        FormatArg::Svg => vec![Format::Svg],
        FormatArg::Png => vec![Format::Png],
        FormatArg::Both => vec![Format::Svg, Format::Png],
    };
    let options = args.view.apply(PlotOptions {
        branches: args.branches.branches(),
        formats,
        ..PlotOptions::default()
    });
    draw(&args.dir, &options, true)
}

/// Draws the charts of `dir` as `judder plot` does (both formats, both
/// branches), for `judder sweep --plot` and `judder boundary --plot`;
/// prints one line when `verbose`.
pub fn after_sweep(dir: &Path, verbose: bool) -> Result<(), Failure> {
    draw(dir, &PlotOptions::default(), verbose)
}

fn draw(dir: &Path, options: &PlotOptions, verbose: bool) -> Result<(), Failure> {
    // Lock only a directory that exists; otherwise reading it reports why.
    let _lock = if dir.is_dir() { Some(super::lock(dir, "judder plot")?) } else { None };
    let outcome = plot_directory(dir, options).map_err(classify)?;
    if verbose {
        let charts = outcome.written.len() / options.formats.len().max(1);
        outln!(
            "wrote {charts} charts ({} files) into {}",
            outcome.written.len(),
            outcome.charts_dir.display()
        )?;
    }
    Ok(())
}

/// Missing or malformed results are bad input (exit 2); a failure to draw or
/// write is a failure while running (exit 1).
pub fn classify(error: ChartError) -> Failure {
    if error.is_input() { Failure::Input(error.into()) } else { Failure::Runtime(error.into()) }
}
