//! Cell-list Verlet neighbour search.
//!
//! Grains are binned into cubic cells of edge at least `2 R_max + skin`; every pair closer than
//! `R_i + R_j + skin` is kept in a half list (each pair once, `i < j`) stored as compressed rows:
//! the partners of grain `i` are `partner[start[i]..start[i+1]]`, sorted. The list stays valid
//! until some grain has moved more than `skin / 2` since the last build, so it is rebuilt then;
//! the check runs every step after the positions move and before forces are evaluated, so no
//! contact is ever missed, however fast the grains move. Building is O(N): a counting sort into
//! cells and a search of the 27 (3D) or 9 (planar) neighbouring cells.
//!
//! The tangential history of each pair survives rebuilds: old and new rows are both sorted, so a
//! merge walk carries every history whose pair is still listed.

use crate::vec3::V3;
use rayon::prelude::*;

/// Verlet half list with per-pair tangential history.
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
pub struct NeighbourList {
    /// Skin distance, m.
    skin: f64,
    /// Row starts, `len = grains + 1`.
    start: Vec<usize>,
    /// Partner `j > i` of each pair.
    partner: Vec<u32>,
    /// Tangential history of each pair (the Mindlin spring), m.
    history: Vec<V3>,
    /// Owner `i` of each pair.
    owner: Vec<u32>,
    /// Number of builds so far.
    builds: usize,
    /// The grain count the list was last checked against ([`NeighbourList::checked`]); not
    /// stored, so a list read back from bytes is checked again before it is used.
    #[serde(skip)]
    verified: Option<usize>,
    ref_pos: Vec<V3>,
    cell_start: Vec<usize>,
    cell_grains: Vec<u32>,
    grain_cell: Vec<usize>,
    counts: Vec<usize>,
    new_start: Vec<usize>,
    new_partner: Vec<u32>,
    new_history: Vec<V3>,
}

/// Raw pointer for writes to disjoint ranges of one buffer from parallel tasks.
#[derive(Clone, Copy)]
struct DisjointWriter<T>(*mut T);
unsafe impl<T> Send for DisjointWriter<T> {}
unsafe impl<T> Sync for DisjointWriter<T> {}
impl<T> DisjointWriter<T> {
    /// # Safety
    /// Each index must be written by exactly one task, within the buffer.
    #[inline(always)]
    unsafe fn write(self, i: usize, v: T) {
        unsafe { self.0.add(i).write(v) }
    }
    /// # Safety
    /// The range must lie in the buffer and belong to the calling task alone.
    #[inline(always)]
    #[allow(clippy::mut_from_ref)]
    unsafe fn slice<'a>(self, start: usize, len: usize) -> &'a mut [T] {
        unsafe { std::slice::from_raw_parts_mut(self.0.add(start), len) }
    }
}

/// A neighbour list checked against a grain count: slices whose lengths and indices the
/// unchecked pair loops rely on (see [`NeighbourList::checked`]).
pub(crate) struct CheckedList<'a> {
    /// Row starts, `n + 1` of them, from 0 to the pair count, non-decreasing.
    pub start: &'a [usize],
    /// Partner of each pair, below `n` and above its owner.
    pub partner: &'a [u32],
    /// Owner of each pair, the row the pair lies in.
    pub owner: &'a [u32],
    /// History of each pair (values only; the length cannot change through a slice).
    pub history: &'a mut [V3],
}

impl NeighbourList {
    /// An empty list with the given skin.
    pub fn new(skin: f64) -> Self {
        NeighbourList { skin, ..Default::default() }
    }

    /// Skin distance, m.
    pub fn skin(&self) -> f64 {
        self.skin
    }

    /// Number of builds so far.
    pub fn builds(&self) -> usize {
        self.builds
    }

    /// Row starts (`grains + 1` after a build).
    pub fn start(&self) -> &[usize] {
        &self.start
    }

    /// Partner `j > i` of each pair.
    pub fn partner(&self) -> &[u32] {
        &self.partner
    }

    /// Owner `i` of each pair.
    pub fn owner(&self) -> &[u32] {
        &self.owner
    }

    /// Tangential history of each pair, m.
    pub fn history(&self) -> &[V3] {
        &self.history
    }

