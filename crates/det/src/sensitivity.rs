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
//! §2.3). Every ∂A/∂θ of docs/model.md §5 has rank one or two, so each
//! numerator is a product of two short sums of null-vector entries: one
//! pair of null vectors gives the derivatives for every parameter in about
//! the time of two 5×5 eliminations. The denominator vanishes at a double
//! root: the [`RootDerivatives::condition`] figure |y|·|(∂A/∂s)x| /
//! |yᵀ(∂A/∂s)x| (≥ 1, rows equilibrated) says how close the root is to one.

use std::f64::consts::TAU;

use judder_model::{Group, MechanicalParams, ParamKey, ThermalRates};
use num_complex::Complex64;
use thiserror::Error;

use crate::lu::{self, Dense};
use crate::matrix::{CharacteristicMatrix, DIM};
use crate::newton::{NewtonOptions, newton};
use crate::{DetError, Region};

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

    /// The parameter named `name` ([`Parameter::name`]), if it enters A(s).
    pub fn from_name(name: &str) -> Option<Parameter> {
        Parameter::all().into_iter().find(|p| p.name() == name)
    }

    /// The SI unit of the parameter (`Hz` for the speed).
    pub fn unit(self) -> &'static str {
        match self {
            Parameter::Key(k) => k.info().unit,
            Parameter::SpeedHz => "Hz",
        }
    }

    /// The parameter's value at an operating point.
    pub fn value(self, matrix: &CharacteristicMatrix) -> f64 {
        match self {
            Parameter::Key(k) => {
                k.of_mechanical(matrix.params()).or_else(|| k.of_rates(&matrix.rates())).unwrap_or(0.0)
            }
            Parameter::SpeedHz => matrix.speed_hz(),
        }
    }
}

