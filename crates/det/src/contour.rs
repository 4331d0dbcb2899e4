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
//! Each edge is integrated by adaptive 15-point Gauss–Kronrod quadrature
//! (Piessens et al., QUADPACK, routine QK15), bisecting a segment until the
//! error estimated from the difference between the embedded 7-point Gauss
//! and the Kronrod result is below its share of the tolerance. A zero on or
//! very near the contour shows as a huge integrand or a segment that will
//! not converge; then the integral is refused and the caller moves the
//! edge.

use num_complex::Complex64;

use crate::newton::LogDerivative;
use crate::region::{Edge, Region};

/// Highest power-sum order computed: a rectangle holding more zeros than
/// this is subdivided before its zeros are located.
pub const MAX_MOMENT: usize = 8;

/// Moments μ_0, μ_1, μ_2 carry the quadrature error estimate: the count and
/// the first two power sums, which settle the roots of the common one- and
/// two-root strips. Higher moments only seed Newton and are checked against
/// the polished roots, so a less accurate one costs a subdivision, never a
/// wrong root.
const ERROR_MOMENTS: usize = 3;

/// QK15 abscissae on [−1, 1] (non-negative half, descending, the centre
/// last), QUADPACK.
#[allow(clippy::excessive_precision)] // QUADPACK's published digits, kept verbatim
const XGK15: [f64; 8] = [
    0.991_455_371_120_812_639_206_854_697_526_329,
    0.949_107_912_342_758_524_526_189_684_047_851,
    0.864_864_423_359_769_072_789_712_788_640_926,
    0.741_531_185_599_394_439_863_864_773_280_788,
    0.586_087_235_467_691_130_294_144_845_693_013,
    0.405_845_151_377_397_166_906_606_412_076_961,
    0.207_784_955_007_898_467_600_689_403_773_245,
    0.0,
];
/// QK15 Kronrod weights matching [`XGK15`].
#[allow(clippy::excessive_precision)] // QUADPACK's published digits, kept verbatim
const WGK15: [f64; 8] = [
    0.022_935_322_010_529_224_963_732_008_058_970,
    0.063_092_092_629_978_553_290_700_663_189_204,
    0.104_790_010_322_250_183_839_876_322_541_518,
    0.140_653_259_715_525_918_745_189_590_510_238,
    0.169_004_726_639_267_902_826_583_426_598_550,
    0.190_350_578_064_785_409_913_256_402_421_014,
    0.204_432_940_075_298_892_414_161_999_234_649,
    0.209_482_141_084_727_828_012_999_174_891_714,
];
/// 7-point Gauss weights for the odd-indexed abscissae XGK15[1], XGK15[3],
/// XGK15[5] and (last) the centre XGK15[7].
#[allow(clippy::excessive_precision)] // QUADPACK's published digits, kept verbatim
const WG15: [f64; 4] = [
    0.129_484_966_168_869_693_270_611_432_679_082,
    0.279_705_391_489_276_667_901_467_771_423_780,
    0.381_830_050_505_118_944_950_369_775_488_975,
    0.417_959_183_673_469_387_755_102_040_816_327,
];

/// Settings of [`integrate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContourOptions {
    /// Absolute tolerance on the normalised moments (1/2πi)∮ζᵏ f'/f dz,
    /// k ≤ 2, relative to max|ζ|ᵏ on the contour, shared among segments in
    /// proportion to their length, on QUADPACK's estimate min(d, (200d)^1.5)
    /// from the Gauss–Kronrod difference d. Default 1e-4: the count is
    /// accepted within 1e-3 of an integer and d itself is then below 1.1e-5;
    /// the moments only seed Newton, which polishes the roots to round-off,
    /// and the certificate compares the power sums of the polished roots
    /// with the moments within the error estimated here.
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
        Self { tolerance: 1e-4, max_depth: 7, near_root_ratio: 1e3 }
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
    /// μ_k = (1/2πi)∮ζᵏ f'/f dz for k ≤ max(2, min(count, MAX_MOMENT));
    /// μ_0 ≈ count; the entries above are zero (not needed, not computed).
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

impl std::fmt::Display for ContourFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::NearRoot { edge, at } => {
                write!(f, "a root lies on or next to the {} edge, near s = {at}", edge.name())
            }
            Self::NonFinite { edge, at } => {
                write!(f, "the integrand is not finite at s = {at} on the {} edge", edge.name())
            }
            Self::NotInteger { value } => write!(f, "the quadrature gave a count of {value}, not an integer"),
        }
    }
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

/// A Gauss–Kronrod pair: Kronrod abscissae (non-negative half, descending,
/// the centre last) and weights, and the weights of the embedded Gauss rule.
struct KronrodRule {
    xgk: &'static [f64],
    wgk: &'static [f64],
    wg: &'static [f64],
}

/// QUADPACK's QK15: 7-point Gauss inside 15-point Kronrod, the rule of
/// every segment. On the paper sweep it needs 49 evaluations per cell on
/// average at the default tolerance, against 70 for QK21 at 1e-7 (and
/// still 67 at 1e-4), with the same certified roots to 1e-14.
const RULE: KronrodRule = KronrodRule { xgk: &XGK15, wgk: &WGK15, wg: &WG15 };

/// Nodes of [`RULE`] per segment.
pub const SEGMENT_NODES: usize = 15;
const NODES: usize = SEGMENT_NODES;

