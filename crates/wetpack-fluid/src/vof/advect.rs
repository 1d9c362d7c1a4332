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
    /// Phase 1 inside grains, per cell (in cell volumes; empty until grains are set): the
    /// colour the cell held when a grain covered it, changed since by what the fictitious flow
    /// carries in and out ([`VofAdvection::exchange_banks`]).
    bank: Vec<f64>,
    /// Whether each cell's bank is open (it lies inside a grain).
    banked: Vec<bool>,
    /// Whether the grains are held fixed.
    fixed: bool,
    /// Steps advected (selects the sweep order).
    pub steps: u64,
}

impl VofAdvection {
    /// Work arrays for `block`.
    pub fn new(block: &Block) -> Self {
        VofAdvection {
            flux: vec![0.0; block.len()],
            cc: vec![0.0; block.len()],
            bank: Vec::new(),
            banked: Vec::new(),
            fixed: false,
            steps: 0,
        }
    }

    /// Advance `c` by `dt` with face velocities `u`; `fill` fills c's ghost cells.
    /// `inside[id]` marks the cells inside grains (empty: none), whose colour `c` is a ghost
    /// that carries the grain's contact angle. The fictitious flow the forcing leaves through
    /// a fixed grain's surface cells carries phase 1 too, so each cell of a fixed grain also
    /// keeps a conserved colour of its own, its bank ([`VofAdvection::banked_volume`]): a face
    /// between a fluid cell and a grain cell, or between two grain cells, carries the upwind
    /// cell's colour (the fluid's `c`, or the grain cell's bank) by the donor-cell rule, and the
    /// bank changes by the fluxes alone. With `u` discretely divergence free in every cell, the
    /// grain cells' included (the coupling hands the projected field over), the banks stay
    /// within one cell volume, and phase 1 in the fluid cells plus the banks is conserved to
    /// round-off, and the ghost colour never enters the fluid (docs/method.md,
    /// section 3, "The colour at grain surfaces"). Around moving grains the fluxes stay upwind
    /// from the PLIC planes, the ghosts' included, and there are no banks: the surface itself
    /// crosses the faces, and the ghost colour it brings is the interface the grain carries
    /// (with the fluid cell's colour instead, the 30 degree floating disk sank to -1.07 R
    /// instead of -0.87 R; with banks, which also gave the cells a grain uncovers their bank,
    /// to -0.98 R).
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
        let held = self.fixed && !inside.is_empty();
        assert!(!held || self.bank.len() == c.len(), "grain cells set without their banks");
        par_for_each(block, block.n, &mut self.cc, |_, _, _, id, out| {
            *out = if c[id] > 0.5 && !(held && inside[id]) { 1.0 } else { 0.0 };
        });
        let k = self.steps as usize;
        for sweep in 0..dims {
            let d = (k + sweep) % dims;
            fill(c);
            // Fluxes through the faces normal to d.
            {
                let cr = &*c;
                let ud = &u[d];
                let bank = &self.bank;
                par_for_each(block, face_counts(block, d), &mut self.flux, |_, _, _, f, out| {
                    let vel = ud[f];
                    if vel == 0.0 {
                        *out = 0.0;
                        return;
                    }
                    let w = (vel.abs() * dt / h).min(1.0);
                    let (up, down) = if vel > 0.0 { (f - s[d], f) } else { (f, f - s[d]) };
                    if held && (inside[up] || inside[down]) {
                        let donor = if inside[up] { bank[up] } else { cr[up] };
                        *out = vel.signum() * w * donor;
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
                if !(held && inside[id]) {
                    let div = (ud[id + s[d]] - ud[id]) * dt / h;
                    *out = (*out - (flux[id + s[d]] - flux[id]) + cc[id] * div).clamp(0.0, 1.0);
                }
            });
            if held {
                // No divergence term and no clamp: the interior of a grain is not divergence
                // free (its faces take the rigid motion after the projection), and a bank is a
                // volume, not a fraction; donor-cell outflow keeps it >= 0 at CFL <= 1/2 per
                // sweep.
                par_for_each(block, block.n, &mut self.bank, |_, _, _, id, out| {
                    if inside[id] {
                        *out -= flux[id + s[d]] - flux[id];
                    }
                });
            }
        }
        fill(c);
        self.steps += 1;
    }

    /// The grains now cover the cells `now` (`inside` marks them); before, they covered
    /// `before`; `fixed`: they do not move, and their cells keep banks. A cell uncovered takes
    /// its bank as its colour; a cell newly covered opens its bank with the colour it holds,
    /// before its ghost colour replaces it. Phase 1 moves between the fluid and the banks, none
    /// is made or lost. Moving grains keep no banks.
    pub fn exchange_banks(&mut self, c: &mut [f64], before: &[usize], now: &[usize], inside: &[bool], fixed: bool) {
        self.fixed = fixed;
        if !fixed {
            self.bank.clear();
            self.banked.clear();
            return;
        }
        if self.bank.len() != c.len() {
            self.bank = vec![0.0; c.len()];
            self.banked = vec![false; c.len()];
        }
        for &id in before {
            if !inside[id] && self.banked[id] {
                c[id] = self.bank[id];
                self.bank[id] = 0.0;
                self.banked[id] = false;
            }
        }
        for &id in now {
            if !self.banked[id] {
                self.bank[id] = c[id];
                self.banked[id] = true;
            }
        }
    }

    /// The banks' phase-1 volume, in cell volumes (0 without fixed grains).
    pub fn banked_volume(&self, block: &Block, inside: &[bool]) -> f64 {
        if self.bank.is_empty() || inside.is_empty() {
            return 0.0;
        }
        crate::loops::par_sum(block, block.n, |_, _, _, id| if inside[id] { self.bank[id] } else { 0.0 })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::boundary::fill_cell_ghosts;
    use crate::domain::FlowDomain;
    use wetpack_grid::BoundaryKind;

    /// A sphere carried once diagonally through a periodic 3D box: the 3D PLIC and normal
    /// paths conserve volume to round-off, stay in [0, 1] and keep the shape.
    #[test]
    fn sphere_translation_in_3d_conserves_volume() {
        let n = 24;
        let block = Block::single([1.0; 3], [n; 3], [0.0; 3]).unwrap();
        let dom = FlowDomain::boxed(block.clone(), BoundaryKind::Periodic).unwrap();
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
