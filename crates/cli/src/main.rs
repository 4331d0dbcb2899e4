//! `judder`: the command-line front end. Parsing and presentation only; the
//! numerics live in the library crates.
//!
//! Exit codes: 0 success; 1 a failure while running (e.g. a file that cannot
//! be written); 2 bad input (usage, invalid values, unreadable or malformed
//! files), always with a one-line message on stderr.

mod commands;
mod failure;
mod table;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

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
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            // --help and --version: print as clap renders them, status 0.
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            // Usage errors: one line, exit code 2.
            let rendered = e.render().to_string();
            let message: Vec<&str> =
                rendered.lines().map(str::trim).take_while(|line| !line.is_empty()).collect();
            let message = message.join(" ");
            let message = message.strip_prefix("error: ").unwrap_or(&message);
            eprintln!("judder: error: {message} (see judder --help)");
            return ExitCode::from(2);
        }
    };
    let result = match cli.command {
        Command::Params(args) => commands::params::run(&args),
        Command::Modes(args) => commands::modes::run(&args),
        Command::Roots(args) => commands::roots::run(&args),
        Command::Thermal(args) => commands::thermal::run(&args),
        Command::Sweep(args) => commands::sweep::run(&args),
        Command::Bands(args) => commands::bands::run(&args),
        Command::Advise(args) => commands::advise::run(&args),
        Command::Boundary(args) => commands::boundary::run(&args),
        Command::Simulate(args) => commands::simulate::run(&args),
        Command::Plot(args) => commands::plot::run(&args),
        Command::Report(args) => commands::report::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => failure.report(),
    }
}
