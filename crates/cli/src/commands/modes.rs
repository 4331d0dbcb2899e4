//! `judder modes`: undamped natural modes (Table 3).

use judder_model::natural_modes;
use serde::Serialize;

use super::{ParamsArg, print_json};
use crate::failure::Failure;
use crate::table::Table;

/// Undamped natural modes of the caliper/disc with the thermal feedback
/// removed (Table 3), sorted by frequency; shapes normalised to x1 = 1.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    params: ParamsArg,
    /// Print JSON: {"modes":[{"frequency_hz":…,"shape":{"x1":…,"x2":…,"x3":…}},…]}.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct ModesJson {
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
            format!("{:.2}", m.frequency_hz),
            format!("{:.4}", m.shape[0]),
            format!("{:.4}", m.shape[1]),
            format!("{:.4}", m.shape[2]),
        ]);
    }
    print!("Undamped natural modes (Table 3; x = inner caliper, outer caliper, disc)\n{}", table.render());
    Ok(())
}
