//! Sweep definition files and their resolution into a grid.
//!
//! ```json
//! {"name": "paper-fig6",
//!  "params": {"mechanical": {...}, "thermal": {...}},   // or "params_file": "p.json"
//!  "speed_hz": {"from": 10, "to": 100, "step": 0.01},   // or {"values": [...]}
//!  "hot_spots": {"from": 1, "to": 30},
//!  "rates": {"mode": "fixed", "alpha": 1.0, "beta": 1.0},  // or {"mode": "thermal", "braking_time_s": 10}
//!  "region": {"sigma_min": -0.5, "sigma_max": 0.5}}
//! ```
//! Only `speed_hz` and `hot_spots` are required; unknown keys are errors.

use std::path::{Path, PathBuf};

use judder_det::{DEFAULT_SIGMA_RANGE, MAX_HOT_SPOTS, Region};
use judder_io::ParamsDocument;
use judder_io::strict::number_value;
use judder_model::{Params, ThermalRates, Vehicle};
pub use judder_results::RatesSpec;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::SweepError;

/// The paper's Fig. 6 sweep (sweeps/paper-fig6.json), embedded in the binary.
pub const PAPER_SWEEP: &str = include_str!("../../../sweeps/paper-fig6.json");

/// Largest sweep file read, bytes (a list of a million speeds fits).
pub const MAX_SWEEP_FILE_BYTES: u64 = 64 << 20;
/// Rotation speeds accepted, Hz: a car's disc turns at up to ~50 Hz; far
/// beyond, the model (and the 1e-9 Hz rounding of grid speeds) means
/// nothing.
pub const SPEED_RANGE_HZ: (f64, f64) = (1e-3, 1e3);
/// Smallest speed step, Hz (grid speeds are rounded to 1e-9 Hz).
pub const MIN_SPEED_STEP_HZ: f64 = 1e-6;
/// Most speeds of one sweep.
pub const MAX_SPEEDS: u64 = 1_000_000_000;
/// Longest braking time of the thermal-rates mode, s.
pub const MAX_BRAKING_TIME_S: f64 = 600.0;
/// Largest time-step refinement of the thermal-rates mode.
pub const MAX_REFINE: u32 = 16;
/// Largest |σ| of a search region (far left the delay term vanishes, far
/// right the neutral chain of roots).
pub const MAX_SIGMA: f64 = 5.0;
/// Largest growth threshold, 1/s.
pub const MAX_THRESHOLD_PER_S: f64 = 1e4;
/// Longest sweep name, characters.
pub const MAX_NAME_CHARS: usize = 100;

/// A sweep file as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    /// Name of the sweep; results go to `results/<name>/` by default.
    #[serde(default = "default_name")]
    pub name: String,
    /// Parameter overrides, as in a parameter file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub params: Option<ParamsDocument>,
    /// A parameter file, relative to the sweep file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub params_file: Option<PathBuf>,
    /// Rotation speeds, Hz.
    pub speed_hz: SpeedAxis,
    /// Hot-spot numbers.
    pub hot_spots: HotSpotAxis,
    /// Thermal rates α, β.
    #[serde(default, deserialize_with = "judder_io::strict::object")]
    pub rates: RatesSpec,
    /// Search range of σ for every strip.
    #[serde(default, deserialize_with = "judder_io::strict::object")]
    pub region: SigmaRange,
    /// Growth rate above which a band counts as dangerous, 1/s (default 0:
    /// every unstable band).
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "threshold")]
    pub threshold_growth_per_s: Option<f64>,
    /// The vehicle, for road speeds (`{"rolling_radius_m": 0.31}`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vehicle: Option<judder_io::VehicleSection>,
    /// Parameter axes: a study of one map per parameter set.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vary: Option<Vec<crate::study::AxisSpec>>,
    /// Also write sensitivities.json: how every band edge and peak moves
    /// with each parameter.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensitivity: Option<bool>,
}

fn threshold<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    judder_io::strict::optional_number(d, "threshold_growth_per_s")
}

fn default_name() -> String {
    "sweep".to_owned()
}

/// Rotation speeds: a range with a step, or a list.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum SpeedAxis {
    /// from, from + step, …, to (inclusive), Hz.
    Range {
        /// First speed, Hz.
        from: f64,
        /// Last speed, Hz (included when on the step grid).
        to: f64,
        /// Step, Hz, > 0.
        step: f64,
    },
    /// Explicit speeds, Hz, strictly increasing.
    Values {
        /// The speeds.
        values: Vec<f64>,
    },
}

/// Hot-spot numbers from..=to.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HotSpotAxis {
    /// Smallest hot-spot number, ≥ 1.
    pub from: i64,
    /// Largest hot-spot number.
    pub to: i64,
}

/// Reads the keys of one JSON object, refusing repeated ones, and names
/// unknown keys with the `known` list.
pub(crate) struct KeyedObject<'a> {
    pub(crate) what: &'a str,
    pub(crate) known: &'a [&'a str],
}

