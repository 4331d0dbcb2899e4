//! The characteristic matrix A(s) of docs/model.md §5 and its derivative.

use std::f64::consts::TAU;
use std::sync::LazyLock;

use judder_model::{MechanicalParams, ThermalRates};
use num_complex::Complex64;

use crate::DetError;
use crate::closed_form::{ARCH, DetPolynomials, NodeRotations, SegmentPoints};
use crate::contour::{SEGMENT_ABSCISSAE, SEGMENT_NODES, segment_nodes};
use crate::exponential::exp;
use crate::lu::{self, Dense};
use crate::newton::SquaredSize;
use crate::rounding::{Fused, Rounding, Separate};
use crate::turns::sin_cos_turns;

/// f'/f, infinite (not NaN) at an exact zero of f.
#[inline(always)]
fn log_ratio(df: Complex64, f: Complex64) -> Complex64 {
    if f == Complex64::default() { Complex64::new(f64::INFINITY, 0.0) } else { df / f }
}

/// Segment half-lengths 0.5·2^−d, d < [`DYADIC_HALVES`], whose rotations
/// and growth factors are tabled: the segments of a strip of height 1
/// bisected up to the default maximum depth.
const DYADIC_HALVES: usize = 8;

/// [`NodeRotations`] of the dyadic half-lengths h = 0.5·2^−d, computed once.
static DYADIC_ROTATIONS: LazyLock<[NodeRotations; DYADIC_HALVES]> =
    LazyLock::new(|| std::array::from_fn(|d| compute_rotations(dyadic_half(d))));

fn compute_rotations(half: f64) -> NodeRotations {
    NodeRotations::new(&SEGMENT_ABSCISSAE.map(|x| {
        let (sin, cos) = sin_cos_turns::<Separate>(half * x);
        Complex64::new(cos, sin)
    }))
}

/// e^{2πi·half·x_j} for every abscissa x_j of the quadrature rule at the
/// nodes of a segment, `half` ≥ 0 (dimensionless, a segment's half-length
/// in Im s): from a table for the dyadic lengths of a strip's bisected
/// edges, else computed; the same values either way.
fn with_rotations<T>(half: f64, then: impl FnOnce(&NodeRotations) -> T) -> T {
    match dyadic_depth(half) {
        Some(d) => then(&DYADIC_ROTATIONS[d]),
        None => then(&compute_rotations(half)),
    }
}

/// Growth factors (e^{2π·h·x_j}, e^{−2π·h·x_j}) for the abscissae x_j of
/// the quadrature rule and the dyadic half-lengths h = 0.5·2^−d, computed
/// once: the delay factor's magnitude e^{−2πσ} along a horizontal segment
/// of a strip of width 1 bisected up to the default maximum depth.
static DYADIC_GROWTHS: LazyLock<[[(f64, f64); SEGMENT_ABSCISSAE.len()]; DYADIC_HALVES]> =
    LazyLock::new(|| {
        std::array::from_fn(|d| {
            SEGMENT_ABSCISSAE.map(|x| ((TAU * dyadic_half(d) * x).exp(), (-TAU * dyadic_half(d) * x).exp()))
        })
    });

/// [`DYADIC_GROWTHS`] for half-length `half` ≥ 0 (dimensionless, in Re s),
/// None when it is not dyadic.
fn growths(half: f64) -> Option<&'static [(f64, f64); SEGMENT_ABSCISSAE.len()]> {
    dyadic_depth(half).map(|d| &DYADIC_GROWTHS[d])
}

/// The depth d < [`DYADIC_HALVES`] with `half` = 0.5·2^−d exactly, if any:
/// the half-length of a segment of a strip's edge bisected d times.
fn dyadic_depth(half: f64) -> Option<usize> {
    (0..DYADIC_HALVES).find(|&d| half == dyadic_half(d))
}

/// |ln| of the delay factor's magnitude at a horizontal segment's midpoint
/// below which [`CharacteristicMatrix::segment_log_derivatives`] forms the
/// nodes' magnitudes as products of two exponentials: far from overflow and
/// subnormals, whatever the growth factor (at most e^π).
const FACTORED_LN_LIMIT: f64 = 600.0;

/// 0.5·2^−d, exactly.
fn dyadic_half(d: usize) -> f64 {
    0.5 / f64::from(1u32 << d)
}

/// Number of unknowns (X1, X2, X3, Ui, Uo).
pub const DIM: usize = 5;

/// The value of the characteristic function at one point, in a form that
/// cannot overflow.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evaluation {
    /// Logarithmic derivative (det A)'/det A = tr(A⁻¹ dA/ds), dimensionless
    /// (s is dimensionless). Infinite when s is an exact root.
    pub log_derivative: Complex64,
    /// Natural logarithm of det A: `re` = ln|det A|, `im` = arg det A in
    /// (−π, π]. det A carries units of (N/m)³; `re` is −∞ at an exact root.
    pub ln_det: Complex64,
}

impl Evaluation {
    /// Whether s is (to the last bit) a root: a pivot of the LU vanished.
    pub fn is_exact_root(&self) -> bool {
        self.ln_det.re == f64::NEG_INFINITY
    }
}

