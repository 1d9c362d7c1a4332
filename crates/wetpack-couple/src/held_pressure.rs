//! The pressure inside grains (docs/method.md section 3, "The pressure inside grains").
//!
//! A cell whose every face the implicit forcing holds at its target (weight
//! [`crate::forcing::MAX_WEIGHT`], or a wall) is a *held cell*: no fluid face touches it, so its
//! pressure moves no fluid. The projections still add their increment to it, step after step,
//! and the target field is not divergence free near a grain's surface (ghost faces, the faces
//! two grains share), so the pressure of held cells wanders without bound. It enters the load
//! of a grain through the forcing: on the faces one grain covers alone, `sum_f V grad p`
//! telescopes to the pressure of the fluid around it, but on the faces two grains share, each
//! grain's share `s_if V grad p` reads the held cells' pressure. Two disks in contact then push
//! each other with forces that have nothing to do with the fluid.
//!
//! After every coupled step the held cells take the discrete harmonic extension of the
//! pressure around them, `sum_nb (p_nb - p_c) = 0` over the neighbours across faces that are
//! not walls, solved by successive over-relaxation from their last values:
//!
//! ```text
//! p_c <- p_c + omega (mean_nb p_nb - p_c),   omega = 1.5,
//! ```
//!
//! until the largest change of a sweep is below [`TOLERANCE`] of the range of the pressure
//! around them, or after [`MAX_SWEEPS`] sweeps. Only the held cells of grains that share a
//! face with another grain are extended ([`HeldPressure::extend_shared`]): grains that share
//! faces then feel, at their contact, the pressure the surrounding fluid continues there. A
//! grain alone would feel the same load to round-off (its forced faces telescope), so its
//! cells are left as they are.

use crate::cover::Cover;
use crate::forcing::MAX_WEIGHT;
use wetpack_fluid::halo::periodic_cells;
use wetpack_fluid::viscous::PenaltyFace;
use wetpack_fluid::FlowDomain;

/// Over-relaxation factor of the sweeps.
pub const OMEGA: f64 = 1.5;

/// Largest change of the last sweep, relative to the range of the pressure around the held
/// cells.
pub const TOLERANCE: f64 = 1e-6;

/// Most sweeps in one extension.
pub const MAX_SWEEPS: usize = 200;

/// A face's summed fraction above its grain's own by this factor: another grain covers it too
/// (the fractions are single precision).
const SHARED: f64 = 1.0 + 1e-6;

/// Bit of a cell whose pressure is extended (bits 0-2: its lower face in x, y, z is held).
const HELD_CELL: u8 = 1 << 3;

/// Scratch of the extension: the held faces' marks and the held cells, kept between steps.
#[derive(Debug, Clone, Default)]
pub struct HeldPressure {
    marks: Vec<u8>,
    cells: Vec<usize>,
    /// The neighbours of the held cells across faces that are not walls, cell after cell in
    /// the order of `cells` (those of `cells[k]` at `first[k]..first[k + 1]`).
    around: Vec<usize>,
    /// Where each held cell's neighbours start in `around`, and their end.
    first: Vec<usize>,
    /// Per grain, whether another grain covers part of one of its faces' control volumes.
    shared: Vec<bool>,
}

impl HeldPressure {
    /// [`HeldPressure::extend`] over the held faces of the grains (of `grains` in `cover`)
    /// that share a face's control volume with another grain: the summed fraction of one of
    /// their faces exceeds their own.
    pub fn extend_shared(
        &mut self,
        dom: &FlowDomain,
        cover: &Cover,
        grains: usize,
        penalty: &[Vec<PenaltyFace>; 3],
        p: &mut [f64],
    ) -> usize {
        let mut shared = std::mem::take(&mut self.shared);
        shared.clear();
        shared.resize(grains, false);
        for (g, flag) in shared.iter_mut().enumerate() {
            *flag = cover.per_grain.get(g).is_some_and(|list| {
                list.iter().any(|e| {
                    let slot = e.slot as usize;
                    slot < 3 && cover.record(slot, e.idx as usize).is_some_and(|r| r.lambda > e.frac as f64 * SHARED)
                })
            });
        }
        let counts = |a: usize, idx: usize| cover.record(a, idx).is_some_and(|r| shared[r.grain as usize]);
        let sweeps = if shared.contains(&true) { self.extend(dom, penalty, &counts, p) } else { 0 };
        self.shared = shared;
        sweeps
    }

