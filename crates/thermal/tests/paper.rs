//! The Section 2 model against the paper and docs/model.md §4: Table 1's example
//! at ω = 251 rad/s, the claims α > 1 > β of Section 2.3, convergence in Δt,
//! energy conservation, and the parallel rates of issue 4.

use std::f64::consts::PI;

use judder_model::ThermalParams;
use judder_thermal::{
    ENERGY_TOLERANCE, ThermalHistory, ThermalRun, ThicknessMeasure, rates_at, rates_for_speeds, simulate,
};

fn paper_10_s() -> ThermalHistory {
    simulate(&ThermalParams::paper(), &ThermalRun::new(251.0, 10.0)).unwrap()
}

/// Table 1 / docs/model.md §4 at ω = 251 rad/s: q_in = 1.021e7 W/m²,
/// h = 32.6 W/(m²K), cooling loss 0.395 % ± 0.005 (the paper prints 0.397 %),
/// and the default step K = 4 × M_min = 4 × 24.
#[test]
fn section_2_example_at_251_rad_s() {
    let h = paper_10_s();
    assert_eq!((h.q_in_w_m2 / 1e4).round(), 1021.0, "{}", h.q_in_w_m2);
    assert!((h.q_in_w_m2 - 0.3 * 2830.0 * 0.2 * 251.0 / 41.73e-4).abs() < 1e-6);
    assert_eq!((h.h_w_m2k * 10.0).round(), 326.0, "{}", h.h_w_m2k);
    assert!((100.0 * h.loss_ratio - 0.395).abs() <= 0.005, "{}", h.loss_ratio);
    assert_eq!((h.min_steps_per_rev, h.steps_per_rev), (24, 96));
    assert!((h.dt_s - 2.0 * PI / 251.0 / 96.0).abs() < 1e-18);
    assert!(h.dt_s <= h.dt_max_s / 4.0 * 1.0001);
    assert_eq!(h.total_steps, 38_349);
    assert!(h.energy_error.abs() < ENERGY_TOLERANCE, "{}", h.energy_error);
    // 10 s = 399.5 revolutions: 399 complete.
    assert_eq!(h.revolutions.len(), 399);
    let last = h.final_sample();
    assert_eq!(last.t_s, 38_349.0 * h.dt_s);
    // Fig. 10: the surface is above 600 K within 10 s; both faces alike.
    assert!(last.surface_inner_k > 600.0, "{last:?}");
    assert_eq!(last.surface_inner_k, last.surface_outer_k);
    // Eq. 8 from the Eq. 7 mean.
    let thickness = (last.mean_k - 293.0) * 0.028 * 11e-6 + 0.028;
    assert!((last.thickness_m - thickness).abs() < 1e-15, "{last:?}");
}

