//! One module per subcommand: its clap arguments and its `run`.

pub mod advise;
pub mod bands;
pub mod boundary;
pub mod completions;
pub mod diff;
pub mod man;
pub mod merge;
pub mod modes;
pub mod params;
pub mod plot;
pub mod report;
pub mod roots;
pub mod simulate;
pub mod sweep;
pub mod thermal;

use std::path::PathBuf;

use judder_io::Setting;
use judder_model::{Params, ThermalRates};

use crate::failure::Failure;

/// `--params FILE` and `--set KEY=VALUE`, shared by every command that
/// needs a parameter set.
#[derive(Debug, Clone, clap::Args)]
pub struct ParamsArg {
    /// Parameter file (JSON, keys as in docs/model.md §3, e.g.
    /// {"mechanical": {"ki": 5e6}, "thermal": {"mu": 0.4}}); keys not given keep
    /// the paper's values. Default: the paper's Tables 1 and 2.
    #[arg(long, value_name = "FILE")]
    pub params: Option<PathBuf>,
    /// Change one parameter, SI units, on top of --params (repeatable):
    /// mechanical.ki=8e6, thermal.mu=0.4, rates.alpha=1.00001 (where the
    /// command uses α, β). `judder params` lists every key.
    #[arg(long = "set", value_name = "KEY=VALUE", value_parser = parse_setting)]
    pub set: Vec<Setting>,
}

fn parse_setting(text: &str) -> Result<Setting, String> {
    judder_io::parse_setting(text).map_err(|e| match e {
        judder_io::IoError::Setting { message, .. } => message,
        other => other.to_string(),
    })
}

impl ParamsArg {
    /// The library's view of these flags.
    pub fn input(&self) -> judder_api::ParamsInput {
        judder_api::ParamsInput {
            source: match &self.params {
                Some(path) => judder_api::ParamsSource::File(path.clone()),
                None => judder_api::ParamsSource::Paper,
            },
            settings: self.set.clone(),
        }
    }

    /// The resolved, validated parameters.
    pub fn load(&self) -> Result<Params, Failure> {
        Ok(self.input().load()?)
    }

    /// The thermal rates: `alpha`, `beta` (from the command's flags) with
    /// any `--set rates.alpha` / `rates.beta` applied; a rate given both ways
    /// is refused.
    pub fn rates(&self, alpha: Option<f64>, beta: Option<f64>) -> Result<ThermalRates, Failure> {
        Ok(self.input().rates(alpha, beta)?)
    }

    /// Refuses `--set rates.*` for a command that does not use α, β.
    pub fn without_rates(&self, command: &str) -> Result<(), Failure> {
        Ok(self.input().without_rates(command)?)
    }
}

/// Creates an output directory (and its parents): exit 2 when the path
/// cannot be one (e.g. a file is in the way), exit 1 when the disk is full.
pub fn create_output_dir(dir: &std::path::Path) -> Result<(), Failure> {
    std::fs::create_dir_all(dir).map_err(|e| {
        let full = matches!(e.kind(), std::io::ErrorKind::StorageFull | std::io::ErrorKind::QuotaExceeded);
        let error = anyhow::anyhow!("cannot create output directory {}: {e}", dir.display());
        if full { Failure::Runtime(error) } else { Failure::Input(error) }
    })
}

/// Takes the lock of a directory a command writes into (created if
/// missing): exit 2 naming the holder when another process writes there.
/// Holding it, removes the temporary files that killed runs left in the
/// directory and in its `charts/` (the only subdirectory these commands
/// write), as `judder sweep` does for its own.
pub fn lock(dir: &std::path::Path, command: &str) -> Result<judder_io::DirLock, Failure> {
    create_output_dir(dir)?;
    let lock = judder_io::DirLock::acquire(dir, command).map_err(|e| match e {
        judder_io::IoError::Locked { .. } => Failure::Input(e.into()),
        other => Failure::Runtime(other.into()),
    })?;
    for sub in [dir.to_owned(), dir.join("charts")] {
        judder_io::remove_temporary_files(&sub).map_err(|e| {
            Failure::Runtime(anyhow::anyhow!("cannot remove temporary files in {}: {e}", sub.display()))
        })?;
    }
    Ok(lock)
}

/// Prints a serialisable value as pretty JSON on stdout.
pub fn print_json<T: serde::Serialize>(value: &T) -> Result<(), Failure> {
    let text = serde_json::to_string_pretty(value).map_err(|e| Failure::Runtime(e.into()))?;
    crate::output::outln!("{text}")
}

/// Most worker threads `--threads` accepts. The work is CPU-bound, so more
/// threads than cores only adds switching. A fixed limit, not a multiple of
/// this machine's cores, keeps a command line valid on every machine;
/// 1024 covers the largest servers and costs about 1 s of start-up on two
/// cores (each thread reserves its stack as virtual memory only), where
/// 100 000 hung (issue 12).
pub const MAX_THREADS: usize = 1024;

/// The help of every `--threads`.
pub const THREADS_HELP: &str =
    "Worker threads, 1 to 1024; 0 (the default) uses one per core. Results are the same for any number";

/// `--threads N`: 0 (one per core) to [`MAX_THREADS`].
pub fn parse_threads(text: &str) -> Result<usize, String> {
    let n: usize = text.parse().map_err(|_| format!("{text:?} is not a whole number of threads"))?;
    if n > MAX_THREADS {
        return Err(format!(
            "at most {MAX_THREADS} worker threads (0 = one per core, {} here)",
            std::thread::available_parallelism().map_or(1, |n| n.get())
        ));
    }
    Ok(n)
}

/// `--units`: how speeds are shown (files stay in Hz).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum UnitsArg {
    /// Revolutions per second (the unit of every file).
    #[default]
    Hz,
    /// Revolutions per minute.
    Rpm,
    /// Road speed, km/h: needs the rolling radius ("vehicle":
    /// {"rolling_radius_m": 0.31} in the sweep or parameter file).
    Kmh,
}

impl UnitsArg {
    /// The results crate's unit.
    pub fn unit(self) -> judder_results::SpeedUnit {
        match self {
            UnitsArg::Hz => judder_results::SpeedUnit::Hz,
            UnitsArg::Rpm => judder_results::SpeedUnit::Rpm,
            UnitsArg::Kmh => judder_results::SpeedUnit::Kmh,
        }
    }
}

/// A growth threshold from the command line: a finite number ≥ 0, 1/s.
pub fn parse_threshold(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(g) if g.is_finite() && g >= 0.0 => Ok(g),
        _ => Err(format!("{text:?} is not a growth rate ≥ 0 (1/s)")),
    }
}