/// The non-zero abscissae of [`RULE`] on [−1, 1] (non-negative half,
/// descending).
pub(crate) const SEGMENT_ABSCISSAE: [f64; (NODES - 1) / 2] = {
    let mut x = [0.0; (NODES - 1) / 2];
    let mut j = 0;
    while j < x.len() {
        x[j] = RULE.xgk[j];
        j += 1;
    }
    x
};

/// The quadrature nodes of the segment with midpoint `mid` and half-length
/// `half` (end minus start, halved): `mid`, then `mid − half·x_j`,
/// `mid + half·x_j` for each abscissa x_j of the rule, the order in which
/// [`crate::LogDerivative::segment_log_derivatives`] returns its values.
pub fn segment_nodes(mid: Complex64, half: Complex64) -> [Complex64; SEGMENT_NODES] {
    let mut z = [mid; NODES];
    for (j, x) in SEGMENT_ABSCISSAE.iter().enumerate() {
        z[1 + 2 * j] = mid - half * x;
        z[2 + 2 * j] = mid + half * x;
    }
    z
}

/// Kronrod and Gauss weights of the nodes of a segment, in the order of
/// [`SegmentSamples::values`].
const NODE_WEIGHTS: [(f64, f64); NODES] = {
    let mut weights = [(0.0, 0.0); NODES];
    let mut i = 0;
    while i < NODES {
        weights[i] = SegmentSamples::weights(i);
        i += 1;
    }
    weights
};

/// The parts of a segment's values side by side (re, im of the centre, re,
/// im of the next node, …) in groups of four, the last zero-padded.
const GROUPS: usize = (2 * NODES).div_ceil(4);

/// The real weights of the sums Fₙ of [`SegmentSamples::leading_moments`],
/// one row per sum, on the grouped parts of a segment's values: row
/// n < ERROR_MOMENTS holds wₖ·xⁿ, row ERROR_MOMENTS + n (wₖ − w_g)·xⁿ, for
/// the node's abscissa x on [−1, 1], each weight twice (for re and im) and
/// zero on the padding.
const SUM_WEIGHTS: [[[f64; 4]; GROUPS]; RULE_SUMS] = {
    let mut weights = [[[0.0; 4]; GROUPS]; RULE_SUMS];
    let mut i = 0;
    while i < NODES {
        let (wk, wg) = NODE_WEIGHTS[i];
        let x = if i == 0 {
            0.0
        } else if i % 2 == 1 {
            -SEGMENT_ABSCISSAE[(i - 1) / 2]
        } else {
            SEGMENT_ABSCISSAE[(i - 1) / 2]
        };
        let (group, lane) = (i / 2, 2 * (i % 2));
        let mut power = 1.0;
        let mut n = 0;
        while n < ERROR_MOMENTS {
            let (kronrod, difference) = (wk * power, (wk - wg) * power);
            weights[n][group][lane] = kronrod;
            weights[n][group][lane + 1] = kronrod;
            weights[ERROR_MOMENTS + n][group][lane] = difference;
            weights[ERROR_MOMENTS + n][group][lane + 1] = difference;
            power *= x;
            n += 1;
        }
        i += 1;
    }
    weights
};

/// Number of real-weighted sums of a segment: Fₙ of the Kronrod rule and
/// of the Kronrod-minus-Gauss difference, n < ERROR_MOMENTS.
const RULE_SUMS: usize = 2 * ERROR_MOMENTS;

/// Multiplies the values f'/f of a freshly sampled segment by the
/// quadrature's factor `jacobian` = (dz/dx)/(2πi), in place, and returns
/// their sums Fₙ = Σ w·xⁿ·f ([`SUM_WEIGHTS`]), Kronrod then difference; or
/// None, the values untouched, when one of them is not finite or exceeds
/// `bound_squared` in squared modulus.
///
/// One pass over the values, in the registers: each group of two nodes is
/// checked, scaled (the bits of `value * jacobian`), stored back and
/// summed. Each sum is taken in four lanes (the re and im parts of the
/// even-numbered nodes, then of the odd-numbered ones), node after node,
/// and the lanes are added last: a fixed order, so the vectors of whatever
/// width the CPU offers (pulp's dispatch) give the same bits.
fn scaled_rule_sums(
    values: &mut [Complex64; NODES],
    jacobian: Complex64,
    bound_squared: f64,
) -> Option<[Complex64; RULE_SUMS]> {
    let mut kernel = RuleSumsKernel { values, jacobian, bound_squared, lanes: None };
    crate::closed_form::ARCH.dispatch(&mut kernel);
    kernel.lanes.map(|lanes| lanes.map(|lanes| Complex64::new(lanes[0] + lanes[2], lanes[1] + lanes[3])))
}

/// Inputs and lane sums of [`scaled_rule_sums`].
struct RuleSumsKernel<'a> {
    values: &'a mut [Complex64; NODES],
    jacobian: Complex64,
    bound_squared: f64,
    lanes: Option<[[f64; 4]; RULE_SUMS]>,
}

