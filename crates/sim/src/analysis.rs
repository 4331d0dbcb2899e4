//! What a run shows: growth rate, spectrum, hot spots and the phase between
//! the faces (the paper's Figs. 7–9).

use std::f64::consts::TAU;

use rustfft::FftPlanner;
use rustfft::num_complex::Complex64;

use crate::{Revolution, Run, SimError};

/// Settings of [`analyse`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnalysisOptions {
    /// Length of the growth fit window at the end of the run, s; `None` for
    /// the second half of the run (5–10 s of a 10 s run), late enough for the
    /// damped mechanical modes (−80 1/s) and the slower unstable roots
    /// (≥ 0.8 1/s slower at 41.39 Hz) to have died out relative to the
    /// rightmost root.
    pub growth_window_s: Option<f64>,
    /// Length of the spectrum window at the end of the run, s, > 0.
    /// Default 1 (the paper's Fig. 8 analyses 9–10 s).
    pub spectrum_window_s: f64,
    /// Zero padding: the FFT length is the smallest power of two at least
    /// `zero_padding` times the window's sample count. Default 8, which
    /// makes the bins 1/8 of the window's resolution or finer
    /// (≤ 0.125 Hz for 1 s).
    pub zero_padding: usize,
    /// Highest frequency kept in [`Spectrum::amplitude`] (and searched for
    /// the peak), Hz; `None` for twice the highest undamped natural
    /// frequency, capped at the Nyquist frequency.
    pub spectrum_max_hz: Option<f64>,
}

impl Default for AnalysisOptions {
    fn default() -> Self {
        Self { growth_window_s: None, spectrum_window_s: 1.0, zero_padding: 8, spectrum_max_hz: None }
    }
}

/// Growth rate of the x1 envelope: a least-squares line through
/// ln|x1| at every extremum (maxima and minima, each refined by the parabola
/// through its three samples) in the window.
///
/// Using both signs makes the fit insensitive to a slow drift of the mean:
/// ln(A + d) + ln(A − d) = 2 ln A + O(d²/A²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GrowthFit {
    /// Slope of ln|x1| over time: the growth rate, 1/s.
    pub growth_per_s: f64,
    /// Start of the fit window, s.
    pub start_s: f64,
    /// End of the fit window (the end of the run), s.
    pub end_s: f64,
    /// Extrema in the fit.
    pub extrema: usize,
    /// Root-mean-square residual of ln|x1| about the line, dimensionless:
    /// small (≪ 0.01) when one root dominates.
    pub rms_residual: f64,
    /// ln|x1| of the fitted line at t = 0, ln(m): the line is
    /// ln|x1| = intercept_ln_m + growth_per_s · t.
    pub intercept_ln_m: f64,
}

/// Amplitude spectrum of x1 over the last part of the run: Hann window,
/// zero padding, amplitudes normalised so that a steady sinusoid of
/// amplitude A shows a peak of A (2|X_k|/Σw_j).
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// Start of the window, s.
    pub start_s: f64,
    /// End of the window (the end of the run), s.
    pub end_s: f64,
    /// Bin spacing, Hz: 1/(FFT length · h).
    pub frequency_step_hz: f64,
    /// Amplitude of bins 0, 1, … up to the cut-off, m.
    pub amplitude: Vec<f64>,
    /// Frequency of the highest peak (bins ≥ 1), refined by the parabola
    /// through the logarithms of its three bins (exact for a Gaussian
    /// peak; the Hann main lobe spans ±16 padded bins or more, so the error
    /// is far below 0.01 of a bin: < 0.002 Hz for 1 s, see the tests), Hz.
    pub peak_frequency_hz: f64,
    /// Amplitude at the highest bin, m.
    pub peak_amplitude: f64,
}

impl Spectrum {
    /// Frequency of bin k, Hz.
    pub fn frequency_hz(&self, k: usize) -> f64 {
        k as f64 * self.frequency_step_hz
    }
}

