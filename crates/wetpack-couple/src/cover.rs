//! Grain tracking (docs/method.md, "Solid fraction"): which cells and face control volumes
//! each grain covers, and by how much.
//!
//! For every grain only the cells of its bounding box are visited, so the cost is the sum of
//! the grains' box sizes, never grains x cells. Each grain keeps a list of the places it
//! covers (cells, and the cell-sized control volumes about the faces normal to x, y, z) with
//! its fraction of each ([`crate::fraction::covered_fraction`]). The places covered by any
//! grain are gathered once into records that hold the summed fraction lambda (capped at 1
//! where it is used, so that grains that touch are not counted twice) and the
//! fraction-weighted rigid velocity `sum_i f_i u_p,i` that the forcing imposes there.
//!
//! Disks (vertical cylinders spanning the grid's z extent) are tested in the x-y plane, in
//! every z layer. The lists keep their memory from one step to the next.

use crate::fraction::{depth_for, tangent_plane_fraction};
use rayon::prelude::*;
use std::cell::RefCell;
use wetpack_dem::Grains;
use wetpack_grid::geometry::{ball_box_side, refined_fraction};
use wetpack_grid::Block;

/// The slot of cells in [`Entry::slot`]; slots 0, 1, 2 are the faces normal to x, y, z.
pub const CELL: usize = 3;

/// A place one grain covers.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Entry {
    /// Flat index of the cell or face.
    pub idx: u32,
    /// The grain's fraction of the place.
    pub frac: f32,
    /// 0, 1, 2: the face normal to that axis; [`CELL`]: the cell.
    pub slot: u8,
}

/// A cell covered by at least one grain.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct CellRecord {
    /// Flat index of the cell (32 bits: a cover's grid has fewer than 2^32 cells, asserted in
    /// [`Cover::new`]).
    pub idx: u32,
    /// Summed fraction of every grain that covers it (may exceed 1 where grains touch).
    pub lambda: f64,
    /// Signed distance of the cell's centre from the surface of the covering grain it lies
    /// deepest in (negative inside), m.
    pub depth: f64,
    /// That grain.
    pub grain: u32,
}

impl CellRecord {
    /// lambda capped at 1.
    pub fn capped(&self) -> f64 {
        self.lambda.min(1.0)
    }
}

/// A face control volume covered by at least one grain: what the forcing of its face needs.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Record {
    /// Flat index of the face (32 bits: a cover's grid has fewer than 2^32 cells, asserted in
    /// [`Cover::new`]; with the grain's 32-bit index it fills one 8-byte word).
    pub idx: u32,
    /// Summed fraction of every grain that covers it (may exceed 1 where grains touch).
    pub lambda: f64,
    /// Fraction-weighted sum of the grains' rigid velocity normal to the face, m/s.
    pub rigid: f64,
    /// Velocity change the forcing made there in this step, m/s.
    pub forced: f64,
    /// The momentum per unit of fictitious fluid mass that the projections of this step gave
    /// the grain directly, beyond what the fictitious fluid took in, booked like a forcing
    /// change (its sign): `-(inertia / rho_f) du` ([`crate::forcing::record_inertial`]), m/s.
    pub inertial: f64,
    /// Signed distance of the place's centre from the surface of the covering grain it lies
    /// deepest in (negative inside), m.
    pub depth: f64,
    /// That grain.
    pub grain: u32,
    /// Velocity the forcing draws the face to in this step, m/s.
    pub target: f64,
    /// Weight of the forcing in (0, 1]: `u~ = (1 - b) u + b target`.
    pub blend: f64,
    /// What that last setting added to the projected velocity of a deep face, m/s: the colour
    /// of the next step is carried with the projected, divergence-free field.
    pub interior_shift: f64,
}

impl Record {
    /// The flat index of the face.
    #[inline]
    pub fn face(&self) -> usize {
        self.idx as usize
    }
    /// lambda capped at 1.
    pub fn capped(&self) -> f64 {
        self.lambda.min(1.0)
    }
    /// The fraction-weighted mean of the covering grains' rigid velocities.
    pub fn mean_rigid(&self) -> f64 {
        self.rigid / self.lambda
    }
}

