//! The simulation against the linear analysis (docs/model.md §7–8, issue 5).
//!
//! Section 3.4 of the paper integrates Eqs. (10)–(14) at 41.39 Hz: x1 grows
//! (Fig. 7), its spectrum over 9–10 s peaks at 413.9 Hz (Fig. 8; 414.14 Hz
//! exactly, the paper reads a 1 Hz-resolution spectrum), u_i and u_o show 10
//! bumps over one revolution, out of phase (Fig. 9), and both faces carry 10
//! hot spots above 600 K (Fig. 10). The growth rate and frequency of the run
//! must be those of the rightmost characteristic root at that speed.
//!
//! The two other speeds are where the growth rate σω of N = 8 and of N = 13
//! peaks in the linear analysis (Fig. 6 style scan in 0.01 Hz steps):
//! 51.74 Hz (2.108 1/s, 414.22 Hz) and 31.84 Hz (1.309 1/s, 414.10 Hz).

use judder_det::Branch;
use judder_model::{MechanicalParams, ThermalParams, ThermalRates};
use judder_sim::{
    Analysis, AnalysisOptions, DEFAULT_DTV_M, DEFAULT_HOT_SPOT_RANGE, LinearReference, Run, SimConfig,
    SimError, analyse, default_steps_per_rev, hot_spot_map, minimum_steps_per_rev, pad_exit_temperatures,
    rightmost_root, simulate,
};

struct Case {
    run: Run,
    analysis: Analysis,
    linear: LinearReference,
}

fn case(speed_hz: f64, rates: ThermalRates) -> Case {
    let params = MechanicalParams::paper();
    let mut config = SimConfig::new(speed_hz, 10.0);
    config.rates = rates;
    let run = simulate(&params, &config).unwrap();
    let analysis = analyse(&run, &AnalysisOptions::default()).unwrap();
    let linear = rightmost_root(&params, speed_hz, rates, DEFAULT_HOT_SPOT_RANGE).unwrap();
    Case { run, analysis, linear }
}

/// Phase distance from 180°, degrees.
fn off_anti_phase(phase_deg: f64) -> f64 {
    180.0 - phase_deg.abs()
}

/// The acceptance of issue 5 at one speed: growth within 0.5 %, spectral
/// peak within 0.05 Hz, the dominant hot-spot number on both faces, faces
/// out of phase within 10°. Also the phase and amplitude ratio of the faces
/// against the root's complex mode (Table 4 at 41.39 Hz).
fn assert_agreement(c: &Case, hot_spots: u32) {
    let root = &c.linear.root;
    assert!(c.linear.certified);
    assert_eq!(c.linear.hot_spots, hot_spots, "{:?}", c.linear);
    assert_eq!(root.branch, Branch::AntiPhase);
    let growth = c.analysis.growth.growth_per_s;
    let relative = growth / root.growth_per_s - 1.0;
    // Measured: |relative| ≤ 1.3e-6 at all three speeds; guard 1e-4.
    assert!(relative.abs() < 1e-4, "growth {growth} vs {} ({relative:e})", root.growth_per_s);
    let peak = c.analysis.spectrum.peak_frequency_hz;
    // Measured: within 1e-4 Hz.
    assert!((peak - root.frequency_hz).abs() < 0.005, "peak {peak} vs {}", root.frequency_hz);
    let profile = &c.analysis.profile;
    assert_eq!(profile.hot_spots, hot_spots as usize);
    assert_eq!(profile.hot_spots_outer, hot_spots as usize);
    let phase = profile.u_phase_deg.unwrap();
    assert!(off_anti_phase(phase).abs() < 10.0, "phase {phase}");
    assert!((phase - root.mode.u_phase_deg()).abs() < 0.05, "{phase} vs {}", root.mode.u_phase_deg());
    let ratio = root.mode.u_o().amplitude / root.mode.u_i().amplitude;
    assert!((profile.u_amplitude_ratio.unwrap() - ratio).abs() < 1e-3, "{profile:?} vs {ratio}");
    assert!(c.analysis.growth.rms_residual < 0.01, "{:?}", c.analysis.growth);
}

