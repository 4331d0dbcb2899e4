//! Which family each root of a strip belongs to: the thermal pair (in-phase,
//! anti-phase) or a mechanical mode.
//!
//! **Definition.** Scale the thermal coupling v → εv. At ε = 0 the
//! characteristic equation factors, det A = det A₁₁ · tᵢ · tₒ with
//! t = 1 − βe^{−2πs}: the *thermal* roots are the double zeros of the
//! thermal factors, s = ln β/(2π) + ik, and the *mechanical* roots the zeros
//! of the caliper/disc determinant det A₁₁. As ε grows each double zero
//! splits into two roots whose face expansions move together (in-phase) or
//! against each other (anti-phase). A root of the coupled system (ε = 1)
//! belongs to the family it continues from: judder follows it back along
//! ε → 0 (pseudo-time continuation in ln ε: Euler predictor from the
//! analytic ds/dv of [`RootDerivatives`], Newton corrector, step halving)
//! until the coupling is weak enough that the family is plain, and reads it
//! there: thermal roots sit next to a zero of the thermal loop factor
//! d = 1 − βe^{−2πs}(1 + εαv·K), mechanical ones far from it. In- and
//! anti-phase are read at ε = 1, from the modes themselves: of the thermal
//! pair, the root whose u_o is further from u_i in phase is anti-phase (a
//! lone thermal root: |∠(u_o/u_i)| > 90°), the phases read off the closed
//! form ([`CharacteristicMatrix::face_phase_deg`]) without a null vector. Under strong coupling the two
//! thermal roots of a lattice point can exchange their shapes on the way
//! (their paths pass near a branch point in the ε-plane), so the shape at
//! ε = 1, not the origin, names them.
//!
//! **Fast path.** Where the coupling is already weak at ε = 1 (αv·|K| ≤
//! [`WEAK_COUPLING`] at every root, the paper's parameters give 0.006) and
//! every root's loop factor is clearly small (≤ [`THERMAL_CLEAR`]) or
//! clearly not (≥ [`MECHANICAL_CLEAR`]), the continuation would end where
//! it starts, and the labels are read at ε = 1 directly. A root whose
//! continuation fails (a step that cannot be made small enough, a root
//! that leaves every sane region, a family still unclear at the smallest ε)
//! is [`Branch::Unlabelled`]; the stability verdict never depends on
//! labels (the strip's rightmost root decides).

use judder_model::{Branch, ParamKey};
use num_complex::Complex64;

use crate::newton::{self, NewtonOptions, modulus};
use crate::{CharacteristicMatrix, Parameter, Region, RootDerivatives};

/// Largest thermal coupling αv·|K(p)| (dimensionless: expansion per
/// revolution over the contact's dynamic compliance) at which the labels
/// are read off directly (the fast path).
pub const WEAK_COUPLING: f64 = 0.02;
/// A loop factor |d| at or below this is plainly thermal at weak coupling.
pub const THERMAL_CLEAR: f64 = 0.3;
/// A loop factor |d| at or above this is plainly mechanical at weak coupling.
pub const MECHANICAL_CLEAR: f64 = 1.0;
/// Smallest coupling scale ε the continuation goes down to.
const EPSILON_MIN: f64 = 1e-9;
/// Smallest step in ln ε before a continuation is given up.
const MIN_STEP: f64 = 1e-4;
/// Steps before a continuation is given up.
const MAX_STEPS: usize = 400;

/// How a root looks at one coupling scale.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Look {
    /// αv·max(|Kᵢ|, |Kₒ|) at the root, dimensionless.
    coupling: f64,
    /// min(|dᵢ|, |dₒ|), dimensionless.
    loop_factor: f64,
}

impl Look {
    fn of(matrix: &CharacteristicMatrix, s: Complex64) -> Self {
        let m = matrix.params();
        let p = s * matrix.omega();
        let av = matrix.rates().alpha * m.v;
        let coupling = av * larger_modulus(p * m.ci + m.ki, p * m.co + m.ko);
        let (di, d_o) = matrix.thermal_loop_factors(s);
        Self { coupling, loop_factor: smaller_modulus(di, d_o) }
    }

    /// Whether the family is plain: coupling at most `weak`, and the loop
    /// factor on one side of the gap.
    fn plain(&self, weak: f64) -> bool {
        self.coupling <= weak && (self.loop_factor <= THERMAL_CLEAR || self.loop_factor >= MECHANICAL_CLEAR)
    }
}

/// max(|a|, |b|) with one square root: the square root is monotonic and
/// correctly rounded, so this is [`modulus`] of the larger exactly.
fn larger_modulus(a: Complex64, b: Complex64) -> f64 {
    let square = a.norm_sqr().max(b.norm_sqr());
    if square.is_normal() { square.sqrt() } else { modulus(a).max(modulus(b)) }
}

