//! `judder simulate`: time-domain simulation at one speed (Section 3.4,
//! Figs. 7–10), compared with the linear analysis.

use judder_model::Params;
use judder_model::Vehicle;
use judder_results::{
    AgreementDoc, GrowthFitDoc, HotSpotMapDoc, LinearDoc, SIMULATION_SCHEMA_VERSION, SimulationDoc,
    SpectrumDoc,
};
use judder_sim::{
    Analysis, AnalysisOptions, DEFAULT_DTV_M, DEFAULT_DURATION_S, DEFAULT_INITIAL_X1_M, HotSpotMap,
    InitialState, Plan, Progress, Run, SimConfig, SimError,
};

use crate::{ApiError, ParamsInput, check_hot_spots};

/// The inputs of `judder simulate`.
#[derive(Debug, Clone, PartialEq)]
pub struct SimRequest {
    /// Rotation speed of the disc f, Hz.
    pub speed_hz: f64,
    /// Simulated time, s.
    pub duration_s: f64,
    /// Steps per revolution M (None: 40 steps per period of the highest mode).
    pub steps_per_rev: Option<i64>,
    /// Expansion rate α of Eq. (9), dimensionless; None: 1 or `rates.alpha`.
    pub alpha: Option<f64>,
    /// Shrinkage rate β of Eq. (9), dimensionless; None: 1 or `rates.beta`.
    pub beta: Option<f64>,
    /// Initial displacement of the inner caliper block x1(0), m.
    pub initial_x1_m: f64,
    /// Largest hot-spot number of the linear comparison (strips 1..=N).
    pub hot_spots_max: i64,
    /// Thickness variation the hot-spot map is scaled to, µm peak-to-peak.
    pub dtv_um: f64,
}

impl SimRequest {
    /// The CLI's defaults at `speed_hz`.
    pub fn new(speed_hz: f64) -> Self {
        Self {
            speed_hz,
            duration_s: DEFAULT_DURATION_S,
            steps_per_rev: None,
            alpha: None,
            beta: None,
            initial_x1_m: DEFAULT_INITIAL_X1_M,
            hot_spots_max: 30,
            dtv_um: DEFAULT_DTV_M * 1e6,
        }
    }
}

const MAP_NOTE: &str = "the linear model fixes only the shape of the expansion pattern, not its size: \
                        u_i and u_o are scaled so that the thickness variation (peak-to-peak of u_i + u_o) \
                        equals dtv_um, and each face's rise is u/(a*H/2) on top of the Section 2 face \
                        temperature at the last pad exit";

/// A checked simulation, ready to run.
pub struct SimPrepared {
    request: SimRequest,
    params: Params,
    vehicle: Option<Vehicle>,
    hot_spots_max: u32,
    config: SimConfig,
    /// The step plan: steps, step size, duration.
    pub plan: Plan,
}

/// Everything a run produced.
pub struct SimOutcome {
    /// The time series.
    pub run: Run,
    /// Growth, spectrum and profile read off the run.
    pub analysis: Analysis,
    /// The hot-spot map (Fig. 10).
    pub map: HotSpotMap,
    /// The `judder simulate --json` document.
    pub json: SimulationDoc,
}

/// Checks the inputs in the CLI's order (parameters, hot-spot number, steps,
/// rates, the step plan, the thickness variation) without running anything.
pub fn prepare_simulation(params: &ParamsInput, request: &SimRequest) -> Result<SimPrepared, ApiError> {
    let loaded = params.load()?;
    let hot_spots_max = check_hot_spots(request.hot_spots_max)?;
    let steps_per_rev = match request.steps_per_rev {
        Some(m) if m < 1 => {
            return Err(ApiError::input(format!(
                "steps per revolution --steps-per-rev must be positive, got {m}"
            )));
        }
        Some(m) => Some(usize::try_from(m).map_err(ApiError::input)?),
        None => None,
    };
    let mut config = SimConfig::new(request.speed_hz, request.duration_s);
    config.steps_per_rev = steps_per_rev;
    config.rates = params.rates(request.alpha, request.beta)?;
    config.initial = InitialState { x: [request.initial_x1_m, 0.0, 0.0], ..InitialState::default() };
    let plan = config.plan(&loaded.mechanical).map_err(ApiError::input)?;
    if !(request.dtv_um.is_finite() && request.dtv_um > 0.0) {
        return Err(ApiError::input(format!(
            "thickness variation --dtv-um must be a positive number of µm, got {}",
            request.dtv_um
        )));
    }
    let vehicle = params.document()?.vehicle();
    Ok(SimPrepared { request: request.clone(), params: loaded, vehicle, hot_spots_max, config, plan })
}

