//! Piecewise-linear interface calculation: volume under a plane in a box, and its inverse.
//!
//! In the unit cube with normal `m` (m_i >= 0, m_1 + m_2 + m_3 = 1), the volume of
//! `{x : m . x <= alpha}` is (Scardovelli & Zaleski 2000, with m1 <= m2 <= m3, m12 = m1 + m2,
//! for alpha <= 1/2 and V(1 - alpha) = 1 - V(alpha)):
//!
//! ```text
//! alpha < m1                : alpha^3 / (6 m1 m2 m3)
//! alpha < m2                : alpha (alpha - m1) / (2 m2 m3) + m1^2 / (6 m2 m3)
//! alpha < min(m12, m3)      : [alpha^2 (3 m12 - alpha) + m1^2 (m1 - 3 alpha) + m2^2 (m2 - 3 alpha)] / (6 m1 m2 m3)
//! m3 < m12 (alpha >= m3)    : [alpha^2 (3 - 2 alpha) + sum_i m_i^2 (m_i - 3 alpha)] / (6 m1 m2 m3)
//! otherwise (alpha >= m12)  : (2 alpha - m12) / (2 m3)
//! ```
//! The branch order never divides by a zero component, so 2D (m1 = 0) and axis-aligned planes
//! are exact. The inverse is found by safeguarded bisection to round-off.

/// Volume fraction of the unit cube below `m . x = alpha`, `m` non-negative with unit L1 norm.
pub fn cube_volume(m: [f64; 3], alpha: f64) -> f64 {
    if alpha <= 0.0 {
        return 0.0;
    }
    if alpha >= 1.0 {
        return 1.0;
    }
    Pieces::new(m).volume(alpha)
}

/// A normal's components in increasing order and the constants of the volume's pieces, built
/// once for the many volumes of one inverse.
struct Pieces {
    m1: f64,
    m2: f64,
    m3: f64,
    m12: f64,
    /// `min(m12, m3)`: where the third piece ends.
    end3: f64,
    /// `m_i^2`.
    sq: [f64; 3],
    /// `6 m1 m2 m3`, `2 m2 m3`, `m1^2 / (6 m2 m3)`, `2 m3`.
    d123: f64,
    d23: f64,
    v1: f64,
    d3: f64,
}

impl Pieces {
    fn new(m: [f64; 3]) -> Self {
        // The components in increasing order (a three-element sorting network).
        let order = |a: f64, b: f64| if b < a { (b, a) } else { (a, b) };
        let (lo, hi) = order(m[0], m[1]);
        let (mid, m3) = order(hi, m[2]);
        let (mut m1, mut m2) = order(lo, mid);
        // Components below 1e-9 of the largest are dropped (their effect on the volume is
        // below 1e-9; the 1/m1 formulas would lose digits to cancellation).
        if m1 < 1e-9 * m3 {
            m1 = 0.0;
        }
        if m2 < 1e-9 * m3 {
            m2 = 0.0;
        }
        let m12 = m1 + m2;
        Pieces {
            m1,
            m2,
            m3,
            m12,
            end3: m12.min(m3),
            sq: [m1 * m1, m2 * m2, m3 * m3],
            d123: 6.0 * m1 * m2 * m3,
            d23: 2.0 * m2 * m3,
            v1: m1 * m1 / (6.0 * m2 * m3),
            d3: 2.0 * m3,
        }
    }

    /// The volume below `alpha` in (0, 1).
    fn volume(&self, alpha: f64) -> f64 {
        if alpha > 0.5 {
            return 1.0 - self.lower(1.0 - alpha);
        }
        self.lower(alpha)
    }

