//! Fixtures, written through judder-results' types and writers exactly as
//! `judder sweep`, `judder thermal --out` and `judder simulate --out` write
//! them: a synthetic sweep shaped like the paper's Fig. 6 around the n = 10
//! resonance, a thermal run and a simulation at 41.39 Hz.

#![allow(dead_code)]

use std::f64::consts::TAU;
use std::ops::RangeInclusive;
use std::path::Path;

use judder_io::ParamsDocument;
use judder_model::{Branch, Params, natural_modes};
use judder_results::{
    AgreementDoc, BANDS_JSON, Band, BandStats, BandsFile, Counts, GrowthFitDoc, HOTSPOTS_CSV, HotSpotMapDoc,
    HotSpotRow, Interval, LinearDoc, NaturalModeDoc, PROFILE_CSV, Peak, ProfileRow, RATES_CSV,
    REVOLUTIONS_CSV, ROOTS_CSV, RateRow, RevolutionRow, RootRow, RunInfo, RunWriter, SCHEMA_VERSION,
    SIMULATION_JSON, SIMULATION_RUN, SIMULATION_SCHEMA_VERSION, SPECTRUM_CSV, SUMMARY_JSON, SWEEP_RUN,
    SimulationDoc, SpectrumDoc, SpectrumRow, Summary, SweepInfo, THERMAL_CSV, THERMAL_RUN, ThermalRow,
    WAVEFORM_CSV, WaveformRow, WorkStats,
};
use serde_json::json;

/// Judder frequency of the resonance the anti-phase roots grow at, Hz (the
/// 414 Hz disc mode of the paper: n = 10 peaks at 41.39 Hz).
const RESONANCE_HZ: f64 = 414.14;

/// A sweep's result files, synthetic but shaped like the paper's: the
/// anti-phase growth a resonance curve in the judder frequency n·f (narrow
/// below 414 Hz, wide above), the in-phase growth small and positive.
#[derive(Debug, Clone)]
pub struct SweepFixture {
    /// Sweep name.
    pub name: String,
    /// First speed, Hz.
    pub from_hz: f64,
    /// Last speed, Hz.
    pub to_hz: f64,
    /// Speed step, Hz.
    pub step_hz: f64,
    /// Hot-spot numbers.
    pub hot_spots: RangeInclusive<u32>,
    /// The parameters summary.json records (they do not change the growth).
    pub params: Params,
    /// Thermal-rates mode: rates.csv is written.
    pub thermal_rates: bool,
    /// Cells (speed index, n) written with `certified = false`.
    pub uncertified: Vec<(usize, u32)>,
}

impl SweepFixture {
    /// 101 speeds 39–44 Hz × n = 9..11 (303 cells) around the n = 10 peak
    /// at 41.39 Hz: over this grid the anti-phase n = 9 root is stable,
    /// n = 10 becomes unstable at 39.9 Hz and n = 11 is unstable throughout;
    /// every in-phase root is (slightly) unstable.
    pub fn small() -> Self {
        Self {
            name: "small".into(),
            from_hz: 39.0,
            to_hz: 44.0,
            step_hz: 0.05,
            hot_spots: 9..=11,
            params: Params::paper(),
            thermal_rates: false,
            uncertified: Vec::new(),
        }
    }

    /// The speeds of the grid, Hz.
    pub fn speeds(&self) -> Vec<f64> {
        let count = ((self.to_hz - self.from_hz) / self.step_hz).round() as usize;
        (0..=count).map(|k| self.from_hz + self.step_hz * k as f64).collect()
    }

    /// Im s of the root of `branch` in strip n, dimensionless.
    fn im(branch: Branch, n: u32) -> f64 {
        f64::from(n) + if branch == Branch::AntiPhase { 0.0058 } else { 0.0002 }
    }

    /// Growth rate σω of the root of `branch` in strip n at `speed_hz`, 1/s.
    pub fn growth(branch: Branch, n: u32, speed_hz: f64) -> f64 {
        let n_f = f64::from(n);
        if branch == Branch::AntiPhase {
            let detuning = Self::im(branch, n) * speed_hz - RESONANCE_HZ;
            let width = if detuning < 0.0 { 7.2 } else { 40.0 };
            2.1 / (1.0 + (detuning / width).powi(2)) - 0.4
        } else {
            0.1 + 0.03 * (speed_hz - 39.0) - 0.01 * (n_f - 10.0)
        }
    }