impl pulp::WithSimd for &mut RuleSumsKernel<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) {
        let values = &mut *self.values;
        // The parts side by side, the last group zero-padded.
        let parts: [[f64; 4]; GROUPS] = std::array::from_fn(|group| {
            let first = values[2 * group];
            let second = values.get(2 * group + 1).copied().unwrap_or_default();
            [first.re, first.im, second.re, second.im]
        });
        // NaN fails the comparison too.
        let bound_squared = self.bound_squared;
        let within = parts.iter().all(|p| {
            (p[0] * p[0] + p[1] * p[1] <= bound_squared) & (p[2] * p[2] + p[3] * p[3] <= bound_squared)
        });
        if !within {
            return;
        }
        let (jr, ji) = (self.jacobian.re, self.jacobian.im);
        // Lanes in locals, whole groups at a time: the compiler keeps each
        // row in one vector register.
        let mut lanes = [[0.0; 4]; RULE_SUMS];
        for (group, p) in parts.iter().enumerate() {
            let scaled =
                [p[0] * jr - p[1] * ji, p[0] * ji + p[1] * jr, p[2] * jr - p[3] * ji, p[2] * ji + p[3] * jr];
            values[2 * group] = Complex64::new(scaled[0], scaled[1]);
            let parts = match values.get_mut(2 * group + 1) {
                Some(second) => {
                    *second = Complex64::new(scaled[2], scaled[3]);
                    scaled
                }
                None => [scaled[0], scaled[1], 0.0, 0.0],
            };
            for row in 0..RULE_SUMS {
                let (sum, weights) = (lanes[row], SUM_WEIGHTS[row][group]);
                lanes[row] = [
                    sum[0] + weights[0] * parts[0],
                    sum[1] + weights[1] * parts[1],
                    sum[2] + weights[2] * parts[2],
                    sum[3] + weights[3] * parts[3],
                ];
            }
        }
        self.lanes = Some(lanes);
    }
}

/// One accepted segment of an edge: its end points and f'/f(z)·(b − a)/(4πi)
/// at the rule's nodes, in the order centre, then (mid − h·x_j, mid + h·x_j)
/// for each Kronrod abscissa x_j.
#[derive(Debug, Clone, PartialEq)]
struct SegmentSamples {
    a: Complex64,
    b: Complex64,
    /// Bisections of the edge that gave this segment (0: the whole edge).
    depth: u32,
    values: [Complex64; NODES],
    /// [`scaled_rule_sums`] of `values`, which do not depend on the contour: a
    /// neighbour reusing the segment only moves them to its own centre.
    sums: [Complex64; RULE_SUMS],
}

impl SegmentSamples {
    /// The segment (start, end, depth) before [`sample_segment`] fills it.
    fn unsampled((a, b, depth): Segment) -> Self {
        Self { a, b, depth, values: [Complex64::default(); NODES], sums: [Complex64::default(); RULE_SUMS] }
    }

    /// Turns these into the samples of the segment traversed b → a, in
    /// place. The node at x takes the negated value of the node at −x, so
    /// Fₙ becomes −(−1)ⁿ·Fₙ, exactly.
    fn reverse(&mut self) {
        std::mem::swap(&mut self.a, &mut self.b);
        self.values[0] = -self.values[0];
        for j in 0..(NODES - 1) / 2 {
            let (left, right) = (self.values[1 + 2 * j], self.values[2 + 2 * j]);
            self.values[1 + 2 * j] = -right;
            self.values[2 + 2 * j] = -left;
        }
        for (k, sum) in self.sums.iter_mut().enumerate() {
            if (k % ERROR_MOMENTS).is_multiple_of(2) {
                *sum = -*sum;
            }
        }
    }

    /// The node points, in the order of `values`.
    fn nodes(&self) -> [Complex64; NODES] {
        segment_nodes(0.5 * (self.a + self.b), 0.5 * (self.b - self.a))
    }

    /// Kronrod and Gauss weights of node `i`.
    const fn weights(i: usize) -> (f64, f64) {
        let centre = RULE.xgk.len() - 1;
        let j = if i == 0 { centre } else { (i - 1) / 2 };
        let gauss = if j % 2 == 1 { RULE.wg[j / 2] } else { 0.0 };
        (RULE.wgk[j], gauss)
    }

    /// Kronrod moments k = 0..ERROR_MOMENTS in the normalisation (c, ρ),
    /// given c and 1/ρ (`inv_scale`, computed once per contour), and
    /// the error estimate of the segment (see [`integrate`]).
    ///
    /// On the segment ζ = ζ_m + η·x with ζ_m the normalised midpoint and η
    /// the normalised half-length, so Σ w·f·ζᵏ = Σₙ C(k, n)·ζ_mᵏ⁻ⁿ·ηⁿ·Fₙ
    /// with the real-weighted sums Fₙ = Σ w·xⁿ·f ([`scaled_rule_sums`]), taken
    /// once when the segment is sampled: they do not depend on the centre,
    /// so a neighbour reusing the segment pays only for this step.
    fn leading_moments(&self, center: Complex64, inv_scale: f64) -> ([Complex64; ERROR_MOMENTS], f64) {
        // Fₙ of the Kronrod rule and of the Kronrod-minus-Gauss difference.
        let (kronrod_sums, difference_sums) = self.sums.split_at(ERROR_MOMENTS);
        let zeta_mid = (0.5 * (self.a + self.b) - center) * inv_scale;
        let eta = 0.5 * (self.b - self.a) * inv_scale;
        let from_sums = |f: &[Complex64]| {
            [
                f[0],
                zeta_mid * f[0] + eta * f[1],
                zeta_mid * (zeta_mid * f[0] + 2.0 * eta * f[1]) + eta * eta * f[2],
            ]
        };
        let kronrod = from_sums(kronrod_sums);
        let differences = from_sums(difference_sums);
        // Error of moment k relative to the size r^k of ζ^k on the segment,
        // with QUADPACK's estimate min(d, (200 d)^1.5) for the Kronrod result
        // given the Gauss–Kronrod difference d (Piessens et al., 1983).
        let inv_r_squared = 1.0
            / ((self.a - center) * inv_scale)
                .norm_sqr()
                .max(((self.b - center) * inv_scale).norm_sqr())
                .max(1.0);
        let [d0, d1, d2] = differences.map(|d| d.norm_sqr());
        let difference_squared = d0.max(d1 * inv_r_squared).max(d2 * (inv_r_squared * inv_r_squared));
        let difference = difference_squared.sqrt();
        let scaled = 200.0 * difference;
        (kronrod, difference.min(scaled * scaled.sqrt()))
    }

