//! The parameter registry: one entry per parameter of the model with its
//! key, symbol, unit, meaning, the paper's value and the rule it must keep.
//!
//! Every list of parameters in judder comes from here: validation, the keys
//! of parameter files, `--set KEY=VALUE`, parameter axes of studies, the
//! parameter tables of `judder params` and of the report, sensitivities.
//! Keys are `group.name`: `mechanical.ki`, `thermal.mu`, `rates.alpha`.

use crate::{MechanicalParams, ParamError, Params, ThermalParams, ThermalRates};

/// The section a parameter belongs to (the object of a parameter file it is
/// written in; the rates are set per run, not in parameter files).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Group {
    /// The caliper/disc delay model, Table 2 of the paper.
    Mechanical,
    /// The disc temperature model of Section 2, Table 1.
    Thermal,
    /// The expansion and shrinkage rates α, β of Eq. (9).
    Rates,
}

impl Group {
    /// The key prefix and parameter-file section: `mechanical`, `thermal`, `rates`.
    pub fn name(self) -> &'static str {
        match self {
            Group::Mechanical => "mechanical",
            Group::Thermal => "thermal",
            Group::Rates => "rates",
        }
    }

    /// Where the paper gives the values.
    pub fn source(self) -> &'static str {
        match self {
            Group::Mechanical => "Table 2",
            Group::Thermal => "Table 1",
            Group::Rates => "Eq. 9",
        }
    }
}

/// The values a parameter accepts (beyond being a finite number).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rule {
    /// Strictly positive: masses, stiffnesses, material constants.
    Positive,
    /// Zero or positive: damping, coefficients that may vanish.
    NonNegative,
    /// In the closed interval [0, 1]: emissivity.
    UnitInterval,
    /// A whole number in `min..=max`: element counts.
    Integer {
        /// Smallest value.
        min: u32,
        /// Largest value.
        max: u32,
    },
}

/// Plausible magnitudes of a positive or non-negative parameter: from this
/// factor below the paper's value (positive parameters only) to this factor
/// above it. Wider than any design study needs, narrow enough that a typo
/// (a stiffness of 1e300) is refused with a clear message instead of
/// overflowing the determinant.
pub const PLAUSIBLE_FACTOR: f64 = 1e6;

impl Rule {
    /// The rule in words, for error messages: "positive", "at least 4".
    pub fn describe(self) -> String {
        match self {
            Rule::Positive => "positive".to_owned(),
            Rule::NonNegative => "zero or positive".to_owned(),
            Rule::UnitInterval => "between 0 and 1".to_owned(),
            Rule::Integer { min, max } => format!("a whole number from {min} to {max}"),
        }
    }

    /// Checks `value` against the rule for the parameter `key`, then
    /// against its plausible range ([`PLAUSIBLE_FACTOR`]).
    pub fn check(self, key: ParamKey, value: f64) -> Result<(), ParamError> {
        let info = key.info();
        if !value.is_finite() {
            return Err(ParamError::NotFinite { name: info.key, value });
        }
        let ok = match self {
            Rule::Positive => value > 0.0,
            Rule::NonNegative => value >= 0.0,
            Rule::UnitInterval => (0.0..=1.0).contains(&value),
            Rule::Integer { min, max } => {
                value.fract() == 0.0 && value >= f64::from(min) && value <= f64::from(max)
            }
        };
        if !ok {
            return Err(ParamError::Rule {
                name: info.key,
                what: info.meaning,
                rule: self.describe(),
                value,
            });
        }
        let (min, max) = match self {
            Rule::Positive => (info.paper / PLAUSIBLE_FACTOR, info.paper * PLAUSIBLE_FACTOR),
            Rule::NonNegative => (0.0, info.paper * PLAUSIBLE_FACTOR),
            Rule::UnitInterval | Rule::Integer { .. } => return Ok(()),
        };
        if (min..=max).contains(&value) {
            Ok(())
        } else {
            Err(ParamError::Implausible {
                name: info.key,
                what: info.meaning,
                unit: info.unit,
                value,
                min,
                max,
            })
        }
    }
}

/// Everything known about one parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParamInfo {
    /// The full key, `group.name`: `mechanical.ki`.
    pub key: &'static str,
    /// The name within its group, as in parameter files: `ki`, `T_inf`.
    pub name: &'static str,
    /// The symbol of the paper: `ki`, `μ`, `T∞`.
    pub symbol: &'static str,
    /// SI unit, `-` for dimensionless.
    pub unit: &'static str,
    /// What the parameter is, in words.
    pub meaning: &'static str,
    /// The value the paper gives (Tables 1 and 2; 1 for the rates).
    pub paper: f64,
    /// The values it accepts.
    pub rule: Rule,
}

