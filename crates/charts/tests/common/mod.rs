//! Fixtures, written through judder-results' types and writers exactly as
//! `judder sweep`, `judder thermal --out`, `judder simulate --out` and a
//! study write them: synthetic sweeps shaped like the paper's Fig. 6 (a
//! small one around the n = 10 resonance, and one over the paper's whole
//! grid), a thermal run, a simulation at 41.39 Hz, and studies over one and
//! two axes whose sets are such sweeps.

#![allow(dead_code)]

use std::f64::consts::TAU;
use std::ops::RangeInclusive;
use std::path::Path;

use judder_io::ParamsDocument;
use judder_model::{Branch, ParamKey, Params, Vehicle, natural_modes};
use judder_results::{
    AgreementDoc, AxisDoc, BANDS_JSON, Band, BandStats, BandsFile, CRITICAL_SPEEDS_CSV, Counts, GrowthFitDoc,
    HOTSPOTS_CSV, HotSpotMapDoc, HotSpotRow, Interval, LinearDoc, NaturalModeDoc, PEAKS_CSV, PROFILE_CSV,
    Peak, ProfileRow, RATES_CSV, REVOLUTIONS_CSV, RIGHTMOST, ROOTS_CSV, RateRow, RevolutionRow, RootRow,
    RunInfo, RunWriter, SCHEMA_VERSION, SIMULATION_JSON, SIMULATION_RUN, SIMULATION_SCHEMA_VERSION,
    SPECTRUM_CSV, STUDY_CSV, STUDY_JSON, STUDY_RUN, STUDY_SCHEMA_VERSION, SUMMARY_JSON, SWEEP_RUN, SetDoc,
    SimulationDoc, SpectrumDoc, SpectrumRow, StudyDoc, StudyRow, Summary, SweepInfo, THERMAL_CSV,
    THERMAL_JSON, THERMAL_RUN, THERMAL_SCHEMA_VERSION, ThermalDoc, ThermalFinalDoc, ThermalRow, WAVEFORM_CSV,
    WORST_CSV, WaveformRow, WorkStats, study_table, worst_band,
};
use serde_json::json;

/// Judder frequency of the resonance the anti-phase roots grow at, Hz (the
/// 414 Hz disc mode of the paper: n = 10 peaks at 41.39 Hz).
const RESONANCE_HZ: f64 = 414.14;

/// Natural frequencies of the caliper modes whose roots cross the strips
/// (Table 3), Hz, and the damping of those roots, 1/s.
const MODES_HZ: [f64; 2] = [273.19, 400.78];
const MODE_DAMPING_PER_S: f64 = 70.0;

/// How the growth of the thermal roots depends on n and the speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// Around the n = 10 resonance (39–44 Hz): the anti-phase growth a
    /// resonance curve of height 1.7 1/s for every n, the in-phase growth
    /// a slow ramp.
    Small,
    /// The paper's shape: σ a resonance curve in the judder frequency, the
    /// growth σ·2πf, so lower n peak higher at higher speed (n = 5 at
    /// 82.8 Hz with 3.33 1/s, n = 10 at 41.4 Hz with 1.67 1/s); the
    /// in-phase σ = 0.0009 everywhere (growth 0.06–0.57 1/s).
    Paper,
}

