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
use crate::layers::{self, LayerOp, LayerOps};
use wetpack_grid::{BoundaryKind, Face};

/// Fill every ghost value of the three velocity components (periodic wrap, then box faces).
pub fn fill_velocity_ghosts(dom: &FlowDomain, u: &mut [Vec<f64>; 3], homogeneous: bool) {
    for c in 0..dom.dims {
        fill_component_ghosts(dom, c, &mut u[c], homogeneous);
    }
}

/// Ghost rules of velocity component `c` at box face `2 a + side` (not periodic), as layer
/// assignments along `a`; `homogeneous` takes the wall velocity as zero.
fn component_ops(dom: &FlowDomain, c: usize, a: usize, side: usize, homogeneous: bool) -> LayerOps {
    let b = &dom.block;
    let g = b.ghost[a] as isize;
    let n = b.n[a] as isize;
    let kind = dom.bc.get(Face::ALL[2 * a + side]);
    let w = if homogeneous { 0.0 } else { dom.wall_velocity[2 * a + side][c] };
    let mut ops = LayerOps::default();
    if c == a {
        // Normal component: boundary face at 0 or n.
        let (bf, dir) = if side == 0 { (0, -1) } else { (n, 1) };
        for m in 1..g.min(FLOW_GHOST) {
            ops.push(match kind {
                BoundaryKind::Outlet { .. } => LayerOp::copy(bf + dir * m, bf),
                _ => LayerOp { dst: bf + dir * m, src: [(bf, 2.0), (bf - dir * m, -1.0)], w: 0.0 },
            });
        }
    } else if g > 0 {
        // Tangential component: ghost cells from the first cells.
        let (c0, dir) = if side == 0 { (0, -1) } else { (n - 1, 1) };
        let c1 = if n > 1 { c0 - dir } else { c0 };
        let (g1, g2) = match kind {
            BoundaryKind::Wall if n > 1 => ([(c0, -2.0), (c1, 1.0 / 3.0)], 8.0 / 3.0 * w),
            BoundaryKind::Wall => ([(c0, -1.0), (c0, 0.0)], 2.0 * w),
            BoundaryKind::Slip => ([(c0, 1.0), (c0, 0.0)], 0.0),
            _ => ([(c0, 1.0), (c0, 0.0)], 0.0),
        };
        ops.push(LayerOp { dst: c0 + dir, src: g1, w: g2 });
        if g > 1 {
            ops.push(match kind {
                BoundaryKind::Wall if n > 1 => LayerOp { dst: c0 + 2 * dir, src: [(c1, -1.0), (c1, 0.0)], w: 2.0 * w },
                BoundaryKind::Wall => LayerOp { dst: c0 + 2 * dir, src: [(c0, -1.0), (c0, 0.0)], w: 2.0 * w },
                BoundaryKind::Slip => LayerOp::copy(c0 + 2 * dir, c1),
                _ => LayerOp::copy(c0 + 2 * dir, c0),
            });
        }
    }
    ops
}

/// Fill the ghost values of velocity component `c` (periodic wrap, then box faces).
pub fn fill_component_ghosts(dom: &FlowDomain, c: usize, uc: &mut [f64], homogeneous: bool) {
    let b = &dom.block;
    halo::periodic_faces(b, dom.periodic, c, uc);
    for a in 0..dom.dims {
        if dom.periodic[a] {
            continue;
        }
        for side in 0..2 {
            layers::apply(b, a, uc, &component_ops(dom, c, a, side, homogeneous));
        }
    }
}

/// Ghost layers the flow fields (velocity, pressure, density, viscosity) use: their stencils
/// reach two cells past a face. The block has more for the colour's height functions.
pub const FLOW_GHOST: isize = 2;

/// Zero-gradient ghost cells of a cell field, periodic wrap first: every ghost layer.
pub fn fill_cell_ghosts(dom: &FlowDomain, f: &mut [f64]) {
    extend_cells_to(dom, f, false, isize::MAX);
}

/// Zero-gradient ghost cells of a flow field (pressure, density, viscosity): the first
/// [`FLOW_GHOST`] layers.
pub fn fill_flow_ghosts(dom: &FlowDomain, f: &mut [f64]) {
    extend_cells_to(dom, f, false, FLOW_GHOST);
}

/// Periodic wrap, then at every other box face either copy the boundary cell into the ghost
/// layers (`mirror` false: `f[-m] = f[0]`) or mirror the cells next to the face
/// (`f[-m] = f[m - 1]`, a symmetry plane).
pub fn extend_cells(dom: &FlowDomain, f: &mut [f64], mirror: bool) {
    extend_cells_to(dom, f, mirror, isize::MAX);
}

/// As [`extend_cells`], the first `depth` ghost layers only (periodic wraps fill all).
fn extend_cells_to(dom: &FlowDomain, f: &mut [f64], mirror: bool, depth: isize) {
    extend_cells_of(dom, f, mirror, depth, &|_| true);
}

/// As [`extend_cells`] (mirror), only behind the box faces `fill` selects (`Face::ALL` index),
/// whole padded planes: the ghost corners those faces share with the others then continue what
/// the others' ghost layers already hold.
pub fn mirror_cells_behind(dom: &FlowDomain, f: &mut [f64], fill: &dyn Fn(usize) -> bool) {
    extend_cells_of(dom, f, true, isize::MAX, fill);
}

fn extend_cells_of(dom: &FlowDomain, f: &mut [f64], mirror: bool, depth: isize, fill: &dyn Fn(usize) -> bool) {
    let b = &dom.block;
    halo::periodic_cells(b, dom.periodic, f);
    let g = b.ghost.map(|v| v as isize);
    let n = b.n.map(|v| v as isize);
    for a in 0..3 {
        if dom.periodic[a] || g[a] == 0 {
            continue;
        }
        let mut ops = LayerOps::default();
        for m in 1..=g[a].min(depth) {
            let (lo, hi) = if mirror { (m - 1, n[a] - m) } else { (0, n[a] - 1) };
            if fill(2 * a) {
                ops.push(LayerOp::copy(-m, lo));
            }
            if fill(2 * a + 1) {
                ops.push(LayerOp::copy(n[a] - 1 + m, hi));
            }
        }
        layers::apply(b, a, f, &ops);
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
