//! `judder._native`: the Rust half of the Python module `judder`.
//!
//! Every function goes through the same library code as the CLI
//! (`judder-api`, `judder-sweep`, `judder-results`), so a result is the
//! command's `--json` document converted value by value (floats are the same
//! `f64`s, bit for bit). The Python package (`python/judder/__init__.py`)
//! adds the argument conversions, the result object and the data frames.
//!
//! Computations run with the GIL released. Bad input raises
//! `judder.JudderError` (a `ValueError`) with the CLI's one-line message, a
//! failure while running `RuntimeError`; a panic is caught and raised as
//! `RuntimeError`, never unwound into Python.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

use judder_api::{ApiError, ParamsInput, ParamsSource, RootsRequest, SimRequest, ThermalRequest};
use judder_det::Phasor;
use judder_results::{
    BANDS_JSON, BandsFile, ROOTS_CSV, RootRow, STUDY_CSV, STUDY_JSON, STUDY_RUN, SUMMARY_JSON, SWEEP_RUN,
    Summary,
};
use judder_sweep::{Cancel, Overrides, PAPER_SWEEP, Run, RunOptions, RunSource};
use pyo3::exceptions::{PyKeyError, PyRuntimeError, PyValueError};
use pyo3::intern;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyBytes, PyComplex, PyDict, PyFloat, PyList, PyString};

pyo3::create_exception!(
    judder,
    JudderError,
    PyValueError,
    "Bad input to judder: the one-line message the CLI prints after `judder: error:`."
);

/// Most worker threads a sweep accepts (the CLI's `--threads` limit).
const MAX_THREADS: usize = 1024;
/// How often the waiting thread of a sweep checks for Ctrl-C.
const POLL: Duration = Duration::from_millis(10);
/// Least time between two calls of a sweep's progress callback.
const PROGRESS_EVERY: Duration = Duration::from_millis(100);

/// An API error as a Python exception.
fn py_err(error: ApiError) -> PyErr {
    let message = error.message();
    match error {
        ApiError::Input(_) => JudderError::new_err(message),
        ApiError::Runtime(_) => PyRuntimeError::new_err(message),
    }
}

/// A results-file error (reading a directory): bad input, as for the CLI's
/// readers.
fn results_err(error: judder_results::ResultsError) -> PyErr {
    JudderError::new_err(judder_api::one_line(&error))
}

/// Runs `f` without the GIL, turning a panic into `RuntimeError`.
fn compute<T: Send>(py: Python<'_>, f: impl FnOnce() -> Result<T, ApiError> + Send) -> PyResult<T> {
    let outcome = py.detach(|| std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)));
    match outcome {
        Ok(result) => result.map_err(py_err),
        Err(panic) => Err(PyRuntimeError::new_err(format!("internal error: {}", panic_message(&*panic)))),
    }
}

fn panic_message(panic: &(dyn std::any::Any + Send)) -> String {
    match (panic.downcast_ref::<&str>(), panic.downcast_ref::<String>()) {
        (Some(s), _) => (*s).to_owned(),
        (_, Some(s)) => s.clone(),
        _ => "a panic".to_owned(),
    }
}

/// A JSON value as Python objects: objects as dicts (key order kept),
/// arrays as lists, numbers as int or float (the same f64), null as None.
fn to_py<'py>(py: Python<'py>, value: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    use serde_json::Value;
    Ok(match value {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        Value::Number(n) => match (n.as_i64(), n.as_u64(), n.as_f64()) {
            (Some(i), _, _) => i.into_pyobject(py)?.into_any(),
            (None, Some(u), _) => u.into_pyobject(py)?.into_any(),
            (None, None, Some(f)) => PyFloat::new(py, f).into_any(),
            _ => py.None().into_bound(py),
        },
        Value::String(s) => PyString::new(py, s).into_any(),
        Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(to_py(py, item)?)?;
            }
            list.into_any()
        }
        Value::Object(map) => {
            let dict = PyDict::new(py);
            for (k, v) in map {
                dict.set_item(k, to_py(py, v)?)?;
            }
            dict.into_any()
        }
    })
}

/// Any serialisable document as Python objects.
fn doc_to_py<'py, T: serde::Serialize>(py: Python<'py>, doc: &T) -> PyResult<Bound<'py, PyAny>> {
    let value = serde_json::to_value(doc).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    to_py(py, &value)
}

