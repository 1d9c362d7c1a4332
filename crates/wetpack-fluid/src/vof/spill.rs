//! Phase 1 that the ghost colour of grains puts into the fluid, and taking it back: beside
//! each fixed grain, along the interface away from moving ones (docs/method.md, section 3,
//! "The colour at grain surfaces").
//!
//! Around a moving grain the colour is carried upwind from the ghost: the flux out of a grain
//! cell into an open cell is cut from the ghost's continued interface, which is what keeps a
//! grain at its contact angle, but the ghost is refilled before every sweep, so what leaves it
//! is new phase 1 and what enters it is lost. A cell the grain uncovers keeps its ghost
//! colour; a cell it covers leaves the fluid with the colour it holds. The phase-1 volume
//! these add to the open cells in a step is
//!
//! ```text
//! S = sum over faces (grain cell, open cell) of the flux into the open cell
//!   + sum over uncovered cells of c - sum over covered cells of c.
//! ```
//!
//! `S` is taken back in the same step. Around fixed grains each grain's share is taken back
//! from the open cells within two cells of its surface, in proportion to `c (1 - c)`: the water
//! is conserved where it was made. Around moving grains, whose cover events come in whole
//! cells and would jolt the menisci beside them, `S` is taken back from the open interfacial
//! cells more than two cells from every grain, in proportion to `c (1 - c)`: a global
//! correction that keeps the total and leaves the menisci at the grains as the ghost shaped
//! them, but not the local distribution ([`GrainSpill::settled`] is its size).

use super::solid::{GrainCell, SolidWetting};
use wetpack_grid::Block;

/// Passes that hand on what clamping to [0, 1] left over.
const PASSES: usize = 3;

/// The account of the phase 1 the ghost of moving grains puts into the fluid.
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
pub struct GrainSpill {
    /// Phase-1 volume put into the open cells since the last settling, cell volumes.
    #[serde(skip)]
    pending: f64,
    /// Fixed grains: each grain's account is taken back beside it ([`GrainSpill::settle`]).
    pub local: bool,
    /// Per grain, its account when `local`, cell volumes.
    #[serde(skip)]
    per_grain: Vec<f64>,
    /// Phase-1 volume the grains' surfaces put into the open cells (negative: took out) and
    /// that was taken back away from them, summed with its sign over the run, cell volumes:
    /// what the volume would be off by without the global correction.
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
}

impl GrainSpill {
    /// After a sweep along an axis of stride `stride`: add the fluxes (`flux[f]`, phase-1
    /// volume in cell volumes through the low face of cell `f`, positive along the axis)
    /// through the faces between the grains' cells next to the fluid and `open` cells.
    pub fn add_fluxes(&mut self, sw: &SolidWetting, open: &dyn Fn(usize) -> bool, flux: &[f64], stride: usize) {
        if self.local {
            self.per_grain.resize(sw.groups(), 0.0);
        }
        for cell in sw.cells.iter().take_while(|c| c.depth == 1) {
            let id = cell.id;
            let mut add = 0.0;
            if open(id + stride) {
                add += flux[id + stride];
            }
            if open(id - stride) {
                add -= flux[id];
            }
            match self.per_grain.get_mut(cell.group as usize).filter(|_| self.local) {
                Some(account) => *account += add,
                None => self.pending += add,
            }
        }
    }

    /// The grains moved from the cells `before` to `now`: a cell uncovered keeps its ghost
    /// colour and now counts, a cell newly covered no longer counts. The first grains set
    /// (`before` empty) only define the fluid: nothing is booked.
    pub fn exchange(&mut self, fluid: &[bool], inside: &[bool], c: &[f64], before: &[usize], now: &[GrainCell]) {
        if before.is_empty() {
            return;
        }
        self.mark.resize(c.len(), false);
        for &id in before {
            self.mark[id] = true;
        }
        for g in now {
            if !self.mark[g.id] {
                self.pending -= c[g.id];
            }
        }
        for &id in before {
            self.mark[id] = false;
            if fluid[id] && !inside[id] {
                self.pending += c[id];
            }
        }
    }

    /// Take the accounts back: fixed grains' beside each grain first; then the rest, and the account of moving grains, from
    /// the open interfacial cells more than two cells from every grain of `sw` (`open(id)`:
    /// the colour of `id` counts), in proportion to `c (1 - c)`, each cell kept in [0, 1];
    /// where there are none, from those beside the grains. Ordered passes over the cells, so
    /// the result does not depend on threads.
    pub fn settle(&mut self, b: &Block, sw: &SolidWetting, open: &dyn Fn(usize) -> bool, c: &mut [f64]) {
        if self.local {
            self.settle_beside(sw, c);
        }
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

    /// Take each fixed grain's account back from the open cells within two cells of its
    /// surface, in proportion to `c (1 - c)` (else to the colour of the phase in excess), each
    /// kept in [0, 1]; what finds no room joins the global account.
    fn settle_beside(&mut self, sw: &SolidWetting, c: &mut [f64]) {
        for (g, account) in self.per_grain.iter_mut().enumerate() {
            let mut left = std::mem::take(account);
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
