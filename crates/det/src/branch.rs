//! Complex modes of roots.

use num_complex::Complex64;

use crate::CharacteristicMatrix;
use crate::matrix::DIM;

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
///
/// The phasors are formed when asked for ([`Self::x1`] … [`Self::u_o`]): a
/// sweep classifies every root by [`Self::u_phase_deg`] alone and never
/// reads the other amplitudes and phases.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComplexMode {
    /// (X1, X2, X3, Ui, Uo) divided by the reference component,
    /// dimensionless: inner caliper block, outer caliper block, disc,
    /// thermal expansion of the inner and of the outer face.
    pub shape: [Complex64; DIM],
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
        Self { shape: x.map(|z| z / reference), residual }
    }

    /// Inner caliper block.
    pub fn x1(&self) -> Phasor {
        Phasor::of(self.shape[0])
    }

    /// Outer caliper block.
    pub fn x2(&self) -> Phasor {
        Phasor::of(self.shape[1])
    }

    /// Disc.
    pub fn x3(&self) -> Phasor {
        Phasor::of(self.shape[2])
    }

    /// Thermal expansion of the inner face.
    pub fn u_i(&self) -> Phasor {
        Phasor::of(self.shape[3])
    }

    /// Thermal expansion of the outer face.
    pub fn u_o(&self) -> Phasor {
        Phasor::of(self.shape[4])
    }

    /// Phase of u_o relative to u_i, degrees in (−180, 180].
    pub fn u_phase_deg(&self) -> f64 {
        let d = self.u_o().phase_deg - self.u_i().phase_deg;
        if d > 180.0 {
            d - 360.0
        } else if d <= -180.0 {
            d + 360.0
        } else {
            d
        }
    }
}