impl KeyedObject<'_> {
    pub(crate) fn key<E: serde::de::Error>(&self, key: &str, seen: &mut Vec<String>) -> Result<(), E> {
        if !self.known.contains(&key) {
            return Err(E::custom(format!(
                "unknown key `{key}` in {} (known: {})",
                self.what,
                self.known.join(", ")
            )));
        }
        if seen.iter().any(|k| k == key) {
            return Err(E::custom(format!("key `{key}` is given twice in {}", self.what)));
        }
        seen.push(key.to_owned());
        Ok(())
    }
}

impl<'de> Deserialize<'de> for SpeedAxis {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = SpeedAxis;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("speed_hz as {\"from\": F, \"to\": T, \"step\": S} or {\"values\": [...]} (Hz)")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<SpeedAxis, A::Error> {
                let object = KeyedObject { what: "speed_hz", known: &["from", "to", "step", "values"] };
                let mut seen = Vec::new();
                let (mut from, mut to, mut step, mut values) = (None, None, None, None);
                while let Some(key) = map.next_key::<String>()? {
                    object.key(&key, &mut seen)?;
                    match key.as_str() {
                        "from" => from = Some(number_value(&mut map, "speed_hz.from")?),
                        "to" => to = Some(number_value(&mut map, "speed_hz.to")?),
                        "step" => step = Some(number_value(&mut map, "speed_hz.step")?),
                        _ => {
                            values = Some(map.next_value_seed(judder_io::strict::Numbers("speed_hz.values"))?)
                        }
                    }
                }
                match (from, to, step, values) {
                    (Some(from), Some(to), Some(step), None) => Ok(SpeedAxis::Range { from, to, step }),
                    (None, None, None, Some(values)) => Ok(SpeedAxis::Values { values }),
                    _ => Err(serde::de::Error::custom(
                        "speed_hz needs from, to and step (a range, Hz), or values (a list, Hz), not a mix",
                    )),
                }
            }
        }
        d.deserialize_map(V)
    }
}

impl<'de> Deserialize<'de> for HotSpotAxis {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = HotSpotAxis;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("hot_spots as {\"from\": N1, \"to\": N2} (whole numbers)")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<HotSpotAxis, A::Error> {
                let object = KeyedObject { what: "hot_spots", known: &["from", "to"] };
                let mut seen = Vec::new();
                let (mut from, mut to) = (None, None);
                while let Some(key) = map.next_key::<String>()? {
                    object.key(&key, &mut seen)?;
                    let value = number_value(&mut map, &format!("hot_spots.{key}"))?;
                    if value.fract() != 0.0 || value.abs() > 1e15 {
                        return Err(serde::de::Error::custom(format!(
                            "hot_spots.{key} must be a whole number, got {value}"
                        )));
                    }
                    if key == "from" { from = Some(value as i64) } else { to = Some(value as i64) }
                }
                match (from, to) {
                    (Some(from), Some(to)) => Ok(HotSpotAxis { from, to }),
                    _ => Err(serde::de::Error::custom("hot_spots needs both from and to")),
                }
            }
        }
        d.deserialize_map(V)
    }
}

/// σ range searched in every strip.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SigmaRange {
    /// Smallest σ.
    #[serde(default = "sigma_min")]
    pub sigma_min: f64,
    /// Largest σ.
    #[serde(default = "sigma_max")]
    pub sigma_max: f64,
}

fn sigma_min() -> f64 {
    DEFAULT_SIGMA_RANGE.0
}
fn sigma_max() -> f64 {
    DEFAULT_SIGMA_RANGE.1
}

impl Default for SigmaRange {
    fn default() -> Self {
        Self { sigma_min: sigma_min(), sigma_max: sigma_max() }
    }
}

/// A sweep ready to run: validated, parameters resolved, grid expanded.
/// Built only by [`parse_sweep`] (or [`SweepDefinition::with_params`] from
/// another definition), so every value in it has passed its checks.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepDefinition {
    name: String,
    file: SweepFile,
    file_sha256: String,
    params: Params,
    speeds: SpeedGrid,
    hot_spots: Vec<u32>,
    rates: RatesSpec,
    sigma_range: (f64, f64),
    threshold_growth_per_s: f64,
    vehicle: Option<Vehicle>,
    sensitivity: bool,
}

impl SweepDefinition {
    /// Whether the run also writes sensitivities.json.
    pub fn sensitivity(&self) -> bool {
        self.sensitivity
    }

    /// Growth rate above which a band counts as dangerous, 1/s (≥ 0).
    pub fn threshold_growth_per_s(&self) -> f64 {
        self.threshold_growth_per_s
    }

    /// The vehicle, when the sweep or its parameters give one.
    pub fn vehicle(&self) -> Option<Vehicle> {
        self.vehicle
    }

