//! Damped complex Newton iteration on det A, with deflation.

use num_complex::Complex64;

use crate::contour::{SEGMENT_NODES, segment_nodes};
use crate::{Evaluation, Region};

/// Anything whose logarithmic derivative can be evaluated: det A(s) for one
/// operating point, or a test function.
pub trait LogDerivative {
    /// ln f(s) and f'(s)/f(s) at `s`.
    fn evaluate(&self, s: Complex64) -> Evaluation;

    /// f'(s)/f(s) alone; override when it is cheaper than [`Self::evaluate`].
    fn log_derivative(&self, s: Complex64) -> Complex64 {
        self.evaluate(s).log_derivative
    }

    /// f'/f at the nodes [`segment_nodes`]`(mid, half)` of one quadrature
    /// segment, in their order. Override when the nodes of a segment are
    /// cheaper together than one by one.
    fn segment_log_derivatives(&self, mid: Complex64, half: Complex64, out: &mut [Complex64; SEGMENT_NODES]) {
        for (value, s) in out.iter_mut().zip(segment_nodes(mid, half)) {
            *value = self.log_derivative(s);
        }
    }

    /// |f(s)|² (as a [`SquaredSize`]) and f'(s)/f(s): what [`newton`]
    /// needs, without the phase of ln f. Override to save the logarithm.
    fn size_and_log_derivative(&self, s: Complex64) -> (SquaredSize, Complex64) {
        let eval = self.evaluate(s);
        let size = if eval.ln_det.re == f64::NEG_INFINITY {
            SquaredSize { factor: 0.0, ln_scale: 0.0 }
        } else {
            SquaredSize { factor: 1.0, ln_scale: 2.0 * eval.ln_det.re }
        };
        (size, eval.log_derivative)
    }
}

/// A squared modulus |f|² = `factor`·e^{`ln_scale`}, dimensionless or in
/// f's units squared: the scale carries what would over- or underflow.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SquaredSize {
    /// Zero exactly at a zero of f.
    pub factor: f64,
    /// Natural logarithm of the scale.
    pub ln_scale: f64,
}

impl SquaredSize {
    /// ln|f| (−∞ at a zero).
    fn ln_modulus(self) -> f64 {
        0.5 * (self.factor.ln() + self.ln_scale)
    }
}

impl LogDerivative for crate::CharacteristicMatrix {
    fn evaluate(&self, s: Complex64) -> Evaluation {
        crate::CharacteristicMatrix::evaluate(self, s)
    }

    fn log_derivative(&self, s: Complex64) -> Complex64 {
        crate::CharacteristicMatrix::log_derivative(self, s)
    }

    fn segment_log_derivatives(&self, mid: Complex64, half: Complex64, out: &mut [Complex64; SEGMENT_NODES]) {
        crate::CharacteristicMatrix::segment_log_derivatives(self, mid, half, out)
    }

    fn size_and_log_derivative(&self, s: Complex64) -> (SquaredSize, Complex64) {
        crate::CharacteristicMatrix::size_and_log_derivative(self, s)
    }
}

/// Settings of [`newton`]. The defaults are those of every solver in this crate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonOptions {
    /// Largest number of Newton steps. Default 60.
    pub max_iterations: usize,
    /// Converged when the step |δ| ≤ `step_tolerance`·max(1, |s|).
    /// Default 1e-13 (s is dimensionless; |s| ≤ a few hundred in practice).
    pub step_tolerance: f64,
    /// Also converged when the step stops shrinking (|δ| > ½|δ_prev|, the
    /// round-off floor) while |δ| ≤ `floor_tolerance`·max(1, |s|). Default 1e-10.
    pub floor_tolerance: f64,
    /// Steps longer than this are shortened to it (damping). Default 0.1.
    pub max_step: f64,
    /// Halvings of a step that would increase |f| (backtracking). Default 6.
    pub max_backtracks: usize,
}

impl Default for NewtonOptions {
    fn default() -> Self {
        Self {
            max_iterations: 60,
            step_tolerance: 1e-13,
            floor_tolerance: 1e-10,
            max_step: 0.1,
            max_backtracks: 6,
        }
    }
}