/// A sweep's result files, synthetic but shaped like the paper's.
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
    /// The growth model.
    pub shape: Shape,
    /// Factor on the anti-phase resonance (1: as described in [`Shape`]).
    pub gain: f64,
    /// Added to every thermal root's growth, 1/s (negative: more stable).
    pub offset_per_s: f64,
    /// Mechanical roots where a caliper mode's Im s = f_mode/f falls in the strip.
    pub mechanical: bool,
    /// Cells (speed index, n) with a further, unlabelled root (σ below the
    /// thermal roots').
    pub unlabelled: Vec<(usize, u32)>,
    /// bands.json's growth threshold, 1/s.
    pub threshold: f64,
    /// The vehicle summary.json records.
    pub vehicle: Option<Vehicle>,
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
            shape: Shape::Small,
            gain: 1.0,
            offset_per_s: 0.0,
            mechanical: false,
            unlabelled: Vec::new(),
            threshold: 0.0,
            vehicle: None,
        }
    }

    /// The paper's grid at 0.5 Hz steps: 181 speeds 10–100 Hz × n = 1..30,
    /// with the mechanical roots: n = 5 anti-phase peaks highest (3.33 1/s
    /// at 82.8 Hz), each n at speed × n ≈ 414 Hz.
    pub fn paper_like() -> Self {
        Self {
            name: "paper-like".into(),
            from_hz: 10.0,
            to_hz: 100.0,
            step_hz: 0.5,
            hot_spots: 1..=30,
            shape: Shape::Paper,
            mechanical: true,
            ..Self::small()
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

    /// Growth rate σω of the thermal root of `branch` in strip n at
    /// `speed_hz`, 1/s.
    pub fn growth(&self, branch: Branch, n: u32, speed_hz: f64) -> f64 {
        let n_f = f64::from(n);
        let detuning = Self::im(branch, n) * speed_hz - RESONANCE_HZ;
        let width = if detuning < 0.0 { 7.2 } else { 40.0 };
        let resonance = 1.0 / (1.0 + (detuning / width).powi(2));
        let g = match (self.shape, branch) {
            (Shape::Small, Branch::AntiPhase) => 2.1 * self.gain * resonance - 0.4,
            (Shape::Small, _) => 0.1 + 0.03 * (speed_hz - 39.0) - 0.01 * (n_f - 10.0),
            (Shape::Paper, Branch::AntiPhase) => (0.0074 * self.gain * resonance - 0.001) * TAU * speed_hz,
            (Shape::Paper, _) => 0.0009 * TAU * speed_hz,
        };
        g + self.offset_per_s
    }

    /// The roots of strip n at a grid speed besides the thermal pair:
    /// (branch, σ, Im s), in roots.csv order.
    fn other_roots(&self, k: usize, n: u32, speed_hz: f64) -> Vec<(Branch, f64, f64)> {
        let mut roots = Vec::new();
        if self.unlabelled.contains(&(k, n)) {
            roots.push((Branch::Unlabelled, -0.02, f64::from(n) - 0.2));
        }
        if self.mechanical {
            for mode in MODES_HZ {
                let im = mode / speed_hz;
                let sigma = -MODE_DAMPING_PER_S / (TAU * speed_hz);
                if (f64::from(n) - 0.5..f64::from(n) + 0.5).contains(&im) && sigma >= -0.5 {
                    roots.push((Branch::Mechanical, sigma, im));
                }
            }
        }
        roots
    }

    /// The rows of roots.csv, by speed, n, then branch (anti-phase first).
    pub fn rows(&self) -> Vec<RootRow> {
        let mut rows = Vec::new();
        for (k, speed_hz) in self.speeds().into_iter().enumerate() {
            for n in self.hot_spots.clone() {
                let certified = !self.uncertified.contains(&(k, n));
                let row = |branch: Branch, sigma: f64, im: f64| RootRow {
                    speed_hz,
                    hot_spots: n,
                    branch,
                    sigma,
                    im,
                    growth_per_s: sigma * TAU * speed_hz,
                    frequency_hz: im * speed_hz,
                    certified,
                };
                for branch in [Branch::AntiPhase, Branch::InPhase] {
                    let growth_per_s = self.growth(branch, n, speed_hz);
                    let im = Self::im(branch, n);
                    rows.push(RootRow { growth_per_s, ..row(branch, growth_per_s / (TAU * speed_hz), im) });
                }
                rows.extend(
                    self.other_roots(k, n, speed_hz).into_iter().map(|(b, sigma, im)| row(b, sigma, im)),
                );
            }
        }
        rows
    }

    /// The band of one series whose growth is `g`: unstable intervals and
    /// those above the threshold with their edges refined by bisection,
    /// the global maximum over the grid and every interior maximum refined
    /// by golden section, as the sweep's analysis gives them.
    fn band(&self, n: u32, series: &str, g: &dyn Fn(f64) -> f64, im: f64) -> Band {
        let speeds = self.speeds();
        let peak_at = |f: f64| Peak { speed_hz: f, growth_per_s: g(f), frequency_hz: im * f };
        let values: Vec<f64> = speeds.iter().map(|&f| g(f)).collect();
        let intervals = |level: f64| {
            let above = |f: f64| g(f) - level;
            let mut out = Vec::new();
            // Some(start) inside an interval (start None when it begins at
            // the grid's first speed).
            let mut from_hz = (values[0] > level).then_some(None);
            for k in 1..speeds.len() {
                match (values[k - 1] > level, values[k] > level) {
                    (false, true) => from_hz = Some(Some(bisect(&above, speeds[k - 1], speeds[k]))),
                    (true, false) => out.push(Interval {
                        from_hz: from_hz.take().flatten(),
                        to_hz: Some(bisect(&above, speeds[k - 1], speeds[k])),
                    }),
                    _ => {}
                }
            }
            if let Some(from_hz) = from_hz {
                out.push(Interval { from_hz, to_hz: None });
            }
            out
        };
        let peaks: Vec<Peak> = (1..speeds.len() - 1)
            .filter(|&k| values[k] > values[k - 1] && values[k] >= values[k + 1])
            .map(|k| peak_at(golden_max(g, speeds[k - 1], speeds[k + 1])))
            .collect();
        let best = (0..speeds.len()).max_by(|&a, &b| values[a].total_cmp(&values[b])).unwrap_or(0);
        let peak = if best > 0 && best + 1 < speeds.len() {
            peak_at(golden_max(g, speeds[best - 1], speeds[best + 1]))
        } else {
            peak_at(speeds[best])
        };
        let unstable_points = values.iter().filter(|&&v| v > 0.0).count();
        Band {
            hot_spots: n,
            branch: series.into(),
            unstable: intervals(0.0),
            above_threshold: intervals(self.threshold),
            peak: Some(peak),
            peaks,
            unstable_fraction: unstable_points as f64 / speeds.len() as f64,
        }
    }

    /// The bands of every (n, series): anti-phase, in-phase, and the
    /// strip's rightmost root (the larger of the two thermal roots: the
    /// mechanical and unlabelled roots lie further left).
    pub fn bands(&self) -> Vec<Band> {
        let mut bands = Vec::new();
        for n in self.hot_spots.clone() {
            for branch in [Branch::AntiPhase, Branch::InPhase] {
                let g = |f: f64| self.growth(branch, n, f);
                bands.push(self.band(n, branch.name(), &g, Self::im(branch, n)));
            }
            let anti = |f: f64| self.growth(Branch::AntiPhase, n, f);
            let rightmost = |f: f64| anti(f).max(self.growth(Branch::InPhase, n, f));
            let mut band = self.band(n, RIGHTMOST, &rightmost, Self::im(Branch::AntiPhase, n));
            // The frequency of the root that is rightmost at the peak.
            if let Some(p) = band.peak.as_mut()
                && anti(p.speed_hz) < p.growth_per_s
            {
                p.frequency_hz = Self::im(Branch::InPhase, n) * p.speed_hz;
            }
            bands.push(band);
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

    /// Writes roots.csv, bands.json, critical_speeds.csv, peaks.csv,
    /// summary.json (and rates.csv in the thermal-rates mode) into `dir`.
    pub fn write(&self, dir: &Path) {
        let mut run = RunWriter::begin(dir, SWEEP_RUN).unwrap();
        let rows = self.rows();
        run.csv(ROOTS_CSV, &rows).unwrap();
        let bands = self.bands();
        let edges =
            bands.iter().flat_map(|b| &b.unstable).flat_map(|i| [i.from_hz, i.to_hz]).flatten().count();
        let bands_file = BandsFile::new(bands, self.threshold);
        run.json(BANDS_JSON, &bands_file).unwrap();
        let speeds = self.speeds();
        let grid = [speeds[0], speeds[speeds.len() - 1]];
        run.csv(CRITICAL_SPEEDS_CSV, &bands_file.critical_speed_rows()).unwrap();
        run.csv(PEAKS_CSV, &bands_file.peak_rows(grid)).unwrap();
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
                speed_range_hz: grid,
                hot_spot_numbers: strips,
                fingerprint: "f1a9".repeat(16),
            },
            params: ParamsDocument::full(&self.params),
            natural_modes: natural_modes(&self.params.mechanical)
                .iter()
                .map(|m| NaturalModeDoc { frequency_hz: m.frequency_hz, shape: m.shape })
                .collect(),
            vehicle: self.vehicle.map(judder_io::VehicleSection),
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
                shards: None,
            },
        };
        run.json(SUMMARY_JSON, &summary).unwrap();
        run.finish("fixture sweep").unwrap();
    }
}

