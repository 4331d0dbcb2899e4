//! `--params FILE` and `--set KEY=VALUE`: the parameter set of a command.

use std::path::PathBuf;

use judder_io::{ParamsDocument, Setting};
use judder_model::{Group, ParamKey, Params, ThermalRates};

use crate::ApiError;

/// Where the parameter document comes from.
#[derive(Debug, Clone, Default, PartialEq)]
pub enum ParamsSource {
    /// The paper's Tables 1 and 2 (no file).
    #[default]
    Paper,
    /// A parameter file (`--params FILE`).
    File(PathBuf),
    /// A parameter document as JSON text (the Python module's dict);
    /// `origin` names it in errors.
    Json {
        /// The document.
        text: String,
        /// Its name in messages.
        origin: String,
    },
}

/// A parameter document and the settings applied on top of it: the inputs of
/// `--params FILE --set KEY=VALUE …`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ParamsInput {
    /// The document; keys it does not give keep the paper's values.
    pub source: ParamsSource,
    /// `--set` settings, in order (a later one wins).
    pub settings: Vec<Setting>,
}

impl ParamsInput {
    /// The parameter document: the source's keys (or none), then the
    /// mechanical and thermal settings. Rate settings are left to
    /// [`Self::rates`].
    pub fn document(&self) -> Result<ParamsDocument, ApiError> {
        let mut doc = match &self.source {
            ParamsSource::Paper => ParamsDocument::default(),
            ParamsSource::File(path) => judder_io::load_document(path).map_err(ApiError::input)?,
            ParamsSource::Json { text, origin } => {
                judder_io::document_from_json(text, origin).map_err(ApiError::input)?
            }
        };
        for setting in self.settings.iter().filter(|s| s.key.group() != Group::Rates) {
            doc.set(setting.key, setting.value);
        }
        Ok(doc)
    }

    /// The resolved, validated parameters.
    pub fn load(&self) -> Result<Params, ApiError> {
        let origin = match &self.source {
            ParamsSource::Paper => "--set".to_owned(),
            ParamsSource::File(path) => path.display().to_string(),
            ParamsSource::Json { origin, .. } => origin.clone(),
        };
        self.document()?
            .resolve()
            .map_err(|source| ApiError::input(judder_io::IoError::Param { origin, source }))
    }

    /// The thermal rates: `alpha`, `beta` (the command's flags, default 1)
    /// with any `--set rates.alpha` / `rates.beta` applied; a rate given
    /// both ways is refused.
    pub fn rates(&self, alpha: Option<f64>, beta: Option<f64>) -> Result<ThermalRates, ApiError> {
        let mut rates = ThermalRates { alpha: alpha.unwrap_or(1.0), beta: beta.unwrap_or(1.0) };
        for setting in self.settings.iter().filter(|s| s.key.group() == Group::Rates) {
            let flag = match setting.key {
                ParamKey::Alpha => alpha.map(|_| "--alpha"),
                _ => beta.map(|_| "--beta"),
            };
            if let Some(flag) = flag {
                return Err(ApiError::input(format!(
                    "give {flag} or --set {}, not both",
                    setting.key.info().key
                )));
            }
            setting.key.set_rate(&mut rates, setting.value).map_err(ApiError::input)?;
        }
        rates.validate().map_err(ApiError::input)?;
        Ok(rates)
    }

    /// Refuses `--set rates.*` for a command that does not use α, β.
    pub fn without_rates(&self, command: &str) -> Result<(), ApiError> {
        match self.settings.iter().find(|s| s.key.group() == Group::Rates) {
            Some(s) => Err(ApiError::input(format!(
                "--set {}: judder {command} does not use the thermal rates α, β",
                s.key.info().key
            ))),
            None => Ok(()),
        }
    }
}

/// The hot-spot number as a strip index (1 to [`judder_det::MAX_HOT_SPOTS`]),
/// with the library's message.
pub fn check_hot_spots(n: i64) -> Result<u32, ApiError> {
    if n < 1 {
        return Err(ApiError::input(judder_det::DetError::HotSpots(n)));
    }
    if n > judder_det::MAX_HOT_SPOTS {
        return Err(ApiError::input(judder_det::DetError::HotSpotsTooLarge(n)));
    }
    Ok(n as u32)
}

/// Every parameter of the registry with its unit, symbol and meaning, as
/// `{key: {"unit", "symbol", "meaning", "paper"}}` (the paper's value), in
/// registry order, plus the derived diffusivity.
pub fn units() -> serde_json::Value {
    let mut map = serde_json::Map::new();
    for key in ParamKey::ALL {
        let info = key.info();
        map.insert(
            info.key.to_owned(),
            serde_json::json!({
                "unit": info.unit,
                "symbol": info.symbol,
                "meaning": info.meaning,
                "paper": info.paper,
            }),
        );
    }
    let d = judder_model::DIFFUSIVITY;
    map.insert(
        d.key.to_owned(),
        serde_json::json!({"unit": d.unit, "symbol": d.symbol, "meaning": d.meaning, "paper": null}),
    );
    serde_json::Value::Object(map)
}
