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
//! ω only, so they are expanded once per operating point ([`DetPolynomials::new`]),
//! together with the three that gather the derivative's terms (Gᵢ, Gₒ, H of
//! [`Lanes::det`]), and each evaluation is the powers s², …, s⁷, eight
//! real-coefficient dot products side by side, and a few complex products.
//! The thermal factors tᵢ, tₒ stay factored: near a thermal root they are
//! small differences, and expanding them would lose those digits.
//! Only the argument-principle integrand, on contours kept away from every
//! root, multiplies the form out in ê ([`DelayQuadratic`]: three
//! polynomials of degrees 6 to 8 and a quadratic in ê, about a third fewer
//! operations per node).

use std::f64::consts::TAU;

use judder_model::{MechanicalParams, ThermalRates};
use num_complex::Complex64;

use crate::contour::{SEGMENT_ABSCISSAE, SEGMENT_NODES};

/// The instruction set pulp dispatches to, detected once: a single
/// evaluation, a segment's kernel and its rule sums are short enough for
/// the detection to show.
pub(crate) static ARCH: std::sync::LazyLock<pulp::Arch> = std::sync::LazyLock::new(pulp::Arch::new);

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
}

/// Lanes of [`SideBySide`]: its eight polynomials, the widest vector pulp
/// dispatches to (8 f64 lanes), so that every vector width divides it.
const SIDE_BY_SIDE_LANES: usize = 8;

/// Coefficients of a real polynomial of degree ≤ 7, lowest power first.
type Septic = [f64; 8];

/// The eight polynomials of one evaluation ([`DetPolynomials::at`]) side by
/// side: entry k holds the coefficients of sᵏ, one polynomial per lane,
/// Δ, Aᵢ, Aₒ, B (for det A) in lanes 0..4 and Δ', Gᵢ, Gₒ, H (for its
/// derivative, see [`Lanes::det`]) in lanes 4..8, so that one evaluation
/// sums the eight in vectors.
#[derive(Debug, Clone, Copy, PartialEq)]
struct SideBySide {
    coefficients: [[f64; SIDE_BY_SIDE_LANES]; 8],
}

impl SideBySide {
    /// From Δ, Aᵢ, Aₒ, B (in s) and Pᵢ, Pₒ = p[0] + p[1]·s.
    fn new(polynomials: &[WithDerivative; 4], p_inner: [f64; 2], p_outer: [f64; 2]) -> Self {
        Self::from_lanes(&Self::lanes(polynomials, p_inner, p_outer))
    }

    /// The eight polynomials, lane by lane: Δ, Aᵢ, Aₒ, B, Δ' and, with
    /// q = 2πP − P₁ (dt/ds = ê·q),
    /// Gᵢ = Δ·qₒ + Aₒ' − 2πAₒ, Gₒ = Δ·qᵢ + Aᵢ' − 2πAᵢ and
    /// H = Aₒ·qᵢ + Aᵢ·qₒ + B' − 4πB (degree 7).
    fn lanes(
        [delta, a_i, a_o, b]: &[WithDerivative; 4],
        p_inner: [f64; 2],
        p_outer: [f64; 2],
    ) -> [Septic; SIDE_BY_SIDE_LANES] {
        // Σ k·(a × b) into out, lowest power first.
        fn add_product(out: &mut Septic, k: f64, a: &[f64], b: &[f64]) {
            for (i, x) in a.iter().enumerate() {
                for (j, y) in b.iter().enumerate() {
                    out[i + j] += k * (x * y);
                }
            }
        }
        let q = |p: [f64; 2]| [TAU * p[0] - p[1], TAU * p[1]];
        let (q_i, q_o) = (q(p_inner), q(p_outer));
        let mut lanes = [[0.0; 8]; SIDE_BY_SIDE_LANES];
        for (lane, polynomial) in lanes.iter_mut().zip([delta, a_i, a_o, b]) {
            lane[..7].copy_from_slice(&polynomial.value);
        }
        lanes[4][..6].copy_from_slice(&delta.derivative);
        for (lane, (q, a)) in lanes[5..7].iter_mut().zip([(q_o, a_o), (q_i, a_i)]) {
            add_product(lane, 1.0, &delta.value, &q);
            add_product(lane, 1.0, &a.derivative, &[1.0]);
            add_product(lane, -TAU, &a.value, &[1.0]);
        }
        let h = &mut lanes[7];
        add_product(h, 1.0, &a_o.value, &q_i);
        add_product(h, 1.0, &a_i.value, &q_o);
        add_product(h, 1.0, &b.derivative, &[1.0]);
        add_product(h, -2.0 * TAU, &b.value, &[1.0]);
        lanes
    }

    fn from_lanes(polynomials: &[Septic; SIDE_BY_SIDE_LANES]) -> Self {
        let mut coefficients = [[0.0; SIDE_BY_SIDE_LANES]; 8];
        for (lane, polynomial) in polynomials.iter().enumerate() {
            for (k, c) in polynomial.iter().enumerate() {
                coefficients[k][lane] = *c;
            }
        }
        Self { coefficients }
    }