macro_rules! registry {
    ($( $variant:ident => $group:ident, $name:literal, $symbol:literal, $unit:literal, $paper:expr, $rule:expr, $meaning:literal; )*) => {
        /// One parameter of the model; see [`ParamKey::info`].
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum ParamKey {
            $(
                #[doc = $meaning]
                $variant,
            )*
        }

        impl ParamKey {
            /// Every parameter, in the order of the paper's tables:
            /// mechanical (Table 2), thermal (Table 1), then the rates.
            pub const ALL: &'static [ParamKey] = &[$(ParamKey::$variant),*];

            /// The group of the parameter.
            pub fn group(self) -> Group {
                match self { $(ParamKey::$variant => Group::$group,)* }
            }

            /// Key, symbol, unit, meaning, the paper's value and the rule.
            pub fn info(self) -> &'static ParamInfo {
                match self {
                    $(ParamKey::$variant => {
                        const INFO: ParamInfo = ParamInfo {
                            key: concat!(registry!(@group $group), ".", $name),
                            name: $name,
                            symbol: $symbol,
                            unit: $unit,
                            meaning: $meaning,
                            paper: $paper,
                            rule: $rule,
                        };
                        &INFO
                    })*
                }
            }
        }
    };
    (@group Mechanical) => { "mechanical" };
    (@group Thermal) => { "thermal" };
    (@group Rates) => { "rates" };
}

registry! {
    M1 => Mechanical, "m1", "m1", "kg", 2.2, Rule::Positive, "inner caliper block mass";
    M2 => Mechanical, "m2", "m2", "kg", 0.22, Rule::Positive, "outer caliper block mass";
    M3 => Mechanical, "m3", "m3", "kg", 58.4, Rule::Positive, "disc mass (out-of-plane)";
    K1 => Mechanical, "k1", "k1", "N/m", 1.9e6, Rule::Positive, "caliper support stiffness";
    K2 => Mechanical, "k2", "k2", "N/m", 3.6e7, Rule::Positive, "inner-outer caliper bridge stiffness";
    K3 => Mechanical, "k3", "k3", "N/m", 1.81e8, Rule::Positive, "disc stiffness ((1,0) mode)";
    Ki => Mechanical, "ki", "ki", "N/m", 6.62e6, Rule::Positive, "inner pad contact stiffness";
    Ko => Mechanical, "ko", "ko", "N/m", 6.62e6, Rule::Positive, "outer pad contact stiffness";
    C1 => Mechanical, "c1", "c1", "N s/m", 273.8, Rule::NonNegative, "support damping";
    C2 => Mechanical, "c2", "c2", "N s/m", 114.8, Rule::NonNegative, "bridge damping";
    C3 => Mechanical, "c3", "c3", "N s/m", 8019.0, Rule::NonNegative, "disc damping";
    Ci => Mechanical, "ci", "ci", "N s/m", 53.9, Rule::NonNegative, "inner pad contact damping";
    Co => Mechanical, "co", "co", "N s/m", 53.9, Rule::NonNegative, "outer pad contact damping";
    V => Mechanical, "v", "v", "m/(N rev)", 9.34e-10, Rule::NonNegative,
        "thermal expansion per unit contact force and revolution";
    Mu => Thermal, "mu", "μ", "-", 0.3, Rule::NonNegative, "friction coefficient";
    PadForce => Thermal, "F", "F", "N", 2.83e3, Rule::Positive, "pad force";
    FrictionRadius => Thermal, "r", "r", "m", 0.2, Rule::Positive, "effective friction radius";
    Conductivity => Thermal, "lambda", "λ", "W/(m K)", 31.4, Rule::Positive, "conductivity of the disc";
    Density => Thermal, "rho", "ρ", "kg/m^3", 7180.0, Rule::Positive, "density of the disc";
    SpecificHeat => Thermal, "c", "c", "J/(kg K)", 695.0, Rule::Positive,
        "specific heat of the disc (Table 1 gives kJ/(kg K))";
    AmbientTemperature => Thermal, "T_inf", "T∞", "K", 293.0, Rule::Positive,
        "ambient and initial temperature";
    PadArea => Thermal, "A", "A", "m^2", 41.73e-4, Rule::Positive, "pad area";
    AirViscosity => Thermal, "nu0", "ν0", "m^2/s", 65.09e-6, Rule::Positive,
        "kinematic viscosity of air at film temperature";
    AirConductivity => Thermal, "lambda0", "λ0", "W/(m K)", 50.33e-3, Rule::NonNegative,
        "conductivity of air at film temperature";
    ConvectionCoefficient => Thermal, "f_pr", "f(Pr)", "-", 0.330, Rule::NonNegative,
        "rotating-disc convection coefficient";
    Emissivity => Thermal, "eps", "ε", "-", 0.2, Rule::UnitInterval, "emissivity";
    StefanBoltzmann => Thermal, "sigma_sb", "σ_SB", "W/(m^2 K^4)", 5.67e-8, Rule::NonNegative,
        "Stefan-Boltzmann constant";
    WallTemperature => Thermal, "T_w", "Tw", "K", 1073.0, Rule::Positive,
        "wall temperature for the air properties and the cooling check";
    Thickness => Thermal, "H", "H", "m", 0.028, Rule::Positive, "disc thickness";
    ExpansionCoefficient => Thermal, "a", "a", "1/K", 11e-6, Rule::NonNegative,
        "linear thermal expansion coefficient";
    Elements => Thermal, "n_elements", "n", "-", 221.0, Rule::Integer { min: 4, max: 10_000 },
        "elements through the thickness (two ghost nodes and two faces at least)";
    Alpha => Rates, "alpha", "α", "-", 1.0, Rule::Positive, "expansion rate α = u_out/u_in";
    Beta => Rates, "beta", "β", "-", 1.0, Rule::Positive, "shrinkage rate β = u'_in/u_out";
}

