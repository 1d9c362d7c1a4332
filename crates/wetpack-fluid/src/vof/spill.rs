//! Phase 1 that the ghost colour of grains puts into the fluid, and taking it back near the
//! grain that put it there (docs/method.md, section 3, "The colour at grain surfaces").
//!
//! Around a grain the colour is carried upwind from the ghost: the flux out of a grain cell
//! into an open cell is cut from the ghost's continued interface, which is what keeps a grain
//! at its contact angle, but the ghost is refilled before every sweep, so what leaves it is
//! new phase 1 and what enters it is lost. A cell a moving grain uncovers keeps its ghost
//! colour; a cell it covers leaves the fluid with the colour it holds. The phase-1 volume
//! these add to the open cells in a step is booked to the grain that made it:
//!
//! ```text
//! S_g = sum over faces (g's cell, open cell or inlet or outlet) of the flux out of g's cell
//!     + sum over cells g uncovers of c - sum over cells g covers of c,
//! ```
//!
//! and taken back in the same step, in proportion to `c (1 - c)`, each cell kept in [0, 1]:
//!
//! - a fixed grain's from the open cells within two cells of its surface;
//! - a moving grain's from the open interfacial cells between 2.5 cells and 2.5 cells plus
//!   one radius from its surface ([`band_cells`]), then from those within two cells. Its
//!   cover events come in whole cells, and taken back at its contact line they jolt the
//!   menisci, whose capillary force moves the grain and makes more events (a free disk at a
//!   60-degree interface then wandered between -0.36 and -0.95 R); one band further out the
//!   contact line keeps the shape the ghost gives it.
//!
//! What finds no room near its grain is taken back from the open interfacial cells more than
//! two cells from every grain ([`GrainSpill::settled`] is its size).

use super::solid::{GrainCell, GrainSurface, SolidWetting};
use wetpack_grid::Block;

/// Passes that hand on what clamping to [0, 1] left over.
const PASSES: usize = 3;

/// Least colour of a cell that phase 1 is given back to.
const RECEIVES: f64 = 0.01;

/// The account of the phase 1 the ghost of grains puts into the fluid.
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
pub struct GrainSpill {
    /// Phase-1 volume to be taken back away from the grains, cell volumes.
    #[serde(skip)]
    pending: f64,
    /// Whether the grains are fixed: each account is taken back within two cells of its
    /// grain, not in the band (checkpointed: a restarted run tracks fixed grains no more).
    pub fixed: bool,
    /// Per grain, the phase-1 volume its surface put into the open cells and not yet taken
    /// back, cell volumes (between a move's booking and the next settling).
    per_grain: Vec<f64>,
    /// Phase-1 volume the grains' surfaces put into the open cells (negative: took out) that
    /// found no room beside its grain and was taken back away from every grain, summed with
    /// its sign over the run, cell volumes.
    pub settled: f64,
    /// Phase-1 volume that found no open interfacial cell to be taken from (or given to),
    /// summed over the run, cell volumes: what the scheme failed to conserve.
    pub unsettled: f64,
    /// Scratch, one flag per padded cell (all false between calls): the cells listed before a
    /// move, or the cells near a grain while settling.
    #[serde(skip)]
    mark: Vec<bool>,
    /// Scratch of [`GrainSpill::settle`]: the open interfacial cells, in the order of the
    /// owned cells. The cells a correction may change; clamping only shrinks the list.
    #[serde(skip)]
    interfacial: Vec<usize>,
    /// Scratch of [`GrainSpill::settle`]: the open interfacial cells of one grain's band.
    #[serde(skip)]
    band: Vec<usize>,
}

