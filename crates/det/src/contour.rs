//! Argument-principle integrals on the boundary of a rectangle.
//!
//! For f analytic inside and on a contour Γ with no zero on Γ,
//! (1/2πi)∮ ζᵏ f'(z)/f(z) dz = Σ_j ζ_jᵏ over the zeros z_j inside Γ
//! (counted with multiplicity), with ζ = (z − c)/ρ for any centre c and
//! scale ρ. k = 0 gives the number of zeros (the argument principle); k ≥ 1
//! give the power sums from which the zeros themselves follow (Delves &
//! Lyness, "A numerical method for locating the zeros of an analytic
//! function", Math. Comp. 21, 1967).
//!
//! Each edge is integrated by adaptive 31-point Gauss–Kronrod quadrature
//! (Piessens et al., QUADPACK, routine QK31), bisecting a segment until the
//! difference between the embedded 15-point Gauss and the Kronrod result is
//! below its share of the tolerance. A zero on or very near the contour
//! shows as a huge integrand or a segment that will not converge; then the
//! integral is refused and the caller moves the edge.

use num_complex::Complex64;

use crate::newton::LogDerivative;
use crate::region::{Edge, Region};

/// Highest power-sum order computed: a rectangle holding more zeros than
/// this is subdivided before its zeros are located.
pub const MAX_MOMENT: usize = 8;

/// QK31 abscissae on [−1, 1] (non-negative half, descending), QUADPACK.
#[allow(clippy::excessive_precision)] // QUADPACK's published digits, kept verbatim
const XGK: [f64; 16] = [
    0.998_002_298_693_397_060_285_172_840_152_271,
    0.987_992_518_020_485_428_489_565_718_586_613,
    0.967_739_075_679_139_134_257_347_978_784_337,
    0.937_273_392_400_705_904_307_758_947_710_209,
    0.897_264_532_344_081_900_882_509_656_454_496,
    0.848_206_583_410_427_216_200_648_320_774_217,
    0.790_418_501_442_465_932_967_649_294_817_947,
    0.724_417_731_360_170_047_416_186_054_613_938,
    0.650_996_741_297_416_970_533_735_895_313_275,
    0.570_972_172_608_538_847_537_226_737_253_911,
    0.485_081_863_640_239_680_693_655_740_232_351,
    0.394_151_347_077_563_369_897_207_370_981_045,
    0.299_180_007_153_168_812_166_780_024_266_389,
    0.201_194_093_997_434_522_300_628_303_394_596,
    0.101_142_066_918_717_499_027_074_231_447_392,
    0.0,
];
/// QK31 Kronrod weights matching [`XGK`].
#[allow(clippy::excessive_precision)] // QUADPACK's published digits, kept verbatim
const WGK: [f64; 16] = [
    0.005_377_479_872_923_348_987_792_051_430_128,
    0.015_007_947_329_316_122_538_374_763_075_807,
    0.025_460_847_326_715_320_186_874_001_019_653,
    0.035_346_360_791_375_846_222_037_948_478_360,
    0.044_589_751_324_764_876_608_227_299_373_280,
    0.053_481_524_690_928_087_265_343_147_239_430,
    0.062_009_567_800_670_640_285_139_230_960_803,
    0.069_854_121_318_728_258_709_520_077_099_147,
    0.076_849_680_757_720_378_894_432_777_482_659,
    0.083_080_502_823_133_021_038_289_247_286_104,
    0.088_564_443_056_211_770_647_275_443_693_774,
    0.093_126_598_170_825_321_225_486_872_747_346,
    0.096_642_726_983_623_678_505_179_907_627_589,
    0.099_173_598_721_791_959_332_393_173_484_603,
    0.100_769_845_523_875_595_044_946_662_617_570,
    0.101_330_007_014_791_549_017_374_792_767_493,
];
/// 15-point Gauss weights for the odd-indexed abscissae XGK[1], XGK[3], …,
/// XGK[13] and (last) the centre XGK[15].
#[allow(clippy::excessive_precision)] // QUADPACK's published digits, kept verbatim
const WG: [f64; 8] = [
    0.030_753_241_996_117_268_354_628_393_577_204,
    0.070_366_047_488_108_124_709_267_416_450_667,
    0.107_159_220_467_171_935_011_869_546_685_869,
    0.139_570_677_926_154_314_447_804_794_511_028,
    0.166_269_205_816_993_933_553_200_860_481_209,
    0.186_161_000_015_562_211_026_800_561_866_423,
    0.198_431_485_327_111_576_456_118_326_443_839,
    0.202_578_241_925_561_272_880_620_199_967_519,
];

/// Settings of [`integrate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContourOptions {
    /// Absolute tolerance on each normalised moment (1/2πi)∮ζᵏ f'/f dz
    /// relative to max|ζ|ᵏ on the contour, shared among segments in
    /// proportion to their length. Default 1e-7: the count needs far less,
    /// and Newton polishes the roots seeded from the moments to round-off.
    pub tolerance: f64,
    /// Deepest bisection of an edge (segments of 2^−depth of the edge) before
    /// the edge is declared to pass too close to a zero. Default 7.
    pub max_depth: u32,
    /// An integrand |f'/f| above this divided by the rectangle's smaller side
    /// means a zero within about that fraction of the contour. Default 1e3.
    pub near_root_ratio: f64,
}

