//! `judder sweep`: the stability map of a sweep file.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use judder_sweep::{
    DEFAULT_MAX_CELLS, Overrides, PAPER_SWEEP, RootsFormat, Run, RunOptions, RunReport, RunSource, Shard,
    Study, StudyReport, SweepDefinition, SweepError, run_shard, run_study, run_sweep,
};

use super::ParamsArg;
use judder_results::format::engineering;

use super::UnitsArg;
use super::bands::{View, print_bands};
use crate::failure::{Failure, InputContext};
use crate::output::outln;

/// Stability map over rotation speed × hot-spot number (the paper's Fig. 6),
/// or a parameter study of many.
///
/// Solves every cell of the grid (each strip N − ½ ≤ Im s < N + ½ at each
/// speed) with a certified argument-principle count, continuing the thermal
/// roots along speed, then finds the unstable speed bands, their critical
/// speeds and the growth peaks of every (N, series). Writes into the output
/// directory:
///   roots.csv     speed_hz,hot_spots,branch,sigma,im,growth_per_s,frequency_hz,certified
///                 (roots.parquet instead or as well with --format parquet|both)
///                 (every root of the σ region; branch anti-phase, in-phase,
///                 unlabelled or mechanical)
///   bands.json    per N: anti-phase, in-phase and rightmost (the verdict):
///                 unstable intervals (critical speeds), peaks
///   summary.json  parameters, sweep, counts, wall time, threads
///   rates.csv     α, β per speed (thermal-rates mode only)
///   sensitivities.json  with --sensitivity (or "sensitivity": true): how
///                 every band edge and peak moves per +1 % of each parameter
///   manifest.json every file's length and SHA-256 (written last)
/// A sweep file with parameter axes ("vary") is a study: one map per
/// parameter set in DIR/sets/NNNN/ (the files above plus sweep.json and
/// params.json), and DIR/study.json, DIR/study.csv (one row per set,
/// hot-spot number and series), DIR/worst.csv (each set's most dangerous
/// band).
/// Every file is written atomically; an interrupted run continues with
/// --resume. The files are byte-identical for any --threads (summary.json
/// differs only in its "run" object: wall time, threads, resumed units).
///
/// With --shard I/N (or inside a Slurm job-array task) only shard I of N is
/// computed, into DIR/shards/I/ (its checkpoints and shard.json, nothing
/// else); `judder merge DIR` then writes the files above from all N shards,
/// byte for byte those of an unsharded run. scripts/slurm/submit.sh runs
/// both on a Slurm cluster.
#[derive(Debug, clap::Args)]
#[command(verbatim_doc_comment)]
pub struct Args {
    /// Sweep definition (JSON; see README "Sweep files"). Default: the
    /// built-in paper sweep sweeps/paper-fig6.json (10–100 Hz in 0.01 Hz
    /// steps, N = 1..30, paper parameters, α = β = 1).
    #[arg(value_name = "FILE")]
    file: Option<PathBuf>,
    /// Output directory. Default: results/<name of the sweep>.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    #[command(flatten)]
    params: ParamsArg,
    #[arg(long, value_name = "N", value_parser = super::parse_threads, help = THREADS_HELP)]
    threads: Option<usize>,
    /// Compute only shard I of N (0 ≤ I < N): the units I, I+N, I+2N, … of
    /// the grid (of every set of a study), into DIR/shards/I/; merge the N
    /// shards with `judder merge DIR`. Default inside a Slurm job array:
    /// I = (SLURM_ARRAY_TASK_ID − SLURM_ARRAY_TASK_MIN) / SLURM_ARRAY_TASK_STEP,
    /// N = SLURM_ARRAY_TASK_COUNT. --resume and --restart act on the shard.
    #[arg(long, value_name = "I/N", value_parser = Shard::parse)]
    shard: Option<Shard>,
    /// Continue an interrupted sweep from its checkpoints in DIR/.partial.
    #[arg(long, conflicts_with = "restart")]
    resume: bool,
    /// Discard the checkpoints of an interrupted sweep in DIR/.partial and
    /// start over (without --resume or --restart such a directory is refused).
    #[arg(long)]
    restart: bool,
    /// Refuse grids of more cells than this (speeds × hot-spot numbers, over
    /// every set of a study).
    #[arg(long, value_name = "CELLS", default_value_t = DEFAULT_MAX_CELLS)]
    max_cells: u64,
    /// Run a grid above --max-cells anyway.
    #[arg(long)]
    force: bool,
    /// No progress bar and no table at the end.
    #[arg(long)]
    quiet: bool,
    /// Print the summary (a study: study.json) as JSON on stdout when done.
    #[arg(long)]
    json: bool,
    /// Draw every chart into DIR/charts/ when done (as `judder plot DIR`).
    #[arg(long)]
    plot: bool,
    /// Which roots files to write: roots.csv, roots.parquet (the same columns
    /// and values, zstd-compressed, one row group per unit of 64 speeds) or
    /// both. Every reader takes either.
    #[arg(long, value_enum, value_name = "FORMAT", default_value_t = FormatArg::Csv)]
    format: FormatArg,
    /// Also write sensitivities.json: for every band edge and growth peak, its derivatives with
    /// respect to every mechanical parameter, α and β (as the sweep file's "sensitivity": true).
    #[arg(long)]
    sensitivity: bool,
}

