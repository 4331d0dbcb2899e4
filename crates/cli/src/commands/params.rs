//! `judder params`: the parameter set in use.

use judder_io::{ParamsDocument, fmt_f64};

use super::{ParamsArg, print_json};
use crate::failure::Failure;
use crate::table::Table;

/// Print the parameter set (Tables 1 and 2), with units.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    params: ParamsArg,
    /// Print JSON (the parameter-file format, every key) instead of a table.
    #[arg(long)]
    json: bool,
}

pub fn run(args: &Args) -> Result<(), Failure> {
    let params = args.params.load()?;
    if args.json {
        return print_json(&ParamsDocument::full(&params));
    }
    let m = &params.mechanical;
    let t = &params.thermal;
    let mut mech = Table::new(&["key", "value", "unit", "meaning"]);
    for (key, value, unit, meaning) in [
        ("m1", m.m1, "kg", "inner caliper block mass"),
        ("m2", m.m2, "kg", "outer caliper block mass"),
        ("m3", m.m3, "kg", "disc mass"),
        ("k1", m.k1, "N/m", "caliper support stiffness"),
        ("k2", m.k2, "N/m", "inner-outer bridge stiffness"),
        ("k3", m.k3, "N/m", "disc stiffness, (1,0) mode"),
        ("ki", m.ki, "N/m", "inner pad contact stiffness"),
        ("ko", m.ko, "N/m", "outer pad contact stiffness"),
        ("c1", m.c1, "N s/m", "support damping"),
        ("c2", m.c2, "N s/m", "bridge damping"),
        ("c3", m.c3, "N s/m", "disc damping"),
        ("ci", m.ci, "N s/m", "inner pad contact damping"),
        ("co", m.co, "N s/m", "outer pad contact damping"),
        ("v", m.v, "m/(N rev)", "thermal expansion per force and revolution"),
    ] {
        mech.row(vec![key.into(), fmt_f64(value), unit.into(), meaning.into()]);
    }
    let mut thermal = Table::new(&["key", "value", "unit", "meaning"]);
    for (key, value, unit, meaning) in [
        ("mu", t.mu, "-", "friction coefficient"),
        ("F", t.pad_force, "N", "pad force"),
        ("r", t.friction_radius, "m", "effective friction radius"),
        ("lambda", t.conductivity, "W/(m K)", "disc conductivity"),
        ("rho", t.density, "kg/m^3", "disc density"),
        ("c", t.specific_heat, "J/(kg K)", "disc specific heat"),
        ("kappa", t.diffusivity(), "m^2/s", "diffusivity lambda/(rho c), derived"),
        ("T_inf", t.ambient_temperature, "K", "ambient and initial temperature"),
        ("A", t.pad_area, "m^2", "pad area"),
        ("nu0", t.air_viscosity, "m^2/s", "kinematic viscosity of air"),
        ("lambda0", t.air_conductivity, "W/(m K)", "conductivity of air"),
        ("f_pr", t.convection_coefficient, "-", "rotating-disc convection coefficient"),
        ("eps", t.emissivity, "-", "emissivity"),
        ("sigma_sb", t.stefan_boltzmann, "W/(m^2 K^4)", "Stefan-Boltzmann constant"),
        ("T_w", t.wall_temperature, "K", "wall temperature for the cooling check"),
        ("H", t.thickness, "m", "disc thickness"),
        ("a", t.expansion_coefficient, "1/K", "linear thermal expansion coefficient"),
        ("n_elements", t.n_elements as f64, "-", "elements through the thickness"),
    ] {
        thermal.row(vec![key.into(), fmt_f64(value), unit.into(), meaning.into()]);
    }
    print!("Mechanical model (Table 2)\n{}\nThermal model (Table 1)\n{}", mech.render(), thermal.render());
    Ok(())
}
