//! Ghost values of the velocity at the box faces.
//!
//! Normal component, beyond the boundary face: odd reflection about the boundary value at walls
//! and inlets (`u[-m] = 2 u[0] - u[m]`), zero gradient at outlets. Tangential components in the
//! ghost cells: at a no-slip wall moving with `W`, the quadratic through the wall value and the
//! first two cells, `u[-1] = 8/3 W - 2 u[0] + 1/3 u[1]` (second-order wall, exact for a
//! parabola), and `u[-2] = 2 W - u[1]`; at a slip wall an even reflection; at an outlet zero
//! gradient. The `homogeneous` form (W = 0) is the one the implicit viscous solve needs.

use crate::domain::FlowDomain;
use crate::halo;
use wetpack_grid::{Block, BoundaryKind, Face};

/// One grid line along axis `a` at fixed transverse indices `t`, with unsynchronised access
/// to the field it lies in. Lines of one axis share no element, so tasks on different lines
/// never touch the same value.
pub struct Line<'a> {
    b: &'a Block,
    a: usize,
    t: [isize; 3],
    ptr: *mut f64,
}

impl Line<'_> {
    #[inline]
    fn at(&self, i: isize) -> usize {
        let mut ijk = self.t;
        ijk[self.a] = i;
        self.b.idx(ijk[0], ijk[1], ijk[2])
    }
    /// Value at index `i` along the line.
    #[inline]
    pub fn get(&self, i: isize) -> f64 {
        // SAFETY: `at` is inside the padded block, which the field covers.
        unsafe { *self.ptr.add(self.at(i)) }
    }
    /// Set the value at index `i` along the line.
    #[inline]
    pub fn set(&self, i: isize, v: f64) {
        // SAFETY: as in `get`; only this line's task writes its own elements.
        unsafe { *self.ptr.add(self.at(i)) = v }
    }
}

#[derive(Clone, Copy)]
struct FieldPtr(*mut f64);
unsafe impl Send for FieldPtr {}
unsafe impl Sync for FieldPtr {}

/// Call `f` for every grid line of `field` along axis `a`, ghost lines included (so corners
/// are filled), in parallel over lines on large grids.
pub fn for_each_line(b: &Block, a: usize, field: &mut [f64], f: impl Fn(&Line) + Sync) {
    assert_eq!(field.len(), b.len());
    let g = b.ghost.map(|v| v as isize);
    let n = b.n.map(|v| v as isize);
    let (t1, t2) = match a {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    };
    let (w1, w2) = (n[t1] + 2 * g[t1], n[t2] + 2 * g[t2]);
    let ptr = FieldPtr(field.as_mut_ptr());
    let line = |l: isize| {
        let p = ptr;
        let mut t = [0isize; 3];
        t[t1] = l % w1 - g[t1];
        t[t2] = l / w1 - g[t2];
        f(&Line { b, a, t, ptr: p.0 });
    };
    let lines = w1 * w2;
    if (lines as usize) < 4096 {
        (0..lines).for_each(line);
    } else {
        use rayon::prelude::*;
        (0..lines).into_par_iter().with_min_len(256).for_each(line);
    }
}

/// Fill every ghost value of the three velocity components (periodic wrap, then box faces).
pub fn fill_velocity_ghosts(dom: &FlowDomain, u: &mut [Vec<f64>; 3], homogeneous: bool) {
    for c in 0..dom.dims {
        fill_component_ghosts(dom, c, &mut u[c], homogeneous);
    }
}

/// Fill the ghost values of velocity component `c` (periodic wrap, then box faces).
pub fn fill_component_ghosts(dom: &FlowDomain, c: usize, uc: &mut [f64], homogeneous: bool) {
    let b = &dom.block;
    halo::periodic_faces(b, dom.periodic, c, uc);
    let g = b.ghost.map(|v| v as isize);
    let n = b.n.map(|v| v as isize);
    for a in 0..dom.dims {
        if dom.periodic[a] {
            continue;
        }
        for side in 0..2 {
            let kind = dom.bc.get(Face::ALL[2 * a + side]);
            let w = if homogeneous { 0.0 } else { dom.wall_velocity[2 * a + side][c] };
            for_each_line(b, a, uc, |line| {
                if c == a {
                    // Normal component: boundary face at 0 or n.
                    let (bf, dir) = if side == 0 { (0, -1) } else { (n[a], 1) };
                    let ub = line.get(bf);
                    for m in 1..g[a] {
                        let v = match kind {
                            BoundaryKind::Outlet { .. } => ub,
                            _ => 2.0 * ub - line.get(bf - dir * m),
                        };
                        line.set(bf + dir * m, v);
                    }
                } else {
                    // Tangential component: ghost cells mirror the first cells.
                    let (c0, dir) = if side == 0 { (0, -1) } else { (n[a] - 1, 1) };
                    let u0 = line.get(c0);
                    let u1 = if n[a] > 1 { line.get(c0 - dir) } else { u0 };
                    let (g1, g2) = match kind {
                        BoundaryKind::Wall if n[a] > 1 => (8.0 / 3.0 * w - 2.0 * u0 + u1 / 3.0, 2.0 * w - u1),
                        BoundaryKind::Wall => (2.0 * w - u0, 2.0 * w - u0),
                        BoundaryKind::Slip => (u0, u1),
                        _ => (u0, u0),
                    };
                    line.set(c0 + dir, g1);
                    if g[a] > 1 {
                        line.set(c0 + 2 * dir, g2);
                    }
                }
            });
        }
    }
}

/// Zero-gradient ghost cells of a cell field (density, viscosity), periodic wrap first.
pub fn fill_cell_ghosts(dom: &FlowDomain, f: &mut [f64]) {
    extend_cells(dom, f, false);
}

/// Periodic wrap, then at every other box face either copy the boundary cell into the ghost
/// layers (`mirror` false: `f[-m] = f[0]`) or mirror the cells next to the face
/// (`f[-m] = f[m - 1]`, a symmetry plane).
pub fn extend_cells(dom: &FlowDomain, f: &mut [f64], mirror: bool) {
    let b = &dom.block;
    halo::periodic_cells(b, dom.periodic, f);
    let g = b.ghost.map(|v| v as isize);
    let n = b.n.map(|v| v as isize);
    for a in 0..3 {
        if dom.periodic[a] || g[a] == 0 {
            continue;
        }
        for_each_line(b, a, f, |line| {
            for m in 1..=g[a] {
                let (lo, hi) = if mirror { (m - 1, n[a] - m) } else { (0, n[a] - 1) };
                line.set(-m, line.get(lo));
                line.set(n[a] - 1 + m, line.get(hi));
            }
        });
    }
}

/// Row scale of the implicit viscous equation of each face (see [`crate::viscous`]): 3/4 for
/// every no-slip box wall the face's cell layer touches in a transverse direction, which makes
/// the second-order wall closure symmetric.
pub fn viscous_row_scale(dom: &FlowDomain, c: usize, idx: (isize, isize, isize)) -> f64 {
    let ijk = [idx.0, idx.1, idx.2];
    let n = dom.block.n.map(|v| v as isize);
    let mut s = 1.0;
    for a in 0..dom.dims {
        if a == c || dom.periodic[a] || n[a] < 2 {
            continue;
        }
        if ijk[a] == 0 && dom.bc.get(Face::ALL[2 * a]) == BoundaryKind::Wall {
            s *= 0.75;
        }
        if ijk[a] == n[a] - 1 && dom.bc.get(Face::ALL[2 * a + 1]) == BoundaryKind::Wall {
            s *= 0.75;
        }
    }
    s
}