/// Rigid-body velocity `v + omega x (x - X)` of grain `g` at `x` (paper eq. 13).
#[inline]
pub fn rigid_velocity(grains: &Grains, g: usize, x: [f64; 3]) -> [f64; 3] {
    let (c, v, w) = (grains.pos[g], grains.vel[g], grains.omega[g]);
    let r = [x[0] - c[0], x[1] - c[1], x[2] - c[2]];
    [v[0] + w[1] * r[2] - w[2] * r[1], v[1] + w[2] * r[0] - w[0] * r[2], v[2] + w[0] * r[1] - w[1] * r[0]]
}

/// Signed distance of `x` from the surface of grain `g` (negative inside), in the x-y plane
/// for disks.
#[inline]
pub fn surface_distance(grains: &Grains, g: usize, x: [f64; 3]) -> f64 {
    let c = grains.pos[g];
    let dims = if grains.shape.is_planar() { 2 } else { 3 };
    (0..dims).map(|a| (x[a] - c[a]).powi(2)).sum::<f64>().sqrt() - grains.radius[g]
}

/// Unit outward normal of grain `g`'s surface at the point nearest `x`.
#[inline]
pub fn surface_normal(grains: &Grains, g: usize, x: [f64; 3]) -> [f64; 3] {
    let c = grains.pos[g];
    let mut n = [x[0] - c[0], x[1] - c[1], x[2] - c[2]];
    if grains.shape.is_planar() {
        n[2] = 0.0;
    }
    let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    if l == 0.0 {
        return [1.0, 0.0, 0.0];
    }
    n.map(|v| v / l)
}

/// Position of place `slot` at local cell `(i, j, k)`: the cell centre, or the centre of its
/// low face normal to `slot`.
#[inline]
pub fn place_position(block: &Block, slot: usize, i: isize, j: isize, k: isize) -> [f64; 3] {
    let mut x = block.centre(i, j, k);
    if slot < CELL {
        x[slot] -= 0.5 * block.h;
    }
    x
}

/// Position of place `slot` at flat index `idx`.
pub fn indexed_position(block: &Block, slot: usize, idx: usize) -> [f64; 3] {
    let (j, k) = block.row_of(idx);
    let i = (idx - block.idx(0, j, k)) as isize;
    place_position(block, slot, i, j, k)
}

/// Position of the place `e`.
pub fn entry_position(block: &Block, e: &Entry) -> [f64; 3] {
    indexed_position(block, e.slot as usize, e.idx as usize)
}

/// Which places the grains cover, and by how much.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Cover {
    /// Per grain (in the grains' current order), the places it covers.
    pub per_grain: Vec<Vec<Entry>>,
    /// Per face axis, the face control volumes covered by any grain.
    pub records: [Vec<Record>; 3],
    /// Per face axis and record, true for a face wholly inside the grains, away from the
    /// surface: after the last projection it is set to its target again, so that the grains'
    /// interior moves rigidly (set with the targets, [`crate::forcing::set_targets`]).
    pub deep: [Vec<bool>; 3],
    /// The cells covered by any grain.
    pub cells: Vec<CellRecord>,
    /// Per flat index, the index of its row in `slots` (u32::MAX where no grain covers any
    /// of its places).
    place_of: Vec<u32>,
    /// Per row (a flat index some grain covers a place of) and slot, the record's index
    /// (u32::MAX where none): four entries per covered index instead of four per cell.
    slots: [Vec<u32>; 4],
    /// The flat index of each row of `slots`.
    located: Vec<u32>,
    /// Scratch of [`crate::forcing::set_targets`]: each face record's target, weight and
    /// depth flag.
    #[serde(skip)]
    pub(crate) chosen: Vec<(f64, f64, bool)>,
}

impl Cover {
    /// An empty cover for `block`.
    pub fn new(block: &Block) -> Self {
        assert!(block.len() < u32::MAX as usize, "grid too large for 32-bit place indices");
        Cover {
            per_grain: Vec::new(),
            records: Default::default(),
            deep: Default::default(),
            cells: Vec::new(),
            place_of: vec![u32::MAX; block.len()],
            slots: Default::default(),
            located: Vec::new(),
            chosen: Vec::new(),
        }
    }