    /// The rows of roots.csv, by speed, n, then branch (anti-phase first).
    pub fn rows(&self) -> Vec<RootRow> {
        let mut rows = Vec::new();
        for (k, speed_hz) in self.speeds().into_iter().enumerate() {
            for n in self.hot_spots.clone() {
                for branch in [Branch::AntiPhase, Branch::InPhase] {
                    let growth_per_s = Self::growth(branch, n, speed_hz);
                    let im = Self::im(branch, n);
                    rows.push(RootRow {
                        speed_hz,
                        hot_spots: n,
                        branch,
                        sigma: growth_per_s / (TAU * speed_hz),
                        im,
                        growth_per_s,
                        frequency_hz: im * speed_hz,
                        certified: !self.uncertified.contains(&(k, n)),
                    });
                }
            }
        }
        rows
    }

    /// The bands of every (n, branch): unstable intervals with their edges
    /// refined by bisection, the global maximum over the grid and every
    /// interior maximum refined by golden section, as the sweep's analysis
    /// gives them.
    pub fn bands(&self) -> Vec<Band> {
        let speeds = self.speeds();
        let mut bands = Vec::new();
        for n in self.hot_spots.clone() {
            for branch in [Branch::AntiPhase, Branch::InPhase] {
                let g = |f: f64| Self::growth(branch, n, f);
                let peak_at =
                    |f: f64| Peak { speed_hz: f, growth_per_s: g(f), frequency_hz: Self::im(branch, n) * f };
                let values: Vec<f64> = speeds.iter().map(|&f| g(f)).collect();
                let mut unstable = Vec::new();
                // Some(start) inside an unstable interval (start None when
                // it begins at the grid's first speed).
                let mut from_hz = (values[0] > 0.0).then_some(None);
                for k in 1..speeds.len() {
                    match (values[k - 1] > 0.0, values[k] > 0.0) {
                        (false, true) => from_hz = Some(Some(bisect(&g, speeds[k - 1], speeds[k]))),
                        (true, false) => unstable.push(Interval {
                            from_hz: from_hz.take().flatten(),
                            to_hz: Some(bisect(&g, speeds[k - 1], speeds[k])),
                        }),
                        _ => {}
                    }
                }
                if let Some(from_hz) = from_hz {
                    unstable.push(Interval { from_hz, to_hz: None });
                }
                let peaks: Vec<Peak> = (1..speeds.len() - 1)
                    .filter(|&k| values[k] > values[k - 1] && values[k] >= values[k + 1])
                    .map(|k| peak_at(golden_max(&g, speeds[k - 1], speeds[k + 1])))
                    .collect();
                let best = (0..speeds.len()).max_by(|&a, &b| values[a].total_cmp(&values[b])).unwrap_or(0);
                let peak = if best > 0 && best + 1 < speeds.len() {
                    peak_at(golden_max(&g, speeds[best - 1], speeds[best + 1]))
                } else {
                    peak_at(speeds[best])
                };
                let unstable_points = values.iter().filter(|&&v| v > 0.0).count();
                bands.push(Band {
                    hot_spots: n,
                    branch: branch.name().into(),
                    above_threshold: unstable.clone(),
                    unstable,
                    peak: Some(peak),
                    peaks,
                    unstable_fraction: unstable_points as f64 / speeds.len() as f64,
                });
            }
        }
        bands
    }

    /// The sweep file this fixture stands for, as summary.json records it.
    fn definition(&self) -> serde_json::Value {
        json!({
            "name": self.name,
            "speed_hz": {"from": self.from_hz, "to": self.to_hz, "step": self.step_hz},
            "hot_spots": {"from": self.hot_spots.start(), "to": self.hot_spots.end()},
            "rates": if self.thermal_rates {
                json!({"mode": "thermal", "braking_time_s": 10.0, "refine": 4})
            } else {
                json!({"mode": "fixed", "alpha": 1.0, "beta": 1.0})
            },
        })
    }