/// `params` (None, a path or a parameter document as a dict) and `set`
/// (None, a dict {key: value}, a list of "KEY=VALUE" or one such string) as
/// the library's parameter input.
fn params_input(
    py: Python<'_>,
    params: Option<&Bound<'_, PyAny>>,
    set: Option<&Bound<'_, PyAny>>,
) -> PyResult<ParamsInput> {
    let source = match params {
        None => ParamsSource::Paper,
        Some(p) if p.is_none() => ParamsSource::Paper,
        Some(p) if p.is_instance_of::<PyDict>() => {
            let text: String = py.import("json")?.call_method1("dumps", (p,))?.extract()?;
            ParamsSource::Json { text, origin: "params (dict)".to_owned() }
        }
        Some(p) => {
            let path: PathBuf = py.import("os")?.call_method1("fspath", (p,))?.extract()?;
            ParamsSource::File(path)
        }
    };
    let mut settings = Vec::new();
    let mut add = |text: &str| -> PyResult<()> {
        let setting =
            judder_io::parse_setting(text).map_err(|e| JudderError::new_err(judder_api::one_line(&e)))?;
        settings.push(setting);
        Ok(())
    };
    match set {
        None => {}
        Some(s) if s.is_none() => {}
        Some(s) if s.is_instance_of::<PyString>() => add(&s.extract::<String>()?)?,
        Some(s) if s.is_instance_of::<PyDict>() => {
            for (key, value) in s.cast::<PyDict>()?.iter() {
                let key: String = key.extract()?;
                let value: f64 = value.extract().map_err(|_| {
                    JudderError::new_err(format!("set[{key:?}]: the value must be a number (SI units)"))
                })?;
                // Rust's shortest round-trip text: the setting gets this very f64.
                add(&format!("{key}={value:?}"))?;
            }
        }
        Some(s) => {
            for item in s.try_iter()? {
                add(&item?.extract::<String>()?)?;
            }
        }
    }
    Ok(ParamsInput { source, settings })
}