/// min(|a|, |b|), as [`larger_modulus`].
fn smaller_modulus(a: Complex64, b: Complex64) -> f64 {
    let square = a.norm_sqr().min(b.norm_sqr());
    if square.is_normal() { square.sqrt() } else { modulus(a).min(modulus(b)) }
}

/// cos ∠z, dimensionless: it decreases as |∠z| grows from 0° to 180°, so it
/// orders phases by their size, and is negative exactly where |∠z| > 90°,
/// without an arctangent. Through ∠z itself where z is zero or not finite.
fn phase_cosine(z: Complex64) -> f64 {
    let size = modulus(z);
    if size > 0.0 && size.is_finite() { z.re / size } else { z.arg().cos() }
}

/// The thermal label of a root by the cosine of the phase ∠(u_o/u_i) of
/// its face expansions ([`phase_cosine`]): anti-phase beyond 90°.
fn by_phase(phase_cosine: f64) -> Branch {
    if phase_cosine < 0.0 { Branch::AntiPhase } else { Branch::InPhase }
}

/// The branch of each root of one strip, in the order given (see the module
/// documentation).
pub fn classify(matrix: &CharacteristicMatrix, roots: &[Complex64]) -> Vec<Branch> {
    let looks: Vec<Look> = roots.iter().map(|&s| Look::of(matrix, s)).collect();
    let thermal = looks.iter().filter(|l| l.loop_factor <= THERMAL_CLEAR).count();
    if looks.iter().all(|l| l.plain(WEAK_COUPLING)) && thermal <= 2 {
        return fast_labels(matrix, roots, &looks);
    }
    continued_labels(matrix, roots, WEAK_COUPLING)
}

/// Labels read at ε = 1 (every root plain): thermal where the loop factor
/// is small, the phases deciding in- and anti-phase ([`phase_labels`]).
fn fast_labels(matrix: &CharacteristicMatrix, roots: &[Complex64], looks: &[Look]) -> Vec<Branch> {
    phase_labels(matrix, roots, |i| looks[i].loop_factor <= THERMAL_CLEAR)
}

/// In- and anti-phase labels of the thermal roots (`thermal(i)`) by their
/// face phases at ε = 1, the others mechanical: of a pair, the root whose
/// u_o is further from u_i in phase is anti-phase; otherwise each thermal
/// root by its own phase (|∠(u_o/u_i)| > 90° anti-phase).
fn phase_labels(
    matrix: &CharacteristicMatrix,
    roots: &[Complex64],
    thermal: impl Fn(usize) -> bool,
) -> Vec<Branch> {
    let mut branches = vec![Branch::Mechanical; roots.len()];
    let face_phase = |i: usize| phase_cosine(matrix.face_ratio(roots[i]));
    let mut thermal_roots = (0..roots.len()).filter(|&i| thermal(i));
    match (thermal_roots.next(), thermal_roots.next(), thermal_roots.next()) {
        (Some(i), Some(j), None) => {
            // The larger phase has the smaller cosine.
            let (anti, inphase) = if face_phase(i) <= face_phase(j) { (i, j) } else { (j, i) };
            branches[anti] = Branch::AntiPhase;
            branches[inphase] = Branch::InPhase;
        }
        _ => {
            for i in (0..roots.len()).filter(|&i| thermal(i)) {
                branches[i] = by_phase(face_phase(i));
            }
        }
    }
    branches
}

/// Largest predicted move of a root in one continuation step, as a fraction
/// of its distance to the nearest other root followed, and absolutely
/// (dimensionless s): small enough that Newton's corrector stays in the
/// root's own basin.
const STEP_FRACTION_OF_GAP: f64 = 0.3;
const STEP_MOVE_MAX: f64 = 0.05;
/// Largest Newton correction of a prediction, as a fraction of the root's
/// distance to the nearest other root followed (or of
/// STEP_MOVE_MAX / STEP_FRACTION_OF_GAP for a lone root).
const CORRECTION_FRACTION_OF_GAP: f64 = 0.1;

