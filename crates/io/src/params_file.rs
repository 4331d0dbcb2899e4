//! Parameter files: `{"mechanical": {"m1": 2.2, ...}, "thermal": {"mu": 0.3, ...}}`.
//!
//! The keys of each section are the names of the parameter registry
//! ([`judder_model::ParamKey`]); every key is optional (the paper's value
//! otherwise). Objects only where objects belong, numbers only where numbers
//! belong; an unknown or repeated key is an error. Units are SI (c in
//! J/(kg·K)). `thermal.kappa` is derived (λ/(ρc)) and, when given, only
//! checked.

use std::fmt;
use std::path::Path;

use judder_model::{DIFFUSIVITY, Group, ParamError, ParamKey, Params, Vehicle};
use serde::de::{self, DeserializeSeed, MapAccess, Visitor};
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::IoError;

/// Largest parameter file read, bytes.
pub const MAX_PARAMS_BYTES: u64 = 1 << 20;

/// A parameter file, or the resolved parameters written back out: the keys
/// given, in registry order, and κ when given.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ParamsDocument {
    /// Mechanical and thermal keys given, sorted by [`ParamKey`], unique.
    values: Vec<(ParamKey, f64)>,
    /// Diffusivity κ, m²/s: derived from λ/(ρc); when given it must agree
    /// within 1 % (Table 1 lists 6.30e-6 for 6.29e-6).
    kappa: Option<f64>,
    /// The vehicle (section `vehicle`: `rolling_radius_m`), for road speeds.
    vehicle: Option<Vehicle>,
}

impl ParamsDocument {
    /// The value given for `key`, if any.
    pub fn get(&self, key: ParamKey) -> Option<f64> {
        self.values.iter().find(|(k, _)| *k == key).map(|&(_, v)| v)
    }

    /// Sets `key` (a mechanical or thermal parameter) to `value`, replacing
    /// any value given before. The value is checked when the document is
    /// resolved.
    pub fn set(&mut self, key: ParamKey, value: f64) {
        debug_assert_ne!(key.group(), Group::Rates, "rates are not parameter-file keys");
        match self.values.binary_search_by_key(&key, |&(k, _)| k) {
            Ok(i) => self.values[i].1 = value,
            Err(i) => self.values.insert(i, (key, value)),
        }
    }

    /// The keys given, in registry order.
    pub fn values(&self) -> impl Iterator<Item = (ParamKey, f64)> + '_ {
        self.values.iter().copied()
    }

    /// κ as given, if it was.
    pub fn kappa(&self) -> Option<f64> {
        self.kappa
    }

    /// The vehicle, if the document gives one (validated by [`Self::resolve`]).
    pub fn vehicle(&self) -> Option<Vehicle> {
        self.vehicle
    }

    /// The same document with `vehicle`.
    pub fn with_vehicle(mut self, vehicle: Option<Vehicle>) -> Self {
        self.vehicle = vehicle;
        self
    }

    /// The paper's parameters with this document's keys applied, validated.
    pub fn resolve(&self) -> Result<Params, ParamError> {
        let mut params = Params::paper();
        for &(key, value) in &self.values {
            key.set_param(&mut params, value)?;
        }
        params.validate()?;
        if let Some(vehicle) = self.vehicle {
            vehicle.validate()?;
        }
        if let Some(given) = self.kappa {
            let derived = params.thermal.diffusivity();
            if !given.is_finite() || (given - derived).abs() > 0.01 * derived {
                return Err(ParamError::InconsistentDiffusivity { given, derived });
            }
        }
        Ok(params)
    }

    /// Every key of `params`, with the derived κ, for output files.
    pub fn full(params: &Params) -> Self {
        let values = ParamKey::ALL.iter().filter_map(|&k| k.of_params(params).map(|v| (k, v))).collect();
        Self { values, kappa: Some(params.thermal.diffusivity()), vehicle: None }
    }
}

/// One section of a document, for serialisation.
struct Section<'a> {
    doc: &'a ParamsDocument,
    group: Group,
}

impl Serialize for Section<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(None)?;
        for (key, value) in self.doc.values().filter(|(k, _)| k.group() == self.group) {
            if key.is_integer() {
                map.serialize_entry(key.info().name, &(value as u64))?;
            } else {
                map.serialize_entry(key.info().name, &value)?;
            }
        }
        if self.group == Group::Thermal
            && let Some(kappa) = self.doc.kappa
        {
            map.serialize_entry(DIFFUSIVITY.name, &kappa)?;
        }
        map.end()
    }
}

impl Serialize for ParamsDocument {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(None)?;
        for group in [Group::Mechanical, Group::Thermal] {
            map.serialize_entry(group.name(), &Section { doc: self, group })?;
        }
        if let Some(vehicle) = self.vehicle {
            map.serialize_entry(VEHICLE_SECTION, &VehicleSection(vehicle))?;
        }
        map.end()
    }
}

impl<'de> Deserialize<'de> for ParamsDocument {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_map(DocumentVisitor)
    }
}