    /// Writes roots.csv, bands.json, summary.json (and rates.csv in the
    /// thermal-rates mode) into `dir`.
    pub fn write(&self, dir: &Path) {
        let mut run = RunWriter::begin(dir, SWEEP_RUN).unwrap();
        let rows = self.rows();
        run.csv(ROOTS_CSV, &rows).unwrap();
        let bands = self.bands();
        let edges =
            bands.iter().flat_map(|b| &b.unstable).flat_map(|i| [i.from_hz, i.to_hz]).flatten().count();
        run.json(BANDS_JSON, &BandsFile::new(bands, 0.0)).unwrap();
        let speeds = self.speeds();
        if self.thermal_rates {
            let rates: Vec<RateRow> = speeds
                .iter()
                .map(|&speed_hz| RateRow {
                    speed_hz,
                    alpha: 1.0 + 9.5e-6 * (1.0 + 0.01 * (speed_hz - 39.0)),
                    beta: 1.0 - 2.8e-6 * (1.0 + 0.02 * (speed_hz - 39.0)),
                })
                .collect();
            run.csv(RATES_CSV, &rates).unwrap();
        }
        let strips = self.hot_spots.clone().count();
        let cells = (speeds.len() * strips) as u64;
        let summary = Summary {
            schema_version: SCHEMA_VERSION,
            program: "judder 0.1.0".into(),
            sweep: SweepInfo {
                name: self.name.clone(),
                file_sha256: "5a1e".repeat(16),
                definition: self.definition(),
                speeds: speeds.len(),
                speed_range_hz: [speeds[0], speeds[speeds.len() - 1]],
                hot_spot_numbers: strips,
                fingerprint: "f1a9".repeat(16),
            },
            params: ParamsDocument::full(&self.params),
            natural_modes: natural_modes(&self.params.mechanical)
                .iter()
                .map(|m| NaturalModeDoc { frequency_hz: m.frequency_hz, shape: m.shape })
                .collect(),
            vehicle: None,
            counts: Counts {
                roots: rows.len() as u64,
                work: WorkStats {
                    cells,
                    uncertified_cells: self.uncertified.len() as u64,
                    newton_iterations: 4 * cells,
                    newton_evaluations: 7 * cells,
                    argument_principle_evaluations: 120 * cells,
                    ..WorkStats::default()
                },
                bands: BandStats { edges: edges as u64, unrefined: 0, branch_discontinuities: 0 },
            },
            run: RunInfo {
                wall_time_s: 0.25,
                grid_s: 0.2,
                bands_s: 0.03,
                write_s: 0.02,
                threads: 1,
                resumed_units: 0,
            },
        };
        run.json(SUMMARY_JSON, &summary).unwrap();
        run.finish("fixture sweep").unwrap();
    }
}

/// The zero of `g` in [a, b] (a sign change), to rounding.
fn bisect(g: &impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let positive_at_a = g(a) > 0.0;
    while b - a > 1e-12 * b.abs() {
        let m = 0.5 * (a + b);
        if (g(m) > 0.0) == positive_at_a { a = m } else { b = m }
    }
    0.5 * (a + b)
}

/// The maximum of the unimodal `g` in [a, b], by golden section to 1e-10.
fn golden_max(g: &impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let r = 0.5 * (5f64.sqrt() - 1.0);
    while b - a > 1e-10 {
        let (c, d) = (b - r * (b - a), a + r * (b - a));
        if g(c) > g(d) { b = d } else { a = c }
    }
    0.5 * (a + b)
}

/// thermal.csv and revolutions.csv of a 2 s run at 41.39 Hz: a rising
/// sawtooth of the face temperature, the mean and thickness following it.
pub fn thermal_into(dir: &Path) {
    let mut run = RunWriter::begin(dir, THERMAL_RUN).unwrap();
    let period = 1.0 / 41.39;
    let samples: Vec<ThermalRow> = (0..=2000)
        .map(|k| {
            let t_s = k as f64 * 1e-3;
            let phase = (t_s / period).fract();
            let mean_k = 293.0 + 120.0 * t_s;
            let heating = if phase < 1.0 / 6.0 { 60.0 * phase * 6.0 } else { 60.0 * (1.0 - phase) };
            let surface = mean_k + 40.0 * t_s.sqrt() + heating;
            ThermalRow {
                t_s,
                surface_inner_k: surface,
                surface_outer_k: surface,
                mean_k,
                thickness_m: 0.028 * (1.0 + 11e-6 * (mean_k - 293.0)),
            }
        })
        .collect();
    run.csv(THERMAL_CSV, &samples).unwrap();
    let revolutions: Vec<RevolutionRow> = (0..80)
        .map(|k| {
            let u_in_m = 0.028 + 1e-7 * k as f64;
            RevolutionRow {
                index: k,
                t_entry_s: k as f64 * period,
                u_in_m,
                u_out_m: u_in_m * 1.0000095,
                alpha: 1.0000095,
                beta: 0.9999972,
            }
        })
        .collect();
    run.csv(REVOLUTIONS_CSV, &revolutions).unwrap();
    run.finish("fixture thermal run").unwrap();
}