/// The zero of `g` in [a, b] (a sign change), to rounding.
fn bisect(g: &dyn Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let positive_at_a = g(a) > 0.0;
    while b - a > 1e-12 * b.abs() {
        let m = 0.5 * (a + b);
        if (g(m) > 0.0) == positive_at_a { a = m } else { b = m }
    }
    0.5 * (a + b)
}

/// The maximum of the unimodal `g` in [a, b], by golden section to 1e-10.
fn golden_max(g: &dyn Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let r = 0.5 * (5f64.sqrt() - 1.0);
    while b - a > 1e-10 {
        let (c, d) = (b - r * (b - a), a + r * (b - a));
        if g(c) > g(d) { b = d } else { a = c }
    }
    0.5 * (a + b)
}

/// One axis of a [`StudyFixture`]: the parameters it moves together, its
/// values and whether they are spaced logarithmically.
#[derive(Debug, Clone)]
pub struct StudyAxisFixture {
    pub params: Vec<&'static str>,
    pub values: Vec<f64>,
    pub log: bool,
}

/// A study: every combination of the axes' values (the last varying
/// fastest) is a set, a sweep like `base` whose anti-phase resonance and
/// offset come from `set_shape` (of the set's values).
pub struct StudyFixture {
    pub name: String,
    pub axes: Vec<StudyAxisFixture>,
    pub base: SweepFixture,
    /// (gain, offset 1/s) of a set's sweep from its values.
    pub set_shape: fn(&[f64]) -> (f64, f64),
}

