//! `judder`: the command-line front end. Parsing and presentation only; the
//! numerics live in the library crates.
//!
//! Exit codes: 0 success; 1 a failure while running (e.g. a file that cannot
//! be written); 2 bad input (usage, invalid values, unreadable or malformed
//! files), always with a one-line message on stderr.

mod commands;
mod failure;
mod output;
mod table;

use std::process::ExitCode;

use clap::error::{ContextKind, ErrorKind};
use clap::{Parser, Subcommand};

/// mimalloc, not glibc's allocator: glibc's per-thread arenas gave each
/// unit's output buffers (its rows, its checkpoint) back to the kernel and
/// faulted them in again, 18 700 page faults per paper sweep against 500.
/// Without transparent huge pages (the workspace enables mimalloc's
/// `no_thp`): the paper sweep peaks at 23–26 MB on two threads, not 64 MB.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// Hot-judder stability maps for car disc brakes.
///
/// Models hot judder as a self-excited vibration with a delay of one disc
/// revolution (3-DOF caliper/disc model coupled to the disc's thermal
/// expansion) and finds the characteristic roots s = σ + iN: σω is the growth
/// rate (1/s) and N the number of hot spots. All numbers are SI; rotation
/// speeds are in Hz (revolutions per second).
#[derive(Debug, Parser)]
#[command(name = "judder", version, about, long_about, max_term_width = 100)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Print the parameter set (Tables 1 and 2), with units.
    Params(commands::params::Args),
    /// Undamped natural modes of the caliper/disc (Table 3).
    Modes(commands::modes::Args),
    /// Every characteristic root of one hot-spot strip at one speed, certified.
    Roots(commands::roots::Args),
    /// Disc temperature, thickness and thermal rates α, β at one speed (Section 2).
    Thermal(commands::thermal::Args),
    /// Stability map of a sweep over speed × hot-spot number (Fig. 6).
    Sweep(commands::sweep::Args),
    /// Merge the shards of a sharded sweep (sweep --shard I/N) into the files of the unsharded run.
    Merge(commands::merge::Args),
    /// Bands and peaks of a finished sweep, most dangerous first.
    Bands(commands::bands::Args),
    /// Which parameter changes stabilise a sweep's most dangerous bands, verified by re-solving.
    Advise(commands::advise::Args),
    /// The stability boundary of one thermal root in the (speed, parameter) plane, by continuation.
    Boundary(commands::boundary::Args),
    /// Time-domain simulation at one speed, compared with the linear analysis (Figs. 7–10).
    Simulate(commands::simulate::Args),
    /// Draw every chart of a results directory into DIR/charts/ (SVG, PNG).
    Plot(commands::plot::Args),
    /// Write DIR/report.html: parameters, bands, charts, provenance in one file.
    Report(commands::report::Args),
    /// What changed between two sweeps or two studies: bands, critical speeds, peaks, parameters.
    Diff(commands::diff::Args),
    /// Print a shell completion script (bash, zsh, fish, elvish, powershell).
    Completions(commands::completions::Args),
    /// Print the manual page (roff), or write one page per subcommand into a directory.
    Man(commands::man::Args),
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return usage_error(&e),
    };
    let result = match cli.command {
        Command::Params(args) => commands::params::run(&args),
        Command::Modes(args) => commands::modes::run(&args),
        Command::Roots(args) => commands::roots::run(&args),
        Command::Thermal(args) => commands::thermal::run(&args),
        Command::Sweep(args) => commands::sweep::run(&args),
        Command::Merge(args) => commands::merge::run(&args),
        Command::Bands(args) => commands::bands::run(&args),
        Command::Advise(args) => commands::advise::run(&args),
        Command::Boundary(args) => commands::boundary::run(&args),
        Command::Simulate(args) => commands::simulate::run(&args),
        Command::Plot(args) => commands::plot::run(&args),
        Command::Report(args) => commands::report::run(&args),
        Command::Diff(args) => commands::diff::run(&args),
        Command::Completions(args) => commands::completions::run(&args),
        Command::Man(args) => commands::man::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => failure.report(),
    }
}

/// What clap's parse errors become. `--help` and `--version`: clap's text on
/// stdout, exit 0. `judder` (or `judder SUBCOMMAND` missing what it needs)
/// alone: the help, that is the usage and the subcommands, on stderr, exit 2
/// (as clap's `arg_required_else_help`). Any other usage error: one line on
/// stderr with clap's tips (a similar subcommand or flag) and the help of
/// the command it happened in, exit 2.
fn usage_error(e: &clap::Error) -> ExitCode {
    if !e.use_stderr() {
        // clap's own printing: coloured on a terminal, and a closed pipe
        // (`judder --help | head -1`) is an error it returns, not a panic.
        let _ = e.print();
        return ExitCode::SUCCESS;
    }
    if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
        let _ = e.print();
        return ExitCode::from(2);
    }
    eprintln!("judder: error: {}", one_line(e));
    ExitCode::from(2)
}

/// A usage error as one line: clap's message, its tips, and which help to
/// read (`judder sweep --help` for an error in `judder sweep …`).
fn one_line(e: &clap::Error) -> String {
    let rendered = e.render().to_string();
    let mut lines = rendered.lines().map(str::trim);
    let mut message: Vec<&str> = lines.by_ref().take_while(|line| !line.is_empty()).collect();
    message.extend(lines.filter(|line| line.starts_with("tip:")));
    let message = message.join(" ").replace(" tip: ", "; ");
    let message = message.strip_prefix("error: ").unwrap_or(&message);
    format!("{message} (see {} --help)", command_path(e))
}

/// The command an error happened in: from the error's usage line (`Usage:
/// judder sweep [OPTIONS] [FILE]` gives `judder sweep`), else the first
/// argument when it names a subcommand (an invalid value carries no usage;
/// judder has no options before its subcommand), else `judder`.
fn command_path(e: &clap::Error) -> String {
    let usage = e.get(ContextKind::Usage).map(ToString::to_string).unwrap_or_default();
    let words: Vec<&str> = usage
        .trim()
        .trim_start_matches("Usage:")
        .split_whitespace()
        .take_while(|w| !w.starts_with(['[', '<', '-', '(']))
        .collect();
    if words.len() > 1 {
        return words.join(" ");
    }
    let first = std::env::args_os().nth(1).unwrap_or_default();
    let command = <Cli as clap::CommandFactory>::command();
    match command.find_subcommand(first) {
        Some(sub) => format!("judder {}", sub.get_name()),
        None => "judder".to_owned(),
    }
}