    /// The volume below `alpha` in (0, 1/2], piece by piece (module doc).
    fn lower(&self, alpha: f64) -> f64 {
        let Pieces { m1, m2, m3, m12, sq, .. } = *self;
        if alpha <= 0.0 {
            0.0
        } else if alpha < m1 {
            alpha * alpha * alpha / self.d123
        } else if alpha < m2 {
            alpha * (alpha - m1) / self.d23 + self.v1
        } else if alpha < self.end3 {
            (alpha * alpha * (3.0 * m12 - alpha) + sq[0] * (m1 - 3.0 * alpha) + sq[1] * (m2 - 3.0 * alpha)) / self.d123
        } else if m3 < m12 {
            (alpha * alpha * (3.0 - 2.0 * alpha)
                + sq[0] * (m1 - 3.0 * alpha)
                + sq[1] * (m2 - 3.0 * alpha)
                + sq[2] * (m3 - 3.0 * alpha))
                / self.d123
        } else {
            (2.0 * alpha - m12) / self.d3
        }
    }
}

/// The `alpha` for which [`cube_volume`]`(m, alpha) = c`.
pub fn cube_alpha(m: [f64; 3], c: f64) -> f64 {
    if c <= 0.0 {
        return 0.0;
    }
    if c >= 1.0 {
        return 1.0;
    }
    let pieces = Pieces::new(m);
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if pieces.volume(mid) < c {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo < 1e-15 {
            break;
        }
    }
    0.5 * (lo + hi)
}

/// A cut cell's interface: phase 1 is `{x : n . x <= alpha}` in cell coordinates `x in
/// [0, 1]^3` (n of unit L1 norm, any signs).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Plane {
    /// Normal pointing out of phase 1 (L1-normalised).
    pub n: [f64; 3],
    /// Plane constant.
    pub alpha: f64,
}

impl Plane {
    /// The plane with normal `n` (any length, not zero) holding volume fraction `c`.
    pub fn from_fraction(n: [f64; 3], c: f64) -> Self {
        let s = n[0].abs() + n[1].abs() + n[2].abs();
        let n = [n[0] / s, n[1] / s, n[2] / s];
        // Reflect to non-negative components: x_i -> 1 - x_i shifts alpha by -n_i.
        let m = [n[0].abs(), n[1].abs(), n[2].abs()];
        let a = cube_alpha(m, c);
        let shift: f64 = n.iter().filter(|&&v| v < 0.0).sum();
        Plane { n, alpha: a + shift }
    }

    /// Volume of phase 1 in the sub-box `lo + [0, w]` of the cell (cell units), as a fraction of
    /// the whole cell.
    pub fn volume_in(&self, lo: [f64; 3], w: [f64; 3]) -> f64 {
        let mut a = self.alpha - (self.n[0] * lo[0] + self.n[1] * lo[1] + self.n[2] * lo[2]);
        let mut m = [0.0; 3];
        for i in 0..3 {
            let ci = self.n[i] * w[i];
            if ci < 0.0 {
                a -= ci;
            }
            m[i] = ci.abs();
        }
        let s = m[0] + m[1] + m[2];
        let vol = w[0] * w[1] * w[2];
        if s <= 0.0 {
            return if a >= 0.0 { vol } else { 0.0 };
        }
        vol * cube_volume([m[0] / s, m[1] / s, m[2] / s], a / s)
    }
}