impl Default for ContourOptions {
    fn default() -> Self {
        Self { tolerance: 1e-7, max_depth: 7, near_root_ratio: 1e3 }
    }
}

/// The argument-principle integrals of one rectangle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContourIntegrals {
    /// The rectangle integrated over.
    pub contour: Region,
    /// Centre c of the normalisation ζ = (z − c)/ρ.
    pub center: Complex64,
    /// Scale ρ of the normalisation: half the longer side.
    pub scale: f64,
    /// Number of zeros inside, counted with multiplicity.
    pub count: usize,
    /// μ_k = (1/2πi)∮ζᵏ f'/f dz for k = 0..=MAX_MOMENT; μ_0 ≈ count.
    pub moments: [Complex64; MAX_MOMENT + 1],
    /// Estimated absolute error of every μ_k (sum of the segment estimates).
    pub error: f64,
}

impl ContourIntegrals {
    /// Normalised coordinate ζ = (z − c)/ρ of a point.
    pub fn normalise(&self, z: Complex64) -> Complex64 {
        (z - self.center) / self.scale
    }

    /// Point z = c + ρζ of a normalised coordinate.
    pub fn denormalise(&self, zeta: Complex64) -> Complex64 {
        self.center + zeta * self.scale
    }
}

/// Why a rectangle's integrals were refused.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ContourFailure {
    /// A zero lies on or very near this edge, close to `at`.
    NearRoot {
        /// The edge concerned.
        edge: Edge,
        /// A point of the edge near the zero.
        at: Complex64,
    },
    /// The integrand was not finite (an evaluation overflowed or failed).
    NonFinite {
        /// The edge concerned.
        edge: Edge,
        /// The point evaluated.
        at: Complex64,
    },
    /// The quadrature converged to a count that is not clearly an integer.
    NotInteger {
        /// The value of (1/2πi)∮ f'/f dz.
        value: Complex64,
    },
}

impl ContourFailure {
    /// The edge to move, if the failure points at one.
    pub fn edge(&self) -> Option<Edge> {
        match self {
            Self::NearRoot { edge, .. } | Self::NonFinite { edge, .. } => Some(*edge),
            Self::NotInteger { .. } => None,
        }
    }
}

type Moments = [Complex64; MAX_MOMENT + 1];

/// Integrates the normalised moments over the boundary of `contour`,
/// counter-clockwise. Adds the evaluations made to `evaluations`.
pub fn integrate<F: LogDerivative + ?Sized>(
    f: &F,
    contour: &Region,
    options: &ContourOptions,
    evaluations: &mut usize,
) -> Result<ContourIntegrals, ContourFailure> {
    let center = contour.center();
    let scale = 0.5 * contour.width().max(contour.height());
    let near_root_bound = options.near_root_ratio / contour.width().min(contour.height());
    let corners = contour.corners();
    let perimeter = 2.0 * (contour.width() + contour.height());
    let mut total = [Complex64::default(); MAX_MOMENT + 1];
    let mut error = 0.0;
    for (k, edge) in Edge::ALL.into_iter().enumerate() {
        let (a, b) = (corners[k], corners[(k + 1) % 4]);
        // Explicit stack of segments (start, end, depth): no allocation.
        let mut stack = [(Complex64::default(), Complex64::default(), 0u32); 64];
        stack[0] = (a, b, 0);
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let (sa, sb, depth) = stack[top];
            let length = (sb - sa).norm();
            let budget = options.tolerance * length / perimeter;
            let segment = kronrod_segment(f, sa, sb, center, scale, near_root_bound, evaluations).map_err(
                |(at, finite)| {
                    if finite {
                        ContourFailure::NearRoot { edge, at }
                    } else {
                        ContourFailure::NonFinite { edge, at }
                    }
                },
            )?;
            if segment.error <= budget {
                for (t, m) in total.iter_mut().zip(segment.kronrod) {
                    *t += m;
                }
                error += segment.error;
            } else if depth < options.max_depth && top + 2 <= stack.len() {
                let mid = 0.5 * (sa + sb);
                // Push the second half first so segments are summed in order.
                stack[top] = (mid, sb, depth + 1);
                stack[top + 1] = (sa, mid, depth + 1);
                top += 2;
            } else {
                return Err(ContourFailure::NearRoot { edge, at: 0.5 * (sa + sb) });
            }
        }
    }
    let value = total[0];
    let nearest = value.re.round();
    if (value.re - nearest).abs() > 1e-3 || value.im.abs() > 1e-3 || nearest < 0.0 {
        return Err(ContourFailure::NotInteger { value });
    }
    Ok(ContourIntegrals { contour: *contour, center, scale, count: nearest as usize, moments: total, error })
}

struct Segment {
    kronrod: Moments,
    error: f64,
}

