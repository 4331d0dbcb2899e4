//! det A(s) as polynomials in s, fixed per operating point.
//!
//! Eliminating the two thermal unknowns (Schur complement on the 3×3
//! mechanical block A₁₁) and applying Jacobi's identity to the 2×2 minor of
//! adj A₁₁ gives, with the thermal columns scaled by 1/c,
//!
//! det A / c² = Δ·tᵢ·tₒ + ê·(Aₒ·tᵢ + Aᵢ·tₒ) + ê²·B,
//!
//! where ê = βe^{−2πs}/c, u = 1/c, tᵢ = u − ê·Pᵢ, tₒ = u − ê·Pₒ and
//!
//! - Δ = det A₁₁ (degree 6 in p = sω),
//! - Aᵢ = αv·Kᵢ²·Qᵢᵢ, Aₒ = αv·Kₒ²·Qₒₒ (degree 6), with Q_ab = w_aᵀ adj(A₁₁) w_b
//!   for w_i = (1, 0, −1), w_o = (0, 1, −1),
//! - B = (αv)²·Kᵢ²·Kₒ²·R (degree 6), R = (1,1,1) A₁₁ (1,1,1)ᵀ,
//! - X = αv·Kᵢ·Kₒ·Qᵢₒ (degree 6), the coupling of the two faces through the
//!   mechanical block (B·Δ = Aᵢ·Aₒ − X² by Jacobi's identity),
//! - Pᵢ = 1 + αv·Kᵢ, Pₒ = 1 + αv·Kₒ (degree 1), K = c·p + k per contact.
//!
//! Δ, Aᵢ, Aₒ and B have real coefficients that depend on the parameters and
//! ω only, so they are expanded once per operating point ([`DetPolynomials::new`])
//! and each evaluation is the powers s², …, s⁶, four real-coefficient dot
//! products for the values and four for the derivatives, and a few complex
//! products. The thermal factors tᵢ, tₒ stay factored: near a thermal root
//! they are small differences, and expanding them would lose those digits.

use std::f64::consts::TAU;

use judder_model::{MechanicalParams, ThermalRates};
use num_complex::Complex64;

/// Coefficients of a real polynomial of degree ≤ 6, lowest power first.
type Sextic = [f64; 7];

/// Product of two real polynomials (lowest power first) whose degrees add
/// up to at most 6.
fn product(a: &[f64], b: &[f64]) -> Sextic {
    debug_assert!(a.len() + b.len() <= 8, "degree above 6");
    let mut out = [0.0; 7];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    out
}

/// Σ kⱼ·polyⱼ of coefficient arrays.
fn combine(terms: &[(f64, &Sextic)]) -> Sextic {
    let mut out = [0.0; 7];
    for (k, poly) in terms {
        for (o, c) in out.iter_mut().zip(poly.iter()) {
            *o += k * c;
        }
    }
    out
}

/// A polynomial in s and its derivative, coefficients lowest power first.
#[derive(Debug, Clone, Copy, PartialEq)]
struct WithDerivative {
    value: Sextic,
    derivative: [f64; 6],
}

impl WithDerivative {
    /// From the coefficients in p = sω: coefficient k is multiplied by ωᵏ.
    fn in_s(in_p: &Sextic, omega: f64) -> Self {
        let mut value = [0.0; 7];
        let mut power = 1.0;
        for (v, c) in value.iter_mut().zip(in_p) {
            *v = c * power;
            power *= omega;
        }
        let mut derivative = [0.0; 6];
        for (k, d) in derivative.iter_mut().enumerate() {
            *d = (k + 1) as f64 * value[k + 1];
        }
        Self { value, derivative }
    }