/// The derived diffusivity κ = λ/(ρc): shown with the parameters, accepted
/// in parameter files only as a check (it must agree within 1 %).
pub const DIFFUSIVITY: ParamInfo = ParamInfo {
    key: "thermal.kappa",
    name: "kappa",
    symbol: "κ",
    unit: "m^2/s",
    meaning: "diffusivity λ/(ρc), derived",
    paper: 6.30e-6,
    rule: Rule::Positive,
};

/// A key that is not in the registry.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown parameter `{key}`{hint}")]
pub struct UnknownKey {
    /// The key as given.
    pub key: String,
    /// A suggestion (", did you mean `mechanical.ki`?") or the list of groups.
    pub hint: String,
}

impl ParamKey {
    /// The parameters of one group, in registry order.
    pub fn in_group(group: Group) -> impl Iterator<Item = ParamKey> {
        Self::ALL.iter().copied().filter(move |k| k.group() == group)
    }

    /// The parameter of a full key (`mechanical.ki`). An unknown key gets a
    /// suggestion when one is close (`mechanical.kii`, `ki` alone).
    pub fn parse(key: &str) -> Result<Self, UnknownKey> {
        if let Some(found) = Self::ALL.iter().copied().find(|k| k.info().key == key) {
            return Ok(found);
        }
        let bare: Vec<ParamKey> = Self::ALL.iter().copied().filter(|k| k.info().name == key).collect();
        let hint = match bare.as_slice() {
            [one] => format!(", did you mean `{}`?", one.info().key),
            _ => match closest(key) {
                Some(k) => format!(", did you mean `{}`?", k.info().key),
                None => " (keys are mechanical.NAME, thermal.NAME, rates.alpha, rates.beta; \
                          `judder params` lists them)"
                    .to_owned(),
            },
        };
        Err(UnknownKey { key: key.to_owned(), hint })
    }

    /// The parameter `name` of a parameter-file section (`ki` in `mechanical`).
    pub fn in_section(group: Group, name: &str) -> Option<Self> {
        Self::in_group(group).find(|k| k.info().name == name)
    }

    /// Whether the value is a whole number (`n_elements`).
    pub fn is_integer(self) -> bool {
        matches!(self.info().rule, Rule::Integer { .. })
    }

    /// Checks a value against the parameter's rule.
    pub fn check(self, value: f64) -> Result<(), ParamError> {
        self.info().rule.check(self, value)
    }