    /// Replace the pressure `p` of the held cells of `penalty` (the implicit forcing's faces;
    /// only those for which `counts(axis, face)` holds) by the harmonic extension of the
    /// pressure around them; returns the sweeps taken (0 when no cell is held).
    pub fn extend(
        &mut self,
        dom: &FlowDomain,
        penalty: &[Vec<PenaltyFace>; 3],
        counts: &dyn Fn(usize, usize) -> bool,
        p: &mut [f64],
    ) -> usize {
        let b = &dom.block;
        let s = b.stride();
        let dims = dom.dims;
        self.marks.clear();
        self.marks.resize(b.len(), 0);
        for (a, faces) in penalty.iter().enumerate().take(dims) {
            for pf in faces.iter().filter(|pf| pf.weight >= MAX_WEIGHT && counts(a, pf.idx)) {
                self.marks[pf.idx] |= 1 << a;
            }
        }
        let held = |marks: &[u8], a: usize, face: usize| marks[face] & (1 << a) != 0 || !dom.is_unknown(a, face);
        let n = b.n.map(|v| v as isize);
        self.cells.clear();
        for (a, faces) in penalty.iter().enumerate().take(dims) {
            for pf in faces.iter().filter(|pf| pf.weight >= MAX_WEIGHT && counts(a, pf.idx)) {
                for c in [pf.idx, pf.idx - s[a]] {
                    let ijk = b.ijk_of(c);
                    let owned = (0..3).all(|q| ijk[q] >= 0 && ijk[q] < n[q]);
                    if !owned || !dom.fluid[c] || self.marks[c] & HELD_CELL != 0 {
                        continue;
                    }
                    if (0..dims).all(|q| held(&self.marks, q, c) && held(&self.marks, q, c + s[q])) {
                        self.marks[c] |= HELD_CELL;
                        self.cells.push(c);
                    }
                }
            }
        }
        if self.cells.is_empty() {
            return 0;
        }
        self.cells.sort_unstable();
        self.around.clear();
        self.first.clear();
        for &c in &self.cells {
            self.first.push(self.around.len());
            self.around.extend(neighbours(dom, c));
        }
        self.first.push(self.around.len());
        let periodic = dom.periodic.iter().any(|&q| q);
        if periodic {
            periodic_cells(b, dom.periodic, p);
        }
        // The range of the pressure the held cells are extended from.
        let (mut lo, mut hi) = (f64::MAX, f64::MIN);
        for &nb in self.around.iter().filter(|&&nb| self.marks[nb] & HELD_CELL == 0) {
            lo = lo.min(p[nb]);
            hi = hi.max(p[nb]);
        }
        let tol = TOLERANCE * (hi - lo).max(0.0);
        for sweep in 1..=MAX_SWEEPS {
            let mut change: f64 = 0.0;
            for (k, &c) in self.cells.iter().enumerate() {
                let (mut sum, mut count) = (0.0, 0.0);
                for &nb in &self.around[self.first[k]..self.first[k + 1]] {
                    sum += p[nb];
                    count += 1.0;
                }
                if count > 0.0 {
                    let d = OMEGA * (sum / count - p[c]);
                    p[c] += d;
                    change = change.max(d.abs());
                }
            }
            if periodic {
                periodic_cells(b, dom.periodic, p);
            }
            if change <= tol {
                return sweep;
            }
        }
        MAX_SWEEPS
    }

    /// The cells extended by the last [`HeldPressure::extend`], ascending.
    pub fn cells(&self) -> &[usize] {
        &self.cells
    }
}