/// A phasor (amplitude, phase in degrees) as a complex number.
fn phasor_complex(py: Python<'_>, phasor: Phasor) -> Bound<'_, PyComplex> {
    let phase = phasor.phase_deg.to_radians();
    PyComplex::from_doubles(py, phasor.amplitude * phase.cos(), phasor.amplitude * phase.sin())
}

/// The keys of a [`Root`] before the sensitivity fields, in the order of
/// its `to_dict()`.
const ROOT_KEYS: [&str; 7] = ["sigma", "im", "growth_per_s", "frequency_hz", "branch", "mode", "phasors"];
/// The keys of a [`Root`] of a call with `sensitivity=True`, after
/// [`ROOT_KEYS`] and before `certificate`: those of `judder roots
/// --sensitivity --json`.
const SENSITIVITY_KEYS: [&str; 3] = ["condition", "ill_conditioned", "sensitivity"];

/// The certificate of one strip, shared by the roots of one `judder.roots`
/// call.
#[derive(Debug, PartialEq)]
struct StripCertificate {
    /// The argument-principle count; None when no contour was integrated.
    count: Option<usize>,
    /// Whether, and why not, the count is certified and every root found.
    certificate: judder_det::Certificate,
}

/// One characteristic root of `judder.roots`, holding the solver's values:
/// Python objects are built only when a field is read.
///
/// Attributes: `sigma`, `im` (s = σ + i·Im, dimensionless: time scaled by
/// ω = 2πf), `growth_per_s` (σ·ω, 1/s), `frequency_hz` (Im·f, Hz), `branch`
/// ("anti-phase", "in-phase", "mechanical", "unlabelled"), `mode` (dict
/// x1, x2, x3, u_i, u_o → complex, x1 = 1), `phasors` (the same as
/// {"amplitude": dimensionless, "phase_deg": degrees}, as `judder roots
/// --json`'s "mode"), `certificate` (dict of the strip: certified, count,
/// status, reason), and with `sensitivity=True` `condition`,
/// `ill_conditioned`, `sensitivity` (None otherwise).
///
/// Also a read-only mapping of the same keys (`r["sigma"]`, `keys()`,
/// `items()`, `get()`); `to_dict()` is the plain dict.
#[pyclass(frozen, mapping, name = "Root", module = "judder")]
struct Root {
    /// The root as the solver returned it.
    root: judder_det::StripRoot,
    /// The strip's certificate (one per call).
    certificate: Arc<StripCertificate>,
    /// With `sensitivity=True`: the root's `condition`, `ill_conditioned`
    /// and `sensitivity` of the JSON document, in [`SENSITIVITY_KEYS`] order.
    sensitivity: Option<Box<[serde_json::Value; 3]>>,
}

impl Root {
    /// The record's keys, in `to_dict()` order.
    fn key_names(&self) -> impl Iterator<Item = &'static str> {
        let sensitivity: &[&'static str] = if self.sensitivity.is_some() { &SENSITIVITY_KEYS } else { &[] };
        ROOT_KEYS.into_iter().chain(sensitivity.iter().copied()).chain(["certificate"])
    }

    /// The value of `key`, None for a key the record does not have.
    fn item<'py>(&self, py: Python<'py>, key: &str) -> PyResult<Option<Bound<'py, PyAny>>> {
        let value = match key {
            "sigma" => PyFloat::new(py, self.root.s.re).into_any(),
            "im" => PyFloat::new(py, self.root.s.im).into_any(),
            "growth_per_s" => PyFloat::new(py, self.root.growth_per_s).into_any(),
            "frequency_hz" => PyFloat::new(py, self.root.frequency_hz).into_any(),
            "branch" => PyString::new(py, self.root.branch.name()).into_any(),
            "mode" => self.mode(py)?.into_any(),
            "phasors" => self.phasors(py)?.into_any(),
            "certificate" => self.certificate(py)?.into_any(),
            _ => match (&self.sensitivity, SENSITIVITY_KEYS.iter().position(|k| *k == key)) {
                (Some(fields), Some(index)) => to_py(py, &fields[index])?,
                _ => return Ok(None),
            },
        };
        Ok(Some(value))
    }

    /// The value of `key` (any object), None for a key the record does not have.
    fn lookup<'py>(&self, py: Python<'py>, key: &Bound<'py, PyAny>) -> PyResult<Option<Bound<'py, PyAny>>> {
        match key.cast::<PyString>() {
            Ok(name) => self.item(py, &name.to_cow()?),
            Err(_) => Ok(None),
        }
    }

    /// The five phasors of the mode with their names.
    fn named_phasors<'py>(&self, py: Python<'py>) -> [(&Bound<'py, PyString>, Phasor); 5] {
        let m = &self.root.mode;
        [
            (intern!(py, "x1"), m.x1()),
            (intern!(py, "x2"), m.x2()),
            (intern!(py, "x3"), m.x3()),
            (intern!(py, "u_i"), m.u_i()),
            (intern!(py, "u_o"), m.u_o()),
        ]
    }

    /// A sensitivity field as Python objects; None without `sensitivity=True`.
    fn sensitivity_field<'py>(&self, py: Python<'py>, index: usize) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.sensitivity.as_ref().map(|fields| to_py(py, &fields[index])).transpose()
    }
}

#[pymethods]
impl Root {
    /// σ = Re s, dimensionless (growth rate over ω = 2πf).
    #[getter]
    fn sigma(&self) -> f64 {
        self.root.s.re
    }

    /// Im s, dimensionless (vibration frequency over the rotation speed).
    #[getter]
    fn im(&self) -> f64 {
        self.root.s.im
    }

    /// Growth rate σ·ω, 1/s (positive: unstable).
    #[getter]
    fn growth_per_s(&self) -> f64 {
        self.root.growth_per_s
    }

    /// Vibration (judder) frequency Im s · f, Hz.
    #[getter]
    fn frequency_hz(&self) -> f64 {
        self.root.frequency_hz
    }

