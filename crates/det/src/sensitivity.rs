//! Derivatives of a characteristic root with respect to the parameters.
//!
//! For a simple root s of f(s; θ) = det A(s; θ), implicit differentiation
//! gives ds/dθ = −(∂f/∂θ)/(∂f/∂s). At a root f = 0, and with x the right
//! and y the left null vector of A (A x = 0, yᵀ A = 0), adj A = c·x yᵀ, so
//! that ∂f/∂θ = tr(adj A ∂A/∂θ) = c·yᵀ(∂A/∂θ)x and
//!
//! ```text
//! ds/dθ = −yᵀ (∂A/∂θ) x / yᵀ (∂A/∂s) x
//! ```
//!
//! (the first-order perturbation of a nonlinear eigenvalue; e.g. Güttel &
//! Tisseur, "The nonlinear eigenvalue problem", Acta Numerica 26, 2017,
//! §2.3). Every ∂A/∂θ is the analytic derivative of the entries of docs/model.md
//! §5. The denominator vanishes at a double root: the
//! [`RootDerivatives::condition`] figure |y|·|(∂A/∂s)x| / |yᵀ(∂A/∂s)x|
//! (≥ 1, rows equilibrated) says how close the root is to one.

use std::f64::consts::TAU;

use judder_model::{Group, ParamKey};
use num_complex::Complex64;

use crate::lu::{self, Dense};
use crate::matrix::{CharacteristicMatrix, DIM};

/// Condition figure above which a root is treated as (numerically) double
/// and its derivatives are not reported: the thermal pair at very low speed
/// with weak coupling, 1e-6 apart, has ~1e6; a true double root ~1e16.
pub const ILL_CONDITIONED: f64 = 1e10;

/// What a root can be differentiated with respect to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Parameter {
    /// A mechanical parameter (`mechanical.*`) or a thermal rate
    /// (`rates.alpha`, `rates.beta`); thermal-model parameters do not enter
    /// A(s) (they act through α, β).
    Key(ParamKey),
    /// The rotation speed f, Hz (ω = 2πf enters through p = sω).
    SpeedHz,
}

impl Parameter {
    /// Every parameter of A(s): the mechanical keys, α, β and the speed.
    pub fn all() -> Vec<Parameter> {
        ParamKey::ALL
            .iter()
            .filter(|k| k.group() != Group::Thermal)
            .map(|&k| Parameter::Key(k))
            .chain([Parameter::SpeedHz])
            .collect()
    }

    /// The name used in output: the registry key, or `speed_hz`.
    pub fn name(self) -> &'static str {
        match self {
            Parameter::Key(k) => k.info().key,
            Parameter::SpeedHz => "speed_hz",
        }
    }
}

/// The null vectors of A at a root and the denominator yᵀ(∂A/∂s)x, shared
/// by the derivatives with respect to every parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RootDerivatives {
    s: Complex64,
    right: [Complex64; DIM],
    left: [Complex64; DIM],
    /// Row equilibration of A: the left null vector is that of the scaled rows.
    row_scale: [f64; DIM],
    denominator: Complex64,
    /// |y|·|(∂A/∂s)x| / |yᵀ(∂A/∂s)x| (≥ 1) on the row-equilibrated matrix:
    /// the secant of the angle between the left null vector and (∂A/∂s)x,
    /// infinite at a double root.
    pub condition: f64,
}

fn bilinear(y: &[Complex64; DIM], a: &Dense, x: &[Complex64; DIM]) -> Complex64 {
    let mut sum = Complex64::default();
    for i in 0..DIM {
        let mut row = Complex64::default();
        for j in 0..DIM {
            row += a[i][j] * x[j];
        }
        sum += y[i] * row;
    }
    sum
}

fn norm(v: &[Complex64; DIM]) -> f64 {
    v.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt()
}

impl RootDerivatives {
    /// Prepares the derivatives of the root `s` of `matrix` (s must be a
    /// root: the null vectors are meaningful only there).
    pub fn at(matrix: &CharacteristicMatrix, s: Complex64) -> Self {
        let (a, da, _) = matrix.scaled_matrices(s);
        // Row equilibration, so that the condition figure does not see the
        // ten orders of magnitude between the stiffness and thermal rows.
        let row_scale: [f64; DIM] = std::array::from_fn(|i| {
            let largest = a[i].iter().map(|z| z.norm()).fold(0.0, f64::max);
            if largest > 0.0 { 1.0 / largest } else { 1.0 }
        });
        let a: Dense = std::array::from_fn(|i| a[i].map(|z| z * row_scale[i]));
        let da: Dense = std::array::from_fn(|i| da[i].map(|z| z * row_scale[i]));
        let mut right_a = a;
        let (right, _) = lu::null_vector(&mut right_a);
        let mut transposed: Dense = std::array::from_fn(|i| std::array::from_fn(|j| a[j][i]));
        let (left, _) = lu::null_vector(&mut transposed);
        let denominator = bilinear(&left, &da, &right);
        let da_x: [Complex64; DIM] = std::array::from_fn(|i| (0..DIM).map(|j| da[i][j] * right[j]).sum());
        let scale = norm(&left) * norm(&da_x);
        let condition =
            if denominator == Complex64::default() { f64::INFINITY } else { scale / denominator.norm() };
        Self { s, right, left, row_scale, denominator, condition }
    }

