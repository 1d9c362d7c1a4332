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
//! Normals, heights and curvature near the wall then see the contact angle. Masked solid cells
//! next to the fluid are filled the same way about the solid's surface normal
//! ([`ColourGhosts::set_solid`]).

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
    /// Ghost cells behind inlet faces and the colour of the phase they inject.
    pub inlet: Vec<(usize, f64)>,
    /// Contact angle on masked solid cells.
    pub solid: Option<SolidWetting>,
    planes: Vec<Option<Plane>>,
    updates: Vec<(usize, f64)>,
}

/// A contact angle on the masked solid: the solid cells within two cells of the fluid, with the
/// unit normal of the solid surface there (pointing into the fluid).
#[derive(Debug, Clone)]
pub struct SolidWetting {
    /// Contact angle, radians, through phase 1.
    pub theta: f64,
    /// (solid cell, its (i, j, k), surface normal into the fluid).
    pub cells: Vec<(usize, [isize; 3], [f64; 3])>,
}

impl ColourGhosts {
    /// Ghost fill with these wall angles (radians).
    pub fn new(angle: [Option<f64>; 6]) -> Self {
        ColourGhosts { angle, ..Default::default() }
    }

    /// Fill the ghost colour of every box face; behind inlets, the injected phase.
    pub fn fill(&mut self, dom: &FlowDomain, c: &mut [f64]) {
        fill_colour_ghosts(dom, &self.angle, c, &mut self.planes);
        for &(id, v) in &self.inlet {
            c[id] = v;
        }
        if let Some(sw) = &self.solid {
            solid_contact(dom, sw, c, &mut self.updates);
        }
    }

    /// Put a contact angle `theta` (radians) on the masked solid of `dom`, whose surface normal
    /// (into the fluid) at a solid cell centre `x` is `normal(x)`.
    pub fn set_solid(&mut self, dom: &FlowDomain, theta: f64, normal: &dyn Fn([f64; 3]) -> [f64; 3]) {
        let b = &dom.block;
        let st = crate::tension::heights::Stencil::new(b);
        let zr: std::ops::RangeInclusive<isize> = if dom.dims == 3 { -2..=2 } else { 0..=0 };
        let mut cells = Vec::new();
        for (i, j, k) in b.owned() {
            let id = b.idx(i, j, k);
            if dom.fluid[id] {
                continue;
            }
            let near = zr.clone().any(|dz| {
                (-2..=2isize)
                    .any(|dy| (-2..=2isize).any(|dx| st.at([i, j, k], [dx, dy, dz]).is_some_and(|nb| dom.fluid[nb])))
            });
            if near {
                cells.push((id, [i, j, k], normal(b.centre(i, j, k))));
            }
        }
        self.solid = Some(SolidWetting { theta, cells });
    }

    /// Inject colour `colour[k]` (1 phase 1, 0 phase 2) through inlet `k` of `dom`: every ghost
    /// layer behind its faces holds it, so the upwind fluxes carry that phase in.
    pub fn set_inlets(&mut self, dom: &FlowDomain, colour: &[f64]) {
        self.inlet.clear();
        let s = dom.block.stride();
        for (patch, &v) in dom.inlets.iter().zip(colour) {
            let a = patch.face.axis();
            for &f in &patch.faces {
                for m in 0..dom.block.ghost[a] {
                    // Face f sits between cells f - s[a] and f.
                    let id = if patch.face.is_max() { f + m * s[a] } else { f - (m + 1) * s[a] };
                    self.inlet.push((id, v));
                }
            }
        }
    }
}

