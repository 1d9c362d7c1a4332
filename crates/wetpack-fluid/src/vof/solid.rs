//! Contact angle on solids inside the grid: masked cells (a cylinder's rim) and grains
//! (docs/method.md, "Contact angle on solids inside the grid").
//!
//! The solid cells next to the fluid hold a ghost colour, the interface of the nearest
//! interfacial fluid cell turned to meet the solid's surface at the contact angle (the same
//! construction as at a box wall, [`Wetting::on_surface`], about the solid's own normal), so
//! that the normals, the height functions and the fluxes of the fluid cells next to the solid
//! see the angle. Cells are listed in layers by their distance to the fluid; a deeper cell
//! continues the interface of its parent, the neighbour one layer shallower that lies furthest
//! along the surface normal. A masked solid is layered to [`SOLID_DEPTH`] (as deep as the
//! ghost layers of a box wall, so that height columns starting next to it close inside it); a
//! grain is layered through its whole interior, so that none of the colour inside it is left
//! from an earlier step.

use super::contact::{normal_curvature, Wetting};
use super::normal::myc_normal;
use crate::domain::FlowDomain;
use crate::tension::heights::{interfacial, Stencil};

/// How deep into a masked solid (cells) the colour is continued: as deep as the ghost layers
/// of a box wall, so height columns that start next to the solid close inside it.
pub const SOLID_DEPTH: isize = 3;

/// The solid cells that carry a contact angle, nearest to the fluid first.
#[derive(Debug, Clone, Default)]
pub struct SolidWetting {
    /// The solid cells, in order of depth.
    pub cells: Vec<SolidCell>,
}

/// One solid cell of a [`SolidWetting`].
#[derive(Debug, Clone, Copy)]
pub struct SolidCell {
    /// Index in the padded layout.
    pub id: usize,
    /// Local (i, j, k).
    pub ijk: [isize; 3],
    /// Unit surface normal into the fluid.
    pub normal: [f64; 3],
    /// Contact angle, radians, through phase 1.
    pub theta: f64,
    /// Chebyshev distance to the nearest fluid cell, from 1.
    pub depth: isize,
    /// For depth > 1: the index (in `cells`) of the neighbour one cell shallower that lies
    /// furthest along the normal; the deeper cell continues its interface.
    pub parent: Option<usize>,
}

/// A cell inside a grain, as the coupling hands it over: index in the padded layout, local
/// (i, j, k), the unit normal of the grain's surface out of the grain (into the fluid) at the
/// cell centre, and the grain's contact angle (radians, through phase 1).
#[derive(Debug, Clone, Copy)]
pub struct GrainCell {
    /// Index in the padded layout.
    pub id: usize,
    /// Local (i, j, k).
    pub ijk: [isize; 3],
    /// Unit surface normal out of the grain.
    pub normal: [f64; 3],
    /// Contact angle, radians, through phase 1.
    pub theta: f64,
}

/// Offsets of the cube of half-width `r` (a square in 2D).
fn block(dims: usize, r: isize) -> impl Iterator<Item = [isize; 3]> {
    let zr = if dims == 3 { -r..=r } else { 0..=0 };
    zr.flat_map(move |dz| (-r..=r).flat_map(move |dy| (-r..=r).map(move |dx| [dx, dy, dz])))
}

/// The neighbour of `ijk` listed at depth `d - 1` that lies furthest along `n` (None for
/// depth 1). Cells are listed in order of depth, so it is already there.
fn parent_of(
    st: &Stencil,
    dims: usize,
    ijk: [isize; 3],
    n: [f64; 3],
    d: isize,
    listed: &[usize],
    cells: &[SolidCell],
) -> Option<usize> {
    if d == 1 {
        return None;
    }
    block(dims, 1)
        .filter_map(|off| {
            let nb = st.at(ijk, off)?;
            let at = listed[nb];
            if at == usize::MAX || cells[at].depth != d - 1 {
                return None;
            }
            let len = ((off[0] * off[0] + off[1] * off[1] + off[2] * off[2]) as f64).sqrt();
            let along = (off[0] as f64 * n[0] + off[1] as f64 * n[1] + off[2] as f64 * n[2]) / len;
            Some((at, along))
        })
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(at, _)| at)
}

impl SolidWetting {
    /// The masked solid of `dom` with angle `theta` (radians): its cells within
    /// [`SOLID_DEPTH`] (Chebyshev distance) of a fluid cell, surface normal (into the fluid)
    /// `normal(x)` at a cell centre `x`.
    pub fn on_mask(dom: &FlowDomain, theta: f64, normal: &dyn Fn([f64; 3]) -> [f64; 3]) -> Self {
        let b = &dom.block;
        let st = Stencil::new(b);
        let dims = dom.dims;
        // Index in `cells` of each listed solid cell (usize::MAX: not listed).
        let mut listed = vec![usize::MAX; b.len()];
        let mut cells: Vec<SolidCell> = Vec::new();
        for d in 1..=SOLID_DEPTH {
            for (i, j, k) in b.owned() {
                let id = b.idx(i, j, k);
                let ijk = [i, j, k];
                if dom.fluid[id] || listed[id] != usize::MAX {
                    continue;
                }
                let near = |off: [isize; 3]| st.at(ijk, off).is_some_and(|nb| dom.fluid[nb]);
                if !block(dims, d).any(near) {
                    continue;
                }
                let n = normal(b.centre(i, j, k));
                let parent = parent_of(&st, dims, ijk, n, d, &listed, &cells);
                listed[id] = cells.len();
                cells.push(SolidCell { id, ijk, normal: n, theta, depth: d, parent });
            }
        }
        SolidWetting { cells }
    }