/// Figs. 7–9 at 41.39 Hz, the paper's operating point: N = 10, 414.14 Hz.
#[test]
fn figs_7_to_9_at_41_39_hz() {
    let c = case(41.39, ThermalRates::UNIT);
    assert_agreement(&c, 10);
    assert!((c.linear.root.frequency_hz - 414.14).abs() < 0.01);
    // Table 4: u_o/u_i = 0.1151∠−43.1° / 0.1336∠−223.8° = 0.8615∠180.7°.
    let p = &c.analysis.profile;
    assert!((p.u_amplitude_ratio.unwrap() - 0.1151 / 0.1336).abs() < 0.002, "{p:?}");
    assert!((p.u_phase_deg.unwrap() + 179.3).abs() < 0.6, "{p:?}");
    assert_eq!(c.run.plan.steps_per_rev, 2219);
    // x1 grows from 1 µm (Fig. 7): the root's share of the knock, ~1e-8 m,
    // times e^{1.694·10} = 2.2e7 gives ~0.3 m over the last revolution
    // (the model is linear, so the size means nothing physical).
    let last = c.run.x1[c.run.x1.len() - 2219..].iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    assert!(last > 1e5 * 1e-6 && last < 1e7 * 1e-6, "{last}");
}

/// N = 8 dominates at 51.74 Hz.
#[test]
fn eight_hot_spots_at_51_74_hz() {
    let c = case(51.74, ThermalRates::UNIT);
    assert_agreement(&c, 8);
    assert!((c.linear.root.frequency_hz - 414.22).abs() < 0.01, "{:?}", c.linear.root);
}

/// N = 13 dominates at 31.84 Hz.
#[test]
fn thirteen_hot_spots_at_31_84_hz() {
    let c = case(31.84, ThermalRates::UNIT);
    assert_agreement(&c, 13);
    assert!((c.linear.root.frequency_hz - 414.10).abs() < 0.01, "{:?}", c.linear.root);
}

/// α ≠ 1 and β < 1 (docs/model.md §5: both choices must be available) enter the
/// simulation exactly as the characteristic matrix: β = 0.995 lowers every σ
/// by ln(β)/2π and α = 1.2 strengthens the thermal feedback.
#[test]
fn rates_other_than_one_agree_too() {
    let rates = ThermalRates { alpha: 1.2, beta: 0.995 };
    let c = case(41.39, rates);
    assert_agreement(&c, 10);
    let unit = rightmost_root(&MechanicalParams::paper(), 41.39, ThermalRates::UNIT, 10..=10).unwrap();
    assert!((c.linear.root.growth_per_s - unit.root.growth_per_s).abs() > 0.1);
}

/// Convergence in M at the default M: the growth rate changes by less than
/// 1e-3 relative (issue 5) between M and 2M; measured ~1e-8.
#[test]
fn growth_converges_in_steps_per_revolution() {
    let params = MechanicalParams::paper();
    let m = default_steps_per_rev(&params, 41.39).unwrap();
    let growth = |steps: usize| {
        let mut config = SimConfig::new(41.39, 10.0);
        config.steps_per_rev = Some(steps);
        let run = simulate(&params, &config).unwrap();
        analyse(&run, &AnalysisOptions::default()).unwrap().growth.growth_per_s
    };
    let (coarse, fine) = (growth(m), growth(2 * m));
    let change = (coarse / fine - 1.0).abs();
    assert!(change < 1e-6, "{coarse} vs {fine}: {change:e}");
    // Even at the minimum M the growth is converged.
    let minimum = minimum_steps_per_rev(&params, 41.39).unwrap();
    assert_eq!(minimum, 1110);
    assert!((growth(minimum) / fine - 1.0).abs() < 1e-6);
}

/// Fig. 10: 10 hot spots on both faces, above 600 K at 10 s, the faces out
/// of phase; the pattern scaled to a 10 µm thickness variation.
#[test]
fn fig_10_hot_spot_map_at_41_39_hz() {
    let c = case(41.39, ThermalRates::UNIT);
    let thermal = ThermalParams::paper();
    let exit = pad_exit_temperatures(&thermal, 41.39, c.run.plan.duration_s).unwrap();
    assert!(exit.time_s > c.run.plan.duration_s - 1.0 / 41.39 && exit.time_s <= c.run.plan.duration_s);
    let map =
        hot_spot_map(&c.run.last_revolution, &thermal, DEFAULT_DTV_M, [exit.inner_k, exit.outer_k]).unwrap();
    assert!(map.max_k > 600.0, "{}", map.max_k);
    assert!(exit.inner_k > 600.0, "{exit:?}");
    let thickness: Vec<f64> = (0..map.angle_deg.len())
        .map(|j| map.scale * (c.run.last_revolution.u_i[j] + c.run.last_revolution.u_o[j]))
        .collect();
    let spread = thickness.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        - thickness.iter().copied().fold(f64::INFINITY, f64::min);
    assert!((spread - 10e-6).abs() < 1e-12, "{spread}");
    // Hot spots of the map: maxima of each face's temperature, from the
    // analysis of the same (unscaled) pattern.
    assert_eq!(c.analysis.profile.hot_spots, 10);
    assert_eq!(c.analysis.profile.hot_spots_outer, 10);
    // Where the inner face is hottest, the outer face is below its base.
    let hottest = (0..map.inner_k.len()).max_by(|&a, &b| map.inner_k[a].total_cmp(&map.inner_k[b])).unwrap();
    assert!(map.outer_k[hottest] < exit.outer_k, "{} vs {}", map.outer_k[hottest], exit.outer_k);
}