    /// Value and derivative at the point whose powers 1, s, …, s⁶ are
    /// `powers`.
    #[inline(always)]
    fn at(&self, powers: &[Complex64; 7]) -> (Complex64, Complex64) {
        let (mut re, mut im) = (0.0, 0.0);
        for (c, p) in self.value.iter().zip(powers) {
            re += c * p.re;
            im += c * p.im;
        }
        let (mut dre, mut dim) = (0.0, 0.0);
        for (c, p) in self.derivative.iter().zip(powers) {
            dre += c * p.re;
            dim += c * p.im;
        }
        (Complex64::new(re, im), Complex64::new(dre, dim))
    }
}

/// The polynomials of det A for one operating point (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct DetPolynomials {
    delta: WithDerivative,
    a_inner: WithDerivative,
    a_outer: WithDerivative,
    b: WithDerivative,
    /// X (values only: the face ratio needs no derivative).
    x_cross: Sextic,
    /// Pᵢ = p_inner[0] + p_inner[1]·s.
    p_inner: [f64; 2],
    /// Pₒ = p_outer[0] + p_outer[1]·s.
    p_outer: [f64; 2],
}

impl DetPolynomials {
    /// Expands the polynomials for parameters `m`, rates α, β and angular
    /// speed `omega` (rad/s).
    pub(crate) fn new(m: &MechanicalParams, rates: ThermalRates, omega: f64) -> Self {
        // Entries of A₁₁ = [[a, b, c], [b, d, e], [c, e, g]] in p.
        let a = [m.k1 + m.ki + m.k2, m.c1 + m.ci + m.c2, m.m1];
        let b = [-m.k2, -m.c2];
        let c = [-m.ki, -m.ci];
        let d = [m.ko + m.k2, m.co + m.c2, m.m2];
        let e = [-m.ko, -m.co];
        let g = [m.k3 + m.ki + m.ko, m.c3 + m.ci + m.co, m.m3];
        let adj11 = combine(&[(1.0, &product(&d, &g)), (-1.0, &product(&e, &e))]);
        let adj22 = combine(&[(1.0, &product(&a, &g)), (-1.0, &product(&c, &c))]);
        let adj33 = combine(&[(1.0, &product(&a, &d)), (-1.0, &product(&b, &b))]);
        let adj12 = combine(&[(1.0, &product(&c, &e)), (-1.0, &product(&b, &g))]);
        let adj13 = combine(&[(1.0, &product(&b, &e)), (-1.0, &product(&c, &d))]);
        let adj23 = combine(&[(1.0, &product(&b, &c)), (-1.0, &product(&a, &e))]);
        let delta = combine(&[
            (1.0, &product(&a, &adj11[..5])),
            (1.0, &product(&b, &adj12[..5])),
            (1.0, &product(&c, &adj13[..5])),
        ]);
        let q_ii = combine(&[(1.0, &adj11), (1.0, &adj33), (-2.0, &adj13)]);
        let q_oo = combine(&[(1.0, &adj22), (1.0, &adj33), (-2.0, &adj23)]);
        let r = [m.k1 + m.k3, m.c1 + m.c3, m.m1 + m.m2 + m.m3];
        let av = rates.alpha * m.v;
        let k_inner = [m.ki, m.ci];
        let k_outer = [m.ko, m.co];
        let k_inner2 = product(&k_inner, &k_inner);
        let k_outer2 = product(&k_outer, &k_outer);
        let a_inner = combine(&[(av, &product(&k_inner2[..3], &q_ii[..5]))]);
        let a_outer = combine(&[(av, &product(&k_outer2[..3], &q_oo[..5]))]);
        let b_poly = combine(&[(av * av, &product(&product(&k_inner2[..3], &k_outer2[..3])[..5], &r))]);
        // Q_io = w_iᵀ adj(A₁₁) w_o with w_i = (1, 0, −1), w_o = (0, 1, −1).
        let q_io = combine(&[(1.0, &adj12), (-1.0, &adj13), (-1.0, &adj23), (1.0, &adj33)]);
        let x_cross = combine(&[(av, &product(&product(&k_inner, &k_outer)[..3], &q_io[..5]))]);
        Self {
            delta: WithDerivative::in_s(&delta, omega),
            a_inner: WithDerivative::in_s(&a_inner, omega),
            a_outer: WithDerivative::in_s(&a_outer, omega),
            b: WithDerivative::in_s(&b_poly, omega),
            x_cross: WithDerivative::in_s(&x_cross, omega).value,
            p_inner: [1.0 + av * m.ki, av * m.ci * omega],
            p_outer: [1.0 + av * m.ko, av * m.co * omega],
        }
    }

