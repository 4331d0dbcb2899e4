//! e^x for the magnitude of the delay factor βe^{−2πs}, inlined into the
//! evaluation of det A.
//!
//! libm's `exp` is a call: in the single evaluation of det A (Newton's,
//! ~50 ns) it cost about 50 instructions with the call and the registers
//! saved around it, and its result starts the chain of dependent products
//! that ends in (det A)′/det A. Here x = (k + j/64)·ln 2 + r with k, j
//! integers, 0 ≤ j < 64 and |r| ≤ ln 2/128 (Cody–Waite reduction in two
//! parts, exact), and e^x = 2^k · 2^{j/64} · e^r with 2^{j/64} from a table
//! (each entry correctly rounded) and e^r − 1 a Taylor polynomial of degree
//! 5 (truncation below 4e-17 relative). Each step rounded once or twice
//! ([`crate::rounding`]): the same bits on every instruction set either
//! way.

use crate::rounding::{INTEGER_ROUNDER, Rounding};

/// 2^{j/64} for j = 0..64, each correctly rounded (computed in 200-bit
/// arithmetic).
const TWO_TO_J_OVER_64: [f64; 64] = [
    1.0,
    1.0108892860517005,
    1.0218971486541166,
    1.0330248790212284,
    1.0442737824274138,
    1.0556451783605572,
    1.0671404006768237,
    1.0787607977571199,
    1.0905077326652577,
    1.102382583307841,
    1.1143867425958924,
    1.1265216186082418,
    1.1387886347566916,
    1.1511892299529827,
    1.1637248587775775,
    1.1763969916502812,
    1.189207115002721,
    1.202156731452703,
    1.215247359980469,
    1.22848053610687,
    1.241857812073484,
    1.255380757024691,
    1.2690509571917332,
    1.2828700160787783,
    1.2968395546510096,
    1.3109612115247644,
    1.3252366431597413,
    1.339667524053303,
    1.3542555469368927,
    1.3690024229745905,
    1.383909881963832,
    1.3989796725383112,
    std::f64::consts::SQRT_2,
    1.42961333839197,
    1.4451808069770467,
    1.460917794180647,
    1.4768261459394993,
    1.4929077282912648,
    1.5091644275934228,
    1.5255981507445384,
    1.5422108254079407,
    1.559004400237837,
    1.5759808451078865,
    1.593142151342267,
    1.6104903319492543,
    1.6280274218573478,
    1.645755478153965,
    1.6636765803267364,
    1.681792830507429,
    1.7001063537185235,
    1.718619298122478,
    1.7373338352737062,
    1.7562521603732995,
    1.7753764925265212,
    1.7947090750031072,
    1.8142521755003989,
    1.8340080864093424,
    1.8539791250833855,
    1.8741676341103,
    1.8945759815869656,
    1.9152065613971474,
    1.9360617934922943,
    1.9571441241754002,
    1.978456026387951,
];

/// 64/ln 2: x in units of ln 2/64.
const SIXTY_FOUR_OVER_LN2: f64 = 92.332_482_616_893_66;

/// ln 2/64 in two parts: the first with 34 significant bits, so that its
/// product with an integer below 2¹⁷ in magnitude is exact.
const LN2_OVER_64_HIGH: f64 = 0.010_830_424_695_996_044;
const LN2_OVER_64_LOW: f64 = 2.531_017_216_665_087_7e-13;

/// |x| up to which [`exp`] reduces: the result is a normal number and k·64 + j
/// below 2¹⁷ in magnitude. Beyond, and for NaN, it is libm's `x.exp()`.
const REDUCTION_LIMIT: f64 = 708.0;

/// e^x (dimensionless), each step rounded as `R` says, within 1.3 ulp of
/// the exact value (1.26 ulp measured either way); exactly 1 at x = 0. Beyond
/// |x| = 708 (subnormal or overflowing results) and for NaN it is
/// `x.exp()`.
#[inline(always)]
pub(crate) fn exp<R: Rounding>(x: f64) -> f64 {
    // One comparison, false for NaN too.
    if x.abs() <= REDUCTION_LIMIT { reduced::<R>(x) } else { x.exp() }
}