    /// Recompute the places every grain covers and the records, for grains at their current
    /// positions and velocities. `dims` is 2 for a 2D grid.
    pub fn update(&mut self, block: &Block, dims: usize, grains: &Grains) {
        for recs in &mut self.records {
            recs.clear();
        }
        self.cells.clear();
        for &idx in &self.located {
            self.place_of[idx as usize] = u32::MAX;
        }
        self.located.clear();
        self.per_grain.resize_with(grains.len(), Vec::new);
        self.per_grain.truncate(grains.len());
        self.per_grain.par_iter_mut().enumerate().for_each(|(g, list)| grain_places(block, dims, grains, g, list));
        // Every covered flat index gets its row of `slots`, in the grains' order.
        for e in self.per_grain.iter().flatten() {
            let at = &mut self.place_of[e.idx as usize];
            if *at == u32::MAX {
                *at = self.located.len() as u32;
                self.located.push(e.idx);
            }
        }
        for column in &mut self.slots {
            column.clear();
            column.resize(self.located.len(), u32::MAX);
        }
        // The places of each slot are gathered by a task of their own, in the grains' order
        // (the same records and sums as one pass over all); an entry finds its record through
        // its row of `slots`.
        let (per_grain, place_of) = (&self.per_grain, &self.place_of);
        let [of_x, of_y, of_z, of_cell] = &mut self.slots;
        let [rec_x, rec_y, rec_z] = &mut self.records;
        let cells = &mut self.cells;
        let faces = |slot: usize, of: &mut Vec<u32>, recs: &mut Vec<Record>| {
            for (g, list) in per_grain.iter().enumerate() {
                for e in list.iter().filter(|e| e.slot as usize == slot) {
                    let idx = e.idx as usize;
                    let x = entry_position(block, e);
                    let depth = surface_distance(grains, g, x);
                    let frac = e.frac as f64;
                    let rec = find_or_push(&mut of[place_of[idx] as usize], recs, || Record {
                        idx: e.idx,
                        depth: f64::MAX,
                        ..Default::default()
                    });
                    rec.lambda += frac;
                    if depth < rec.depth {
                        rec.depth = depth;
                        rec.grain = g as u32;
                    }
                    rec.rigid += frac * rigid_velocity(grains, g, x)[slot];
                }
            }
        };
        let cell_task = || {
            for (g, list) in per_grain.iter().enumerate() {
                for e in list.iter().filter(|e| e.slot as usize == CELL) {
                    let idx = e.idx as usize;
                    let depth = surface_distance(grains, g, entry_position(block, e));
                    let rec = find_or_push(&mut of_cell[place_of[idx] as usize], cells, || CellRecord {
                        idx: e.idx,
                        depth: f64::MAX,
                        ..Default::default()
                    });
                    rec.lambda += e.frac as f64;
                    if depth < rec.depth {
                        rec.depth = depth;
                        rec.grain = g as u32;
                    }
                }
            }
        };
        rayon::join(
            || rayon::join(|| faces(0, of_x, rec_x), || faces(1, of_y, rec_y)),
            || rayon::join(|| faces(2, of_z, rec_z), cell_task),
        );
        // No face is deep until the forcing chooses its targets.
        for (deep, recs) in self.deep.iter_mut().zip(&self.records) {
            deep.clear();
            deep.resize(recs.len(), false);
        }
    }

    /// Refresh the rigid velocities of the records for grains that kept their positions (fixed
    /// grains whose velocity was set by hand).
    pub fn update_velocities(&mut self, block: &Block, grains: &Grains) {
        for recs in &mut self.records[..CELL] {
            recs.iter_mut().for_each(|r| r.rigid = 0.0);
        }
        for (g, list) in self.per_grain.iter().enumerate() {
            for e in list.iter().filter(|e| (e.slot as usize) < CELL) {
                let slot = e.slot as usize;
                let r = self.slots[slot][self.place_of[e.idx as usize] as usize] as usize;
                self.records[slot][r].rigid +=
                    e.frac as f64 * rigid_velocity(grains, g, entry_position(block, e))[slot];
            }
        }
    }