    /// det A/c² and its derivative d/ds (c held constant) at s, given the
    /// scaled delay factor ê = βe^{−2πs}/c and u = 1/c.
    #[inline(always)]
    pub(crate) fn at(&self, s: Complex64, e: Complex64, u: f64) -> (Complex64, Complex64) {
        let s2 = s * s;
        let s3 = s2 * s;
        let s4 = s2 * s2;
        let powers = [Complex64::new(1.0, 0.0), s, s2, s3, s4, s4 * s, s3 * s3];
        let (delta, ddelta) = self.delta.at(&powers);
        let (a_i, da_i) = self.a_inner.at(&powers);
        let (a_o, da_o) = self.a_outer.at(&powers);
        let (b, db) = self.b.at(&powers);
        let p_i = s * self.p_inner[1] + self.p_inner[0];
        let p_o = s * self.p_outer[1] + self.p_outer[0];
        // t = u − ê·P and dt/ds = ê·(2πP − P') (dê/ds = −2πê).
        let t_i = u - e * p_i;
        let t_o = u - e * p_o;
        let dt_i = e * (p_i * TAU - self.p_inner[1]);
        let dt_o = e * (p_o * TAU - self.p_outer[1]);
        let tt = t_i * t_o;
        let cross = a_o * t_i + a_i * t_o;
        let dcross = (da_o - a_o * TAU) * t_i + a_o * dt_i + (da_i - a_i * TAU) * t_o + a_i * dt_o;
        let e2 = e * e;
        let f = delta * tt + e * cross + e2 * b;
        let df = ddelta * tt + delta * (dt_i * t_o + t_i * dt_o) + e * dcross + e2 * (db - b * (2.0 * TAU));
        (f, df)
    }

    /// uₒ/uᵢ of the null vector of A at a root s (see the module docs),
    /// given ê and u as for [`Self::at`]: of the two equal forms, the one
    /// whose numerator loses fewer digits to cancellation. Meaningless
    /// away from a root; infinite or NaN where the faces do not couple
    /// (X = 0) and the mode lives on one face.
    pub(crate) fn face_ratio(&self, s: Complex64, e: Complex64, u: f64) -> Complex64 {
        let s2 = s * s;
        let s3 = s2 * s;
        let s4 = s2 * s2;
        let powers = [Complex64::new(1.0, 0.0), s, s2, s3, s4, s4 * s, s3 * s3];
        let value = |coefficients: &Sextic| -> Complex64 {
            coefficients.iter().zip(&powers).map(|(c, p)| p * c).sum()
        };
        let delta = value(&self.delta.value);
        let ex = e * value(&self.x_cross);
        let t_i = u - e * (s * self.p_inner[1] + self.p_inner[0]);
        let t_o = u - e * (s * self.p_outer[1] + self.p_outer[0]);
        let (inner_left, inner_right) = (delta * t_i, e * value(&self.a_inner.value));
        let (outer_left, outer_right) = (delta * t_o, e * value(&self.a_outer.value));
        let inner = inner_left + inner_right;
        let outer = outer_left + outer_right;
        // Cancellation: size of the terms over the size of their sum (sizes
        // |re| + |im|, within √2 of the modulus, enough to choose by).
        let size = |z: Complex64| z.l1_norm();
        let inner_loss = (size(inner_left) + size(inner_right)) * size(outer);
        let outer_loss = (size(outer_left) + size(outer_right)) * size(inner);
        if inner_loss <= outer_loss { inner / ex } else { ex / outer }
    }
}