/// The expansion pattern of the last revolution and what it shows.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// Number of hot spots: local maxima of u_i around the disc over the
    /// last revolution (cyclic, prominence at least [`MIN_PROMINENCE`] of the
    /// peak-to-peak), after removing the growth within the revolution with
    /// the fitted growth rate (e^{−g(t − t_end)}), so that the newest and the
    /// oldest sample, neighbours on the disc, are compared at one amplitude.
    pub hot_spots: usize,
    /// Local maxima of u_o, counted the same way (equal to `hot_spots` for
    /// a clean pattern: both faces carry the hot spots).
    pub hot_spots_outer: usize,
    /// Phase of u_o relative to u_i, degrees in (−180, 180]: the argument of
    /// the ratio of their Fourier coefficients of order `hot_spots` over the
    /// last revolution (growth removed as above). `None` without hot spots.
    pub u_phase_deg: Option<f64>,
    /// |U_o|/|U_i| of those Fourier coefficients, dimensionless (`None`
    /// without hot spots).
    pub u_amplitude_ratio: Option<f64>,
}

/// Everything [`analyse`] reads off a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    /// Growth rate of x1.
    pub growth: GrowthFit,
    /// Spectrum of x1.
    pub spectrum: Spectrum,
    /// Hot spots and the phase between the faces.
    pub profile: Profile,
}

/// Growth rate, spectrum, hot spots and face phase of a run.
pub fn analyse(run: &Run, options: &AnalysisOptions) -> Result<Analysis, SimError> {
    let growth = growth_fit(run, options.growth_window_s)?;
    let spectrum = spectrum(run, options)?;
    let profile = profile(run, growth.growth_per_s)?;
    Ok(Analysis { growth, spectrum, profile })
}

/// The growth fit of [`GrowthFit`] over the last `window_s` seconds (`None`:
/// the second half of the run).
pub fn growth_fit(run: &Run, window_s: Option<f64>) -> Result<GrowthFit, SimError> {
    let end_s = run.plan.duration_s;
    let window = match window_s {
        Some(w) if !(w.is_finite() && w > 0.0) => {
            return Err(SimError::Analysis {
                name: "growth_window_s",
                rule: "a positive number of seconds",
                value: w,
            });
        }
        Some(w) => w.min(end_s),
        None => 0.5 * end_s,
    };
    let h = run.plan.step_s;
    let first = ((end_s - window) / h).ceil().max(1.0) as usize;
    let x = &run.x1;
    let mut points: Vec<(f64, f64)> = Vec::new();
    for k in first.max(1)..x.len() - 1 {
        let (a, b, c) = (x[k - 1], x[k], x[k + 1]);
        let maximum = b > a && b >= c;
        let minimum = b < a && b <= c;
        if !(maximum || minimum) {
            continue;
        }
        let curvature = a - 2.0 * b + c;
        let offset = if curvature != 0.0 { 0.5 * (a - c) / curvature } else { 0.0 };
        let value = b - 0.25 * (a - c) * offset;
        if value != 0.0 {
            points.push(((k as f64 + offset) * h, value.abs().ln()));
        }
    }
    if points.len() < 4 {
        if x.iter().all(|&v| v == 0.0) {
            return Err(SimError::ZeroResponse);
        }
        return Err(SimError::TooShort {
            what: "growth fit",
            needed: "at least 4 extrema of x1 in the fit window".into(),
            available: format!("{} in the last {window} s", points.len()),
        });
    }
    let n = points.len() as f64;
    let mean_t = points.iter().map(|p| p.0).sum::<f64>() / n;
    let mean_y = points.iter().map(|p| p.1).sum::<f64>() / n;
    let stt: f64 = points.iter().map(|p| (p.0 - mean_t).powi(2)).sum();
    let sty: f64 = points.iter().map(|p| (p.0 - mean_t) * (p.1 - mean_y)).sum();
    let slope = sty / stt;
    let residual: f64 = points.iter().map(|p| (p.1 - mean_y - slope * (p.0 - mean_t)).powi(2)).sum();
    Ok(GrowthFit {
        growth_per_s: slope,
        start_s: end_s - window,
        end_s,
        extrema: points.len(),
        rms_residual: (residual / n).sqrt(),
        intercept_ln_m: mean_y - slope * mean_t,
    })
}