    /// Name (the default output directory name).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The sweep file as given (for the summary and the report).
    pub fn file(&self) -> &SweepFile {
        &self.file
    }

    /// SHA-256 of the sweep file's bytes, hex.
    pub fn file_sha256(&self) -> &str {
        &self.file_sha256
    }

    /// The resolved, validated parameters.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// Rotation speeds, Hz, strictly increasing, all positive.
    pub fn speeds(&self) -> &SpeedGrid {
        &self.speeds
    }

    /// Hot-spot numbers, increasing, in 1..=[`MAX_HOT_SPOTS`].
    pub fn hot_spots(&self) -> &[u32] {
        &self.hot_spots
    }

    /// Where α, β come from (validated).
    pub fn rates(&self) -> RatesSpec {
        self.rates
    }

    /// σ range of every strip (a valid, non-empty range).
    pub fn sigma_range(&self) -> (f64, f64) {
        self.sigma_range
    }

    /// Number of grid cells (speeds × hot-spot numbers): at most 1e9 ×
    /// 1e4, so the product cannot overflow.
    pub fn cells(&self) -> u64 {
        self.speeds.len() as u64 * self.hot_spots.len() as u64
    }

    /// The same sweep with other (validated) parameters.
    pub fn with_params(&self, params: Params) -> Result<Self, judder_model::ParamError> {
        params.validate()?;
        Ok(Self { params, ..self.clone() })
    }

    /// The same sweep with other fixed thermal rates (validated).
    pub fn with_fixed_rates(&self, rates: ThermalRates) -> Result<Self, judder_model::ParamError> {
        rates.validate()?;
        Ok(Self { rates: RatesSpec::Fixed { alpha: rates.alpha, beta: rates.beta }, ..self.clone() })
    }

    /// The same sweep over some of its hot-spot numbers and the grid speeds
    /// `speeds` (indices into [`Self::speeds`], increasing, non-empty), for
    /// quick re-analyses of one band: the cells are those of the full sweep
    /// to round-off (1e-13), their units cut differently; no
    /// sensitivities. Panics on indices that are not in range.
    pub fn restricted(&self, hot_spots: &[u32], speeds: std::ops::Range<usize>) -> Self {
        assert!(!speeds.is_empty() && speeds.end <= self.speeds.len(), "speed indices within the grid");
        assert!(hot_spots.iter().all(|n| self.hot_spots.contains(n)), "hot-spot numbers of the sweep");
        Self {
            speeds: SpeedGrid::Values(speeds.map(|k| self.speeds.at(k)).collect()),
            hot_spots: hot_spots.to_vec(),
            sensitivity: false,
            ..self.clone()
        }
    }

    /// The sweep a results directory was made by, from its summary.json: the
    /// definition recorded there with the full parameter set recorded next
    /// to it (so that a `params_file` need not exist any more).
    pub fn of_summary(summary: &judder_results::Summary) -> Result<Self, SweepError> {
        let mut file = summary.sweep.definition.clone();
        let invalid = |message: String| SweepError::Invalid { origin: "summary.json".to_owned(), message };
        let object =
            file.as_object_mut().ok_or_else(|| invalid("the sweep definition is not an object".into()))?;
        object.remove("params_file");
        object.remove("vary");
        object.insert(
            "params".to_owned(),
            serde_json::to_value(&summary.params).expect("parameter documents serialise"),
        );
        parse_sweep(&file.to_string(), "summary.json", Path::new("."))
    }
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// The rotation speeds of a sweep, Hz, strictly increasing. A range is kept
/// as its formula, so that even an absurd grid costs no memory before the
/// size checks refuse it.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum SpeedGrid {
    /// from + k·step for k = 0..count, each rounded to 1e-9 Hz.
    Range {
        /// First speed, Hz.
        from: f64,
        /// Step, Hz.
        step: f64,
        /// Number of speeds.
        count: usize,
    },
    /// An explicit list.
    Values(Vec<f64>),
}

impl SpeedGrid {
    /// Number of speeds.
    pub fn len(&self) -> usize {
        match self {
            Self::Range { count, .. } => *count,
            Self::Values(v) => v.len(),
        }
    }

    /// Whether there are no speeds (never true for a resolved sweep).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Speed k, Hz.
    pub fn at(&self, k: usize) -> f64 {
        match self {
            Self::Range { from, step, .. } => snap(from + k as f64 * step),
            Self::Values(v) => v[k],
        }
    }

    /// Every speed in order.
    pub fn iter(&self) -> impl Iterator<Item = f64> + '_ {
        (0..self.len()).map(|k| self.at(k))
    }

    /// Number of speeds ≤ `speed`.
    pub fn count_at_or_below(&self, speed: f64) -> usize {
        let (mut lo, mut hi) = (0, self.len());
        while lo < hi {
            let mid = (lo + hi) / 2;
            if self.at(mid) <= speed {
                lo = mid + 1;
            } else {
                hi = mid;
            }
        }
        lo
    }
}

