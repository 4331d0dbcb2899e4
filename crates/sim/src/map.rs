//! Face temperatures around the disc at the end of a run (the paper's Fig. 10).

use judder_model::ThermalParams;
use judder_thermal::ThermalRun;

use crate::{Revolution, SimError};

/// Default peak-to-peak disc thickness variation the expansion pattern is
/// scaled to, m (10 µm, a typical judder-relevant DTV).
pub const DEFAULT_DTV_M: f64 = 10e-6;

/// Face temperatures of the Section 2 thermal model as the faces leave the
/// pads.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PadExit {
    /// Time of the pad exit, s: the last one at or before the end of the run.
    pub time_s: f64,
    /// Inner face temperature T_1, K.
    pub inner_k: f64,
    /// Outer face temperature T_{n−1}, K.
    pub outer_k: f64,
}

/// The face temperatures of the Section 2 model (judder-thermal, default
/// step) at rotation speed `speed_hz` (Hz) right after the last heating step
/// at or before `end_s` (s), i.e. at t = kT + T/6 with k = ⌊(end − T/6)/T⌋.
///
/// That is the instant the expansions u_i, u_o of Eqs. (13), (14) are defined
/// for ("just after the pad exit"), so the temperature rise implied by u adds
/// to it. Every point of the disc has the same thermal history in the Section
/// 2 model, so this one value per face is the base of the whole circumference.
pub fn pad_exit_temperatures(
    thermal: &ThermalParams,
    speed_hz: f64,
    end_s: f64,
) -> Result<PadExit, SimError> {
    if !(speed_hz.is_finite() && speed_hz > 0.0) {
        return Err(SimError::Speed(speed_hz));
    }
    if !(end_s.is_finite() && end_s > 0.0) {
        return Err(SimError::Duration(end_s));
    }
    let period_s = 1.0 / speed_hz;
    let contact_s = period_s / 6.0;
    if end_s < contact_s {
        return Err(SimError::TooShort {
            what: "hot-spot map",
            needed: format!("one pad contact ({contact_s} s)"),
            available: format!("{end_s} s"),
        });
    }
    let revolution = ((end_s - contact_s) / period_s * (1.0 + 1e-12)).floor();
    let exit_s = revolution * period_s + contact_s;
    let run = ThermalRun::at_speed_hz(speed_hz, exit_s)?;
    let history = judder_thermal::simulate(thermal, &run)?;
    let last = history.final_sample();
    Ok(PadExit { time_s: last.t_s, inner_k: last.surface_inner_k, outer_k: last.surface_outer_k })
}

/// Temperatures of both faces around the disc.
///
/// The linear model fixes the *shape* of the expansion pattern, not its size
/// (the response scales with the initial disturbance). The pattern of the
/// last revolution is therefore scaled by one factor so that the disc
/// thickness variation, the peak-to-peak of u_i + u_o around the disc (both
/// expansions count outwards from their face, Eqs. 10–14), equals a given
/// DTV. Each face's local temperature rise is the one whose expansion of half
/// the thickness gives that face's scaled expansion, δT = u/(a·H/2), added to
/// the face temperature of the Section 2 model at pad exit
/// ([`pad_exit_temperatures`]).
#[derive(Debug, Clone, PartialEq)]
pub struct HotSpotMap {
    /// Disc angle of each sample, degrees, 360·j/M (as [`Revolution::angle_deg`]).
    pub angle_deg: Vec<f64>,
    /// Inner face temperature, K.
    pub inner_k: Vec<f64>,
    /// Outer face temperature, K.
    pub outer_k: Vec<f64>,
    /// Face temperatures of the thermal model the rises are added to
    /// (inner, outer), K.
    pub base_k: [f64; 2],
    /// The thickness variation the pattern was scaled to, m.
    pub dtv_m: f64,
    /// Factor applied to the simulated u_i, u_o, dimensionless.
    pub scale: f64,
    /// Peak-to-peak of the scaled u_i and u_o, m.
    pub face_expansion_pp_m: [f64; 2],
    /// Largest temperature on either face, K.
    pub max_k: f64,
}

