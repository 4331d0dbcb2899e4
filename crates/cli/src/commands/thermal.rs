//! `judder thermal`: the disc temperature model of Section 2 at one speed.

use std::path::{Path, PathBuf};

use judder_results::{
    REVOLUTIONS_CSV, RevolutionRow, RunWriter, THERMAL_CSV, THERMAL_JSON, THERMAL_RUN, ThermalDoc, ThermalRow,
};
use judder_thermal::{ThermalHistory, ThermalRun};

use judder_results::format::engineering;

use super::{ParamsArg, print_json};
use crate::failure::Failure;
use crate::output::outln;

/// Disc temperature, thickness and the thermal rates α, β at one speed
/// (Section 2: Eqs. 5–9, Figs. 2–4).
///
/// Solves the 1-D heat equation through the disc thickness by the explicit
/// scheme of Eq. 5 (Table 1's n elements, ghost-node flux boundary), heating
/// both faces under the pads for 1/6 of every revolution (q_in = μFrω/A) and
/// cooling them by rotating-disc convection and radiation for the other 5/6.
/// Prints the pad heat flux, the convection coefficient, the cooling loss at
/// T_w, the time step, the temperatures and thickness at the end, and α, β of
/// the last complete revolution (Eq. 9).
#[derive(Debug, clap::Args)]
#[command(group(clap::ArgGroup::new("speed").required(true).args(["speed_hz", "omega"])))]
pub struct Args {
    /// Rotation speed of the disc f, Hz (revolutions per second; ω = 2πf).
    #[arg(long, value_name = "HZ", allow_negative_numbers = true)]
    speed_hz: Option<f64>,
    /// Angular speed of the disc ω, rad/s (the paper's Section 2 example: 251).
    #[arg(long, value_name = "RAD_S", allow_negative_numbers = true)]
    omega: Option<f64>,
    /// Braking duration, s (constant speed throughout).
    #[arg(long, value_name = "S", default_value_t = 10.0, allow_negative_numbers = true)]
    duration: f64,
    /// Refinement factor K ≥ 1: the time step is T/M with M = K × the smallest
    /// multiple of 6 that meets Eq. 6 (Δt ≤ Δz²/(2κ)).
    #[arg(long, value_name = "K", default_value_t = ThermalRun::DEFAULT_REFINE, allow_negative_numbers = true)]
    refine: u32,
    /// Steps per revolution M instead of --refine: a positive multiple of 6
    /// meeting Eq. 6 (a value that violates it is refused, with the smallest
    /// valid M).
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    steps_per_rev: Option<u64>,
    #[command(flatten)]
    params: ParamsArg,
    /// Write thermal.csv (t_s, surface temperatures and mean in K, thickness
    /// in m; at most ~20 000 rows, always the last step) and revolutions.csv
    /// (index, t_entry_s, u_in_m, u_out_m, alpha, beta) into DIR.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Print JSON: {"omega_rad_s", "speed_hz", "q_in_w_m2", "h_w_m2k",
    /// "loss_ratio" (a fraction), "dt_s", "dt_max_s", "steps_per_rev", "alpha",
    /// "beta", "final": {"surface_inner_k", "surface_outer_k", "mean_k",
    /// "thickness_m"}, "energy_error"}.
    #[arg(long)]
    json: bool,
}

pub fn run(args: &Args) -> Result<(), Failure> {
    let request = judder_api::ThermalRequest {
        speed_hz: args.speed_hz,
        omega_rad_s: args.omega,
        duration_s: args.duration,
        refine: args.refine,
        steps_per_rev: args.steps_per_rev,
    };
    let (history, doc) = judder_api::thermal(&args.params.input(), &request)?;
    let rates = history.last_rates();
    let last = *history.final_sample();
    let speed_hz = doc.speed_hz;
    if let Some(dir) = &args.out {
        write_files(dir, &history, &doc)?;
    }
    if args.json {
        return print_json(&doc);
    }
    outln!(
        "Disc temperature at ω = {} rad/s (f = {} Hz), {} steps to t = {} s (Section 2, Eqs. 5–9)",
        engineering(history.omega_rad_s, 6),
        engineering(speed_hz, 6),
        history.total_steps,
        engineering(last.t_s, 7)
    )?;
    let line = |label: &str, text: String| outln!("  {label:<26}{text}");
    line("pad heat flux q_in", format!("{} W/m² (Eq. 2)", engineering(history.q_in_w_m2, 6)))?;
    line("convection h", format!("{} W/(m² K)", engineering(history.h_w_m2k, 5)))?;
    line("cooling loss at T_w", format!("{} % of q_in", engineering(100.0 * history.loss_ratio, 4)))?;
    line(
        "time step",
        format!(
            "dt = {} s, M = {} per revolution (Eq. 6: dt ≤ {} s, M ≥ {})",
            engineering(history.dt_s, 6),
            history.steps_per_rev,
            engineering(history.dt_max_s, 6),
            history.min_steps_per_rev
        ),
    )?;
    line(
        "at the end",
        format!(
            "inner face {:.2} K, outer face {:.2} K, mean {:.2} K (Eq. 7)",
            last.surface_inner_k, last.surface_outer_k, last.mean_k
        ),
    )?;
    line("thickness", format!("{:.9} m (Eq. 8)", last.thickness_m))?;
    match (history.last_revolution(), rates) {
        (Some(revolution), Ok(rates)) => line(
            &format!("last revolution (#{})", revolution.index),
            format!("alpha = {:.12}, beta = {:.12} (Eq. 9)", rates.alpha, rates.beta),
        )?,
        _ => line("alpha, beta", "n/a: no complete revolution".into())?,
    }
    line("energy balance", format!("relative error {:.1e}", history.energy_error))
}

fn write_files(dir: &Path, history: &ThermalHistory, doc: &ThermalDoc) -> Result<(), Failure> {
    let _lock = super::lock(dir, "judder thermal")?;
    let runtime = |e: judder_results::ResultsError| Failure::Runtime(e.into());
    let mut run = RunWriter::begin(dir, THERMAL_RUN).map_err(runtime)?;
    let samples: Vec<ThermalRow> = history
        .samples
        .iter()
        .map(|s| ThermalRow {
            t_s: s.t_s,
            surface_inner_k: s.surface_inner_k,
            surface_outer_k: s.surface_outer_k,
            mean_k: s.mean_k,
            thickness_m: s.thickness_m,
        })
        .collect();
    run.csv(THERMAL_CSV, &samples).map_err(runtime)?;
    let revolutions: Vec<RevolutionRow> = history
        .revolutions
        .iter()
        .map(|r| RevolutionRow {
            index: r.index,
            t_entry_s: r.t_entry_s,
            u_in_m: r.u_in_m,
            u_out_m: r.u_out_m,
            alpha: r.alpha,
            beta: r.beta,
        })
        .collect();
    run.csv(REVOLUTIONS_CSV, &revolutions).map_err(runtime)?;
    run.json(THERMAL_JSON, doc).map_err(runtime)?;
    run.finish(&format!("omega {} rad/s, {} steps", history.omega_rad_s, history.total_steps))
        .map_err(runtime)
}