    /// The eight polynomials at the point whose powers 1, s, …, s⁷ are
    /// `powers`: the real parts lane by lane, then the imaginary parts,
    /// summed in `simd`'s vectors as the tests' `split_dot` sums one: the even
    /// powers and the odd powers in two chains of fused multiply-adds
    /// (half as long as one), then their sum. The sums are written out
    /// term by term: as loops, the powers went through memory in pieces and
    /// were read back whole, a stall the store buffer cannot forward.
    #[inline(always)]
    fn at<S: pulp::Simd>(&self, simd: S, powers: &[Packed<f64>; 8]) -> [[f64; SIDE_BY_SIDE_LANES]; 2] {
        let mut sums = [[0.0; SIDE_BY_SIDE_LANES]; 2];
        // Whole vectors covering the eight lanes.
        for v in 0..SIDE_BY_SIDE_LANES / S::F64_LANES {
            let coefficient = |k: usize| S::as_simd_f64s(&self.coefficients[k]).0[v];
            let splat = |k: usize| (simd.splat_f64s(powers[k].re), simd.splat_f64s(powers[k].im));
            // s⁰ = 1 starts the even chain (1·c + 0 and 0·c + 0 are exact).
            let (mut even_re, mut even_im) = (coefficient(0), simd.splat_f64s(0.0));
            let (power_re, power_im) = splat(1);
            let (mut odd_re, mut odd_im) =
                (simd.mul_f64s(coefficient(1), power_re), simd.mul_f64s(coefficient(1), power_im));
            macro_rules! terms {
                ($($k:literal $re:ident $im:ident),*) => {$(
                    let (power_re, power_im) = splat($k);
                    $re = simd.mul_add_f64s(coefficient($k), power_re, $re);
                    $im = simd.mul_add_f64s(coefficient($k), power_im, $im);
                )*};
            }
            terms!(2 even_re even_im, 3 odd_re odd_im, 4 even_re even_im, 5 odd_re odd_im, 6 even_re even_im, 7 odd_re odd_im);
            S::as_mut_simd_f64s(&mut sums[0]).0[v] = simd.add_f64s(even_re, odd_re);
            S::as_mut_simd_f64s(&mut sums[1]).0[v] = simd.add_f64s(even_im, odd_im);
        }
        sums
    }
}

/// Σ cₖ·powersₖ as [`SideBySide::at`] sums each lane: c₀ + c₂s² + c₄s⁴ +
/// c₆s⁶ and c₁s + c₃s³ + c₅s⁵ + c₇s⁷ by fused multiply-adds, lowest power
/// first, then their sum.
#[cfg(test)]
fn split_dot(coefficients: &Septic, powers: &[Complex64; 8]) -> Complex64 {
    let (mut even_re, mut even_im) = (coefficients[0], 0.0_f64);
    let (mut odd_re, mut odd_im) = (coefficients[1] * powers[1].re, coefficients[1] * powers[1].im);
    for k in 2..8 {
        let (re, im) = if k % 2 == 0 { (&mut even_re, &mut even_im) } else { (&mut odd_re, &mut odd_im) };
        *re = coefficients[k].mul_add(powers[k].re, *re);
        *im = coefficients[k].mul_add(powers[k].im, *im);
    }
    Complex64::new(even_re + odd_re, even_im + odd_im)
}

/// det A/c² = u²·Δ + u·ê·C₁ + ê²·C₂, the closed form multiplied out in the
/// scaled delay factor ê (u = 1/c), with
/// C₁ = Aᵢ + Aₒ − Δ·(Pᵢ + Pₒ) (degree 7) and
/// C₂ = Δ·Pᵢ·Pₒ − Aₒ·Pᵢ − Aᵢ·Pₒ + B (degree 8), real coefficients in s,
/// lowest power first (Δ is [`DetPolynomials::one_by_one`]'s). Fewer
/// operations per point than the factored form, but near a thermal root,
/// where tᵢ and tₒ are small, its terms cancel: relative error ~ε/|t|²
/// instead of ~ε/|t|. So it serves the argument-principle integrand only,
/// on contours the near-root bound keeps away from every root (there it
/// agrees with the factored form to ~1e-14); roots are polished on the
/// factored form.
#[derive(Debug, Clone, Copy, PartialEq)]
struct DelayQuadratic {
    c1: [f64; 8],
    dc1: [f64; 7],
    c2: [f64; 9],
    dc2: [f64; 8],
}

impl DelayQuadratic {
    /// From Δ, Aᵢ, Aₒ, B (in s) and Pᵢ, Pₒ = p[0] + p[1]·s.
    fn new([delta, a_i, a_o, b]: &[WithDerivative; 4], p_inner: [f64; 2], p_outer: [f64; 2]) -> Self {
        // Σ of products of coefficient lists, lowest power first.
        fn times(a: &[f64], b: &[f64], out: &mut [f64], sign: f64) {
            for (i, x) in a.iter().enumerate() {
                for (j, y) in b.iter().enumerate() {
                    out[i + j] += sign * (x * y);
                }
            }
        }
        let p_sum = [p_inner[0] + p_outer[0], p_inner[1] + p_outer[1]];
        let mut c1 = [0.0; 8];
        times(&a_i.value, &[1.0], &mut c1, 1.0);
        times(&a_o.value, &[1.0], &mut c1, 1.0);
        times(&delta.value, &p_sum, &mut c1, -1.0);
        let mut p_product = [0.0; 3];
        times(&p_inner, &p_outer, &mut p_product, 1.0);
        let mut c2 = [0.0; 9];
        times(&delta.value, &p_product, &mut c2, 1.0);
        times(&a_o.value, &p_inner, &mut c2, -1.0);
        times(&a_i.value, &p_outer, &mut c2, -1.0);
        times(&b.value, &[1.0], &mut c2, 1.0);
        let derivative = |c: &[f64], d: &mut [f64]| {
            for (k, d) in d.iter_mut().enumerate() {
                *d = (k + 1) as f64 * c[k + 1];
            }
        };
        let (mut dc1, mut dc2) = ([0.0; 7], [0.0; 8]);
        derivative(&c1, &mut dc1);
        derivative(&c2, &mut dc2);
        Self { c1, dc1, c2, dc2 }
    }
}