/// The five files of a 2 s simulation at 41.39 Hz with 10 hot spots: x1
/// growing at 1.694 1/s at 414 Hz from 1 µm, its spectrum, u_i, u_o and the
/// face temperatures over the last revolution, and simulation.json.
pub fn sim_into(dir: &Path) {
    let mut run = RunWriter::begin(dir, SIMULATION_RUN).unwrap();
    let (growth, f) = (1.694, 414.14);
    let waveform: Vec<WaveformRow> = (0..=8000)
        .map(|k| {
            let t_s = k as f64 * 2.5e-4;
            let x1_m = 1e-6 * (growth * t_s).exp() * (TAU * f * t_s).cos();
            WaveformRow {
                t_s,
                x1_m,
                x2_m: 0.85 * x1_m,
                x3_m: -0.066 * x1_m,
                u_i_m: 0.13 * x1_m,
                u_o_m: -0.115 * x1_m,
            }
        })
        .collect();
    run.csv(WAVEFORM_CSV, &waveform).unwrap();
    let spectrum: Vec<SpectrumRow> = (0..4000)
        .map(|k| {
            let frequency_hz = k as f64 * 0.5;
            SpectrumRow { frequency_hz, amplitude: 3e-5 / (1.0 + ((frequency_hz - f) / 1.5).powi(2)) }
        })
        .collect();
    run.csv(SPECTRUM_CSV, &spectrum).unwrap();
    let angles = (0..720).map(|k| (k as f64 * 0.5, (10.0 * (k as f64 * 0.5).to_radians()).sin()));
    let profile: Vec<ProfileRow> = angles
        .clone()
        .map(|(angle_deg, s)| ProfileRow { angle_deg, u_i_m: 4e-5 * s, u_o_m: -3.5e-5 * s })
        .collect();
    run.csv(PROFILE_CSV, &profile).unwrap();
    let hot_spots: Vec<HotSpotRow> = angles
        .map(|(angle_deg, s)| HotSpotRow {
            angle_deg,
            temperature_inner_k: 836.0 + 200.0 * s,
            temperature_outer_k: 836.0 - 180.0 * s,
        })
        .collect();
    run.csv(HOTSPOTS_CSV, &hot_spots).unwrap();
    let steps_per_rev = 2219;
    let doc = SimulationDoc {
        params: ParamsDocument::full(&Params::paper()),
        schema_version: SIMULATION_SCHEMA_VERSION,
        speed_hz: 41.39,
        duration_s: 2.0,
        steps_per_rev,
        step_s: 1.0 / (41.39 * steps_per_rev as f64),
        steps: 183_697,
        steps_per_mode_period: 40.0,
        alpha: 1.0,
        beta: 1.0,
        initial_x1_m: 1e-6,
        growth_per_s: growth,
        growth_fit: GrowthFitDoc {
            method: "least-squares slope of ln|x1| at its extrema (parabolic refinement)".into(),
            start_s: 1.0,
            end_s: 2.0,
            extrema: 828,
            rms_residual: 5e-4,
            intercept_ln_m: 1e-6f64.ln(),
        },
        peak_frequency_hz: f,
        spectrum: SpectrumDoc {
            window: "hann, zero-padded to a power of two >= 8x, log-parabolic peak interpolation".into(),
            start_s: 1.0,
            end_s: 2.0,
            frequency_step_hz: 0.5,
            peak_amplitude_m: 3e-5,
        },
        hot_spots: 10,
        hot_spots_outer: 10,
        u_phase_deg: Some(-179.36),
        u_amplitude_ratio: Some(0.86),
        linear: LinearDoc {
            growth_per_s: 1.694067,
            frequency_hz: 414.1395,
            hot_spots: 10,
            sigma: 0.006514,
            im: 10.0058,
            branch: "anti-phase".into(),
            u_phase_deg: -179.36,
            certified: true,
            hot_spot_range: [1, 30],
        },
        agreement: AgreementDoc { growth_relative_difference: -4e-5, frequency_difference_hz: 5e-4 },
        max_surface_temp_k: 1036.0,
        hot_spot_map: HotSpotMapDoc {
            note: "u_i and u_o scaled to the thickness variation dtv_um".into(),
            dtv_um: 10.0,
            scale: 8.1e-4,
            pad_exit_s: 1.98,
            face_temperature_inner_k: 836.0,
            face_temperature_outer_k: 836.0,
            face_expansion_pp_inner_um: 80.0,
            face_expansion_pp_outer_um: 70.0,
            max_inner_k: 1036.0,
            max_outer_k: 1016.0,
        },
    };
    run.json(SIMULATION_JSON, &doc).unwrap();
    run.finish("fixture simulation").unwrap();
}

/// Records the files of run `kind` in `dir` as they are now, as if the run
/// had written them (to test how readers treat the content itself).
pub fn rerecord(dir: &Path, kind: &str) {
    let entry = judder_results::Manifest::read(dir).unwrap().runs.remove(kind).expect("a recorded run");
    let files = entry
        .files
        .iter()
        .filter(|f| dir.join(&f.name).exists())
        .map(|f| judder_results::FileEntry::of_file(dir, &f.name).unwrap())
        .collect();
    judder_results::finish_run(dir, kind, &entry.generation, files).unwrap();
}

/// Width and height of a PNG from its IHDR chunk.
pub fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    assert_eq!(&bytes[12..16], b"IHDR");
    let be = |b: &[u8]| u32::from_be_bytes([b[0], b[1], b[2], b[3]]);
    (be(&bytes[16..20]), be(&bytes[20..24]))
}