/// Why [`newton`] stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Termination {
    /// The step fell below the tolerance (or hit the round-off floor below
    /// `floor_tolerance`), or s is an exact root.
    Converged,
    /// `max_iterations` steps without convergence.
    MaxIterations,
    /// An iterate left the allowed region.
    LeftRegion,
    /// The (deflated) logarithmic derivative vanished or was not finite: no
    /// Newton step is defined.
    Singular,
}

/// Outcome of one Newton run: the last iterate and why it stopped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonResult {
    /// Last iterate; a root when `termination` is `Converged`.
    pub root: Complex64,
    /// Why the iteration stopped.
    pub termination: Termination,
    /// Newton steps taken.
    pub iterations: usize,
    /// Evaluations of the logarithmic derivative, backtracking included.
    pub evaluations: usize,
    /// Length of the last step, dimensionless: the error estimate of `root`.
    pub last_step: f64,
}

impl NewtonResult {
    /// Whether the iteration converged.
    pub fn converged(&self) -> bool {
        self.termination == Termination::Converged
    }
}

/// |z|, by √(re² + im²) where that neither overflows nor underflows, else
/// by `hypot`: the same value within an ulp, at a fraction of the cost of
/// the run's most frequent transcendental.
pub(crate) fn modulus(z: Complex64) -> f64 {
    let square = z.norm_sqr();
    if square.is_normal() { square.sqrt() } else { z.norm() }
}

/// ln|z| (see [`modulus`]).
pub(crate) fn ln_modulus(z: Complex64) -> f64 {
    let square = z.norm_sqr();
    if square.is_normal() { 0.5 * square.ln() } else { z.norm().ln() }
}

/// Deflated logarithmic derivative f'/f − Σ 1/(s − r_j).
fn deflated(log_derivative: Complex64, s: Complex64, known: &[Complex64]) -> Complex64 {
    known.iter().fold(log_derivative, |deflated, &r| deflated - (s - r).inv())
}

/// |g| may grow by this factor in a step (1e-12 in ln|g|, below its
/// round-off) and still count as not growing; squared.
const ROUND_OFF_GROWTH_SQUARED: f64 = 1.000_000_000_002;

/// Whether |g(next)| ≤ |g(s)|·e^{1e-12} for g = f/Π(s − r_j) deflated by
/// `known`, given |f|² at both points: by the ratio of the squares, and in
/// logarithms where that ratio over- or underflows.
fn not_growing(
    (next, next_size): (Complex64, SquaredSize),
    (s, size): (Complex64, SquaredSize),
    known: &[Complex64],
) -> bool {
    if next_size.factor == 0.0 {
        return true;
    }
    let mut ratio = next_size.factor / size.factor;
    if next_size.ln_scale != size.ln_scale {
        ratio *= (next_size.ln_scale - size.ln_scale).exp();
    }
    for &r in known {
        ratio *= (s - r).norm_sqr() / (next - r).norm_sqr();
    }
    if ratio.is_normal() {
        return ratio <= ROUND_OFF_GROWTH_SQUARED;
    }
    let ln_deflated = |z: Complex64, size: SquaredSize| {
        known.iter().fold(size.ln_modulus(), |ln, &r| ln - ln_modulus(z - r))
    };
    ln_deflated(next, next_size) <= ln_deflated(s, size) + 1e-12
}

