//! Parabola fit: the last level of the curvature cascade, for interfacial cells where no height
//! function is valid (Popinet 2009, section 4.2).
//!
//! Points on the interface around the cell are gathered first from the valid column heights
//! of the 3 x 3 (x 3) neighbourhood along every axis ("mixed heights"); when they are too few to
//! fit, from the PLIC interface centres of the interfacial neighbours. In a frame centred on the
//! cell's own interface centre, with z along the unit normal n (out of phase 1), the least-squares
//! fit
//!
//! ```text
//! 2D: z = a + b x + c x^2                      kappa = -2c / (1 + b^2)^(3/2)
//! 3D: z = a + b x + c y + d x^2 + e y^2 + f xy kappa = -[2d (1 + c^2) + 2e (1 + b^2) - 2 f b c] / (1 + b^2 + c^2)^(3/2)
//! ```
//! gives the curvature (1/cells) of phase 1.

use super::heights::{column_height, interfacial, Stencil, REACHES};
use crate::vof::normal::myc_normal;
use crate::vof::plic::Plane;

/// Most points gathered (27 cells x 3 axes for heights).
const MAX_POINTS: usize = 81;

/// Interface points near one cell, relative to its centre (cells).
struct Points {
    p: [[f64; 3]; MAX_POINTS],
    n: usize,
}

impl Points {
    fn push(&mut self, q: [f64; 3]) {
        if self.n < MAX_POINTS {
            self.p[self.n] = q;
            self.n += 1;
        }
    }
}

/// Fitted curvature (1/cells) of the interfacial cell `ijk`, None when the points do not
/// determine a parabola.
pub fn fit_curvature(c: &[f64], st: &Stencil, ijk: [isize; 3], dims: usize) -> Option<f64> {
    let id = st.at(ijk, [0; 3])?;
    let s = st.strides();
    let n = myc_normal(c, id, s, dims);
    let norm = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    if norm == 0.0 {
        return None;
    }
    let nn = n.map(|v| v / norm);
    let unknowns = if dims == 2 { 3 } else { 6 };
    let zr: std::ops::RangeInclusive<isize> = if dims == 3 { -1..=1 } else { 0..=0 };
    let mut pts = Points { p: [[0.0; 3]; MAX_POINTS], n: 0 };
    // Mixed heights.
    for d in 0..dims {
        if n[d] == 0.0 {
            continue;
        }
        let side = if n[d] > 0.0 { -1 } else { 1 };
        for dz in zr.clone() {
            for dy in -1..=1isize {
                for dx in -1..=1isize {
                    let mut off = [dx, dy, dz];
                    if off[d] != 0 {
                        continue;
                    }
                    if let Some(hgt) = column_height(c, st, ijk, off, d, side, REACHES[1]) {
                        off[d] = 0;
                        let mut q = off.map(|v| v as f64);
                        q[d] = -(side as f64) * hgt;
                        pts.push(q);
                    }
                }
            }
        }
    }
    // The cell's own interface centre, also one of the neighbours' centres below.
    let mut own = None;
    if pts.n < 2 * unknowns {
        // Interface centres of the interfacial neighbours.
        pts.n = 0;
        for dz in zr.clone() {
            for dy in -1..=1isize {
                for dx in -1..=1isize {
                    let Some(nb) = st.at(ijk, [dx, dy, dz]) else { continue };
                    if !interfacial(c[nb]) {
                        continue;
                    }
                    let m = myc_normal(c, nb, s, dims);
                    if m == [0.0; 3] {
                        continue;
                    }
                    let centre = Plane::from_fraction(m, c[nb]).interface_centre(dims);
                    if nb == id {
                        own = Some(centre);
                    }
                    if let Some(q) = centre {
                        let off = [dx, dy, dz];
                        let mut r = [0.0; 3];
                        for a in 0..3 {
                            r[a] = off[a] as f64 + q[a] - 0.5;
                        }
                        if dims == 2 {
                            r[2] = 0.0;
                        }
                        pts.push(r);
                    }
                }
            }
        }
    }
    if pts.n < unknowns {
        return None;
    }
    let own = own.unwrap_or_else(|| Plane::from_fraction(n, c[id]).interface_centre(dims))?;
    let origin = [own[0] - 0.5, own[1] - 0.5, if dims == 2 { 0.0 } else { own[2] - 0.5 }];
    // Tangents: t1 perpendicular to n in the plane (2D) or any, t2 = n x t1.
    let t1 = if dims == 2 || nn[2].abs() < 0.9 {
        let t = [-nn[1], nn[0], 0.0];
        let l = (t[0] * t[0] + t[1] * t[1]).sqrt();
        [t[0] / l, t[1] / l, 0.0]
    } else {
        let t = [0.0, -nn[2], nn[1]];
        let l = (t[1] * t[1] + t[2] * t[2]).sqrt();
        [0.0, t[1] / l, t[2] / l]
    };
    let t2 = [nn[1] * t1[2] - nn[2] * t1[1], nn[2] * t1[0] - nn[0] * t1[2], nn[0] * t1[1] - nn[1] * t1[0]];
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    // Normal equations A^T A x = A^T z.
    let (mut m, mut coef) = ([0.0; 36], [0.0; 6]);
    for q in &pts.p[..pts.n] {
        let r = [q[0] - origin[0], q[1] - origin[1], q[2] - origin[2]];
        let (x, y, z) = (dot(r, t1), dot(r, t2), dot(r, nn));
        let row: [f64; 6] = if dims == 2 { [1.0, x, x * x, 0.0, 0.0, 0.0] } else { [1.0, x, y, x * x, y * y, x * y] };
        for i in 0..unknowns {
            for j in 0..unknowns {
                m[i * unknowns + j] += row[i] * row[j];
            }
            coef[i] += row[i] * z;
        }
    }
    crate::dense::solve(&mut m[..unknowns * unknowns], &mut coef[..unknowns], 1e-10)?;
    let k = if dims == 2 {
        let (b, cc) = (coef[1], coef[2]);
        -2.0 * cc / (1.0 + b * b).powf(1.5)
    } else {
        let (b, cc, d, e, f) = (coef[1], coef[2], coef[3], coef[4], coef[5]);
        -(2.0 * d * (1.0 + cc * cc) + 2.0 * e * (1.0 + b * b) - 2.0 * f * b * cc) / (1.0 + b * b + cc * cc).powf(1.5)
    };
    k.is_finite().then_some(k)
}
