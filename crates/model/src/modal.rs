use faer::{Mat, Side};

use crate::MechanicalParams;

/// One undamped natural mode of the mechanical part alone (u = 0; Table 3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NaturalMode {
    /// Natural frequency, Hz.
    pub frequency_hz: f64,
    /// Mode shape (x1, x2, x3), dimensionless, normalised so that x1 = 1.
    /// Should x1 vanish in a mode (|x1| < 1e-9 of the largest component),
    /// the shape is normalised so that its largest component is 1 instead.
    pub shape: [f64; 3],
}

/// Undamped natural modes of Eqs. (10)–(12) with u_i = u_o = 0 and all
/// damping removed, sorted by frequency (Table 3 of the paper).
///
/// Solves K φ = ω² M φ as the symmetric problem M^{-1/2} K M^{-1/2} ψ = ω² ψ
/// with faer's self-adjoint eigensolver. The parameters must be valid
/// ([`MechanicalParams::validate`]); then M and K are symmetric positive
/// definite and every frequency is real and positive.
pub fn natural_modes(p: &MechanicalParams) -> Vec<NaturalMode> {
    let stiffness =
        [[p.k1 + p.ki + p.k2, -p.k2, -p.ki], [-p.k2, p.ko + p.k2, -p.ko], [-p.ki, -p.ko, p.k3 + p.ki + p.ko]];
    let mass = [p.m1, p.m2, p.m3];
    let scaled = Mat::<f64>::from_fn(3, 3, |i, j| stiffness[i][j] / (mass[i] * mass[j]).sqrt());
    let eigen = scaled.self_adjoint_eigen(Side::Lower).expect("the symmetric 3x3 eigenproblem converges");
    let vectors = eigen.U();
    let values = eigen.S().column_vector();
    let mut modes: Vec<NaturalMode> = (0..3)
        .map(|k| {
            let omega_squared = values[k].max(0.0);
            let shape: [f64; 3] = std::array::from_fn(|i| vectors[(i, k)] / mass[i].sqrt());
            NaturalMode {
                frequency_hz: omega_squared.sqrt() / (2.0 * std::f64::consts::PI),
                shape: normalise(shape),
            }
        })
        .collect();
    modes.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    modes
}

fn normalise(shape: [f64; 3]) -> [f64; 3] {
    let largest = shape.iter().copied().fold(0.0_f64, |m, x| if x.abs() > m.abs() { x } else { m });
    let reference = if shape[0].abs() > 1e-9 * largest.abs() { shape[0] } else { largest };
    shape.map(|x| x / reference)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Table 3 of the paper: 273 Hz (1, 0.9495, 0.5822) and
    /// 400 Hz (1, 0.8620, −0.07); the third mode lies near 2.3 kHz (docs/model.md §5.2).
    #[test]
    fn table_3_natural_modes() {
        let modes = natural_modes(&MechanicalParams::paper());
        assert_eq!(modes.len(), 3);
        assert!((modes[0].frequency_hz - 273.0).abs() < 1.0, "{:?}", modes[0]);
        assert!((modes[1].frequency_hz - 400.0).abs() < 1.0, "{:?}", modes[1]);
        assert!((modes[2].frequency_hz - 2300.0).abs() < 50.0, "{:?}", modes[2]);
        let expect = [[1.0, 0.9495, 0.5822], [1.0, 0.8620, -0.070]];
        for (mode, shape) in modes.iter().zip(expect) {
            for (got, want) in mode.shape.iter().zip(shape) {
                assert!((got - want).abs() < 1e-3, "{:?} vs {shape:?}", mode.shape);
            }
        }
    }

    #[test]
    fn asymmetric_pads_shift_the_modes() {
        let mut p = MechanicalParams::paper();
        p.ko = 3.0e6;
        let modes = natural_modes(&p);
        let paper = natural_modes(&MechanicalParams::paper());
        assert!(modes[1].frequency_hz < paper[1].frequency_hz - 5.0);
        // Rayleigh quotient of each mode reproduces its frequency.
        for mode in &modes {
            let x = mode.shape;
            let kx = [
                (p.k1 + p.ki + p.k2) * x[0] - p.k2 * x[1] - p.ki * x[2],
                -p.k2 * x[0] + (p.ko + p.k2) * x[1] - p.ko * x[2],
                -p.ki * x[0] - p.ko * x[1] + (p.k3 + p.ki + p.ko) * x[2],
            ];
            let xkx: f64 = x.iter().zip(kx).map(|(a, b)| a * b).sum();
            let xmx = p.m1 * x[0] * x[0] + p.m2 * x[1] * x[1] + p.m3 * x[2] * x[2];
            let f = (xkx / xmx).sqrt() / (2.0 * std::f64::consts::PI);
            assert!((f - mode.frequency_hz).abs() < 1e-6 * f);
        }
    }
}
