//! Parameter files: `{"mechanical": {"m1": 2.2, ...}, "thermal": {"mu": 0.3, ...}}`.
//!
//! Keys are the symbols of MODEL.md §2; every key is optional (the paper's
//! value otherwise) and an unknown key is an error. Units are those of the
//! tables, except c, which is in J/(kg·K) like every other SI value here.

use std::path::Path;

use judder_model::{MechanicalParams, ParamError, Params, ThermalParams};
use serde::{Deserialize, Serialize};

use crate::IoError;

/// A parameter file, or the resolved parameters written back out.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParamsDocument {
    /// Table 2 overrides.
    #[serde(default)]
    pub mechanical: MechanicalDocument,
    /// Table 1 overrides.
    #[serde(default)]
    pub thermal: ThermalDocument,
}

macro_rules! document {
    ($(#[$meta:meta])* $name:ident for $target:ty { $($field:ident $(as $key:literal)? => $target_field:ident : $ty:ty, $doc:literal;)* }) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
        #[serde(deny_unknown_fields)]
        pub struct $name {
            $(
                #[doc = $doc]
                $(#[serde(rename = $key)])?
                #[serde(default, skip_serializing_if = "Option::is_none")]
                pub $field: Option<$ty>,
            )*
        }

        impl $name {
            /// `base` with every given key applied.
            pub fn apply(&self, base: &$target) -> $target {
                let mut out = *base;
                $( if let Some(v) = self.$field { out.$target_field = v; } )*
                out
            }

            /// Every key set to the value in `p`.
            pub fn full(p: &$target) -> Self {
                Self { $( $field: Some(p.$target_field), )* }
            }
        }
    };
}

document!(
    /// Mechanical keys (Table 2): masses kg, stiffnesses N/m, damping N·s/m, v m/(N·rev).
    MechanicalDocument for MechanicalParams {
        m1 => m1: f64, "Inner caliper mass m1, kg.";
        m2 => m2: f64, "Outer caliper mass m2, kg.";
        m3 => m3: f64, "Disc mass m3, kg.";
        k1 => k1: f64, "Support stiffness k1, N/m.";
        k2 => k2: f64, "Bridge stiffness k2, N/m.";
        k3 => k3: f64, "Disc stiffness k3, N/m.";
        ki => ki: f64, "Inner contact stiffness ki, N/m.";
        ko => ko: f64, "Outer contact stiffness ko, N/m.";
        c1 => c1: f64, "Support damping c1, N·s/m.";
        c2 => c2: f64, "Bridge damping c2, N·s/m.";
        c3 => c3: f64, "Disc damping c3, N·s/m.";
        ci => ci: f64, "Inner contact damping ci, N·s/m.";
        co => co: f64, "Outer contact damping co, N·s/m.";
        v => v: f64, "Thermal expansion per force and revolution v, m/(N·rev).";
    }
);

document!(
    /// Thermal keys (Table 1), SI units (c in J/(kg·K)).
    ThermalDocumentValues for ThermalParams {
        mu => mu: f64, "Friction coefficient μ.";
        force as "F" => pad_force: f64, "Pad force F, N.";
        r => friction_radius: f64, "Friction radius r, m.";
        lambda => conductivity: f64, "Disc conductivity λ, W/(m·K).";
        rho => density: f64, "Disc density ρ, kg/m³.";
        c => specific_heat: f64, "Disc specific heat c, J/(kg·K).";
        t_inf as "T_inf" => ambient_temperature: f64, "Ambient temperature T∞, K.";
        area as "A" => pad_area: f64, "Pad area A, m².";
        nu0 => air_viscosity: f64, "Kinematic viscosity of air ν0, m²/s.";
        lambda0 => air_conductivity: f64, "Conductivity of air λ0, W/(m·K).";
        f_pr => convection_coefficient: f64, "Convection coefficient f(Pr).";
        eps => emissivity: f64, "Emissivity ε.";
        sigma_sb => stefan_boltzmann: f64, "Stefan–Boltzmann constant, W/(m²·K⁴).";
        t_w as "T_w" => wall_temperature: f64, "Wall temperature Tw, K.";
        h as "H" => thickness: f64, "Disc thickness H, m.";
        a => expansion_coefficient: f64, "Thermal expansion coefficient a, 1/K.";
        n_elements => n_elements: usize, "Elements through the thickness n.";
    }
);

/// Thermal keys plus `kappa`, which is derived (λ/(ρc)) and only checked.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ThermalDocument {
    /// The independent thermal parameters.
    #[serde(flatten)]
    pub values: ThermalDocumentValues,
    /// Diffusivity κ, m²/s: derived from λ/(ρc); when given it must agree
    /// within 1 % (Table 1 lists 6.30e-6 for 6.29e-6).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kappa: Option<f64>,
}

impl ParamsDocument {
    /// The paper's parameters with this document's keys applied, validated.
    pub fn resolve(&self) -> Result<Params, ParamError> {
        let paper = Params::paper();
        let params = Params {
            mechanical: self.mechanical.apply(&paper.mechanical),
            thermal: self.thermal.values.apply(&paper.thermal),
        };
        params.validate()?;
        if let Some(given) = self.thermal.kappa {
            let derived = params.thermal.diffusivity();
            if !given.is_finite() || (given - derived).abs() > 0.01 * derived {
                return Err(ParamError::InconsistentDiffusivity { given, derived });
            }
        }
        Ok(params)
    }

    /// Every key of `params`, with the derived κ, for output files.
    pub fn full(params: &Params) -> Self {
        Self {
            mechanical: MechanicalDocument::full(&params.mechanical),
            thermal: ThermalDocument {
                values: ThermalDocumentValues::full(&params.thermal),
                kappa: Some(params.thermal.diffusivity()),
            },
        }
    }
}

/// Parses a parameter document from JSON text; `origin` names it in errors.
pub fn params_from_json(text: &str, origin: &str) -> Result<Params, IoError> {
    let doc: ParamsDocument = serde_json::from_str(text)
        .map_err(|e| IoError::Parse { origin: origin.to_owned(), message: e.to_string() })?;
    doc.resolve().map_err(|source| IoError::Param { origin: origin.to_owned(), source })
}

/// Resolves an already parsed JSON value (e.g. the `params` of a sweep file).
pub fn params_from_value(value: &serde_json::Value, origin: &str) -> Result<Params, IoError> {
    let doc = ParamsDocument::deserialize(value)
        .map_err(|e| IoError::Parse { origin: origin.to_owned(), message: e.to_string() })?;
    doc.resolve().map_err(|source| IoError::Param { origin: origin.to_owned(), source })
}

/// Reads and resolves a parameter file.
pub fn load_params(path: &Path) -> Result<Params, IoError> {
    let text =
        std::fs::read_to_string(path).map_err(|source| IoError::Read { path: path.to_owned(), source })?;
    params_from_json(&text, &path.display().to_string())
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
    fn malformed_and_invalid_values_are_errors() {
        assert!(matches!(params_from_json("{", "p"), Err(IoError::Parse { .. })));
        assert!(matches!(
            params_from_json(r#"{"mechanical": {"m1": "heavy"}}"#, "p"),
            Err(IoError::Parse { .. })
        ));
        let err = params_from_json(r#"{"mechanical": {"m1": -2.2}}"#, "p").unwrap_err();
        assert!(matches!(err, IoError::Param { .. }));
        assert!(err.to_string().contains("m1"), "{err}");
    }

    #[test]
    fn kappa_is_checked_against_lambda_rho_c() {
        assert!(params_from_json(r#"{"thermal": {"kappa": 6.30e-6}}"#, "p").is_ok());
        let err = params_from_json(r#"{"thermal": {"kappa": 1e-5}}"#, "p").unwrap_err();
        assert!(err.to_string().contains("kappa"), "{err}");
    }

    #[test]
    fn missing_file_is_a_read_error() {
        let err = load_params(Path::new("/no/such/params.json")).unwrap_err();
        assert!(matches!(err, IoError::Read { .. }));
    }
}