    /// Whether the root is too close to a double root for its derivatives
    /// to mean anything ([`ILL_CONDITIONED`]).
    pub fn ill_conditioned(&self) -> bool {
        self.condition.is_nan() || self.condition >= ILL_CONDITIONED
    }

    /// ds/dθ of the root, per unit of θ in SI (per Hz for the speed).
    pub fn ds(&self, matrix: &CharacteristicMatrix, parameter: Parameter) -> Complex64 {
        let partial = matrix.scaled_parameter_derivative(self.s, parameter);
        let partial: Dense = std::array::from_fn(|i| partial[i].map(|z| z * self.row_scale[i]));
        -bilinear(&self.left, &partial, &self.right) / self.denominator
    }

    /// d(growth rate σω)/dθ, 1/s per unit of θ, and d(judder frequency
    /// Im(s)·f)/dθ, Hz per unit of θ. For the speed itself the explicit
    /// dependence of σω = σ·2πf and Im(s)·f on f is included.
    pub fn growth_and_frequency(&self, matrix: &CharacteristicMatrix, parameter: Parameter) -> (f64, f64) {
        let ds = self.ds(matrix, parameter);
        let f = matrix.speed_hz();
        let (mut growth, mut frequency) = (TAU * f * ds.re, f * ds.im);
        if parameter == Parameter::SpeedHz {
            growth += TAU * self.s.re;
            frequency += self.s.im;
        }
        (growth, frequency)
    }
}

impl CharacteristicMatrix {
    /// ∂A/∂θ at s for one parameter, with the thermal columns scaled as in
    /// [`CharacteristicMatrix::scaled_matrices`].
    pub(crate) fn scaled_parameter_derivative(&self, s: Complex64, parameter: Parameter) -> Dense {
        let m = self.params();
        let rates = self.rates();
        let p = s * self.omega();
        let (e, _) = self.scaled_delay_factor(s);
        let zero = Complex64::default();
        let mut d: Dense = [[zero; DIM]; DIM];
        let av = rates.alpha * m.v;
        let ki = p * m.ci + m.ki;
        let ko = p * m.co + m.ko;
        // ê = βE/c; the thermal columns (3, 4) carry the 1/c of the scaling.
        let inner = |d: &mut Dense, dk: Complex64| {
            d[0][0] += dk;
            d[0][2] -= dk;
            d[0][3] -= e * dk;
            d[2][0] -= dk;
            d[2][2] += dk;
            d[2][3] += e * dk;
            d[3][0] += dk * av;
            d[3][2] -= dk * av;
            d[3][3] -= e * av * dk;
        };
        let outer = |d: &mut Dense, dk: Complex64| {
            d[1][1] += dk;
            d[1][2] -= dk;
            d[1][4] += e * dk;
            d[2][1] -= dk;
            d[2][2] += dk;
            d[2][4] -= e * dk;
            d[4][1] -= dk * av;
            d[4][2] += dk * av;
            d[4][4] -= e * av * dk;
        };
        let one = Complex64::new(1.0, 0.0);
        let bridge = |d: &mut Dense, dc: Complex64| {
            d[0][0] += dc;
            d[0][1] -= dc;
            d[1][0] -= dc;
            d[1][1] += dc;
        };
        // d(αv)/dθ times the v-terms of rows 13, 14.
        let coupling = |d: &mut Dense, dav: f64| {
            d[3][0] += ki * dav;
            d[3][2] -= ki * dav;
            d[3][3] -= e * ki * dav;
            d[4][1] -= ko * dav;
            d[4][2] += ko * dav;
            d[4][4] -= e * ko * dav;
        };
        match parameter {
            Parameter::Key(key) => match key {
                ParamKey::M1 => d[0][0] = p * p,
                ParamKey::M2 => d[1][1] = p * p,
                ParamKey::M3 => d[2][2] = p * p,
                ParamKey::K1 => d[0][0] = one,
                ParamKey::C1 => d[0][0] = p,
                ParamKey::K2 => bridge(&mut d, one),
                ParamKey::C2 => bridge(&mut d, p),
                ParamKey::K3 => d[2][2] = one,
                ParamKey::C3 => d[2][2] = p,
                ParamKey::Ki => inner(&mut d, one),
                ParamKey::Ci => inner(&mut d, p),
                ParamKey::Ko => outer(&mut d, one),
                ParamKey::Co => outer(&mut d, p),
                ParamKey::V => coupling(&mut d, rates.alpha),
                ParamKey::Alpha => coupling(&mut d, m.v),
                ParamKey::Beta => {
                    // ∂(βE)/∂β = E; ê/β is the scaled E.
                    let e_beta = e / rates.beta;
                    d[0][3] = -e_beta * ki;
                    d[1][4] = e_beta * ko;
                    d[2][3] = e_beta * ki;
                    d[2][4] = -e_beta * ko;
                    d[3][3] = -e_beta * (ki * av + 1.0);
                    d[4][4] = -e_beta * (ko * av + 1.0);
                }
                // Thermal-model parameters do not enter A(s).
                _ => {}
            },
            Parameter::SpeedHz => {
                // ∂A/∂f = ∂A/∂p · ∂p/∂f with p = s·2πf, and
                // ∂A/∂p = (dA/ds + 2πE ∂A/∂E)/ω.
                let (_, da, _) = self.scaled_matrices(s);
                let mut ae: Dense = [[zero; DIM]; DIM];
                // 2πE·∂A/∂E, scaled: 2π ê times the E-coefficients.
                let te = e * TAU;
                ae[0][3] = -te * ki;
                ae[1][4] = te * ko;
                ae[2][3] = te * ki;
                ae[2][4] = -te * ko;
                ae[3][3] = -te * (ki * av + 1.0);
                ae[4][4] = -te * (ko * av + 1.0);
                let dp_df = s * TAU;
                for i in 0..DIM {
                    for j in 0..DIM {
                        d[i][j] = (da[i][j] + ae[i][j]) / self.omega() * dp_df;
                    }
                }
            }
        }
        d
    }
}

