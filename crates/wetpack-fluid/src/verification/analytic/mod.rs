//! Exact solutions that the verification cases are measured against.

pub mod complex;
pub mod faddeeva;
pub mod finger;
pub mod plate_wave;
pub mod prosperetti;

/// Solves `m x = rhs` in place (`m` row-major, n x n) by Gaussian elimination with partial
/// pivoting; None when `m` is singular.
pub(crate) fn solve_dense(m: &mut [f64], rhs: &mut [f64]) -> Option<()> {
    let n = rhs.len();
    for col in 0..n {
        let piv = (col..n).max_by(|&a, &b| m[a * n + col].abs().total_cmp(&m[b * n + col].abs()))?;
        if m[piv * n + col] == 0.0 || !m[piv * n + col].is_finite() {
            return None;
        }
        if piv != col {
            for k in 0..n {
                m.swap(col * n + k, piv * n + k);
            }
            rhs.swap(col, piv);
        }
        for row in col + 1..n {
            let f = m[row * n + col] / m[col * n + col];
            for k in col..n {
                m[row * n + k] -= f * m[col * n + k];
            }
            rhs[row] -= f * rhs[col];
        }
    }
    for row in (0..n).rev() {
        let mut v = rhs[row];
        for k in row + 1..n {
            v -= m[row * n + k] * rhs[k];
        }
        rhs[row] = v / m[row * n + row];
    }
    Some(())
}
