use crate::{Group, ParamError, ParamKey};

/// Mechanical parameters of the 3-degree-of-freedom caliper/disc model
/// (Table 2 of the paper, docs/model.md §3).
///
/// Inner (`i`) and outer (`o`) pad contacts are separate parameters: an
/// asymmetric pad pair is a real design question.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MechanicalParams {
    /// Inner caliper block mass m1, kg.
    pub m1: f64,
    /// Outer caliper block mass m2, kg.
    pub m2: f64,
    /// Disc (out-of-plane) modal mass m3, kg.
    pub m3: f64,
    /// Caliper support stiffness k1, N/m.
    pub k1: f64,
    /// Inner–outer caliper bridge stiffness k2, N/m.
    pub k2: f64,
    /// Disc stiffness of the (1,0) mode k3, N/m.
    pub k3: f64,
    /// Inner pad contact stiffness ki, N/m.
    pub ki: f64,
    /// Outer pad contact stiffness ko, N/m.
    pub ko: f64,
    /// Support damping c1, N·s/m.
    pub c1: f64,
    /// Bridge damping c2, N·s/m.
    pub c2: f64,
    /// Disc damping c3, N·s/m.
    pub c3: f64,
    /// Inner pad contact damping ci, N·s/m.
    pub ci: f64,
    /// Outer pad contact damping co, N·s/m.
    pub co: f64,
    /// Thermal expansion per unit contact force per revolution v, m/(N·rev).
    pub v: f64,
}

impl MechanicalParams {
    /// The paper's values, Table 2.
    pub fn paper() -> Self {
        Self {
            m1: 2.2,
            m2: 0.22,
            m3: 58.4,
            k1: 1.9e6,
            k2: 3.6e7,
            k3: 1.81e8,
            ki: 6.62e6,
            ko: 6.62e6,
            c1: 273.8,
            c2: 114.8,
            c3: 8019.0,
            ci: 53.9,
            co: 53.9,
            v: 9.34e-10,
        }
    }

    /// Checks every value against its rule in the registry ([`ParamKey`]):
    /// finite; masses and stiffnesses positive; damping and the expansion
    /// coefficient `v` not negative.
    pub fn validate(&self) -> Result<(), ParamError> {
        ParamKey::in_group(Group::Mechanical).try_for_each(|k| {
            k.check(k.of_mechanical(self).expect("a mechanical key has a mechanical value"))
        })
    }
}

/// Thermal parameters of the Section 2 finite-difference model
/// (Table 1 of the paper, docs/model.md §3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThermalParams {
    /// Friction coefficient μ, dimensionless.
    pub mu: f64,
    /// Pad force F, N.
    pub pad_force: f64,
    /// Effective friction radius r, m.
    pub friction_radius: f64,
    /// Thermal conductivity of the disc λ, W/(m·K).
    pub conductivity: f64,
    /// Density of the disc ρ, kg/m³.
    pub density: f64,
    /// Specific heat of the disc c, J/(kg·K) (Table 1 gives kJ/(kg·K)).
    pub specific_heat: f64,
    /// Ambient and initial temperature T∞, K.
    pub ambient_temperature: f64,
    /// Pad area A, m².
    pub pad_area: f64,
    /// Kinematic viscosity of air at film temperature ν0, m²/s.
    pub air_viscosity: f64,
    /// Conductivity of air at film temperature λ0, W/(m·K).
    pub air_conductivity: f64,
    /// Rotating-disc convection coefficient f(Pr), dimensionless.
    pub convection_coefficient: f64,
    /// Emissivity of the disc surface ε, dimensionless, in (0, 1].
    pub emissivity: f64,
    /// Stefan–Boltzmann constant σ_SB, W/(m²·K⁴).
    pub stefan_boltzmann: f64,
    /// Wall temperature Tw used for the cooling-loss check, K.
    pub wall_temperature: f64,
    /// Disc thickness H, m (the ventilated disc treated as solid).
    pub thickness: f64,
    /// Linear thermal expansion coefficient a, 1/K.
    pub expansion_coefficient: f64,
    /// Number of elements n through the thickness: nodes 0..=n, of which
    /// 0 and n are ghost nodes and 1, n−1 the faces. At least 4.
    pub n_elements: usize,
}

impl ThermalParams {
    /// The paper's values, Table 1 (c converted to J/(kg·K)).
    pub fn paper() -> Self {
        Self {
            mu: 0.3,
            pad_force: 2.83e3,
            friction_radius: 0.2,
            conductivity: 31.4,
            density: 7180.0,
            specific_heat: 695.0,
            ambient_temperature: 293.0,
            pad_area: 41.73e-4,
            air_viscosity: 65.09e-6,
            air_conductivity: 50.33e-3,
            convection_coefficient: 0.330,
            emissivity: 0.2,
            stefan_boltzmann: 5.67e-8,
            wall_temperature: 1073.0,
            thickness: 0.028,
            expansion_coefficient: 11e-6,
            n_elements: 221,
        }
    }

    /// Thermal diffusivity κ = λ/(ρc), m²/s (Eq. 4; 6.29e-6 for the paper's
    /// values, which Table 1 rounds to 6.30e-6).
    pub fn diffusivity(&self) -> f64 {
        self.conductivity / (self.density * self.specific_heat)
    }