/// What a sweep file asks for: one stability map, or a study of many.
#[derive(Debug, Clone, PartialEq)]
pub enum Run {
    /// A sweep file without parameter axes.
    Sweep(Box<SweepDefinition>),
    /// A sweep file with `vary`: one map per parameter set.
    Study(Box<crate::Study>),
}

impl Run {
    /// The plan of the run: one map, or one per set of a study.
    pub fn plan(&self) -> crate::Plan {
        match self {
            Run::Sweep(def) => crate::Plan::single((**def).clone()),
            Run::Study(study) => crate::study_plan(study),
        }
    }
}

/// Changes to a sweep file's parameters from the command line: a parameter
/// file that replaces the file's own (`--params`), then single parameters
/// (`--set KEY=VALUE`; `rates.*` set fixed rates).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Overrides {
    /// A parameter file (relative to the working directory) used instead of
    /// the sweep file's `params` / `params_file`.
    pub params_file: Option<PathBuf>,
    /// Parameters set on top, in order.
    pub settings: Vec<judder_io::Setting>,
    /// Write sensitivities.json whatever the file says.
    pub sensitivity: bool,
}

/// Reads and resolves a sweep file, plain or with parameter axes.
pub fn load_run(path: &Path, overrides: &Overrides) -> Result<Run, SweepError> {
    let text = read_sweep_text(path)?;
    let base = path.parent().unwrap_or(Path::new("."));
    parse_run(&text, &path.display().to_string(), base, overrides)
}

/// Parses and resolves sweep-file text, plain or with parameter axes, with
/// `overrides` applied; `origin` names it in errors and `base` is the
/// directory `params_file` is relative to.
pub fn parse_run(text: &str, origin: &str, base: &Path, overrides: &Overrides) -> Result<Run, SweepError> {
    RunSource::parse(text, origin, base, overrides)?.resolve()
}

/// A sweep file as read, before it is resolved into a [`Run`]: the file with
/// the command-line overrides applied, the parameter document it gives
/// (inline, from its `params_file` or from `--params`/`--set`) and the
/// SHA-256 of its bytes. A shard records these (`shard.json`), so that
/// `judder merge` resolves the same run without the sweep file or a
/// parameter file.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSource {
    file: SweepFile,
    params: ParamsDocument,
    file_sha256: String,
    origin: String,
    params_origin: String,
}

impl RunSource {
    /// Reads a sweep file and applies `overrides`.
    pub fn load(path: &Path, overrides: &Overrides) -> Result<Self, SweepError> {
        let text = read_sweep_text(path)?;
        let base = path.parent().unwrap_or(Path::new("."));
        Self::parse(&text, &path.display().to_string(), base, overrides)
    }

    /// Parses sweep-file text and applies `overrides`; `origin` names it in
    /// errors and `base` is the directory `params_file` is relative to.
    pub fn parse(text: &str, origin: &str, base: &Path, overrides: &Overrides) -> Result<Self, SweepError> {
        let invalid = |message: String| SweepError::Invalid { origin: origin.to_owned(), message };
        let mut file: SweepFile =
            judder_io::strict::from_object_str(text).map_err(|e| invalid(e.to_string()))?;
        apply_overrides(&mut file, base, overrides).map_err(|e| match e {
            SweepError::Invalid { message, .. } => invalid(message),
            other => other,
        })?;
        let params = match (&file.params, &file.params_file) {
            (Some(_), Some(_)) => {
                return Err(invalid("give either `params` or `params_file`, not both".into()));
            }
            (Some(doc), None) => doc.clone(),
            (None, Some(rel)) => judder_io::load_document(&base.join(rel))?,
            (None, None) => ParamsDocument::default(),
        };
        let params_origin = match &file.params_file {
            Some(rel) => base.join(rel).display().to_string(),
            None => format!("{origin}: params"),
        };
        Ok(Self {
            file,
            params,
            file_sha256: hex(&Sha256::digest(text.as_bytes())),
            origin: origin.to_owned(),
            params_origin,
        })
    }

    /// The source recorded as [`Self::file`] (as JSON), [`Self::params`] and
    /// [`Self::file_sha256`]; `origin` names the record in errors.
    pub fn from_parts(
        definition: &serde_json::Value,
        params: ParamsDocument,
        file_sha256: &str,
        origin: &str,
    ) -> Result<Self, SweepError> {
        let file: SweepFile = judder_io::strict::from_object_str(&definition.to_string())
            .map_err(|e| SweepError::Invalid { origin: origin.to_owned(), message: e.to_string() })?;
        Ok(Self {
            file,
            params,
            file_sha256: file_sha256.to_owned(),
            origin: origin.to_owned(),
            params_origin: format!("{origin}: params"),
        })
    }

