//! Ghost colour at the box faces, with the contact angle (paper eq. 11).
//!
//! Periodic faces wrap. Every other face first mirrors the colour into its ghost layers
//! (`c[-m] = c[m - 1]`: a symmetry plane, and a 90 degree angle at a wall). At a wall with a
//! contact angle theta (measured through phase 1), each ghost cell then takes the volume of
//! phase 1 that the interface of the nearest interfacial boundary cell S (itself, or a
//! tangential neighbour) cuts from it when that interface is turned to meet the wall at theta:
//! the plane through S holding S's colour, with the normal (out of phase 1)
//!
//! ```text
//! n = n_w cos(theta) + t_w sin(theta),
//! ```
//! n_w the wall normal into the fluid and t_w the unit tangential part of S's own MYC normal.
//! Normals, heights and curvature near the wall then see the contact angle.

use super::normal::myc_normal;
use super::plic::Plane;
use crate::boundary::extend_cells;
use crate::domain::FlowDomain;
use crate::tension::heights::interfacial;
use wetpack_grid::{BoundaryKind, Face};

/// The contact angles of the box walls and the scratch of the ghost fill.
#[derive(Debug, Clone, Default)]
pub struct ColourGhosts {
    /// Contact angle of each box face (radians, `Face::ALL` order); None: 90 degrees (mirror).
    pub angle: [Option<f64>; 6],
    updates: Vec<(usize, f64)>,
}

impl ColourGhosts {
    /// Ghost fill with these wall angles (radians).
    pub fn new(angle: [Option<f64>; 6]) -> Self {
        ColourGhosts { angle, updates: Vec::new() }
    }

    /// Fill the ghost colour of every box face.
    pub fn fill(&mut self, dom: &FlowDomain, c: &mut [f64]) {
        fill_colour_ghosts(dom, &self.angle, c, &mut self.updates);
    }
}

/// How far along the wall (cells) a ghost cell looks for the interfacial boundary cell whose
/// interface it extends.
const REACH: isize = 3;

/// Fill the ghost colour of every box face; `angle[face]` (radians, Face::ALL order) is the
/// contact angle of a wall, None for 90 degrees (mirror); `updates` is scratch.
pub fn fill_colour_ghosts(dom: &FlowDomain, angle: &[Option<f64>; 6], c: &mut [f64], updates: &mut Vec<(usize, f64)>) {
    extend_cells(dom, c, true);
    let g = dom.block.ghost.map(|v| v as isize);
    for (fi, face) in Face::ALL.iter().enumerate() {
        let a = face.axis();
        let Some(theta) = angle[fi] else { continue };
        if dom.bc.get(*face) != BoundaryKind::Wall || g[a] == 0 {
            continue;
        }
        contact_ghosts(dom, a, fi % 2 == 1, theta, c, updates);
    }
}

/// Contact-angle ghosts of the wall normal to `a` at the low (`high` false) or high end.
fn contact_ghosts(dom: &FlowDomain, a: usize, high: bool, theta: f64, c: &mut [f64], updates: &mut Vec<(usize, f64)>) {
    let b = &dom.block;
    let dims = dom.dims;
    let s = b.stride();
    let g = b.ghost[a] as isize;
    let n = b.n.map(|v| v as isize);
    let (t1, t2) = match a {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    };
    let layer0 = if high { n[a] - 1 } else { 0 };
    let outward = if high { 1 } else { -1 };
    let mut nw = [0.0; 3];
    nw[a] = -(outward as f64);
    let (cos_t, sin_t) = (theta.cos(), theta.sin());
    let r2: std::ops::RangeInclusive<isize> = if dims == 3 { -REACH..=REACH } else { 0..=0 };
    updates.clear();
    for q in 0..n[t2] {
        for p in 0..n[t1] {
            let mut ijk = [0isize; 3];
            ijk[a] = layer0;
            ijk[t1] = p;
            ijk[t2] = q;
            // Nearest interfacial boundary cell: itself, then face neighbours, then diagonals.
            let mut best: Option<([isize; 3], isize)> = None;
            for dq in r2.clone() {
                for dp in -REACH..=REACH {
                    let mut o = ijk;
                    o[t1] += dp;
                    o[t2] += dq;
                    if o[t1] < 0 || o[t1] >= n[t1] || o[t2] < 0 || o[t2] >= n[t2] {
                        continue;
                    }
                    let dist = dp * dp + dq * dq;
                    if interfacial(c[b.idx(o[0], o[1], o[2])]) && best.is_none_or(|(_, d)| dist < d) {
                        best = Some((o, dist));
                    }
                }
            }
            let Some((src, _)) = best else { continue };
            let sid = b.idx(src[0], src[1], src[2]);
            let m = myc_normal(c, sid, s, dims);
            let along = m[a] * nw[a];
            let mut t = m;
            t[a] -= along * nw[a];
            let tl = (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt();
            if tl == 0.0 {
                continue;
            }
            let nc = [0, 1, 2].map(|i| nw[i] * cos_t + t[i] / tl * sin_t);
            let plane = Plane::from_fraction(nc, c[sid]);
            for layer in 1..=g {
                let mut gi = ijk;
                gi[a] = layer0 + outward * layer;
                let off = [0, 1, 2].map(|i| (gi[i] - src[i]) as f64);
                updates.push((b.idx(gi[0], gi[1], gi[2]), plane.volume_in(off, [1.0; 3])));
            }
        }
    }
    for &(id, v) in updates.iter() {
        c[id] = v;
    }
}