impl Plane {
    /// Mean of the points where the plane cuts the cell's edges (cell units; in 2D the square's
    /// edges at z = 1/2): the interface segment's midpoint in 2D, its polygon's vertex centre in
    /// 3D. None when the plane misses the cell.
    pub fn interface_centre(&self, dims: usize) -> Option<[f64; 3]> {
        let (mut sum, mut count) = ([0.0; 3], 0.0);
        let fixed: &[f64] = if dims == 3 { &[0.0, 1.0] } else { &[0.5] };
        for a in 0..dims {
            if self.n[a] == 0.0 {
                continue;
            }
            let (b1, b2) = ((a + 1) % 3, (a + 2) % 3);
            for &x1 in &[0.0, 1.0] {
                for &x2 in fixed {
                    let (v1, v2) = if b1 == 2 { (x2, x1) } else { (x1, x2) };
                    let mut p = [0.0; 3];
                    p[b1] = v1;
                    p[b2] = v2;
                    let rest: f64 = (0..3).filter(|&i| i != a).map(|i| self.n[i] * p[i]).sum();
                    let x = (self.alpha - rest) / self.n[a];
                    if (0.0..=1.0).contains(&x) {
                        p[a] = x;
                        for i in 0..3 {
                            sum[i] += p[i];
                        }
                        count += 1.0;
                    }
                }
            }
        }
        (count > 0.0).then(|| sum.map(|v| v / count))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn volumes_match_geometry() {
        // Axis-aligned plane.
        assert!((cube_volume([0.0, 0.0, 1.0], 0.3) - 0.3).abs() < 1e-15);
        // 2D diagonal: x + y <= alpha (m = 1/2, 1/2): triangle alpha^2 ... in L1 units.
        let v = cube_volume([0.5, 0.5, 0.0], 0.25);
        assert!((v - 0.125).abs() < 1e-15, "{v}");
        // 3D corner tetrahedron: x + y + z <= a (L1 m = 1/3 each, alpha = a/3): a^3/6.
        let v = cube_volume([1.0 / 3.0; 3], 0.5 / 3.0);
        assert!((v - 0.125 / 6.0).abs() < 1e-14, "{v}");
        // Symmetry and monotonicity.
        for m in [[0.2, 0.3, 0.5], [0.0, 0.4, 0.6], [0.1, 0.1, 0.8], [0.45, 0.1, 0.45]] {
            let mut prev = 0.0;
            for k in 0..=100 {
                let a = k as f64 / 100.0;
                let v = cube_volume(m, a);
                assert!(v >= prev - 1e-15 && (0.0..=1.0).contains(&v));
                assert!((v + cube_volume(m, 1.0 - a) - 1.0).abs() < 1e-14);
                prev = v;
            }
        }
    }

    #[test]
    fn interface_centres() {
        // 2D: x + y = 1 (L1 n = (1/2, 1/2), alpha 1/2) cuts the square's diagonal: midpoint (1/2, 1/2).
        let p = Plane { n: [0.5, 0.5, 0.0], alpha: 0.5 };
        let q = p.interface_centre(2).unwrap();
        assert!((q[0] - 0.5).abs() < 1e-15 && (q[1] - 0.5).abs() < 1e-15 && q[2] == 0.5);
        // 3D: z = 0.3 -> the square's centre at height 0.3.
        let p = Plane { n: [0.0, 0.0, 1.0], alpha: 0.3 };
        let q = p.interface_centre(3).unwrap();
        assert!((q[0] - 0.5).abs() < 1e-15 && (q[1] - 0.5).abs() < 1e-15 && (q[2] - 0.3).abs() < 1e-15);
        assert!(Plane { n: [0.0, 0.0, 1.0], alpha: 1.5 }.interface_centre(3).is_none());
    }

    #[test]
    fn inverse_and_sub_boxes() {
        for n in [[0.3, -0.7, 0.0], [-0.2, -0.5, 0.3], [1.0, 0.0, 0.0], [0.1, 0.2, -0.7]] {
            for c in [0.0, 1e-9, 0.1, 0.5, 0.77, 1.0 - 1e-9, 1.0] {
                let p = Plane::from_fraction(n, c);
                let v = p.volume_in([0.0; 3], [1.0; 3]);
                assert!((v - c).abs() < 1e-12, "n {n:?} c {c} v {v}");
                // The two halves of the cell add up.
                let a = p.volume_in([0.0; 3], [0.37, 1.0, 1.0]);
                let b = p.volume_in([0.37, 0.0, 0.0], [0.63, 1.0, 1.0]);
                assert!((a + b - c).abs() < 1e-12);
            }
        }
    }
}