    /// The sweep file as resolved: the command-line overrides applied.
    pub fn file(&self) -> &SweepFile {
        &self.file
    }

    /// The file's parameter document, before any parameter axis.
    pub fn params(&self) -> &ParamsDocument {
        &self.params
    }

    /// SHA-256 of the sweep file's bytes, hex.
    pub fn file_sha256(&self) -> &str {
        &self.file_sha256
    }

    /// Resolves and validates the run: one sweep, or a study of one per
    /// parameter set.
    pub fn resolve(&self) -> Result<Run, SweepError> {
        let def = self.definition()?;
        if self.file.vary.is_none() {
            return Ok(Run::Sweep(Box::new(def)));
        }
        crate::study::resolve_study(
            self.file.clone(),
            &self.file_sha256,
            &self.origin,
            def,
            self.params.clone(),
        )
        .map(|study| Run::Study(Box::new(study)))
    }

    /// The definition of the file, ignoring `vary`.
    fn definition(&self) -> Result<SweepDefinition, SweepError> {
        resolve_definition(&self.file, &self.params, &self.file_sha256, &self.origin, &self.params_origin)
    }
}

fn read_sweep_text(path: &Path) -> Result<String, SweepError> {
    let bytes = judder_io::read_capped(path, MAX_SWEEP_FILE_BYTES).map_err(|e| match e {
        judder_io::IoError::Read { path, source } => SweepError::Read { path, source },
        other => SweepError::Io(other),
    })?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}

/// Reads and resolves a sweep file without parameter axes.
pub fn load_sweep(path: &Path) -> Result<SweepDefinition, SweepError> {
    let text = read_sweep_text(path)?;
    let base = path.parent().unwrap_or(Path::new("."));
    parse_sweep(&text, &path.display().to_string(), base)
}

/// The embedded paper sweep (`judder sweep` with no file).
pub fn paper_sweep() -> SweepDefinition {
    parse_sweep(PAPER_SWEEP, "built-in paper-fig6.json", Path::new("."))
        .expect("the embedded paper sweep is valid")
}

/// Parses and resolves sweep-file text without parameter axes (a file with
/// `vary` is a study: [`parse_run`]); `origin` names it in errors and
/// `base` is the directory `params_file` is relative to.
pub fn parse_sweep(text: &str, origin: &str, base: &Path) -> Result<SweepDefinition, SweepError> {
    let (file, def, _) = parse_file(text, origin, base)?;
    if file.vary.is_some() {
        return Err(SweepError::Invalid {
            origin: origin.to_owned(),
            message: "this file varies parameters (`vary`): it is a study, not a single sweep".into(),
        });
    }
    Ok(def)
}

fn parse_file(
    text: &str,
    origin: &str,
    base: &Path,
) -> Result<(SweepFile, SweepDefinition, ParamsDocument), SweepError> {
    parse_file_with(text, origin, base, &Overrides::default())
}

/// The sweep file (with `overrides` applied), its definition (ignoring
/// `vary`) and its parameter document (inline, from its params_file, or
/// empty).
fn parse_file_with(
    text: &str,
    origin: &str,
    base: &Path,
    overrides: &Overrides,
) -> Result<(SweepFile, SweepDefinition, ParamsDocument), SweepError> {
    let source = RunSource::parse(text, origin, base, overrides)?;
    let def = source.definition()?;
    Ok((source.file, def, source.params))
}