/// A(s; ω, α, β) for one operating point: the 5×5 matrix of the
/// Laplace-transformed delay equations (10)–(14) in the scaled time τ = ωt,
/// so that one revolution is 2π and a root s = σ + iN has N oscillations per
/// revolution (docs/model.md §5).
///
/// Internally the thermal columns are scaled by 1/max(1, β|e^{−2πs}|), so
/// neither A nor its determinant overflows for any finite s; the scaling is a
/// similarity of A⁻¹ dA/ds and leaves the logarithmic derivative unchanged.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CharacteristicMatrix {
    params: MechanicalParams,
    rates: ThermalRates,
    /// Rotation frequency f, Hz.
    speed_hz: f64,
    /// Angular speed ω = 2πf, rad/s.
    omega: f64,
    /// ln β.
    ln_beta: f64,
    /// det A expanded for this operating point.
    polynomials: DetPolynomials,
}

/// The column scale c = max(1, β|e^{−2πs}|) of the thermal columns at one
/// Re s (see [`CharacteristicMatrix`]).
#[derive(Debug, Clone, Copy)]
struct DelayScale {
    /// β|e^{−2πs}|/c, at most 1.
    magnitude: f64,
    /// 1/c.
    inv_scale: f64,
    /// ln c ≥ 0.
    ln_scale: f64,
}

/// The dynamic stiffnesses of one evaluation point, N/m.
struct Stiffnesses {
    /// ci·p + ki.
    inner: Complex64,
    /// co·p + ko.
    outer: Complex64,
}

impl CharacteristicMatrix {
    /// A(s) at rotation speed `speed_hz` (Hz) with expansion and shrinkage
    /// rates `rates`. Validates all inputs.
    pub fn new(params: &MechanicalParams, speed_hz: f64, rates: ThermalRates) -> Result<Self, DetError> {
        params.validate()?;
        rates.validate()?;
        if !(speed_hz.is_finite() && speed_hz > 0.0) {
            return Err(DetError::Speed(speed_hz));
        }
        let omega = TAU * speed_hz;
        Ok(Self {
            params: *params,
            rates,
            speed_hz,
            omega,
            ln_beta: rates.beta.ln(),
            polynomials: DetPolynomials::new(params, rates, omega),
        })
    }

    /// Rotation frequency f, Hz.
    pub fn speed_hz(&self) -> f64 {
        self.speed_hz
    }

    /// Angular speed ω = 2πf, rad/s.
    pub fn omega(&self) -> f64 {
        self.omega
    }

    /// The mechanical parameters.
    pub fn params(&self) -> &MechanicalParams {
        &self.params
    }

    /// The thermal rates α, β.
    pub fn rates(&self) -> ThermalRates {
        self.rates
    }

    fn stiffnesses(&self, p: Complex64) -> Stiffnesses {
        let m = &self.params;
        Stiffnesses { inner: p * m.ci + m.ki, outer: p * m.co + m.ko }
    }

    /// The column scale c = max(1, β|e^{−2πs}|) for Re s = `sigma`, from
    /// one exponential.
    #[inline(always)]
    fn delay_scale<R: Rounding>(&self, sigma: f64) -> DelayScale {
        let ln_magnitude = self.ln_beta - TAU * sigma;
        if ln_magnitude > 0.0 {
            DelayScale { magnitude: 1.0, inv_scale: exp::<R>(-ln_magnitude), ln_scale: ln_magnitude }
        } else {
            DelayScale { magnitude: exp::<R>(ln_magnitude), inv_scale: 1.0, ln_scale: 0.0 }
        }
    }

    /// The delay factor βe^{−2πs} divided by the column scale c, and the
    /// scale.
    #[inline(always)]
    fn scaled_delay<R: Rounding>(&self, s: Complex64) -> (Complex64, DelayScale) {
        let scale = self.delay_scale::<R>(s.re);
        let (sin, cos) = sin_cos_turns::<R>(-s.im);
        (Complex64::new(scale.magnitude * cos, scale.magnitude * sin), scale)
    }