/// The polynomials of det A for one operating point (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct DetPolynomials {
    /// Δ, Aᵢ, Aₒ, B, Δ', Gᵢ, Gₒ and H side by side, for [`Self::at`].
    side_by_side: SideBySide,
    /// Δ, Aᵢ, Aₒ and B one by one, for [`Self::face_ratio`] (and Δ for
    /// the nodes of a segment together).
    one_by_one: [WithDerivative; 4],
    /// det A/c² multiplied out in ê, for the nodes of a segment together
    /// ([`Self::log_derivatives_at`]).
    in_delay: DelayQuadratic,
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
        let polynomials = [delta, a_inner, a_outer, b_poly].map(|in_p| WithDerivative::in_s(&in_p, omega));
        let p_inner = [1.0 + av * m.ki, av * m.ci * omega];
        let p_outer = [1.0 + av * m.ko, av * m.co * omega];
        Self {
            side_by_side: SideBySide::new(&polynomials, p_inner, p_outer),
            one_by_one: polynomials,
            in_delay: DelayQuadratic::new(&polynomials, p_inner, p_outer),
            x_cross: WithDerivative::in_s(&x_cross, omega).value,
            p_inner,
            p_outer,
        }
    }

    /// The same point with Δ, Aᵢ, Aₒ, B replaced by `polynomials`.
    #[cfg(test)]
    fn with_polynomials(self, polynomials: &[WithDerivative; 4]) -> Self {
        Self {
            side_by_side: SideBySide::new(polynomials, self.p_inner, self.p_outer),
            one_by_one: *polynomials,
            in_delay: DelayQuadratic::new(polynomials, self.p_inner, self.p_outer),
            ..self
        }
    }

    /// det A/c² and its derivative d/ds (c held constant) at s, given the
    /// scaled delay factor ê = βe^{−2πs}/c and u = 1/c, with the
    /// polynomials summed in `simd`'s vectors: inlined into a caller that
    /// pulp dispatched to the CPU's widest instruction set. The eight
    /// polynomials are summed side by side, each as the tests' `split_dot` sums one,
    /// and the rest is [`Lanes`]' arithmetic on one lane, fused
    /// multiply-adds included (correctly rounded on every instruction set),
    /// so the bits are the same on every machine.
    #[inline(always)]
    pub(crate) fn at<S: pulp::Simd>(
        &self,
        simd: S,
        s: Complex64,
        e: Complex64,
        u: f64,
    ) -> (Complex64, Complex64) {
        // Plain calls: everything inlines into the dispatched function and
        // keeps its instruction set (fused multiply-adds).
        let lanes = Lanes(pulp::Scalar);
        let s = Packed { re: s.re, im: s.im };
        let powers = lanes.powers(s);
        let [re, im] = self.side_by_side.at(simd, &powers);
        let lane = |k: usize| Packed { re: re[k], im: im[k] };
        let values = [lane(0), lane(1), lane(2), lane(3)];
        let derivatives = [lane(4), lane(5), lane(6), lane(7)];
        let (f, df) = lanes.det(self, s, Packed { re: e.re, im: e.im }, u, values, derivatives);
        (Complex64::new(f.re, f.im), Complex64::new(df.re, df.im))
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
        let [delta, a_inner, a_outer, _] = &self.one_by_one;
        let delta = value(&delta.value);
        let ex = e * value(&self.x_cross);
        let t_i = u - e * (s * self.p_inner[1] + self.p_inner[0]);
        let t_o = u - e * (s * self.p_outer[1] + self.p_outer[0]);
        let (inner_left, inner_right) = (delta * t_i, e * value(&a_inner.value));
        let (outer_left, outer_right) = (delta * t_o, e * value(&a_outer.value));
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

/// [`SEGMENT_NODES`] rounded up to a whole number of vectors for every lane
/// count pulp dispatches to (1, 4 or 8 f64 lanes); the extra lanes repeat
/// node 0 and are discarded.
const PADDED_NODES: usize = SEGMENT_NODES.next_multiple_of(8);

/// The real and imaginary parts of the padded nodes, one plane each.
#[derive(Clone, Copy)]
struct Planes {
    re: [f64; PADDED_NODES],
    im: [f64; PADDED_NODES],
}

impl Planes {
    fn zero() -> Self {
        Self { re: [0.0; PADDED_NODES], im: [0.0; PADDED_NODES] }
    }

    fn padded(values: &[Complex64; SEGMENT_NODES]) -> Self {
        let mut planes = Self { re: [values[0].re; PADDED_NODES], im: [values[0].im; PADDED_NODES] };
        for (j, z) in values.iter().enumerate() {
            planes.re[j] = z.re;
            planes.im[j] = z.im;
        }
        planes
    }
}

/// The points of one quadrature segment as
/// [`DetPolynomials::log_derivatives_at`] takes them: per node s, the scaled
/// delay factor ê and u = 1/c (as for [`DetPolynomials::at`]), in planes.
#[derive(Clone, Copy)]
pub(crate) struct SegmentPoints {
    s: Planes,
    e: Planes,
    u: [f64; PADDED_NODES],
}

/// The signed abscissae of a segment's nodes on [−1, 1] in node order
/// ([`crate::contour::segment_nodes`]: 0, then −x_j, +x_j), the padding 0
/// (node 0 again).
const NODE_ABSCISSAE: [f64; PADDED_NODES] = {
    let mut x = [0.0; PADDED_NODES];
    let mut j = 0;
    while j < SEGMENT_ABSCISSAE.len() {
        x[1 + 2 * j] = -SEGMENT_ABSCISSAE[j];
        x[2 + 2 * j] = SEGMENT_ABSCISSAE[j];
        j += 1;
    }
    x
};

/// The rotations e^{2πi·h·x} of the nodes of a segment of constant σ and
/// half-length h in Im s, in node order for a segment traversed upwards
/// (the phase −2π·Im z of the delay factor at mid ∓ h·x_j turns by
/// ±2π·h·x_j), the padding 1.
#[derive(Clone, Copy)]
pub(crate) struct NodeRotations(Planes);

impl NodeRotations {
    /// From e^{2πi·h·x_j} for each abscissa x_j of the rule.
    pub(crate) fn new(turns: &[Complex64; SEGMENT_ABSCISSAE.len()]) -> Self {
        let mut planes = Planes { re: [1.0; PADDED_NODES], im: [0.0; PADDED_NODES] };
        for (j, turn) in turns.iter().enumerate() {
            (planes.re[1 + 2 * j], planes.im[1 + 2 * j]) = (turn.re, turn.im);
            (planes.re[2 + 2 * j], planes.im[2 + 2 * j]) = (turn.re, -turn.im);
        }
        Self(planes)
    }
}

impl SegmentPoints {
    /// The nodes of the segment of constant σ with midpoint `mid` and
    /// half-length `half_im` in Im s (negative: traversed downwards), all
    /// with u, and ê = `centre`·rotation (conjugated downwards): plain
    /// loops over the planes, with the bits of the nodes one by one.
    pub(crate) fn turned(
        mid: Complex64,
        half_im: f64,
        centre: Complex64,
        u: f64,
        rotations: &NodeRotations,
    ) -> Self {
        let direction = if half_im > 0.0 { 1.0 } else { -1.0 };
        let mut points = Self {
            s: Planes { re: [mid.re; PADDED_NODES], im: [0.0; PADDED_NODES] },
            e: Planes::zero(),
            u: [u; PADDED_NODES],
        };
        for k in 0..PADDED_NODES {
            points.s.im[k] = mid.im + half_im * NODE_ABSCISSAE[k];
            let (turn_re, turn_im) = (rotations.0.re[k], direction * rotations.0.im[k]);
            points.e.re[k] = centre.re * turn_re - centre.im * turn_im;
            points.e.im[k] = centre.re * turn_im + centre.im * turn_re;
        }
        points
    }

    /// The points s = `nodes`, with ê = 0 and u = 1 until [`Self::set_delay`].
    pub(crate) fn new(nodes: &[Complex64; SEGMENT_NODES]) -> Self {
        Self { s: Planes::padded(nodes), e: Planes::zero(), u: [1.0; PADDED_NODES] }
    }

    /// Sets ê and u of node `j`.
    #[inline(always)]
    pub(crate) fn set_delay(&mut self, j: usize, e: Complex64, u: f64) {
        self.e.re[j] = e.re;
        self.e.im[j] = e.im;
        self.u[j] = u;
    }

    /// Repeats node 0 in the padding lanes.
    fn pad(&mut self) {
        for j in SEGMENT_NODES..PADDED_NODES {
            self.set_delay(j, Complex64::new(self.e.re[0], self.e.im[0]), self.u[0]);
        }
    }
}

impl DetPolynomials {
    /// (det A)'/det A at the nodes of one quadrature segment, infinite
    /// where det A is exactly zero, from the form multiplied out in ê
    /// ([`DelayQuadratic`]; equal to [`Self::at`]'s to round-off away from
    /// the roots). The nodes go through packed vectors of whatever width
    /// the CPU offers (pulp's run-time dispatch), each lane with the same
    /// operations in the same order and the same fused multiply-adds
    /// (correctly rounded on every instruction set), so the bits are the
    /// same on every machine.
    pub(crate) fn log_derivatives_at(
        &self,
        points: &mut SegmentPoints,
        out: &mut [Complex64; SEGMENT_NODES],
    ) {
        let mut kernel = SegmentKernel::new(self, points);
        ARCH.dispatch(&mut kernel);
        kernel.write_log_derivatives(out);
    }
}

/// The inputs of one [`DetPolynomials::at`], for the tests.
#[cfg(test)]
struct PointKernel<'a> {
    polynomials: &'a DetPolynomials,
    s: Complex64,
    e: Complex64,
    u: f64,
}