/// Validates a sweep file with its parameter document `doc` into a
/// definition (ignoring `vary`).
fn resolve_definition(
    file: &SweepFile,
    doc: &ParamsDocument,
    file_sha256: &str,
    origin: &str,
    params_origin: &str,
) -> Result<SweepDefinition, SweepError> {
    let invalid = |message: String| SweepError::Invalid { origin: origin.to_owned(), message };
    let params = doc
        .resolve()
        .map_err(|source| judder_io::IoError::Param { origin: params_origin.to_owned(), source })?;
    if file.name.is_empty()
        || file.name.contains(['/', '\\'])
        || file.name == "."
        || file.name == ".."
        || file.name.chars().any(char::is_control)
        || file.name.chars().count() > MAX_NAME_CHARS
    {
        return Err(invalid(format!(
            "`name` must be a plain directory name of at most {MAX_NAME_CHARS} characters, got {:?}",
            file.name
        )));
    }
    let speeds = expand_speeds(&file.speed_hz).map_err(invalid)?;
    let h = file.hot_spots;
    if h.from < 1 {
        return Err(invalid(format!("hot_spots.from must be at least 1, got {}", h.from)));
    }
    if h.to < h.from {
        return Err(invalid(format!("hot_spots range is reversed or empty: from {} to {}", h.from, h.to)));
    }
    if h.to > MAX_HOT_SPOTS {
        return Err(invalid(format!("hot_spots.to = {} is beyond {MAX_HOT_SPOTS}", h.to)));
    }
    let hot_spots: Vec<u32> = (h.from as u32..=h.to as u32).collect();
    match file.rates {
        RatesSpec::Fixed { alpha, beta } => {
            ThermalRates { alpha, beta }.validate().map_err(|e| invalid(format!("rates: {e}")))?;
        }
        RatesSpec::Thermal { braking_time_s, refine } => {
            if !(braking_time_s.is_finite() && braking_time_s > 0.0 && braking_time_s <= MAX_BRAKING_TIME_S) {
                return Err(invalid(format!(
                    "rates.braking_time_s must be positive and at most {MAX_BRAKING_TIME_S} s (a long \
                     mountain descent), got {braking_time_s}"
                )));
            }
            if !(1..=MAX_REFINE).contains(&refine) {
                return Err(invalid(format!("rates.refine must be from 1 to {MAX_REFINE}, got {refine}")));
            }
        }
    }
    let r = file.region;
    Region::new(r.sigma_min, r.sigma_max, 0.0, 1.0).map_err(|e| invalid(format!("region: {e}")))?;
    if !(r.sigma_min < 0.0 && r.sigma_max > 0.0 && r.sigma_min >= -MAX_SIGMA && r.sigma_max <= MAX_SIGMA) {
        return Err(invalid(format!(
            "region must reach from σ < 0 to σ > 0 within ±{MAX_SIGMA} (the verdict needs both sides of \
             σ = 0), got [{}, {}]",
            r.sigma_min, r.sigma_max
        )));
    }
    let threshold = file.threshold_growth_per_s.unwrap_or(0.0);
    if !(threshold.is_finite() && (0.0..=MAX_THRESHOLD_PER_S).contains(&threshold)) {
        return Err(invalid(format!(
            "threshold_growth_per_s must be from 0 to {MAX_THRESHOLD_PER_S} 1/s, got {threshold}"
        )));
    }
    let vehicle = file.vehicle.map(|v| v.0).or(doc.vehicle());
    if let Some(v) = vehicle {
        v.validate().map_err(|e| invalid(e.to_string()))?;
    }
    let def = SweepDefinition {
        threshold_growth_per_s: threshold,
        vehicle,
        sensitivity: file.sensitivity.unwrap_or(false),
        name: file.name.clone(),
        file_sha256: file_sha256.to_owned(),
        params,
        speeds,
        hot_spots,
        rates: file.rates,
        sigma_range: (r.sigma_min, r.sigma_max),
        file: file.clone(),
    };
    Ok(def)
}

/// Applies command-line overrides to a parsed sweep file: the parameter
/// file first (inline, so the file records what ran), then each setting.
fn apply_overrides(file: &mut SweepFile, base: &Path, overrides: &Overrides) -> Result<(), SweepError> {
    if overrides.sensitivity {
        file.sensitivity = Some(true);
    }
    if overrides.params_file.is_none() && overrides.settings.is_empty() {
        return Ok(());
    }
    let mut doc = match (&overrides.params_file, &file.params, &file.params_file) {
        (Some(path), _, _) => judder_io::load_document(path)?,
        (None, Some(doc), _) => doc.clone(),
        (None, None, Some(rel)) => judder_io::load_document(&base.join(rel))?,
        (None, None, None) => ParamsDocument::default(),
    };
    for setting in &overrides.settings {
        let key = setting.key;
        if key.group() == judder_model::Group::Rates {
            let RatesSpec::Fixed { mut alpha, mut beta } = file.rates else {
                return Err(SweepError::Invalid {
                    origin: String::new(),
                    message: format!(
                        "--set {}: the sweep takes α, β from the thermal model; set thermal.* instead",
                        key.info().key
                    ),
                });
            };
            let mut rates = ThermalRates { alpha, beta };
            key.set_rate(&mut rates, setting.value)
                .map_err(|e| SweepError::Invalid { origin: String::new(), message: format!("--set: {e}") })?;
            (alpha, beta) = (rates.alpha, rates.beta);
            file.rates = RatesSpec::Fixed { alpha, beta };
        } else {
            doc.set(key, setting.value);
        }
    }
    file.params = Some(doc);
    file.params_file = None;
    Ok(())
}

/// Rounds a grid speed to 1e-9 Hz so that `from + i·step` prints as the user
/// wrote it (41.39, not 41.390000000000001) and equals `--speed-hz 41.39`.
fn snap(speed: f64) -> f64 {
    (speed * 1e9).round() / 1e9
}

