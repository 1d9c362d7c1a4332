//! The capillary force and torque on grains through the capillary stress tensor (docs/method.md,
//! section 3, "The capillary force on grains").
//!
//! The forcing hands each grain the continuum surface force `sigma kappa_f (c_R - c_L) / h` of
//! the faces it covers. Inside a grain that force acts on the ghost colour, the interface
//! continued at the contact angle, with curvatures that are the grid's, not the ghost's: its
//! sum is not the pull of the contact line. Two touching spheres joined by a water bridge were
//! pushed apart by it (-1.1 of the Derjaguin force against +0.76 exact at 30 degrees).
//!
//! So the grain's share of that force is taken out of its load, and the grain gets instead
//! what the interface in the fluid exerts on its surface, the traction of the capillary stress
//! tensor (Lafaurie et al. 1994)
//!
//! ```text
//! T = sigma (|grad c| I - grad c grad c^T / |grad c|),
//! F_i = sum over faces (grain i's cell, open cell) of T . n A,   T_i = sum r_f x (T . n A),
//! ```
//!
//! with `grad c` the central difference at the open cell, `n` the face's normal out of the grain,
//! `A` its area and `r_f` its centre less the grain's. Across a contact line `T . n` integrates
//! to `sigma` per unit length along the interface's tangent away from the grain: the line
//! force. The bridge's Laplace pressure reaches the grain through the pressure, as before.

use crate::cover::{entry_position, surface_distance, Cover, CELL};
use rayon::prelude::*;
use wetpack_dem::vec3::{cross, V3};
use wetpack_dem::Grains;
use wetpack_fluid::tension::force::face_curvature;
use wetpack_fluid::FlowDomain;

/// The colour field and its surface tension, as the loads need them.
#[derive(Clone, Copy)]
pub struct Capillarity<'a> {
    /// Colour, ghosts included.
    pub c: &'a [f64],
    /// Curvature of each cell (NaN where none), 1/m.
    pub kappa: &'a [f64],
    /// Surface tension, N/m.
    pub sigma: f64,
}

/// Replace in `force` and `torque` (per grain, as the forcing gave them) each grain's share of
/// the continuum surface force on the faces it covers by the capillary stress tensor's traction
/// on its surface (module doc). `open(id)`: the colour of cell `id` is the fluid's.
pub fn capillary_loads(
    dom: &FlowDomain,
    cap: Capillarity,
    open: &(dyn Fn(usize) -> bool + Sync),
    cover: &Cover,
    grains: &Grains,
    force: &mut [V3],
    torque: &mut [V3],
) {
    let b = &dom.block;
    let s = b.stride();
    let (h, dims) = (b.h, dom.dims);
    let (v, area) = (dom.cell_volume(), dom.cell_volume() / h);
    let planar = grains.shape.is_planar();
    let Capillarity { c, kappa, sigma } = cap;
    force.par_iter_mut().zip(torque.par_iter_mut()).enumerate().for_each(|(g, (f_out, t_out))| {
        let centre = grains.pos[g];
        let (mut df, mut dt) = ([0.0; 3], [0.0; 3]);
        let mut add = |x: [f64; 3], f: V3| {
            let t = cross([x[0] - centre[0], x[1] - centre[1], x[2] - centre[2]], f);
            for k in 0..3 {
                df[k] += f[k];
                dt[k] += t[k];
            }
        };
        for e in cover.per_grain[g].iter().filter(|e| (e.slot as usize) < CELL) {
            let (a, f) = (e.slot as usize, e.idx as usize);
            let l = f - s[a];
            let x = entry_position(b, e);
            // The grain's share of the face's continuum surface force, taken out.
            let dc = c[f] - c[l];
            if dc != 0.0 && dom.is_unknown(a, f) {
                let rec = cover.record(a, f).expect("a listed face has a record");
                let mut q = [0.0; 3];
                q[a] = -(e.frac as f64 / rec.lambda) * v * sigma * face_curvature(kappa, l, f) * dc / h;
                add(x, q);
            }
            // A face between this grain's cell and an open cell: the traction of T.
            let (open_f, open_l) = (open(f), open(l));
            if open_f == open_l {
                continue;
            }
            let (cell, sign) = if open_f { (f, 1.0) } else { (l, -1.0) };
            let solid_centre = {
                let mut y = x;
                y[a] -= sign * 0.5 * h;
                y
            };
            if surface_distance(grains, g, solid_centre) >= 0.0 {
                continue;
            }
            let mut grad = [0.0; 3];
            for (q, gq) in grad.iter_mut().enumerate().take(dims) {
                *gq = (c[cell + s[q]] - c[cell - s[q]]) / (2.0 * h);
            }
            let norm = (grad[0] * grad[0] + grad[1] * grad[1] + grad[2] * grad[2]).sqrt();
            if norm == 0.0 {
                continue;
            }
            let mut t = [0.0; 3];
            for (q, tq) in t.iter_mut().enumerate() {
                let iso = if q == a { norm } else { 0.0 };
                *tq = sign * sigma * (iso - grad[q] * grad[a] / norm) * area;
            }
            add(x, t);
        }
        for k in 0..3 {
            f_out[k] += df[k];
            t_out[k] += dt[k];
        }
        if planar {
            f_out[2] = 0.0;
            t_out[0] = 0.0;
            t_out[1] = 0.0;
        }
    });
}