/// The labels of the roots `roots` of one strip: thermal or mechanical by
/// continuation in the coupling scale ε from 1 down to where each root's
/// family is plain, then in- or anti-phase by the face phases at ε = 1
/// ([`phase_labels`]). The roots are followed together, so
/// that each step can be kept short against their distances, and paths that
/// meet (a root jumping onto another's path) are caught: both are then
/// [`Branch::Unlabelled`], as is a root whose continuation fails. `weak` is
/// the coupling αv·|K| at which a family counts as plain
/// ([`WEAK_COUPLING`] in [`classify`]; smaller values follow the roots
/// further, for tests).
pub fn continued_labels(matrix: &CharacteristicMatrix, roots: &[Complex64], weak: f64) -> Vec<Branch> {
    let ends = continue_to_weak_coupling(matrix, roots, weak);
    let thermal: Vec<bool> = ends
        .iter()
        .map(|end| end.as_ref().is_some_and(|(weak, s)| Look::of(weak, *s).loop_factor <= THERMAL_CLEAR))
        .collect();
    let mut labels = phase_labels(matrix, roots, |i| thermal[i]);
    for (label, end) in labels.iter_mut().zip(&ends) {
        if end.is_none() {
            *label = Branch::Unlabelled;
        }
    }
    // Two roots of the coupled system continue from two different roots.
    for i in 0..ends.len() {
        for j in i + 1..ends.len() {
            if let (Some((mi, si)), Some((mj, sj))) = (&ends[i], &ends[j])
                && mi.params().v == mj.params().v
                && (si - sj).norm() <= 1e-9 * (1.0 + si.norm())
            {
                labels[i] = Branch::Unlabelled;
                labels[j] = Branch::Unlabelled;
            }
        }
    }
    labels
}

/// Follows the roots `roots` of `matrix` together along v → εv, ε from 1
/// downwards; each root until its family is plain. Returns, per root, the
/// matrix at that ε and the root there, or None where the continuation
/// failed.
fn continue_to_weak_coupling(
    matrix: &CharacteristicMatrix,
    roots: &[Complex64],
    weak: f64,
) -> Vec<Option<(CharacteristicMatrix, Complex64)>> {
    let base = *matrix.params();
    let at = |epsilon: f64| {
        let mut params = base;
        params.v = base.v * epsilon;
        CharacteristicMatrix::new(&params, matrix.speed_hz(), matrix.rates())
            .expect("a smaller coupling of valid parameters is valid")
    };
    let mut ends: Vec<Option<(CharacteristicMatrix, Complex64)>> = vec![None; roots.len()];
    let mut active: Vec<(usize, Complex64)> = Vec::new();
    for (i, &s) in roots.iter().enumerate() {
        if Look::of(matrix, s).plain(weak) {
            ends[i] = Some((*matrix, s));
        } else {
            active.push((i, s));
        }
    }
    let newton_options = NewtonOptions::default();
    let (mut log_epsilon, mut current) = (0.0_f64, *matrix);
    let mut step = 0.5_f64;
    let mut steps = 0;
    while !active.is_empty() && steps < MAX_STEPS {
        steps += 1;
        // ds/d(ln ε) = ε·v·ds/dv of each active root at the current ε.
        let mut slopes = Vec::with_capacity(active.len());
        for &(_, s) in &active {
            let derivatives = RootDerivatives::at(&current, s);
            if derivatives.ill_conditioned() {
                return ends;
            }
            slopes.push(derivatives.ds(Parameter::Key(ParamKey::V)) * current.params().v);
        }
        // Keep every predicted move short against the gaps between roots.
        let gaps: Vec<f64> = active
            .iter()
            .enumerate()
            .map(|(k, &(_, s))| {
                active
                    .iter()
                    .enumerate()
                    .filter(|&(j, _)| j != k)
                    .map(|(_, &(_, o))| (o - s).norm())
                    .fold(STEP_MOVE_MAX / STEP_FRACTION_OF_GAP, f64::min)
            })
            .collect();
        for (k, gap) in gaps.iter().enumerate() {
            let speed = slopes[k].norm();
            if speed * step > STEP_FRACTION_OF_GAP * gap {
                step = STEP_FRACTION_OF_GAP * gap / speed;
            }
        }
        if step < MIN_STEP {
            return ends;
        }
        let next_log = (log_epsilon - step).max(EPSILON_MIN.ln());
        let next = at(next_log.exp());
        let mut moved = Vec::with_capacity(active.len());
        let mut ok = true;
        for (k, &(_, s)) in active.iter().enumerate() {
            let predicted = s + slopes[k] * (next_log - log_epsilon);
            let allowed = Region::new(s.re - 1.0, s.re + 1.0, s.im - 1.0, s.im + 1.0).expect("a finite box");
            let result = newton::newton(&next, predicted, &[], &allowed, &newton_options);
            // Newton stays in the root's own basin when it corrects the
            // prediction by much less than the distance to the other roots.
            if !(result.converged()
                && (result.root - predicted).norm() <= CORRECTION_FRACTION_OF_GAP * gaps[k])
            {
                ok = false;
                break;
            }
            moved.push(result.root);
        }
        if !ok {
            step *= 0.5;
            if step < MIN_STEP {
                return ends;
            }
            continue;
        }
        log_epsilon = next_log;
        current = next;
        let mut still = Vec::with_capacity(active.len());
        for (&(i, _), s) in active.iter().zip(moved) {
            if Look::of(&current, s).plain(weak) {
                ends[i] = Some((current, s));
            } else {
                still.push((i, s));
            }
        }
        active = still;
        if log_epsilon <= EPSILON_MIN.ln() {
            break;
        }
        step = (step * 2.0).min(2.0);
    }
    ends
}