    /// "anti-phase", "in-phase", "mechanical" or "unlabelled".
    #[getter]
    fn branch(&self) -> &'static str {
        self.root.branch.name()
    }

    /// The complex mode: x1, x2, x3, u_i, u_o → complex (x1 = 1), a new dict per read.
    #[getter]
    fn mode<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let mode = PyDict::new(py);
        for (name, phasor) in self.named_phasors(py) {
            mode.set_item(name, phasor_complex(py, phasor))?;
        }
        Ok(mode)
    }

    /// The mode as `judder roots --json` prints it: x1, … → {"amplitude"
    /// (relative to |x1|, dimensionless), "phase_deg" (relative to x1,
    /// degrees)}, a new dict per read.
    #[getter]
    fn phasors<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let table = PyDict::new(py);
        for (name, phasor) in self.named_phasors(py) {
            let entry = PyDict::new(py);
            entry.set_item(intern!(py, "amplitude"), phasor.amplitude)?;
            entry.set_item(intern!(py, "phase_deg"), phasor.phase_deg)?;
            table.set_item(name, entry)?;
        }
        Ok(table)
    }

    /// The strip's certificate: {"certified": bool, "count": int or None,
    /// "status": str, "reason": str}, a new dict per read.
    #[getter]
    fn certificate<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let strip = &*self.certificate;
        let dict = PyDict::new(py);
        dict.set_item(intern!(py, "certified"), strip.certificate.is_certified())?;
        dict.set_item(intern!(py, "count"), strip.count)?;
        dict.set_item(intern!(py, "status"), strip.certificate.status())?;
        dict.set_item(intern!(py, "reason"), strip.certificate.reason())?;
        Ok(dict)
    }

    /// With `sensitivity=True`: the root's condition figure (≥ 1,
    /// dimensionless), as `judder roots --sensitivity --json`; else None.
    #[getter]
    fn condition<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.sensitivity_field(py, 0)
    }

    /// With `sensitivity=True`: whether the root is ill-conditioned (nearly
    /// double: no sensitivities); else None.
    #[getter]
    fn ill_conditioned<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.sensitivity_field(py, 1)
    }

    /// With `sensitivity=True`: ds/dθ per parameter, ranked, as `judder
    /// roots --sensitivity --json` (empty when ill-conditioned); else None.
    #[getter]
    fn sensitivity<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.sensitivity_field(py, 2)
    }

    fn __getitem__<'py>(&self, py: Python<'py>, key: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        self.lookup(py, key)?.ok_or_else(|| PyKeyError::new_err(key.clone().unbind()))
    }

    fn __len__(&self) -> usize {
        self.key_names().count()
    }

    fn __contains__(&self, key: &Bound<'_, PyAny>) -> PyResult<bool> {
        Ok(match key.cast::<PyString>() {
            Ok(name) => {
                let name = name.to_cow()?;
                self.key_names().any(|k| k == name)
            }
            Err(_) => false,
        })
    }

    fn __iter__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        Ok(self.keys(py)?.as_any().try_iter()?.into_any())
    }

    /// The keys, in `to_dict()` order.
    fn keys<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        PyList::new(py, self.key_names())
    }

    /// The values, in `keys()` order.
    fn values<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let values = PyList::empty(py);
        for key in self.key_names() {
            values.append(self.item(py, key)?)?;
        }
        Ok(values)
    }

    /// (key, value) pairs, in `keys()` order.
    fn items<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let items = PyList::empty(py);
        for key in self.key_names() {
            items.append((key, self.item(py, key)?))?;
        }
        Ok(items)
    }

    /// The value of `key`, else `default`.
    #[pyo3(signature = (key, default=None))]
    fn get<'py>(
        &self,
        py: Python<'py>,
        key: &Bound<'py, PyAny>,
        default: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Option<Bound<'py, PyAny>>> {
        Ok(self.lookup(py, key)?.or(default))
    }

    /// The record as a plain dict: sigma, im, growth_per_s, frequency_hz,
    /// branch, mode, phasors, (condition, ill_conditioned, sensitivity,)
    /// certificate.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        for key in self.key_names() {
            dict.set_item(key, self.item(py, key)?)?;
        }
        Ok(dict)
    }

    /// Equal to another `Root` of the same values (and certificate), or to a
    /// mapping equal to its `to_dict()`.
    fn __eq__<'py>(&self, py: Python<'py>, other: &Bound<'py, PyAny>) -> PyResult<Py<PyAny>> {
        if let Ok(other) = other.cast::<Root>() {
            let other = other.get();
            let same = self.root == other.root
                && self.certificate == other.certificate
                && self.sensitivity == other.sensitivity;
            return Ok(PyBool::new(py, same).to_owned().into_any().unbind());
        }
        if other.is_instance_of::<PyDict>() {
            let same = self.to_dict(py)?.as_any().eq(other)?;
            return Ok(PyBool::new(py, same).to_owned().into_any().unbind());
        }
        Ok(py.NotImplemented())
    }

    fn __repr__(&self) -> String {
        let r = &self.root;
        format!(
            "judder.Root(sigma={:?}, im={:?}, growth_per_s={:?}, frequency_hz={:?}, branch={:?})",
            r.s.re,
            r.s.im,
            r.growth_per_s,
            r.frequency_hz,
            r.branch.name()
        )
    }
}

