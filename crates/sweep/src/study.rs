//! Parameter studies: a sweep file with parameter axes (`vary`), the
//! cartesian product of the axes, each parameter set a full stability map.
//!
//! ```json
//! "vary": [
//!   {"param": "mechanical.ki", "values": [5e6, 6.62e6, 8e6]},
//!   {"param": ["mechanical.ci", "mechanical.co"], "from": 20, "to": 100, "steps": 5, "scale": "log"},
//!   {"param": "rates.alpha", "values": [1.0, 1.00001]}
//! ]
//! ```
//! An axis is a list of values or a range of `steps` ≥ 2 points (linear or
//! log); an axis naming several parameters moves them together. Any
//! mechanical or thermal parameter of the registry can be varied, plus
//! `rates.alpha` and `rates.beta` in the fixed-rates mode; `thermal.*` act
//! through α, β and are refused unless the sweep is in the thermal-rates
//! mode. Every set is validated before anything runs; an invalid one is
//! refused naming the set and the rule.

use std::path::Path;

use judder_io::ParamsDocument;
use judder_model::{Group, ParamKey, ThermalRates};
use serde::{Deserialize, Serialize};

use crate::spec::{KeyedObject, SweepFile};
use crate::{RatesSpec, SweepDefinition, SweepError};

/// Most parameter sets of one study.
pub const MAX_SETS: usize = 10_000;
/// Most points of a range axis.
pub const MAX_AXIS_POINTS: u32 = 1000;

/// The spacing of a range axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Scale {
    /// Equal differences.
    Linear,
    /// Equal ratios (both ends positive).
    Log,
}

/// One parameter axis as written in a sweep file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AxisSpec {
    /// The parameter key, or several moved together.
    pub param: ParamList,
    /// The values, SI units (a list axis).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub values: Option<Vec<f64>>,
    /// First value of a range axis.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub from: Option<f64>,
    /// Last value of a range axis.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub to: Option<f64>,
    /// Points of a range axis, ≥ 2.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub steps: Option<u32>,
    /// Spacing of a range axis (linear by default).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub scale: Option<Scale>,
}

/// One key or several.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ParamList {
    /// One parameter.
    One(String),
    /// Several parameters moved together.
    Many(Vec<String>),
}

impl ParamList {
    fn keys(&self) -> Vec<&str> {
        match self {
            ParamList::One(k) => vec![k.as_str()],
            ParamList::Many(ks) => ks.iter().map(String::as_str).collect(),
        }
    }
}

impl<'de> Deserialize<'de> for AxisSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = AxisSpec;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str(
                    "an axis {\"param\": KEY or [KEYS], \"values\": [...]} or {\"param\": ..., \"from\": A, \
                     \"to\": B, \"steps\": N, \"scale\": \"linear\"|\"log\"}",
                )
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<AxisSpec, A::Error> {
                let object = KeyedObject {
                    what: "a vary axis",
                    known: &["param", "values", "from", "to", "steps", "scale"],
                };
                let mut seen = Vec::new();
                let mut axis = AxisSpec {
                    param: ParamList::Many(Vec::new()),
                    values: None,
                    from: None,
                    to: None,
                    steps: None,
                    scale: None,
                };
                let mut param = None;
                while let Some(key) = map.next_key::<String>()? {
                    object.key(&key, &mut seen)?;
                    match key.as_str() {
                        "param" => param = Some(map.next_value::<ParamList>()?),
                        "values" => axis.values = Some(map.next_value()?),
                        "from" => axis.from = Some(map.next_value()?),
                        "to" => axis.to = Some(map.next_value()?),
                        "steps" => axis.steps = Some(map.next_value()?),
                        _ => axis.scale = Some(map.next_value()?),
                    }
                }
                axis.param = param.ok_or_else(|| serde::de::Error::custom("a vary axis needs `param`"))?;
                Ok(axis)
            }
        }
        d.deserialize_map(V)
    }
}

/// A resolved axis: the parameters it moves and their values.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Axis {
    /// Registry keys moved together.
    pub params: Vec<&'static str>,
    /// The values, SI units.
    pub values: Vec<f64>,
    #[serde(skip)]
    keys: Vec<ParamKey>,
}

impl Axis {
    /// The parameters it moves.
    pub fn keys(&self) -> &[ParamKey] {
        &self.keys
    }

    /// A name for tables: the first key, `+` the others.
    pub fn label(&self) -> String {
        self.params.join("+")
    }
}

/// One parameter set of a study.
#[derive(Debug, Clone, PartialEq)]
pub struct StudySet {
    /// Index in the study, from 0 (the last axis varies fastest).
    pub index: usize,
    /// The value of each axis.
    pub values: Vec<f64>,
    /// The sweep of this set: the study's grid with the set's parameters.
    pub def: SweepDefinition,
    /// Its standalone sweep file (`sets/NNNN/sweep.json`): running it alone
    /// writes the same roots.csv and bands.json.
    pub sweep_file_text: String,
}