impl StudyFixture {
    /// One axis, ki = ko from 3e6 to 1.5e7 N/m in 5 log steps; stiffer pads
    /// grow faster (the gain rises with ki).
    pub fn one_axis() -> Self {
        let values: Vec<f64> = (0..5).map(|k| 3e6 * 5f64.powf(f64::from(k) / 4.0)).collect();
        Self {
            name: "pads".into(),
            axes: vec![StudyAxisFixture {
                params: vec!["mechanical.ki", "mechanical.ko"],
                values,
                log: true,
            }],
            base: SweepFixture { step_hz: 1.0, ..SweepFixture::paper_like() },
            set_shape: |v| ((v[0] / 6.62e6).sqrt(), 0.0),
        }
    }

    /// Two axes, ci = co (log, 3 values) × v (linear, 3 values): more
    /// damping is more stable, the largest damping with the smallest
    /// coupling stable everywhere (a σ = 0 contour between the sets).
    pub fn two_axes() -> Self {
        Self {
            name: "damping".into(),
            axes: vec![
                StudyAxisFixture {
                    params: vec!["mechanical.ci", "mechanical.co"],
                    values: vec![20.0, 60.0, 180.0],
                    log: true,
                },
                StudyAxisFixture {
                    params: vec!["mechanical.v"],
                    values: vec![5e-10, 1e-9, 1.5e-9],
                    log: false,
                },
            ],
            base: SweepFixture { step_hz: 2.0, hot_spots: 1..=12, ..SweepFixture::paper_like() },
            set_shape: |v| {
                let gain = (v[1] / 1e-9) * (53.9 / v[0]).sqrt();
                (gain, if v[0] > 100.0 && v[1] < 7e-10 { -1.0 } else { 0.0 })
            },
        }
    }

    /// The sets' values, by index (the last axis fastest).
    pub fn sets(&self) -> Vec<Vec<f64>> {
        let mut sets: Vec<Vec<f64>> = vec![Vec::new()];
        for axis in &self.axes {
            sets = sets
                .into_iter()
                .flat_map(|prefix| {
                    axis.values.iter().map(move |&v| {
                        let mut s = prefix.clone();
                        s.push(v);
                        s
                    })
                })
                .collect();
        }
        sets
    }

    /// The sweep of set `values`.
    pub fn sweep_of(&self, index: usize, values: &[f64]) -> SweepFixture {
        let mut params = self.base.params;
        for (axis, &v) in self.axes.iter().zip(values) {
            for key in &axis.params {
                ParamKey::parse(key).unwrap().set_param(&mut params, v).unwrap();
            }
        }
        let (gain, offset_per_s) = (self.set_shape)(values);
        SweepFixture {
            name: format!("{}-{index:04}", self.name),
            params,
            gain,
            offset_per_s,
            ..self.base.clone()
        }
    }

