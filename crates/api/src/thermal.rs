//! `judder thermal`: the disc temperature model of Section 2 at one speed.

use std::f64::consts::PI;

use judder_io::ParamsDocument;
use judder_results::{THERMAL_SCHEMA_VERSION, ThermalDoc, ThermalFinalDoc};
use judder_thermal::{ThermalHistory, ThermalRun, simulate};

use crate::{ApiError, ParamsInput};

/// The inputs of `judder thermal`: a speed (`speed_hz` or `omega_rad_s`;
/// `speed_hz` wins when both are given) and the run.
#[derive(Debug, Clone, PartialEq)]
pub struct ThermalRequest {
    /// Rotation speed of the disc f, Hz.
    pub speed_hz: Option<f64>,
    /// Angular speed of the disc ω, rad/s (used when `speed_hz` is None).
    pub omega_rad_s: Option<f64>,
    /// Braking duration, s (constant speed throughout).
    pub duration_s: f64,
    /// Refinement factor K ≥ 1 of the time step (default
    /// [`ThermalRun::DEFAULT_REFINE`]).
    pub refine: u32,
    /// Steps per revolution M instead of `refine`.
    pub steps_per_rev: Option<u64>,
}

impl ThermalRequest {
    /// A run of `duration_s` at `speed_hz` with the default step.
    pub fn at_speed_hz(speed_hz: f64, duration_s: f64) -> Self {
        Self {
            speed_hz: Some(speed_hz),
            omega_rad_s: None,
            duration_s,
            refine: ThermalRun::DEFAULT_REFINE,
            steps_per_rev: None,
        }
    }
}

/// Runs the thermal model: its history and the `judder thermal --json`
/// document. Refuses `rates.*` settings (the thermal model gives α, β).
pub fn thermal(
    params: &ParamsInput,
    request: &ThermalRequest,
) -> Result<(ThermalHistory, ThermalDoc), ApiError> {
    params.without_rates("thermal")?;
    let loaded = params.load()?;
    let run = match (request.speed_hz, request.omega_rad_s) {
        (Some(f), _) => ThermalRun::at_speed_hz(f, request.duration_s).map_err(ApiError::input)?,
        (None, Some(omega)) => ThermalRun::new(omega, request.duration_s),
        (None, None) => return Err(ApiError::input("give a speed: speed_hz or omega_rad_s")),
    };
    let run = ThermalRun { refine: request.refine, steps_per_rev: request.steps_per_rev, ..run };
    let history = simulate(&loaded.thermal, &run).map_err(ApiError::input)?;
    let rates = history.last_rates();
    let last = *history.final_sample();
    let speed_hz = request.speed_hz.unwrap_or(history.omega_rad_s / (2.0 * PI));
    let doc = ThermalDoc {
        schema_version: THERMAL_SCHEMA_VERSION,
        params: ParamsDocument::full(&loaded).with_vehicle(params.document()?.vehicle()),
        omega_rad_s: history.omega_rad_s,
        speed_hz,
        duration_s: last.t_s,
        q_in_w_m2: history.q_in_w_m2,
        h_w_m2k: history.h_w_m2k,
        loss_ratio: history.loss_ratio,
        dt_s: history.dt_s,
        dt_max_s: history.dt_max_s,
        steps_per_rev: history.steps_per_rev,
        alpha: rates.as_ref().ok().map(|r| r.alpha),
        beta: rates.as_ref().ok().map(|r| r.beta),
        last: ThermalFinalDoc {
            surface_inner_k: last.surface_inner_k,
            surface_outer_k: last.surface_outer_k,
            mean_k: last.mean_k,
            thickness_m: last.thickness_m,
        },
        energy_error: history.energy_error,
    };
    Ok((history, doc))
}