    /// Checks every value against its rule in the registry ([`ParamKey`]):
    /// finite; material constants, geometry and loads positive; emissivity
    /// in [0, 1]; at least 4 elements.
    pub fn validate(&self) -> Result<(), ParamError> {
        ParamKey::in_group(Group::Thermal)
            .try_for_each(|k| k.check(k.of_thermal(self).expect("a thermal key has a thermal value")))
    }
}

/// Expansion rate α and shrinkage rate β of Eq. (9), dimensionless.
///
/// α multiplies the thermal expansion fed back by the pads, β the expansion
/// that survives one revolution of cooling. The paper's stability figures use
/// α = β = 1; the Section 2 model gives values within ~1e-5 of 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThermalRates {
    /// Expansion rate α = u_out/u_in, dimensionless, > 0.
    pub alpha: f64,
    /// Shrinkage rate β = u'_in/u_out, dimensionless, > 0.
    pub beta: f64,
}

impl ThermalRates {
    /// α = β = 1, the rates behind the paper's Fig. 6 (docs/model.md §5).
    pub const UNIT: Self = Self { alpha: 1.0, beta: 1.0 };

    /// Checks that both rates are finite and positive.
    pub fn validate(&self) -> Result<(), ParamError> {
        ParamKey::in_group(Group::Rates)
            .try_for_each(|k| k.check(k.of_rates(self).expect("a rate key has a rate value")))
    }
}

/// The vehicle a disc turns in, for showing rotation speeds as road speeds.
/// Not part of the model: only a unit conversion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vehicle {
    /// Rolling radius of the tyre, m (0.05 to 2).
    pub rolling_radius_m: f64,
}

impl Vehicle {
    /// Plausible rolling radii, m: a scooter's to a truck's.
    pub const RADIUS_RANGE_M: (f64, f64) = (0.05, 2.0);

    /// Checks the rolling radius.
    pub fn validate(&self) -> Result<(), ParamError> {
        let (lo, hi) = Self::RADIUS_RANGE_M;
        if self.rolling_radius_m.is_finite() && (lo..=hi).contains(&self.rolling_radius_m) {
            Ok(())
        } else {
            Err(ParamError::Rule {
                name: "vehicle.rolling_radius_m",
                what: "rolling radius of the tyre",
                rule: format!("from {lo} to {hi} m"),
                value: self.rolling_radius_m,
            })
        }
    }

    /// Road speed of a wheel turning at `speed_hz`, km/h.
    pub fn kmh(&self, speed_hz: f64) -> f64 {
        speed_hz * std::f64::consts::TAU * self.rolling_radius_m * 3.6
    }

    /// Rotation speed of the wheel at road speed `kmh`, Hz.
    pub fn hz(&self, kmh: f64) -> f64 {
        kmh / (3.6 * std::f64::consts::TAU * self.rolling_radius_m)
    }
}

/// The whole parameter set: mechanical (Table 2) and thermal (Table 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Params {
    /// Caliper/disc model, Table 2.
    pub mechanical: MechanicalParams,
    /// Disc temperature model, Table 1.
    pub thermal: ThermalParams,
}

impl Params {
    /// The paper's parameter set, Tables 1 and 2.
    pub fn paper() -> Self {
        Self { mechanical: MechanicalParams::paper(), thermal: ThermalParams::paper() }
    }

    /// Validates both parts; the error names the first broken rule.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.mechanical.validate()?;
        self.thermal.validate()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_set_is_valid() {
        Params::paper().validate().unwrap();
        ThermalRates::UNIT.validate().unwrap();
    }

    #[test]
    fn paper_diffusivity_matches_table_1() {
        // Table 1 gives 6.30e-6 m²/s; λ/(ρc) = 6.292e-6.
        let kappa = ThermalParams::paper().diffusivity();
        assert!((kappa - 6.2925e-6).abs() < 1e-9, "{kappa}");
    }

    #[test]
    fn negative_mass_is_named() {
        let mut p = MechanicalParams::paper();
        p.m2 = -0.22;
        let err = p.validate().unwrap_err();
        assert!(matches!(err, ParamError::Rule { name: "mechanical.m2", .. }));
        assert!(err.to_string().contains("m2"));
    }

    #[test]
    fn negative_damping_and_nan_are_rejected() {
        let mut p = MechanicalParams::paper();
        p.co = -1.0;
        assert!(matches!(p.validate(), Err(ParamError::Rule { name: "mechanical.co", .. })));
        let mut p = MechanicalParams::paper();
        p.k3 = f64::NAN;
        assert!(matches!(p.validate(), Err(ParamError::NotFinite { name: "mechanical.k3", .. })));
        let mut p = MechanicalParams::paper();
        p.c1 = f64::INFINITY;
        assert!(matches!(p.validate(), Err(ParamError::NotFinite { name: "mechanical.c1", .. })));
    }

    #[test]
    fn thermal_rules() {
        let mut t = ThermalParams::paper();
        t.conductivity = 0.0;
        assert!(matches!(t.validate(), Err(ParamError::Rule { name: "thermal.lambda", .. })));
        let mut t = ThermalParams::paper();
        t.n_elements = 3;
        assert!(matches!(t.validate(), Err(ParamError::Rule { name: "thermal.n_elements", .. })));
        let mut t = ThermalParams::paper();
        t.emissivity = 1.5;
        assert!(matches!(t.validate(), Err(ParamError::Rule { name: "thermal.eps", .. })));
        let rates = ThermalRates { alpha: 0.0, beta: 1.0 };
        assert!(rates.validate().is_err());
    }
}