/// `--format`: the roots files of a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum FormatArg {
    /// roots.csv.
    Csv,
    /// roots.parquet.
    Parquet,
    /// roots.csv and roots.parquet.
    Both,
}

impl From<FormatArg> for RootsFormat {
    fn from(format: FormatArg) -> Self {
        match format {
            FormatArg::Csv => RootsFormat::Csv,
            FormatArg::Parquet => RootsFormat::Parquet,
            FormatArg::Both => RootsFormat::Both,
        }
    }
}

pub fn run(args: &Args) -> Result<(), Failure> {
    let overrides = Overrides {
        params_file: args.params.params.clone(),
        settings: args.params.set.clone(),
        sensitivity: args.sensitivity,
    };
    let source = match &args.file {
        Some(path) => RunSource::load(path, &overrides),
        None => RunSource::parse(PAPER_SWEEP, "built-in paper-fig6.json", Path::new("."), &overrides),
    }
    .map_err(sweep_failure)?;
    let shard = match args.shard {
        Some(shard) => Some(shard),
        None => Shard::from_slurm(|name| std::env::var(name).ok())
            .map_err(|e| anyhow::anyhow!("--shard from the Slurm job array: {e}"))
            .input()?,
    };
    let threads = threads_or_slurm(args.threads)?;
    if let Some(shard) = shard {
        if args.plot {
            return Err(anyhow::anyhow!(
                "--plot needs the merged results: run `judder plot DIR` after `judder merge DIR`"
            ))
            .input();
        }
        let out_dir = args.out.clone().unwrap_or_else(|| PathBuf::from("results").join(&source.file().name));
        let options = RunOptions {
            out_dir,
            resume: args.resume,
            restart: args.restart,
            threads,
            max_cells: args.max_cells,
            force: args.force,
            cancel: judder_sweep::Cancel::new(),
            roots: args.format.into(),
        };
        return shard_run(args, &source, shard, &options);
    }
    let run = source.resolve().map_err(sweep_failure)?;
    let name = match &run {
        Run::Sweep(def) => def.name().to_owned(),
        Run::Study(study) => study.name().to_owned(),
    };
    let out_dir = args.out.clone().unwrap_or_else(|| PathBuf::from("results").join(&name));
    let options = RunOptions {
        out_dir: out_dir.clone(),
        resume: args.resume,
        restart: args.restart,
        threads,
        max_cells: args.max_cells,
        force: args.force,
        cancel: judder_sweep::Cancel::new(),
        roots: args.format.into(),
    };
    match run {
        Run::Sweep(def) => sweep(args, &def, &options),
        Run::Study(study) => study_run(args, &study, &options),
    }
}

