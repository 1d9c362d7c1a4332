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
use super::solid::{block, GrainCell, SolidWetting};
use super::spill::GrainSpill;
use crate::diagnostics::BODY_COLOUR;
use crate::loops::{face_counts, par_for_each};
use wetpack_grid::Block;

/// Below this, a cell counts as empty; above 1 - this, as full.
pub const EMPTY: f64 = 1e-12;

/// The grains as the colour advection sees them.
#[derive(Clone, Copy)]
pub struct GrainColour<'a> {
    /// Per padded cell, whether it lies inside a grain (its colour is a ghost).
    pub inside: &'a [bool],
    /// Per padded cell, whether it is a fluid cell of the grid (masked solids are not).
    pub fluid: &'a [bool],
    /// The grains' cells, layered, and the open cells around each grain.
    pub wetting: &'a SolidWetting,
    /// Per padded cell, its index in `wetting.cells` (`u32::MAX`: none).
    pub listed: &'a [u32],
}

impl GrainColour<'_> {
    /// Whether the colour of cell `id` counts: a fluid cell outside every grain.
    pub fn open(&self, id: usize) -> bool {
        self.fluid[id] && !self.inside[id]
    }

    /// For a grain cell `id`, the range the colour of its outflow into the fluid is kept in
    /// (the advection applies it where the grains are fixed): [`non_wetting_bound`] of the
    /// open colours `c` in the cells next to it (strides `s`). Through a fixed grain's surface
    /// only the fictitious flow passes; cut from the ghost's continued interface alone, its
    /// flux into a speck of the non-wetting phase beside the grain grows the speck, whose
    /// interface the ghost then continues: on a fixed sphere at 120 degrees such specks grew
    /// into fingers of water running down the sphere (docs/method.md, section 3, "The
    /// non-wetting side of the pump, bounded"). None: not a grain cell.
    pub fn ghost_bound(&self, c: &[f64], id: usize, s: [usize; 3], dims: usize) -> Option<[f64; 2]> {
        if !self.inside[id] {
            return None;
        }
        let theta = self.wetting.cells.get(*self.listed.get(id)? as usize)?.theta;
        let mut range = [f64::INFINITY, f64::NEG_INFINITY];
        for o in block(dims, 1) {
            let nb = (id as isize + (0..3).map(|a| o[a] * s[a] as isize).sum::<isize>()) as usize;
            if self.open(nb) {
                range = [range[0].min(c[nb]), range[1].max(c[nb])];
            }
        }
        (range[0] <= range[1]).then(|| non_wetting_bound(range, theta))
    }
}

/// The range of colour a grain's ghost may hand to the fluid, from the range `range` = [lo, hi]
/// of the open colours beside it and the contact angle `theta` (radians, through phase 1).
/// Continued into the solid, an interface meeting it at theta holds a wedge of 180 - theta
/// of phase 1 where the fluid holds theta, so a ghost cell rightly holds no more of the
/// non-wetting phase than the fluid beside it:
///
/// ```text
/// theta > 90:  c <= hi,     theta < 90:  c >= lo,     theta = 90: both.
/// ```
fn non_wetting_bound(range: [f64; 2], theta: f64) -> [f64; 2] {
    let right = std::f64::consts::FRAC_PI_2;
    [if theta <= right { range[0] } else { 0.0 }, if theta >= right { range[1] } else { 1.0 }]
}

/// Scratch and state of the colour advection.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct VofAdvection {
    /// Per cell, whether it held more than half phase 1 at the step's start (the `c_c` of the
    /// split's divergence term, 1 or 0).
    cc: Vec<bool>,
    /// What the ghost of the grains puts into the fluid, taken back away from them.
    pub spill: GrainSpill,
    /// Steps advected (selects the sweep order).
    pub steps: u64,
    /// Phase-1 volume carried out through the outlet faces, summed over the run, cell volumes.
    #[serde(default)]
    pub outflow: f64,
    /// The part of `outflow` that left from cells holding at least [`BODY_COLOUR`] of phase 1:
    /// the water's body, not the traces the oil carries out (the breakthrough test's, by what
    /// left), cell volumes.
    #[serde(default)]
    pub body_outflow: f64,
    /// Per axis, the outlet faces with the sign of the outward direction along the axis
    /// ([`VofAdvection::set_outlets`]; None until set, and after a restart).
    #[serde(skip)]
    outlets: Option<[Vec<(usize, f64)>; 3]>,
}