/// The neighbours of cell `c` across the faces that are not walls.
fn neighbours(dom: &FlowDomain, c: usize) -> impl Iterator<Item = usize> + '_ {
    let s = dom.block.stride();
    (0..dom.dims)
        .flat_map(move |q| [(c, c - s[q]), (c + s[q], c + s[q])].map(|(face, nb)| (q, face, nb)))
        .filter(move |&(q, face, _)| dom.is_unknown(q, face))
        .map(|(_, _, nb)| nb)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::verification::domain;
    use wetpack_grid::BoundaryKind::Wall;

    /// The faces of a square of `side` x `side` cells with its lower corner at (`i0`, `j0`),
    /// held.
    fn held_square(dom: &FlowDomain, i0: isize, j0: isize, side: isize) -> [Vec<PenaltyFace>; 3] {
        let b = &dom.block;
        let mut pen: [Vec<PenaltyFace>; 3] = Default::default();
        for i in i0..=i0 + side {
            for j in j0..=j0 + side {
                let face = || PenaltyFace { idx: b.idx(i, j, 0), weight: MAX_WEIGHT, target: 0.0, inertia: 0.0 };
                if j < j0 + side {
                    pen[0].push(face());
                }
                if i < i0 + side {
                    pen[1].push(face());
                }
            }
        }
        pen
    }

    /// A square of 6 x 6 held cells in a linear pressure field, its inside scrambled: the
    /// extension gives back the linear field (discretely harmonic) to the tolerance, touches no
    /// other cell, and finds exactly the 36 cells.
    #[test]
    fn held_cells_take_the_harmonic_extension() {
        let n = 20;
        let h = 1.0 / n as f64;
        let dom = domain([1.0, 1.0, h], [n, n, 1], [Wall; 6]);
        let b = dom.block.clone();
        let pen = held_square(&dom, 7, 5, 6);
        let linear = |i: isize, j: isize| 3.0 + 2.0 * i as f64 - 0.7 * j as f64;
        let mut p = vec![0.0; b.len()];
        for (i, j, k) in b.owned() {
            p[b.idx(i, j, k)] = linear(i, j);
        }
        let before = p.clone();
        for (q, (i, j)) in (7..13).flat_map(|i| (5..11).map(move |j| (i, j))).enumerate() {
            p[b.idx(i, j, 0)] = if q % 2 == 0 { 1e4 } else { -3e3 };
        }
        let mut ext = HeldPressure::default();
        let sweeps = ext.extend(&dom, &pen, &|_, _| true, &mut p);
        assert_eq!(ext.cells().len(), 36);
        assert!(sweeps > 1 && sweeps < MAX_SWEEPS, "{sweeps} sweeps");
        let range = 2.0 * 19.0 + 0.7 * 19.0;
        for (i, j, k) in b.owned() {
            let c = b.idx(i, j, k);
            if ext.cells().contains(&c) {
                // The error left after the last sweep, at most a few sweeps' changes.
                assert!((p[c] - linear(i, j)).abs() < 1e-4 * range, "({i}, {j}): {} against {}", p[c], linear(i, j));
            } else {
                assert_eq!(p[c].to_bits(), before[c].to_bits(), "({i}, {j}) changed");
            }
        }
    }

    /// Faces held on only some sides leave a cell alone: a row of held x faces holds no cell.
    #[test]
    fn cells_with_a_free_face_are_not_held() {
        let n = 10;
        let h = 1.0 / n as f64;
        let dom = domain([1.0, 1.0, h], [n, n, 1], [Wall; 6]);
        let b = &dom.block;
        let mut pen: [Vec<PenaltyFace>; 3] = Default::default();
        for i in 2..8 {
            pen[0].push(PenaltyFace { idx: b.idx(i, 4, 0), weight: MAX_WEIGHT, target: 0.0, inertia: 0.0 });
        }
        let mut p = vec![1.0; b.len()];
        let mut ext = HeldPressure::default();
        assert_eq!(ext.extend(&dom, &pen, &|_, _| true, &mut p), 0);
        assert!(ext.cells().is_empty());
    }
}
