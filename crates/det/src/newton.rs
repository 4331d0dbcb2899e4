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

    /// ln|f(s)| (−∞ at an exact zero) and f'(s)/f(s): what [`newton`]
    /// needs, without the phase of ln f (an arctangent per evaluation).
    fn ln_abs_and_log_derivative(&self, s: Complex64) -> (f64, Complex64) {
        let eval = self.evaluate(s);
        (eval.ln_det.re, eval.log_derivative)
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

    fn ln_abs_and_log_derivative(&self, s: Complex64) -> (f64, Complex64) {
        crate::CharacteristicMatrix::ln_abs_and_log_derivative(self, s)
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

/// Deflated logarithmic derivative f'/f − Σ 1/(s − r_j) and deflated ln|f|.
fn deflated(
    (ln_abs, log_derivative): (f64, Complex64),
    s: Complex64,
    known: &[Complex64],
) -> (Complex64, f64) {
    let (mut log_derivative, mut ln_abs) = (log_derivative, ln_abs);
    for &r in known {
        let d = s - r;
        log_derivative -= d.inv();
        ln_abs -= ln_modulus(d);
    }
    (log_derivative, ln_abs)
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
    let mut eval = f.ln_abs_and_log_derivative(s);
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
        if eval.0 == f64::NEG_INFINITY && known.iter().all(|&r| r != s) {
            return result(s, Termination::Converged, iteration, evaluations, 0.0);
        }
        let (log_derivative, ln_abs) = deflated(eval, s, known);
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
        let mut next_eval = f.ln_abs_and_log_derivative(next);
        evaluations += 1;
        for _ in 0..options.max_backtracks {
            let (_, next_ln_abs) = deflated(next_eval, next, known);
            // Accept any decrease of |g|, and NaN-free increases below the
            // round-off level of ln|g|.
            if next_ln_abs <= ln_abs + 1e-12 || next_eval.0 == f64::NEG_INFINITY {
                break;
            }
            step *= 0.5;
            next = s - step;
            next_eval = f.ln_abs_and_log_derivative(next);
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