    /// Kronrod moments k = 0..=order.
    fn add_moments(&self, center: Complex64, scale: f64, order: usize, total: &mut Moments) {
        let inv_scale = 1.0 / scale;
        for (i, (&z, &value)) in self.nodes().iter().zip(&self.values).enumerate() {
            let (wk, _) = NODE_WEIGHTS[i];
            let zeta = (z - center) * inv_scale;
            let mut term = value * wk;
            for moment in total.iter_mut().take(order + 1) {
                *moment += term;
                term *= zeta;
            }
        }
    }
}

/// The quadrature of one edge: the accepted segments from `start` to `end`.
/// A rectangle sharing the edge (traversed the other way) can reuse it
/// through [`integrate_sharing`] instead of evaluating f'/f again.
#[derive(Debug, Clone, PartialEq)]
pub struct EdgeQuadrature {
    /// First end point.
    pub start: Complex64,
    /// Last end point.
    pub end: Complex64,
    segments: Vec<SegmentSamples>,
    /// Whether a segment of the first division had to be bisected.
    bisected: bool,
    /// [`EdgeLayout::clean`] of the first division.
    clean: u32,
}

/// How the quadrature of an edge divided it: the bisection depth of each
/// accepted segment, in order along the edge (the leaves of the bisection
/// tree, which they determine). The layout of a strip's edge at one speed
/// is a good first division of the same edge at the next speed: it skips
/// the segments that would be tried and rejected on the way down.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct EdgeLayout {
    depths: Vec<u32>,
    /// Quadratures in a row that took this division without bisecting.
    clean: u32,
}

/// Quadratures in a row that take a division without bisecting it before
/// the next layout tries one level coarser ([`EdgeQuadrature::layout`]).
const COARSEN_AFTER: u32 = 2;

impl EdgeLayout {
    /// Writes over `segments` the segments (start, end, depth) of this
    /// division of a → b, in order, with the end points of the same
    /// bisections the adaptive quadrature makes; the whole edge when the
    /// layout is empty or does not describe a division.
    fn segments(&self, a: Complex64, b: Complex64, segments: &mut Vec<Segment>) {
        segments.clear();
        let whole = |segments: &mut Vec<Segment>| {
            segments.clear();
            segments.push((a, b, 0));
        };
        if self.depths.len() <= 1 {
            // The whole edge (most edges), or no layout.
            return whole(segments);
        }
        let mut leaves = self.depths.iter().peekable();
        // Depth-first, first half first: leaves come out in order. The
        // stack holds at most one more entry than the depth reached; a
        // layout deeper than DEEPEST (only with a `max_depth` above it)
        // gives the whole edge.
        const DEEPEST: usize = 14;
        let mut stack = [(a, b, 0u32); DEEPEST + 2];
        let mut len = 1;
        while len > 0 {
            len -= 1;
            let (sa, sb, depth) = stack[len];
            match leaves.peek() {
                Some(&&leaf) if leaf == depth => {
                    segments.push((sa, sb, depth));
                    leaves.next();
                }
                Some(&&leaf) if leaf > depth && (leaf as usize) <= DEEPEST => {
                    let mid = 0.5 * (sa + sb);
                    stack[len] = (mid, sb, depth + 1);
                    stack[len + 1] = (sa, mid, depth + 1);
                    len += 2;
                }
                _ => return whole(segments),
            }
        }
        if leaves.next().is_some() || segments.is_empty() {
            whole(segments);
        }
    }
}

impl EdgeQuadrature {
    /// The first division to try for this edge at a neighbouring operating
    /// point: the division this quadrature ended with when it had to bisect
    /// segments of its first division; else the same, or, after
    /// [`COARSEN_AFTER`] quadratures in a row without a bisection, one
    /// level coarser (the deepest pairs of sibling segments merged), so that
    /// a division needed near one speed is given up again further on.
    pub fn layout(&self) -> EdgeLayout {
        let mut layout = EdgeLayout::default();
        self.update_layout(&mut layout);
        layout
    }

    /// Overwrites `layout` with [`Self::layout`], reusing its storage (a
    /// sweep keeps one layout per edge of every strip and updates it at
    /// each speed).
    pub fn update_layout(&self, layout: &mut EdgeLayout) {
        layout.depths.clear();
        layout.depths.extend(self.segments.iter().map(|s| s.depth));
        layout.clean = if self.bisected {
            0
        } else if self.clean + 1 < COARSEN_AFTER {
            self.clean + 1
        } else {
            coarsen(&mut layout.depths);
            0
        };
    }

    /// Turns this into the quadrature of the edge traversed end → start, in
    /// place.
    fn reverse(&mut self) {
        std::mem::swap(&mut self.start, &mut self.end);
        self.segments.reverse();
        self.segments.iter_mut().for_each(SegmentSamples::reverse);
    }
}

/// Integrates the normalised moments over the boundary of `contour`,
/// counter-clockwise. Adds the evaluations made to `evaluations`.
pub fn integrate<F: LogDerivative + ?Sized>(
    f: &F,
    contour: &Region,
    options: &ContourOptions,
    evaluations: &mut usize,
) -> Result<ContourIntegrals, ContourFailure> {
    integrate_sharing(f, contour, options, evaluations, ContourReuse::default()).map(|(ints, _)| ints)
}