impl VofAdvection {
    /// Work arrays for `block`.
    pub fn new(block: &Block) -> Self {
        VofAdvection {
            cc: vec![false; block.len()],
            spill: GrainSpill::default(),
            steps: 0,
            outflow: 0.0,
            body_outflow: 0.0,
            outlets: None,
        }
    }

    /// The outlet faces whose phase-1 fluxes [`VofAdvection::outflow`] sums: per axis `a`, the
    /// face indices `faces[a]` (the low face of the cell of that index) and `fluid`, which
    /// tells on which side of each the fluid lies. Kept once set (a domain's outlets do not
    /// change; a restart sets them again).
    pub fn set_outlets(&mut self, block: &Block, faces: &[Vec<usize>; 3], fluid: &[bool]) {
        if self.outlets.is_some() {
            return;
        }
        let s = block.stride();
        let outward =
            |a: usize, f: usize| if f >= s[a] && fluid.get(f - s[a]).copied().unwrap_or(false) { 1.0 } else { -1.0 };
        self.outlets = Some([0, 1, 2].map(|a| faces[a].iter().map(|&f| (f, outward(a, f))).collect()));
    }

    /// Advance `c` by `dt` with face velocities `u`; `fill` fills c's ghost cells; `flux` is a
    /// padded-cell scratch for the face fluxes (any values on entry, overwritten).
    /// `grains` marks the cells inside grains (None: none), whose colour `c` is a ghost that
    /// carries the grain's contact angle. Every face, those between a fluid cell and a grain
    /// cell included, carries the volume cut from its upwind cell's PLIC plane, the ghost's
    /// continued interface on the grain's side: that keeps the menisci at the grains' angles.
    /// What those fluxes put into the open cells, and what a moving grain uncovers and covers
    /// ([`VofAdvection::exchange`]), is booked to each grain and taken back near it
    /// ([`GrainSpill`]; docs/method.md, section 3, "The
    /// colour at grain surfaces").
    #[allow(clippy::too_many_arguments)]
    pub fn advect(
        &mut self,
        block: &Block,
        dims: usize,
        c: &mut [f64],
        u: &[Vec<f64>; 3],
        dt: f64,
        fill: &mut dyn FnMut(&mut [f64]),
        grains: Option<GrainColour>,
        flux: &mut [f64],
    ) {
        assert_eq!(flux.len(), block.len(), "the flux scratch is a padded-cell array");
        let h = block.h;
        let s = block.stride();
        par_for_each(block, block.n, &mut self.cc, |_, _, _, id, out| {
            *out = c[id] > 0.5;
        });
        let k = self.steps as usize;
        let held = grains.filter(|_| self.spill.fixed);
        for sweep in 0..dims {
            let d = (k + sweep) % dims;
            fill(c);
            // Fluxes through the faces normal to d.
            {
                let cr = &*c;
                let ud = &u[d];
                par_for_each(block, face_counts(block, d), &mut *flux, |_, _, _, f, out| {
                    let vel = ud[f];
                    if vel == 0.0 {
                        *out = 0.0;
                        return;
                    }
                    let w = (vel.abs() * dt / h).min(1.0);
                    let up = if vel > 0.0 { f - s[d] } else { f };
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
                    // A fixed grain's ghost gives an open cell no more of its non-wetting
                    // phase than the open cells beside the ghost hold.
                    let down = if vel > 0.0 { f } else { f - s[d] };
                    let bounded = held.filter(|g| g.open(down));
                    let vol = match bounded.and_then(|g| g.ghost_bound(cr, up, s, dims)) {
                        Some([lo, hi]) => vol.clamp(w * lo, w * hi),
                        None => vol,
                    };
                    *out = vel.signum() * vol;
                });
            }
            if let Some(outlets) = &self.outlets {
                for &(f, out) in &outlets[d] {
                    let v = out * flux[f];
                    self.outflow += v;
                    // Outward, the donor is the fluid side of the face (below it for out = 1).
                    let donor = if out > 0.0 { f - s[d] } else { f };
                    if v > 0.0 && c[donor] >= BODY_COLOUR {
                        self.body_outflow += v;
                    }
                }
            }
            if let Some(g) = grains {
                // Besides the open cells, the domain's inlets and outlets: phase 1 that an inlet
                // puts into a grain cell leaves it through the fictitious flow as the ghost's.
                self.spill.add_fluxes(g.wetting, &|id| !g.inside[id], &*flux, s[d]);
            }
            let (flux, cc, ud) = (&*flux, &self.cc, &u[d]);
            par_for_each(block, block.n, c, |_, _, _, id, out| {
                let div = (ud[id + s[d]] - ud[id]) * dt / h;
                let cc = if cc[id] { 1.0 } else { 0.0 };
                *out = (*out - (flux[id + s[d]] - flux[id]) + cc * div).clamp(0.0, 1.0);
            });
        }
        if let Some(g) = grains {
            self.spill.settle(block, g.wetting, &|id| g.open(id), c);
        }
        fill(c);
        self.steps += 1;
    }