#[cfg(test)]
impl pulp::WithSimd for PointKernel<'_> {
    type Output = (Complex64, Complex64);

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, simd: S) -> Self::Output {
        self.polynomials.at(simd, self.s, self.e, self.u)
    }
}

/// Inputs and outputs of [`DetPolynomials::log_derivatives_at`], in planes.
struct SegmentKernel<'a> {
    polynomials: &'a DetPolynomials,
    points: &'a SegmentPoints,
    /// (det A)'/det A per node, infinite where det A is zero.
    ratio: Planes,
}

impl<'a> SegmentKernel<'a> {
    fn new(polynomials: &'a DetPolynomials, points: &'a mut SegmentPoints) -> Self {
        points.pad();
        Self { polynomials, points, ratio: Planes::zero() }
    }

    fn write_log_derivatives(&self, out: &mut [Complex64; SEGMENT_NODES]) {
        for ((value, re), im) in out.iter_mut().zip(&self.ratio.re).zip(&self.ratio.im) {
            *value = Complex64::new(*re, *im);
        }
    }
}

/// Packed complex numbers: `re` and `im` hold one node per lane.
#[derive(Clone, Copy)]
struct Packed<V> {
    re: V,
    im: V,
}

/// Complex arithmetic on [`Packed`] lanes: num-complex's, operation for
/// operation, except that products use fused multiply-adds (pulp's
/// `mul_add_f64s`, one rounding on every instruction set, in software where
/// the CPU has no FMA).
#[derive(Clone, Copy)]
struct Lanes<S: pulp::Simd>(S);