/// Damped Newton iteration s ← s − 1/(f'/f) from `start`, on f deflated by
/// the already known roots `known` (g = f / Π(s − r_j)), confined to `region`.
///
/// Safeguards (Dennis & Schnabel, *Numerical Methods for Unconstrained
/// Optimization*, §6.3): the step is capped at `max_step`; a step that
/// increases |g| is halved up to `max_backtracks` times.
pub fn newton<F: LogDerivative + ?Sized>(
    f: &F,
    start: Complex64,
    known: &[Complex64],
    region: &Region,
    options: &NewtonOptions,
) -> NewtonResult {
    let mut s = start;
    let mut eval = f.size_and_log_derivative(s);
    let mut evaluations = 1;
    let mut previous_step = f64::INFINITY;
    let result = |root, termination, iterations, evaluations, last_step| NewtonResult {
        root,
        termination,
        iterations,
        evaluations,
        last_step,
    };
    for iteration in 0..options.max_iterations {
        if eval.0.factor == 0.0 && known.iter().all(|&r| r != s) {
            return result(s, Termination::Converged, iteration, evaluations, 0.0);
        }
        let log_derivative = deflated(eval.1, s, known);
        if !(log_derivative.re.is_finite() && log_derivative.im.is_finite())
            || log_derivative == Complex64::default()
        {
            return result(s, Termination::Singular, iteration, evaluations, f64::NAN);
        }
        let mut step = log_derivative.inv();
        let full_length = modulus(step);
        if full_length > options.max_step {
            step *= options.max_step / full_length;
        }
        let mut next = s - step;
        // A step below the tolerance is the last: s − δ is the root to
        // within |δ|² · |f''/2f'|, and evaluating f there would only decide
        // a backtracking that cannot matter at that size.
        let scale = modulus(next).max(1.0);
        if full_length <= options.step_tolerance * scale
            || (full_length > 0.5 * previous_step && full_length <= options.floor_tolerance * scale)
        {
            let termination =
                if region.contains(next) { Termination::Converged } else { Termination::LeftRegion };
            return result(next, termination, iteration + 1, evaluations, full_length);
        }
        let mut next_eval = f.size_and_log_derivative(next);
        evaluations += 1;
        for _ in 0..options.max_backtracks {
            // Accept any decrease of |g|, and NaN-free increases below the
            // round-off level of ln|g|.
            if not_growing((next, next_eval.0), (s, eval.0), known) {
                break;
            }
            step *= 0.5;
            next = s - step;
            next_eval = f.size_and_log_derivative(next);
            evaluations += 1;
        }
        let length = modulus(step);
        s = next;
        eval = next_eval;
        if !region.contains(s) {
            return result(s, Termination::LeftRegion, iteration + 1, evaluations, length);
        }
        previous_step = length;
    }
    result(s, Termination::MaxIterations, options.max_iterations, evaluations, previous_step)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The cheap modulus agrees with `hypot` to an ulp at every scale, and
    /// is exact where √(re² + im²) would overflow or underflow.
    #[test]
    fn modulus_agrees_with_hypot() {
        for exponent in (-320..=308).step_by(7) {
            for (re, im) in [(3.0, 4.0), (1.0, 1e-9), (-0.7, 0.2), (0.0, -1.0)] {
                let z = Complex64::new(re, im) * 10f64.powi(exponent);
                let (fast, exact) = (modulus(z), z.norm());
                assert!((fast - exact).abs() <= f64::EPSILON * exact, "{z}: {fast} vs {exact}");
                if exact > 0.0 && exact.is_finite() {
                    let (fast, exact) = (ln_modulus(z), exact.ln());
                    assert!((fast - exact).abs() <= 4.0 * f64::EPSILON * exact.abs().max(1.0), "{z}");
                }
            }
        }
        assert_eq!(modulus(Complex64::default()), 0.0);
        assert_eq!(modulus(Complex64::new(1e300, 1e300)), 1e300f64.hypot(1e300));
        assert_eq!(modulus(Complex64::new(f64::INFINITY, 0.0)), f64::INFINITY);
    }

    /// The backtracking test by squared ratios decides as ln|g| does (away
    /// from its round-off margin), with and without deflation, and where
    /// the ratio over- or underflows.
    #[test]
    fn growth_test_by_ratios_agrees_with_logarithms() {
        let known = [Complex64::new(0.2, 1.0), Complex64::new(-0.1, 0.9)];
        let (s, next) = (Complex64::new(0.01, 1.02), Complex64::new(0.012, 1.019));
        let ln_g = |z: Complex64, size: SquaredSize, known: &[Complex64]| {
            known.iter().fold(size.ln_modulus(), |ln, &r| ln - ln_modulus(z - r))
        };
        for deflate in [0, 1, 2] {
            let known = &known[..deflate];
            for (factor, ln_scale) in
                [(1.0, 0.0), (3.7e40, 12.0), (1e-300, -40.0), (2.0, 1400.0), (1e300, -1400.0)]
            {
                let size = SquaredSize { factor, ln_scale };
                for change in [-1e3, -2.0, -1e-9, -1e-11, 1e-11, 1e-9, 0.5, 800.0] {
                    let next_size =
                        SquaredSize { factor: factor * 1.5, ln_scale: ln_scale + change - 1.5f64.ln() };
                    let by_logs = ln_g(next, next_size, known) <= ln_g(s, size, known) + 1e-12;
                    let by_ratio = not_growing((next, next_size), (s, size), known);
                    assert_eq!(by_ratio, by_logs, "deflated by {deflate}, {size:?} → {next_size:?}");
                }
            }
        }
        let zero = SquaredSize { factor: 0.0, ln_scale: 0.0 };
        assert!(not_growing((next, zero), (s, SquaredSize { factor: 1.0, ln_scale: 0.0 }), &known));
    }

    /// f(s) = (s − 1)(s − 1.00001)(s + 2i): two roots 1e-5 apart.
    struct Cubic;
    const ROOTS: [Complex64; 3] =
        [Complex64::new(1.0, 0.0), Complex64::new(1.00001, 0.0), Complex64::new(0.0, -2.0)];
    impl LogDerivative for Cubic {
        fn evaluate(&self, s: Complex64) -> Evaluation {
            let f: Complex64 = ROOTS.iter().map(|r| s - r).product();
            Evaluation { log_derivative: ROOTS.iter().map(|r| (s - r).inv()).sum(), ln_det: f.ln() }
        }
    }

    fn everywhere() -> Region {
        Region::new(-10.0, 10.0, -10.0, 10.0).unwrap()
    }

    #[test]
    fn converges_quadratically_to_a_simple_root() {
        let r = newton(&Cubic, Complex64::new(0.3, -1.5), &[], &everywhere(), &NewtonOptions::default());
        assert!(r.converged(), "{r:?}");
        assert!((r.root - ROOTS[2]).norm() < 1e-13);
        assert!(r.iterations < 15);
    }

    #[test]
    fn deflation_finds_the_twin_of_a_close_pair() {
        let opts = NewtonOptions::default();
        let first = newton(&Cubic, Complex64::new(0.99, 0.01), &[], &everywhere(), &opts);
        assert!(first.converged());
        let second = newton(&Cubic, Complex64::new(0.99, 0.01), &[first.root], &everywhere(), &opts);
        assert!(second.converged(), "{second:?}");
        let (lo, hi) = if first.root.re < second.root.re {
            (first.root, second.root)
        } else {
            (second.root, first.root)
        };
        assert!((lo - ROOTS[0]).norm() < 1e-11, "{lo}");
        assert!((hi - ROOTS[1]).norm() < 1e-11, "{hi}");
    }

    #[test]
    fn reports_leaving_the_region() {
        let small = Region::new(-0.1, 0.1, -0.1, 0.1).unwrap();
        let r = newton(&Cubic, Complex64::new(0.05, 0.05), &[], &small, &NewtonOptions::default());
        assert_eq!(r.termination, Termination::LeftRegion);
    }

    #[test]
    fn reports_a_singular_step() {
        struct Flat;
        impl LogDerivative for Flat {
            fn evaluate(&self, _: Complex64) -> Evaluation {
                Evaluation { log_derivative: Complex64::default(), ln_det: Complex64::new(1.0, 0.0) }
            }
        }
        let r = newton(&Flat, Complex64::new(0.0, 0.0), &[], &everywhere(), &NewtonOptions::default());
        assert_eq!(r.termination, Termination::Singular);
    }

    #[test]
    fn reports_max_iterations() {
        let opts = NewtonOptions { max_iterations: 2, ..NewtonOptions::default() };
        let r = newton(&Cubic, Complex64::new(5.0, 5.0), &[], &everywhere(), &opts);
        assert_eq!(r.termination, Termination::MaxIterations);
        assert_eq!(r.iterations, 2);
    }
}
