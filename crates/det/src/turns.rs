//! sin 2πt and cos 2πt for t in turns, the phase of the delay factor
//! e^{−2πs} (one revolution is one turn).
//!
//! `(TAU * t).sin_cos()` first rounds 2π·t, which loses |t|·2π·2⁻⁵³ of
//! phase (1e-14 at t = 30), and then pays for libm's general reduction
//! modulo π/2. In turns the reduction is exact: t = q/4 + r with q an
//! integer and |r| ≤ 1/8 (the subtraction is exact), and what is left is
//! one polynomial each for sin 2πr and cos 2πr, fitted on |r| ≤ 1/8 (near-
//! minimax, Chebyshev fit in 50-digit arithmetic; the approximation
//! errors are 0.13 and 0.23 ulp; with the arithmetic's
//! rounding, 1.5ε relative at most). Each step rounded once or twice
//! ([`crate::rounding`]): the same bits on every instruction set either
//! way, inlined into the callers' loops.

use std::f64::consts::TAU;

use crate::rounding::{INTEGER_ROUNDER, Rounding};

/// 2π − TAU (the part of 2π below f64's TAU).
const TAU_TAIL: f64 = 2.449_293_598_294_706_4e-16;

/// (sin 2πr / r − 2π) / r², lowest power of r² first, for |r| ≤ 1/8.
const SIN_TAIL: [f64; 6] = [
    -41.341_702_240_399_755,
    81.605_249_276_051_7,
    -76.705_859_735_620_93,
    42.058_689_180_885_12,
    -15.094_054_182_079_999,
    3.786_433_349_565_45,
];

/// (cos 2πr − 1) / r², lowest power of r² first, for |r| ≤ 1/8.
const COS_TAIL: [f64; 7] = [
    -19.739_208_802_178_716,
    64.939_394_022_668_24,
    -85.456_817_206_643_8,
    60.244_641_352_702_01,
    -26.426_253_275_854_723,
    7.903_206_911_569_678,
    -1.699_034_394_066_063_7,
];

/// |t| from which [`sin_cos_turns`] hands over to libm: 4t + 1.5·2⁵² must
/// round to the integer nearest 4t (|4t| < 2⁵¹).
const EXACT_REDUCTION_LIMIT: f64 = (1u64 << 48) as f64;

/// (sin 2πt, cos 2πt) for t in turns (dimensionless), each step of the
/// polynomials rounded as `R` says, within 2ε relative of the exact values
/// (1.5ε measured rounded separately, 1.0ε fused); exactly (0, ±1) or (±1, 0) at multiples of
/// a quarter turn. Beyond |t| = 2⁴⁸ (and for t not finite) it is
/// `(TAU * t).sin_cos()`.
#[inline(always)]
pub(crate) fn sin_cos_turns<R: Rounding>(t: f64) -> (f64, f64) {
    // One comparison, false for NaN too.
    if t.abs() < EXACT_REDUCTION_LIMIT { reduced::<R>(t) } else { (TAU * t).sin_cos() }
}