impl<S: pulp::Simd> Lanes<S> {
    #[inline(always)]
    fn splat(self, x: f64) -> S::f64s {
        self.0.splat_f64s(x)
    }

    #[inline(always)]
    fn add(self, a: Packed<S::f64s>, b: Packed<S::f64s>) -> Packed<S::f64s> {
        Packed { re: self.0.add_f64s(a.re, b.re), im: self.0.add_f64s(a.im, b.im) }
    }

    /// a·b, each part one product and one fused multiply-add:
    /// re = a.re·b.re − a.im·b.im rounded once after the first product.
    #[inline(always)]
    fn mul(self, a: Packed<S::f64s>, b: Packed<S::f64s>) -> Packed<S::f64s> {
        let simd = self.0;
        Packed {
            re: simd.negate_mul_add_f64s(a.im, b.im, simd.mul_f64s(a.re, b.re)),
            im: simd.mul_add_f64s(a.re, b.im, simd.mul_f64s(a.im, b.re)),
        }
    }

    /// a·b + c, each part two fused multiply-adds: re = (c.re + a.re·b.re)
    /// − a.im·b.im and im = (c.im + a.re·b.im) + a.im·b.re, each rounded
    /// once per step.
    #[inline(always)]
    fn mul_add(self, a: Packed<S::f64s>, b: Packed<S::f64s>, c: Packed<S::f64s>) -> Packed<S::f64s> {
        let simd = self.0;
        Packed {
            re: simd.negate_mul_add_f64s(a.im, b.im, simd.mul_add_f64s(a.re, b.re, c.re)),
            im: simd.mul_add_f64s(a.im, b.re, simd.mul_add_f64s(a.re, b.im, c.im)),
        }
    }

    /// x − a·b for real x per lane, each part two fused multiply-adds.
    #[inline(always)]
    fn real_sub_mul(self, x: S::f64s, a: Packed<S::f64s>, b: Packed<S::f64s>) -> Packed<S::f64s> {
        let simd = self.0;
        let zero = self.splat(0.0);
        Packed {
            re: simd.mul_add_f64s(a.im, b.im, simd.negate_mul_add_f64s(a.re, b.re, x)),
            im: simd.negate_mul_add_f64s(a.im, b.re, simd.negate_mul_add_f64s(a.re, b.im, zero)),
        }
    }

    /// a·k + x for real k and x: the real part one fused multiply-add.
    #[inline(always)]
    fn affine(self, a: Packed<S::f64s>, k: f64, x: f64) -> Packed<S::f64s> {
        let k = self.splat(k);
        Packed { re: self.0.mul_add_f64s(a.re, k, self.splat(x)), im: self.0.mul_f64s(a.im, k) }
    }

    /// a/b (num-complex: by |b|², no scaling).
    #[inline(always)]
    fn div(self, a: Packed<S::f64s>, b: Packed<S::f64s>) -> Packed<S::f64s> {
        let simd = self.0;
        let norm_sqr = simd.add_f64s(simd.mul_f64s(b.re, b.re), simd.mul_f64s(b.im, b.im));
        let re = simd.add_f64s(simd.mul_f64s(a.re, b.re), simd.mul_f64s(a.im, b.im));
        let im = simd.sub_f64s(simd.mul_f64s(a.im, b.re), simd.mul_f64s(a.re, b.im));
        Packed { re: simd.div_f64s(re, norm_sqr), im: simd.div_f64s(im, norm_sqr) }
    }

    /// Σ cₖ·powersₖ by fused multiply-adds, lowest power first.
    #[inline(always)]
    fn dot(self, coefficients: &[f64], powers: &[Packed<S::f64s>]) -> Packed<S::f64s> {
        let simd = self.0;
        let (mut re, mut im) = (self.splat(0.0), self.splat(0.0));
        for (c, p) in coefficients.iter().zip(powers) {
            let c = self.splat(*c);
            re = simd.mul_add_f64s(c, p.re, re);
            im = simd.mul_add_f64s(c, p.im, im);
        }
        Packed { re, im }
    }