/// A progress bar over `cells`, hidden when stderr is not a terminal or
/// with --quiet.
fn progress_bar(cells: u64, name: &str, quiet: bool) -> ProgressBar {
    let bar = ProgressBar::new(cells);
    if quiet || !std::io::stderr().is_terminal() {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    } else {
        bar.set_style(
            ProgressStyle::with_template(
                "{spinner} {msg} [{bar:40}] {human_pos}/{human_len} cells  {cells_per_s}  ETA {eta}",
            )
            .expect("valid template")
            // indicatif's {per_sec} prints "32,695.3809/s".
            .with_key("cells_per_s", |state: &indicatif::ProgressState, w: &mut dyn std::fmt::Write| {
                let _ = write!(w, "{} cells/s", engineering(state.per_sec(), 3));
            })
            .progress_chars("=> "),
        );
        bar.set_message(name.to_owned());
    }
    bar
}

fn sweep(args: &Args, def: &SweepDefinition, options: &RunOptions) -> Result<(), Failure> {
    judder_sweep::check_size(def, options).map_err(sweep_failure)?;
    let out_dir = &options.out_dir;
    let bar = progress_bar(def.cells(), def.name(), args.quiet);
    let report = run_sweep(def, options, &|cells| bar.set_position(cells)).map_err(sweep_failure)?;
    bar.finish_and_clear();
    if args.plot {
        super::plot::after_sweep(out_dir, !args.quiet && !args.json)?;
    }

    if args.json {
        return super::print_json(&report.summary);
    }
    if args.quiet {
        return Ok(());
    }
    let s = &report.summary;
    let c = &s.counts;
    outln!(
        "{}: {} speeds × {} hot-spot numbers = {} cells in {:.2} s on {} thread{} ({:.1} µs per cell)",
        def.name(),
        s.sweep.speeds,
        s.sweep.hot_spot_numbers,
        c.work.cells,
        s.run.wall_time_s,
        s.run.threads,
        if s.run.threads == 1 { "" } else { "s" },
        1e6 * s.run.wall_time_s * s.run.threads as f64 / c.work.cells.max(1) as f64,
    )?;
    print_sweep_files(out_dir, &report)
}

/// The counts, the files written and the bands table of a finished sweep.
pub fn print_sweep_files(out_dir: &Path, report: &RunReport) -> Result<(), Failure> {
    print_counts(&report.summary.counts)?;
    let roots = judder_results::roots_file(out_dir).unwrap_or(judder_results::ROOTS_CSV);
    outln!("wrote {}/{{{roots},bands.json,summary.json}}\n", out_dir.display())?;
    let view = View::of(out_dir, &report.summary, &report.bands, Some(10), UnitsArg::Hz, None)?;
    print_bands(&report.bands, &view)
}

/// `--threads` help, with the Slurm default.
const THREADS_HELP: &str = "Worker threads, 1 to 1024; 0 (the default) uses one per core. Inside a Slurm job \
     the default is SLURM_CPUS_PER_TASK. Results are the same for any number";

/// The worker threads: `--threads` when given, else SLURM_CPUS_PER_TASK when
/// set (a Slurm job's CPUs), else 0 (one per core).
pub fn threads_or_slurm(threads: Option<usize>) -> Result<usize, Failure> {
    if let Some(threads) = threads {
        return Ok(threads);
    }
    match std::env::var("SLURM_CPUS_PER_TASK") {
        Ok(text) => super::parse_threads(text.trim())
            .map_err(|e| anyhow::anyhow!("SLURM_CPUS_PER_TASK={text:?} (the default of --threads): {e}"))
            .input(),
        Err(_) => Ok(0),
    }
}