/// The spectrum of [`Spectrum`] with the window, padding and cut-off of
/// `options`.
pub fn spectrum(run: &Run, options: &AnalysisOptions) -> Result<Spectrum, SimError> {
    let window_s = options.spectrum_window_s;
    if !(window_s.is_finite() && window_s > 0.0) {
        return Err(SimError::Analysis {
            name: "spectrum_window_s",
            rule: "a positive number of seconds",
            value: window_s,
        });
    }
    if options.zero_padding == 0 {
        return Err(SimError::Analysis { name: "zero_padding", rule: "at least 1", value: 0.0 });
    }
    let h = run.plan.step_s;
    let samples = (window_s / h).round() as usize;
    if samples < 16 || samples > run.x1.len() {
        return Err(SimError::TooShort {
            what: "spectrum",
            needed: format!("a window of {window_s} s ({samples} samples, at least 16)"),
            available: format!("{} s", run.plan.duration_s),
        });
    }
    let x = &run.x1[run.x1.len() - samples..];
    let mean = x.iter().sum::<f64>() / samples as f64;
    let hann = |j: usize| 0.5 - 0.5 * (TAU * j as f64 / (samples - 1) as f64).cos();
    let weight: f64 = (0..samples).map(hann).sum();
    let length = (samples * options.zero_padding).next_power_of_two();
    let mut buffer: Vec<Complex64> =
        x.iter().enumerate().map(|(j, &v)| Complex64::new((v - mean) * hann(j), 0.0)).collect();
    buffer.resize(length, Complex64::default());
    FftPlanner::<f64>::new().plan_fft_forward(length).process(&mut buffer);
    let step_hz = 1.0 / (length as f64 * h);
    let nyquist = 0.5 / h;
    let max_hz = match options.spectrum_max_hz {
        Some(f) if !(f.is_finite() && f > 0.0) => {
            return Err(SimError::Analysis {
                name: "spectrum_max_hz",
                rule: "a positive number of Hz",
                value: f,
            });
        }
        Some(f) => f.min(nyquist),
        None => (2.0 * run.plan.highest_mode_hz).min(nyquist),
    };
    let bins = ((max_hz / step_hz).floor() as usize + 1).min(length / 2 + 1);
    let amplitude: Vec<f64> = buffer[..bins].iter().map(|z| 2.0 * z.norm() / weight).collect();
    let peak = (1..bins).max_by(|&a, &b| amplitude[a].total_cmp(&amplitude[b])).unwrap_or(0);
    let refined = if peak >= 1 && peak + 1 < bins {
        let (a, b, c) = (amplitude[peak - 1].ln(), amplitude[peak].ln(), amplitude[peak + 1].ln());
        let curvature = a - 2.0 * b + c;
        if curvature < 0.0 { peak as f64 + 0.5 * (a - c) / curvature } else { peak as f64 }
    } else {
        peak as f64
    };
    Ok(Spectrum {
        start_s: run.plan.duration_s - (samples - 1) as f64 * h,
        end_s: run.plan.duration_s,
        frequency_step_hz: step_hz,
        peak_frequency_hz: refined * step_hz,
        peak_amplitude: amplitude[peak],
        amplitude,
    })
}

/// Hot spots and face phase of the last revolution, with the growth
/// `growth_per_s` (1/s) removed (see [`Profile`]).
pub fn profile(run: &Run, growth_per_s: f64) -> Result<Profile, SimError> {
    let revolution = &run.last_revolution;
    if revolution.start_s < -0.5 * revolution.step_s {
        return Err(SimError::TooShort {
            what: "hot-spot profile",
            needed: format!("one revolution ({} s)", 1.0 / run.plan.speed_hz),
            available: format!("{} s", run.plan.duration_s),
        });
    }
    let (u_i, u_o) = detrended(revolution, growth_per_s);
    let hot_spots = count_maxima(&u_i);
    let hot_spots_outer = count_maxima(&u_o);
    let (u_phase_deg, u_amplitude_ratio) = if hot_spots == 0 {
        (None, None)
    } else {
        let ci = fourier_coefficient(&u_i, hot_spots);
        let co = fourier_coefficient(&u_o, hot_spots);
        let ratio = co / ci;
        (Some(ratio.arg().to_degrees()), Some(ratio.norm()))
    };
    Ok(Profile { hot_spots, hot_spots_outer, u_phase_deg, u_amplitude_ratio })
}

/// u_i and u_o of the revolution times e^{−g(t − t_end)}.
fn detrended(revolution: &Revolution, growth_per_s: f64) -> (Vec<f64>, Vec<f64>) {
    let m = revolution.u_i.len();
    let factor = |j: usize| (-growth_per_s * (j as f64 - (m - 1) as f64) * revolution.step_s).exp();
    let scale = |u: &[f64]| u.iter().enumerate().map(|(j, &v)| v * factor(j)).collect();
    (scale(&revolution.u_i), scale(&revolution.u_o))
}