    /// 1, s, …, s⁷: the first eight of [`Self::powers_to_eight`] (the
    /// product left unused is dropped by the optimiser once inlined).
    #[inline(always)]
    fn powers(self, s: Packed<S::f64s>) -> [Packed<S::f64s>; 8] {
        let [p0, p1, p2, p3, p4, p5, p6, p7, _] = self.powers_to_eight(s);
        [p0, p1, p2, p3, p4, p5, p6, p7]
    }

    /// 1, s, …, s⁸.
    #[inline(always)]
    fn powers_to_eight(self, s: Packed<S::f64s>) -> [Packed<S::f64s>; 9] {
        let s2 = self.square(s);
        let s3 = self.mul(s2, s);
        let s4 = self.square(s2);
        let one = Packed { re: self.splat(1.0), im: self.splat(0.0) };
        [one, s, s2, s3, s4, self.mul(s4, s), self.square(s3), self.mul(s4, s3), self.square(s4)]
    }

    /// a², two products: (re − im)(re + im) and (re + re)·im (the second
    /// is a·a's imaginary part, bit for bit).
    #[inline(always)]
    fn square(self, a: Packed<S::f64s>) -> Packed<S::f64s> {
        let simd = self.0;
        Packed {
            re: simd.mul_f64s(simd.sub_f64s(a.re, a.im), simd.add_f64s(a.re, a.im)),
            im: simd.mul_f64s(simd.add_f64s(a.re, a.re), a.im),
        }
    }

    /// det A/c² and its derivative d/ds (c held constant, dê/ds = −2πê)
    /// from [`DelayQuadratic`]: u²·Δ + u·ê·C₁ + ê²·C₂ and
    /// u²·Δ' + u·ê·(C₁' − 2πC₁) + ê²·(C₂' − 4πC₂), given the values and
    /// derivatives of Δ, C₁, C₂ at s.
    #[inline(always)]
    fn det_in_delay(
        self,
        e: Packed<S::f64s>,
        u: S::f64s,
        [delta, c1, c2]: [Packed<S::f64s>; 3],
        [ddelta, dc1, dc2]: [Packed<S::f64s>; 3],
    ) -> (Packed<S::f64s>, Packed<S::f64s>) {
        // Methods, not closures: they inline and keep the instruction set.
        let u2 = self.0.mul_f64s(u, u);
        let ue = self.scale_lanes(e, u);
        let e2 = self.mul(e, e);
        let f = self.add(self.add(self.scale_lanes(delta, u2), self.mul(ue, c1)), self.mul(e2, c2));
        let df = self.add(
            self.add(self.scale_lanes(ddelta, u2), self.mul(ue, self.sub_times(dc1, TAU, c1))),
            self.mul(e2, self.sub_times(dc2, 2.0 * TAU, c2)),
        );
        (f, df)
    }

    /// a·x for a real x per lane.
    #[inline(always)]
    fn scale_lanes(self, a: Packed<S::f64s>, x: S::f64s) -> Packed<S::f64s> {
        Packed { re: self.0.mul_f64s(a.re, x), im: self.0.mul_f64s(a.im, x) }
    }

    /// d − k·c for real k, each part one fused multiply-add.
    #[inline(always)]
    fn sub_times(self, d: Packed<S::f64s>, k: f64, c: Packed<S::f64s>) -> Packed<S::f64s> {
        let k = self.splat(k);
        Packed {
            re: self.0.negate_mul_add_f64s(k, c.re, d.re),
            im: self.0.negate_mul_add_f64s(k, c.im, d.im),
        }
    }

    /// det A/c² and its derivative (see the module docs) at s, given ê,
    /// u = 1/c and the values of Δ, Aᵢ, Aₒ, B and of Δ', Gᵢ, Gₒ, H
    /// ([`SideBySide::lanes`]) there:
    ///
    /// f = Δ·tᵢtₒ + ê·(Aₒtᵢ + Aᵢtₒ + ê·B),
    /// f' = Δ'·tᵢtₒ + ê·(Gᵢtᵢ + Gₒtₒ + ê·H)
    ///
    /// (tᵢ = u − ê·Pᵢ and dt/ds = ê·q with q = 2πP − P₁, as dê/ds = −2πê,
    /// gather into Gᵢ, Gₒ, H). The factors t stay factored.
    #[inline(always)]
    fn det(
        self,
        poly: &DetPolynomials,
        s: Packed<S::f64s>,
        e: Packed<S::f64s>,
        u: S::f64s,
        [delta, a_i, a_o, b]: [Packed<S::f64s>; 4],
        [ddelta, g_i, g_o, h]: [Packed<S::f64s>; 4],
    ) -> (Packed<S::f64s>, Packed<S::f64s>) {
        let p_i = self.affine(s, poly.p_inner[1], poly.p_inner[0]);
        let p_o = self.affine(s, poly.p_outer[1], poly.p_outer[0]);
        let t_i = self.real_sub_mul(u, e, p_i);
        let t_o = self.real_sub_mul(u, e, p_o);
        let tt = self.mul(t_i, t_o);
        let in_delay = self.mul_add(a_i, t_o, self.mul_add(a_o, t_i, self.mul(e, b)));
        let f = self.mul_add(e, in_delay, self.mul(delta, tt));
        let d_in_delay = self.mul_add(g_o, t_o, self.mul_add(g_i, t_i, self.mul(e, h)));
        let df = self.mul_add(e, d_in_delay, self.mul(ddelta, tt));
        (f, df)
    }
}