/// The model is linear: twice the disturbance, twice the response.
#[test]
fn the_response_scales_with_the_disturbance() {
    let params = MechanicalParams::paper();
    let mut config = SimConfig::new(41.39, 0.2);
    let one = simulate(&params, &config).unwrap();
    config.initial.x[0] *= 2.0;
    let two = simulate(&params, &config).unwrap();
    // Scaling every input by 2 is exact in binary floating point.
    assert!(one.x1.iter().zip(&two.x1).all(|(a, b)| 2.0 * a == *b));
    let (a, b) = (&one.last_revolution, &two.last_revolution);
    assert!(a.u_i.iter().zip(&b.u_i).all(|(x, y)| 2.0 * x == *y));
    let w = one.waveform.last().unwrap();
    assert!((w.time_s - one.plan.duration_s).abs() < one.plan.step_s * one.waveform_stride as f64);
}

#[test]
fn bad_input_is_refused_with_the_rule() {
    let params = MechanicalParams::paper();
    let run = |config: SimConfig| simulate(&params, &config).unwrap_err();
    for speed in [0.0, -41.39, f64::NAN, f64::INFINITY] {
        assert!(matches!(run(SimConfig::new(speed, 1.0)), SimError::Speed(_)), "{speed}");
    }
    for duration in [0.0, -1.0, f64::NAN] {
        assert!(matches!(run(SimConfig::new(41.39, duration)), SimError::Duration(_)), "{duration}");
    }
    let mut config = SimConfig::new(41.39, 1.0);
    config.steps_per_rev = Some(0);
    assert!(matches!(run(config), SimError::TooFewSteps { minimum: 1110, .. }));
    config.steps_per_rev = Some(1109);
    let err = run(config);
    let message = err.to_string();
    assert!(matches!(err, SimError::TooFewSteps { minimum: 1110, .. }), "{err:?}");
    assert!(message.contains("at least 1110 steps per revolution"), "{message}");
    assert!(message.contains("2295.4 Hz"), "{message}");
    config.steps_per_rev = Some(1110);
    config.duration_s = 0.01;
    assert!(simulate(&params, &config).is_ok());
    let mut config = SimConfig::new(41.39, 1.0);
    config.initial.v[2] = f64::NAN;
    assert!(matches!(run(config), SimError::InitialState { name: "v3", .. }));
    let mut config = SimConfig::new(41.39, 1.0);
    config.rates.beta = 0.0;
    assert!(matches!(run(config), SimError::Param(_)));
    let mut config = SimConfig::new(41.39, 1e6);
    config.steps_per_rev = Some(1_000_000);
    assert!(matches!(run(config), SimError::TooManySteps { .. }));
    let mut bad = params;
    bad.m1 = -1.0;
    assert!(matches!(simulate(&bad, &SimConfig::new(41.39, 1.0)), Err(SimError::Param(_))));
    assert!(matches!(
        rightmost_root(&params, 41.39, ThermalRates::UNIT, 0..=30),
        Err(SimError::HotSpotRange { first: 0, last: 30 })
    ));
}

/// A run shorter than one revolution has no hot-spot profile; the analysis
/// says what it needs instead of guessing.
#[test]
fn a_run_shorter_than_a_revolution_cannot_show_hot_spots() {
    let params = MechanicalParams::paper();
    let run = simulate(&params, &SimConfig::new(41.39, 0.02)).unwrap();
    let options = AnalysisOptions { spectrum_window_s: 0.01, ..AnalysisOptions::default() };
    let err = analyse(&run, &options).unwrap_err();
    assert!(matches!(err, SimError::TooShort { what: "hot-spot profile", .. }), "{err:?}");
}