/// The mean temperature after 10 s is what the heat balance says: the heat
/// in (counted independently here from Eq. 2 and the number of pad passes)
/// less the heat lost, over ρcH, gives the trapezoidal mean; Eq. 7's mean
/// exceeds it by the faces' extra half weight.
#[test]
fn mean_temperature_after_10_s_matches_the_energy_balance() {
    let p = ThermalParams::paper();
    let h = paper_10_s();
    let m = h.steps_per_rev;
    let heating_steps = (h.total_steps / m) * (m / 6) + (h.total_steps % m).min(m / 6);
    let q_in = 0.3 * 2830.0 * 0.2 * 251.0 / 41.73e-4;
    let heat_in = 2.0 * q_in * heating_steps as f64 * h.dt_s;
    assert!((h.heat_in_j_m2 - heat_in).abs() < 1e-9 * heat_in);
    // Lost: positive, below the loss at the hottest surface seen for 5/6 of the time.
    let hottest = h.samples.iter().map(|s| s.surface_inner_k).fold(0.0, f64::max);
    let q_out_max = h.h_w_m2k * (hottest - 293.0) + 0.2 * 5.67e-8 * (hottest.powi(4) - 293f64.powi(4));
    assert!(h.heat_lost_j_m2 > 0.0 && h.heat_lost_j_m2 < 2.0 * q_out_max * 10.0 * 5.0 / 6.0);
    // Lost: exactly Δt Σ q_out(T_s) over the cooling steps, q_out of docs/model.md §4
    // at each face's temperature at the start of the step.
    let every = simulate(&p, &ThermalRun { max_samples: 100_000, ..ThermalRun::new(251.0, 10.0) }).unwrap();
    assert_eq!(every.samples.len() as u64, every.total_steps + 1);
    let q_out = |t: f64| every.h_w_m2k * (t - 293.0) + 0.2 * 5.67e-8 * (t.powi(4) - 293f64.powi(4));
    let lost: f64 = (0..every.total_steps)
        .filter(|j| j % m >= m / 6)
        .map(|j| {
            let s = &every.samples[j as usize];
            (q_out(s.surface_inner_k) + q_out(s.surface_outer_k)) * every.dt_s
        })
        .sum();
    assert!((lost / h.heat_lost_j_m2 - 1.0).abs() < 1e-9, "{lost} vs {}", h.heat_lost_j_m2);
    // About 0.6 % of the heat in is lost over 10 s (the surface is far below T_w).
    let lost_share = h.heat_lost_j_m2 / heat_in;
    assert!(lost_share > 0.002 && lost_share < 0.01, "{lost_share}");

    let rho_c_h = p.density * p.specific_heat * p.thickness;
    let rise = (heat_in - h.heat_lost_j_m2) / rho_c_h;
    let last = h.final_sample();
    let n = p.n_elements as f64;
    let faces = 0.5 * ((last.surface_inner_k - 293.0) + (last.surface_outer_k - 293.0));
    let trapezoid_mean_rise = ((n - 1.0) * (last.mean_k - 293.0) - faces) / (n - 2.0);
    assert!((trapezoid_mean_rise - rise).abs() < 1e-9 * rise, "{trapezoid_mean_rise} vs {rise}");
    // The Eq. 7 mean itself: within 1 % of the energy-balance rise.
    assert!(((last.mean_k - 293.0) / rise - 1.0).abs() < 0.01, "{} vs {rise}", last.mean_k);
    // ≈ 242.6 K rise: 2·q_in·(10 s)/6/(ρcH) = 243.7 K less the loss.
    assert!((rise - 242.6).abs() < 0.5, "{rise}");
}

/// Section 2.3: "α and β must always satisfy α > 1 and β < 1", both close
/// to 1 (docs/model.md: within about 1e-5), at every revolution of a 10 s braking,
/// for speeds across the paper's 10–100 Hz.
#[test]
fn alpha_above_and_beta_below_one_at_every_revolution() {
    let p = ThermalParams::paper();
    for speed_hz in [10.0, 23.7, 41.39, 66.6, 100.0] {
        let run = ThermalRun::at_speed_hz(speed_hz, 10.0).unwrap();
        let h = simulate(&p, &run).unwrap();
        assert_eq!(h.revolutions.len() as f64, (10.0 * speed_hz + 1e-9).floor(), "{speed_hz} Hz");
        for r in &h.revolutions {
            assert!(r.alpha > 1.0 && r.alpha - 1.0 < 1e-4, "{speed_hz} Hz: {r:?}");
            assert!(r.beta < 1.0 && 1.0 - r.beta < 1e-4, "{speed_hz} Hz: {r:?}");
            assert!(r.alpha - 1.0 > 5e-6 && 1.0 - r.beta > 1e-7, "{speed_hz} Hz: {r:?}");
        }
        assert!(h.energy_error.abs() < ENERGY_TOLERANCE, "{speed_hz} Hz: {}", h.energy_error);
    }
}