/// Name of the vehicle section of a parameter file.
const VEHICLE_SECTION: &str = "vehicle";

/// The vehicle section: `{"rolling_radius_m": 0.31}`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleSection(pub Vehicle);

impl Serialize for VehicleSection {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(1))?;
        map.serialize_entry("rolling_radius_m", &self.0.rolling_radius_m)?;
        map.end()
    }
}

impl<'de> Deserialize<'de> for VehicleSection {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = VehicleSection;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a vehicle {\"rolling_radius_m\": 0.31}")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<VehicleSection, A::Error> {
                let mut radius = None;
                while let Some(key) = map.next_key::<String>()? {
                    if key != "rolling_radius_m" {
                        return Err(de::Error::custom(format!(
                            "unknown key `{key}` in `vehicle` (known: rolling_radius_m)"
                        )));
                    }
                    if radius
                        .replace(crate::strict::number_value(&mut map, "vehicle.rolling_radius_m")?)
                        .is_some()
                    {
                        return Err(de::Error::custom("key `vehicle.rolling_radius_m` is given twice"));
                    }
                }
                let rolling_radius_m =
                    radius.ok_or_else(|| de::Error::custom("`vehicle` needs rolling_radius_m"))?;
                Ok(VehicleSection(Vehicle { rolling_radius_m }))
            }
        }
        d.deserialize_map(V)
    }
}

struct DocumentVisitor;

impl<'de> Visitor<'de> for DocumentVisitor {
    type Value = ParamsDocument;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("an object {\"mechanical\": {...}, \"thermal\": {...}}")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<ParamsDocument, A::Error> {
        let mut doc = ParamsDocument::default();
        let mut seen: Vec<Group> = Vec::new();
        while let Some(name) = map.next_key::<String>()? {
            let group = match name.as_str() {
                "mechanical" => Group::Mechanical,
                "thermal" => Group::Thermal,
                VEHICLE_SECTION => {
                    if doc.vehicle.is_some() {
                        return Err(de::Error::custom("section `vehicle` is given twice"));
                    }
                    doc.vehicle = Some(map.next_value::<VehicleSection>()?.0);
                    continue;
                }
                other => {
                    return Err(de::Error::custom(format!(
                        "unknown section `{other}` (a parameter file has `mechanical`, `thermal` and `vehicle`)"
                    )));
                }
            };
            if seen.contains(&group) {
                return Err(de::Error::custom(format!("section `{name}` is given twice")));
            }
            seen.push(group);
            map.next_value_seed(SectionSeed { doc: &mut doc, group })?;
        }
        Ok(doc)
    }
}

struct SectionSeed<'a> {
    doc: &'a mut ParamsDocument,
    group: Group,
}

impl<'de> DeserializeSeed<'de> for SectionSeed<'_> {
    type Value = ();

    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_map(self)
    }
}

impl<'de> Visitor<'de> for SectionSeed<'_> {
    type Value = ();

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(
            f,
            "an object of `{}` parameters, e.g. {{\"{}\": 1.0}}",
            self.group.name(),
            example(self.group)
        )
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        let group = self.group;
        while let Some(name) = map.next_key::<String>()? {
            let value = crate::strict::number_value(&mut map, &format!("{}.{name}", group.name()))?;
            if group == Group::Thermal && name == DIFFUSIVITY.name {
                if self.doc.kappa.replace(value).is_some() {
                    return Err(de::Error::custom("key `thermal.kappa` is given twice"));
                }
                continue;
            }
            let Some(key) = ParamKey::in_section(group, &name) else {
                let known: Vec<&str> = ParamKey::in_group(group).map(|k| k.info().name).collect();
                return Err(de::Error::custom(format!(
                    "unknown key `{name}` in `{}` (known: {})",
                    group.name(),
                    known.join(", ")
                )));
            };
            if self.doc.get(key).is_some() {
                return Err(de::Error::custom(format!("key `{}` is given twice", key.info().key)));
            }
            self.doc.set(key, value);
        }
        Ok(())
    }
}

fn example(group: Group) -> &'static str {
    ParamKey::in_group(group).next().map_or("", |k| k.info().name)
}

/// Parses a parameter document from JSON text; `origin` names it in errors.
pub fn params_from_json(text: &str, origin: &str) -> Result<Params, IoError> {
    document_from_json(text, origin)?
        .resolve()
        .map_err(|source| IoError::Param { origin: origin.to_owned(), source })
}

/// Parses a parameter document from JSON text without resolving it.
pub fn document_from_json(text: &str, origin: &str) -> Result<ParamsDocument, IoError> {
    serde_json::from_str(text)
        .map_err(|e| IoError::Parse { origin: origin.to_owned(), message: e.to_string() })
}

/// Reads a parameter file (at most [`MAX_PARAMS_BYTES`]) without resolving it.
pub fn load_document(path: &Path) -> Result<ParamsDocument, IoError> {
    let text = crate::read_text_capped(path, MAX_PARAMS_BYTES)?;
    document_from_json(&text, &path.display().to_string())
}

