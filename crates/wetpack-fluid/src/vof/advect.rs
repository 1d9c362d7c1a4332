//! Geometric, conservative, direction-split advection of the colour (Weymouth & Yue 2010):
//! for a sweep along d,
//!
//! ```text
//! c* = c - (F_(d+1/2) - F_(d-1/2)) + c_c (u_(d+1/2) - u_(d-1/2)) dt / h,
//! ```
//! where F is the volume of phase 1 (in cell volumes) swept through a face in dt, cut
//! exactly from the upwind cell's PLIC plane, and c_c = 1 where c > 1/2 at the start of the
//! step (0 elsewhere) for every sweep. For a discretely divergence-free velocity the c_c terms
//! of the sweeps cancel, so phase-1 volume is conserved to round-off, and with CFL <= 1/2 per
//! sweep c stays in [0, 1]. The sweep order alternates from step to step.

use super::normal::myc_normal;
use super::plic::Plane;
use crate::loops::{face_counts, par_for_each};
use wetpack_grid::Block;

/// Below this, a cell counts as empty; above 1 - this, as full.
pub const EMPTY: f64 = 1e-12;

/// Scratch and state of the colour advection.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct VofAdvection {
    flux: Vec<f64>,
    cc: Vec<f64>,
    /// Steps advected (selects the sweep order).
    pub steps: u64,
}

impl VofAdvection {
    /// Work arrays for `block`.
    pub fn new(block: &Block) -> Self {
        VofAdvection { flux: vec![0.0; block.len()], cc: vec![0.0; block.len()], steps: 0 }
    }