/// The roots of one strip as [`Root`] records (sorted by σ, largest first):
/// each root of `judder roots --json` with its mode, the strip's certificate
/// and, with `sensitivity`, the sensitivity fields (from the JSON
/// document); `document=True` returns the whole JSON document instead.
#[pyfunction]
#[pyo3(signature = (speed_hz, hot_spots, params=None, set=None, alpha=None, beta=None, sigma_range=(-0.5, 0.5), sensitivity=false, document=false))]
#[allow(clippy::too_many_arguments)]
fn roots<'py>(
    py: Python<'py>,
    speed_hz: f64,
    hot_spots: i64,
    params: Option<&Bound<'py, PyAny>>,
    set: Option<&Bound<'py, PyAny>>,
    alpha: Option<f64>,
    beta: Option<f64>,
    sigma_range: (f64, f64),
    sensitivity: bool,
    document: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let input = params_input(py, params, set)?;
    let request = RootsRequest { speed_hz, hot_spots, sigma_range, alpha, beta, sensitivity };
    let outcome = compute(py, || judder_api::roots(&input, &request))?;
    if document {
        return to_py(py, &outcome.to_json());
    }
    let mut json = outcome.sensitivity.is_some().then(|| outcome.to_json());
    let strip = outcome.strip;
    let certificate = Arc::new(StripCertificate { count: strip.count, certificate: strip.certificate });
    let records = strip.roots.into_iter().enumerate().map(|(i, root)| {
        let sensitivity = json.as_mut().map(|json| {
            let fields = &mut json["roots"][i];
            Box::new(SENSITIVITY_KEYS.map(|key| fields[key].take()))
        });
        Root { root, certificate: Arc::clone(&certificate), sensitivity }
    });
    Ok(PyList::new(py, records)?.into_any())
}

/// `judder modes --json`.
#[pyfunction]
#[pyo3(signature = (params=None, set=None))]
fn modes<'py>(
    py: Python<'py>,
    params: Option<&Bound<'py, PyAny>>,
    set: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let input = params_input(py, params, set)?;
    let json = compute(py, || {
        input.without_rates("modes")?;
        Ok(judder_api::modes_json(&input.load()?.mechanical))
    })?;
    to_py(py, &json)
}

/// `judder params --json`: the merged parameter set, every key.
#[pyfunction]
#[pyo3(signature = (params=None, set=None))]
fn params<'py>(
    py: Python<'py>,
    params: Option<&Bound<'py, PyAny>>,
    set: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let input = params_input(py, params, set)?;
    let doc = compute(py, || {
        input.without_rates("params")?;
        Ok(judder_io::ParamsDocument::full(&input.load()?))
    })?;
    doc_to_py(py, &doc)
}

/// Every parameter key with its unit, symbol, meaning and the paper's value.
#[pyfunction]
fn units(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    to_py(py, &judder_api::units())
}

/// `judder thermal --json`.
#[pyfunction]
#[pyo3(signature = (speed_hz=None, omega_rad_s=None, duration_s=10.0, refine=4, steps_per_rev=None, params=None, set=None))]
#[allow(clippy::too_many_arguments)]
fn thermal<'py>(
    py: Python<'py>,
    speed_hz: Option<f64>,
    omega_rad_s: Option<f64>,
    duration_s: f64,
    refine: u32,
    steps_per_rev: Option<u64>,
    params: Option<&Bound<'py, PyAny>>,
    set: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let input = params_input(py, params, set)?;
    let request = ThermalRequest { speed_hz, omega_rad_s, duration_s, refine, steps_per_rev };
    let doc = compute(py, || judder_api::thermal(&input, &request).map(|(_, doc)| doc))?;
    doc_to_py(py, &doc)
}

