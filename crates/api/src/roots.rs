//! `judder roots`: every root of one strip at one speed, and its `--json`.

use judder_det::{
    CharacteristicMatrix, DEFAULT_SIGMA_RANGE, Phasor, RootDerivatives, RootOptions, StripSolution,
    solve_strip,
};
use serde::Serialize;

use crate::{ApiError, ParamsInput, check_hot_spots};

/// The inputs of `judder roots`.
#[derive(Debug, Clone, PartialEq)]
pub struct RootsRequest {
    /// Rotation speed of the disc f, Hz.
    pub speed_hz: f64,
    /// Hot-spot number N (≥ 1): the strip N − ½ ≤ Im s < N + ½.
    pub hot_spots: i64,
    /// σ_min, σ_max searched (dimensionless; growth rate = σ·2πf).
    pub sigma_range: (f64, f64),
    /// Expansion rate α of Eq. (9), dimensionless; None: 1 or `rates.alpha`.
    pub alpha: Option<f64>,
    /// Shrinkage rate β of Eq. (9), dimensionless; None: 1 or `rates.beta`.
    pub beta: Option<f64>,
    /// Also compute every root's sensitivities.
    pub sensitivity: bool,
}

impl RootsRequest {
    /// The default σ region, α = β = 1, no sensitivities.
    pub fn new(speed_hz: f64, hot_spots: i64) -> Self {
        Self {
            speed_hz,
            hot_spots,
            sigma_range: DEFAULT_SIGMA_RANGE,
            alpha: None,
            beta: None,
            sensitivity: false,
        }
    }
}

/// A solved strip, with what `judder roots` prints.
pub struct RootsOutcome {
    /// The speed asked for, Hz.
    pub speed_hz: f64,
    /// The roots, their count and certificate.
    pub strip: StripSolution,
    /// Per root, with `sensitivity`.
    pub sensitivity: Option<Vec<RootSensitivity>>,
}

impl RootsOutcome {
    /// The `judder roots --json` document.
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::to_value(to_json(self.speed_hz, &self.strip, self.sensitivity.as_deref()))
            .expect("plain numbers and strings serialise")
    }
}

/// Solves one strip: the parameters, the hot-spot number and the rates are
/// checked in this order (the CLI's), then every root of the strip is found
/// and certified.
pub fn roots(params: &ParamsInput, request: &RootsRequest) -> Result<RootsOutcome, ApiError> {
    let loaded = params.load()?;
    let n = check_hot_spots(request.hot_spots)?;
    let rates = params.rates(request.alpha, request.beta)?;
    let matrix =
        CharacteristicMatrix::new(&loaded.mechanical, request.speed_hz, rates).map_err(ApiError::input)?;
    let strip = solve_strip(&matrix, n, request.sigma_range, &[], &RootOptions::default())
        .map_err(ApiError::input)?;
    let sensitivity = request.sensitivity.then(|| sensitivities(&matrix, &strip));
    Ok(RootsOutcome { speed_hz: request.speed_hz, strip, sensitivity })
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
pub struct RootSensitivity {
    /// The condition figure of the root (≥ 1).
    pub condition: f64,
    /// The sensitivities ranked by the growth change for +1 %; None when
    /// the root is nearly double.
    pub ranked: Option<Vec<judder_det::ParameterSensitivity>>,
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
                    x1: r.mode.x1().into(),
                    x2: r.mode.x2().into(),
                    x3: r.mode.x3().into(),
                    u_i: r.mode.u_i().into(),
                    u_o: r.mode.u_o().into(),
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