    /// Writes `sets/NNNN/` (each a sweep), study.csv, worst.csv and
    /// study.json into `dir`, as `judder sweep` writes a study.
    pub fn write(&self, dir: &Path) {
        let columns: Vec<String> =
            self.axes.iter().flat_map(|a| a.params.iter().map(|p| (*p).to_owned())).collect();
        let mut rows = Vec::new();
        let mut worst = Vec::new();
        let mut sets = Vec::new();
        for (index, values) in self.sets().into_iter().enumerate() {
            let set_dir = format!("sets/{index:04}");
            std::fs::create_dir_all(dir.join(&set_dir)).unwrap();
            let sweep = self.sweep_of(index, &values);
            sweep.write(&dir.join(&set_dir));
            let column_values: Vec<f64> =
                self.axes.iter().zip(&values).flat_map(|(a, &v)| a.params.iter().map(move |_| v)).collect();
            let bands = sweep.bands();
            rows.extend(bands.iter().map(|b| StudyRow::of_band(index, column_values.clone(), b)));
            worst.extend(worst_band(&bands).map(|b| StudyRow::of_band(index, column_values.clone(), b)));
            sets.push(SetDoc { index, dir: set_dir, values, fingerprint: format!("{index:064}") });
        }
        let vary: Vec<serde_json::Value> = self
            .axes
            .iter()
            .map(|a| {
                let mut v = json!({"param": a.params, "values": a.values});
                if a.log {
                    v["scale"] = json!("log");
                }
                v
            })
            .collect();
        let doc = StudyDoc {
            schema_version: STUDY_SCHEMA_VERSION,
            program: "judder 0.1.0".into(),
            name: self.name.clone(),
            file_sha256: "57ud".repeat(16),
            definition: json!({"name": self.name, "vary": vary}),
            axes: self
                .axes
                .iter()
                .map(|a| AxisDoc {
                    params: a.params.iter().map(|p| (*p).to_owned()).collect(),
                    values: a.values.clone(),
                })
                .collect(),
            cells: 0,
            fingerprint: "5e75".repeat(16),
            sets,
        };
        let mut run = RunWriter::begin(dir, STUDY_RUN).unwrap();
        run.bytes(STUDY_CSV, &study_table(&columns, &rows, true)).unwrap();
        run.bytes(WORST_CSV, &study_table(&columns, &worst, false)).unwrap();
        run.json(STUDY_JSON, &doc).unwrap();
        run.finish("fixture study").unwrap();
    }
}

/// thermal.csv, revolutions.csv and thermal.json of a 2 s run at 41.39 Hz: a rising
/// sawtooth of the face temperature, the mean and thickness following it.
pub fn thermal_into(dir: &Path) {
    thermal_with(dir, ParamsDocument::full(&Params::paper()));
}

/// The thermal run of [`thermal_into`] with the parameters `params` in
/// thermal.json.
pub fn thermal_with(dir: &Path, params: ParamsDocument) {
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
    let doc = ThermalDoc {
        schema_version: THERMAL_SCHEMA_VERSION,
        params,
        omega_rad_s: TAU * 41.39,
        speed_hz: 41.39,
        duration_s: 1.9999998911,
        q_in_w_m2: 1.0213e7,
        h_w_m2k: 32.62,
        loss_ratio: 0.003954,
        dt_s: 2.6e-4,
        dt_max_s: 1.3e-3,
        steps_per_rev: 96,
        alpha: Some(1.0000095),
        beta: Some(0.9999972),
        last: ThermalFinalDoc {
            surface_inner_k: samples[2000].surface_inner_k,
            surface_outer_k: samples[2000].surface_outer_k,
            mean_k: samples[2000].mean_k,
            thickness_m: samples[2000].thickness_m,
        },
        energy_error: -1.1e-15,
    };
    run.json(THERMAL_JSON, &doc).unwrap();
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

/// The SVG text of a chart.
pub fn svg(figure: &judder_charts::Figure) -> String {
    String::from_utf8(figure.render(judder_charts::Format::Svg).unwrap()).unwrap()
}

/// The tooltips of an SVG chart: (shape tag, centre x, centre y, text).
pub fn tooltips(svg: &str) -> Vec<(String, f64, f64, String)> {
    let doc = roxmltree::Document::parse(svg).unwrap();
    let Some(group) = doc.descendants().find(|n| n.attribute("class") == Some("tips")) else {
        return Vec::new();
    };
    group
        .children()
        .filter(|n| n.is_element())
        .map(|n| {
            let num = |a: &str| n.attribute(a).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
            let (x, y) = match n.tag_name().name() {
                "circle" => (num("cx"), num("cy")),
                _ => (num("x") + num("width") / 2.0, num("y") + num("height") / 2.0),
            };
            let text = n.children().find(|c| c.has_tag_name("title")).and_then(|t| t.text()).unwrap_or("");
            (n.tag_name().name().to_owned(), x, y, text.to_owned())
        })
        .collect()
}

/// The texts of an SVG: (x, y, fill, text).
pub fn texts(svg: &str) -> Vec<(f64, f64, String, String)> {
    let doc = roxmltree::Document::parse(svg).unwrap();
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| {
            let num = |a: &str| n.attribute(a).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
            let fill = n.attribute("fill").unwrap_or("").to_uppercase();
            (num("x"), num("y"), fill, n.text().unwrap_or("").trim().to_owned())
        })
        .collect()
}