/// `judder simulate --json`.
#[pyfunction]
#[pyo3(signature = (speed_hz, duration_s=None, steps_per_rev=None, alpha=None, beta=None, initial_x1_m=None, hot_spots_max=30, dtv_um=None, params=None, set=None))]
#[allow(clippy::too_many_arguments)]
fn simulate<'py>(
    py: Python<'py>,
    speed_hz: f64,
    duration_s: Option<f64>,
    steps_per_rev: Option<i64>,
    alpha: Option<f64>,
    beta: Option<f64>,
    initial_x1_m: Option<f64>,
    hot_spots_max: i64,
    dtv_um: Option<f64>,
    params: Option<&Bound<'py, PyAny>>,
    set: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let input = params_input(py, params, set)?;
    let defaults = SimRequest::new(speed_hz);
    let request = SimRequest {
        duration_s: duration_s.unwrap_or(defaults.duration_s),
        steps_per_rev,
        alpha,
        beta,
        initial_x1_m: initial_x1_m.unwrap_or(defaults.initial_x1_m),
        hot_spots_max,
        dtv_um: dtv_um.unwrap_or(defaults.dtv_um),
        ..defaults
    };
    let doc = compute(py, || {
        let prepared = judder_api::prepare_simulation(&input, &request)?;
        Ok(prepared.run(|_| {})?.json)
    })?;
    doc_to_py(py, &doc)
}

/// Runs a sweep or study (`judder sweep`) into `out` and returns the
/// directory; `format` "csv", "parquet" or "both" (the roots files). `spec_text` is a sweep file's JSON (relative paths from the
/// working directory), else `spec_path` a sweep file, else the built-in
/// paper sweep. The GIL is released; this thread polls for Ctrl-C every
/// 10 ms and calls `progress(cells_done, cells_total)` at most every
/// 100 ms (and once at the end). Ctrl-C or an exception of `progress` stops
/// the run between units (checkpoints kept, resumable) and is raised.
#[pyfunction]
#[pyo3(signature = (spec_text=None, spec_path=None, origin="sweep (dict)".to_owned(), out=None, threads=0, resume=false, restart=false, max_cells=judder_sweep::DEFAULT_MAX_CELLS, force=false, progress=None, format="csv"))]
#[allow(clippy::too_many_arguments)]
fn sweep(
    py: Python<'_>,
    spec_text: Option<String>,
    spec_path: Option<PathBuf>,
    origin: String,
    out: Option<PathBuf>,
    threads: usize,
    resume: bool,
    restart: bool,
    max_cells: u64,
    force: bool,
    progress: Option<Py<PyAny>>,
    format: &str,
) -> PyResult<String> {
    let roots = match format {
        "csv" => judder_sweep::RootsFormat::Csv,
        "parquet" => judder_sweep::RootsFormat::Parquet,
        "both" => judder_sweep::RootsFormat::Both,
        other => {
            return Err(JudderError::new_err(format!(
                "format {other:?}: expected \"csv\", \"parquet\" or \"both\""
            )));
        }
    };
    let overrides = Overrides { params_file: None, settings: Vec::new(), sensitivity: false };
    let source = match (&spec_text, &spec_path) {
        (Some(text), _) => RunSource::parse(text, &origin, Path::new("."), &overrides),
        (None, Some(path)) => RunSource::load(path, &overrides),
        (None, None) => RunSource::parse(PAPER_SWEEP, "built-in paper-fig6.json", Path::new("."), &overrides),
    }
    .map_err(|e| py_err(judder_api::sweep_error(e)))?;
    let run = source.resolve().map_err(|e| py_err(judder_api::sweep_error(e)))?;
    let (name, total) = match &run {
        Run::Sweep(def) => (def.name().to_owned(), def.cells()),
        Run::Study(study) => (study.name().to_owned(), study.cells()),
    };
    if threads > MAX_THREADS {
        return Err(JudderError::new_err(format!("at most {MAX_THREADS} worker threads (0 = one per core)")));
    }
    let out_dir = out.unwrap_or_else(|| PathBuf::from("results").join(&name));
    let cancel = Cancel::new();
    let options = RunOptions {
        out_dir: out_dir.clone(),
        resume,
        restart,
        threads,
        max_cells,
        force,
        cancel: cancel.clone(),
        roots,
    };
    let done = AtomicU64::new(0);
    let (outcome, stop) = py.detach(|| {
        std::thread::scope(|scope| {
            let worker = scope.spawn(|| {
                let report = |cells: u64| done.store(cells, Ordering::Relaxed);
                match &run {
                    Run::Sweep(def) => judder_sweep::run_sweep(def, &options, &report).map(|_| ()),
                    Run::Study(study) => judder_sweep::run_study(study, &options, &report).map(|_| ()),
                }
            });
            let mut stop: Option<PyErr> = None;
            let mut reported: Option<(u64, Instant)> = None;
            loop {
                let finished = worker.is_finished();
                if stop.is_none() {
                    Python::attach(|py| {
                        if let Err(e) = py.check_signals() {
                            cancel.cancel();
                            stop = Some(e);
                            return;
                        }
                        let Some(callback) = &progress else { return };
                        let cells = done.load(Ordering::Relaxed);
                        let due = match reported {
                            None => true,
                            Some((last, at)) => finished || (cells != last && at.elapsed() >= PROGRESS_EVERY),
                        };
                        if due {
                            reported = Some((cells, Instant::now()));
                            if let Err(e) = callback.call1(py, (cells, total)) {
                                cancel.cancel();
                                stop = Some(e);
                            }
                        }
                    });
                }
                if finished {
                    break;
                }
                std::thread::sleep(POLL);
            }
            (worker.join(), stop)
        })
    });
    if let Some(stop) = stop {
        return Err(stop);
    }
    match outcome {
        Ok(Ok(())) => Ok(out_dir.display().to_string()),
        Ok(Err(e)) => Err(py_err(judder_api::sweep_error(e))),
        Err(panic) => Err(PyRuntimeError::new_err(format!("internal error: {}", panic_message(&*panic)))),
    }
}

