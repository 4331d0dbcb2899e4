//! `judder modes`: undamped natural modes (Table 3).

use judder_model::natural_modes;
use judder_results::format::engineering;
use serde::Serialize;

use super::{ParamsArg, print_json};
use crate::failure::Failure;
use crate::output::out;
use crate::table::Table;

/// Undamped natural modes of the caliper/disc with the thermal feedback
/// removed (Table 3), sorted by frequency; shapes normalised to x1 = 1.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    params: ParamsArg,
    /// Print JSON: {"schema_version": 1, "modes":[{"frequency_hz":…,"shape":{"x1":…,"x2":…,"x3":…}},…]}.
    #[arg(long)]
    json: bool,
}

/// Version of the `--json` output; raised when a field changes meaning or
/// goes away.
const MODES_SCHEMA_VERSION: u32 = 1;

#[derive(Serialize)]
struct ModesJson {
    schema_version: u32,
    modes: Vec<ModeJson>,
}

#[derive(Serialize)]
struct ModeJson {
    frequency_hz: f64,
    shape: ShapeJson,
}

#[derive(Serialize)]
struct ShapeJson {
    x1: f64,
    x2: f64,
    x3: f64,
}

pub fn run(args: &Args) -> Result<(), Failure> {
    args.params.without_rates("modes")?;
    let params = args.params.load()?;
    let modes = natural_modes(&params.mechanical);
    if args.json {
        return print_json(&ModesJson {
            schema_version: MODES_SCHEMA_VERSION,
            modes: modes
                .iter()
                .map(|m| ModeJson {
                    frequency_hz: m.frequency_hz,
                    shape: ShapeJson { x1: m.shape[0], x2: m.shape[1], x3: m.shape[2] },
                })
                .collect(),
        });
    }
    let mut table = Table::new(&["mode", "frequency Hz", "x1", "x2", "x3"]);
    for (k, m) in modes.iter().enumerate() {
        table.row(vec![
            (k + 1).to_string(),
            engineering(m.frequency_hz, 6),
            format!("{:.4}", m.shape[0]),
            format!("{:.4}", m.shape[1]),
            format!("{:.4}", m.shape[2]),
        ]);
    }
    out!("Undamped natural modes (Table 3; x = inner caliper, outer caliper, disc)\n{}", table.render())?;
    Ok(())
}