#[cfg(test)]
mod tests {
    use judder_model::{MechanicalParams, ThermalRates};

    use super::*;
    use crate::{DEFAULT_SIGMA_RANGE, RootOptions, solve_strip};

    fn matrix(params: &MechanicalParams, speed: f64, rates: ThermalRates) -> CharacteristicMatrix {
        CharacteristicMatrix::new(params, speed, rates).unwrap()
    }

    /// The root of strip `n` nearest `near` for perturbed inputs.
    fn root_near(
        params: &MechanicalParams,
        speed: f64,
        rates: ThermalRates,
        n: u32,
        near: Complex64,
    ) -> Complex64 {
        let m = matrix(params, speed, rates);
        let strip = solve_strip(&m, n, DEFAULT_SIGMA_RANGE, &[near], &RootOptions::default()).unwrap();
        assert!(strip.certified());
        strip
            .roots
            .iter()
            .map(|r| r.s)
            .min_by(|a, b| (a - near).norm().total_cmp(&(b - near).norm()))
            .unwrap()
    }

    fn perturbed(
        params: &MechanicalParams,
        speed: f64,
        rates: ThermalRates,
        parameter: Parameter,
        h: f64,
    ) -> (MechanicalParams, f64, ThermalRates) {
        let (mut p, mut f, mut r) = (*params, speed, rates);
        match parameter {
            Parameter::Key(k) => {
                let base = k.of_mechanical(&p).or_else(|| k.of_rates(&r)).unwrap();
                let mut full = judder_model::Params { mechanical: p, ..judder_model::Params::paper() };
                let set = k.set_param(&mut full, base + h).unwrap() || k.set_rate(&mut r, base + h).unwrap();
                assert!(set);
                p = full.mechanical;
            }
            Parameter::SpeedHz => f += h,
        }
        (p, f, r)
    }

    #[test]
    fn derivatives_match_central_differences_for_every_parameter() {
        let mut asym = MechanicalParams::paper();
        asym.ki = 7.5e6;
        asym.co = 40.0;
        let cases = [
            (MechanicalParams::paper(), 41.39, ThermalRates::UNIT, 10),
            (asym, 37.2, ThermalRates { alpha: 1.00002, beta: 0.99995 }, 11),
        ];
        for (params, speed, rates, n) in cases {
            let m = matrix(&params, speed, rates);
            let strip = solve_strip(&m, n, DEFAULT_SIGMA_RANGE, &[], &RootOptions::default()).unwrap();
            for root in &strip.roots {
                let d = RootDerivatives::at(&m, root.s);
                assert!(!d.ill_conditioned(), "{d:?}");
                for parameter in Parameter::all() {
                    let analytic = d.ds(&m, parameter);
                    let base = match parameter {
                        Parameter::Key(k) => k.of_mechanical(&params).or_else(|| k.of_rates(&rates)).unwrap(),
                        Parameter::SpeedHz => speed,
                    };
                    let h = 1e-6 * base.abs().max(1e-300);
                    let (pp, fp, rp) = perturbed(&params, speed, rates, parameter, h);
                    let (pm, fm, rm) = perturbed(&params, speed, rates, parameter, -h);
                    let fd =
                        (root_near(&pp, fp, rp, n, root.s) - root_near(&pm, fm, rm, n, root.s)) / (2.0 * h);
                    let scale = analytic.norm().max(fd.norm());
                    assert!(
                        (analytic - fd).norm() <= 1e-5 * scale + 1e-7 / base.abs().max(1e-300),
                        "{} at {speed} Hz N = {n}, root {}: analytic {analytic} vs fd {fd}",
                        parameter.name(),
                        root.s
                    );
                }
            }
        }
    }
}