    /// Fills Ã = A C⁻¹ and dÃ/ds = (dA/ds) C⁻¹ with C = diag(1, 1, 1, c, c);
    /// returns ln c.
    fn fill(&self, s: Complex64, a: &mut Dense, da: &mut Dense) -> f64 {
        let m = &self.params;
        let w = self.omega;
        let p = s * w;
        let p2 = p * p;
        let Stiffnesses { inner: ki, outer: ko } = self.stiffnesses(p);
        let av = self.rates.alpha * m.v;
        let (e, DelayScale { inv_scale, ln_scale, .. }) = self.scaled_delay::<Separate>(s);
        let zero = Complex64::new(0.0, 0.0);

        // Mechanical block: rows (10)–(12), columns x1..x3.
        let a11 = p2 * m.m1 + p * (m.c1 + m.ci + m.c2) + (m.k1 + m.ki + m.k2);
        let a12 = -(p * m.c2 + m.k2);
        let a22 = p2 * m.m2 + p * (m.co + m.c2) + (m.ko + m.k2);
        let a33 = p2 * m.m3 + p * (m.c3 + m.ci + m.co) + (m.k3 + m.ki + m.ko);
        let d11 = (p * (2.0 * m.m1) + (m.c1 + m.ci + m.c2)) * w;
        let d12 = Complex64::new(-m.c2 * w, 0.0);
        let d13 = Complex64::new(-m.ci * w, 0.0);
        let d22 = (p * (2.0 * m.m2) + (m.co + m.c2)) * w;
        let d23 = Complex64::new(-m.co * w, 0.0);
        let d33 = (p * (2.0 * m.m3) + (m.c3 + m.ci + m.co)) * w;

        // Delayed feedback, scaled: ê·K and its derivative ê(−2πK + c·ω).
        let eki = e * ki;
        let eko = e * ko;
        let deki = e * (ki * -TAU + m.ci * w);
        let deko = e * (ko * -TAU + m.co * w);
        // Thermal diagonal (1 − βE(1 + αvK))/c and its derivative.
        let t44 = inv_scale - e * (ki * av + 1.0);
        let t55 = inv_scale - e * (ko * av + 1.0);
        let dt44 = -(e * ((ki * av + 1.0) * -TAU + av * m.ci * w));
        let dt55 = -(e * ((ko * av + 1.0) * -TAU + av * m.co * w));

        *a = [
            [a11, a12, -ki, -eki, zero],
            [a12, a22, -ko, zero, eko],
            [-ki, -ko, a33, eki, -eko],
            [ki * av, zero, -ki * av, t44, zero],
            [zero, -ko * av, ko * av, zero, t55],
        ];
        let dai = Complex64::new(av * m.ci * w, 0.0);
        let dao = Complex64::new(av * m.co * w, 0.0);
        *da = [
            [d11, d12, d13, -deki, zero],
            [d12, d22, d23, zero, deko],
            [d13, d23, d33, deki, -deko],
            [dai, zero, -dai, dt44, zero],
            [zero, -dao, dao, zero, dt55],
        ];
        ln_scale
    }

    /// Ã = A C⁻¹ and dÃ/ds (c held constant) at s, with C = diag(1, 1, 1, c,
    /// c), c = max(1, β|e^{−2πs}|), and ln c.
    pub(crate) fn scaled_matrices(&self, s: Complex64) -> (Dense, Dense, f64) {
        let (mut a, mut da) = ([[Complex64::default(); DIM]; DIM], [[Complex64::default(); DIM]; DIM]);
        let ln_scale = self.fill(s, &mut a, &mut da);
        (a, da, ln_scale)
    }

    /// βe^{−2πs}/c and ln c (see [`Self::scaled_matrices`]).
    pub(crate) fn scaled_delay_factor(&self, s: Complex64) -> (Complex64, f64) {
        let (e, scale) = self.scaled_delay::<Separate>(s);
        (e, scale.ln_scale)
    }

    /// A(s) itself, entries in N/m (rows 10–12) and dimensionless (rows 13, 14).
    ///
    /// Overflows (to ±∞) only for σ < about −110, where e^{−2πσ} exceeds
    /// f64; use [`Self::evaluate`] for anything numerical.
    pub fn matrix(&self, s: Complex64) -> Dense {
        let (mut a, mut da) = ([[Complex64::default(); DIM]; DIM], [[Complex64::default(); DIM]; DIM]);
        let ln_scale = self.fill(s, &mut a, &mut da);
        unscale_columns(&mut a, ln_scale);
        a
    }

    /// dA/ds, the analytic derivative of every entry of [`Self::matrix`].
    pub fn derivative(&self, s: Complex64) -> Dense {
        let (mut a, mut da) = ([[Complex64::default(); DIM]; DIM], [[Complex64::default(); DIM]; DIM]);
        let ln_scale = self.fill(s, &mut a, &mut da);
        unscale_columns(&mut da, ln_scale);
        da
    }

    /// ln det A(s) and the logarithmic derivative (det A)'/det A, from the
    /// closed form of [`Self::scaled_det`].
    pub fn evaluate(&self, s: Complex64) -> Evaluation {
        let (f, df, ln_scale) = self.scaled_det(s);
        let ln_det = if f == Complex64::default() {
            Complex64::new(f64::NEG_INFINITY, 0.0)
        } else {
            let mut ln = f.ln();
            ln.re += 2.0 * ln_scale;
            ln
        };
        Evaluation { log_derivative: log_ratio(df, f), ln_det }
    }

    /// |det A(s)|² (in (N/m)⁶, zero exactly at a zero) and (det A)'/det A,
    /// 1: what Newton's iteration needs, without a logarithm.
    pub fn size_and_log_derivative(&self, s: Complex64) -> (SquaredSize, Complex64) {
        self.at_point(s, |f, df, ln_scale| {
            let square = f.norm_sqr();
            // det A = f·c²; a square that would underflow goes into the scale.
            let size = if square.is_normal() || f == Complex64::default() {
                SquaredSize { factor: square, ln_scale: 4.0 * ln_scale }
            } else {
                SquaredSize { factor: 1.0, ln_scale: 2.0 * f.norm().ln() + 4.0 * ln_scale }
            };
            (size, log_ratio(df, f))
        })
    }