/// Merges the deepest pairs of sibling leaves of `depths` (the leaves of a
/// bisection tree, in order) into their parents.
fn coarsen(depths: &mut Vec<u32>) {
    let Some(&deepest) = depths.iter().max() else { return };
    if deepest == 0 {
        return;
    }
    // Two leaves at the deepest level that follow each other are siblings
    // when the first starts at an even position of that level. The merged
    // list is written over the front of the list as it is read.
    let mut written = 0;
    let mut position: u64 = 0; // in units of the deepest level's segments
    let mut i = 0;
    while i < depths.len() {
        let d = depths[i];
        let width = 1u64 << (deepest - d);
        if d == deepest && position.is_multiple_of(2) && depths.get(i + 1) == Some(&deepest) {
            depths[written] = deepest - 1;
            position += 2;
            i += 2;
        } else {
            depths[written] = d;
            position += width;
            i += 1;
        }
        written += 1;
    }
    depths.truncate(written);
}

/// Vectors of finished quadratures handed back for the next contours to
/// fill, so that a run of contours (the strips of one speed) allocates
/// nothing once the first few have been integrated.
#[derive(Debug, Default)]
pub struct QuadratureStorage {
    /// Emptied segment vectors of edges no longer needed.
    segments: Vec<Vec<SegmentSamples>>,
    /// The bisection stack.
    stack: Vec<Segment>,
    /// An emptied vector of a contour's four edges.
    edges: Vec<EdgeQuadrature>,
}

impl QuadratureStorage {
    /// Takes back the vectors of `edges`, and `edges` itself.
    pub fn recycle(&mut self, mut edges: Vec<EdgeQuadrature>) {
        for edge in edges.drain(..) {
            let mut segments = edge.segments;
            segments.clear();
            self.segments.push(segments);
        }
        self.edges = edges;
    }

    /// An empty segment vector with room for `capacity` segments.
    fn segments(&mut self, capacity: usize) -> Vec<SegmentSamples> {
        let mut segments = self.segments.pop().unwrap_or_default();
        segments.reserve(capacity);
        segments
    }
}

/// What the quadrature of a rectangle can take from earlier ones.
#[derive(Debug, Default)]
pub struct ContourReuse<'a> {
    /// The quadrature of an edge this contour shares with a neighbour,
    /// which traversed it the other way (the neighbouring strip's top edge
    /// is this strip's bottom edge). Taken over, not copied, when it is
    /// reused.
    pub shared: Option<EdgeQuadrature>,
    /// First divisions of the four edges, in [`Edge::ALL`] order (for
    /// instance those of the same strip at the previous speed); empty for
    /// none. Every segment is still accepted only within its error budget
    /// and bisected further when it is not.
    pub layouts: &'a [EdgeLayout],
    /// Where the vectors of the quadrature come from; None: allocated.
    pub storage: Option<&'a mut QuadratureStorage>,
}

/// As [`integrate`], reusing the quadrature `reuse.shared` if it is one of
/// this contour's edges traversed the other way, provided
/// every reused segment meets this contour's error budget, and starting the
/// other edges from `reuse.layouts`. Also returns the quadratures of the
/// four edges, in [`Edge::ALL`] order.
pub fn integrate_sharing<F: LogDerivative + ?Sized>(
    f: &F,
    contour: &Region,
    options: &ContourOptions,
    evaluations: &mut usize,
    reuse: ContourReuse<'_>,
) -> Result<(ContourIntegrals, Vec<EdgeQuadrature>), ContourFailure> {
    let center = contour.center();
    let scale = 0.5 * contour.width().max(contour.height());
    let inv_scale = 1.0 / scale;
    let bound = options.near_root_ratio / contour.width().min(contour.height());
    let corners = contour.corners();
    let perimeter = 2.0 * (contour.width() + contour.height());
    let accept = |seg: &SegmentSamples| {
        let (moments, e) = seg.leading_moments(center, inv_scale);
        (e <= options.tolerance * length(seg.b - seg.a) / perimeter).then_some((moments, e))
    };
    let ContourReuse { mut shared, layouts, storage } = reuse;
    let mut allocated = QuadratureStorage::default();
    let storage = storage.unwrap_or(&mut allocated);
    let mut total = EdgeSums::default();
    let mut edges = std::mem::take(&mut storage.edges);
    edges.reserve(4);
    // The first division of each edge, then the quadrature's stack.
    let mut stack = std::mem::take(&mut storage.stack);
    for (k, edge) in Edge::ALL.into_iter().enumerate() {
        let (a, b) = (corners[k], corners[(k + 1) % 4]);
        let reused = shared.take_if(|e| e.start == b && e.end == a).and_then(|mut q| {
            q.reverse();
            let mut sums = EdgeSums::default();
            for seg in &q.segments {
                sums.add(accept(seg)?);
            }
            Some((q, sums))
        });
        let (quadrature, sums) = match reused {
            Some(pair) => pair,
            None => {
                let clean = match layouts.get(k) {
                    Some(layout) => {
                        layout.segments(a, b, &mut stack);
                        layout.clean
                    }
                    None => {
                        stack.clear();
                        stack.push((a, b, 0));
                        0
                    }
                };
                let segments = storage.segments(stack.len());
                let (mut quadrature, sums) =
                    integrate_edge(f, &mut stack, segments, edge, bound, options, &accept, evaluations)?;
                quadrature.clean = clean;
                (quadrature, sums)
            }
        };
        total.add((sums.moments, sums.error));
        edges.push(quadrature);
    }
    storage.stack = stack;
    let EdgeSums { moments: leading, error } = total;
    let value = leading[0];
    let nearest = value.re.round();
    if (value.re - nearest).abs() > 1e-3 || value.im.abs() > 1e-3 || nearest < 0.0 {
        return Err(ContourFailure::NotInteger { value });
    }
    let count = nearest as usize;
    let mut moments = [Complex64::default(); MAX_MOMENT + 1];
    moments[..ERROR_MOMENTS].copy_from_slice(&leading);
    if count >= ERROR_MOMENTS {
        // Higher power sums, only as far as the count needs them.
        let order = count.min(MAX_MOMENT);
        let mut all = [Complex64::default(); MAX_MOMENT + 1];
        for seg in edges.iter().flat_map(|e| &e.segments) {
            seg.add_moments(center, scale, order, &mut all);
        }
        moments[ERROR_MOMENTS..=order].copy_from_slice(&all[ERROR_MOMENTS..=order]);
    }
    Ok((ContourIntegrals { contour: *contour, center, scale, count, moments, error }, edges))
}