/// Reads and resolves a parameter file.
pub fn load_params(path: &Path) -> Result<Params, IoError> {
    let origin = path.display().to_string();
    load_document(path)?.resolve().map_err(|source| IoError::Param { origin, source })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_document_is_the_paper() {
        assert_eq!(params_from_json("{}", "t").unwrap(), Params::paper());
    }

    #[test]
    fn keys_override_and_round_trip() {
        let p = params_from_json(
            r#"{"mechanical": {"ki": 5e6, "co": 60}, "thermal": {"F": 3000, "T_inf": 300, "n_elements": 101}}"#,
            "t",
        )
        .unwrap();
        assert_eq!(p.mechanical.ki, 5e6);
        assert_eq!(p.mechanical.co, 60.0);
        assert_eq!(p.mechanical.ko, 6.62e6);
        assert_eq!(p.thermal.pad_force, 3000.0);
        assert_eq!(p.thermal.ambient_temperature, 300.0);
        assert_eq!(p.thermal.n_elements, 101);
        let text = serde_json::to_string(&ParamsDocument::full(&p)).unwrap();
        assert!(text.contains("\"n_elements\":101,"), "{text}");
        assert_eq!(params_from_json(&text, "t").unwrap(), p);
    }

    #[test]
    fn unknown_key_is_an_error_naming_it() {
        let err = params_from_json(r#"{"mechanical": {"m4": 1}}"#, "p.json").unwrap_err();
        let msg = err.to_string();
        assert!(msg.contains("p.json") && msg.contains("m4"), "{msg}");
        assert!(params_from_json(r#"{"electrical": {}}"#, "p").is_err());
        assert!(params_from_json(r#"{"thermal": {"Kappa": 1}}"#, "p").is_err());
    }

    #[test]
    fn duplicates_arrays_and_non_numbers_are_refused() {
        for (text, needle) in [
            (r#"{"mechanical": {"m1": 2, "m1": 3}}"#, "given twice"),
            (r#"{"mechanical": {}, "mechanical": {}}"#, "given twice"),
            (r#"{"thermal": {"kappa": 6.3e-6, "kappa": 6.3e-6}}"#, "given twice"),
            (r#"{"mechanical": [1, 2]}"#, "object"),
            (r#"[1, 2]"#, "object"),
            (
                r#"{"mechanical": {"m1": "heavy"}}"#,
                "`mechanical.m1` must be a number, got the text \"heavy\"",
            ),
            (r#"{"mechanical": {"m1": [2.2]}}"#, "`mechanical.m1` must be a number, got a list"),
        ] {
            let err = params_from_json(text, "p").unwrap_err().to_string();
            assert!(err.contains(needle), "{text}: {err}");
        }
    }

    #[test]
    fn malformed_and_invalid_values_are_errors() {
        assert!(matches!(params_from_json("{", "p"), Err(IoError::Parse { .. })));
        let err = params_from_json(r#"{"mechanical": {"m1": -2.2}}"#, "p").unwrap_err();
        assert!(matches!(err, IoError::Param { .. }));
        assert!(err.to_string().contains("mechanical.m1"), "{err}");
        assert!(params_from_json(r#"{"thermal": {"n_elements": 10.5}}"#, "p").is_err());
    }

    #[test]
    fn a_vehicle_section_gives_road_speeds() {
        let doc = document_from_json(r#"{"vehicle": {"rolling_radius_m": 0.31}}"#, "p").unwrap();
        let vehicle = doc.vehicle().unwrap();
        assert!((vehicle.kmh(41.39) - 290.2).abs() < 0.1, "{}", vehicle.kmh(41.39));
        assert!((vehicle.hz(vehicle.kmh(41.39)) - 41.39).abs() < 1e-12);
        assert!(doc.resolve().is_ok());
        let text = serde_json::to_string(&doc).unwrap();
        assert!(text.contains(r#""vehicle":{"rolling_radius_m":0.31}"#), "{text}");
        assert!(
            document_from_json(r#"{"vehicle": {"rolling_radius_m": 9}}"#, "p").unwrap().resolve().is_err()
        );
        assert!(document_from_json(r#"{"vehicle": {"radius": 0.3}}"#, "p").is_err());
    }

    #[test]
    fn kappa_is_checked_against_lambda_rho_c() {
        assert!(params_from_json(r#"{"thermal": {"kappa": 6.30e-6}}"#, "p").is_ok());
        let err = params_from_json(r#"{"thermal": {"kappa": 1e-5}}"#, "p").unwrap_err();
        assert!(err.to_string().contains("kappa"), "{err}");
    }

    #[test]
    fn missing_and_endless_files_are_read_errors() {
        let err = load_params(Path::new("/no/such/params.json")).unwrap_err();
        assert!(matches!(err, IoError::Read { .. }));
        let err = load_params(Path::new("/dev/zero")).unwrap_err();
        assert!(matches!(err, IoError::TooLarge { .. }), "{err}");
    }
}