    /// The logarithmic derivative alone, without forming ln det A: the
    /// integrand of the argument principle.
    #[inline]
    pub fn log_derivative(&self, s: Complex64) -> Complex64 {
        self.at_point(s, |f, df, _| log_ratio(df, f))
    }

    /// [`Self::log_derivative`] at the nodes [`segment_nodes`]`(mid, half)`
    /// of one quadrature segment, in their order. The nodes of a segment of
    /// constant σ (a vertical edge of a strip's contour) share the magnitude
    /// of the delay factor, and its phase at mid ± half·x_j is the phase at
    /// the midpoint turned by a rotation e^{±2πi·|half|·x_j} that depends on
    /// the segment's length only ([`with_rotations`]); the nodes of a segment of
    /// constant Im s share the phase, and their magnitudes are the
    /// midpoint's times a growth factor e^{±2π·|half|·x_j} ([`growths`],
    /// for the dyadic lengths of a strip's bisected edges). So a segment
    /// costs one to three transcendentals instead of three per node. Equal
    /// to the one-by-one values to round-off.
    pub fn segment_log_derivatives(
        &self,
        mid: Complex64,
        half: Complex64,
        out: &mut [Complex64; SEGMENT_NODES],
    ) {
        if half.re == 0.0 {
            let (centre, DelayScale { inv_scale: u, .. }) = self.scaled_delay::<Separate>(mid);
            // Im z = mid.im ∓ half.im·x_j: the phase −2π·Im z turns by ±2π·half.im·x_j.
            let mut points = with_rotations(half.im.abs(), |rotations| {
                SegmentPoints::turned(mid, half.im, centre, u, rotations)
            });
            self.polynomials.log_derivatives_at(&mut points, out);
            return;
        }
        let nodes = segment_nodes(mid, half);
        let mut points = SegmentPoints::new(&nodes);
        if half.im == 0.0 {
            let (sin, cos) = sin_cos_turns::<Separate>(-mid.im);
            let ln_mid = self.ln_beta - TAU * mid.re;
            if let Some(growths) = growths(half.re.abs()).filter(|_| ln_mid.abs() < FACTORED_LN_LIMIT) {
                // ln of the magnitude at node z is ln_mid − 2π(z − mid): the
                // node's c = max(1, ·) and its magnitude or 1/c are
                // e^{±ln_mid} times a tabled growth factor, not an
                // exponential per node. Equal to delay_scale to round-off.
                let (up, down) = (exp::<Separate>(ln_mid), exp::<Separate>(-ln_mid));
                let mut set = |j: usize, (growth, decay): (f64, f64)| {
                    if self.ln_beta - TAU * nodes[j].re > 0.0 {
                        points.set_delay(j, Complex64::new(cos, sin), down * decay);
                    } else {
                        points.set_delay(j, Complex64::new(up * growth * cos, up * growth * sin), 1.0);
                    }
                };
                set(0, (1.0, 1.0));
                for (j, &(growth, decay)) in growths.iter().enumerate() {
                    // Node 1 + 2j lies at mid − half·x_j, node 2 + 2j at mid + half·x_j.
                    let (left, right) = if half.re > 0.0 {
                        ((growth, decay), (decay, growth))
                    } else {
                        ((decay, growth), (growth, decay))
                    };
                    set(1 + 2 * j, left);
                    set(2 + 2 * j, right);
                }
            } else {
                for (j, z) in nodes.iter().enumerate() {
                    let scale = self.delay_scale::<Separate>(z.re);
                    points.set_delay(
                        j,
                        Complex64::new(scale.magnitude * cos, scale.magnitude * sin),
                        scale.inv_scale,
                    );
                }
            }
        } else {
            for (j, z) in nodes.iter().enumerate() {
                let (e, scale) = self.scaled_delay::<Separate>(*z);
                points.set_delay(j, e, scale.inv_scale);
            }
        }
        self.polynomials.log_derivatives_at(&mut points, out);
    }

    /// det A(s)/c² and its derivative d/ds (det A)/c², with c = max(1, β|e^{−2πs}|)
    /// held constant, and ln c: the polynomials of [`crate::closed_form`]
    /// at s. No division, so no singularity where A₁₁ or a thermal factor
    /// vanishes; the tests check it against faer's LU of the full 5×5
    /// matrix and against the adjugate form it was expanded from.
    fn scaled_det(&self, s: Complex64) -> (Complex64, Complex64, f64) {
        self.at_point(s, |f, df, ln_scale| (f, df, ln_scale))
    }

    /// What `then` makes of [`Self::scaled_det`] at s, the delay factor,
    /// the polynomials and `then` in one function dispatched to the CPU's
    /// widest instruction set: the single evaluation is a chain of
    /// dependent operations, and its pieces passed through memory between
    /// separate functions stalled on reading back in whole what was written
    /// in parts.
    #[inline(always)]
    fn at_point<R>(&self, s: Complex64, then: impl FnOnce(Complex64, Complex64, f64) -> R) -> R {
        ARCH.dispatch(PointKernel { matrix: self, s, then })
    }

