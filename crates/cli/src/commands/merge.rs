//! `judder merge`: the shards of a sharded sweep or study merged into the
//! files of the unsharded run.

use std::path::PathBuf;

use judder_sweep::merge_shards;
use judder_sweep::shard::Merged;

use super::sweep::{FormatArg, print_study_files, print_sweep_files, sweep_failure, threads_or_slurm};
use crate::failure::Failure;
use crate::output::outln;

/// Merge the shards of a sharded sweep or study into DIR.
///
/// Reads DIR/shards/0..N-1/ (written by `judder sweep FILE --out DIR
/// --shard I/N`, I = 0..N-1, e.g. as the tasks of a Slurm job array:
/// scripts/slurm/submit.sh) and writes into DIR exactly the files one
/// unsharded `judder sweep FILE --out DIR --format FORMAT` writes, byte for
/// byte: roots.csv (roots.parquet instead or as well with --format
/// parquet|both), bands.json, growth_map.csv, critical_speeds.csv,
/// peaks.csv, rates.csv, sensitivities.json (when the sweep makes them),
/// summary.json and manifest.json; of a study, DIR/sets/NNNN/… and
/// study.json, study.csv, worst.csv. summary.json differs from the
/// unsharded run's only in its "run" object, which records each shard
/// (units, cells, time, threads) under "shards". The shards are kept
/// (remove DIR/shards when done).
///
/// Checks first, and writes nothing unless every check passes: every shard
/// 0..N-1 is present, complete (its record says so and every unit has a
/// valid checkpoint), of the same sweep (fingerprint, sweep file) and of
/// the same N. A missing, incomplete or foreign shard: exit 2, naming it.
/// The sweep file is not needed: every shard records it.
#[derive(Debug, clap::Args)]
#[command(verbatim_doc_comment)]
pub struct Args {
    /// Output directory of the sharded run (holds DIR/shards/0..N-1/).
    #[arg(value_name = "DIR")]
    dir: PathBuf,
    /// Worker threads (reading the shards, the band analysis), 1 to 1024; 0
    /// (the default) uses one per core. Inside a Slurm job the default is
    /// SLURM_CPUS_PER_TASK. Results are the same for any number.
    #[arg(long, value_name = "N", value_parser = super::parse_threads)]
    threads: Option<usize>,
    /// No table at the end.
    #[arg(long)]
    quiet: bool,
    /// Print the summary (a study: study.json) as JSON on stdout when done.
    #[arg(long)]
    json: bool,
    /// Which roots files to write: roots.csv, roots.parquet (the same columns
    /// and values, zstd-compressed, one row group per unit of 64 speeds) or
    /// both, as `judder sweep --format` (whatever --format the shards were
    /// run with). Every reader takes either.
    #[arg(long, value_enum, value_name = "FORMAT", default_value_t = FormatArg::Csv)]
    format: FormatArg,
}

pub fn run(args: &Args) -> Result<(), Failure> {
    let threads = threads_or_slurm(args.threads)?;
    let started = std::time::Instant::now();
    let report = merge_shards(&args.dir, threads, args.format.into()).map_err(sweep_failure)?;
    let seconds = started.elapsed().as_secs_f64();
    let shards = report.shards.len();
    match &report.merged {
        Merged::Sweep(def, run) => {
            if args.json {
                return super::print_json(&run.summary);
            }
            if args.quiet {
                return Ok(());
            }
            let s = &run.summary;
            outln!(
                "{}: merged {shards} shard{} of {} speeds × {} hot-spot numbers = {} cells in {seconds:.2} s",
                def.name(),
                if shards == 1 { "" } else { "s" },
                s.sweep.speeds,
                s.sweep.hot_spot_numbers,
                s.counts.work.cells,
            )?;
            print_sweep_files(&args.dir, run)
        }
        Merged::Study(study, run) => {
            if args.json {
                return super::print_json(&run.study);
            }
            if args.quiet {
                return Ok(());
            }
            outln!(
                "{}: merged {shards} shard{} of {} parameter sets = {} cells in {seconds:.2} s",
                study.name(),
                if shards == 1 { "" } else { "s" },
                study.sets().len(),
                study.cells(),
            )?;
            print_study_files(&args.dir, run)
        }
    }
}