/// Smallest prominence of a counted maximum, as a fraction of the
/// peak-to-peak of the profile.
///
/// The pattern of the rightmost root has Im s slightly off the integer N
/// (10.0058 at 41.39 Hz), so one revolution holds a little more than N waves
/// and the join of its last and first samples is a small step, up to
/// 2π(Im s − N) of the amplitude (1.8 % of the peak-to-peak at 41.39 Hz);
/// where it falls on a rising flank it makes a local maximum of that
/// prominence. Every hot spot of a real pattern stands out by a large part
/// of the peak-to-peak; 10 % keeps the two apart.
pub const MIN_PROMINENCE: f64 = 0.1;

/// Local maxima of a periodic sequence (a plateau counts once) whose
/// topographic prominence (height above the higher of the lowest points
/// on the way to a higher sample on either side) is at least
/// [`MIN_PROMINENCE`] of the peak-to-peak.
fn count_maxima(u: &[f64]) -> usize {
    let m = u.len();
    let max = u.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let min = u.iter().copied().fold(f64::INFINITY, f64::min);
    let threshold = MIN_PROMINENCE * (max - min);
    let lowest_on_the_way = |j: usize, step: usize| {
        let mut lowest = u[j];
        let mut k = j;
        for _ in 1..m {
            k = (k + step) % m;
            if u[k] > u[j] {
                break;
            }
            lowest = lowest.min(u[k]);
        }
        lowest
    };
    (0..m)
        .filter(|&j| u[j] > u[(j + m - 1) % m] && u[j] >= u[(j + 1) % m])
        .filter(|&j| {
            let col = lowest_on_the_way(j, m - 1).max(lowest_on_the_way(j, 1));
            threshold > 0.0 && u[j] - col >= threshold
        })
        .count()
}