    /// [`Self::scaled_det`] from the entries of A₁₁ and its adjugate, as
    /// first written (the reference the expanded polynomials are tested
    /// against).
    ///
    /// Eliminating the two thermal unknowns (Schur complement on the 3×3
    /// mechanical block A₁₁ of rows/columns 10–12) and applying Jacobi's
    /// identity to the 2×2 minor of adj A₁₁ gives the entire closed form
    ///
    /// det A = Δ·tᵢ·tₒ + gₒ·tᵢ·Qₒₒ + gᵢ·tₒ·Qᵢᵢ + gᵢ·gₒ·R
    ///
    /// with Δ = det A₁₁, Q_ab = w_aᵀ adj(A₁₁) w_b for w_i = (1, 0, −1),
    /// w_o = (0, 1, −1), R = (1,1,1) A₁₁ (1,1,1)ᵀ = (m1+m2+m3)p² + C1 + C3,
    /// t = 1 − βE(1 + αv·K) and g = αvβE·K² per side. No division, so no
    /// singularity where A₁₁ or t vanish; the tests check it against faer's
    /// LU of the full 5×5 matrix. About 4× cheaper than a 5×5 LU with the
    /// trace tr(A⁻¹ dA/ds) (benches/det.rs).
    fn scaled_det_adjugate(&self, s: Complex64) -> (Complex64, Complex64, f64) {
        let m = &self.params;
        let w = self.omega;
        let p = s * w;
        let p2 = p * p;
        let av = self.rates.alpha * m.v;
        let (e, DelayScale { inv_scale, ln_scale, .. }) = self.scaled_delay::<Separate>(s);

        let ki = p * m.ci + m.ki;
        let ko = p * m.co + m.ko;
        let dki = m.ci * w;
        let dko = m.co * w;

        // A₁₁ = [[a, b, c], [b, d, e], [c, e, g]] and its derivative
        // (b', c', e' are real constants).
        let a = p2 * m.m1 + p * (m.c1 + m.ci + m.c2) + (m.k1 + m.ki + m.k2);
        let b = -(p * m.c2 + m.k2);
        let c = -ki;
        let d = p2 * m.m2 + p * (m.co + m.c2) + (m.ko + m.k2);
        let ee = -ko;
        let g = p2 * m.m3 + p * (m.c3 + m.ci + m.co) + (m.k3 + m.ki + m.ko);
        let da = (p * (2.0 * m.m1) + (m.c1 + m.ci + m.c2)) * w;
        let db = -m.c2 * w;
        let dc = -dki;
        let dd = (p * (2.0 * m.m2) + (m.co + m.c2)) * w;
        let de = -dko;
        let dg = (p * (2.0 * m.m3) + (m.c3 + m.ci + m.co)) * w;

        // Adjugate (symmetric) and its derivative.
        let adj11 = d * g - ee * ee;
        let adj22 = a * g - c * c;
        let adj33 = a * d - b * b;
        let adj12 = c * ee - b * g;
        let adj13 = b * ee - c * d;
        let adj23 = b * c - a * ee;
        let dadj11 = dd * g + d * dg - ee * (2.0 * de);
        let dadj22 = da * g + a * dg - c * (2.0 * dc);
        let dadj33 = da * d + a * dd - b * (2.0 * db);
        let dadj13 = ee * db + b * de - (c * dd + d * dc);
        let dadj23 = c * db + b * dc - (a * de + ee * da);

        // Δ = det A₁₁ (cofactor expansion); Δ' = Σ adj_ij A'_ij (Jacobi).
        let delta = a * adj11 + b * adj12 + c * adj13;
        let ddelta = da * adj11 + dd * adj22 + dg * adj33 + 2.0 * (adj12 * db + adj13 * dc + adj23 * de);
        let q_ii = adj11 + adj33 - 2.0 * adj13;
        let q_oo = adj22 + adj33 - 2.0 * adj23;
        let dq_ii = dadj11 + dadj33 - 2.0 * dadj13;
        let dq_oo = dadj22 + dadj33 - 2.0 * dadj23;
        let r = p2 * (m.m1 + m.m2 + m.m3) + p * (m.c1 + m.c3) + (m.k1 + m.k3);
        let dr = (p * (2.0 * (m.m1 + m.m2 + m.m3)) + (m.c1 + m.c3)) * w;

        // Thermal factors, scaled by 1/c: t = 1/c − ê(1 + αvK), g = αv·ê·K²,
        // with dê/ds = −2π ê.
        let one_plus_i = ki * av + 1.0;
        let one_plus_o = ko * av + 1.0;
        let t_i = inv_scale - e * one_plus_i;
        let t_o = inv_scale - e * one_plus_o;
        let dt_i = e * (one_plus_i * TAU - av * dki);
        let dt_o = e * (one_plus_o * TAU - av * dko);
        let eav = e * av;
        let g_i = eav * ki * ki;
        let g_o = eav * ko * ko;
        let dg_i = eav * ki * (ki * -TAU + 2.0 * dki);
        let dg_o = eav * ko * (ko * -TAU + 2.0 * dko);

        let tt = t_i * t_o;
        let gg = g_i * g_o;
        let f = delta * tt + g_o * t_i * q_oo + g_i * t_o * q_ii + gg * r;
        let df = ddelta * tt
            + delta * (dt_i * t_o + t_i * dt_o)
            + (dg_o * t_i + g_o * dt_i) * q_oo
            + g_o * t_i * dq_oo
            + (dg_i * t_o + g_i * dt_o) * q_ii
            + g_i * t_o * dq_ii
            + (dg_i * g_o + g_i * dg_o) * r
            + gg * dr;
        (f, df, ln_scale)
    }

