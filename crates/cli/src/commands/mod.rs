//! One module per subcommand: its clap arguments and its `run`.

pub mod bands;
pub mod modes;
pub mod params;
pub mod plot;
pub mod report;
pub mod roots;
pub mod simulate;
pub mod sweep;
pub mod thermal;

use std::path::PathBuf;

use judder_model::Params;

use crate::failure::{Failure, InputContext};

/// `--params FILE`, shared by every command that needs a parameter set.
#[derive(Debug, Clone, clap::Args)]
pub struct ParamsArg {
    /// Parameter file (JSON, keys as in docs/model.md §3, e.g.
    /// {"mechanical": {"ki": 5e6}, "thermal": {"mu": 0.4}}); keys not given keep
    /// the paper's values. Default: the paper's Tables 1 and 2.
    #[arg(long, value_name = "FILE")]
    pub params: Option<PathBuf>,
}

impl ParamsArg {
    /// The resolved, validated parameters.
    pub fn load(&self) -> Result<Params, Failure> {
        match &self.params {
            Some(path) => judder_io::load_params(path).input(),
            None => Ok(Params::paper()),
        }
    }
}

/// Takes the lock of a directory a command writes into (created if
/// missing): exit 2 naming the holder when another process writes there.
pub fn lock(dir: &std::path::Path, command: &str) -> Result<judder_io::DirLock, Failure> {
    std::fs::create_dir_all(dir)
        .map_err(|e| anyhow::anyhow!("cannot create output directory {}: {e}", dir.display()))
        .input()?;
    judder_io::DirLock::acquire(dir, command).map_err(|e| match e {
        judder_io::IoError::Locked { .. } => Failure::Input(e.into()),
        other => Failure::Runtime(other.into()),
    })
}

/// Prints a serialisable value as pretty JSON on stdout.
pub fn print_json<T: serde::Serialize>(value: &T) -> Result<(), Failure> {
    let text = serde_json::to_string_pretty(value).map_err(|e| Failure::Runtime(e.into()))?;
    println!("{text}");
    Ok(())
}