/// The interface normal (out of phase 1) at a wall normal to axis `a`, from a cell's own normal
/// `m`: `n = n_w cos(theta) + t_w sin(theta)`, `n_w` the unit wall normal into the fluid
/// (`+e_a` at the low wall when `low`), `t_w` the unit tangential part of `m`; None when `m` has
/// no tangential part.
pub fn contact_normal(m: [f64; 3], a: usize, low: bool, theta: f64) -> Option<[f64; 3]> {
    let mut t = m;
    t[a] = 0.0;
    let tl = (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt();
    if tl == 0.0 {
        return None;
    }
    let mut n = t.map(|v| v / tl * theta.sin());
    n[a] = if low { theta.cos() } else { -theta.cos() };
    Some(n)
}

/// Fill the ghost colour of every box face; `angle[face]` (radians, Face::ALL order) is the
/// contact angle of a wall, None for 90 degrees (mirror); `planes` is scratch.
pub fn fill_colour_ghosts(dom: &FlowDomain, angle: &[Option<f64>; 6], c: &mut [f64], planes: &mut Vec<Option<Plane>>) {
    extend_cells(dom, c, true);
    let g = dom.block.ghost.map(|v| v as isize);
    for (fi, face) in Face::ALL.iter().enumerate() {
        let a = face.axis();
        let Some(theta) = angle[fi] else { continue };
        if dom.bc.get(*face) != BoundaryKind::Wall || g[a] == 0 {
            continue;
        }
        contact_ghosts(dom, a, fi % 2 == 1, theta, c, planes);
    }
}

/// Contact-angle ghosts of the wall normal to `a` at the low (`high` false) or high end: first
/// the turned plane of every interfacial boundary cell, then each ghost column from the
/// nearest of them (itself, then face neighbours, then diagonals).
fn contact_ghosts(dom: &FlowDomain, a: usize, high: bool, theta: f64, c: &mut [f64], planes: &mut Vec<Option<Plane>>) {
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
    let cell = |p: isize, q: isize| {
        let mut ijk = [0isize; 3];
        ijk[a] = layer0;
        ijk[t1] = p;
        ijk[t2] = q;
        ijk
    };
    let at = |p: isize, q: isize| (q * n[t1] + p) as usize;
    planes.clear();
    planes.resize((n[t1] * n[t2]) as usize, None);
    for q in 0..n[t2] {
        for p in 0..n[t1] {
            let ijk = cell(p, q);
            let id = b.idx(ijk[0], ijk[1], ijk[2]);
            if interfacial(c[id]) {
                planes[at(p, q)] = contact_normal(myc_normal(c, id, s, dims), a, !high, theta)
                    .map(|nc| Plane::from_fraction(nc, c[id]));
            }
        }
    }
    let r2: std::ops::RangeInclusive<isize> = if dims == 3 { -1..=1 } else { 0..=0 };
    for q in 0..n[t2] {
        for p in 0..n[t1] {
            let mut best: Option<(isize, isize, isize)> = None;
            for dq in r2.clone() {
                for dp in -1..=1isize {
                    let (sp, sq) = (p + dp, q + dq);
                    if sp < 0 || sp >= n[t1] || sq < 0 || sq >= n[t2] || planes[at(sp, sq)].is_none() {
                        continue;
                    }
                    let dist = dp * dp + dq * dq;
                    if best.is_none_or(|(_, _, d)| dist < d) {
                        best = Some((sp, sq, dist));
                    }
                }
            }
            let Some((sp, sq, _)) = best else { continue };
            let Some(plane) = planes[at(sp, sq)] else { continue };
            let src = cell(sp, sq);
            for layer in 1..=g {
                let mut gi = cell(p, q);
                gi[a] = layer0 + outward * layer;
                let off = [0, 1, 2].map(|i| (gi[i] - src[i]) as f64);
                c[b.idx(gi[0], gi[1], gi[2])] = plane.volume_in(off, [1.0; 3]);
            }
        }
    }
}

/// Colour of the solid cells next to the fluid (see [`ColourGhosts::set_solid`]): from the
/// nearest interfacial fluid cell within two cells, its interface turned to the contact angle
/// about the solid's normal and cut from the solid cell; where no interface is near, the mean
/// colour of the fluid neighbours. Updates are gathered first so the result does not depend on
/// the order of the cells.
fn solid_contact(dom: &FlowDomain, sw: &SolidWetting, c: &mut [f64], updates: &mut Vec<(usize, f64)>) {
    let b = &dom.block;
    let dims = dom.dims;
    let st = crate::tension::heights::Stencil::new(b);
    let s = b.stride();
    let zr = |r: isize| if dims == 3 { -r..=r } else { 0..=0 };
    updates.clear();
    for &(id, ijk, nw) in &sw.cells {
        let mut best: Option<(usize, [isize; 3], isize)> = None;
        let (mut sum, mut count) = (0.0, 0.0);
        for dz in zr(2) {
            for dy in -2..=2isize {
                for dx in -2..=2isize {
                    let Some(nb) = st.at(ijk, [dx, dy, dz]) else { continue };
                    if !dom.fluid[nb] {
                        continue;
                    }
                    if dx.abs() <= 1 && dy.abs() <= 1 && dz.abs() <= 1 {
                        sum += c[nb];
                        count += 1.0;
                    }
                    let dist = dx * dx + dy * dy + dz * dz;
                    if interfacial(c[nb]) && best.is_none_or(|(_, _, d)| dist < d) {
                        best = Some((nb, [dx, dy, dz], dist));
                    }
                }
            }
        }
        let turned = best.and_then(|(nb, off, _)| {
            let m = myc_normal(c, nb, s, dims);
            let along: f64 = (0..3).map(|a| m[a] * nw[a]).sum();
            let t = [0, 1, 2].map(|a| m[a] - along * nw[a]);
            let tl = (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt();
            (tl > 0.0).then(|| {
                let n = [0, 1, 2].map(|a| nw[a] * sw.theta.cos() + t[a] / tl * sw.theta.sin());
                // The solid cell sits at -off from the source.
                Plane::from_fraction(n, c[nb]).volume_in(off.map(|v| -v as f64), [1.0; 3])
            })
        });
        if let Some(v) = turned {
            updates.push((id, v));
        } else if count > 0.0 {
            updates.push((id, sum / count));
        }
    }
    for &(id, v) in updates.iter() {
        c[id] = v;
    }
}