/// One shard of a sweep or study (`--shard`): its checkpoints and record.
fn shard_run(args: &Args, source: &RunSource, shard: Shard, options: &RunOptions) -> Result<(), Failure> {
    let plan = source.resolve().map_err(sweep_failure)?.plan();
    let cells = plan.shard_units(shard).map(|unit| plan.unit_cells(unit)).sum();
    let bar = progress_bar(cells, &format!("{} shard {shard}", source.file().name), args.quiet);
    let doc = run_shard(source, shard, options, &|cells| bar.set_position(cells)).map_err(sweep_failure)?;
    bar.finish_and_clear();
    if args.json {
        return super::print_json(&doc);
    }
    if args.quiet {
        return Ok(());
    }
    let run = doc.run.as_ref().expect("a finished shard records its run");
    outln!(
        "{}: shard {shard}: {} of {} units ({} cells, {} from checkpoints) in {:.2} s on {} thread{}",
        doc.sweep.name,
        doc.units,
        doc.plan_units,
        doc.cells,
        run.resumed_units,
        run.grid_s,
        run.threads,
        if run.threads == 1 { "" } else { "s" },
    )?;
    outln!(
        "wrote {}; once all {} shards are done: judder merge {}",
        judder_sweep::store::Store::shard_dir(&options.out_dir, shard.index()).display(),
        shard.count(),
        options.out_dir.display()
    )
}

/// The certification and label counts of a run, and warnings.
fn print_counts(c: &judder_results::Counts) -> Result<(), Failure> {
    outln!(
        "certified: {} of {} cells; {} roots written; {} thermal roots missing from the σ region; {} branch discontinuities",
        c.work.cells - c.work.uncertified_cells,
        c.work.cells,
        c.roots,
        c.work.missing_thermal_roots,
        c.bands.branch_discontinuities
    )?;
    if c.work.uncertified_cells > 0 {
        outln!(
            "warning: {} cells not certified ({} contour refused, {} count mismatch, {} depth exceeded): \
             their rows say certified=false",
            c.work.uncertified_cells,
            c.work.contour_refused_cells,
            c.work.count_mismatch_cells,
            c.work.depth_exceeded_cells
        )?;
    }
    if c.work.unstable_mechanical_cells > 0 {
        outln!(
            "note: {} cells have an unstable mechanical root (strong coupling); the rightmost bands include them",
            c.work.unstable_mechanical_cells
        )?;
    }
    if c.work.unlabelled_roots > 0 {
        outln!(
            "note: {} roots could not be labelled (branch unlabelled in roots.csv)",
            c.work.unlabelled_roots
        )?;
    }
    Ok(())
}

fn study_run(args: &Args, study: &Study, options: &RunOptions) -> Result<(), Failure> {
    judder_sweep::check_study_size(study, options).map_err(sweep_failure)?;
    let bar = progress_bar(study.cells(), study.name(), args.quiet);
    let started = std::time::Instant::now();
    let report = run_study(study, options, &|cells| bar.set_position(cells)).map_err(sweep_failure)?;
    bar.finish_and_clear();
    if args.plot {
        super::plot::after_sweep(&options.out_dir, !args.quiet && !args.json)?;
    }
    if args.json {
        return super::print_json(&report.study);
    }
    if args.quiet {
        return Ok(());
    }
    let first = &study.sets()[0].def;
    outln!(
        "{}: {} parameter sets × {} speeds × {} hot-spot numbers = {} cells in {:.2} s",
        study.name(),
        study.sets().len(),
        first.speeds().len(),
        first.hot_spots().len(),
        study.cells(),
        started.elapsed().as_secs_f64()
    )?;
    print_study_files(&options.out_dir, &report)
}

/// The counts, the files written and the worst bands of a finished study.
pub fn print_study_files(out_dir: &Path, report: &StudyReport) -> Result<(), Failure> {
    let mut counts = judder_results::Counts::default();
    for set in &report.sets {
        let c = &set.summary.counts;
        counts.roots += c.roots;
        counts.work.add(&c.work);
        counts.bands.add(&c.bands);
    }
    print_counts(&counts)?;
    outln!("wrote {dir}/{{study.json,study.csv,worst.csv}} and {dir}/sets/NNNN/\n", dir = out_dir.display())?;
    super::bands::print_study_worst(out_dir).map_err(|f| match f {
        Failure::Input(e) => Failure::Runtime(e),
        other => other,
    })
}

/// A sweep error as the CLI reports it: bad input (exit 2) with the flag
/// that changes the outcome, or a failure while running (exit 1).
pub fn sweep_failure(error: SweepError) -> Failure {
    judder_api::sweep_error(error).into()
}