    /// The value of a mechanical parameter in `m`; None for other groups.
    pub fn of_mechanical(self, m: &MechanicalParams) -> Option<f64> {
        Some(match self {
            ParamKey::M1 => m.m1,
            ParamKey::M2 => m.m2,
            ParamKey::M3 => m.m3,
            ParamKey::K1 => m.k1,
            ParamKey::K2 => m.k2,
            ParamKey::K3 => m.k3,
            ParamKey::Ki => m.ki,
            ParamKey::Ko => m.ko,
            ParamKey::C1 => m.c1,
            ParamKey::C2 => m.c2,
            ParamKey::C3 => m.c3,
            ParamKey::Ci => m.ci,
            ParamKey::Co => m.co,
            ParamKey::V => m.v,
            _ => return None,
        })
    }

    fn mechanical_field(self, m: &mut MechanicalParams) -> Option<&mut f64> {
        Some(match self {
            ParamKey::M1 => &mut m.m1,
            ParamKey::M2 => &mut m.m2,
            ParamKey::M3 => &mut m.m3,
            ParamKey::K1 => &mut m.k1,
            ParamKey::K2 => &mut m.k2,
            ParamKey::K3 => &mut m.k3,
            ParamKey::Ki => &mut m.ki,
            ParamKey::Ko => &mut m.ko,
            ParamKey::C1 => &mut m.c1,
            ParamKey::C2 => &mut m.c2,
            ParamKey::C3 => &mut m.c3,
            ParamKey::Ci => &mut m.ci,
            ParamKey::Co => &mut m.co,
            ParamKey::V => &mut m.v,
            _ => return None,
        })
    }

    /// The value of a thermal parameter in `t`; None for other groups.
    pub fn of_thermal(self, t: &ThermalParams) -> Option<f64> {
        Some(match self {
            ParamKey::Mu => t.mu,
            ParamKey::PadForce => t.pad_force,
            ParamKey::FrictionRadius => t.friction_radius,
            ParamKey::Conductivity => t.conductivity,
            ParamKey::Density => t.density,
            ParamKey::SpecificHeat => t.specific_heat,
            ParamKey::AmbientTemperature => t.ambient_temperature,
            ParamKey::PadArea => t.pad_area,
            ParamKey::AirViscosity => t.air_viscosity,
            ParamKey::AirConductivity => t.air_conductivity,
            ParamKey::ConvectionCoefficient => t.convection_coefficient,
            ParamKey::Emissivity => t.emissivity,
            ParamKey::StefanBoltzmann => t.stefan_boltzmann,
            ParamKey::WallTemperature => t.wall_temperature,
            ParamKey::Thickness => t.thickness,
            ParamKey::ExpansionCoefficient => t.expansion_coefficient,
            ParamKey::Elements => t.n_elements as f64,
            _ => return None,
        })
    }

    /// The value of a rate in `r`; None for other groups.
    pub fn of_rates(self, r: &ThermalRates) -> Option<f64> {
        match self {
            ParamKey::Alpha => Some(r.alpha),
            ParamKey::Beta => Some(r.beta),
            _ => None,
        }
    }

    /// The value of a mechanical or thermal parameter; None for the rates.
    pub fn of_params(self, p: &Params) -> Option<f64> {
        self.of_mechanical(&p.mechanical).or_else(|| self.of_thermal(&p.thermal))
    }

    /// Sets a mechanical or thermal parameter in `p` after checking its
    /// rule; `Ok(false)` (nothing changed) for a rate key.
    pub fn set_param(self, p: &mut Params, value: f64) -> Result<bool, ParamError> {
        if self.group() == Group::Rates {
            return Ok(false);
        }
        self.check(value)?;
        if let Some(field) = self.mechanical_field(&mut p.mechanical) {
            *field = value;
            return Ok(true);
        }
        let t = &mut p.thermal;
        let field = match self {
            ParamKey::Elements => {
                t.n_elements = value as usize;
                return Ok(true);
            }
            ParamKey::Mu => &mut t.mu,
            ParamKey::PadForce => &mut t.pad_force,
            ParamKey::FrictionRadius => &mut t.friction_radius,
            ParamKey::Conductivity => &mut t.conductivity,
            ParamKey::Density => &mut t.density,
            ParamKey::SpecificHeat => &mut t.specific_heat,
            ParamKey::AmbientTemperature => &mut t.ambient_temperature,
            ParamKey::PadArea => &mut t.pad_area,
            ParamKey::AirViscosity => &mut t.air_viscosity,
            ParamKey::AirConductivity => &mut t.air_conductivity,
            ParamKey::ConvectionCoefficient => &mut t.convection_coefficient,
            ParamKey::Emissivity => &mut t.emissivity,
            ParamKey::StefanBoltzmann => &mut t.stefan_boltzmann,
            ParamKey::WallTemperature => &mut t.wall_temperature,
            ParamKey::Thickness => &mut t.thickness,
            ParamKey::ExpansionCoefficient => &mut t.expansion_coefficient,
            _ => unreachable!("every thermal key is listed"),
        };
        *field = value;
        Ok(true)
    }

