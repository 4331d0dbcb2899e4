//! `judder roots`: every root of one strip at one speed.

use judder_det::{
    CharacteristicMatrix, DEFAULT_SIGMA_RANGE, DetError, ILL_CONDITIONED, Phasor, RootDerivatives,
    RootOptions, StripSolution, solve_strip,
};
use judder_results::format::engineering;
use serde::Serialize;

use super::{ParamsArg, print_json};
use crate::failure::{Failure, InputContext};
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

/// Version of the `judder roots --json` layout.
const ROOTS_SCHEMA_VERSION: u32 = 1;

#[derive(Serialize)]
struct RootsJson {
    schema_version: u32,
    speed_hz: f64,
    hot_spots: u32,
    region: RegionJson,
    /// The argument-principle count; null when no contour was integrated.
    count: Option<usize>,
    certified: bool,
    certificate: CertificateJson,
    roots: Vec<RootJson>,
}

#[derive(Serialize)]
struct CertificateJson {
    status: &'static str,
    reason: String,
}

#[derive(Serialize)]
struct RegionJson {
    sigma_min: f64,
    sigma_max: f64,
    im_min: f64,
    im_max: f64,
}

#[derive(Serialize)]
struct RootJson {
    sigma: f64,
    im: f64,
    growth_per_s: f64,
    frequency_hz: f64,
    branch: &'static str,
    mode: ModeJson,
    /// With --sensitivity: the root's condition figure (≥ 1).
    #[serde(skip_serializing_if = "Option::is_none")]
    condition: Option<f64>,
    /// With --sensitivity: whether the root is nearly double.
    #[serde(skip_serializing_if = "Option::is_none")]
    ill_conditioned: Option<bool>,
    /// With --sensitivity: ranked by |growth_change_per_percent|; empty
    /// when ill-conditioned.
    #[serde(skip_serializing_if = "Option::is_none")]
    sensitivity: Option<Vec<SensitivityJson>>,
}

#[derive(Serialize)]
struct SensitivityJson {
    param: &'static str,
    unit: &'static str,
    value: f64,
    d_growth_per_s: f64,
    d_frequency_hz: f64,
    growth_change_per_percent: f64,
}

/// A root's sensitivities, or None (with its condition) when nearly double.
struct RootSensitivity {
    condition: f64,
    ranked: Option<Vec<judder_det::ParameterSensitivity>>,
}

fn sensitivities(matrix: &CharacteristicMatrix, strip: &StripSolution) -> Vec<RootSensitivity> {
    strip
        .roots
        .iter()
        .map(|root| {
            let derivatives = RootDerivatives::at(matrix, root.s);
            RootSensitivity {
                condition: derivatives.condition,
                ranked: (!derivatives.ill_conditioned()).then(|| derivatives.ranked(matrix)),
            }
        })
        .collect()
}

#[derive(Serialize)]
struct ModeJson {
    x1: PhasorJson,
    x2: PhasorJson,
    x3: PhasorJson,
    u_i: PhasorJson,
    u_o: PhasorJson,
}

#[derive(Serialize)]
struct PhasorJson {
    amplitude: f64,
    phase_deg: f64,
}

impl From<Phasor> for PhasorJson {
    fn from(p: Phasor) -> Self {
        Self { amplitude: p.amplitude, phase_deg: p.phase_deg }
    }
}

fn to_json(speed_hz: f64, strip: &StripSolution, sensitivity: Option<&[RootSensitivity]>) -> RootsJson {
    RootsJson {
        schema_version: ROOTS_SCHEMA_VERSION,
        speed_hz,
        hot_spots: strip.hot_spots,
        region: RegionJson {
            sigma_min: strip.region.sigma_min,
            sigma_max: strip.region.sigma_max,
            im_min: strip.region.im_min,
            im_max: strip.region.im_max,
        },
        count: strip.count,
        certified: strip.certified(),
        certificate: CertificateJson {
            status: strip.certificate.status(),
            reason: strip.certificate.reason(),
        },
        roots: strip
            .roots
            .iter()
            .enumerate()
            .map(|(i, r)| RootJson {
                sigma: r.s.re,
                im: r.s.im,
                growth_per_s: r.growth_per_s,
                frequency_hz: r.frequency_hz,
                branch: r.branch.name(),
                mode: ModeJson {
                    x1: r.mode.x1.into(),
                    x2: r.mode.x2.into(),
                    x3: r.mode.x3.into(),
                    u_i: r.mode.u_i.into(),
                    u_o: r.mode.u_o.into(),
                },
                condition: sensitivity.map(|s| s[i].condition),
                ill_conditioned: sensitivity.map(|s| s[i].ranked.is_none()),
                sensitivity: sensitivity.map(|s| {
                    s[i].ranked
                        .iter()
                        .flatten()
                        .map(|p| SensitivityJson {
                            param: p.parameter.name(),
                            unit: p.parameter.unit(),
                            value: p.value,
                            d_growth_per_s: p.d_growth_per_s,
                            d_frequency_hz: p.d_frequency_hz,
                            growth_change_per_percent: p.growth_change_per_percent,
                        })
                        .collect()
                }),
            })
            .collect(),
    }
}

/// The hot-spot number as a strip index, with the library's message.
pub fn hot_spots(n: i64) -> Result<u32, Failure> {
    if n < 1 {
        return Err(DetError::HotSpots(n)).input();
    }
    if n > judder_det::MAX_HOT_SPOTS {
        return Err(DetError::HotSpotsTooLarge(n)).input();
    }
    Ok(n as u32)
}

pub fn run(args: &Args) -> Result<(), Failure> {
    let params = args.params.load()?;
    let n = hot_spots(args.hot_spots)?;
    let rates = args.params.rates(args.alpha, args.beta)?;
    let matrix = CharacteristicMatrix::new(&params.mechanical, args.speed_hz, rates).input()?;
    let strip =
        solve_strip(&matrix, n, (args.sigma_min, args.sigma_max), &[], &RootOptions::default()).input()?;
    let sensitivity = args.sensitivity.then(|| sensitivities(&matrix, &strip));
    if args.json {
        return print_json(&to_json(args.speed_hz, &strip, sensitivity.as_deref()));
    }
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
            phasor(root.mode.x2),
            phasor(root.mode.x3),
            phasor(root.mode.u_i),
            phasor(root.mode.u_o),
        ]);
    }
    out!("{}", modes.render())?;
    if let Some(sensitivity) = sensitivity {
        print_sensitivities(&strip, &sensitivity)?;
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