/// The map of [`HotSpotMap`] for the pattern `revolution`, scaled to the
/// thickness variation `dtv_m` (m, > 0), on the face temperatures `base_k`
/// (inner, outer; K) with the thickness H and expansion coefficient a of
/// `thermal`.
pub fn hot_spot_map(
    revolution: &Revolution,
    thermal: &ThermalParams,
    dtv_m: f64,
    base_k: [f64; 2],
) -> Result<HotSpotMap, SimError> {
    if !(dtv_m.is_finite() && dtv_m > 0.0) {
        return Err(SimError::Analysis { name: "dtv_m", rule: "a positive number of metres", value: dtv_m });
    }
    thermal.validate()?;
    let a = thermal.expansion_coefficient;
    if a <= 0.0 {
        return Err(SimError::Map(
            "the thermal expansion coefficient a is 0, so no expansion implies a temperature".into(),
        ));
    }
    let m = revolution.u_i.len();
    let thickness: Vec<f64> = (0..m).map(|j| revolution.u_i[j] + revolution.u_o[j]).collect();
    let spread = peak_to_peak(&thickness);
    let face_spread = peak_to_peak(&revolution.u_i).max(peak_to_peak(&revolution.u_o));
    // Below 1e-9 of the face variation, u_i + u_o is round-off of a purely
    // anti-phase pattern, and no thickness variation can be scaled from it.
    if !(spread.is_finite() && spread > 1e-9 * face_spread) {
        return Err(SimError::Map(format!(
            "the thickness variation of the last revolution ({spread:e} m against a face variation of \
             {face_spread:e} m) is too small to scale"
        )));
    }
    let scale = dtv_m / spread;
    let kelvin_per_metre = 1.0 / (a * 0.5 * thermal.thickness);
    let rise = |u: &[f64], base: f64| -> Vec<f64> {
        u.iter().map(|&v| base + scale * v * kelvin_per_metre).collect()
    };
    let inner_k = rise(&revolution.u_i, base_k[0]);
    let outer_k = rise(&revolution.u_o, base_k[1]);
    let max_k = inner_k.iter().chain(&outer_k).copied().fold(f64::NEG_INFINITY, f64::max);
    Ok(HotSpotMap {
        angle_deg: (0..m).map(|j| revolution.angle_deg(j)).collect(),
        inner_k,
        outer_k,
        base_k,
        dtv_m,
        scale,
        face_expansion_pp_m: [scale * peak_to_peak(&revolution.u_i), scale * peak_to_peak(&revolution.u_o)],
        max_k,
    })
}

fn peak_to_peak(u: &[f64]) -> f64 {
    let max = u.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let min = u.iter().copied().fold(f64::INFINITY, f64::min);
    max - min
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pattern(amplitude_i: f64, amplitude_o: f64) -> Revolution {
        let m = 400;
        let wave = |j: usize| (std::f64::consts::TAU * 10.0 * j as f64 / m as f64).cos();
        Revolution {
            start_s: 0.0,
            step_s: 1e-5,
            u_i: (0..m).map(|j| amplitude_i * wave(j)).collect(),
            u_o: (0..m).map(|j| -amplitude_o * wave(j)).collect(),
        }
    }

    /// u_i = 0.1336 cos 10θ, u_o = −0.1151 cos 10θ (Table 4 amplitudes):
    /// thickness variation 2·0.0185 scaled to 10 µm; δT = u/(a·H/2) with
    /// a = 11e-6 1/K, H = 0.028 m (Table 1).
    #[test]
    fn scales_the_thickness_variation_and_converts_to_kelvin() {
        let thermal = ThermalParams::paper();
        let map = hot_spot_map(&pattern(0.1336, 0.1151), &thermal, 10e-6, [600.0, 610.0]).unwrap();
        let scale = 10e-6 / (2.0 * (0.1336 - 0.1151));
        assert!((map.scale - scale).abs() < 1e-9 * scale);
        let rise = scale * 0.1336 / (11e-6 * 0.014);
        assert!((map.max_k - (600.0 + rise)).abs() < 1e-6, "{} vs {}", map.max_k, 600.0 + rise);
        assert!((map.inner_k[0] - (600.0 + rise)).abs() < 1e-6);
        assert!((map.outer_k[0] - (610.0 - scale * 0.1151 / (11e-6 * 0.014))).abs() < 1e-6);
        assert!((map.face_expansion_pp_m[0] - 2.0 * 0.1336 * scale).abs() < 1e-15);
        assert_eq!(map.angle_deg[200], 180.0);
        assert_eq!(map.base_k, [600.0, 610.0]);
    }

    #[test]
    fn a_purely_anti_phase_pattern_cannot_be_scaled() {
        let err = hot_spot_map(&pattern(1.0, 1.0), &ThermalParams::paper(), 10e-6, [0.0; 2]);
        assert!(matches!(err, Err(SimError::Map(_))), "{err:?}");
        let err = hot_spot_map(&pattern(1.0, 0.5), &ThermalParams::paper(), -1.0, [0.0; 2]);
        assert!(matches!(err, Err(SimError::Analysis { name: "dtv_m", .. })));
    }

    /// The pad exit is right after a heating step: the face is then at its
    /// hottest of the revolution, and both faces agree for symmetric pads.
    #[test]
    fn pad_exit_of_the_last_revolution() {
        let thermal = ThermalParams::paper();
        let exit = pad_exit_temperatures(&thermal, 41.39, 2.0).unwrap();
        let period: f64 = 1.0 / 41.39;
        let k = ((2.0 - period / 6.0) / period).floor();
        assert!((exit.time_s - (k * period + period / 6.0)).abs() < 1e-9, "{exit:?}");
        assert!(exit.inner_k > 400.0 && exit.inner_k < 900.0, "{exit:?}");
        assert!((exit.inner_k - exit.outer_k).abs() < 1e-9);
        let earlier = pad_exit_temperatures(&thermal, 41.39, exit.time_s - 0.3 * period).unwrap();
        assert!(earlier.inner_k < exit.inner_k);
        assert!(matches!(pad_exit_temperatures(&thermal, 41.39, 1e-3), Err(SimError::TooShort { .. })));
        assert!(matches!(pad_exit_temperatures(&thermal, 0.0, 1.0), Err(SimError::Speed(_))));
    }
}