/// α and β converge as Δt shrinks (K = 1, 2, 4, 8 at ω = 251 rad/s, 10 s):
/// α − 1 and β − 1 change by under 1 % and 3 % from K = 1 to 8, and the last
/// halving changes them less than the first. The heat-content measure moves
/// far less still.
#[test]
fn rates_converge_with_refinement() {
    let p = ThermalParams::paper();
    let rates: Vec<_> = [1, 2, 4, 8].iter().map(|&k| rates_at(&p, 251.0, 10.0, k).unwrap()).collect();
    let a: Vec<f64> = rates.iter().map(|r| r.alpha - 1.0).collect();
    let b: Vec<f64> = rates.iter().map(|r| r.beta - 1.0).collect();
    assert!((a[3] / a[0] - 1.0).abs() < 0.01, "{a:?}");
    assert!((b[3] / b[0] - 1.0).abs() < 0.03, "{b:?}");
    assert!((a[3] - a[2]).abs() < (a[1] - a[0]).abs(), "{a:?}");
    assert!((b[3] - b[2]).abs() < (b[1] - b[0]).abs(), "{b:?}");
    // Reference values (K = 4): α − 1 = 9.4066e-6, β − 1 = −2.7776e-6.
    assert!((a[2] - 9.4066e-6).abs() < 1e-9 && (b[2] + 2.7776e-6).abs() < 1e-9, "{a:?} {b:?}");

    let by_heat = |k: u32| {
        let run = ThermalRun { thickness: ThicknessMeasure::HeatContent, ..ThermalRun::new(251.0, 10.0) };
        simulate(&p, &run.with_refine(k)).unwrap().last_rates().unwrap()
    };
    let (coarse, fine) = (by_heat(1), by_heat(8));
    assert!(((fine.alpha - 1.0) / (coarse.alpha - 1.0) - 1.0).abs() < 1e-4);
    assert!(((fine.beta - 1.0) / (coarse.beta - 1.0) - 1.0).abs() < 0.01);
    // α − 1 is the heat of one pad pass: a·2q_in(T/6)/(ρcH), over u_in/H.
    let pass = 11e-6 * 2.0 * 1.0213e7 * (2.0 * PI / 251.0 / 6.0) / (7180.0 * 695.0 * 0.028);
    assert!((fine.alpha - 1.0 - pass).abs() < 0.01 * pass, "{} vs {pass}", fine.alpha - 1.0);
}

/// `rates_at` is `simulate`'s last complete revolution, bit for bit.
#[test]
fn rates_at_is_the_last_revolution_of_simulate() {
    let p = ThermalParams::paper();
    for (omega, t) in [(251.0, 10.0), (2.0 * PI * 41.39, 3.3)] {
        let history = simulate(&p, &ThermalRun::new(omega, t)).unwrap();
        assert_eq!(rates_at(&p, omega, t, 4).unwrap(), history.last_rates().unwrap());
    }
}

/// Input order, duplicates computed once, and the same numbers for any
/// number of threads.
#[test]
fn rates_for_speeds_is_ordered_and_deterministic() {
    let p = ThermalParams::paper();
    let speeds = [55.5, 10.0, 41.39, 10.0, 100.0, 55.5, 23.0];
    let braking = 0.5;
    let in_pool = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| rates_for_speeds(&p, &speeds, braking, 4).unwrap())
    };
    let one = in_pool(1);
    assert_eq!(one, in_pool(2));
    assert_eq!(one, in_pool(3));
    for (rates, &f) in one.iter().zip(&speeds) {
        assert_eq!(*rates, rates_at(&p, 2.0 * PI * f, braking, 4).unwrap(), "{f} Hz");
    }
    assert_eq!(one[1], one[3]);
    assert_ne!(one[0], one[2]);
    assert!(rates_for_speeds(&p, &[], braking, 4).unwrap().is_empty());
}