/// Errors of the library that follow from the input, or from the run itself
/// (overflow: a failure while running).
fn classify(error: SimError) -> ApiError {
    match error {
        SimError::NotFinite { .. } => ApiError::runtime(error),
        other => ApiError::input(other),
    }
}

impl SimPrepared {
    /// Integrates, analyses and compares with the rightmost root; `progress`
    /// gets the steps done.
    pub fn run(&self, progress: impl FnMut(Progress)) -> Result<SimOutcome, ApiError> {
        let run = judder_sim::simulate_with_progress(&self.params.mechanical, &self.config, progress)
            .map_err(classify)?;
        let options = AnalysisOptions {
            spectrum_window_s: AnalysisOptions::default().spectrum_window_s.min(self.plan.duration_s),
            ..AnalysisOptions::default()
        };
        let analysis = judder_sim::analyse(&run, &options).map_err(classify)?;
        let linear = judder_sim::rightmost_root(
            &self.params.mechanical,
            self.plan.speed_hz,
            self.config.rates,
            1..=self.hot_spots_max,
        )
        .map_err(classify)?;
        let exit =
            judder_sim::pad_exit_temperatures(&self.params.thermal, self.plan.speed_hz, self.plan.duration_s)
                .map_err(classify)?;
        let map = judder_sim::hot_spot_map(
            &run.last_revolution,
            &self.params.thermal,
            self.request.dtv_um * 1e-6,
            [exit.inner_k, exit.outer_k],
        )
        .map_err(classify)?;
        let max = |v: &[f64]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let growth = &analysis.growth;
        let spectrum = &analysis.spectrum;
        let root = &linear.root;
        let json = SimulationDoc {
            schema_version: SIMULATION_SCHEMA_VERSION,
            params: judder_io::ParamsDocument::full(&self.params).with_vehicle(self.vehicle),
            speed_hz: self.plan.speed_hz,
            duration_s: self.plan.duration_s,
            steps_per_rev: self.plan.steps_per_rev,
            step_s: self.plan.step_s,
            steps: self.plan.steps,
            steps_per_mode_period: self.plan.steps_per_mode_period,
            alpha: self.config.rates.alpha,
            beta: self.config.rates.beta,
            initial_x1_m: self.config.initial.x[0],
            growth_per_s: growth.growth_per_s,
            growth_fit: GrowthFitDoc {
                method: "least-squares slope of ln|x1| at its extrema (parabolic refinement)".into(),
                start_s: growth.start_s,
                end_s: growth.end_s,
                extrema: growth.extrema,
                rms_residual: growth.rms_residual,
                intercept_ln_m: growth.intercept_ln_m,
            },
            peak_frequency_hz: spectrum.peak_frequency_hz,
            spectrum: SpectrumDoc {
                window: "hann, zero-padded to a power of two >= 8x, log-parabolic peak interpolation".into(),
                start_s: spectrum.start_s,
                end_s: spectrum.end_s,
                frequency_step_hz: spectrum.frequency_step_hz,
                peak_amplitude_m: spectrum.peak_amplitude,
            },
            hot_spots: analysis.profile.hot_spots,
            hot_spots_outer: analysis.profile.hot_spots_outer,
            u_phase_deg: analysis.profile.u_phase_deg,
            u_amplitude_ratio: analysis.profile.u_amplitude_ratio,
            linear: LinearDoc {
                growth_per_s: root.growth_per_s,
                frequency_hz: root.frequency_hz,
                hot_spots: linear.hot_spots,
                sigma: root.s.re,
                im: root.s.im,
                branch: root.branch.name().into(),
                u_phase_deg: root.mode.u_phase_deg(),
                certified: linear.certified,
                hot_spot_range: [linear.range.0, linear.range.1],
            },
            agreement: AgreementDoc {
                growth_relative_difference: growth.growth_per_s / root.growth_per_s - 1.0,
                frequency_difference_hz: spectrum.peak_frequency_hz - root.frequency_hz,
            },
            max_surface_temp_k: map.max_k,
            hot_spot_map: HotSpotMapDoc {
                note: MAP_NOTE.into(),
                dtv_um: map.dtv_m * 1e6,
                scale: map.scale,
                pad_exit_s: exit.time_s,
                face_temperature_inner_k: exit.inner_k,
                face_temperature_outer_k: exit.outer_k,
                face_expansion_pp_inner_um: map.face_expansion_pp_m[0] * 1e6,
                face_expansion_pp_outer_um: map.face_expansion_pp_m[1] * 1e6,
                max_inner_k: max(&map.inner_k),
                max_outer_k: max(&map.outer_k),
            },
        };
        Ok(SimOutcome { run, analysis, map, json })
    }
}
