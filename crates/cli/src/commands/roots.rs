//! `judder roots`: every root of one strip at one speed.

use judder_api::{RootSensitivity, RootsRequest};
use judder_det::{DEFAULT_SIGMA_RANGE, ILL_CONDITIONED, Phasor, StripSolution};
use judder_results::format::engineering;

use super::{ParamsArg, print_json};
use crate::failure::Failure;
use crate::output::{out, outln};
use crate::table::Table;

/// Every characteristic root of one hot-spot strip at one rotation speed.
///
/// Searches σ_min ≤ σ ≤ σ_max, N − ½ ≤ Im s < N + ½, counts the roots by the
/// argument principle and finds them all; `certified` says the count is
/// exact and every counted root was found. Each root is labelled in-phase or
/// anti-phase (the thermal pair, by the relative phase of u_i and u_o) or
/// mechanical, with its complex mode normalised to x1 = 1∠0° (Table 4).
///
/// With --sensitivity, each root also gets its derivatives with respect to
/// every parameter of A(s) (ds/dθ = −yᵀ(∂A/∂θ)x / yᵀ(∂A/∂s)x, analytic; see
/// docs/model.md "Sensitivities"), ranked by the change of the growth rate
/// for +1 % of the parameter.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Rotation speed of the disc f, Hz (revolutions per second).
    #[arg(long, value_name = "HZ", allow_negative_numbers = true)]
    speed_hz: f64,
    /// Hot-spot number N (≥ 1): the strip N − ½ ≤ Im s < N + ½.
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    hot_spots: i64,
    /// Smallest σ searched (dimensionless; growth rate = σ·2πf).
    #[arg(long, value_name = "A", default_value_t = DEFAULT_SIGMA_RANGE.0, allow_negative_numbers = true)]
    sigma_min: f64,
    /// Largest σ searched.
    #[arg(long, value_name = "B", default_value_t = DEFAULT_SIGMA_RANGE.1, allow_negative_numbers = true)]
    sigma_max: f64,
    /// Expansion rate α of Eq. (9), dimensionless (the paper's Fig. 6 uses 1). Default 1
    /// (also `--set rates.alpha=X`).
    #[arg(long, value_name = "X", allow_negative_numbers = true)]
    alpha: Option<f64>,
    /// Shrinkage rate β of Eq. (9), dimensionless (the paper's Fig. 6 uses 1). Default 1 (also
    /// `--set rates.beta=Y`).
    #[arg(long, value_name = "Y", allow_negative_numbers = true)]
    beta: Option<f64>,
    #[command(flatten)]
    params: ParamsArg,
    /// Also give each root's sensitivities: d(growth)/dθ (1/s per unit of θ), d(frequency)/dθ
    /// (Hz per unit) and the growth change for +1 % of θ, for every mechanical parameter, α, β and
    /// the speed, ranked by that change. A nearly double root (condition ≥ 1e10) is flagged
    /// instead.
    #[arg(long)]
    sensitivity: bool,
    /// Print JSON instead of tables.
    #[arg(long)]
    json: bool,
}

/// The hot-spot number as a strip index, with the library's message.
pub fn hot_spots(n: i64) -> Result<u32, Failure> {
    Ok(judder_api::check_hot_spots(n)?)
}

pub fn run(args: &Args) -> Result<(), Failure> {
    let request = RootsRequest {
        speed_hz: args.speed_hz,
        hot_spots: args.hot_spots,
        sigma_range: (args.sigma_min, args.sigma_max),
        alpha: args.alpha,
        beta: args.beta,
        sensitivity: args.sensitivity,
    };
    let outcome = judder_api::roots(&args.params.input(), &request)?;
    if args.json {
        return print_json(&outcome.to_json());
    }
    let strip = &outcome.strip;
    let n = strip.hot_spots;
    let r = &strip.region;
    let found = strip.roots.len();
    let verdict = if strip.certified() {
        format!(
            "{found} root{}, count certified by the argument principle",
            if found == 1 { "" } else { "s" }
        )
    } else {
        let count = strip.count.map_or("no count".to_owned(), |c| format!("counted {c}"));
        format!(
            "NOT certified ({}): {count}, {found} found; {}",
            strip.certificate.status(),
            strip.certificate.reason()
        )
    };
    outln!(
        "{} Hz, N = {}: σ in [{}, {}], Im s in [{}, {}): {verdict}",
        args.speed_hz,
        n,
        r.sigma_min,
        r.sigma_max,
        r.im_min,
        r.im_max,
    )?;
    let mut roots = Table::new(&["branch", "sigma", "Im s", "growth 1/s", "frequency Hz", "stable"]);
    for root in &strip.roots {
        roots.row(vec![
            root.branch.name().into(),
            format!("{:.9}", root.s.re),
            format!("{:.9}", root.s.im),
            format!("{:.6}", root.growth_per_s),
            format!("{:.4}", root.frequency_hz),
            if root.s.re < 0.0 { "yes" } else { "NO (judder)" }.into(),
        ]);
    }
    out!("{}", roots.render())?;
    outln!("\nComplex modes, normalised to x1 = 1∠0° (amplitude∠phase in degrees):")?;
    let phasor = |p: Phasor| format!("{:.4}∠{:.2}°", p.amplitude, p.phase_deg);
    let mut modes = Table::new(&["branch", "x2", "x3", "u_i", "u_o"]);
    for root in &strip.roots {
        modes.row(vec![
            root.branch.name().into(),
            phasor(root.mode.x2()),
            phasor(root.mode.x3()),
            phasor(root.mode.u_i()),
            phasor(root.mode.u_o()),
        ]);
    }
    out!("{}", modes.render())?;
    if let Some(sensitivity) = &outcome.sensitivity {
        print_sensitivities(strip, sensitivity)?;
    }
    Ok(())
}

fn print_sensitivities(strip: &StripSolution, sensitivity: &[RootSensitivity]) -> Result<(), Failure> {
    for (root, s) in strip.roots.iter().zip(sensitivity) {
        outln!(
            "\nSensitivities of the {} root (growth {} 1/s, condition {}):",
            root.branch.name(),
            engineering(root.growth_per_s, 6),
            engineering(s.condition, 3)
        )?;
        let Some(ranked) = &s.ranked else {
            outln!(
                "  nearly double root (condition ≥ {}): its derivatives are not defined; move the speed \
                 or the parameters slightly",
                engineering(ILL_CONDITIONED, 1)
            )?;
            continue;
        };
        let mut table = Table::new(&[
            "parameter",
            "value",
            "growth per +1 % (1/s)",
            "d growth/dθ (1/s per unit)",
            "d freq/dθ (Hz per unit)",
        ]);
        for p in ranked {
            table.row(vec![
                p.parameter.name().into(),
                match p.parameter.unit() {
                    "-" => engineering(p.value, 6),
                    unit => format!("{} {unit}", engineering(p.value, 6)),
                },
                engineering(p.growth_change_per_percent, 4),
                engineering(p.d_growth_per_s, 4),
                engineering(p.d_frequency_hz, 4),
            ]);
        }
        out!("{}", table.render())?;
    }
    Ok(())
}