    /// The index in its slot's records of place `slot` at flat index `idx`, if a grain covers
    /// it.
    fn record_index(&self, slot: usize, idx: usize) -> Option<usize> {
        let at = *self.place_of.get(idx)?;
        if at == u32::MAX {
            return None;
        }
        let r = self.slots[slot][at as usize];
        (r != u32::MAX).then_some(r as usize)
    }

    /// The record of the face normal to `axis` (0, 1, 2) at flat index `idx`, if a grain
    /// covers its control volume.
    pub fn record(&self, axis: usize, idx: usize) -> Option<&Record> {
        self.record_index(axis, idx).map(|r| &self.records[axis][r])
    }

    /// As [`Cover::record`], mutably.
    pub fn record_mut(&mut self, axis: usize, idx: usize) -> Option<&mut Record> {
        self.record_index(axis, idx).map(|r| &mut self.records[axis][r])
    }

    /// The record of the cell at flat index `idx`, if a grain covers it.
    pub fn cell_record(&self, idx: usize) -> Option<&CellRecord> {
        self.record_index(CELL, idx).map(|r| &self.cells[r])
    }

    /// The capped solid fraction of every cell into `lambda` (padded layout; zero elsewhere).
    pub fn cell_fraction(&self, lambda: &mut [f64]) {
        lambda.iter_mut().for_each(|v| *v = 0.0);
        for r in &self.cells {
            lambda[r.idx as usize] = r.capped();
        }
    }
}

/// The record that `of` indexes in `recs` (u32::MAX: none yet, then pushed as `new()`).
fn find_or_push<'a, R>(of: &mut u32, recs: &'a mut Vec<R>, new: impl FnOnce() -> R) -> &'a mut R {
    if *of == u32::MAX {
        *of = recs.len() as u32;
        recs.push(new());
    }
    &mut recs[*of as usize]
}

thread_local! {
    /// Per worker: the half-cell boxes' fractions of the grain [`grain_places`] lists.
    static HALVES: RefCell<Vec<f64>> = const { RefCell::new(Vec::new()) };
}

/// Fill `list` with the places grain `g` covers.
///
/// A cell and the control volumes about its faces are each the union of 2^d boxes of half a
/// cell's edge, and these boxes tile one lattice, offset by a quarter cell from the cells'
/// centres: the box of half index `m` along an axis is centred at `(m + 1/2) h / 2`. A cut
/// place is split into those children by [`crate::fraction::covered_fraction`] (at least one
/// level, [`depth_for`]); here each child of the grain's
/// box is measured once and shared by the places around it (one cell and up to three face
/// volumes each side), with the places' values unchanged.
fn grain_places(block: &Block, dims: usize, grains: &Grains, g: usize, list: &mut Vec<Entry>) {
    places_of(block, dims, grains, g, list, false);
}

/// The cells grain `g` covers, with their fractions, into `list` (the entries [`Cover::update`]
/// lists for the cells, the same values; no face volumes).
pub fn covered_cells(block: &Block, dims: usize, grains: &Grains, g: usize, list: &mut Vec<Entry>) {
    places_of(block, dims, grains, g, list, true);
}

/// [`grain_places`], or with `cells_only` the cells alone.
fn places_of(block: &Block, dims: usize, grains: &Grains, g: usize, list: &mut Vec<Entry>, cells_only: bool) {
    fill_places(block, dims, grains, g, list, cells_only);
    // The list is refilled at every step and grew by doubling, which can leave half of it
    // spare: a sixteenth is kept (the list grows again only when the grain's places outgrow it).
    if list.capacity() > list.len() + list.len() / 8 + 16 {
        list.shrink_to(list.len() + list.len() / 16 + 8);
    }
}

