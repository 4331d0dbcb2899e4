//! Complex modes of roots, and which branch a root belongs to.

use num_complex::Complex64;

use judder_model::Branch;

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
        let largest = x.iter().copied().max_by(|a, b| a.norm().total_cmp(&b.norm())).unwrap_or_default();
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

/// Upper bound on the thermal loop factor min(|d_i|, |d_o|) of a thermal root.
///
/// d = 1 − βe^{−2πs}(1 + αv·K) vanishes at the roots of the uncoupled
/// thermal delay equation, and the mechanical coupling moves the thermal roots
/// only slightly off it (|d| ≤ 0.08 over the paper's whole Fig. 6 range,
/// where the 400 Hz resonance pushes the anti-phase root hardest), while a
/// mechanical root sits where the delay loop is far from unity gain
/// (|d| ≥ 1.1 there). 1 separates the two by an order of magnitude each way.
pub const THERMAL_LOOP_BOUND: f64 = 1.0;

/// The branch of each root of one strip, in the order given.
///
/// Criterion: the (at most two) roots with the smallest thermal loop factor
/// min(|d_i|, |d_o|), provided it is below [`THERMAL_LOOP_BOUND`], are the
/// thermal pair; every other root is mechanical. Of a thermal pair, the root
/// whose u_o is further from u_i in phase is anti-phase and the other
/// in-phase; a lone thermal root is anti-phase when |∠(u_o/u_i)| > 90°.
pub fn classify(matrix: &CharacteristicMatrix, roots: &[Complex64], modes: &[ComplexMode]) -> Vec<Branch> {
    let score = |s: Complex64| {
        let (di, d_o) = matrix.thermal_loop_factors(s);
        di.norm().min(d_o.norm())
    };
    let mut thermal: Vec<(usize, f64)> = roots
        .iter()
        .enumerate()
        .map(|(i, &s)| (i, score(s)))
        .filter(|&(_, d)| d < THERMAL_LOOP_BOUND)
        .collect();
    thermal.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
    thermal.truncate(2);
    let mut branches = vec![Branch::Mechanical; roots.len()];
    let opposition = |i: usize| modes[i].u_phase_deg().abs();
    match thermal.as_slice() {
        [(i, _)] => {
            branches[*i] = if opposition(*i) > 90.0 { Branch::AntiPhase } else { Branch::InPhase };
        }
        [(i, _), (j, _)] => {
            let (anti, inphase) = if opposition(*i) >= opposition(*j) { (*i, *j) } else { (*j, *i) };
            branches[anti] = Branch::AntiPhase;
            branches[inphase] = Branch::InPhase;
        }
        _ => {}
    }
    branches
}