impl pulp::WithSimd for &mut SegmentKernel<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, simd: S) {
        let lanes = Lanes(simd);
        let poly = self.polynomials;
        let points = self.points;
        let (s_re, _) = S::as_simd_f64s(&points.s.re);
        let (s_im, _) = S::as_simd_f64s(&points.s.im);
        let (e_re, _) = S::as_simd_f64s(&points.e.re);
        let (e_im, _) = S::as_simd_f64s(&points.e.im);
        let (u, _) = S::as_simd_f64s(&points.u);
        let (ratio_re, _) = S::as_mut_simd_f64s(&mut self.ratio.re);
        let (ratio_im, _) = S::as_mut_simd_f64s(&mut self.ratio.im);
        // Whole vectors covering the nodes (the scalar fallback skips the padding).
        for k in 0..SEGMENT_NODES.div_ceil(S::F64_LANES) {
            let s = Packed { re: s_re[k], im: s_im[k] };
            let e = Packed { re: e_re[k], im: e_im[k] };
            let powers = lanes.powers_to_eight(s);
            // Plain calls: everything inlines into the dispatched function
            // and keeps its instruction set.
            let (delta, quadratic) = (&poly.one_by_one[0], &poly.in_delay);
            let values = [
                lanes.dot(&delta.value, &powers),
                lanes.dot(&quadratic.c1, &powers),
                lanes.dot(&quadratic.c2, &powers),
            ];
            let derivatives = [
                lanes.dot(&delta.derivative, &powers),
                lanes.dot(&quadratic.dc1, &powers),
                lanes.dot(&quadratic.dc2, &powers),
            ];
            let (f, df) = lanes.det_in_delay(e, u[k], values, derivatives);
            let ratio = lanes.div(df, f);
            // f'/f is ∞ + 0i at an exact zero (as `log_ratio`), not NaN.
            let zero = simd
                .and_m64s(simd.equal_f64s(f.re, lanes.splat(0.0)), simd.equal_f64s(f.im, lanes.splat(0.0)));
            ratio_re[k] = simd.select_f64s(zero, lanes.splat(f64::INFINITY), ratio.re);
            ratio_im[k] = simd.select_f64s(zero, lanes.splat(0.0), ratio.im);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The polynomials at parameters with both faces loaded, and the nodes
    /// of a tilted segment with their scaled delay factors, some with c > 1
    /// (σ < ln β/2π).
    fn segment() -> (DetPolynomials, [Complex64; SEGMENT_NODES], SegmentPoints) {
        let m = MechanicalParams::paper();
        let rates = ThermalRates { alpha: 1.2, beta: 0.95 };
        let polynomials = DetPolynomials::new(&m, rates, TAU * 37.3);
        let nodes = crate::contour::segment_nodes(Complex64::new(-0.01, 11.3), Complex64::new(0.2, 0.45));
        let mut points = SegmentPoints::new(&nodes);
        for (j, s) in nodes.iter().enumerate() {
            let ln_magnitude = rates.beta.ln() - TAU * s.re;
            let (magnitude, u) =
                if ln_magnitude > 0.0 { (1.0, (-ln_magnitude).exp()) } else { (ln_magnitude.exp(), 1.0) };
            points.set_delay(j, Complex64::from_polar(magnitude, -TAU * s.im), u);
        }
        let u = &points.u[..SEGMENT_NODES];
        assert!(u.iter().any(|&u| u < 1.0) && u.contains(&1.0));
        (polynomials, nodes, points)
    }

    /// The segment kernel's form multiplied out in ê agrees with the
    /// factored form of a single evaluation to round-off on a segment
    /// away from the roots (both sides of σ = ln β/2π), and as the
    /// coefficients say: Δ, C₁, C₂ against Δ·tᵢ·tₒ expanded by hand.
    #[test]
    fn packed_lanes_agree_with_single_evaluations() {
        let (polynomials, nodes, mut points) = segment();
        let mut packed = [Complex64::default(); SEGMENT_NODES];
        polynomials.log_derivatives_at(&mut points, &mut packed);
        let mut worst: f64 = 0.0;
        for (j, value) in packed.iter().enumerate() {
            let e = Complex64::new(points.e.re[j], points.e.im[j]);
            let (f, df) =
                ARCH.dispatch(PointKernel { polynomials: &polynomials, s: nodes[j], e, u: points.u[j] });
            let single = df / f;
            worst = worst.max((value - single).norm() / single.norm());
        }
        // Relative to 1 + |f'/f|² (see `DelayQuadratic`): the segment passes
        // within ~0.1 of a thermal root.
        assert!(worst <= 1e-13, "largest relative difference {worst:e}");
        // C₁ and C₂ from their definitions at one point.
        let s = Complex64::new(0.03, 7.4);
        let value =
            |c: &[f64]| -> Complex64 { c.iter().rev().fold(Complex64::default(), |acc, &c| acc * s + c) };
        let [delta, a_i, a_o, b] = polynomials.one_by_one.map(|p| value(&p.value));
        let p_i = polynomials.p_inner[0] + s * polynomials.p_inner[1];
        let p_o = polynomials.p_outer[0] + s * polynomials.p_outer[1];
        let (c1, c2) = (value(&polynomials.in_delay.c1), value(&polynomials.in_delay.c2));
        let size = delta.norm() * (1.0 + p_i.norm()) * (1.0 + p_o.norm());
        assert!((c1 - (a_i + a_o - delta * (p_i + p_o))).norm() <= 1e-14 * size);
        assert!((c2 - (delta * p_i * p_o - a_o * p_i - a_i * p_o + b)).norm() <= 1e-14 * size);
    }

    /// The eight polynomials summed side by side give the bits of each
    /// summed on its own, a single evaluation gives the same bits on the
    /// scalar instruction set as on the dispatched one, and Gᵢ, Gₒ, H are
    /// what they are defined as, from the values of Δ, Aᵢ, Aₒ, B and their
    /// derivatives at one point.
    #[test]
    fn side_by_side_sums_give_the_bits_of_one_by_one_sums() {
        let (polynomials, nodes, points) = segment();
        let lanes = SideBySide::lanes(&polynomials.one_by_one, polynomials.p_inner, polynomials.p_outer);
        let bits = |z: Complex64| [z.re.to_bits(), z.im.to_bits()];
        for (j, &s) in nodes.iter().enumerate() {
            let powers: [Complex64; 8] = std::array::from_fn(|k| s.powu(k as u32));
            let packed = powers.map(|p| Packed { re: p.re, im: p.im });
            let [re, im] = polynomials.side_by_side.at(pulp::Scalar, &packed);
            for (lane, polynomial) in lanes.iter().enumerate() {
                let summed = split_dot(polynomial, &powers);
                assert_eq!(bits(summed), bits(Complex64::new(re[lane], im[lane])), "node {j}, lane {lane}");
            }
            let e = Complex64::new(points.e.re[j], points.e.im[j]);
            let kernel = PointKernel { polynomials: &polynomials, s, e, u: points.u[j] };
            let (f, df) = pulp::Simd::vectorize(pulp::Scalar, kernel);
            let (dispatched_f, dispatched_df) =
                ARCH.dispatch(PointKernel { polynomials: &polynomials, s, e, u: points.u[j] });
            assert_eq!((bits(f), bits(df)), (bits(dispatched_f), bits(dispatched_df)), "node {j}");
        }
        let s = Complex64::new(0.03, 7.4);
        let value =
            |c: &[f64]| -> Complex64 { c.iter().rev().fold(Complex64::default(), |acc, &c| acc * s + c) };
        let [delta, a_i, a_o, b] = polynomials.one_by_one.map(|p| value(&p.value));
        let [_, da_i, da_o, db] = polynomials.one_by_one.map(|p| value(&p.derivative));
        let q = |p: [f64; 2]| TAU * (p[0] + s * p[1]) - p[1];
        let (q_i, q_o) = (q(polynomials.p_inner), q(polynomials.p_outer));
        let [g_i, g_o, h] = [5, 6, 7].map(|lane| value(&lanes[lane]));
        let size = (delta.norm() + a_i.norm() + a_o.norm() + b.norm()) * (1.0 + q_i.norm() + q_o.norm());
        assert!((g_i - (delta * q_o + da_o - TAU * a_o)).norm() <= 1e-14 * size);
        assert!((g_o - (delta * q_i + da_i - TAU * a_i)).norm() <= 1e-14 * size);
        assert!((h - (a_o * q_i + a_i * q_o + db - 2.0 * TAU * b)).norm() <= 1e-14 * size);
    }

    #[test]
    fn every_instruction_set_gives_the_same_bits() {
        let (polynomials, _, mut points) = segment();
        let bits = |kernel: &SegmentKernel| {
            kernel.ratio.re[..SEGMENT_NODES]
                .iter()
                .chain(&kernel.ratio.im[..SEGMENT_NODES])
                .map(|x| x.to_bits())
                .collect::<Vec<_>>()
        };
        let mut scalar = SegmentKernel::new(&polynomials, &mut points);
        pulp::Simd::vectorize(pulp::Scalar, &mut scalar);
        let scalar = bits(&scalar);
        let mut dispatched = SegmentKernel::new(&polynomials, &mut points);
        pulp::Arch::new().dispatch(&mut dispatched);
        assert_eq!(scalar, bits(&dispatched));
        #[cfg(target_arch = "x86_64")]
        if let Some(v3) = pulp::x86::V3::try_new() {
            let mut avx2 = SegmentKernel::new(&polynomials, &mut points);
            pulp::Simd::vectorize(v3, &mut avx2);
            assert_eq!(scalar, bits(&avx2));
        }
    }

    #[test]
    fn an_exact_zero_gives_an_infinite_log_derivative() {
        let (polynomials, _, mut points) = segment();
        let zero = WithDerivative { value: [0.0; 7], derivative: [0.0; 6] };
        let vanishing = polynomials.with_polynomials(&[zero; 4]);
        let infinite = Complex64::new(f64::INFINITY, 0.0);
        let mut out = [Complex64::default(); SEGMENT_NODES];
        vanishing.log_derivatives_at(&mut points, &mut out);
        assert!(out.iter().all(|z| *z == infinite));
        let mut scalar = SegmentKernel::new(&vanishing, &mut points);
        pulp::Simd::vectorize(pulp::Scalar, &mut scalar);
        scalar.write_log_derivatives(&mut out);
        assert!(out.iter().all(|z| *z == infinite));
    }
}