/// The places of [`places_of`] into `list`.
fn fill_places(block: &Block, dims: usize, grains: &Grains, g: usize, list: &mut Vec<Entry>, cells_only: bool) {
    list.clear();
    let (x, r, h) = (grains.pos[g], grains.radius[g], block.h);
    let planar = grains.shape.is_planar();
    let test_dims = if planar { 2 } else { 3 };
    let depth = depth_for(r, h);
    let n = block.n.map(|v| v as isize);
    // Local cell range of the grain's bounding box, one more cell each side for the faces.
    let range = |a: usize| -> (isize, isize) {
        let lo = ((x[a] - r - block.origin[a]) / h).floor() as isize - block.offset[a] as isize;
        let hi = ((x[a] + r - block.origin[a]) / h).floor() as isize - block.offset[a] as isize;
        (lo.max(0), hi.min(n[a] - 1))
    };
    let (i0, i1) = range(0);
    let (j0, j1) = range(1);
    let (k0, k1) = if planar || dims == 2 { (0, n[2] - 1) } else { range(2) };
    if i0 > i1 || j0 > j1 || k0 > k1 {
        return;
    }
    let side = |p: [f64; 3], w: f64| ball_box_side(p, w, x, r, test_dims);
    let leaf = |p: [f64; 3], w: f64| tangent_plane_fraction(p, w, x, r, test_dims);
    // The half lattice of the places' children: from the low half of the first face volume to
    // the high half of the last, along the axes the grain is tested in (one layer along z for
    // a disk, whose fraction does not depend on z).
    let first = [2 * i0 - 1, 2 * j0 - 1, if test_dims == 3 { 2 * k0 - 1 } else { 0 }];
    let last = [2 * i1 + 2, 2 * j1 + 2, if test_dims == 3 { 2 * k1 + 2 } else { 0 }];
    let len = [0, 1, 2].map(|a| (last[a] - first[a] + 1) as usize);
    let q = 0.5 * (0.5 * h);
    let half_centre = |a: usize, m: isize| block.origin[a] + h * (block.offset[a] as f64 + (m as f64 + 0.5) * 0.5);
    HALVES.with_borrow_mut(|halves| {
        halves.clear();
        for mz in first[2]..=last[2] {
            for my in first[1]..=last[1] {
                for mx in first[0]..=last[0] {
                    let p = [half_centre(0, mx), half_centre(1, my), half_centre(2, mz)];
                    halves.push(refined_fraction(p, q, test_dims, depth - 1, &side, &leaf));
                }
            }
        }
        let at = |m: [isize; 3]| {
            ((m[2] - first[2]) as usize * len[1] + (m[1] - first[1]) as usize) * len[0] + (m[0] - first[0]) as usize
        };
        let zs: &[isize] = if test_dims == 3 { &[0, 1] } else { &[0] };
        list_places(block, dims, [i0, j0, k0], [i1, j1, k1], cells_only, list, |slot, ijk, p| {
            if let Some(f) = side(p, 0.5 * h) {
                return f;
            }
            // The place's low child along each axis: a cell's is 2 i, a face volume's 2 i - 1.
            let mut low = [2 * ijk[0], 2 * ijk[1], if test_dims == 3 { 2 * ijk[2] } else { 0 }];
            if slot < CELL && slot < test_dims {
                low[slot] -= 1;
            }
            let mut sum = 0.0;
            for &dz in zs {
                for dy in [0, 1] {
                    for dx in [0, 1] {
                        sum += halves[at([low[0] + dx, low[1] + dy, low[2] + dz])];
                    }
                }
            }
            sum / if test_dims == 3 { 8.0 } else { 4.0 }
        });
    });
}