/// A study ready to run: every set validated.
#[derive(Debug, Clone, PartialEq)]
pub struct Study {
    name: String,
    file: SweepFile,
    file_sha256: String,
    axes: Vec<Axis>,
    sets: Vec<StudySet>,
}

impl Study {
    /// Name (the default output directory name).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The study file as given.
    pub fn file(&self) -> &SweepFile {
        &self.file
    }

    /// SHA-256 of the study file's bytes, hex.
    pub fn file_sha256(&self) -> &str {
        &self.file_sha256
    }

    /// The axes, in file order.
    pub fn axes(&self) -> &[Axis] {
        &self.axes
    }

    /// Every set, by index.
    pub fn sets(&self) -> &[StudySet] {
        &self.sets
    }

    /// Cells over all sets.
    pub fn cells(&self) -> u64 {
        self.sets.iter().map(|s| s.def.cells()).sum()
    }

    /// Directory of set `index` relative to the study's directory.
    pub fn set_dir(index: usize) -> String {
        format!("sets/{index:04}")
    }
}

/// Significant digits of the interior values of a range axis: enough for
/// any design study, few enough that a log range from 20 to 160 in 4 steps
/// reads 20, 40, 80, 160 rather than 39.99999999999998.
const RANGE_DIGITS: usize = 12;

/// The values of a range axis: the ends as given, interior values rounded
/// to [`RANGE_DIGITS`] significant digits.
fn range_values(from: f64, to: f64, steps: u32, scale: Scale) -> Vec<f64> {
    let last = steps - 1;
    let rounded = |x: f64| format!("{x:.*e}", RANGE_DIGITS - 1).parse().unwrap_or(x);
    (0..steps)
        .map(|k| {
            let t = f64::from(k) / f64::from(last);
            match (k, scale) {
                (0, _) => from,
                (k, _) if k == last => to,
                (_, Scale::Linear) => rounded(from + (to - from) * t),
                (_, Scale::Log) => rounded((from.ln() + (to.ln() - from.ln()) * t).exp()),
            }
        })
        .collect()
}

/// Resolves one axis; `at` names it in errors (`vary[1] (mechanical.ci)`).
fn resolve_axis(spec: &AxisSpec, index: usize, rates: RatesSpec) -> Result<Axis, String> {
    let names = spec.param.keys();
    let at = format!("vary[{index}] ({})", names.join(", "));
    if names.is_empty() {
        return Err(format!("{at}: `param` names no parameter"));
    }
    let mut keys = Vec::with_capacity(names.len());
    for name in &names {
        let key = ParamKey::parse(name).map_err(|e| format!("{at}: {e}"))?;
        if keys.contains(&key) {
            return Err(format!("{at}: `{name}` is named twice"));
        }
        match (key.group(), rates) {
            (Group::Rates, RatesSpec::Thermal { .. }) => {
                return Err(format!(
                    "{at}: `{name}` is a fixed rate, but the sweep takes α, β from the thermal model \
                     (\"rates\": {{\"mode\": \"thermal\"}}); vary thermal.* instead"
                ));
            }
            (Group::Thermal, RatesSpec::Fixed { .. }) => {
                return Err(format!(
                    "{at}: `{name}` acts only through α, β of the thermal model; set \"rates\": \
                     {{\"mode\": \"thermal\"}} to vary it, or vary rates.alpha, rates.beta"
                ));
            }
            _ => {}
        }
        keys.push(key);
    }
    let values = match (&spec.values, spec.from, spec.to, spec.steps) {
        (Some(values), None, None, None) => {
            if spec.scale.is_some() {
                return Err(format!("{at}: `scale` belongs to a range (from, to, steps), not a list"));
            }
            if values.is_empty() {
                return Err(format!("{at}: `values` is empty"));
            }
            if let Some(v) = values.iter().find(|v| !v.is_finite()) {
                return Err(format!("{at}: values must be finite numbers, got {v}"));
            }
            values.clone()
        }
        (None, Some(from), Some(to), Some(steps)) => {
            if !(from.is_finite() && to.is_finite()) {
                return Err(format!("{at}: from and to must be finite numbers"));
            }
            if !(2..=MAX_AXIS_POINTS).contains(&steps) {
                return Err(format!("{at}: steps must be from 2 to {MAX_AXIS_POINTS}, got {steps}"));
            }
            let scale = spec.scale.unwrap_or(Scale::Linear);
            if scale == Scale::Log && !(from > 0.0 && to > 0.0) {
                return Err(format!("{at}: a log range needs both ends positive, got from {from} to {to}"));
            }
            range_values(from, to, steps, scale)
        }
        _ => return Err(format!("{at}: give `values` (a list), or `from`, `to` and `steps` (a range)")),
    };
    Ok(Axis { params: keys.iter().map(|k| k.info().key).collect(), values, keys })
}