/// [`exp`] for |x| ≤ [`REDUCTION_LIMIT`].
#[inline(always)]
fn reduced<R: Rounding>(x: f64) -> f64 {
    // n = 64k + j to the nearest integer by INTEGER_ROUNDER (the low
    // mantissa bits of the sum are n, two's complement).
    let shifted = R::mul_add(x, SIXTY_FOUR_OVER_LN2, INTEGER_ROUNDER);
    let n_float = shifted - INTEGER_ROUNDER;
    let n = shifted.to_bits().wrapping_sub(INTEGER_ROUNDER.to_bits()) as i64;
    let r = R::mul_add(-n_float, LN2_OVER_64_LOW, R::mul_add(-n_float, LN2_OVER_64_HIGH, x));
    // e^r − 1 = r + r²(1/2 + r/6 + r²(1/24 + r/120)).
    let r2 = r * r;
    let tail = R::mul_add(r2, R::mul_add(r, 1.0 / 120.0, 1.0 / 24.0), R::mul_add(r, 1.0 / 6.0, 0.5));
    let expm1 = R::mul_add(r2, tail, r);
    // 2^k·2^{j/64}: k added to the table entry's exponent (a normal result).
    let entry = TWO_TO_J_OVER_64[(n & 63) as usize];
    let scale = f64::from_bits(entry.to_bits().wrapping_add(((n >> 6) as u64) << 52));
    R::mul_add(scale, expm1, scale)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rounding::{Fused, Separate};

    /// Both roundings, for the tests to hold of each.
    /// e^x rounded one way.
    type Exp = fn(f64) -> f64;

    const ROUNDINGS: [(&str, Exp); 2] = [("separate", exp::<Separate>), ("fused", exp::<Fused>)];

    /// |value − reference| in units of the reference's ulp.
    fn ulps(value: f64, reference: f64) -> f64 {
        let ulp = f64::from_bits(reference.to_bits() + 1) - reference;
        (value - reference).abs() / ulp
    }

    #[test]
    fn within_about_an_ulp_of_libm_over_the_reduced_range() {
        for (rounding, exp) in ROUNDINGS {
            let mut worst = 0.0_f64;
            for i in -200_000..=200_000 {
                let x = f64::from(i) * (REDUCTION_LIMIT / 200_000.0) + 1e-7;
                worst = worst.max(ulps(exp(x), x.exp()));
            }
            // Fine steps near 0, where the table index and k change sign.
            for i in -20_000..=20_000 {
                let x = f64::from(i) * 1e-5;
                worst = worst.max(ulps(exp(x), x.exp()));
            }
            // libm is within 0.52 ulp of the exact value; measured: 1.0 ulp
            // from libm either way (1.26 ulp from the exact value either
            // way, in 120-bit arithmetic on 10⁵ random points: the table's
            // rounding and the last step's).
            assert!(worst <= 1.5, "{rounding}: worst error {worst} ulp against libm");
        }
    }

    #[test]
    fn exact_where_the_reduction_is() {
        for (rounding, exp) in ROUNDINGS {
            assert_eq!(exp(0.0), 1.0);
            assert_eq!(exp(-0.0), 1.0);
            // Whole multiples of ln 2/64 land on the table within rounding of x.
            for (n, entry) in TWO_TO_J_OVER_64.iter().enumerate() {
                let x = n as f64 * (std::f64::consts::LN_2 / 64.0);
                assert!(ulps(exp(x), *entry) <= 1.0, "{rounding}: n = {n}");
            }
        }
    }

    #[test]
    fn hands_over_to_libm_beyond_the_limit() {
        for (rounding, exp) in ROUNDINGS {
            for x in [-708.5, -745.0, -800.0, 709.5, f64::INFINITY, f64::NEG_INFINITY] {
                assert_eq!(exp(x), x.exp(), "{rounding}: x = {x}");
            }
            assert!(exp(f64::NAN).is_nan());
            assert_eq!(exp(-1e300), 0.0);
        }
    }
}