/// The null vectors of A at a root reduced to the few products every
/// ∂f/∂θ is made of, and the denominator yᵀ(∂A/∂s)x.
///
/// With x̃ the right null vector of Ã = A C⁻¹ (thermal columns scaled, as
/// in [`CharacteristicMatrix::scaled_matrices`]), y the left one of the
/// row-equilibrated Ã times the row scales, ê = βe^{−2πs}/c and the
/// contact stiffnesses Kᵢ = ki + p·ci, Kₒ = ko + p·co:
/// the inner contact enters A as (1, 0, −1, αv, 0)ᵀ(1, 0, −1, −ê, 0), the
/// outer as (0, 1, −1, 0, −αv)ᵀ(0, 1, −1, 0, ê), the bridge as
/// (1, −1)ᵀ(1, −1), the coupling αv in rows 13–14 and the delay βE in
/// columns 13–14.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RootDerivatives {
    s: Complex64,
    speed_hz: f64,
    /// p = sω, 1/s.
    p: Complex64,
    alpha: f64,
    beta: f64,
    v: f64,
    /// y₁x₁, y₂x₂, y₃x₃: the masses, the support and the disc.
    diagonal: [Complex64; 3],
    /// (y₁ − y₂)(x₁ − x₂): the bridge.
    bridge: Complex64,
    /// (y₁ − y₃ + αv·y₄)(x₁ − x₃ − ê x₄): the inner contact.
    inner: Complex64,
    /// (y₂ − y₃ − αv·y₅)(x₂ − x₃ + ê x₅): the outer contact.
    outer: Complex64,
    /// Kᵢ y₄ (x₁ − x₃ − ê x₄) − Kₒ y₅ (x₂ − x₃ + ê x₅): ∂/∂(αv).
    coupling: Complex64,
    /// ê·[x₄(Kᵢ(y₃ − y₁) − (1 + αvKᵢ) y₄) + x₅(Kₒ(y₂ − y₃) − (1 + αvKₒ) y₅)]:
    /// βE ∂/∂(βE).
    delay: Complex64,
    /// yᵀ(∂Ã/∂s)x̃.
    denominator: Complex64,
    /// |y|·|(∂A/∂s)x| / |yᵀ(∂A/∂s)x| (≥ 1) on the row-equilibrated matrix:
    /// the secant of the angle between the left null vector and (∂A/∂s)x,
    /// infinite at a double root.
    pub condition: f64,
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
        let mut right_a = a;
        let (x, _) = lu::null_vector(&mut right_a);
        let mut transposed: Dense = std::array::from_fn(|i| std::array::from_fn(|j| a[j][i]));
        let (left, _) = lu::null_vector(&mut transposed);
        let y: [Complex64; DIM] = std::array::from_fn(|i| left[i] * row_scale[i]);

        let da_x: [Complex64; DIM] = std::array::from_fn(|i| (0..DIM).map(|j| da[i][j] * x[j]).sum());
        let denominator: Complex64 = (0..DIM).map(|i| y[i] * da_x[i]).sum();
        let scaled_da_x: [Complex64; DIM] = std::array::from_fn(|i| da_x[i] * row_scale[i]);
        let scale = norm(&left) * norm(&scaled_da_x);
        let condition =
            if denominator == Complex64::default() { f64::INFINITY } else { scale / denominator.norm() };

        let m = matrix.params();
        let rates = matrix.rates();
        let p = s * matrix.omega();
        let (e, _) = matrix.scaled_delay_factor(s);
        let av = rates.alpha * m.v;
        let k_inner = p * m.ci + m.ki;
        let k_outer = p * m.co + m.ko;
        let w_inner = x[0] - x[2] - e * x[3];
        let w_outer = x[1] - x[2] + e * x[4];
        let delay = e
            * (x[3] * (k_inner * (y[2] - y[0]) - (k_inner * av + 1.0) * y[3])
                + x[4] * (k_outer * (y[1] - y[2]) - (k_outer * av + 1.0) * y[4]));
        Self {
            s,
            speed_hz: matrix.speed_hz(),
            p,
            alpha: rates.alpha,
            beta: rates.beta,
            v: m.v,
            diagonal: [y[0] * x[0], y[1] * x[1], y[2] * x[2]],
            bridge: (y[0] - y[1]) * (x[0] - x[1]),
            inner: (y[0] - y[2] + av * y[3]) * w_inner,
            outer: (y[1] - y[2] - av * y[4]) * w_outer,
            coupling: k_inner * y[3] * w_inner - k_outer * y[4] * w_outer,
            delay,
            denominator,
            condition,
        }
    }

    /// Whether the root is too close to a double root for its derivatives
    /// to mean anything ([`ILL_CONDITIONED`]).
    pub fn ill_conditioned(&self) -> bool {
        self.condition.is_nan() || self.condition >= ILL_CONDITIONED
    }

    /// yᵀ(∂A/∂θ)x for one parameter (thermal columns scaled).
    fn numerator(&self, parameter: Parameter) -> Complex64 {
        let (p, [y1x1, y2x2, y3x3]) = (self.p, self.diagonal);
        let zero = Complex64::default();
        match parameter {
            Parameter::Key(key) => match key {
                ParamKey::M1 => p * p * y1x1,
                ParamKey::M2 => p * p * y2x2,
                ParamKey::M3 => p * p * y3x3,
                ParamKey::K1 => y1x1,
                ParamKey::C1 => p * y1x1,
                ParamKey::K2 => self.bridge,
                ParamKey::C2 => p * self.bridge,
                ParamKey::K3 => y3x3,
                ParamKey::C3 => p * y3x3,
                ParamKey::Ki => self.inner,
                ParamKey::Ci => p * self.inner,
                ParamKey::Ko => self.outer,
                ParamKey::Co => p * self.outer,
                ParamKey::V => self.alpha * self.coupling,
                ParamKey::Alpha => self.v * self.coupling,
                ParamKey::Beta => self.delay / self.beta,
                // Thermal-model parameters do not enter A(s).
                _ => zero,
            },
            // ∂A/∂f = ∂A/∂p · ∂p/∂f with p = s·2πf, where
            // ∂A/∂p = (dA/ds + 2π E ∂A/∂E)/ω and ∂p/∂f = 2πs: the numerator
            // is (yᵀ dA/ds x + 2π·delay)·s/f.
            Parameter::SpeedHz => (self.denominator + TAU * self.delay) * (self.s / self.speed_hz),
        }
    }

    /// ds/dθ of the root, per unit of θ in SI (per Hz for the speed).
    pub fn ds(&self, parameter: Parameter) -> Complex64 {
        -self.numerator(parameter) / self.denominator
    }

    /// d(growth rate σω)/dθ, 1/s per unit of θ, and d(judder frequency
    /// Im(s)·f)/dθ, Hz per unit of θ. For the speed itself the explicit
    /// dependence of σω = σ·2πf and Im(s)·f on f is included.
    pub fn growth_and_frequency(&self, parameter: Parameter) -> (f64, f64) {
        let ds = self.ds(parameter);
        let f = self.speed_hz;
        let (mut growth, mut frequency) = (TAU * f * ds.re, f * ds.im);
        if parameter == Parameter::SpeedHz {
            growth += TAU * self.s.re;
            frequency += self.s.im;
        }
        (growth, frequency)
    }
}