    /// The same logarithmic derivative from the entries of A₁₁ and its
    /// adjugate (the closed form before it was expanded into polynomials in
    /// s): the reference the expanded form is tested and benchmarked against.
    pub fn log_derivative_adjugate(&self, s: Complex64) -> Complex64 {
        let (f, df, _) = self.scaled_det_adjugate(s);
        log_ratio(df, f)
    }

    /// The same logarithmic derivative through faer's dense partial-pivoting
    /// LU: the reference the fast path is tested and benchmarked against.
    pub fn log_derivative_faer(&self, s: Complex64) -> Complex64 {
        let mut a = [[Complex64::default(); DIM]; DIM];
        let mut da = [[Complex64::default(); DIM]; DIM];
        self.fill(s, &mut a, &mut da);
        let a = faer::Mat::<Complex64>::from_fn(DIM, DIM, |i, j| a[i][j]);
        let mut x = faer::Mat::<Complex64>::from_fn(DIM, DIM, |i, j| da[i][j]);
        use faer::linalg::solvers::SolveCore;
        a.partial_piv_lu().solve_in_place_with_conj(faer::Conj::No, x.as_mut());
        (0..DIM).map(|i| x[(i, i)]).sum()
    }

    /// A null vector of A(s), (X1, X2, X3, Ui, Uo) in metres up to a common
    /// complex factor, by complete-pivoting elimination (faer's SVD gives the
    /// same vector and is the cross-check in the tests; this is ~50× faster,
    /// which matters when every cell of a sweep is classified). Meaningful at
    /// a root; also returns |last pivot|/|first pivot| of the row-equilibrated
    /// matrix, ~1e-16 at a well-resolved root.
    pub fn null_vector(&self, s: Complex64) -> ([Complex64; DIM], f64) {
        let mut a = [[Complex64::default(); DIM]; DIM];
        let mut da = [[Complex64::default(); DIM]; DIM];
        let ln_scale = self.fill(s, &mut a, &mut da);
        let (mut x, ratio) = lu::null_vector(&mut a);
        // Undo the column scaling: Ã x̃ = 0 with Ã = A C⁻¹ gives A (C⁻¹ x̃) = 0.
        let inv_scale = (-ln_scale).exp();
        x[3] *= inv_scale;
        x[4] *= inv_scale;
        (x, ratio)
    }

    /// Phase of the outer face's expansion relative to the inner one's,
    /// ∠(uₒ/uᵢ) of the null vector of A at a root s, degrees in (−180, 180]:
    /// what tells the anti-phase thermal root from the in-phase one. From
    /// the closed form's factors (docs/model.md §5), without the null
    /// vector; equal to [`crate::ComplexMode::u_phase_deg`] at a root to
    /// round-off. Meaningless away from a root, and NaN where the faces do
    /// not couple.
    pub fn face_phase_deg(&self, s: Complex64) -> f64 {
        self.face_ratio(s).arg().to_degrees()
    }

    /// uₒ/uᵢ of the null vector of A at a root s, dimensionless: what
    /// [`Self::face_phase_deg`] takes the phase of.
    pub(crate) fn face_ratio(&self, s: Complex64) -> Complex64 {
        let (e, scale) = self.scaled_delay::<Separate>(s);
        self.polynomials.face_ratio(s, e, scale.inv_scale)
    }

    /// The thermal loop factors d_i = 1 − βe^{−2πs}(1 + αv·Ki) and
    /// d_o = 1 − βe^{−2πs}(1 + αv·Ko), dimensionless: zero at the roots of the
    /// uncoupled thermal delay equation, and small at the thermal roots of
    /// the coupled system (used to tell thermal from mechanical roots).
    pub fn thermal_loop_factors(&self, s: Complex64) -> (Complex64, Complex64) {
        let p = s * self.omega;
        let Stiffnesses { inner, outer } = self.stiffnesses(p);
        let av = self.rates.alpha * self.params.v;
        let magnitude = self.rates.beta * (-TAU * s.re).exp();
        let (sin, cos) = sin_cos_turns::<Separate>(-s.im);
        let e = Complex64::new(magnitude * cos, magnitude * sin);
        (1.0 - e * (inner * av + 1.0), 1.0 - e * (outer * av + 1.0))
    }

    /// Growth rate σω of a root s, 1/s.
    pub fn growth_per_s(&self, s: Complex64) -> f64 {
        s.re * self.omega
    }

    /// Vibration frequency Im(s)·f of a root s, Hz.
    pub fn frequency_hz(&self, s: Complex64) -> f64 {
        s.im * self.speed_hz
    }
}

