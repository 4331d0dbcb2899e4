//! `judder params`: the parameter set in use.

use judder_io::ParamsDocument;
use judder_model::{DIFFUSIVITY, Group, ParamKey};
use judder_results::format::engineering;

use super::{ParamsArg, print_json};
use crate::failure::Failure;
use crate::output::outln;
use crate::table::Table;

/// Print the parameter set (Tables 1 and 2), with units.
///
/// Values in engineering notation (an exponent that is a multiple of 3:
/// 1.9e6 N/m, 934e-12 m/(N rev)) to 12 significant digits; --json gives
/// every value exactly.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    params: ParamsArg,
    /// Print JSON (the parameter-file format, every key) instead of a table.
    #[arg(long)]
    json: bool,
}

pub fn run(args: &Args) -> Result<(), Failure> {
    args.params.without_rates("params")?;
    let params = args.params.load()?;
    if args.json {
        return print_json(&ParamsDocument::full(&params));
    }
    for group in [Group::Mechanical, Group::Thermal] {
        let mut table = Table::new(&["key", "value", "unit", "meaning"]);
        for key in ParamKey::in_group(group) {
            let info = key.info();
            let value = key.of_params(&params).expect("a mechanical or thermal key has a value");
            table.row(vec![info.key.into(), engineering(value, 12), info.unit.into(), info.meaning.into()]);
        }
        if group == Group::Thermal {
            let kappa = params.thermal.diffusivity();
            table.row(vec![
                DIFFUSIVITY.key.into(),
                engineering(kappa, 6),
                DIFFUSIVITY.unit.into(),
                DIFFUSIVITY.meaning.into(),
            ]);
        }
        let title = match group {
            Group::Mechanical => "Mechanical model",
            _ => "Thermal model",
        };
        outln!("{title} ({})\n{}", group.source(), table.render())?;
    }
    Ok(())
}