/// QK31 on the straight segment a→b of all moments at once, divided by 2πi.
/// Err((point, finite)) when the integrand at `point` exceeds the near-root
/// bound (`finite` true) or is not finite.
fn kronrod_segment<F: LogDerivative + ?Sized>(
    f: &F,
    a: Complex64,
    b: Complex64,
    center: Complex64,
    scale: f64,
    near_root_bound: f64,
    evaluations: &mut usize,
) -> Result<Segment, (Complex64, bool)> {
    let mid = 0.5 * (a + b);
    let half = 0.5 * (b - a);
    // dz/(2πi) = half·dx/(2πi).
    let jacobian = half / Complex64::new(0.0, std::f64::consts::TAU);
    let mut kronrod = [Complex64::default(); MAX_MOMENT + 1];
    let mut gauss = [Complex64::default(); MAX_MOMENT + 1];
    let mut node = |z: Complex64, wk: f64, wg: f64| -> Result<(), (Complex64, bool)> {
        let l = f.log_derivative(z);
        *evaluations += 1;
        if !(l.re.is_finite() && l.im.is_finite()) {
            return Err((z, l.re.is_infinite() || l.im.is_infinite()));
        }
        if l.norm() > near_root_bound {
            return Err((z, true));
        }
        let zeta = (z - center) / scale;
        let mut term = l * jacobian;
        for k in 0..=MAX_MOMENT {
            kronrod[k] += term * wk;
            gauss[k] += term * wg;
            term *= zeta;
        }
        Ok(())
    };
    node(mid, WGK[15], WG[7])?;
    for j in 0..15 {
        let wg = if j % 2 == 1 { WG[j / 2] } else { 0.0 };
        let offset = half * XGK[j];
        node(mid - offset, WGK[j], wg)?;
        node(mid + offset, WGK[j], wg)?;
    }
    // Error of moment k relative to the size r^k of ζ^k on the segment,
    // with QUADPACK's estimate min(d, (200 d)^1.5) for the Kronrod result
    // given the Gauss–Kronrod difference d (QK31, Piessens et al. 1983).
    let r = ((a - center) / scale).norm().max(((b - center) / scale).norm()).max(1.0);
    let mut size = 1.0;
    let mut difference = 0.0_f64;
    for (k, g) in kronrod.iter().zip(&gauss) {
        difference = difference.max((k - g).norm() / size);
        size *= r;
    }
    let error = difference.min((200.0 * difference).powf(1.5));
    Ok(Segment { kronrod, error })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Evaluation;

    struct Poly(Vec<Complex64>);
    impl LogDerivative for Poly {
        fn evaluate(&self, s: Complex64) -> Evaluation {
            Evaluation {
                log_derivative: self.0.iter().map(|r| (s - r).inv()).sum(),
                ln_det: self.0.iter().map(|r| (s - r).ln()).sum(),
            }
        }
    }

    /// The Gauss rule integrates x^k exactly up to degree 29, the Kronrod
    /// rule up to degree 45 (guards the transcribed constants).
    #[test]
    fn kronrod_constants_are_exact_for_polynomials() {
        for k in 0..=45u32 {
            let exact = if k % 2 == 1 { 0.0 } else { 2.0 / f64::from(k + 1) };
            let mut kronrod = WGK[15] * 0f64.powi(k as i32);
            let mut gauss = WG[7] * 0f64.powi(k as i32);
            for j in 0..15 {
                let x = XGK[j];
                let both = x.powi(k as i32) + (-x).powi(k as i32);
                kronrod += WGK[j] * both;
                if j % 2 == 1 {
                    gauss += WG[j / 2] * both;
                }
            }
            assert!((kronrod - exact).abs() < 1e-14, "Kronrod, degree {k}");
            if k <= 29 {
                assert!((gauss - exact).abs() < 1e-14, "Gauss, degree {k}");
            }
        }
    }

    #[test]
    fn counts_and_power_sums_of_a_polynomial() {
        let roots = vec![
            Complex64::new(0.1, 0.2),
            Complex64::new(-0.3, -0.1),
            Complex64::new(0.35, 0.4),
            Complex64::new(2.0, 0.0), // outside
        ];
        let f = Poly(roots.clone());
        let region = Region::new(-0.5, 0.5, -0.5, 0.5).unwrap();
        let mut n = 0;
        let ints = integrate(&f, &region, &ContourOptions::default(), &mut n).unwrap();
        assert_eq!(ints.count, 3);
        for k in 1..=MAX_MOMENT {
            let want: Complex64 = roots[..3].iter().map(|&r| ints.normalise(r).powu(k as u32)).sum();
            assert!((ints.moments[k] - want).norm() < 1e-8, "k = {k}");
        }
        assert!(n >= 4 * 31);
    }

    #[test]
    fn refuses_a_root_on_the_contour() {
        let f = Poly(vec![Complex64::new(0.5, 0.1)]);
        let region = Region::new(-0.5, 0.5, -0.5, 0.5).unwrap();
        let mut n = 0;
        let err = integrate(&f, &region, &ContourOptions::default(), &mut n).unwrap_err();
        assert_eq!(err.edge(), Some(Edge::Right));
    }
}