    /// The grains now cover the cells `now` (`grains` marks them); before, they covered
    /// `before` (cell, grain). A cell uncovered keeps its ghost colour, a cell newly covered
    /// leaves the fluid with the colour it holds; both are booked to the grain
    /// ([`GrainSpill::exchange`]) and taken back near it after the next advection (`fixed`:
    /// the grains do not move, and each one's account is taken back within two cells of it).
    pub fn exchange(
        &mut self,
        c: &[f64],
        before: &[(usize, u32)],
        now: &[GrainCell],
        grains: GrainColour,
        fixed: bool,
    ) {
        self.spill.fixed = fixed;
        self.spill.exchange(grains.fluid, grains.inside, c, before, now);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::boundary::fill_cell_ghosts;
    use crate::domain::FlowDomain;
    use wetpack_grid::BoundaryKind;

    /// The flux out of a fixed grain's ghost into the fluid holds no more of the grain's
    /// non-wetting phase than the open cells beside the ghost: a full ghost cell of phase 1
    /// beside open cells of at most 0.9 gives 0.9 of the swept volume at 120 and 90 degrees,
    /// the whole of it at 60 (phase 1 wets the grain) and from a moving grain; the bound
    /// reads only open cells.
    #[test]
    fn ghost_outflow_keeps_the_non_wetting_bound() {
        use super::super::contact::ColourGhosts;
        use super::super::solid::{GrainCell, GrainSurface};
        let n = 20;
        let block = Block::single([n as f64, n as f64, 1.0], [n, n, 1], [0.0; 3]).unwrap();
        let dom = FlowDomain::boxed(block.clone(), BoundaryKind::Wall).unwrap();
        let (centre, r) = ([10.0, 10.0, 0.5], 4.0);
        for (deg, want) in [(120.0f64, 0.9), (60.0, 1.0), (90.0, 0.9)] {
            let cells: Vec<GrainCell> = block
                .owned()
                .filter(|&(i, j, k)| {
                    let x = block.centre(i, j, k);
                    (x[0] - centre[0]).hypot(x[1] - centre[1]) < r
                })
                .map(|(i, j, k)| GrainCell { id: block.idx(i, j, k), theta: deg.to_radians(), group: 0 })
                .collect();
            let mut ghosts = ColourGhosts::new([None; 6]);
            ghosts.set_grain_cells(&dom, &cells, &[GrainSurface { centre, radius: r, planar: true }]);
            let g = ghosts.grain_colour(&dom).expect("grains");
            let mut c = vec![0.0; block.len()];
            // The grain cell (13, 10) and its open neighbours (14, 9..=11).
            let ghost = block.idx(13, 10, 0);
            assert!(g.inside[ghost] && !g.inside[block.idx(14, 10, 0)]);
            c[ghost] = 1.0;
            for (j, v) in [(9, 0.2), (10, 0.5), (11, 0.9)] {
                c[block.idx(14, j, 0)] = v;
            }
            let s = block.stride();
            let lo = if deg <= 90.0 { 0.2 } else { 0.0 };
            let hi = if deg >= 90.0 { 0.9 } else { 1.0 };
            assert_eq!(g.ghost_bound(&c, ghost, s, 2), Some([lo, hi]), "{deg}");
            assert_eq!(g.ghost_bound(&c, block.idx(14, 10, 0), s, 2), None, "an open cell has no bound");
            // One x sweep last (steps = 1: y first, then x) at 0.4 cells per step, v = 0; a
            // moving grain's ghost carries its plane's cut, unbounded.
            for fixed in [true, false] {
                let u = [vec![1.0; block.len()], vec![0.0; block.len()], vec![0.0; block.len()]];
                let mut adv = VofAdvection::new(&block);
                adv.steps = 1;
                adv.spill.fixed = fixed;
                let mut flux = vec![0.0; block.len()];
                let mut fill = |f: &mut [f64]| fill_cell_ghosts(&dom, f);
                let mut c = c.clone();
                adv.advect(&block, 2, &mut c, &u, 0.4, &mut fill, Some(g), &mut flux);
                let into = flux[block.idx(14, 10, 0)];
                let want = if fixed { want } else { 1.0 };
                assert!((into - 0.4 * want).abs() < 1e-12, "{deg}, fixed {fixed}: {into}");
            }
        }
    }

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
        let mut flux = vec![0.0; block.len()];
        let mut fill = |f: &mut [f64]| fill_cell_ghosts(&dom, f);
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        for _ in 0..steps {
            adv.advect(&block, 3, &mut c, &u, dt, &mut fill, None, &mut flux);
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

    /// Phase 1 carried out through an outlet is counted: what the owned cells hold plus the
    /// outflow stays the start volume, and a blob swept wholly through the outlet is counted
    /// whole.
    #[test]
    fn outflow_through_an_outlet_is_counted() {
        use wetpack_grid::{CellMask, FaceBoundaries};
        let h = 1e-3;
        let block = Block::single([20.0 * h, 5.0 * h, h], [20, 5, 1], [0.0; 3]).unwrap();
        let mask = CellMask::all_open(&block);
        let mut bc = [BoundaryKind::Wall; 6];
        bc[1] = BoundaryKind::Outlet { pressure: 0.0 };
        let dom = FlowDomain::new(block.clone(), FaceBoundaries(bc), [[0.0; 3]; 6], &mask, false, &[], 0.0).unwrap();
        let mut c = vec![0.0; block.len()];
        for j in 1..4 {
            c[block.idx(13, j, 0)] = 0.5;
            for i in 14..18 {
                c[block.idx(i, j, 0)] = 1.0;
            }
        }
        let owned = |c: &[f64]| block.owned().map(|(i, j, k)| c[block.idx(i, j, k)]).sum::<f64>();
        let v0 = owned(&c);
        let speed = 1e-3;
        let u = [vec![speed; block.len()], vec![0.0; block.len()], vec![0.0; block.len()]];
        let dt = 0.4 * h / speed;
        let mut adv = VofAdvection::new(&block);
        let mut flux = vec![0.0; block.len()];
        adv.set_outlets(&block, &dom.outlets, &dom.fluid);
        let mut fill = |f: &mut [f64]| fill_cell_ghosts(&dom, f);
        for step in 0..25 {
            adv.advect(&block, 2, &mut c, &u, dt, &mut fill, None, &mut flux);
            let left = owned(&c) + adv.outflow;
            assert!((left - v0).abs() < 1e-12 * v0, "step {step}: {left} against {v0}");
        }
        assert!((adv.outflow - v0).abs() < 1e-12 * v0, "outflow {} of {v0}", adv.outflow);
        // The blob is the water's body: all of it left as such but the half cells' share
        // that left after they thinned below BODY_COLOUR.
        assert!(adv.body_outflow > 0.9 * v0 && adv.body_outflow <= adv.outflow, "body {}", adv.body_outflow);
        // Traces and diffuse colour below BODY_COLOUR that the flow carries out do not count
        // as the body.
        c.iter_mut().for_each(|v| *v = 0.0);
        for j in 1..4 {
            for i in 0..20 {
                c[block.idx(i, j, 0)] = if i % 2 == 0 { 1e-3 } else { 0.08 };
            }
        }
        let (out0, body0) = (adv.outflow, adv.body_outflow);
        for _ in 0..25 {
            adv.advect(&block, 2, &mut c, &u, dt, &mut fill, None, &mut flux);
        }
        assert!(adv.outflow - out0 > 0.02, "traces out {}", adv.outflow - out0);
        assert_eq!(adv.body_outflow, body0);
    }
}
