//! The Runge–Kutta–Gill method: classical fourth order with Gill's
//! coefficients.
//!
//! Reference: S. Gill, "A process for the step-by-step integration of
//! differential equations in an automatic digital computing machine",
//! Proc. Cambridge Philos. Soc. 47 (1951) 96–108; tableau as in Hairer,
//! Nørsett & Wanner, *Solving Ordinary Differential Equations I*, 2nd ed.,
//! Springer 1993, §II.1 (Table 1.2, "Gill's method"). With r = √2:
//!
//! ```text
//!   0   |
//!  1/2  |  1/2
//!  1/2  | (r−1)/2   (2−r)/2
//!   1   |   0        −r/2     (2+r)/2
//! ------+--------------------------------------
//!       |  1/6     (2−r)/6   (2+r)/6    1/6
//! ```
//!
//! Gill chose these coefficients so that the method can be run in a
//! memory-saving register form that also cancels part of the round-off; the
//! tableau form used here is the same method in exact arithmetic (the
//! round-off of double precision is far below every other error of the
//! simulation).

use std::f64::consts::SQRT_2;

/// Nodes c_j: the stages are evaluated at t + c_j·h.
pub const C: [f64; 4] = [0.0, 0.5, 0.5, 1.0];

/// Coupling coefficients a_jk (row j = stage, k < j), Gill (1951).
pub const A: [[f64; 3]; 4] = [
    [0.0, 0.0, 0.0],
    [0.5, 0.0, 0.0],
    [(SQRT_2 - 1.0) / 2.0, (2.0 - SQRT_2) / 2.0, 0.0],
    [0.0, -SQRT_2 / 2.0, (2.0 + SQRT_2) / 2.0],
];

/// Weights b_j of the stages in the step.
pub const B: [f64; 4] = [1.0 / 6.0, (2.0 - SQRT_2) / 6.0, (2.0 + SQRT_2) / 6.0, 1.0 / 6.0];

#[cfg(test)]
mod tests {
    use super::*;

    /// The eight order conditions of a fourth-order explicit Runge–Kutta
    /// method (Hairer, Nørsett & Wanner, §II.1, Table 1.1), and row sums
    /// equal to the nodes.
    #[test]
    fn gill_tableau_has_order_four() {
        for j in 0..4 {
            let row: f64 = A[j].iter().sum();
            assert!((row - C[j]).abs() < 1e-15, "row {j}");
        }
        let ac = |j: usize| (0..j).map(|k| A[j][k] * C[k]).sum::<f64>();
        let aac = |j: usize| (0..j).map(|k| A[j][k] * ac(k)).sum::<f64>();
        let acc = |j: usize| (0..j).map(|k| A[j][k] * C[k] * C[k]).sum::<f64>();
        let sum = |f: &dyn Fn(usize) -> f64| (0..4).map(|j| B[j] * f(j)).sum::<f64>();
        let conditions = [
            (sum(&|_| 1.0), 1.0),
            (sum(&|j| C[j]), 1.0 / 2.0),
            (sum(&|j| C[j] * C[j]), 1.0 / 3.0),
            (sum(&ac), 1.0 / 6.0),
            (sum(&|j| C[j].powi(3)), 1.0 / 4.0),
            (sum(&|j| C[j] * ac(j)), 1.0 / 8.0),
            (sum(&acc), 1.0 / 12.0),
            (sum(&aac), 1.0 / 24.0),
        ];
        for (k, (got, want)) in conditions.into_iter().enumerate() {
            assert!((got - want).abs() < 1e-15, "condition {k}: {got} vs {want}");
        }
        // Gill's, not the classical tableau: a32 = 1 − 1/√2.
        assert!((A[2][1] - (1.0 - 1.0 / SQRT_2)).abs() < 1e-15);
    }
}