    /// The cells inside grains, layered through the whole interior: depth 1 where a neighbour
    /// (Chebyshev distance 1) is `open` (fluid outside every grain), depth d + 1 where a
    /// neighbour is at depth d. `listed` (one entry per padded cell, all usize::MAX) is scratch
    /// and is left as it was found; `pending` is scratch.
    pub fn in_grains(
        dom: &FlowDomain,
        inside: &[GrainCell],
        open: &dyn Fn(usize) -> bool,
        listed: &mut [usize],
        pending: &mut Vec<usize>,
        cells: &mut Vec<SolidCell>,
    ) {
        let st = Stencil::new(&dom.block);
        let dims = dom.dims;
        cells.clear();
        pending.clear();
        pending.extend(0..inside.len());
        let mut d = 1;
        while !pending.is_empty() {
            let before = cells.len();
            let mut k = 0;
            while k < pending.len() {
                let g = inside[pending[k]];
                let near = |off: [isize; 3]| {
                    st.at(g.ijk, off).is_some_and(|nb| {
                        if d == 1 {
                            open(nb)
                        } else {
                            listed[nb] != usize::MAX && cells[listed[nb]].depth == d - 1
                        }
                    })
                };
                if block(dims, 1).any(near) {
                    let parent = parent_of(&st, dims, g.ijk, g.normal, d, listed, cells);
                    cells.push(SolidCell { id: g.id, ijk: g.ijk, normal: g.normal, theta: g.theta, depth: d, parent });
                    pending.swap_remove(k);
                } else {
                    k += 1;
                }
            }
            // Listed only after the pass, so that a cell's depth does not depend on the order.
            for (at, cell) in cells.iter().enumerate().skip(before) {
                listed[cell.id] = at;
            }
            if cells.len() == before {
                // Cells with no path to the fluid (a grain wholly inside a masked solid).
                break;
            }
            d += 1;
        }
        for cell in cells.iter() {
            listed[cell.id] = usize::MAX;
        }
    }
}

/// Colour of the solid cells of `sw` (see the module doc); `open(id)` tells a fluid cell whose
/// colour counts. A cell one cell from the fluid takes the interface of the nearest interfacial
/// open cell within two cells, turned to the contact angle about the solid's normal and cut
/// from the solid cell; where no interface is near, the mean colour of its open neighbours. A
/// deeper cell continues the interface of its parent (the same source plane, cut from the
/// deeper cell), or its parent's colour when the parent had none. Values are gathered first so
/// the result does not depend on the order of the cells.
pub fn solid_contact(
    dom: &FlowDomain,
    sw: &SolidWetting,
    open: &dyn Fn(usize) -> bool,
    c: &mut [f64],
    kappa: &[f64],
    values: &mut Vec<f64>,
    sources: &mut Vec<Option<(Wetting, [isize; 3])>>,
) {
    let b = &dom.block;
    let dims = dom.dims;
    let st = Stencil::new(b);
    let s = b.stride();
    let zr = |r: isize| if dims == 3 { -r..=r } else { 0..=0 };
    values.clear();
    sources.clear();
    for cell in &sw.cells {
        let (ijk, nw) = (cell.ijk, cell.normal);
        if let Some(p) = cell.parent {
            let v = match sources[p] {
                Some((w, src)) => w.ghost_fraction([0, 1, 2].map(|a| (ijk[a] - src[a]) as f64)),
                None => values[p],
            };
            values.push(v);
            sources.push(sources[p]);
            continue;
        }
        let mut best: Option<(usize, [isize; 3], isize)> = None;
        let (mut sum, mut count) = (0.0, 0.0);
        for dz in zr(2) {
            for dy in -2..=2isize {
                for dx in -2..=2isize {
                    let Some(nb) = st.at(ijk, [dx, dy, dz]) else { continue };
                    if !open(nb) {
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
            // The solid cell sits at -off from the source; its surface is taken half a cell
            // from its centre along the normal.
            let centre = off.map(|v| 0.5 - v as f64);
            let p_w = [0, 1, 2].map(|a| centre[a] + 0.5 * nw[a]);
            let k = kappa.get(nb).copied().filter(|k| k.is_finite()).unwrap_or(0.0);
            let kh = normal_curvature(k, dims) * b.h;
            let w = Wetting::on_surface(myc_normal(c, nb, s, dims), nw, p_w, cell.theta, c[nb], kh)?;
            Some((w, [0, 1, 2].map(|a| ijk[a] + off[a])))
        });
        let v = match turned {
            Some((w, src)) => w.ghost_fraction([0, 1, 2].map(|a| (ijk[a] - src[a]) as f64)),
            None if count > 0.0 => sum / count,
            None => c[cell.id],
        };
        values.push(v);
        sources.push(turned);
    }
    for (cell, &v) in sw.cells.iter().zip(values.iter()) {
        c[cell.id] = v;
    }
}