    /// Sets a rate in `r` after checking its rule; `Ok(false)` for other keys.
    pub fn set_rate(self, r: &mut ThermalRates, value: f64) -> Result<bool, ParamError> {
        let field = match self {
            ParamKey::Alpha => &mut r.alpha,
            ParamKey::Beta => &mut r.beta,
            _ => return Ok(false),
        };
        self.check(value)?;
        *field = value;
        Ok(true)
    }
}

/// The registered key nearest to `key` by edit distance, if it is close
/// (at most a third of the key's length away).
fn closest(key: &str) -> Option<ParamKey> {
    ParamKey::ALL
        .iter()
        .copied()
        .map(|k| (k, edit_distance(key, k.info().key)))
        .filter(|&(_, d)| 3 * d <= key.chars().count().max(3))
        .min_by_key(|&(k, d)| (d, k))
        .map(|(k, _)| k)
}

/// Levenshtein distance over characters.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let above = row[j + 1];
            row[j + 1] = (above + 1).min(row[j] + 1).min(diagonal + usize::from(ca != cb));
            diagonal = above;
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_are_unique_and_paper_values_are_the_paper_set() {
        let paper = Params::paper();
        let mut keys: Vec<&str> = ParamKey::ALL.iter().map(|k| k.info().key).collect();
        keys.sort_unstable();
        keys.dedup();
        assert_eq!(keys.len(), ParamKey::ALL.len());
        for &k in ParamKey::ALL {
            let value = k.of_params(&paper).or_else(|| k.of_rates(&ThermalRates::UNIT)).unwrap();
            assert_eq!(value, k.info().paper, "{}", k.info().key);
            assert!(k.check(value).is_ok(), "{}", k.info().key);
            assert_eq!(ParamKey::parse(k.info().key), Ok(k));
            assert_eq!(ParamKey::in_section(k.group(), k.info().name), Some(k));
        }
        assert_eq!(ParamKey::in_group(Group::Mechanical).count(), 14);
        assert_eq!(ParamKey::in_group(Group::Thermal).count(), 17);
    }

    #[test]
    fn set_then_get_round_trips_and_rules_are_enforced() {
        let mut p = Params::paper();
        let mut r = ThermalRates::UNIT;
        for &k in ParamKey::ALL {
            let v = match k.info().rule {
                Rule::Integer { .. } => 101.0,
                Rule::UnitInterval => 0.5,
                _ => 2.0 * k.info().paper,
            };
            let changed = k.set_param(&mut p, v).unwrap() || k.set_rate(&mut r, v).unwrap();
            assert!(changed, "{}", k.info().key);
            assert_eq!(k.of_params(&p).or_else(|| k.of_rates(&r)), Some(v));
        }
        let err = ParamKey::Ki.set_param(&mut p, -1.0).unwrap_err();
        assert!(err.to_string().contains("mechanical.ki"), "{err}");
        assert!(ParamKey::Elements.set_param(&mut p, 10.5).is_err());
        assert!(ParamKey::Elements.set_param(&mut p, 3.0).is_err());
        assert!(ParamKey::Emissivity.set_param(&mut p, 1.5).is_err());
        assert!(ParamKey::C1.set_param(&mut p, 0.0).is_ok());
        assert!(ParamKey::M1.set_param(&mut p, f64::NAN).is_err());
        let err = ParamKey::K3.set_param(&mut p, 1e300).unwrap_err();
        assert!(matches!(err, ParamError::Implausible { name: "mechanical.k3", .. }), "{err}");
        assert!(ParamKey::Elements.set_param(&mut p, 1e6).is_err());
        assert!(ParamKey::Beta.set_rate(&mut r, 0.0).is_err());
    }

    #[test]
    fn unknown_keys_get_suggestions() {
        let err = ParamKey::parse("ki").unwrap_err();
        assert!(err.to_string().contains("did you mean `mechanical.ki`"), "{err}");
        let err = ParamKey::parse("mechanical.kii").unwrap_err();
        assert!(err.to_string().contains("did you mean `mechanical.ki`"), "{err}");
        let err = ParamKey::parse("electrical.volts").unwrap_err();
        assert!(err.to_string().contains("judder params"), "{err}");
    }
}