/// |d|, without the cost of `hypot` for the horizontal and vertical
/// segments of a rectangle's edges (the same value: hypot(x, 0) = |x|).
fn length(d: Complex64) -> f64 {
    if d.im == 0.0 {
        d.re.abs()
    } else if d.re == 0.0 {
        d.im.abs()
    } else {
        d.norm()
    }
}

/// Leading moments and error estimate of an accepted segment.
type SegmentSums = ([Complex64; ERROR_MOMENTS], f64);

/// Leading moments and error estimates summed over segments.
#[derive(Debug, Clone, Copy, Default)]
struct EdgeSums {
    moments: [Complex64; ERROR_MOMENTS],
    error: f64,
}

impl EdgeSums {
    fn add(&mut self, (moments, error): SegmentSums) {
        for (total, m) in self.moments.iter_mut().zip(moments) {
            *total += m;
        }
        self.error += error;
    }
}

/// A segment of an edge: start, end, and the bisections of the edge that
/// gave it (0: the whole edge).
type Segment = (Complex64, Complex64, u32);

/// Adaptive quadrature of one edge, starting from the division in `stack`
/// (segments in order, the whole edge a → b at depth 0 without a layout;
/// the storage is then the quadrature's stack): bisect until `accept` takes
/// every segment (it meets its share of the tolerance). The accepted
/// segments go into `segments` (empty).
#[allow(clippy::too_many_arguments)] // the quadrature's state, each needed
fn integrate_edge<F: LogDerivative + ?Sized>(
    f: &F,
    stack: &mut Vec<Segment>,
    mut segments: Vec<SegmentSamples>,
    edge: Edge,
    bound: f64,
    options: &ContourOptions,
    accept: &impl Fn(&SegmentSamples) -> Option<SegmentSums>,
    evaluations: &mut usize,
) -> Result<(EdgeQuadrature, EdgeSums), ContourFailure> {
    let (a, b) = (stack[0].0, stack[stack.len() - 1].1);
    let mut sums = EdgeSums::default();
    // Last pushed first out.
    stack.reverse();
    let mut bisected = false;
    while let Some((sa, sb, depth)) = stack.pop() {
        // Sampled in place, where it stays if accepted.
        segments.push(SegmentSamples::unsampled((sa, sb, depth)));
        let seg = segments.last_mut().expect("a segment was just pushed");
        sample_segment(f, seg, bound, evaluations).map_err(|(at, finite)| {
            if finite {
                ContourFailure::NearRoot { edge, at }
            } else {
                ContourFailure::NonFinite { edge, at }
            }
        })?;
        if let Some(sum) = accept(seg) {
            sums.add(sum);
            continue;
        }
        segments.pop();
        if depth < options.max_depth {
            bisected = true;
            let mid = 0.5 * (sa + sb);
            // Push the second half first so segments come out in order.
            stack.push((mid, sb, depth + 1));
            stack.push((sa, mid, depth + 1));
        } else {
            return Err(ContourFailure::NearRoot { edge, at: 0.5 * (sa + sb) });
        }
    }
    Ok((EdgeQuadrature { start: a, end: b, segments, bisected, clean: 0 }, sums))
}