fn expand_speeds(axis: &SpeedAxis) -> Result<SpeedGrid, String> {
    let (lo, hi) = SPEED_RANGE_HZ;
    let in_range = |key: &str, v: f64| {
        if v.is_finite() && (lo..=hi).contains(&v) {
            Ok(())
        } else {
            Err(format!("speed_hz.{key} must be a rotation speed from {lo} to {hi} Hz, got {v}"))
        }
    };
    let grid = match *axis {
        SpeedAxis::Range { from, to, step } => {
            in_range("from", from)?;
            in_range("to", to)?;
            if !(step.is_finite() && step >= MIN_SPEED_STEP_HZ) {
                return Err(format!("speed_hz.step must be at least {MIN_SPEED_STEP_HZ} Hz, got {step}"));
            }
            if to < from {
                return Err(format!("speed_hz range is reversed: from {from} to {to}"));
            }
            // At most (1e3 − 1e-3)/1e-6 ≈ 1e9 intervals: fits every integer type.
            let intervals = ((to - from) / step * (1.0 + 1e-12)).floor() as u64;
            let count = intervals + 1;
            if count > MAX_SPEEDS {
                return Err(format!("speed_hz range has {count} speeds, more than {MAX_SPEEDS}"));
            }
            SpeedGrid::Range { from, step, count: count as usize }
        }
        SpeedAxis::Values { ref values } => {
            if values.is_empty() {
                return Err("speed_hz.values is empty".into());
            }
            for &v in values {
                in_range("values", v)?;
            }
            if values.windows(2).any(|w| w[1] <= w[0]) {
                return Err("speed_hz.values must be strictly increasing".into());
            }
            SpeedGrid::Values(values.clone())
        }
    };
    Ok(grid)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<SweepDefinition, SweepError> {
        parse_sweep(text, "test.json", Path::new("."))
    }

    #[test]
    fn paper_sweep_grid() {
        let def = paper_sweep();
        assert_eq!(def.name, "paper-fig6");
        assert_eq!(def.speeds.len(), 9001);
        assert_eq!(def.speeds.at(0), 10.0);
        assert_eq!(def.speeds.at(3139), 41.39);
        assert_eq!(def.speeds.at(9000), 100.0);
        assert_eq!(def.speeds.count_at_or_below(41.39), 3140);
        assert_eq!(def.hot_spots, (1..=30).collect::<Vec<_>>());
        assert_eq!(def.cells(), 270_030);
        assert_eq!(def.params, Params::paper());
        assert_eq!(def.sigma_range, DEFAULT_SIGMA_RANGE);
    }

    #[test]
    fn minimal_file_and_value_list() {
        let def =
            parse(r#"{"speed_hz": {"values": [20, 41.39]}, "hot_spots": {"from": 9, "to": 11}}"#).unwrap();
        assert_eq!(def.speeds.iter().collect::<Vec<_>>(), vec![20.0, 41.39]);
        assert_eq!(def.hot_spots, vec![9, 10, 11]);
        assert_eq!(def.rates, RatesSpec::Fixed { alpha: 1.0, beta: 1.0 });
    }

    #[test]
    fn inline_params_and_rates() {
        let def = parse(
            r#"{"name": "asym", "params": {"mechanical": {"ci": 80}}, "speed_hz": {"from": 30, "to": 31, "step": 0.5},
                "hot_spots": {"from": 1, "to": 2}, "rates": {"mode": "thermal"}, "region": {"sigma_max": 0.2}}"#,
        )
        .unwrap();
        assert_eq!(def.params.mechanical.ci, 80.0);
        assert_eq!(def.speeds.iter().collect::<Vec<_>>(), vec![30.0, 30.5, 31.0]);
        assert_eq!(def.rates, RatesSpec::Thermal { braking_time_s: 10.0, refine: 4 });
        assert_eq!(def.sigma_range, (-0.5, 0.2));
    }

    #[test]
    fn bad_files_are_named_errors() {
        for (text, needle) in [
            ("{", "test.json"),
            (r#"{"hot_spots": {"from": 1, "to": 3}}"#, "speed_hz"),
            (r#"{"speed_hz": {"from": 10, "to": 20, "step": 1}}"#, "hot_spots"),
            (r#"{"speed_hz": {"from": 10, "to": 20, "step": 0}, "hot_spots": {"from": 1, "to": 3}}"#, "step"),
            (
                r#"{"speed_hz": {"from": 10, "to": 20, "step": 1e-300}, "hot_spots": {"from": 1, "to": 3}}"#,
                "step",
            ),
            (
                r#"{"speed_hz": {"from": 1e300, "to": 1e300, "step": 1}, "hot_spots": {"from": 1, "to": 1}}"#,
                "from 0.001 to 1000 Hz",
            ),
            (
                r#"{"speed_hz": {"from": 1, "to": 2251799813685249, "step": 1}, "hot_spots": {"from": 1, "to": 8192}}"#,
                "speed_hz.to",
            ),
            (
                r#"{"speed_hz": {"from": 1, "to": 2, "stpe": 1}, "hot_spots": {"from": 1, "to": 1}}"#,
                "unknown key `stpe`",
            ),
            (r#"{"speed_hz": {"from": 1, "to": 2}, "hot_spots": {"from": 1, "to": 1}}"#, "from, to and step"),
            (r#"{"speed_hz": [1, 2, 3], "hot_spots": {"from": 1, "to": 1}}"#, "speed_hz as"),
            (r#"{"speed_hz": {"values": [3]}, "hot_spots": [1, 2]}"#, "hot_spots as"),
            (r#"{"speed_hz": {"values": [3]}, "hot_spots": {"from": 1.5, "to": 2}}"#, "whole number"),
            (
                r#"{"speed_hz": {"values": [3]}, "hot_spots": {"from": 1, "to": 2}, "region": []}"#,
                "expected an object",
            ),
            (
                r#"{"speed_hz": {"values": [3]}, "hot_spots": {"from": 1, "to": 2}, "rates": ["fixed"]}"#,
                "expected an object",
            ),
            (
                r#"{"speed_hz": {"values": [3]}, "hot_spots": {"from": 1, "to": 2}, "params": {"mechanical": [1, 2]}}"#,
                "object",
            ),
            (
                r#"{"speed_hz": {"values": [3]}, "hot_spots": {"from": 1, "to": 2}, "params": {"mechanical": {"m1": 1, "m1": 2}}}"#,
                "twice",
            ),
            (
                r#"{"name": "a", "name": "b", "speed_hz": {"values": [3]}, "hot_spots": {"from": 1, "to": 2}}"#,
                "duplicate field",
            ),
            (r#"[1, 2]"#, "expected an object"),
            (
                r#"{"speed_hz": {"values": [3]}, "hot_spots": {"from": 1, "to": 2}, "rates": {"mode": "thermal", "braking_time_s": 671572}}"#,
                "braking_time_s",
            ),
            (
                r#"{"speed_hz": {"values": [3]}, "hot_spots": {"from": 1, "to": 2}, "region": {"sigma_min": 0.1}}"#,
                "region",
            ),
            (
                r#"{"speed_hz": {"from": 10, "to": 20, "step": -1}, "hot_spots": {"from": 1, "to": 3}}"#,
                "step",
            ),
            (
                r#"{"speed_hz": {"from": 20, "to": 10, "step": 1}, "hot_spots": {"from": 1, "to": 3}}"#,
                "reversed",
            ),
            (
                r#"{"speed_hz": {"from": 0, "to": 10, "step": 1}, "hot_spots": {"from": 1, "to": 3}}"#,
                "rotation speed",
            ),
            (r#"{"speed_hz": {"values": []}, "hot_spots": {"from": 1, "to": 3}}"#, "empty"),
            (r#"{"speed_hz": {"values": [3, 2]}, "hot_spots": {"from": 1, "to": 3}}"#, "increasing"),
            (r#"{"speed_hz": {"values": [3]}, "hot_spots": {"from": 0, "to": 3}}"#, "at least 1"),
            (r#"{"speed_hz": {"values": [3]}, "hot_spots": {"from": 5, "to": 3}}"#, "reversed"),
            (
                r#"{"speed_hz": {"values": [3]}, "hot_spots": {"from": 1, "to": 3}, "speed": 1}"#,
                "unknown field",
            ),
            (
                r#"{"speed_hz": {"values": [3]}, "hot_spots": {"from": 1, "to": 3}, "rates": {"mode": "magic"}}"#,
                "magic",
            ),
            (
                r#"{"speed_hz": {"values": [3]}, "hot_spots": {"from": 1, "to": 3}, "rates": {"mode": "fixed", "beta": -1}}"#,
                "beta",
            ),
            (
                r#"{"speed_hz": {"values": [3]}, "hot_spots": {"from": 1, "to": 3}, "region": {"sigma_min": 1}}"#,
                "region",
            ),
            (
                r#"{"speed_hz": {"values": [3]}, "hot_spots": {"from": 1, "to": 3}, "params": {"mechanical": {"m1": -1}}}"#,
                "m1",
            ),
            (
                r#"{"speed_hz": {"values": [3]}, "hot_spots": {"from": 1, "to": 3}, "params_file": "/no/such.json"}"#,
                "cannot read",
            ),
            (r#"{"name": "../x", "speed_hz": {"values": [3]}, "hot_spots": {"from": 1, "to": 3}}"#, "name"),
        ] {
            let err = parse(text).expect_err(text).to_string();
            assert!(err.contains(needle), "{text}: {err}");
        }
    }

    #[test]
    fn params_file_is_relative_to_the_sweep_file() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("p.json"), r#"{"mechanical": {"ko": 5e6}}"#).unwrap();
        let sweep = dir.path().join("s.json");
        std::fs::write(
            &sweep,
            r#"{"params_file": "p.json", "speed_hz": {"values": [40]}, "hot_spots": {"from": 1, "to": 1}}"#,
        )
        .unwrap();
        assert_eq!(load_sweep(&sweep).unwrap().params.mechanical.ko, 5e6);
    }
}
