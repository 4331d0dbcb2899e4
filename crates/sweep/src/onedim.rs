//! One-dimensional root bracketing and maximisation on a speed interval.
//!
//! Two textbook routines, written out because each is a few dozen lines and
//! the probe they call (a certified strip solve) can fail, which the generic
//! optimisation crates do not model: Brent's zero finder (R. P. Brent,
//! *Algorithms for Minimization without Derivatives*, 1973, ch. 4, `zero`)
//! and golden-section search (Kiefer 1953; Press et al., *Numerical Recipes*,
//! 3rd ed., §10.2).

/// Why a one-dimensional search gave no answer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SearchFailure {
    /// g(a) and g(b) have the same sign: no zero is bracketed.
    NotBracketed,
    /// The probe failed (returned None) at this point.
    ProbeFailed {
        /// Where the probe failed.
        at: f64,
    },
    /// The iteration limit was reached before the tolerance.
    MaxIterations {
        /// The best estimate when it stopped.
        best: f64,
    },
}

/// Largest number of Brent iterations: bisection alone would halve a
/// bracket 200 times, far below any tolerance above f64's resolution.
const MAX_BRENT_ITERATIONS: usize = 200;

/// A zero of `g` in [a, b] where g(a), g(b) have opposite signs (or one is
/// zero), to within `2·ε·|x| + tolerance` (Brent's tolerance), or why none
/// was found.
pub fn brent_zero(
    mut g: impl FnMut(f64) -> Option<f64>,
    a: f64,
    b: f64,
    ga: f64,
    gb: f64,
    tolerance: f64,
) -> Result<f64, SearchFailure> {
    let (mut a, mut b, mut fa, mut fb) = (a, b, ga, gb);
    if fa == 0.0 {
        return Ok(a);
    }
    if fb == 0.0 {
        return Ok(b);
    }
    if fa.signum() == fb.signum() {
        return Err(SearchFailure::NotBracketed);
    }
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..MAX_BRENT_ITERATIONS {
        if fb.signum() == fc.signum() {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + 0.5 * tolerance;
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            return Ok(b);
        }
        if e.abs() < tol || fa.abs() <= fb.abs() {
            d = m;
            e = m;
        } else {
            // Inverse quadratic interpolation, or the secant when a == c.
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qa = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qa * (qa - r) - (b - a) * (r - 1.0));
                q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = g(b).ok_or(SearchFailure::ProbeFailed { at: b })?;
    }
    Err(SearchFailure::MaxIterations { best: b })
}

/// The maximiser of a unimodal `g` on [a, b] by golden-section search, to an
/// interval of width ≤ `tolerance`; returns (x, g(x)), or where a probe
/// failed. Converges in ⌈ln(tolerance/(b − a))/ln 0.618⌉ steps; a
/// tolerance that is not positive is treated as 1e-15·(b − a).
/// As for any comparison-based search, x is determined only to about
/// √(ε_g/|g''|), where ε_g is the absolute accuracy of g.
pub fn golden_max(
    mut g: impl FnMut(f64) -> Option<f64>,
    a: f64,
    b: f64,
    tolerance: f64,
) -> Result<(f64, f64), SearchFailure> {
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    let tolerance = if tolerance > 0.0 { tolerance } else { 1e-15 * (b - a).abs() };
    let (mut a, mut b) = (a, b);
    let mut probe = |x: f64| g(x).ok_or(SearchFailure::ProbeFailed { at: x });
    let mut x1 = b - ratio * (b - a);
    let mut x2 = a + ratio * (b - a);
    let mut g1 = probe(x1)?;
    let mut g2 = probe(x2)?;
    while b - a > tolerance {
        if g1 >= g2 {
            b = x2;
            x2 = x1;
            g2 = g1;
            x1 = b - ratio * (b - a);
            g1 = probe(x1)?;
        } else {
            a = x1;
            x1 = x2;
            g1 = g2;
            x2 = a + ratio * (b - a);
            g2 = probe(x2)?;
        }
    }
    Ok(if g1 >= g2 { (x1, g1) } else { (x2, g2) })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brent_finds_a_cubic_root() {
        let g = |x: f64| Some(x * x * x - 2.0 * x - 5.0);
        let root = brent_zero(g, 2.0, 3.0, -1.0, 16.0, 1e-12).unwrap();
        assert!((root - 2.094_551_481_542_326_5).abs() < 1e-11);
    }

    #[test]
    fn brent_refuses_an_unbracketed_interval_and_propagates_failure() {
        let unbracketed = brent_zero(|x| Some(x * x + 1.0), -1.0, 1.0, 2.0, 2.0, 1e-9);
        assert_eq!(unbracketed, Err(SearchFailure::NotBracketed));
        let failed = brent_zero(|_| None, -1.0, 1.0, -1.0, 1.0, 1e-9);
        assert!(matches!(failed, Err(SearchFailure::ProbeFailed { .. })), "{failed:?}");
    }

    #[test]
    fn brent_reports_running_out_of_iterations() {
        // A negative tolerance can never be met: the search stops at the
        // iteration limit and says so.
        let jump = |x: f64| Some(if x < std::f64::consts::PI { -1.0 } else { 1.0 });
        let result = brent_zero(jump, 0.0, 10.0, -1.0, 1.0, -1.0);
        assert!(matches!(result, Err(SearchFailure::MaxIterations { .. })), "{result:?}");
    }

    #[test]
    fn golden_propagates_a_failed_probe() {
        let result = golden_max(|x: f64| (x < 0.5).then_some(-x * x), 0.0, 1.0, 1e-6);
        assert!(matches!(result, Err(SearchFailure::ProbeFailed { .. })), "{result:?}");
    }

    #[test]
    fn golden_finds_a_maximum() {
        // Near a maximum g is flat to second order: x is found to about
        // √ε relative, whatever the bracket tolerance.
        let (x, gx) = golden_max(|x: f64| Some(-(x - 0.3).powi(2) + 2.0), 0.0, 1.0, 1e-7).unwrap();
        assert!((x - 0.3).abs() < 1e-6, "{x}");
        assert!((gx - 2.0).abs() < 1e-15);
    }
}
