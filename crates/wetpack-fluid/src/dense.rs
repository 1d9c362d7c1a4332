//! Small dense linear systems: Gaussian elimination with partial pivoting.

/// Solves `m x = rhs` in place (`m` row-major, n x n with `n = rhs.len()`; the solution
/// replaces `rhs`). None when a pivot is not finite or at most `singular` times the largest
/// diagonal entry of `m` in magnitude (0: only an exactly zero pivot).
pub fn solve(m: &mut [f64], rhs: &mut [f64], singular: f64) -> Option<()> {
    let n = rhs.len();
    assert_eq!(m.len(), n * n, "a {n} x {n} matrix");
    let scale = (0..n).map(|i| m[i * n + i].abs()).fold(0.0, f64::max);
    for col in 0..n {
        let piv = (col..n).max_by(|&a, &b| m[a * n + col].abs().total_cmp(&m[b * n + col].abs()))?;
        let p = m[piv * n + col];
        if !p.is_finite() || p.abs() <= singular * scale {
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A system that needs a row swap is solved exactly; a singular one is refused.
    #[test]
    fn solves_with_pivoting_and_refuses_singular_systems() {
        let mut m = [0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 2.0, 0.0, 3.0];
        let mut rhs = [7.0, 3.0, 11.0];
        solve(&mut m, &mut rhs, 1e-10).expect("regular");
        for (x, e) in rhs.iter().zip([1.0, 2.0, 3.0]) {
            assert!((x - e).abs() < 1e-14, "{rhs:?}");
        }
        let mut m = [1.0, 2.0, 2.0, 4.0];
        assert!(solve(&mut m, &mut [1.0, 2.0], 1e-10).is_none());
    }
}