/// How the growth and frequency of one root change with one parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParameterSensitivity {
    /// The parameter.
    pub parameter: Parameter,
    /// Its value at the operating point, SI.
    pub value: f64,
    /// d(growth rate σω)/dθ, 1/s per unit of θ.
    pub d_growth_per_s: f64,
    /// d(judder frequency)/dθ, Hz per unit of θ.
    pub d_frequency_hz: f64,
    /// The change of the growth for +1 % of θ, 0.01·θ·d(growth)/dθ, 1/s:
    /// comparable across parameters of different units.
    pub growth_change_per_percent: f64,
}

impl RootDerivatives {
    /// The sensitivities of the root to every parameter of A(s) (the speed
    /// included), ranked by |growth change per +1 %|, largest first (ties
    /// in registry order).
    pub fn ranked(&self, matrix: &CharacteristicMatrix) -> Vec<ParameterSensitivity> {
        let mut out: Vec<ParameterSensitivity> = Parameter::all()
            .into_iter()
            .map(|parameter| {
                let value = parameter.value(matrix);
                let (d_growth_per_s, d_frequency_hz) = self.growth_and_frequency(parameter);
                ParameterSensitivity {
                    parameter,
                    value,
                    d_growth_per_s,
                    d_frequency_hz,
                    growth_change_per_percent: 0.01 * value * d_growth_per_s,
                }
            })
            .collect();
        out.sort_by(|a, b| b.growth_change_per_percent.abs().total_cmp(&a.growth_change_per_percent.abs()));
        out
    }
}

/// The operating points along the speed around one point: fixed mechanical
/// parameters, α and β linear in the speed (constant for fixed rates; the
/// slope of the grid interval in the thermal-rates mode, the interpolation
/// the band refinement uses).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedLine {
    /// The mechanical parameters.
    pub params: MechanicalParams,
    /// The speed of the point, Hz.
    pub speed_hz: f64,
    /// α, β at that speed.
    pub rates: ThermalRates,
    /// dα/df and dβ/df, per Hz.
    pub rates_per_hz: [f64; 2],
}

impl SpeedLine {
    /// Fixed α, β.
    pub fn fixed(params: MechanicalParams, speed_hz: f64, rates: ThermalRates) -> Self {
        Self { params, speed_hz, rates, rates_per_hz: [0.0; 2] }
    }

    /// A(s) at speed f on the line.
    pub fn matrix(&self, f: f64) -> Result<CharacteristicMatrix, DetError> {
        let df = f - self.speed_hz;
        let rates = ThermalRates {
            alpha: self.rates.alpha + self.rates_per_hz[0] * df,
            beta: self.rates.beta + self.rates_per_hz[1] * df,
        };
        CharacteristicMatrix::new(&self.params, f, rates)
    }