    /// Advance `c` by `dt` with face velocities `u`; `fill` fills c's ghost cells.
    /// `inside[id]` marks the cells inside fixed grains (empty: none), whose colour is a ghost. Through a face between such a cell and a fluid cell the
    /// flux carries the fluid cell's own colour whichever way the fictitious flow crosses it,
    /// so that the ghost colour, refilled at every sweep, never enters the fluid as new volume.
    /// The fluid cells' phase-1 volume then changes only by what the fictitious flow through
    /// the grain surfaces carries out of interfacial cells: 0.6 % of the water in 0.15 s and
    /// 1.5 % in 0.3 s in `cases/pack-injection-wet.toml` (a flux of zero lost 4.3 % in 0.15 s;
    /// the ghost colour itself gained 16 % in 0.3 s). Without grains the scheme conserves to
    /// round-off. Around moving grains the fluxes stay upwind: there the surface itself
    /// crosses the faces, and the ghost colour it brings is the interface the grain carries
    /// (with the fluid cell's colour instead, the 30 degree floating disk sank to -1.07 R
    /// instead of -0.87 R).
    #[allow(clippy::too_many_arguments)]
    pub fn advect(
        &mut self,
        block: &Block,
        dims: usize,
        c: &mut [f64],
        u: &[Vec<f64>; 3],
        dt: f64,
        fill: &mut dyn FnMut(&mut [f64]),
        inside: &[bool],
    ) {
        let h = block.h;
        let s = block.stride();
        par_for_each(block, block.n, &mut self.cc, |_, _, _, id, out| *out = if c[id] > 0.5 { 1.0 } else { 0.0 });
        let k = self.steps as usize;
        for sweep in 0..dims {
            let d = (k + sweep) % dims;
            fill(c);
            // Fluxes through the faces normal to d.
            {
                let cr = &*c;
                let ud = &u[d];
                par_for_each(block, face_counts(block, d), &mut self.flux, |_, _, _, f, out| {
                    let vel = ud[f];
                    if vel == 0.0 {
                        *out = 0.0;
                        return;
                    }
                    let w = (vel.abs() * dt / h).min(1.0);
                    let (up, down) = if vel > 0.0 { (f - s[d], f) } else { (f, f - s[d]) };
                    if !inside.is_empty() && inside[up] != inside[down] {
                        let fluid = if inside[up] { down } else { up };
                        *out = vel.signum() * w * cr[fluid];
                        return;
                    }
                    let cu = cr[up];
                    let vol = if cu <= EMPTY {
                        0.0
                    } else if cu >= 1.0 - EMPTY {
                        w
                    } else {
                        let n = myc_normal(cr, up, s, dims);
                        if n == [0.0; 3] {
                            cu * w
                        } else {
                            let p = Plane::from_fraction(n, cu);
                            let mut lo = [0.0; 3];
                            let mut wid = [1.0; 3];
                            lo[d] = if vel > 0.0 { 1.0 - w } else { 0.0 };
                            wid[d] = w;
                            p.volume_in(lo, wid)
                        }
                    };
                    *out = vel.signum() * vol;
                });
            }
            let (flux, cc, ud) = (&self.flux, &self.cc, &u[d]);
            par_for_each(block, block.n, c, |_, _, _, id, out| {
                let div = (ud[id + s[d]] - ud[id]) * dt / h;
                let v = *out - (flux[id + s[d]] - flux[id]) + cc[id] * div;
                *out = v.clamp(0.0, 1.0);
            });
        }
        fill(c);
        self.steps += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::boundary::fill_cell_ghosts;
    use crate::domain::FlowDomain;
    use wetpack_grid::{BoundaryKind, CellMask, FaceBoundaries};

    /// A sphere carried once diagonally through a periodic 3D box: the 3D PLIC and normal
    /// paths conserve volume to round-off, stay in [0, 1] and keep the shape.
    #[test]
    fn sphere_translation_in_3d_conserves_volume() {
        let n = 24;
        let block = Block::single([1.0; 3], [n; 3], [0.0; 3]).unwrap();
        let dom = FlowDomain::new(
            block.clone(),
            FaceBoundaries([BoundaryKind::Periodic; 6]),
            [[0.0; 3]; 6],
            &CellMask::all_open(&block),
            false,
            &[],
            0.0,
        )
        .unwrap();
        let h = block.h;
        let mut c = vec![0.0; block.len()];
        let m = 12;
        for (i, j, k) in block.owned() {
            let ctr = block.centre(i, j, k);
            let mut inside = 0;
            for q in 0..m {
                for p in 0..m {
                    for o in 0..m {
                        let x = [o, p, q].map(|v| (v as f64 + 0.5) / m as f64 - 0.5);
                        let d2: f64 = (0..3).map(|a| (ctr[a] + x[a] * h - 0.5).powi(2)).sum();
                        inside += (d2 <= 0.2 * 0.2) as usize;
                    }
                }
            }
            c[block.idx(i, j, k)] = inside as f64 / (m * m * m) as f64;
        }
        let c0 = c.clone();
        let u = [vec![1.0; block.len()], vec![1.0; block.len()], vec![1.0; block.len()]];
        let steps = (1.0 / (0.4 * h)).ceil() as usize;
        let dt = 1.0 / steps as f64;
        let mut adv = VofAdvection::new(&block);
        let mut fill = |f: &mut [f64]| fill_cell_ghosts(&dom, f);
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        for _ in 0..steps {
            adv.advect(&block, 3, &mut c, &u, dt, &mut fill, &[]);
            for (i, j, k) in block.owned() {
                lo = lo.min(c[block.idx(i, j, k)]);
                hi = hi.max(c[block.idx(i, j, k)]);
            }
        }
        let (mut e, mut v0, mut v1) = (0.0, 0.0, 0.0);
        for (i, j, k) in block.owned() {
            let id = block.idx(i, j, k);
            e += (c[id] - c0[id]).abs();
            v0 += c0[id];
            v1 += c[id];
        }
        assert!(((v1 - v0) / v0).abs() < 1e-12, "volume error {}", (v1 - v0) / v0);
        assert!(lo >= 0.0 && hi <= 1.0);
        assert!(e / v0 < 0.15, "shape error E1 = {}", e / v0);
    }
}