/// A finished sweep's documents, verified against the manifest: `bands`
/// (bands.json), `summary` (summary.json), `critical_speeds` and `peaks`
/// (the rows of critical_speeds.csv and peaks.csv as `judder bands` derives
/// them).
#[pyfunction]
fn read_sweep(py: Python<'_>, dir: PathBuf) -> PyResult<Bound<'_, PyAny>> {
    let roots = roots_file(&dir);
    let (bands, summary) = py
        .detach(|| {
            judder_results::verify_run(&dir, SWEEP_RUN, &[roots, BANDS_JSON, SUMMARY_JSON])?;
            Ok::<_, judder_results::ResultsError>((BandsFile::read(&dir)?, Summary::read(&dir)?))
        })
        .map_err(results_err)?;
    let result = PyDict::new(py);
    result.set_item("bands", doc_to_py(py, &bands)?)?;
    result.set_item("summary", doc_to_py(py, &summary)?)?;
    let critical = PyList::empty(py);
    for row in bands.critical_speed_rows() {
        let dict = PyDict::new(py);
        dict.set_item("hot_spots", row.hot_spots)?;
        dict.set_item("branch", row.branch)?;
        dict.set_item("from_hz", row.from_hz)?;
        dict.set_item("to_hz", row.to_hz)?;
        critical.append(dict)?;
    }
    result.set_item("critical_speeds", critical)?;
    let peaks = PyList::empty(py);
    for row in bands.peak_rows(summary.sweep.speed_range_hz) {
        let dict = PyDict::new(py);
        dict.set_item("hot_spots", row.hot_spots)?;
        dict.set_item("branch", row.branch)?;
        dict.set_item("speed_hz", row.speed_hz)?;
        dict.set_item("growth_per_s", row.growth_per_s)?;
        dict.set_item("frequency_hz", row.frequency_hz)?;
        dict.set_item("is_global", row.is_global)?;
        dict.set_item("at_grid_edge", row.at_grid_edge)?;
        peaks.append(dict)?;
    }
    result.set_item("peaks", peaks)?;
    Ok(result.into_any())
}

/// A finished study's study.json and the rows of study.csv (dicts, the
/// varied parameters' columns included), verified against the manifest.
#[pyfunction]
fn read_study(py: Python<'_>, dir: PathBuf) -> PyResult<Bound<'_, PyAny>> {
    let (study, (columns, rows)) = py
        .detach(|| {
            judder_results::verify_run(&dir, STUDY_RUN, &[STUDY_JSON, STUDY_CSV])?;
            let study: serde_json::Value = judder_results::read_json(&dir.join(STUDY_JSON))?;
            Ok::<_, judder_results::ResultsError>((study, judder_results::read_study_table(&dir)?))
        })
        .map_err(results_err)?;
    let result = PyDict::new(py);
    result.set_item("study", to_py(py, &study)?)?;
    result.set_item("columns", columns.clone())?;
    let list = PyList::empty(py);
    for row in &rows {
        let dict = PyDict::new(py);
        dict.set_item("set", row.set)?;
        for (name, v) in columns.iter().zip(&row.values) {
            dict.set_item(name, *v)?;
        }
        dict.set_item("hot_spots", row.hot_spots)?;
        dict.set_item("branch", &row.branch)?;
        dict.set_item("peak_speed_hz", row.peak_speed_hz)?;
        dict.set_item("peak_growth_per_s", row.peak_growth_per_s)?;
        dict.set_item("peak_frequency_hz", row.peak_frequency_hz)?;
        dict.set_item("first_onset_hz", row.first_onset_hz)?;
        dict.set_item("unstable_fraction", row.unstable_fraction)?;
        list.append(dict)?;
    }
    result.set_item("rows", list)?;
    Ok(result.into_any())
}

/// The roots file of a sweep directory: roots.csv, else roots.parquet.
fn roots_file(dir: &Path) -> &'static str {
    judder_results::roots_file(dir).unwrap_or(ROOTS_CSV)
}

/// The roots of a finished sweep (roots.csv, else roots.parquet) as columns: floats and integers as
/// little-endian bytes (for `numpy.frombuffer`: f64, u32, bool), the branch
/// as codes into `branch_names` (u8).
#[pyfunction]
fn read_roots(py: Python<'_>, dir: PathBuf) -> PyResult<Bound<'_, PyAny>> {
    #[derive(Default)]
    struct Columns {
        speed_hz: Vec<u8>,
        hot_spots: Vec<u8>,
        branch: Vec<u8>,
        sigma: Vec<u8>,
        im: Vec<u8>,
        growth_per_s: Vec<u8>,
        frequency_hz: Vec<u8>,
        certified: Vec<u8>,
    }
    let names: Vec<&'static str> = judder_model::Branch::ALL.iter().map(|b| b.name()).collect();
    let columns = py
        .detach(|| {
            let roots = roots_file(&dir);
            judder_results::verify_run(&dir, SWEEP_RUN, &[roots])?;
            let mut c = Columns::default();
            judder_results::read_roots(&dir, |row: RootRow| {
                c.speed_hz.extend(row.speed_hz.to_le_bytes());
                c.hot_spots.extend(row.hot_spots.to_le_bytes());
                let code = judder_model::Branch::ALL.iter().position(|b| *b == row.branch).unwrap_or(0);
                c.branch.push(code as u8);
                c.sigma.extend(row.sigma.to_le_bytes());
                c.im.extend(row.im.to_le_bytes());
                c.growth_per_s.extend(row.growth_per_s.to_le_bytes());
                c.frequency_hz.extend(row.frequency_hz.to_le_bytes());
                c.certified.push(u8::from(row.certified));
                Ok(())
            })?;
            Ok::<_, judder_results::ResultsError>(c)
        })
        .map_err(results_err)?;
    let result = PyDict::new(py);
    for (name, bytes) in [
        ("speed_hz", &columns.speed_hz),
        ("hot_spots", &columns.hot_spots),
        ("branch", &columns.branch),
        ("sigma", &columns.sigma),
        ("im", &columns.im),
        ("growth_per_s", &columns.growth_per_s),
        ("frequency_hz", &columns.frequency_hz),
        ("certified", &columns.certified),
    ] {
        result.set_item(name, PyBytes::new(py, bytes))?;
    }
    result.set_item("branch_names", names)?;
    Ok(result.into_any())
}

/// The Rust half of the Python module `judder` (import `judder`, not this).
#[pymodule]
#[pyo3(name = "_native")]
fn native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("JudderError", m.py().get_type::<JudderError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<Root>()?;
    m.add_function(wrap_pyfunction!(roots, m)?)?;
    m.add_function(wrap_pyfunction!(modes, m)?)?;
    m.add_function(wrap_pyfunction!(params, m)?)?;
    m.add_function(wrap_pyfunction!(units, m)?)?;
    m.add_function(wrap_pyfunction!(thermal, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(read_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(read_study, m)?)?;
    m.add_function(wrap_pyfunction!(read_roots, m)?)?;
    Ok(())
}
