//! Null vectors of the 5×5 characteristic matrix by complete pivoting.
//!
//! faer's SVD gives the same vector (the tests compare them) but costs ~50×
//! more on a 5×5, and a sweep classifies the roots of every cell.

use num_complex::Complex64;

use crate::matrix::DIM;

/// A dense 5×5 complex matrix, row-major.
pub type Dense = [[Complex64; DIM]; DIM];

/// |re| + |im|: a cheap norm, within √2 of the modulus.
#[inline(always)]
fn norm1(z: Complex64) -> f64 {
    z.re.abs() + z.im.abs()
}

/// A null vector of A by Gaussian elimination with complete pivoting
/// (Golub & Van Loan, *Matrix Computations*, 4th ed., Alg. 3.4.3) after row equilibration: the last pivot is
/// the one that vanishes at a root; the free unknown is set to 1 and the
/// others follow by back substitution. Also returns |last pivot|/|first
/// pivot|, ~1e-16 at a well-resolved root. Destroys `a`.
pub(crate) fn null_vector(a: &mut Dense) -> ([Complex64; DIM], f64) {
    for row in a.iter_mut() {
        let norm = row.iter().map(|&z| norm1(z)).fold(0.0, f64::max);
        if norm > 0.0 && norm.is_finite() {
            let inv = 1.0 / norm;
            row.iter_mut().for_each(|z| *z *= inv);
        }
    }
    let mut columns: [usize; DIM] = std::array::from_fn(|j| j);
    for k in 0..DIM {
        let (mut pr, mut pc, mut best) = (k, k, -1.0);
        for (i, row) in a.iter().enumerate().skip(k) {
            for (j, &z) in row.iter().enumerate().skip(k) {
                let candidate = norm1(z);
                if candidate > best {
                    (pr, pc, best) = (i, j, candidate);
                }
            }
        }
        a.swap(k, pr);
        for row in a.iter_mut() {
            row.swap(k, pc);
        }
        columns.swap(k, pc);
        if best == 0.0 {
            break;
        }
        let pivot_inv = a[k][k].inv();
        for i in k + 1..DIM {
            let factor = a[i][k] * pivot_inv;
            for j in k + 1..DIM {
                let akj = a[k][j];
                a[i][j] -= factor * akj;
            }
            a[i][k] = Complex64::default();
        }
    }
    let first = a[0][0].norm();
    let last = DIM - 1;
    let ratio = if first > 0.0 { a[last][last].norm() / first } else { 0.0 };
    // Solve U y = 0 with y_last = 1, treating u_last,last as zero.
    let mut y = [Complex64::default(); DIM];
    y[last] = Complex64::new(1.0, 0.0);
    for i in (0..last).rev() {
        let mut sum = Complex64::default();
        for j in i + 1..DIM {
            sum += a[i][j] * y[j];
        }
        y[i] = if a[i][i] == Complex64::default() { Complex64::default() } else { -sum / a[i][i] };
    }
    let mut x = [Complex64::default(); DIM];
    for (k, &column) in columns.iter().enumerate() {
        x[column] = y[k];
    }
    (x, ratio)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn null_vector_of_a_rank_deficient_matrix() {
        // Rows are combinations of two vectors; (1, −1, 0, 0, 0)-type nullity.
        let u = [1.0, 2.0, -1.0, 0.5, 3.0].map(|x| Complex64::new(x, 0.3 * x));
        let v = [0.0, 1.0, 4.0, -2.0, 1.0].map(|x| Complex64::new(-0.2 * x, x));
        let mut a: Dense = std::array::from_fn(|i| {
            let (ci, di) = (i as f64 + 1.0, 2.0 - i as f64);
            std::array::from_fn(|j| u[j] * ci + v[j] * di)
        });
        let original = a;
        let (x, _) = null_vector(&mut a);
        let norm: f64 = x.iter().map(|z| z.norm()).sum();
        assert!(norm > 0.5);
        for row in &original {
            let r: Complex64 = row.iter().zip(&x).map(|(a, b)| a * b).sum();
            assert!(r.norm() < 1e-12 * norm, "{r}");
        }
    }
}
