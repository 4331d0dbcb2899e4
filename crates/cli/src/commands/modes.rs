//! `judder modes`: undamped natural modes (Table 3).

use judder_model::natural_modes;
use judder_results::format::engineering;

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

pub fn run(args: &Args) -> Result<(), Failure> {
    args.params.without_rates("modes")?;
    let params = args.params.load()?;
    let modes = natural_modes(&params.mechanical);
    if args.json {
        return print_json(&judder_api::modes_json(&params.mechanical));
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