/// Fills the values of `seg` (the segment a → b): f'/f at its nodes, times
/// (b − a)/(4πi), and their rule sums. Err((point, finite)) when |f'/f| at
/// `point` exceeds `bound` (`finite` true: a root is near) or is not
/// finite.
fn sample_segment<F: LogDerivative + ?Sized>(
    f: &F,
    seg: &mut SegmentSamples,
    bound: f64,
    evaluations: &mut usize,
) -> Result<(), (Complex64, bool)> {
    let (a, b) = (seg.a, seg.b);
    // dz/(2πi) = half·dx/(2πi).
    let jacobian = 0.5 * (b - a) / Complex64::new(0.0, std::f64::consts::TAU);
    let bound_squared = bound * bound;
    let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
    f.segment_log_derivatives(mid, half, &mut seg.values);
    *evaluations += NODES;
    if let Some(sums) = scaled_rule_sums(&mut seg.values, jacobian, bound_squared) {
        seg.sums = sums;
        return Ok(());
    }
    // The refusal names the first offending node (the kernel compared
    // these same squared moduli).
    let nodes = segment_nodes(mid, half);
    let (l, node) = seg
        .values
        .iter()
        .zip(nodes)
        .find(|(l, _)| l.norm_sqr().is_nan() || l.norm_sqr() > bound_squared)
        .unwrap_or((&seg.values[0], mid));
    let finite = l.re.is_finite() && l.im.is_finite();
    Err((node, finite || l.re.is_infinite() || l.im.is_infinite()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_functions::Poly;

    /// The rule's Gauss part integrates x^k exactly up to degree 2g − 1 and
    /// its Kronrod part up to 3g + 1 (g = 7 Gauss points): guards the
    /// transcribed constants.
    #[test]
    fn kronrod_constants_are_exact_for_polynomials() {
        let (rule, gauss_points) = (&RULE, 7u32);
        let centre = rule.xgk.len() - 1;
        let gauss_weight = |j: usize| if j % 2 == 1 { rule.wg[j / 2] } else { 0.0 };
        for k in 0..=3 * gauss_points + 1 {
            let exact = if k % 2 == 1 { 0.0 } else { 2.0 / f64::from(k + 1) };
            let at_centre = if k == 0 { 1.0 } else { 0.0 };
            let mut kronrod = rule.wgk[centre] * at_centre;
            let mut gauss = gauss_weight(centre) * at_centre;
            for j in 0..centre {
                let x = rule.xgk[j];
                let both = x.powi(k as i32) + (-x).powi(k as i32);
                kronrod += rule.wgk[j] * both;
                gauss += gauss_weight(j) * both;
            }
            assert!((kronrod - exact).abs() < 1e-14, "{gauss_points}: Kronrod, degree {k}");
            if k < 2 * gauss_points {
                assert!((gauss - exact).abs() < 1e-14, "{gauss_points}: Gauss, degree {k}");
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
        for k in 1..=ints.count {
            let want: Complex64 = roots[..3].iter().map(|&r| ints.normalise(r).powu(k as u32)).sum();
            // Within the estimated error, itself within the tolerance.
            assert!((ints.moments[k] - want).norm() <= ints.error, "k = {k}: {ints:?}");
        }
        assert!(ints.error <= ContourOptions::default().tolerance);
        assert!(n >= 4 * SEGMENT_NODES);
    }

    /// The moments from the real-weighted sums equal the direct sums of
    /// w·f·ζᵏ ([`SegmentSamples::add_moments`]) on segments across and
    /// far from the centre, of every dyadic length.
    #[test]
    fn leading_moments_equal_the_direct_sums() {
        let f = Poly(vec![Complex64::new(0.1, 0.2), Complex64::new(-0.3, -0.1)]);
        let (center, scale) = (Complex64::new(0.05, -0.02), 0.5);
        for (a, b) in [
            (Complex64::new(-0.5, -0.5), Complex64::new(0.5, -0.5)),
            (Complex64::new(0.5, -0.5), Complex64::new(0.5, -0.375)),
            (Complex64::new(0.5, 0.49), Complex64::new(0.5, 0.5)),
            (Complex64::new(0.4, 0.5), Complex64::new(-0.5, 0.5)),
        ] {
            let mut seg = SegmentSamples::unsampled((a, b, 0));
            sample_segment(&f, &mut seg, 1e9, &mut 0).unwrap();
            let (fast, _) = seg.leading_moments(center, 1.0 / scale);
            let mut direct = [Complex64::default(); MAX_MOMENT + 1];
            seg.add_moments(center, scale, ERROR_MOMENTS - 1, &mut direct);
            for k in 0..ERROR_MOMENTS {
                let size = seg.values.iter().map(|v| v.norm()).sum::<f64>();
                assert!((fast[k] - direct[k]).norm() <= 1e-15 * size, "{a} → {b}, moment {k}");
            }
        }
    }

    /// The one-pass kernel scales every value exactly as `value * jacobian`
    /// and sums as the rule's weights say; a value beyond the bound or not
    /// finite leaves every value untouched and gives no sums.
    #[test]
    fn scaled_rule_sums_scale_exactly_and_refuse_untouched() {
        let values: [Complex64; NODES] =
            std::array::from_fn(|i| Complex64::new(0.3 * i as f64 - 1.7, 1.1 / (1.0 + i as f64)));
        let jacobian = Complex64::new(-0.013, 0.071);
        let mut scaled = values;
        let sums = scaled_rule_sums(&mut scaled, jacobian, 1e6).expect("every value within the bound");
        for (got, value) in scaled.iter().zip(&values) {
            assert_eq!(*got, value * jacobian);
        }
        for (row, sum) in sums.iter().enumerate() {
            let direct: Complex64 =
                (0..NODES).map(|i| scaled[i] * SUM_WEIGHTS[row][i / 2][2 * (i % 2)]).sum();
            assert!((sum - direct).norm() <= 1e-15, "row {row}: {sum} vs {direct}");
        }
        let largest = values.iter().map(|v| v.norm_sqr()).fold(0.0, f64::max);
        for (node, bad) in [(14, Complex64::new(f64::NAN, 0.0)), (3, Complex64::new(0.0, f64::INFINITY))] {
            let mut refused = values;
            refused[node] = bad;
            assert_eq!(scaled_rule_sums(&mut refused, jacobian, 1e6), None);
            assert_eq!(refused[..node], values[..node]);
        }
        let mut beyond = values;
        assert_eq!(scaled_rule_sums(&mut beyond, jacobian, 0.999 * largest), None);
        assert_eq!(beyond, values);
    }

    fn coarsened(depths: &[u32]) -> Vec<u32> {
        let mut depths = depths.to_vec();
        coarsen(&mut depths);
        depths
    }

    #[test]
    fn coarsening_merges_the_deepest_siblings() {
        assert_eq!(coarsened(&[0]), vec![0]);
        assert_eq!(coarsened(&[1, 1]), vec![0]);
        assert_eq!(coarsened(&[1, 2, 2]), vec![1, 1]);
        assert_eq!(coarsened(&[2, 2, 1]), vec![1, 1]);
        assert_eq!(coarsened(&[2, 2, 2, 2]), vec![1, 1]);
        assert_eq!(coarsened(&[1, 3, 3, 2]), vec![1, 2, 2]);
        assert_eq!(coarsened(&[2, 3, 3, 1]), vec![2, 2, 1]);
    }

    /// A layout gives back the segments, end points to the bit, of the
    /// quadrature it came from; one that is not a division of the edge
    /// falls back to the whole edge.
    #[test]
    fn layouts_rebuild_the_bisected_segments() {
        let (a, b) = (Complex64::new(0.5, -0.5), Complex64::new(0.5, 0.5));
        let divide = |layout: &EdgeLayout| {
            let mut segments = Vec::new();
            layout.segments(a, b, &mut segments);
            segments
        };
        let mut n = 0;
        // A root just right of the edge forces bisections near its middle.
        let f = Poly(vec![Complex64::new(0.52, 0.1)]);
        let accept = |seg: &SegmentSamples| {
            let (moments, e) = seg.leading_moments(Complex64::default(), 2.0);
            (e <= 1e-9 * (seg.b - seg.a).norm()).then_some((moments, e))
        };
        let (quadrature, _) = integrate_edge(
            &f,
            &mut vec![(a, b, 0)],
            Vec::new(),
            Edge::Right,
            1e6,
            &ContourOptions::default(),
            &accept,
            &mut n,
        )
        .unwrap();
        assert!(quadrature.bisected && quadrature.segments.len() > 2);
        let layout = quadrature.layout();
        let rebuilt = divide(&layout);
        let want: Vec<_> = quadrature.segments.iter().map(|s| (s.a, s.b, s.depth)).collect();
        assert_eq!(rebuilt, want);
        // Taking it again needs no bisection and evaluates only its segments.
        let mut again = 0;
        let (second, _) = integrate_edge(
            &f,
            &mut rebuilt.clone(),
            Vec::new(),
            Edge::Right,
            1e6,
            &ContourOptions::default(),
            &accept,
            &mut again,
        )
        .unwrap();
        assert!(!second.bisected);
        assert_eq!(again, NODES * want.len());
        for bad in [vec![1], vec![1, 1, 1], vec![2, 1]] {
            assert_eq!(divide(&EdgeLayout { depths: bad, clean: 0 }), vec![(a, b, 0)]);
        }
        // Divisions down to depth 14 are rebuilt; deeper ones (possible
        // only with a larger `max_depth`) fall back to the whole edge.
        let chain = |deepest: u32| EdgeLayout { depths: (1..=deepest).chain([deepest]).collect(), clean: 0 };
        let deep = divide(&chain(14));
        assert_eq!(deep.len(), 15);
        assert_eq!((deep[0].0, deep[14].1, deep[14].2), (a, b, 14));
        assert_eq!(divide(&chain(15)), vec![(a, b, 0)]);
    }

    /// Quadratures filling recycled vectors give the same integrals, bit for
    /// bit, as those allocating theirs, and take the vectors back.
    #[test]
    fn recycled_storage_changes_nothing() {
        let f = Poly(vec![Complex64::new(0.1, 0.2), Complex64::new(-0.3, -0.1)]);
        let options = ContourOptions::default();
        let mut storage = QuadratureStorage::default();
        for strip in 0..3 {
            let y = f64::from(strip) - 0.5;
            let region = Region::new(-0.5, 0.5, y, y + 1.0).unwrap();
            let (mut plain_n, mut recycled_n) = (0, 0);
            let plain = integrate(&f, &region, &options, &mut plain_n).unwrap();
            let reuse = ContourReuse { storage: Some(&mut storage), ..ContourReuse::default() };
            let (recycled, edges) = integrate_sharing(&f, &region, &options, &mut recycled_n, reuse).unwrap();
            assert_eq!((plain, plain_n), (recycled, recycled_n), "strip {strip}");
            storage.recycle(edges);
            assert_eq!((storage.segments.len(), storage.edges.capacity() >= 4), (4, true));
        }
    }

    /// Counts and moments from a contour started on a finer division than
    /// it needs agree with the adaptive ones.
    #[test]
    fn integrals_from_a_layout_agree() {
        let f = Poly(vec![Complex64::new(0.1, 0.2), Complex64::new(-0.3, -0.1)]);
        let region = Region::new(-0.5, 0.5, -0.5, 0.5).unwrap();
        let options = ContourOptions::default();
        let (mut plain_n, mut layout_n) = (0, 0);
        let plain = integrate(&f, &region, &options, &mut plain_n).unwrap();
        let fine = EdgeLayout { depths: vec![2; 4], clean: 0 };
        let layouts = [fine.clone(), fine.clone(), fine.clone(), fine];
        let reuse = ContourReuse { shared: None, layouts: &layouts, storage: None };
        let (from_layout, _) = integrate_sharing(&f, &region, &options, &mut layout_n, reuse).unwrap();
        assert_eq!(plain.count, from_layout.count);
        assert_eq!(layout_n, 16 * NODES);
        for k in 0..=2 {
            assert!((plain.moments[k] - from_layout.moments[k]).norm() < 1e-9, "moment {k}");
        }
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