    /// d(growth σω)/df along the line at its speed, 1/s per Hz, of the root
    /// `s` there (s must be a root): zero at a smooth growth peak, and
    /// well conditioned there, where the growth itself is flat.
    pub fn growth_slope(&self, s: Complex64) -> Result<f64, NotDifferentiable> {
        Ok(self.growth_per_hz(&conditioned_derivatives(&self.matrix(self.speed_hz)?, s)?))
    }

    /// d(growth)/df along the line, 1/s per Hz: the speed derivative plus
    /// those through α and β.
    fn growth_per_hz(&self, derivatives: &RootDerivatives) -> f64 {
        let rate = |key, slope: f64| {
            if slope == 0.0 { 0.0 } else { derivatives.growth_and_frequency(Parameter::Key(key)).0 * slope }
        };
        derivatives.growth_and_frequency(Parameter::SpeedHz).0
            + rate(ParamKey::Alpha, self.rates_per_hz[0])
            + rate(ParamKey::Beta, self.rates_per_hz[1])
    }
}

/// Why the derivatives of a critical speed or of a peak are not reported.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum NotDifferentiable {
    /// The root is (numerically) double ([`ILL_CONDITIONED`]).
    #[error("the root is nearly double (condition {condition:.3e})")]
    IllConditioned {
        /// [`RootDerivatives::condition`].
        condition: f64,
    },
    /// The growth touches the level without crossing it (∂g/∂f = 0): the
    /// critical speed moves like the square root of the change.
    #[error("the growth touches the level without crossing it")]
    Tangent,
    /// The growth is not at a strict local maximum (∂²g/∂f² ≥ 0).
    #[error("the growth has no strict local maximum there")]
    NotAMaximum,
    /// Newton lost the root at a neighbouring speed.
    #[error("the root could not be followed to a neighbouring speed")]
    Lost,
    /// The operating point is not valid.
    #[error(transparent)]
    Point(#[from] DetError),
}

/// [`RootDerivatives::at`], unless the root is nearly double.
fn conditioned_derivatives(
    matrix: &CharacteristicMatrix,
    s: Complex64,
) -> Result<RootDerivatives, NotDifferentiable> {
    let derivatives = RootDerivatives::at(matrix, s);
    if derivatives.ill_conditioned() {
        return Err(NotDifferentiable::IllConditioned { condition: derivatives.condition });
    }
    Ok(derivatives)
}

/// The root of `matrix` near `hint` by Newton's method, if it converges
/// within 0.25 (in s) of the hint: continuation of one root to a nearby
/// operating point.
pub fn follow_root(matrix: &CharacteristicMatrix, hint: Complex64) -> Option<Complex64> {
    let region = Region::new(hint.re - 0.25, hint.re + 0.25, hint.im - 0.25, hint.im + 0.25).ok()?;
    let result = newton(matrix, hint, &[], &region, &NewtonOptions::default());
    result.converged().then_some(result.root)
}

/// How a critical (or threshold) speed moves with the parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct LevelSpeedDerivatives {
    /// [`RootDerivatives::condition`] of the root there.
    pub condition: f64,
    /// d(speed)/dθ, Hz per unit of each parameter.
    pub d_speed_hz: Vec<f64>,
}

/// How a growth peak moves with the parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct PeakDerivatives {
    /// [`RootDerivatives::condition`] of the root at the peak.
    pub condition: f64,
    /// d(peak growth)/dθ, 1/s per unit of each parameter.
    pub d_growth_per_s: Vec<f64>,
    /// d(peak speed)/dθ, Hz per unit of each parameter.
    pub d_speed_hz: Vec<f64>,
}