/// Resolves a study from its parsed sweep file: the base definition (grid,
/// parameters, rates) checked as a sweep, then every set. `base_doc` is the
/// parameter document the file gives (inline or from its params_file).
pub(crate) fn resolve_study(
    file: SweepFile,
    file_sha256: &str,
    origin: &str,
    base: SweepDefinition,
    base_doc: ParamsDocument,
) -> Result<Study, SweepError> {
    let invalid = |message: String| SweepError::Invalid { origin: origin.to_owned(), message };
    let specs = file.vary.clone().unwrap_or_default();
    if specs.is_empty() {
        return Err(invalid("`vary` is empty: give at least one axis, or drop it for a single sweep".into()));
    }
    let axes: Vec<Axis> = specs
        .iter()
        .enumerate()
        .map(|(i, spec)| resolve_axis(spec, i, base.rates()))
        .collect::<Result<_, _>>()
        .map_err(invalid)?;
    for (i, a) in axes.iter().enumerate() {
        for (j, b) in axes.iter().enumerate().skip(i + 1) {
            if let Some(k) = a.keys.iter().find(|k| b.keys.contains(k)) {
                return Err(invalid(format!("`{}` is varied by both vary[{i}] and vary[{j}]", k.info().key)));
            }
        }
    }
    let count = axes
        .iter()
        .try_fold(1usize, |n, a| n.checked_mul(a.values.len()))
        .filter(|&n| n <= MAX_SETS)
        .ok_or_else(|| invalid(format!("the axes give more than {MAX_SETS} parameter sets")))?;
    let mut sets = Vec::with_capacity(count);
    for index in 0..count {
        // The last axis varies fastest.
        let mut rest = index;
        let mut values = vec![0.0; axes.len()];
        for (a, axis) in axes.iter().enumerate().rev() {
            values[a] = axis.values[rest % axis.values.len()];
            rest /= axis.values.len();
        }
        sets.push(resolve_set(&file, origin, &base, &base_doc, &axes, index, values).map_err(invalid)?);
    }
    Ok(Study { name: base.name().to_owned(), file_sha256: file_sha256.to_owned(), file, axes, sets })
}

fn resolve_set(
    file: &SweepFile,
    origin: &str,
    base: &SweepDefinition,
    base_doc: &ParamsDocument,
    axes: &[Axis],
    index: usize,
    values: Vec<f64>,
) -> Result<StudySet, String> {
    let described: Vec<String> = axes
        .iter()
        .zip(&values)
        .flat_map(|(axis, v)| axis.params.iter().map(move |p| format!("{p} = {v}")))
        .collect();
    let at = format!("set {index} ({})", described.join(", "));
    let mut doc = base_doc.clone();
    let mut rates = match base.rates() {
        RatesSpec::Fixed { alpha, beta } => ThermalRates { alpha, beta },
        RatesSpec::Thermal { .. } => ThermalRates::UNIT,
    };
    for (axis, &value) in axes.iter().zip(&values) {
        for &key in axis.keys() {
            key.check(value).map_err(|e| format!("{at}: {e}"))?;
            if key.group() == Group::Rates {
                key.set_rate(&mut rates, value).map_err(|e| format!("{at}: {e}"))?;
            } else {
                doc.set(key, value);
            }
        }
    }
    doc.resolve().map_err(|e| format!("{at}: {e}"))?;
    let rates_spec = match base.rates() {
        RatesSpec::Fixed { .. } => RatesSpec::Fixed { alpha: rates.alpha, beta: rates.beta },
        thermal => thermal,
    };
    let mut set_file = file.clone();
    set_file.vary = None;
    set_file.params_file = None;
    set_file.params = Some(doc);
    set_file.rates = rates_spec;
    set_file.name = format!("{}-{}", base.name(), Study::set_dir(index).replace('/', "-"));
    let mut text = serde_json::to_string_pretty(&set_file).expect("sweep files serialise");
    text.push('\n');
    let def = crate::spec::parse_sweep(&text, &format!("{origin}: {at}"), Path::new("."))
        .map_err(|e| format!("{at}: {e}"))?;
    Ok(StudySet { index, values, def, sweep_file_text: text })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn range_axes() {
        assert_eq!(range_values(1.0, 3.0, 3, Scale::Linear), vec![1.0, 2.0, 3.0]);
        let log = range_values(10.0, 1000.0, 3, Scale::Log);
        assert_eq!(log, vec![10.0, 100.0, 1000.0]);
        // Interior values are rounded to 12 significant digits: exact where
        // the decimal value is short, within 1e-12 relative otherwise.
        assert_eq!(range_values(20.0, 160.0, 4, Scale::Log), vec![20.0, 40.0, 80.0, 160.0]);
        assert_eq!(range_values(0.0, 0.3, 4, Scale::Linear), vec![0.0, 0.1, 0.2, 0.3]);
        let ki = range_values(3e6, 1.5e7, 7, Scale::Log);
        for (k, v) in ki.iter().enumerate() {
            let exact = 3e6 * 5f64.powf(k as f64 / 6.0);
            assert!((v - exact).abs() <= 5e-12 * exact, "{v} vs {exact}");
        }
    }
}