/// Σ_j u_j e^{−2πi·order·j/M}.
fn fourier_coefficient(u: &[f64], order: usize) -> Complex64 {
    let m = u.len() as f64;
    u.iter().enumerate().map(|(j, &v)| Complex64::from_polar(v, -TAU * (order * j) as f64 / m)).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Plan;
    use crate::simulate::{State, WaveformSample};

    /// A synthetic run: x1 = e^{g t} sin(2π f t) + small drift, sampled
    /// like the paper's operating point; u_i, u_o a 10.0058-wave pattern
    /// (Im s of the rightmost root at 41.39 Hz), so that the join of the
    /// revolution is a small step.
    fn synthetic(growth: f64, frequency_hz: f64, duration_s: f64) -> Run {
        let speed_hz = 41.39;
        let m = 2221;
        let step_s = 1.0 / (speed_hz * m as f64);
        let steps = (duration_s / step_s).round() as usize;
        let plan = Plan {
            speed_hz,
            steps_per_rev: m,
            step_s,
            steps,
            duration_s: steps as f64 * step_s,
            highest_mode_hz: 2297.0,
            steps_per_mode_period: 40.0,
        };
        let signal = |t: f64| (growth * t).exp() * ((TAU * frequency_hz * t).sin() + 1e-3);
        let x1: Vec<f64> = (0..=steps).map(|k| signal(k as f64 * step_s)).collect();
        let end = plan.duration_s;
        let start_s = end - (m - 1) as f64 * step_s;
        let pattern = |j: usize, phase: f64| {
            let t = start_s + j as f64 * step_s;
            (growth * t).exp() * (TAU * 10.0058 * j as f64 / m as f64 + phase).cos()
        };
        let last_revolution = Revolution {
            start_s,
            step_s,
            u_i: (0..m).map(|j| pattern(j, 0.0)).collect(),
            u_o: (0..m).map(|j| -0.9 * pattern(j, 0.3)).collect(),
        };
        let zero = State { time_s: end, x: [0.0; 3], v: [0.0; 3], u_i: 0.0, u_o: 0.0 };
        let waveform = vec![WaveformSample { time_s: 0.0, x: [0.0; 3], u_i: 0.0, u_o: 0.0 }];
        Run { plan, x1, waveform, waveform_stride: steps, last_revolution, final_state: zero }
    }

    #[test]
    fn growth_of_a_synthetic_exponential() {
        let run = synthetic(1.694, 414.1395, 4.0);
        let fit = growth_fit(&run, None).unwrap();
        assert!((fit.growth_per_s - 1.694).abs() < 1e-5, "{fit:?}");
        // The run is 4 s rounded to whole steps (h = 1.1e-5 s).
        assert!((fit.start_s - 2.0).abs() < 1e-5, "{fit:?}");
        assert!(fit.extrema > 1600, "{fit:?}");
        let decaying = synthetic(-2.5, 273.0, 2.0);
        let fit = growth_fit(&decaying, Some(1.0)).unwrap();
        // The drift of 1e-3 shifts maxima and minima by ±1e-3 in ln|x1|
        // (the residual); its imbalance at the window's ends leaves ~1e-5.
        assert!((fit.growth_per_s + 2.5).abs() < 5e-5, "{fit:?}");
        assert!((fit.rms_residual - 1e-3).abs() < 1e-5, "{fit:?}");
    }

    /// The interpolated peak of a growing sinusoid over 1 s is within
    /// 0.002 Hz of its frequency, for frequencies on and between bins.
    #[test]
    fn spectral_peak_is_known_to_a_thousandth_of_a_hertz() {
        for f in [414.1395, 400.0, 331.0625, 538.03] {
            let run = synthetic(1.7, f, 2.0);
            let s = spectrum(&run, &AnalysisOptions::default()).unwrap();
            assert!((s.peak_frequency_hz - f).abs() < 2e-3, "{f}: {}", s.peak_frequency_hz);
            assert!(s.frequency_step_hz < 0.125);
            // The window's mean amplitude of e^{1.7 t} over 1–2 s is ~(e^{3.4}−e^{1.7})/1.7.
            assert!(s.peak_amplitude > 10.0 && s.peak_amplitude < 30.0, "{}", s.peak_amplitude);
            assert!(s.frequency_hz(s.amplitude.len() - 1) <= 2.0 * 2297.0);
        }
    }

    #[test]
    fn hot_spots_and_phase_of_a_synthetic_pattern() {
        let run = synthetic(1.694, 414.0, 1.0);
        let p = profile(&run, 1.694).unwrap();
        assert_eq!(p.hot_spots, 10);
        assert_eq!(p.hot_spots_outer, 10);
        // u_o = −0.9·cos(θ + 0.3): phase 180° + 17.19°, wrapped; the
        // 0.0058 extra wave leaks ~3e-4 of the opposite frequency into the
        // coefficients.
        let want = 0.3_f64.to_degrees() - 180.0;
        assert!((p.u_phase_deg.unwrap() - want).abs() < 0.05, "{p:?}");
        assert!((p.u_amplitude_ratio.unwrap() - 0.9).abs() < 1e-3);
    }

    #[test]
    fn maxima_are_counted_cyclically() {
        assert_eq!(count_maxima(&[0.0, 1.0, 0.0, 1.0]), 2);
        assert_eq!(count_maxima(&[1.0, 0.0, 0.5, 0.0]), 2);
        assert_eq!(count_maxima(&[1.0, 0.0, 0.0, 0.5]), 1);
        assert_eq!(count_maxima(&[2.0, 2.0, 2.0]), 0);
        assert_eq!(count_maxima(&[0.0, 1.0, 1.0, 0.0]), 1);
        // A step at the join on a rising flank (the last sample 0.95, the
        // first 0.94) is not a hot spot; a real second peak is.
        assert_eq!(count_maxima(&[0.94, 1.0, 0.0, 0.5, 0.95]), 1);
        assert_eq!(count_maxima(&[0.3, 1.0, 0.0, 0.5, 0.95]), 2);
    }

    #[test]
    fn bad_settings_and_short_runs_are_errors() {
        let run = synthetic(1.0, 414.0, 0.5);
        let mut options = AnalysisOptions { spectrum_window_s: 2.0, ..AnalysisOptions::default() };
        assert!(matches!(spectrum(&run, &options), Err(SimError::TooShort { what: "spectrum", .. })));
        options.spectrum_window_s = -1.0;
        assert!(matches!(
            spectrum(&run, &options),
            Err(SimError::Analysis { name: "spectrum_window_s", .. })
        ));
        assert!(matches!(growth_fit(&run, Some(0.0)), Err(SimError::Analysis { .. })));
        assert!(matches!(growth_fit(&run, Some(1e-4)), Err(SimError::TooShort { .. })));
        let mut silent = run.clone();
        silent.x1.iter_mut().for_each(|x| *x = 0.0);
        assert!(matches!(growth_fit(&silent, None), Err(SimError::ZeroResponse)));
    }
}
