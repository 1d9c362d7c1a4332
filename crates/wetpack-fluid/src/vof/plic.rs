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
//! are exact.
//!
//! The inverse (docs/method.md section 2, step 1) picks the piece from the volumes at the
//! break points m1, m2, min(m12, m3), then solves it: the first piece by a cube root, the
//! second as a quadratic, `alpha = m1 / 2 + sqrt(2 m2 m3 c - m1^2 / 12)`, the last as a line,
//! and the two cubic pieces by Newton's method started at the secant of the piece, kept inside
//! the piece by bisection, to round-off.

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

/// The `alpha` for which [`cube_volume`]`(m, alpha) = c` (module doc: the piece's closed form
/// or its safeguarded Newton root).
pub fn cube_alpha(m: [f64; 3], c: f64) -> f64 {
    if c <= 0.0 {
        return 0.0;
    }
    if c >= 1.0 {
        return 1.0;
    }
    let pieces = Pieces::new(m);
    // V(1 - alpha) = 1 - V(alpha): solve the lower half.
    if c > 0.5 {
        return 1.0 - pieces.lower_alpha(1.0 - c);
    }
    pieces.lower_alpha(c)
}

impl Pieces {
    /// The slope dV/dalpha of [`Pieces::lower`] (the plane's cross-section) in the piece that
    /// holds `alpha`.
    fn slope(&self, alpha: f64) -> f64 {
        let Pieces { m1, m2, m3, m12, sq, .. } = *self;
        if alpha < m1 {
            3.0 * alpha * alpha / self.d123
        } else if alpha < m2 {
            (2.0 * alpha - m1) / self.d23
        } else if alpha < self.end3 {
            3.0 * (2.0 * m12 * alpha - alpha * alpha - sq[0] - sq[1]) / self.d123
        } else if m3 < m12 {
            3.0 * (2.0 * alpha - 2.0 * alpha * alpha - sq[0] - sq[1] - sq[2]) / self.d123
        } else {
            1.0 / m3
        }
    }

    /// The `alpha` in (0, 1/2] below which the volume is `c` in (0, 1/2].
    fn lower_alpha(&self, c: f64) -> f64 {
        let Pieces { m1, m2, m3, m12, .. } = *self;
        // First piece: V = alpha^3 / (6 m1 m2 m3).
        if m1 > 0.0 && c < self.v1 {
            return (self.d123 * c).cbrt();
        }
        // Second piece: a quadratic (v1 is 0 where m1 is).
        let v2 = if m2 > 0.0 { (m2 - m1) / self.d3 + self.v1 } else { 0.0 };
        if m2 > 0.0 && c < v2 {
            return 0.5 * m1 + (self.d23 * c - m1 * m1 / 12.0).max(0.0).sqrt();
        }
        // Third piece (empty unless m1 > 0), then the fourth (only where m3 < m12): cubics.
        let v3 = if self.end3 > m2 { self.lower(self.end3) } else { v2 };
        if self.end3 > m2 && c < v3 {
            return self.newton(c, [m2, self.end3], [v2, v3]);
        }
        if m3 < m12 {
            return self.newton(c, [m3, 0.5], [v3, 0.5]);
        }
        // Last piece: V = (2 alpha - m12) / (2 m3).
        (m3 * c + 0.5 * m12).min(0.5)
    }

    /// The root of `lower(alpha) = c` in the piece `[a0, a1]` (volumes `v`), where `lower` is
    /// one smooth increasing cubic: Newton from the secant, bisection where a step leaves the
    /// bracket.
    fn newton(&self, c: f64, [mut lo, mut hi]: [f64; 2], v: [f64; 2]) -> f64 {
        let mut a = if v[1] > v[0] { lo + (hi - lo) * (c - v[0]) / (v[1] - v[0]) } else { 0.5 * (lo + hi) };
        for _ in 0..50 {
            let r = self.lower(a) - c;
            if r == 0.0 {
                return a;
            }
            if r < 0.0 {
                lo = a;
            } else {
                hi = a;
            }
            let d = self.slope(a);
            let next = if d > 0.0 { a - r / d } else { f64::NAN };
            let next = if next >= lo && next <= hi { next } else { 0.5 * (lo + hi) };
            let done = (next - a).abs() <= 4.0 * f64::EPSILON * a || hi - lo < 1e-15;
            a = next;
            if done {
                break;
            }
        }
        a
    }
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

    /// The inverse by plain bisection on the volume, to round-off.
    fn bisected_alpha(m: [f64; 3], c: f64) -> f64 {
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if cube_volume(m, mid) < c {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }

    #[test]
    fn closed_form_inverse_matches_bisection_in_every_piece() {
        // Normals of every kind (scaled to unit L1 norm below): 1D, 2D, 3D with m3 below and
        // above m1 + m2, near-degenerate components, and pseudo-random ones; fractions in every
        // piece, near 0, 1/2 and 1.
        let mut normals = vec![
            [0.0, 0.0, 1.0],
            [0.0, 0.3, 0.7],
            [0.0, 0.5, 0.5],
            [1.0 / 3.0; 3],
            [0.2, 0.3, 0.5],
            [0.1, 0.1, 0.8],
            [0.45, 0.1, 0.45],
            [1e-8, 0.3, 0.7],
            [1e-7, 1e-7, 1.0 - 2e-7],
            [0.25, 0.25, 0.5],
        ];
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..300 {
            normals.push([next(), next(), next()]);
        }
        for m in normals {
            let s: f64 = m.iter().sum();
            let m = m.map(|x| x / s);
            for k in 0..=400 {
                let c = match k {
                    0 => 1e-12,
                    400 => 1.0 - 1e-12,
                    _ => k as f64 / 400.0,
                };
                let a = cube_alpha(m, c);
                let b = bisected_alpha(m, c);
                // Near c = 0 and 1 alpha is ill-conditioned (d alpha / dc grows without
                // bound): the volumes' round-off of 1e-16 is allowed its image in alpha.
                let p = Pieces::new(m);
                let x = if b > 0.5 { 1.0 - b } else { b };
                let conditioning = 1e-16 / p.slope(x).max(1e-300);
                let tol = 1e-13 + conditioning;
                assert!((a - b).abs() < tol, "m {m:?} c {c}: closed form {a}, bisection {b}");
                assert!((cube_volume(m, a) - c).abs() < 1e-13, "m {m:?} c {c}: volume {}", cube_volume(m, a));
            }
        }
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