impl GrainSpill {
    /// After a sweep along an axis of stride `stride`: add the fluxes (`flux[f]`, phase-1
    /// volume in cell volumes through the low face of cell `f`, positive along the axis)
    /// through the faces between the grains' cells and the cells `outside` every grain: open
    /// cells, and the ghost cells of the domain's inlets and outlets (what an inlet puts into
    /// a grain cell is phase 1 that the ghost's fluxes will carry out as their own; what
    /// leaves a grain cell through an outlet was the ghost's).
    pub fn add_fluxes(&mut self, sw: &SolidWetting, outside: &dyn Fn(usize) -> bool, flux: &[f64], stride: usize) {
        self.per_grain.resize(sw.groups(), 0.0);
        // Deeper cells have no open neighbour, but may lie on an inlet.
        for cell in &sw.cells {
            let id = cell.id;
            let mut add = 0.0;
            if outside(id + stride) {
                add += flux[id + stride];
            }
            if outside(id - stride) {
                add -= flux[id];
            }
            self.book(cell.group, add);
        }
    }

    /// The grains moved from the cells `before` (id, grain) to `now`: a cell uncovered keeps
    /// its ghost colour and now counts, a cell newly covered no longer counts; each is booked
    /// to the grain that uncovered or covered it. The first grains set (`before` empty) only
    /// define the fluid: nothing is booked.
    pub fn exchange(&mut self, fluid: &[bool], inside: &[bool], c: &[f64], before: &[(usize, u32)], now: &[GrainCell]) {
        if before.is_empty() {
            return;
        }
        self.mark.resize(c.len(), false);
        for &(id, _) in before {
            self.mark[id] = true;
        }
        for g in now {
            if !self.mark[g.id] {
                self.book(g.group, -c[g.id]);
            }
        }
        for &(id, group) in before {
            self.mark[id] = false;
            if fluid[id] && !inside[id] {
                self.book(group, c[id]);
            }
        }
    }

    /// Add `v` to grain `group`'s account (to the global one where the grain has none).
    fn book(&mut self, group: u32, v: f64) {
        match self.per_grain.get_mut(group as usize) {
            Some(account) => *account += v,
            None => self.pending += v,
        }
    }

    /// Take the accounts back: each grain's near it; then what found no room there from the
    /// open interfacial cells more than two cells from every grain of `sw` (`open(id)`: the
    /// colour of `id` counts), in proportion to `c (1 - c)`, each cell kept in [0, 1]; where
    /// there are none, from those beside the grains. Ordered passes over the cells, so the
    /// result does not depend on threads.
    pub fn settle(&mut self, b: &Block, sw: &SolidWetting, open: &dyn Fn(usize) -> bool, c: &mut [f64]) {
        self.settle_near(b, sw, open, c);
        let mut left = std::mem::take(&mut self.pending);
        if left == 0.0 {
            return;
        }
        self.settled += left;
        self.mark.resize(c.len(), false);
        for g in 0..sw.groups() {
            sw.ring(g).iter().for_each(|&id| self.mark[id] = true);
        }
        // Only open interfacial cells carry a weight, and a pass only moves cells towards
        // 0 or 1, so the cells are listed once.
        self.interfacial.clear();
        self.interfacial
            .extend(b.owned().map(|(i, j, k)| b.idx(i, j, k)).filter(|&id| c[id] > 0.0 && c[id] < 1.0 && open(id)));
        for far_only in [true, false] {
            for _ in 0..PASSES {
                if left == 0.0 {
                    break;
                }
                let near = &self.mark;
                let weight = |id: usize, v: f64| {
                    if v <= 0.0 || v >= 1.0 || (far_only && near[id]) {
                        0.0
                    } else {
                        v * (1.0 - v)
                    }
                };
                match take_back(|| self.interfacial.iter().copied(), weight, left, c) {
                    Some(rest) => left = rest,
                    None => break,
                }
            }
        }
        self.unsettled += left;
        for g in 0..sw.groups() {
            sw.ring(g).iter().for_each(|&id| self.mark[id] = false);
        }
    }