    /// The list as slices checked for `n` grains: panics unless it was built for exactly `n`
    /// grains and every length and index is consistent (rows from 0 to the pair count, one
    /// owner, partner and history per pair, owner < partner < n, each pair in its owner's row).
    /// The full check runs once per build or renumbering (or after reading the list back).
    pub(crate) fn checked(&mut self, n: usize) -> CheckedList<'_> {
        if self.verified != Some(n) {
            let pairs = self.partner.len();
            assert!(
                self.start.len() == n + 1
                    && self.start[0] == 0
                    && self.start[n] == pairs
                    && self.owner.len() == pairs
                    && self.history.len() == pairs,
                "neighbour list inconsistent with {n} grains"
            );
            for i in 0..n {
                let (a, b) = (self.start[i], self.start[i + 1]);
                assert!(a <= b, "neighbour list rows out of order at grain {i}");
                for k in a..b {
                    assert!(
                        self.owner[k] as usize == i && (self.partner[k] as usize) > i && (self.partner[k] as usize) < n,
                        "neighbour list pair {k} is not a pair of grain {i} with a later grain"
                    );
                }
            }
            self.verified = Some(n);
        }
        CheckedList { start: &self.start, partner: &self.partner, owner: &self.owner, history: &mut self.history }
    }

    /// Number of listed pairs.
    pub fn pairs(&self) -> usize {
        self.partner.len()
    }

    /// True when the list must be rebuilt: never built, grain count changed, or some grain has
    /// moved more than half the skin since the last build.
    pub fn needs_rebuild(&self, pos: &[V3]) -> bool {
        if self.ref_pos.len() != pos.len() || self.start.len() != pos.len() + 1 {
            return true;
        }
        let limit = 0.25 * self.skin * self.skin;
        pos.par_iter().zip(self.ref_pos.par_iter()).any(|(p, q)| {
            let d = [p[0] - q[0], p[1] - q[1], p[2] - q[2]];
            d[0] * d[0] + d[1] * d[1] + d[2] * d[2] > limit
        })
    }

    /// Positions at the last build (empty before the first).
    pub fn reference_positions(&self) -> &[V3] {
        &self.ref_pos
    }

    /// True when the list must be rebuilt given the largest squared displacement since the last
    /// build (computed by the caller while it moves the grains).
    pub fn needs_rebuild_after(&self, n: usize, max_moved2: f64) -> bool {
        self.ref_pos.len() != n || self.start.len() != n + 1 || max_moved2 > 0.25 * self.skin * self.skin
    }

    /// Bin the grains into cells (counting sort): `cell_grains` then lists the grains cell by
    /// cell, a spatial order. Returns the low corner, the cell edge and the cell counts.
    fn bin(&mut self, pos: &[V3], radius: &[f64]) -> (V3, f64, [usize; 3]) {
        let n = pos.len();
        let r_max = radius.iter().cloned().fold(0.0, f64::max);
        let skin = self.skin;
        // Bounding box of the grains.
        let (lo, hi) = pos.iter().fold(([f64::MAX; 3], [f64::MIN; 3]), |(mut lo, mut hi), p| {
            for a in 0..3 {
                lo[a] = lo[a].min(p[a]);
                hi[a] = hi[a].max(p[a]);
            }
            (lo, hi)
        });
        let mut cell = (2.0 * r_max + skin).max(1e-300);
        let mut dims = [1usize; 3];
        loop {
            for a in 0..3 {
                dims[a] = if n == 0 { 1 } else { (((hi[a] - lo[a]) / cell).floor() as usize + 1).max(1) };
            }
            if dims[0] * dims[1] * dims[2] <= 4 * n.max(1) + 64 {
                break;
            }
            cell *= 1.5;
        }
        let ncell = dims[0] * dims[1] * dims[2];
        let cell_of = |p: &V3| -> [usize; 3] {
            let mut c = [0usize; 3];
            for a in 0..3 {
                c[a] = (((p[a] - lo[a]) / cell) as usize).min(dims[a] - 1);
            }
            c
        };
        let flat = |c: [usize; 3]| c[0] + dims[0] * (c[1] + dims[1] * c[2]);

        // Counting sort of grains into cells.
        self.grain_cell.clear();
        self.grain_cell.extend(pos.iter().map(|p| flat(cell_of(p))));
        self.cell_start.clear();
        self.cell_start.resize(ncell + 1, 0);
        for &c in &self.grain_cell {
            self.cell_start[c + 1] += 1;
        }
        for c in 0..ncell {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.cell_grains.clear();
        self.cell_grains.resize(n, 0);
        self.counts.clear();
        self.counts.extend_from_slice(&self.cell_start[..ncell]);
        for (g, &c) in self.grain_cell.iter().enumerate() {
            self.cell_grains[self.counts[c]] = g as u32;
            self.counts[c] += 1;
        }

        (lo, cell, dims)
    }

    /// Grains in cell order (z slowest): reordering the grains this way keeps neighbours close
    /// in memory.
    pub fn spatial_order(&mut self, pos: &[V3], radius: &[f64], order: &mut Vec<u32>) {
        self.bin(pos, radius);
        order.clear();
        order.extend_from_slice(&self.cell_grains);
    }

    /// Follow a reordering of the grains (`inv[old] = new`): pairs, histories and the reference
    /// positions are renumbered, rows sorted again, so the next build still carries histories.
    /// Allocates; it runs only when the grains are reordered (every few list builds).
    pub fn renumber(&mut self, inv: &[u32]) {
        let n = inv.len();
        if self.start.len() != n + 1 {
            return;
        }
        let mut pairs: Vec<(u32, u32, V3)> = (0..self.partner.len())
            .map(|k| {
                let (a, b) = (inv[self.owner[k] as usize], inv[self.partner[k] as usize]);
                // The history is the owner's slip relative to the partner: swapping the two
                // grains' roles flips its sign.
                let h = self.history[k];
                if a < b {
                    (a, b, h)
                } else {
                    (b, a, [-h[0], -h[1], -h[2]])
                }
            })
            .collect();
        pairs.sort_unstable_by_key(|p| (p.0, p.1));
        self.start.clear();
        self.start.resize(n + 1, 0);
        for p in &pairs {
            self.start[p.0 as usize + 1] += 1;
        }
        for i in 0..n {
            self.start[i + 1] += self.start[i];
        }
        self.partner.clear();
        self.partner.extend(pairs.iter().map(|p| p.1));
        self.history.clear();
        self.history.extend(pairs.iter().map(|p| p.2));
        self.index_pairs(n);
        self.verified = None;
        // Reference positions follow the grains so the skin test stays meaningful.
        let mut ref_pos = vec![[0.0; 3]; n];
        for (old, &new) in inv.iter().enumerate() {
            ref_pos[new as usize] = self.ref_pos[old];
        }
        self.ref_pos = ref_pos;
    }

    /// Owner of each pair, from `start` and `partner`.
    fn index_pairs(&mut self, n: usize) {
        self.owner.clear();
        self.owner.resize(self.partner.len(), 0);
        for i in 0..n {
            for k in self.start[i]..self.start[i + 1] {
                self.owner[k] = i as u32;
            }
        }
    }

    /// Rebuild the list from the current positions and radii, carrying over pair histories.
    pub fn build(&mut self, pos: &[V3], radius: &[f64]) {
        let n = pos.len();
        self.builds += 1;
        let (lo, cell, dims) = self.bin(pos, radius);
        let cell_of = |p: &V3| -> [usize; 3] {
            let mut c = [0usize; 3];
            for a in 0..3 {
                c[a] = (((p[a] - lo[a]) / cell) as usize).min(dims[a] - 1);
            }
            c
        };
        let flat = |c: [usize; 3]| c[0] + dims[0] * (c[1] + dims[1] * c[2]);
        let skin = self.skin;
        let cell_start = &self.cell_start;
        let cell_grains = &self.cell_grains;
        let visit = |i: usize, f: &mut dyn FnMut(u32)| {
            let pi = pos[i];
            let ri = radius[i];
            let c = cell_of(&pi);
            let range = |a: usize| c[a].saturating_sub(1)..=(c[a] + 1).min(dims[a] - 1);
            for cz in range(2) {
                for cy in range(1) {
                    for cx in range(0) {
                        let id = flat([cx, cy, cz]);
                        for &j in &cell_grains[cell_start[id]..cell_start[id + 1]] {
                            if (j as usize) <= i {
                                continue;
                            }
                            let pj = pos[j as usize];
                            let d = [pi[0] - pj[0], pi[1] - pj[1], pi[2] - pj[2]];
                            let cut = ri + radius[j as usize] + skin;
                            if d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < cut * cut {
                                f(j);
                            }
                        }
                    }
                }
            }
        };

        // Pass 1: count partners per grain; pass 2: fill rows.
        self.counts.clear();
        self.counts.resize(n, 0);
        self.counts.par_iter_mut().enumerate().for_each(|(i, c)| {
            let mut k = 0;
            visit(i, &mut |_| k += 1);
            *c = k;
        });
        self.new_start.clear();
        self.new_start.push(0);
        let mut acc = 0;
        for &c in &self.counts {
            acc += c;
            self.new_start.push(acc);
        }
        self.new_partner.clear();
        self.new_partner.resize(acc, 0);
        self.new_history.clear();
        self.new_history.resize(acc, [0.0; 3]);
        let w = DisjointWriter(self.new_partner.as_mut_ptr());
        let new_start = &self.new_start;
        (0..n).into_par_iter().for_each(|i| {
            let mut k = new_start[i];
            visit(i, &mut |j| {
                // SAFETY: row i owns new_start[i]..new_start[i+1]; pass 1 counted exactly that many.
                unsafe { w.write(k, j) };
                k += 1;
            });
            // SAFETY: the row is this task's own range, now fully written.
            unsafe { w.slice(new_start[i], new_start[i + 1] - new_start[i]) }.sort_unstable();
        });
        // Carry histories of pairs that stay listed (merge of sorted rows).
        if self.start.len() == n + 1 {
            let hw = DisjointWriter(self.new_history.as_mut_ptr());
            let (old_start, old_partner, old_history) = (&self.start, &self.partner, &self.history);
            let (new_start, new_partner) = (&self.new_start, &self.new_partner);
            (0..n).into_par_iter().for_each(|i| {
                let (mut a, a_end) = (old_start[i], old_start[i + 1]);
                for k in new_start[i]..new_start[i + 1] {
                    let j = new_partner[k];
                    while a < a_end && old_partner[a] < j {
                        a += 1;
                    }
                    if a < a_end && old_partner[a] == j {
                        // SAFETY: k is in row i, written by this task only.
                        unsafe { hw.write(k, old_history[a]) };
                    }
                }
            });
        }
        std::mem::swap(&mut self.start, &mut self.new_start);
        std::mem::swap(&mut self.partner, &mut self.new_partner);
        std::mem::swap(&mut self.history, &mut self.new_history);

        self.index_pairs(n);
        self.verified = None;
        self.checked(n);
        self.ref_pos.clear();
        self.ref_pos.extend_from_slice(pos);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;

    #[test]
    fn finds_every_close_pair() {
        let mut rng = SplitMix64::new(7);
        let n = 500;
        let pos: Vec<V3> = (0..n).map(|_| [rng.range(0.0, 1.0), rng.range(0.0, 1.0), rng.range(0.0, 0.3)]).collect();
        let radius: Vec<f64> = (0..n).map(|_| rng.range(0.01, 0.03)).collect();
        let mut nl = NeighbourList::new(0.01);
        nl.build(&pos, &radius);
        let mut brute = 0;
        for i in 0..n {
            for j in i + 1..n {
                let d: f64 = (0..3).map(|a| (pos[i][a] - pos[j][a]).powi(2)).sum::<f64>().sqrt();
                if d < radius[i] + radius[j] + 0.01 {
                    brute += 1;
                    let row = &nl.partner[nl.start[i]..nl.start[i + 1]];
                    assert!(row.binary_search(&(j as u32)).is_ok(), "pair {i} {j} missing");
                }
            }
        }
        assert_eq!(brute, nl.pairs());
        // every pair knows its owner
        for k in 0..nl.pairs() {
            let i = nl.owner[k] as usize;
            assert!(nl.start[i] <= k && k < nl.start[i + 1]);
        }
    }

    #[test]
    fn history_survives_rebuild() {
        let pos = vec![[0.0, 0.0, 0.0], [0.019, 0.0, 0.0], [0.5, 0.5, 0.5]];
        let radius = vec![0.01; 3];
        let mut nl = NeighbourList::new(0.005);
        nl.build(&pos, &radius);
        assert_eq!(nl.pairs(), 1);
        nl.history[0] = [1.0, 2.0, 3.0];
        let moved = vec![[0.0, 0.0, 0.0], [0.019, 0.0, 0.0], [0.0, 0.021, 0.0]];
        nl.build(&moved, &radius);
        assert_eq!(nl.pairs(), 2);
        let k = nl.start[0] + nl.partner[nl.start[0]..nl.start[1]].binary_search(&1).unwrap();
        assert_eq!(nl.history[k], [1.0, 2.0, 3.0]);
    }
}