#[test]
fn bad_input_gives_clear_errors() {
    let p = ThermalParams::paper();
    let message = |e: judder_thermal::ThermalError| e.to_string();
    let err = message(rates_for_speeds(&p, &[40.0, -3.0, 0.0], 10.0, 4).unwrap_err());
    assert!(err.contains("rotation speed") && err.contains("-3"), "{err}");
    assert!(message(rates_at(&p, 0.0, 10.0, 4).unwrap_err()).contains("angular speed"));
    assert!(message(rates_at(&p, -251.0, 10.0, 4).unwrap_err()).contains("angular speed"));
    assert!(message(rates_at(&p, 251.0, 0.0, 4).unwrap_err()).contains("duration"));
    assert!(message(rates_at(&p, 251.0, -10.0, 4).unwrap_err()).contains("duration"));
    assert!(message(rates_at(&p, 251.0, 10.0, 0).unwrap_err()).contains("refinement factor"));
    let err = message(rates_at(&p, 251.0, 0.02, 4).unwrap_err());
    assert!(err.contains("no complete revolution"), "{err}");
    for (params, name) in [
        (ThermalParams { conductivity: 0.0, ..p }, "lambda"),
        (ThermalParams { density: -1.0, ..p }, "rho"),
        (ThermalParams { thickness: 0.0, ..p }, "H"),
        (ThermalParams { n_elements: 3, ..p }, "n_elements"),
    ] {
        let err = message(simulate(&params, &ThermalRun::new(251.0, 1.0)).unwrap_err());
        assert!(err.contains(name), "{name}: {err}");
        let err = message(rates_for_speeds(&params, &[40.0], 1.0, 4).unwrap_err());
        assert!(err.contains(name), "{name}: {err}");
    }
    let unstable = ThermalRun { steps_per_rev: Some(12), ..ThermalRun::new(251.0, 1.0) };
    let err = message(simulate(&p, &unstable).unwrap_err());
    assert!(err.contains("Eq. 6") && err.contains("smallest valid M is 24"), "{err}");
    // A short run has temperatures but no α, β.
    let short = simulate(&p, &ThermalRun::new(251.0, 0.02)).unwrap();
    assert!(short.revolutions.is_empty());
    assert!(message(short.last_rates().unwrap_err()).contains("no complete revolution"));
}

/// The per-step series is decimated to a fixed stride within the budget and
/// always holds t = 0 and the last step.
#[test]
fn per_step_series_is_decimated_within_budget() {
    let p = ThermalParams::paper();
    for max_samples in [2, 3, 7, 1000, 20_000, 100_000] {
        let run = ThermalRun { max_samples, ..ThermalRun::new(251.0, 10.0) };
        let h = simulate(&p, &run).unwrap();
        let s = &h.samples;
        assert!(s.len() <= max_samples && s.len() >= 2, "{max_samples}: {}", s.len());
        assert_eq!(s[0].t_s, 0.0);
        assert_eq!(s[0].mean_k, 293.0);
        assert_eq!(s.last().unwrap().t_s, h.total_steps as f64 * h.dt_s);
        let stride = s[1].t_s - s[0].t_s;
        for w in s[..s.len() - 1].windows(2) {
            assert!((w[1].t_s - w[0].t_s - stride).abs() < 1e-9, "{max_samples}");
        }
        if max_samples > h.total_steps as usize {
            assert_eq!(s.len() as u64, h.total_steps + 1);
        }
    }
}

/// Pads need not be symmetric: a weaker outer pad leaves the outer face
/// cooler, and the heat balance still closes.
#[test]
fn asymmetric_heating() {
    let p = ThermalParams::paper();
    let run = ThermalRun { heating_inner: 1.0, heating_outer: 0.5, ..ThermalRun::new(251.0, 2.0) };
    let h = simulate(&p, &run).unwrap();
    let symmetric = simulate(&p, &ThermalRun::new(251.0, 2.0)).unwrap();
    assert!((h.heat_in_j_m2 / symmetric.heat_in_j_m2 - 0.75).abs() < 1e-12);
    assert!(h.energy_error.abs() < ENERGY_TOLERANCE, "{}", h.energy_error);
    let last = h.final_sample();
    assert!(last.surface_inner_k > last.surface_outer_k + 20.0, "{last:?}");
    for r in &h.revolutions {
        assert!(r.alpha > 1.0 && r.beta < 1.0, "{r:?}");
    }
}