/// The derivatives of the speed at which the growth σω of the root `s`
/// at `line.speed_hz` equals its present value (a critical speed when σ =
/// 0, a threshold speed when σω is the threshold): df_c/dθ = −(∂g/∂θ)/(∂g/∂f)
/// for each of `parameters`, in their order.
pub fn level_speed_derivatives(
    line: &SpeedLine,
    s: Complex64,
    parameters: &[Parameter],
) -> Result<LevelSpeedDerivatives, NotDifferentiable> {
    let derivatives = conditioned_derivatives(&line.matrix(line.speed_hz)?, s)?;
    let along = line.growth_per_hz(&derivatives);
    let out: Vec<f64> = parameters.iter().map(|&p| -derivatives.growth_and_frequency(p).0 / along).collect();
    if along == 0.0 || out.iter().any(|d| !d.is_finite()) {
        return Err(NotDifferentiable::Tangent);
    }
    Ok(LevelSpeedDerivatives { condition: derivatives.condition, d_speed_hz: out })
}

/// Relative speed step of the differences in [`peak_derivatives`]: the
/// truncation error h²·g⁗/6 and the round-off 1e-13·|g′|/h balance near it
/// for peaks a few Hz wide.
pub const PEAK_SPEED_STEP: f64 = 1e-4;