#[cfg(test)]
mod tests {
    use judder_model::{MechanicalParams, ThermalRates};

    use super::*;
    use crate::{DEFAULT_SIGMA_RANGE, RootOptions, solve_strip};

    /// The cosine orders phases as their sizes |∠z| do and is negative
    /// exactly where |∠z| > 90°, for every quadrant, the axes, zero,
    /// infinities and NaN.
    #[test]
    fn phase_cosines_order_phases_by_size() {
        let mut points = vec![
            Complex64::default(),
            Complex64::new(-0.0, 1.0),
            Complex64::new(f64::INFINITY, 1.0),
            Complex64::new(-f64::INFINITY, f64::INFINITY),
            Complex64::new(1e-310, -1e-310),
            Complex64::new(-3e300, 1e300),
        ];
        for k in 0..72 {
            let angle = (f64::from(k) * 5.0 + 0.3).to_radians();
            points.push(Complex64::from_polar(2.0, angle));
        }
        for &z in &points {
            let degrees = z.arg().to_degrees();
            assert_eq!(
                by_phase(phase_cosine(z)),
                if degrees.abs() > 90.0 { Branch::AntiPhase } else { Branch::InPhase },
                "{z}"
            );
            for &w in &points {
                let (a, b) = (z.arg().abs(), w.arg().abs());
                if (a - b).abs() > 1e-12 {
                    assert_eq!(a > b, phase_cosine(z) < phase_cosine(w), "{z} vs {w}");
                }
            }
        }
        let nan = Complex64::new(f64::NAN, 1.0);
        assert_eq!(by_phase(phase_cosine(nan)), Branch::InPhase);
    }

    /// One square root gives the moduli of the larger and the smaller
    /// bit for bit, at every scale.
    #[test]
    fn larger_and_smaller_moduli_are_exact() {
        for exponent in (-320..=308).step_by(11) {
            let scale = 10f64.powi(exponent);
            let (a, b) = (Complex64::new(3.0, -4.0) * scale, Complex64::new(-1.0, 2.5) * scale);
            assert_eq!(larger_modulus(a, b), modulus(a).max(modulus(b)), "{a} {b}");
            assert_eq!(smaller_modulus(a, b), modulus(a).min(modulus(b)), "{a} {b}");
        }
        let huge = Complex64::new(1e300, 1e300);
        assert_eq!(larger_modulus(huge, Complex64::new(1.0, 0.0)), huge.norm());
    }

    fn labels(params: &MechanicalParams, speed: f64, n: u32) -> Vec<(Complex64, Branch, f64)> {
        let m = CharacteristicMatrix::new(params, speed, ThermalRates::UNIT).unwrap();
        let strip = solve_strip(&m, n, DEFAULT_SIGMA_RANGE, &[], &RootOptions::default()).unwrap();
        strip.roots.iter().map(|r| (r.s, r.branch, r.mode.u_phase_deg())).collect()
    }

    #[test]
    fn continuation_agrees_with_the_fast_path_at_the_paper_point() {
        let m = CharacteristicMatrix::new(&MechanicalParams::paper(), 41.39, ThermalRates::UNIT).unwrap();
        let strip = solve_strip(&m, 10, DEFAULT_SIGMA_RANGE, &[], &RootOptions::default()).unwrap();
        let roots: Vec<Complex64> = strip.roots.iter().map(|r| r.s).collect();
        let branches: Vec<Branch> = strip.roots.iter().map(|r| r.branch).collect();
        assert_eq!(continued_labels(&m, &roots, 1e-6), branches);
    }

    #[test]
    fn stiff_contacts_keep_their_anti_phase_root() {
        // Issue reproducer: stiffnesses × 1000; the unstable root with
        // u_i, u_o opposite used to be filed as mechanical.
        let mut p = MechanicalParams::paper();
        for k in [&mut p.k1, &mut p.k2, &mut p.k3, &mut p.ki, &mut p.ko] {
            *k *= 1000.0;
        }
        let roots = labels(&p, 41.0, 10);
        let anti = roots.iter().find(|r| r.1 == Branch::AntiPhase).expect("an anti-phase root");
        assert!(anti.0.re > 0.08, "{roots:?}");
        assert!(anti.2.abs() > 170.0, "{roots:?}");
    }
}