/// A boundary over ki ∈ [3e6, 1.5e7] N/m, 10–100 Hz: an onset line from
/// 35 Hz (ki = 3e6) to 50 Hz (ki = 1.5e7), unstable above it, and a U
/// opening upwards with its fold at (70 Hz, 8e6 N/m): onset on its left
/// arm, end on its right arm, a band between them above the fold.
pub fn boundary_into(dir: &Path, points_in_json: Option<usize>) {
    let (a, b) = (3e6, 1.5e7);
    let onset = |ki: f64| 35.0 + 15.0 * (ki - a) / (b - a);
    let mut rows = Vec::new();
    for j in 0..=40 {
        let ki = a + (b - a) * f64::from(j) / 40.0;
        rows.push(judder_results::BoundaryRow {
            param_value: ki,
            speed_hz: onset(ki),
            branch: "anti-phase".into(),
            side: "above".into(),
            curve: 0,
        });
    }
    // The U: ki = 8e6 + 2e4·(f − 70)², f from 55 to 85 Hz.
    let u = |f: f64| 8e6 + 2e4 * (f - 70.0) * (f - 70.0);
    for j in 0..=60 {
        let f = 55.0 + 0.5 * f64::from(j);
        let side = if f < 70.0 { "below" } else { "above" };
        rows.push(judder_results::BoundaryRow {
            param_value: u(f),
            speed_hz: f,
            branch: "anti-phase".into(),
            side: side.into(),
            curve: 1,
        });
    }
    let shading = (0..=120)
        .map(|j| {
            let ki = a + (b - a) * f64::from(j) / 120.0;
            let mut unstable = vec![[onset(ki), 100.0]];
            if ki > 8e6 {
                // Inside the U the root is stable: its arms cut the band.
                let half = ((ki - 8e6) / 2e4).sqrt();
                unstable = vec![[onset(ki), 70.0 - half], [70.0 + half, 100.0]];
            }
            judder_results::ShadingDoc { param_value: ki, unstable_hz: Some(unstable) }
        })
        .collect();
    let doc = judder_results::BoundaryDoc {
        schema_version: judder_results::BOUNDARY_SCHEMA_VERSION,
        program: "judder test".into(),
        hot_spots: 10,
        branch: "anti-phase".into(),
        param: "mechanical.ki".into(),
        unit: "N/m".into(),
        range: [a, b],
        base_value: Some(6.62e6),
        speed_range_hz: [10.0, 100.0],
        params: ParamsDocument::full(&Params::paper()),
        rates: [1.0, 1.0],
        curves: vec![
            judder_results::CurveDoc {
                points: points_in_json.unwrap_or(41),
                ends: ["box".into(), "box".into()],
            },
            judder_results::CurveDoc { points: 61, ends: ["box".into(), "box".into()] },
        ],
        folds: vec![judder_results::FoldDoc { param_value: 8e6, speed_hz: 70.0 }],
        slices: Vec::new(),
        shading,
        wall_time_s: 0.1,
    };
    let mut run = RunWriter::begin(dir, judder_results::BOUNDARY_RUN).unwrap();
    run.csv(judder_results::BOUNDARY_CSV, &rows).unwrap();
    run.json(judder_results::BOUNDARY_JSON, &doc).unwrap();
    run.finish("test boundary").unwrap();
}