/// The derivatives of a growth peak (a local maximum in speed of the growth
/// σω of the root `s` at `line.speed_hz`) with respect to each of
/// `parameters`.
///
/// At the peak ∂g/∂f = 0, so d(peak growth)/dθ = ∂g/∂θ at fixed speed
/// (analytic); the peak moves by d(peak speed)/dθ = −g_fθ/g_ff, whose
/// second derivatives are central differences, over ±[`PEAK_SPEED_STEP`]·f,
/// of the analytic first derivatives at the root followed to f ± h.
pub fn peak_derivatives(
    line: &SpeedLine,
    s: Complex64,
    parameters: &[Parameter],
) -> Result<PeakDerivatives, NotDifferentiable> {
    let f = line.speed_hz;
    let centre = conditioned_derivatives(&line.matrix(f)?, s)?;
    let h = PEAK_SPEED_STEP * f;
    let ds_df = centre.ds(Parameter::SpeedHz);
    let mut sides: [(f64, Vec<f64>); 2] = Default::default();
    for (side, sign) in sides.iter_mut().zip([1.0, -1.0]) {
        let at = f + sign * h;
        let matrix = line.matrix(at)?;
        let root = follow_root(&matrix, s + ds_df * (sign * h)).ok_or(NotDifferentiable::Lost)?;
        let derivatives = conditioned_derivatives(&matrix, root)?;
        *side = (
            line.growth_per_hz(&derivatives),
            parameters.iter().map(|&p| derivatives.growth_and_frequency(p).0).collect(),
        );
    }
    let [(g_f_plus, g_theta_plus), (g_f_minus, g_theta_minus)] = sides;
    let g_ff = (g_f_plus - g_f_minus) / (2.0 * h);
    if g_ff.is_nan() || g_ff >= 0.0 {
        return Err(NotDifferentiable::NotAMaximum);
    }
    let d_growth_per_s: Vec<f64> = parameters.iter().map(|&p| centre.growth_and_frequency(p).0).collect();
    let d_speed_hz =
        (0..parameters.len()).map(|j| -(g_theta_plus[j] - g_theta_minus[j]) / (2.0 * h) / g_ff).collect();
    Ok(PeakDerivatives { condition: centre.condition, d_growth_per_s, d_speed_hz })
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
        let mut soft = MechanicalParams::paper();
        soft.k2 = 1.2e7;
        soft.ci = 90.0;
        soft.co = 20.0;
        soft.v = 4.0e-10;
        let mut stiff = MechanicalParams::paper();
        stiff.ko = 1.3e7;
        stiff.m1 = 3.1;
        stiff.c3 = 2500.0;
        let cases = [
            (MechanicalParams::paper(), 41.39, ThermalRates::UNIT, 10),
            (asym, 37.2, ThermalRates { alpha: 1.00002, beta: 0.99995 }, 11),
            (soft, 14.5, ThermalRates { alpha: 1.7, beta: 0.9 }, 27),
            (stiff, 88.0, ThermalRates { alpha: 0.6, beta: 1.05 }, 4),
        ];
        for (params, speed, rates, n) in cases {
            let m = matrix(&params, speed, rates);
            let strip = solve_strip(&m, n, DEFAULT_SIGMA_RANGE, &[], &RootOptions::default()).unwrap();
            for root in &strip.roots {
                let d = RootDerivatives::at(&m, root.s);
                assert!(!d.ill_conditioned(), "{d:?}");
                for parameter in Parameter::all() {
                    let analytic = d.ds(parameter);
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

#[cfg(test)]
mod speed_tests {
    //! Critical-speed and peak derivatives against central differences of
    //! critical speeds and peaks found again, by bisection, at θ ± h.

    use judder_model::{MechanicalParams, Params, ThermalRates};

    use super::*;
    use crate::{DEFAULT_SIGMA_RANGE, RootOptions, solve_strip};

    /// The line with parameter `p` changed by `h`.
    fn shifted(line: &SpeedLine, p: Parameter, h: f64) -> SpeedLine {
        let mut out = *line;
        let Parameter::Key(key) = p else { panic!("the speed is not a parameter of a line") };
        let base = p.value(&line.matrix(line.speed_hz).unwrap());
        let mut full = Params { mechanical: out.params, ..Params::paper() };
        let set =
            key.set_param(&mut full, base + h).unwrap() || key.set_rate(&mut out.rates, base + h).unwrap();
        assert!(set, "{}", p.name());
        out.params = full.mechanical;
        out
    }

    /// The root followed from (f0, s0) to f in small predicted steps.
    fn follow_to(line: &SpeedLine, f0: f64, s0: Complex64, f: f64) -> Complex64 {
        let steps = ((f - f0).abs() / 0.05).ceil().max(1.0) as usize;
        let mut s = s0;
        for j in 1..=steps {
            let (from, to) =
                (f0 + (f - f0) * (j - 1) as f64 / steps as f64, f0 + (f - f0) * j as f64 / steps as f64);
            let m = line.matrix(from).unwrap();
            let predicted = s + RootDerivatives::at(&m, s).ds(Parameter::SpeedHz) * (to - from);
            s = follow_root(&line.matrix(to).unwrap(), predicted).expect("the root is followed");
        }
        s
    }

    /// The zero of `value` between a and b (signs differ) by bisection.
    fn bisect(mut a: f64, mut b: f64, value: impl Fn(f64) -> f64) -> f64 {
        let va = value(a);
        for _ in 0..200 {
            let m = 0.5 * (a + b);
            if m == a || m == b {
                break;
            }
            if (value(m) > 0.0) == (va > 0.0) { a = m } else { b = m }
        }
        0.5 * (a + b)
    }

    /// The anti-phase root of strip `n` at `f` on `line`.
    fn anti_phase(line: &SpeedLine, f: f64, n: u32) -> Complex64 {
        let m = line.matrix(f).unwrap();
        let strip = solve_strip(&m, n, DEFAULT_SIGMA_RANGE, &[], &RootOptions::default()).unwrap();
        strip.branch(Branch::AntiPhase).unwrap().s
    }

    /// Growth and its analytic speed derivative along the line at f.
    fn growth_and_slope(line: &SpeedLine, f: f64, s: Complex64) -> (f64, f64) {
        let m = line.matrix(f).unwrap();
        let d = RootDerivatives::at(&m, s);
        (m.growth_per_s(s), line.growth_per_hz(&d))
    }

    fn lines() -> Vec<(SpeedLine, u32, (f64, f64))> {
        let mut asym = MechanicalParams::paper();
        asym.ki = 8.0e6;
        asym.co = 35.0;
        vec![
            (SpeedLine::fixed(MechanicalParams::paper(), 40.0, ThermalRates::UNIT), 10, (20.0, 80.0)),
            (
                SpeedLine {
                    params: asym,
                    speed_hz: 40.0,
                    rates: ThermalRates { alpha: 1.2, beta: 0.98 },
                    rates_per_hz: [2e-3, -1e-4],
                },
                9,
                (20.0, 80.0),
            ),
        ]
    }

    use judder_model::Branch;

    #[test]
    fn critical_speed_and_peak_derivatives_match_differences() {
        let parameters: Vec<Parameter> =
            Parameter::all().into_iter().filter(|p| *p != Parameter::SpeedHz).collect();
        for (line, n, (low, high)) in lines() {
            // Scan the anti-phase root along the speed for its first σ sign
            // change and its first interior growth maximum.
            let mut f = low;
            let mut s = anti_phase(&line, f, n);
            let mut previous = (f, s, growth_and_slope(&line, f, s));
            let (mut edge, mut peak) = (None, None);
            while f < high && (edge.is_none() || peak.is_none()) {
                f += 0.5;
                s = follow_to(&line, previous.0, previous.1, f);
                let g = growth_and_slope(&line, f, s);
                if edge.is_none() && (s.re > 0.0) != (previous.1.re > 0.0) {
                    edge = Some((previous.0, f, previous.1));
                }
                if peak.is_none() && previous.2.1 > 0.0 && g.1 <= 0.0 {
                    peak = Some((previous.0, f, previous.1));
                }
                previous = (f, s, g);
            }
            let (a, b, sa) = edge.expect("the band has an edge in the scan");
            let (pa, pb, spa) = peak.expect("the band has a peak in the scan");
            let critical = |line: &SpeedLine| bisect(a, b, |f| follow_to(line, a, sa, f).re);
            let peak_at = |line: &SpeedLine| {
                let fp = bisect(pa, pb, |f| growth_and_slope(line, f, follow_to(line, pa, spa, f)).1);
                (fp, growth_and_slope(line, fp, follow_to(line, pa, spa, fp)).0)
            };
            let fc = critical(&line);
            let at_edge = SpeedLine { speed_hz: fc, rates: line.matrix(fc).unwrap().rates(), ..line };
            let edge_d = level_speed_derivatives(&at_edge, follow_to(&line, a, sa, fc), &parameters).unwrap();
            let (fp, _) = peak_at(&line);
            let at_peak = SpeedLine { speed_hz: fp, rates: line.matrix(fp).unwrap().rates(), ..line };
            let peak_d = peak_derivatives(&at_peak, follow_to(&line, pa, spa, fp), &parameters).unwrap();
            for (j, &p) in parameters.iter().enumerate() {
                let value = p.value(&line.matrix(line.speed_hz).unwrap());
                let h = 1e-4 * value;
                let (plus, minus) = (shifted(&line, p, h), shifted(&line, p, -h));
                // Compared per +1 % of the parameter (Hz, 1/s), with
                // absolute floors for derivatives that are ~0: the
                // bisections' round-off over 2h.
                let percent = 0.01 * value;
                let fd_edge = (critical(&plus) - critical(&minus)) / (2.0 * h) * percent;
                let close =
                    |x: f64, y: f64, rel: f64, abs: f64| (x - y).abs() <= rel * x.abs().max(y.abs()) + abs;
                let edge = edge_d.d_speed_hz[j] * percent;
                assert!(
                    close(edge, fd_edge, 1e-5, 1e-9),
                    "{} critical speed at {fc} Hz: {edge} vs {fd_edge}",
                    p.name()
                );
                let ((fp_plus, gp_plus), (fp_minus, gp_minus)) = (peak_at(&plus), peak_at(&minus));
                let fd_growth = (gp_plus - gp_minus) / (2.0 * h) * percent;
                let fd_speed = (fp_plus - fp_minus) / (2.0 * h) * percent;
                let (d_growth, d_speed) =
                    (peak_d.d_growth_per_s[j] * percent, peak_d.d_speed_hz[j] * percent);
                assert!(
                    close(d_growth, fd_growth, 1e-5, 1e-9),
                    "{} peak growth at {fp} Hz: {d_growth} vs {fd_growth}",
                    p.name()
                );
                assert!(
                    close(d_speed, fd_speed, 1e-4, 1e-7),
                    "{} peak speed at {fp} Hz: {d_speed} vs {fd_speed}",
                    p.name()
                );
            }
        }
    }
}