/// Push every place of the cells `lo..=hi` (and the faces one further along each face's
/// axis; none with `cells_only`) that `fraction(slot, ijk, centre)` finds covered.
fn list_places(
    block: &Block,
    dims: usize,
    lo: [isize; 3],
    hi_cell: [isize; 3],
    cells_only: bool,
    list: &mut Vec<Entry>,
    fraction: impl Fn(usize, [isize; 3], [f64; 3]) -> f64,
) {
    let n = block.n.map(|v| v as isize);
    for slot in 0..=CELL {
        if slot < CELL && (slot >= dims || cells_only) {
            continue;
        }
        // Faces normal to `slot` run one further along it (the high face of the last cell).
        let mut hi = hi_cell;
        if slot < CELL {
            hi[slot] = (hi[slot] + 1).min(n[slot]);
        }
        for k in lo[2]..=hi[2] {
            for j in lo[1]..=hi[1] {
                for i in lo[0]..=hi[0] {
                    let f = fraction(slot, [i, j, k], place_position(block, slot, i, j, k));
                    if f > 0.0 {
                        list.push(Entry { idx: block.idx(i, j, k) as u32, frac: f as f32, slot: slot as u8 });
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fraction::covered_fraction;
    use wetpack_dem::Shape;

    /// The shared half-cell boxes give every cell and face volume the fraction it measures
    /// on its own ([`covered_fraction`]): a sphere of 2.3 cells' radius (two levels) and one of
    /// 4.6 (one level) on a 3D grid, a disk spanning a 3D grid's z cells, and a disk on a 2D
    /// grid; every place of the grains' boxes is compared, covered or not.
    #[test]
    fn shared_children_give_each_place_its_own_fraction() {
        let cases = [
            (Shape::Sphere, [16, 16, 16], 2.3),
            (Shape::Sphere, [16, 16, 16], 4.6),
            (Shape::Disk { length: 4.0 }, [16, 16, 4], 4.6),
            (Shape::Disk { length: 1.0 }, [16, 16, 1], 2.3),
        ];
        for (shape, n, radius) in cases {
            let planar = shape.is_planar();
            let block = Block::single(n.map(|v| v as f64), n, [0.0; 3]).unwrap();
            let dims = if n[2] == 1 { 2 } else { 3 };
            let mut g = Grains::new(shape);
            let centre = [7.93, 8.21, if planar { 0.5 * n[2] as f64 } else { 8.37 }];
            g.push(centre, radius, 1000.0, 0).unwrap();
            let mut list = Vec::new();
            grain_places(&block, dims, &g, 0, &mut list);
            let test_dims = if planar { 2 } else { 3 };
            let depth = depth_for(radius, 1.0);
            let mut expected = Vec::new();
            let lo = [0, 1, 2].map(|a| if planar && a == 2 { 0 } else { (centre[a] - radius).floor() as isize });
            let hi =
                [0, 1, 2]
                    .map(|a| if planar && a == 2 { n[2] as isize - 1 } else { (centre[a] + radius).floor() as isize });
            list_places(&block, dims, lo, hi, false, &mut expected, |_, _, p| {
                covered_fraction(p, 0.5, centre, radius, test_dims, depth)
            });
            assert_eq!(list.len(), expected.len(), "{shape:?} r {radius}");
            for (a, b) in list.iter().zip(&expected) {
                assert_eq!((a.idx, a.slot), (b.idx, b.slot));
                assert!((a.frac - b.frac).abs() <= 1e-6, "{shape:?} r {radius}: {a:?} against {b:?}");
            }
        }
    }

    #[test]
    fn touching_grains_cap_at_one_and_faces_cover_the_grain() {
        let block = Block::single([0.02, 0.02, 0.001], [20, 20, 1], [0.0; 3]).unwrap();
        let mut g = Grains::new(Shape::Disk { length: 0.001 });
        g.push([0.0061, 0.0103, 0.0005], 0.004, 1000.0, 0).unwrap();
        g.push([0.0141, 0.0103, 0.0005], 0.004, 1000.0, 0).unwrap();
        g.vel[1] = [0.1, 0.0, 0.0];
        let mut cover = Cover::new(&block);
        cover.update(&block, 2, &g);
        let area = |slot: usize| {
            let sum = if slot == CELL {
                cover.cells.iter().map(|r| r.lambda).sum::<f64>()
            } else {
                cover.records[slot].iter().map(|r| r.lambda).sum::<f64>()
            };
            sum * block.h * block.h
        };
        let exact = 2.0 * std::f64::consts::PI * 0.004f64.powi(2);
        for slot in [0, 1, CELL] {
            assert!((area(slot) / exact - 1.0).abs() < 2e-3, "slot {slot}: {} vs {exact}", area(slot));
        }
        assert!(cover.records.iter().flatten().all(|r| r.capped() <= 1.0));
        assert!(cover.cells.iter().all(|r| r.capped() <= 1.0));
        // The x faces of the moving grain carry its velocity, weighted by its share.
        let moving: f64 = cover.records[0].iter().map(|r| r.rigid).sum::<f64>() * block.h * block.h;
        assert!((moving / (0.1 * 0.5 * exact) - 1.0).abs() < 2e-3);
    }
}
