//! Complex modes of roots.

use num_complex::Complex64;

use crate::CharacteristicMatrix;

/// Amplitude ratio and phase of one unknown of a complex mode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Phasor {
    /// Amplitude relative to |x1|, dimensionless.
    pub amplitude: f64,
    /// Phase relative to x1, degrees in (−180, 180].
    pub phase_deg: f64,
}

impl Phasor {
    fn of(z: Complex64) -> Self {
        Self { amplitude: z.norm(), phase_deg: z.arg().to_degrees() }
    }
}

/// The complex mode of a root (Table 4 of the paper): the null vector of A(s)
/// normalised so that x1 = 1∠0°.
///
/// Should x1 vanish in the mode (|x1| < 1e-12 of the largest component), the
/// vector is normalised to its largest component instead, which is then the
/// one with amplitude 1 and phase 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComplexMode {
    /// Inner caliper block.
    pub x1: Phasor,
    /// Outer caliper block.
    pub x2: Phasor,
    /// Disc.
    pub x3: Phasor,
    /// Thermal expansion of the inner face.
    pub u_i: Phasor,
    /// Thermal expansion of the outer face.
    pub u_o: Phasor,
    /// |last pivot|/|first pivot| of A at the root (~1e-16 when resolved).
    pub residual: f64,
}

impl ComplexMode {
    /// The mode of A(s) at the root `s`.
    pub fn at(matrix: &CharacteristicMatrix, s: Complex64) -> Self {
        let (x, residual) = matrix.null_vector(s);
        let largest =
            x.iter().copied().max_by(|a, b| a.norm_sqr().total_cmp(&b.norm_sqr())).unwrap_or_default();
        let reference = if x[0].norm() > 1e-12 * largest.norm() { x[0] } else { largest };
        let n = x.map(|z| Phasor::of(z / reference));
        Self { x1: n[0], x2: n[1], x3: n[2], u_i: n[3], u_o: n[4], residual }
    }

    /// Phase of u_o relative to u_i, degrees in (−180, 180].
    pub fn u_phase_deg(&self) -> f64 {
        let d = self.u_o.phase_deg - self.u_i.phase_deg;
        if d > 180.0 {
            d - 360.0
        } else if d <= -180.0 {
            d + 360.0
        } else {
            d
        }
    }
}