/// The inputs of one [`CharacteristicMatrix::at_point`].
struct PointKernel<'a, F> {
    matrix: &'a CharacteristicMatrix,
    s: Complex64,
    then: F,
}

impl<R, F: FnOnce(Complex64, Complex64, f64) -> R> pulp::WithSimd for PointKernel<'_, F> {
    type Output = R;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, simd: S) -> R {
        let (e, scale) = self.matrix.scaled_delay::<Fused>(self.s);
        let (f, df) = self.matrix.polynomials.at(simd, self.s, e, scale.inv_scale);
        (self.then)(f, df, scale.ln_scale)
    }
}

fn unscale_columns(m: &mut Dense, ln_scale: f64) {
    if ln_scale > 0.0 {
        let c = ln_scale.exp();
        for row in m.iter_mut() {
            row[3] *= c;
            row[4] *= c;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper(speed_hz: f64) -> CharacteristicMatrix {
        CharacteristicMatrix::new(&MechanicalParams::paper(), speed_hz, ThermalRates::UNIT).unwrap()
    }

    fn faer_det(m: &Dense) -> Complex64 {
        let mat = faer::Mat::<Complex64>::from_fn(DIM, DIM, |i, j| m[i][j]);
        mat.determinant()
    }

    #[test]
    fn closed_form_matches_faer_lu() {
        let mut asym = MechanicalParams::paper();
        asym.ci = 80.0;
        asym.ko = 4.1e6;
        let rates = ThermalRates { alpha: 1.00002, beta: 0.99997 };
        for (params, speed) in [(MechanicalParams::paper(), 41.39), (asym, 17.3)] {
            let m = CharacteristicMatrix::new(&params, speed, rates).unwrap();
            for s in [
                Complex64::new(0.0065, 10.0058),
                Complex64::new(-0.31, 9.66),
                Complex64::new(0.4, 1.2),
                Complex64::new(-2.5, 27.4),
                Complex64::new(3.0, -5.0),
            ] {
                let fast = m.log_derivative(s);
                let reference = m.log_derivative_faer(s);
                assert!(
                    (fast - reference).norm() < 1e-9 * reference.norm().max(1.0),
                    "{s}: {fast} vs {reference}"
                );
                let det = faer_det(&m.matrix(s));
                let ln = m.evaluate(s).ln_det;
                assert!((ln.re - det.norm().ln()).abs() < 1e-9, "{s}");
                let dphase = (ln.im - det.arg()).rem_euclid(TAU);
                assert!(dphase.min(TAU - dphase) < 1e-9, "{s}");
            }
        }
    }

    /// The face phase from the closed form equals the null vector's at the
    /// roots of strips with the paper's, asymmetric, strongly coupled and
    /// stiff parameters, thermal and mechanical roots alike.
    #[test]
    fn face_phases_equal_the_null_vectors() {
        let mut asym = MechanicalParams::paper();
        asym.ki = 6.43e6;
        asym.ko = 8.74e6;
        asym.ci = 143.6;
        asym.co = 50.0;
        let mut coupled = asym;
        coupled.v *= 14.03;
        let mut stiff = MechanicalParams::paper();
        for k in [&mut stiff.k1, &mut stiff.k2, &mut stiff.k3, &mut stiff.ki, &mut stiff.ko] {
            *k *= 1000.0;
        }
        let rates = ThermalRates { alpha: 1.00002, beta: 0.99997 };
        let mut compared = 0;
        for params in [MechanicalParams::paper(), asym, coupled, stiff] {
            for (speed, n) in [(12.5, 3), (41.39, 10), (85.58, 15), (99.0, 28)] {
                let m = CharacteristicMatrix::new(&params, speed, rates).unwrap();
                let strip =
                    crate::solve_strip(&m, n, (-0.5, 0.5), &[], &crate::RootOptions::default()).unwrap();
                for root in &strip.roots {
                    let want = root.mode.u_phase_deg();
                    let got = m.face_phase_deg(root.s);
                    let off = (got - want).rem_euclid(360.0);
                    assert!(
                        off.min(360.0 - off) < 1e-6,
                        "{params:?} {speed} Hz N {n} at {}: {got} vs {want}",
                        root.s
                    );
                    compared += 1;
                }
            }
        }
        assert!(compared >= 30, "{compared} roots");
    }

    /// The expanded polynomials agree with the adjugate form they come from,
    /// to round-off relative to the size of the terms, over the strips of
    /// the paper's grid, far left and right, and for other parameter sets.
    #[test]
    fn expanded_polynomials_match_the_adjugate_form() {
        let mut stiff = MechanicalParams::paper();
        stiff.ki = 6.62e8;
        stiff.ko = 3.1e7;
        stiff.ci = 5.0;
        let sets = [
            (MechanicalParams::paper(), ThermalRates::UNIT),
            (stiff, ThermalRates { alpha: 1.3, beta: 0.9 }),
            (MechanicalParams::paper(), ThermalRates { alpha: 100.0, beta: 1.0 }),
        ];
        let mut worst: f64 = 0.0;
        for (params, rates) in sets {
            for speed in [3.0, 10.0, 41.39, 100.0, 420.0] {
                let m = CharacteristicMatrix::new(&params, speed, rates).unwrap();
                for n in [0.0, 1.0, 2.7, 10.0, 23.5, 30.0, 300.0] {
                    for sigma in [-20.0, -0.5, -0.013, 0.0, 0.0065, 0.5, 3.0] {
                        let s = Complex64::new(sigma, n);
                        let (f, df, ln) = m.scaled_det(s);
                        let (g, dg, ln_ref) = m.scaled_det_adjugate(s);
                        assert_eq!(ln, ln_ref);
                        let size = g.norm().max(f.norm());
                        worst = worst.max((f - g).norm() / size);
                        let dsize = dg.norm().max(df.norm());
                        worst = worst.max((df - dg).norm() / dsize);
                        let l = m.log_derivative(s);
                        let l_ref = m.log_derivative_adjugate(s);
                        assert!(
                            (l - l_ref).norm() <= 1e-9 * l_ref.norm().max(1.0),
                            "{speed} Hz, {s}: {l} vs {l_ref}"
                        );
                    }
                }
            }
        }
        assert!(worst < 1e-11, "relative difference {worst:e}");
    }

    /// The nodes of a segment evaluated together give the values one by
    /// one to round-off (the kernel multiplies det A out in ê, see
    /// `closed_form::DelayQuadratic`, so near a thermal root to a round-off
    /// that grows as the root is approached): on segments of constant σ (up and
    /// down, of table and of other lengths, on both sides of
    /// |βe^{−2πs}| = 1), on segments of constant Im s of table lengths
    /// (both directions, across |βe^{−2πs}| = 1) and of other lengths, far
    /// out in σ, and slanted.
    #[test]
    fn segment_values_equal_single_values() {
        let m = CharacteristicMatrix::new(
            &MechanicalParams::paper(),
            41.39,
            ThermalRates { alpha: 1.0, beta: 0.97 },
        )
        .unwrap();
        let to_round_off = [
            (Complex64::new(-0.5, 10.0), Complex64::new(0.0, 0.5)),
            (Complex64::new(0.5, 3.25), Complex64::new(0.0, -0.25)),
            (Complex64::new(0.5, 29.0), Complex64::new(0.0, 0.5 / 128.0)),
            (Complex64::new(0.013, 7.1), Complex64::new(0.0, -0.37)),
            (Complex64::new(0.0, 9.5), Complex64::new(0.5, 0.0)),
            (Complex64::new(0.25, 4.5), Complex64::new(-0.25, 0.0)),
            (Complex64::new(-0.3, 4.5), Complex64::new(0.5 / 64.0, 0.0)),
        ];
        let elsewhere = [
            (Complex64::new(0.05, 9.5), Complex64::new(-0.1, 0.0)),
            (Complex64::new(-100.0, 9.5), Complex64::new(0.5, 0.0)),
            (Complex64::new(0.0, 9.5), Complex64::new(0.3, 0.5)),
        ];
        for (mid, half) in to_round_off.into_iter().chain(elsewhere) {
            let mut values = [Complex64::default(); SEGMENT_NODES];
            m.segment_log_derivatives(mid, half, &mut values);
            for (s, value) in segment_nodes(mid, half).iter().zip(&values) {
                let single = m.log_derivative(*s);
                // Absolute, on the integrand's scale 1; near a thermal root
                // at distance d, where |f'/f| ~ 1/d, the multiplied-out
                // form loses digits as 1/d².
                let tolerance = 1e-14 * (1.0 + single.norm()).powi(3);
                assert!((value - single).norm() <= tolerance, "{s}: {value} vs {single}");
            }
        }
    }

    #[test]
    fn derivative_matches_central_differences() {
        let m = paper(41.39);
        let s = Complex64::new(0.1, 7.3);
        let h = 1e-6;
        let a_plus = m.matrix(s + h);
        let a_minus = m.matrix(s - h);
        let da = m.derivative(s);
        for i in 0..DIM {
            for j in 0..DIM {
                let fd = (a_plus[i][j] - a_minus[i][j]) / (2.0 * h);
                assert!((fd - da[i][j]).norm() <= 1e-6 * da[i][j].norm().max(1.0), "({i},{j})");
            }
        }
    }

    #[test]
    fn no_overflow_far_left_or_far_out() {
        let m = paper(41.39);
        for s in [Complex64::new(-150.0, 3.0), Complex64::new(0.2, 9000.0), Complex64::new(60.0, 0.5)] {
            let e = m.evaluate(s);
            assert!(e.log_derivative.re.is_finite() && e.log_derivative.im.is_finite(), "{s}: {e:?}");
            assert!(e.ln_det.re.is_finite(), "{s}: {e:?}");
        }
    }

    #[test]
    fn rejects_bad_speed() {
        let p = MechanicalParams::paper();
        for bad in [0.0, -3.0, f64::NAN, f64::INFINITY] {
            assert!(CharacteristicMatrix::new(&p, bad, ThermalRates::UNIT).is_err());
        }
    }
}