    /// Take each grain's account back: a moving grain's from the open interfacial cells of its
    /// band ([`band_cells`]) first; then from the open cells within two cells of its surface,
    /// in proportion to `c (1 - c)` (else to the colour of the phase in excess), each kept in
    /// [0, 1]; what finds no room joins the global account.
    fn settle_near(&mut self, b: &Block, sw: &SolidWetting, open: &dyn Fn(usize) -> bool, c: &mut [f64]) {
        for (g, account) in self.per_grain.iter_mut().enumerate() {
            let mut left = std::mem::take(account);
            if left == 0.0 {
                continue;
            }
            if let Some(surface) = sw.surfaces.get(g).filter(|_| !self.fixed) {
                band_cells(b, surface, open, c, &mut self.band);
                for _ in 0..PASSES {
                    if left == 0.0 {
                        break;
                    }
                    match take_back(|| self.band.iter().copied(), |_, v| v * (1.0 - v), left, c) {
                        Some(rest) => left = rest,
                        None => break,
                    }
                }
            }
            let ring = sw.ring(g);
            for pass in 0..2 * PASSES {
                if left == 0.0 {
                    break;
                }
                let interface = pass < PASSES;
                let excess = left > 0.0;
                let weight = |v: f64| {
                    if interface {
                        v * (1.0 - v)
                    } else if excess {
                        v
                    } else {
                        1.0 - v
                    }
                };
                if let Some(rest) = take_back(|| ring.iter().copied(), |_, v| weight(v), left, c) {
                    left = rest;
                }
            }
            self.pending += left;
        }
    }
}

/// Take `left` (cell volumes of phase 1) out of `cells` in proportion to `weight(id, c)`,
/// each cell kept in [0, 1]; what clamping left over, or None where every weight is zero.
fn take_back<I: Iterator<Item = usize>>(
    cells: impl Fn() -> I,
    weight: impl Fn(usize, f64) -> f64,
    left: f64,
    c: &mut [f64],
) -> Option<f64> {
    // Phase 1 given back goes to cells that hold some (RECEIVES): given to the faint traces
    // and pure cells of the other phase it made specks of phase 1 in far pores.
    let weight = |id: usize, v: f64| if left < 0.0 && v < RECEIVES { 0.0 } else { weight(id, v) };
    let total: f64 = cells().map(|id| weight(id, c[id])).sum();
    if total <= 0.0 {
        return None;
    }
    let share = left / total;
    let mut rest = 0.0;
    for id in cells() {
        let w = weight(id, c[id]);
        if w > 0.0 {
            let want = share * w;
            let v = (c[id] - want).clamp(0.0, 1.0);
            rest += want - (c[id] - v);
            c[id] = v;
        }
    }
    Some(rest)
}

/// The open interfacial cells (0 < c < 1) of `b`'s owned cells whose centres lie between 2.5
/// cells and 2.5 cells plus one radius from `surface` (in the plane for a disk), listed into
/// `out` in index order.
fn band_cells(b: &Block, surface: &GrainSurface, open: &dyn Fn(usize) -> bool, c: &[f64], out: &mut Vec<usize>) {
    out.clear();
    let h = b.h;
    let (inner, outer) = (surface.radius + 2.5 * h, 2.0 * surface.radius + 2.5 * h);
    let lo_hi = |a: usize| {
        let flat = surface.planar && a == 2 || b.n[a] == 1;
        if flat {
            return (0, b.n[a] as isize - 1);
        }
        let x = surface.centre[a] - b.origin[a] - h * b.offset[a] as f64;
        let lo = ((x - outer) / h).floor().max(0.0) as isize;
        let hi = (((x + outer) / h).ceil() as isize).min(b.n[a] as isize - 1);
        (lo, hi)
    };
    let [(i0, i1), (j0, j1), (k0, k1)] = [lo_hi(0), lo_hi(1), lo_hi(2)];
    for k in k0..=k1 {
        for j in j0..=j1 {
            for i in i0..=i1 {
                let id = b.idx(i, j, k);
                if !(c[id] > 0.0 && c[id] < 1.0 && open(id)) {
                    continue;
                }
                let x = b.centre(i, j, k);
                let mut d2 = 0.0;
                for a in 0..3 {
                    if !(surface.planar && a == 2) {
                        d2 += (x[a] - surface.centre[a]).powi(2);
                    }
                }
                let d = d2.sqrt();
                if d >= inner && d <= outer {
                    out.push(id);
                }
            }
        }
    }
}
