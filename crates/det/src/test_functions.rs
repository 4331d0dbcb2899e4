//! Functions with known zeros for the solver's unit tests.

use num_complex::Complex64;

use crate::{Evaluation, LogDerivative};

/// The polynomial Π(s − r_j) with the given roots.
pub(crate) struct Poly(pub Vec<Complex64>);

impl LogDerivative for Poly {
    fn evaluate(&self, s: Complex64) -> Evaluation {
        Evaluation {
            log_derivative: self.0.iter().map(|r| (s - r).inv()).sum(),
            ln_det: self.0.iter().map(|r| (s - r).ln()).sum(),
        }
    }
}