/// [`sin_cos_turns`] for |t| < [`EXACT_REDUCTION_LIMIT`].
#[inline(always)]
fn reduced<R: Rounding>(t: f64) -> (f64, f64) {
    // Quarter turns to the nearest integer q by INTEGER_ROUNDER: the low
    // mantissa bits of the sum are q mod 4 (negative q included). 4t is
    // exact, so the sum is rounded once either way.
    let shifted = R::mul_add(4.0, t, INTEGER_ROUNDER);
    let quarters = shifted - INTEGER_ROUNDER;
    let quadrant = shifted.to_bits() & 3;
    // Exact: r and t are multiples of t's ulp and |r| ≤ 1/8 ≤ |t| or r = t.
    let r = R::mul_add(-0.25, quarters, t);
    let z = r * r;
    // Estrin's scheme: pairs of coefficients, then the pairs by powers of
    // z², so the chain of dependent operations is short (the phase is on
    // the critical path of every single evaluation of det A).
    let z2 = z * z;
    let z4 = z2 * z2;
    let pair = |c: &[f64], k: usize| R::mul_add(z, c[k + 1], c[k]);
    let sin_tail = R::mul_add(z4, pair(&SIN_TAIL, 4), R::mul_add(z2, pair(&SIN_TAIL, 2), pair(&SIN_TAIL, 0)));
    let cos_tail = R::mul_add(
        z4,
        R::mul_add(z2, COS_TAIL[6], pair(&COS_TAIL, 4)),
        R::mul_add(z2, pair(&COS_TAIL, 2), pair(&COS_TAIL, 0)),
    );
    let sin = R::mul_add(TAU, r, r * R::mul_add(z, sin_tail, TAU_TAIL));
    let cos = R::mul_add(z, cos_tail, 1.0);
    // 2πt = 2πr + q·π/2: (sin, cos), (cos, −sin), (−sin, −cos), (−cos, sin)
    // for q = 0..3, by a swap and sign flips rather than a branch on q
    // (which a sequence of unrelated phases would mispredict).
    let (first, second) = if quadrant & 1 == 1 { (cos, sin) } else { (sin, cos) };
    let sin_sign = (quadrant & 2) << 62;
    let cos_sign = ((quadrant + 1) & 2) << 62;
    (f64::from_bits(first.to_bits() ^ sin_sign), f64::from_bits(second.to_bits() ^ cos_sign))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rounding::{Fused, Separate};

    /// Both roundings, for the tests to hold of each.
    /// (sin 2πt, cos 2πt) rounded one way.
    type SinCos = fn(f64) -> (f64, f64);

    const ROUNDINGS: [(&str, SinCos); 2] =
        [("separate", sin_cos_turns::<Separate>), ("fused", sin_cos_turns::<Fused>)];

    /// sin and cos of 2πr for |r| ≤ 1/8 to about half an ulp: libm at the
    /// rounded angle x plus the first-order correction for the angle's
    /// rounding error (2πr − x, from a fused product and TAU's tail).
    fn reference(r: f64) -> (f64, f64) {
        let x = TAU * r;
        let tail = TAU.mul_add(r, -x) + TAU_TAIL * r;
        let (sin, cos) = x.sin_cos();
        (sin + cos * tail, cos - sin * tail)
    }

    /// The error relative to the reference, in units of f64's ε = 2⁻⁵²
    /// (one ε relative is between half an ulp and one ulp).
    fn epsilons(value: f64, reference: f64) -> f64 {
        (value - reference).abs() / (f64::EPSILON * reference.abs().max(f64::MIN_POSITIVE))
    }

    #[test]
    fn within_an_ulp_of_the_reference_on_the_reduced_range() {
        for (rounding, sin_cos_turns) in ROUNDINGS {
            let mut worst = (0.0_f64, 0.0_f64);
            for i in -20_000..=20_000 {
                let r = f64::from(i) / 160_000.0 + 1e-9; // covers |r| ≤ 1/8
                let r = r.clamp(-0.125, 0.125);
                let (sin, cos) = sin_cos_turns(r);
                let (sin_ref, cos_ref) = reference(r);
                worst = (worst.0.max(epsilons(sin, sin_ref)), worst.1.max(epsilons(cos, cos_ref)));
            }
            // Measured (the reference's own error included): 1.50 ε for
            // sin, 1.40 ε for cos rounded separately; 1.00 ε and 0.71 ε
            // fused.
            assert!(worst.0 <= 2.0 && worst.1 <= 2.0, "{rounding}: worst (sin, cos) error {worst:?} ε");
        }
    }

    #[test]
    fn every_quadrant_and_whole_turns_reduce_exactly() {
        for (rounding, sin_cos_turns) in ROUNDINGS {
            for r in [0.0, 1e-300, 0.01, 0.0625, 0.124_999, -0.03, -0.124_999] {
                let (sin, cos) = sin_cos_turns(r);
                for turns in [-1_000_003.0, -2.0, -1.0, 0.0, 1.0, 7.0, 4_096.0, 123_456_789.0] {
                    // t = turns + q/4 + r is exact for these magnitudes.
                    let expected = [(sin, cos), (cos, -sin), (-sin, -cos), (-cos, sin)];
                    for (q, &(sin_q, cos_q)) in expected.iter().enumerate() {
                        let t = turns + 0.25 * q as f64 + r;
                        if t - turns - 0.25 * q as f64 != r {
                            continue; // not representable around this many turns
                        }
                        assert_eq!(sin_cos_turns(t), (sin_q, cos_q), "{rounding}: t = {t}");
                    }
                }
            }
            assert_eq!(sin_cos_turns(0.25), (1.0, 0.0));
            assert_eq!(sin_cos_turns(-0.5), (-0.0, -1.0));
        }
    }

    #[test]
    fn agrees_with_libm_and_with_exact_values() {
        for (rounding, sin_cos_turns) in ROUNDINGS {
            for t in [0.3, -2.7, 10.0058, 29.51, -41.39, 1e3 + 0.1] {
                let (sin, cos) = sin_cos_turns(t);
                let (libm_sin, libm_cos) = (TAU * t).sin_cos();
                // libm's error is that of the rounded angle, |2πt|·2⁻⁵³.
                let tolerance = 4.0 * TAU * t.abs() * f64::EPSILON;
                assert!(
                    (sin - libm_sin).abs() <= tolerance && (cos - libm_cos).abs() <= tolerance,
                    "{rounding}: t = {t}"
                );
            }
            let half_sqrt2 = std::f64::consts::FRAC_1_SQRT_2;
            assert!(epsilons(sin_cos_turns(0.125).0, half_sqrt2) <= 2.0);
            assert!(epsilons(sin_cos_turns(1.0 / 12.0).0, 0.5) <= 2.0);
            assert!(epsilons(sin_cos_turns(1.0 / 6.0).1, 0.5) <= 2.0);
            let (sin, cos) = sin_cos_turns(f64::NAN);
            assert!(sin.is_nan() && cos.is_nan());
            assert_eq!(sin_cos_turns(1e300), (TAU * 1e300).sin_cos());
        }
    }
}
