//! Contact angle on solids inside the grid: masked cells (a cylinder's rim) and grains
//! (docs/method.md, section 3, "Contact angle on grains and capillary forces").
//!
//! The solid cells next to the fluid hold a ghost colour, the interface of the nearest
//! interfacial fluid cell turned to meet the solid's surface at the contact angle (the same
//! construction as at a box wall, [`Wetting::on_surface`], about the solid's own normal), so
//! that the normals, the height functions and the fluxes of the fluid cells next to the solid
//! see the angle. Cells are listed in layers by their distance to the fluid; a deeper cell
//! continues the interface of its parent, the neighbour one layer shallower that lies furthest
//! along the surface normal. A masked solid is layered to [`SOLID_DEPTH`] (as deep as the
//! ghost layers of a box wall, so that height columns starting next to it close inside it); a
//! grain is layered through its whole interior, so that none of the colour inside it is left
//! from an earlier step.

use super::contact::{normal_curvature, Wetting};
use super::normal::myc_normal;
use super::plic::Plane;
use crate::domain::FlowDomain;
use crate::tension::heights::{interfacial, Stencil};
use std::ops::Range;
use std::sync::atomic::{AtomicU32, Ordering::Relaxed};

/// A neighbourhood holding less than this of a phase in every cell carries no resolvable
/// interface of it: the ghost colour a grain continues from it is bounded by it (see
/// [`solid_contact`]).
const FAINT: f64 = 0.01;

/// Cells of a grain's surface further than this (in cells) from the contact whose interface
/// they continue are also bounded by their own neighbourhood (see [`solid_contact`]).
const REACH: isize = 3;

/// Passes that find a grain's normal at the contact line (see [`solid_contact`]).
const CONTACT_PASSES: usize = 3;

/// How deep into a masked solid (cells) the colour is continued: as deep as the ghost layers
/// of a box wall, so height columns that start next to the solid close inside it.
pub const SOLID_DEPTH: isize = 3;

/// In the scratch of [`SolidWetting::in_grains`], the tag above every listed index that marks a
/// grain cell not yet layered.
const UNLISTED: u32 = u32::MAX / 2;

/// In that scratch, a cell that is not a grain cell (and in [`SolidWetting::on_mask`]'s, a
/// cell not listed).
const NOT_LISTED: u32 = u32::MAX;

/// The solid cells that carry a contact angle, nearest to the fluid first.
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
pub struct SolidWetting {
    /// The solid cells, in order of depth.
    pub cells: Vec<SolidCell>,
    /// Whether the deeper cells continue the nearest contact of their group (grains) rather
    /// than their parent's (masked solids).
    pub nearest: bool,
    /// The grains' surfaces, by group (empty for a masked solid).
    pub surfaces: Vec<GrainSurface>,
    /// Where each depth's cells start in `cells`: depth d (from 1) holds
    /// `cells[layer_start[d - 1]..layer_start[d]]` ([`SolidWetting::layer`]).
    layer_start: Vec<usize>,
    /// Per cell of `cells`, its index in the padded layout and its group: what the fill's
    /// passes over every cell read, apart from the cells' other fields.
    ids: Vec<u32>,
    groups: Vec<u32>,
    /// The grain cells' parents the fill has found since the surfaces were last set
    /// ([`SolidWetting::forget_parents`]).
    #[serde(skip)]
    found: FoundParents,
    /// The open cells the fill reads for each group's cells next to the fluid (those within
    /// two cells of them), group `g`'s in `ring[ring_start[g]..ring_start[g + 1]]`: where they
    /// all hold one pure phase, so do the group's cells ([`SolidWetting::set_rings`]). Empty:
    /// not built (the fill then reads every neighbourhood). Checkpointed: the colour's
    /// accounts of grains are taken back from the rings, and a restarted run tracks fixed
    /// grains no more.
    ring: Vec<usize>,
    ring_start: Vec<usize>,
    /// Scratch of [`SolidWetting::set_rings`]: the cells next to the fluid, by group.
    #[serde(skip)]
    by_group: Vec<u32>,
}

/// A grain's surface as the contact fill needs it: a ball of `radius` about `centre`, or, when
/// `planar`, a disk whose axis is z.
#[derive(Debug, Clone, Copy, serde::Serialize, serde::Deserialize)]
pub struct GrainSurface {
    /// Centre, m.
    pub centre: [f64; 3],
    /// Radius, m.
    pub radius: f64,
    /// A disk (its surface normal has no z part).
    pub planar: bool,
}

impl GrainSurface {
    /// Unit outward normal at the surface point nearest `x`, and that point.
    pub fn nearest(&self, x: [f64; 3]) -> ([f64; 3], [f64; 3]) {
        let c = self.centre;
        let mut n = [x[0] - c[0], x[1] - c[1], x[2] - c[2]];
        if self.planar {
            n[2] = 0.0;
        }
        let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        let n = if l == 0.0 { [1.0, 0.0, 0.0] } else { n.map(|v| v / l) };
        let mut p = [0, 1, 2].map(|a| c[a] + self.radius * n[a]);
        if self.planar {
            p[2] = x[2];
        }
        (n, p)
    }
}

/// One solid cell of a [`SolidWetting`].
#[derive(Debug, Clone, Copy, serde::Serialize, serde::Deserialize)]
pub struct SolidCell {
    /// Index in the padded layout.
    pub id: usize,
    /// Local (i, j, k).
    pub ijk: [isize; 3],
    /// Unit surface normal into the fluid (a masked solid's; zero in a grain, whose surface
    /// gives it, [`GrainSurface::nearest`]).
    pub normal: [f64; 3],
    /// Contact angle, radians, through phase 1.
    pub theta: f64,
    /// Chebyshev distance to the nearest fluid cell, from 1.
    pub depth: isize,
    /// The grain the cell lies in (u32::MAX for a masked solid).
    pub group: u32,
    /// For depth > 1 in a masked solid: the index (in `cells`) of the neighbour one cell
    /// shallower that lies furthest along the normal, [`NO_PARENT`] for depth 1 and in grains
    /// (found on demand there, [`SolidWetting::grain_parent`]) ([`SolidCell::parent`]).
    parent: u32,
}

/// The parent index of a [`SolidCell`] at depth 1.
const NO_PARENT: u32 = u32::MAX;

impl SolidCell {
    /// For depth > 1: the index (in the list of cells) of the neighbour one cell shallower
    /// that lies furthest along the normal; the deeper cell continues its interface. None at
    /// depth 1.
    pub fn parent(&self) -> Option<usize> {
        (self.parent != NO_PARENT).then_some(self.parent as usize)
    }
}

/// The stored form of a parent index.
fn parent_tag(parent: Option<usize>) -> u32 {
    parent.map_or(NO_PARENT, |p| u32::try_from(p).expect("fewer than 2^32 solid cells"))
}

/// A cell inside a grain, as the coupling hands it over: index in the padded layout, the
/// grain's contact angle (radians, through phase 1) and the grain. The layering
/// ([`SolidWetting::in_grains`]) forms its (i, j, k) from the index and the unit normal of the
/// grain's surface out of the grain (into the fluid) at its centre from the grain's
/// [`GrainSurface`].
#[derive(Debug, Clone, Copy, serde::Serialize, serde::Deserialize)]
pub struct GrainCell {
    /// Index in the padded layout.
    pub id: usize,
    /// Contact angle, radians, through phase 1.
    pub theta: f64,
    /// Index of the grain: its [`GrainSurface`] gives the cell's surface normal.
    pub group: u32,
}

/// Offsets of the cube of half-width `r` (a square in 2D).
pub(super) fn block(dims: usize, r: isize) -> impl Iterator<Item = [isize; 3]> {
    let zr = if dims == 3 { -r..=r } else { 0..=0 };
    zr.flat_map(move |dz| (-r..=r).flat_map(move |dy| (-r..=r).map(move |dx| [dx, dy, dz])))
}

/// The cube of half-width `r` about a cell (a square in 2D) as index offsets in the padded
/// layout, in the order of [`block`], for lookups that skip the bounds checks away from the
/// block's edge.
struct Neighbours {
    st: Stencil,
    /// Offset, flat offset, length of the offset (cells); the first `count` are used.
    offsets: [([isize; 3], isize, f64); 125],
    count: usize,
    /// The cells `ijk` with `lo <= ijk <= hi` have every neighbour in the padded block.
    lo: [isize; 3],
    hi: [isize; 3],
}

impl Neighbours {
    fn new(b: &wetpack_grid::Block, dims: usize, r: isize) -> Self {
        let st = Stencil::new(b);
        let s = st.strides().map(|v| v as isize);
        assert!((0..=2).contains(&r), "a neighbourhood of half-width {r}: at most 2");
        let mut offsets = [([0; 3], 0, 0.0); 125];
        let mut count = 0;
        for o in block(dims, r) {
            let len = ((o[0] * o[0] + o[1] * o[1] + o[2] * o[2]) as f64).sqrt();
            offsets[count] = (o, o[0] * s[0] + o[1] * s[1] + o[2] * s[2], len);
            count += 1;
        }
        let reach = [r, r, if dims == 3 { r } else { 0 }];
        let g = b.ghost.map(|v| v as isize);
        let lo = [0, 1, 2].map(|a| reach[a] - g[a]);
        let hi = [0, 1, 2].map(|a| b.n[a] as isize + g[a] - 1 - reach[a]);
        Neighbours { st, offsets, count, lo, hi }
    }

    /// The neighbours of cell `id` at `ijk`: index (None outside the padded block), offset,
    /// length of the offset.
    fn around(&self, ijk: [isize; 3], id: usize) -> impl Iterator<Item = (Option<usize>, [isize; 3], f64)> + '_ {
        let inner = (0..3).all(|a| ijk[a] >= self.lo[a] && ijk[a] <= self.hi[a]);
        self.offsets[..self.count].iter().map(move |&(off, flat, len)| {
            let nb = if inner { Some((id as isize + flat) as usize) } else { self.st.at(ijk, off) };
            (nb, off, len)
        })
    }
}

/// The neighbour of `ijk` in the layer one cell shallower, the cells `above` of the list
/// (empty for depth 1), that lies furthest along `n`. Cells are listed in order of depth, so
/// that layer is complete; `listed` holds a listed cell's index in the list, and [`UNLISTED`]
/// or more elsewhere.
fn parent_of(
    nbs: &Neighbours,
    cell: (usize, [isize; 3]),
    n: [f64; 3],
    above: Range<usize>,
    listed: &[u32],
) -> Option<usize> {
    if above.is_empty() {
        return None;
    }
    nbs.around(cell.1, cell.0)
        .filter_map(|(nb, off, len)| {
            let at = listed[nb?] as usize;
            if !above.contains(&at) {
                return None;
            }
            let along = (off[0] as f64 * n[0] + off[1] as f64 * n[1] + off[2] as f64 * n[2]) / len;
            Some((at, along))
        })
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(at, _)| at)
}

impl SolidWetting {
    /// The masked solid of `dom` with angle `theta` (radians): its cells within
    /// [`SOLID_DEPTH`] (Chebyshev distance) of a fluid cell, surface normal (into the fluid)
    /// `normal(x)` at a cell centre `x`.
    pub fn on_mask(dom: &FlowDomain, theta: f64, normal: &dyn Fn([f64; 3]) -> [f64; 3]) -> Self {
        let b = &dom.block;
        let st = Stencil::new(b);
        let nbs = Neighbours::new(b, dom.dims, 1);
        let dims = dom.dims;
        // Index in `cells` of each listed solid cell (NOT_LISTED: not listed).
        let mut listed = vec![NOT_LISTED; b.len()];
        let mut cells: Vec<SolidCell> = Vec::new();
        let mut above = 0..0;
        let mut layer_start = vec![0];
        for d in 1..=SOLID_DEPTH {
            let start = cells.len();
            for (i, j, k) in b.owned() {
                let id = b.idx(i, j, k);
                let ijk = [i, j, k];
                if dom.fluid[id] || listed[id] != NOT_LISTED {
                    continue;
                }
                let near = |off: [isize; 3]| st.at(ijk, off).is_some_and(|nb| dom.fluid[nb]);
                if !block(dims, d).any(near) {
                    continue;
                }
                let n = normal(b.centre(i, j, k));
                let parent = parent_of(&nbs, (id, ijk), n, above.clone(), &listed);
                listed[id] = cells.len() as u32;
                cells.push(SolidCell {
                    id,
                    ijk,
                    normal: n,
                    theta,
                    depth: d,
                    group: u32::MAX,
                    parent: parent_tag(parent),
                });
            }
            above = start..cells.len();
            layer_start.push(cells.len());
        }
        let mut sw = SolidWetting {
            cells,
            nearest: false,
            surfaces: Vec::new(),
            layer_start,
            ids: Vec::new(),
            groups: Vec::new(),
            ring: Vec::new(),
            ring_start: Vec::new(),
            by_group: Vec::new(),
            found: FoundParents::default(),
        };
        sw.index();
        sw
    }

    /// The cells inside grains, layered through the whole interior: depth 1 where a neighbour
    /// (Chebyshev distance 1) is `open` (fluid outside every grain), depth d + 1 where a
    /// neighbour is at depth d. The depths and the order depend on the cells alone: the cells'
    /// normals are left zero and their parents unset, both follow the grains' surfaces and are
    /// found where the fill needs them ([`SolidWetting::grain_parent`]). `listed` (one entry per
    /// padded cell, all `u32::MAX` on entry) holds on return each listed cell's index in
    /// `cells`, `u32::MAX` elsewhere. Depth 1 takes one parallel pass over `inside`; each
    /// deeper layer is found from the neighbours of the layer above it, so the whole layering
    /// costs a fixed number of neighbour visits per cell.
    pub fn in_grains<O: Fn(usize) -> bool + Sync + ?Sized>(
        &mut self,
        dom: &FlowDomain,
        inside: &[GrainCell],
        open: &O,
        listed: &mut [u32],
        scratch: &mut LayerScratch,
    ) {
        use rayon::prelude::*;
        assert!(inside.len() < UNLISTED as usize, "too many grain cells for 32-bit layering tags");
        let nbs = Neighbours::new(&dom.block, dom.dims, 1);
        let b = &dom.block;
        let LayerScratch { pending, near } = scratch;
        // The normal and the parent are set below, once the layers stand.
        let cell_of = |g: &GrainCell, ijk: [isize; 3], depth: isize| SolidCell {
            id: g.id,
            ijk,
            normal: [0.0; 3],
            theta: g.theta,
            depth,
            group: g.group,
            parent: NO_PARENT,
        };
        let cells = &mut self.cells;
        cells.clear();
        pending.clear();
        pending.extend(0..inside.len());
        // Depth 1: the cells next to the open fluid, found in parallel and listed in the order
        // of the scan below.
        near.clear();
        near.resize(inside.len(), false);
        near.par_iter_mut().zip(inside).with_min_len(CELLS_PER_TASK).for_each(|(near, g)| {
            *near = nbs.around(b.ijk_of(g.id), g.id).any(|(nb, _, _)| nb.is_some_and(open));
        });
        let mut k = 0;
        while k < pending.len() {
            if near[pending[k]] {
                let g = &inside[pending[k]];
                cells.push(cell_of(g, b.ijk_of(g.id), 1));
                pending.swap_remove(k);
            } else {
                k += 1;
            }
        }
        // The cells still to be layered carry their index in `inside`, tagged above every
        // index of `cells`; a listed cell carries its index in `cells`.
        for &k in pending.iter() {
            listed[inside[k].id] = UNLISTED + k as u32;
        }
        for (at, cell) in cells.iter().enumerate() {
            listed[cell.id] = at as u32;
        }
        self.layer_start.clear();
        self.layer_start.push(0);
        let (mut from, mut d) = (0, 2);
        while from < cells.len() {
            let to = cells.len();
            self.layer_start.push(to);
            for at in from..to {
                let (id, ijk) = (cells[at].id, cells[at].ijk);
                for (nb, off, _) in nbs.around(ijk, id) {
                    let Some(nb) = nb else { continue };
                    if listed[nb] == NOT_LISTED || listed[nb] < UNLISTED {
                        continue;
                    }
                    let nb_ijk = [ijk[0] + off[0], ijk[1] + off[1], ijk[2] + off[2]];
                    // Listed at once: a cell's depth is its distance from the layer above, which
                    // does not depend on the order.
                    let k = (listed[nb] - UNLISTED) as usize;
                    listed[nb] = cells.len() as u32;
                    cells.push(cell_of(&inside[k], nb_ijk, d));
                }
            }
            from = to;
            d += 1;
        }
        // Cells with no path to the fluid (a grain wholly inside a masked solid) are left out.
        for g in inside {
            if listed[g.id] >= UNLISTED {
                listed[g.id] = NOT_LISTED;
            }
        }
        self.index();
    }

    /// Each cell's index and group into the side lists the fill reads.
    fn index(&mut self) {
        self.ids.clear();
        self.groups.clear();
        self.ids.extend(self.cells.iter().map(|c| u32::try_from(c.id).expect("fewer than 2^32 padded cells")));
        self.groups.extend(self.cells.iter().map(|c| c.group));
    }

    /// The parent of the grain cell `at` of a layering by [`SolidWetting::in_grains`]: the
    /// neighbour one layer shallower that lies furthest along its grain's outward normal at its
    /// centre ([`parent_of`]); None at depth 1. `listed` as [`SolidWetting::in_grains`] leaves
    /// it. Found where the fill needs it (a grain with no interface near, but not pure): the
    /// normals follow the grains' surfaces, so nothing is kept from step to step.
    fn grain_parent(&self, nbs: &Neighbours, b: &wetpack_grid::Block, at: usize, listed: &[u32]) -> Option<usize> {
        let cell = &self.cells[at];
        let ijk = cell.ijk;
        let normal = self.surfaces[cell.group as usize].nearest(b.centre(ijk[0], ijk[1], ijk[2])).0;
        parent_of(nbs, (cell.id, ijk), normal, self.layer(cell.depth as usize - 1), listed)
    }

    /// Forget the parents found for grain cells (call whenever the surfaces or the cells
    /// change): they follow the surfaces' normals.
    pub fn forget_parents(&mut self) {
        let n = self.cells.len();
        self.found.0.truncate(n);
        self.found.0.iter().for_each(|p| p.store(UNFOUND, Relaxed));
        self.found.0.resize_with(n, || AtomicU32::new(UNFOUND));
    }

    /// [`SolidWetting::grain_parent`], found once between calls of
    /// [`SolidWetting::forget_parents`] (every fill of a step asks again).
    fn found_parent(&self, nbs: &Neighbours, b: &wetpack_grid::Block, at: usize, listed: &[u32]) -> Option<usize> {
        let Some(slot) = self.found.0.get(at) else { return self.grain_parent(nbs, b, at, listed) };
        match slot.load(Relaxed) {
            UNFOUND => {
                let p = self.grain_parent(nbs, b, at, listed)?;
                slot.store(p as u32, Relaxed);
                Some(p)
            }
            p => Some(p as usize),
        }
    }

    /// The indices in `cells` of the cells of depth `d` (from 1; empty where there are none).
    pub fn layer(&self, d: usize) -> Range<usize> {
        match (d.checked_sub(1).and_then(|p| self.layer_start.get(p)), self.layer_start.get(d)) {
            (Some(&a), Some(&b)) => a..b,
            _ => 0..0,
        }
    }

    /// List, per group, the open cells within two cells of the group's cells next to the
    /// fluid: everything [`solid_contact`] reads for them. A group whose listed cells all hold
    /// exactly 0 (or all exactly 1) has no interface within reach, and each of its cells next
    /// to the fluid takes that colour, the mean of its open neighbours; the fill then skips
    /// their neighbourhoods, with the same result to the bit. Call after the cells change.
    /// `listed_by` is scratch of one entry per padded cell, `u32::MAX` at every open cell on
    /// entry and on return (the last group that listed each open cell while the rings are
    /// built); other entries are not touched.
    pub fn set_rings<O: Fn(usize) -> bool + ?Sized>(&mut self, dom: &FlowDomain, open: &O, listed_by: &mut [u32]) {
        let nbs = Neighbours::new(&dom.block, dom.dims, 2);
        let groups = self.cells.iter().map(|c| c.group as usize + 1).max().unwrap_or(0);
        // The cells next to the fluid, grouped by a counting sort: ring_start[g] counts
        // group g - 1, then holds group g's start, then (as the cursor of the placement) its
        // end, until the rings take it over below.
        let surface = |c: &SolidCell| c.depth == 1 && c.group != u32::MAX;
        self.ring_start.clear();
        self.ring_start.resize(groups + 1, 0);
        for c in self.cells.iter().filter(|c| surface(c)) {
            self.ring_start[c.group as usize + 1] += 1;
        }
        for g in 0..groups {
            self.ring_start[g + 1] += self.ring_start[g];
        }
        self.by_group.clear();
        self.by_group.resize(self.ring_start[groups], 0);
        for (at, c) in self.cells.iter().enumerate().filter(|(_, c)| surface(c)) {
            let cursor = &mut self.ring_start[c.group as usize];
            self.by_group[*cursor] = at as u32;
            *cursor += 1;
        }
        // Each group's open cells within two cells, each listed once, in increasing index.
        assert_eq!(listed_by.len(), dom.block.len(), "one scratch entry per padded cell");
        self.ring.clear();
        let mut a = 0;
        for g in 0..groups {
            let b = self.ring_start[g];
            self.ring_start[g] = self.ring.len();
            let first = self.ring.len();
            for &at in &self.by_group[a..b] {
                let cell = &self.cells[at as usize];
                for (nb, _, _) in nbs.around(cell.ijk, cell.id) {
                    if let Some(nb) = nb.filter(|&nb| open(nb)) {
                        if listed_by[nb] != g as u32 {
                            listed_by[nb] = g as u32;
                            self.ring.push(nb);
                        }
                    }
                }
            }
            self.ring[first..].sort_unstable();
            a = b;
        }
        self.ring_start[groups] = self.ring.len();
        for &id in &self.ring {
            listed_by[id] = u32::MAX;
        }
    }

    /// Number of grains (groups) the rings are built for.
    pub fn groups(&self) -> usize {
        self.ring_start.len().saturating_sub(1)
    }

    /// The open cells within two cells of grain `g`'s cells next to the fluid (empty where the
    /// rings are not built).
    pub fn ring(&self, g: usize) -> &[usize] {
        match (self.ring_start.get(g), self.ring_start.get(g + 1)) {
            (Some(&a), Some(&b)) => &self.ring[a..b],
            _ => &[],
        }
    }

    /// Per group, the one pure colour (exactly 0 or 1) every listed open cell holds, if any
    /// (none where the rings are not built).
    fn pure_groups(&self, c: &[f64], out: &mut Vec<Option<f64>>) {
        out.clear();
        for g in 0..self.groups() {
            let cells = self.ring(g);
            let first = cells.first().map(|&id| c[id]);
            let pure = first.filter(|&v| (v == 0.0 || v == 1.0) && cells.iter().all(|&id| c[id] == v));
            out.push(pure);
        }
    }
}

/// In [`FoundParents`], a parent not yet found.
const UNFOUND: u32 = u32::MAX - 1;

/// Per grain cell, its parent (index in the cells) once found, [`UNFOUND`] before: written by
/// the fill's parallel passes, each cell its own entry.
#[derive(Debug, Default)]
struct FoundParents(Vec<AtomicU32>);

impl Clone for FoundParents {
    fn clone(&self) -> Self {
        FoundParents(self.0.iter().map(|p| AtomicU32::new(p.load(Relaxed))).collect())
    }
}

/// Scratch of [`SolidWetting::in_grains`].
#[derive(Debug, Clone, Default)]
pub struct LayerScratch {
    /// The grain cells not yet layered, by index in the cells handed over.
    pending: Vec<usize>,
    /// Per cell handed over, whether it lies next to the open fluid.
    near: Vec<bool>,
}

/// Scratch of [`solid_contact`].
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
pub struct ContactScratch {
    values: Vec<f64>,
    /// Per cell, the least and largest colour of the open cells within two cells of the cell
    /// whose interface it continues (its own for a cell next to the fluid).
    bounds: Vec<[f64; 2]>,
    /// Per cell one cell from the fluid, the contact its interface makes (None: no interface
    /// near).
    sources: Vec<Option<(Wetting, [isize; 3])>>,
    /// Per cell, the index (among the cells one cell from the fluid) of the source whose
    /// interface it continues, [`NO_SOURCE`] where none: a deeper cell refers to its source
    /// instead of holding a copy of it.
    origin: Vec<u32>,
    /// Per group, the cells one cell from the fluid that found a source: (i, j, k) and index
    /// in `cells`, in order of i, then of the index ([`nearest_source`]).
    by_group: Vec<Vec<([isize; 3], u32)>>,
    /// Per group, its pure colour ([`SolidWetting::set_rings`]).
    #[serde(skip)]
    pure: Vec<Option<f64>>,
    /// Per cell one cell from the fluid with a source, the plane its straight continuation
    /// cuts from a grain's cells ([`Wetting::straight`]).
    #[serde(skip)]
    straight: Vec<Option<Plane>>,
}

/// Solid cells per parallel task of [`solid_contact`].
const CELLS_PER_TASK: usize = 64;

/// The colour at `ijk` (cell coordinates of the solid cell) of the interface `src` turned at
/// its source cell.
fn cut(src: &(Wetting, [isize; 3]), ijk: [isize; 3]) -> f64 {
    src.0.ghost_fraction([0, 1, 2].map(|a| (ijk[a] - src.1[a]) as f64))
}

/// The colour at `ijk` of a source's straight continuation `plane` ([`Wetting::straight`]),
/// the source cell at `at`: `cut(&(w.unbent(), at), ijk)` to the bit.
fn cut_straight(plane: &Plane, at: [isize; 3], ijk: [isize; 3]) -> f64 {
    plane.volume_in([0, 1, 2].map(|a| (ijk[a] - at[a]) as f64), [1.0; 3])
}

/// What a depth-1 solid cell's ghost reads: the fields and the solid.
struct SurfaceContext<'a, O: ?Sized> {
    dom: &'a FlowDomain,
    sw: &'a SolidWetting,
    open: &'a O,
    c: &'a [f64],
    kappa: &'a [f64],
    pure: &'a [Option<f64>],
    /// The cells within two cells (in the order the fill reads them).
    within_two: Neighbours,
}

impl<O: Fn(usize) -> bool + Sync + ?Sized> SurfaceContext<'_, O> {
    /// The ghost of a cell one cell from the fluid: its colour, the range of the open colours
    /// within two cells that bounds it, and the turned interface it continues.
    fn surface_cell(&self, cell: &SolidCell) -> (f64, [f64; 2], Source) {
        let (dom, sw, c, kappa) = (self.dom, self.sw, self.c, self.kappa);
        let b = &dom.block;
        let dims = dom.dims;
        let s = b.stride();
        let (ijk, nw) = (cell.ijk, cell.normal);
        if let Some(&Some(v)) = self.pure.get(cell.group as usize) {
            // No interface within reach: the open neighbours' colour (see set_rings).
            return (v, [v, v], None);
        }
        let mut best: Option<(usize, [isize; 3], isize)> = None;
        let (mut sum, mut count) = (0.0, 0.0);
        let mut range = [f64::INFINITY, f64::NEG_INFINITY];
        for (nb, off, _) in self.within_two.around(ijk, cell.id) {
            let Some(nb) = nb.filter(|&nb| (self.open)(nb)) else { continue };
            let [dx, dy, dz] = off;
            range = [range[0].min(c[nb]), range[1].max(c[nb])];
            if dx.abs() <= 1 && dy.abs() <= 1 && dz.abs() <= 1 {
                sum += c[nb];
                count += 1.0;
            }
            let dist = dx * dx + dy * dy + dz * dz;
            if interfacial(c[nb]) && best.is_none_or(|(_, _, d)| dist < d) {
                best = Some((nb, off, dist));
            }
        }
        let turned = best.and_then(|(nb, off, _)| {
            let src = [0, 1, 2].map(|a| ijk[a] + off[a]);
            let (nw, p_w) = match sw.surfaces.get(cell.group as usize) {
                // A grain: its normal at the surface point nearest the source, in the
                // source's cell coordinates.
                Some(gs) => {
                    let x = b.centre(src[0], src[1], src[2]);
                    let (n, p) = gs.nearest(x);
                    (n, [0, 1, 2].map(|a| (p[a] - x[a]) / b.h + 0.5))
                }
                // A masked cell at -off from the source: its surface is its face, half a
                // cell from its centre along its normal.
                None => {
                    let centre = off.map(|v| 0.5 - v as f64);
                    (nw, [0, 1, 2].map(|a| centre[a] + 0.5 * nw[a]))
                }
            };
            let k = kappa.get(nb).copied().filter(|k| k.is_finite()).unwrap_or(0.0);
            let kh = normal_curvature(k, dims) * b.h;
            let m = myc_normal(c, nb, s, dims);
            let mut w = Wetting::on_surface(m, nw, p_w, cell.theta, c[nb], kh)?;
            if let Some(gs) = sw.surfaces.get(cell.group as usize) {
                // On a curved surface the angle is taken about the normal at the contact line
                // itself, not at the point nearest the source (1 degree apart at 10 cells per
                // radius, enough to tilt the continuation across the grain). The contact line
                // moves with the normal, so the two are iterated; each pass shrinks the tilt
                // by about the source's distance from the surface over the radius.
                let x = b.centre(src[0], src[1], src[2]);
                let mut last = [f64::NAN; 3];
                for _ in 0..CONTACT_PASSES {
                    let line = w.contact_point();
                    let (n, p) = gs.nearest([0, 1, 2].map(|a| x[a] + (line[a] - 0.5) * b.h));
                    if (0..3).all(|a| (n[a] - last[a]).abs() < 1e-12) {
                        break;
                    }
                    last = n;
                    w = Wetting::on_surface(m, n, [0, 1, 2].map(|a| (p[a] - x[a]) / b.h + 0.5), cell.theta, c[nb], kh)?;
                }
            }
            Some((w, src))
        });
        // Inside a grain the continued interface of a faint trace holds no more of it than the
        // fluid around it: c = 1e-5 next to a grain must not continue as a full cell of phase 1
        // inside the grain, which a moving grain would then carry out.
        // Only a faint neighbourhood bounds the ghost: a real contact line, a thin wedge near
        // 0 or 180 degrees included, has at least FAINT of each phase within two cells, and
        // its continued plane may rightly hold more than its neighbours. Masked solids do not
        // move, so their colour never leaves them: they keep the plain continuation.
        if range[0] > range[1] || !sw.nearest || (range[1] >= FAINT && range[0] <= 1.0 - FAINT) {
            range = [0.0, 1.0];
        }
        let v = match &turned {
            Some(src) => cut(src, ijk),
            None if count > 0.0 => sum / count,
            None => c[cell.id],
        }
        .clamp(range[0], range[1]);
        (v, range, turned)
    }
}

/// The turned interface a solid cell's ghost continues, with the open cell it was turned at.
type Source = Option<(Wetting, [isize; 3])>;

/// In [`ContactScratch`]'s origins, a cell that continues no interface.
const NO_SOURCE: u32 = u32::MAX;

/// Colour of the solid cells of `sw` (see the module doc); `open(id)` tells a fluid cell whose
/// colour counts. A cell one cell from the fluid takes the interface of the nearest interfacial
/// open cell within two cells, turned to the contact angle about the solid's normal and cut
/// from the solid cell; where no interface is near, the mean colour of its open neighbours. A
/// deeper cell continues an interface found one cell from the fluid: for a masked solid its
/// parent's (the same source plane, cut from the deeper cell); inside a grain the nearest of
/// the grain's, so that the continued interface crosses the grain from one contact line to the
/// next (a flat interface meeting a grain at its angle continues flat through it). Where there
/// is none, the parent's colour. Values are gathered first so the result does not depend on
/// the order of the cells. The cells are listed in order of depth (depth 1 first), and a cell
/// reads only shallower cells, so each depth is one parallel pass. `listed` holds each grain
/// cell's index in `sw.cells` (as [`SolidWetting::in_grains`] leaves it; empty for a masked
/// solid, whose parents are listed).
pub fn solid_contact<O: Fn(usize) -> bool + Sync + ?Sized>(
    dom: &FlowDomain,
    sw: &SolidWetting,
    open: &O,
    c: &mut [f64],
    kappa: &[f64],
    listed: &[u32],
    scratch: &mut ContactScratch,
) {
    use rayon::prelude::*;
    let within_one = Neighbours::new(&dom.block, dom.dims, 1);
    let ContactScratch { values, bounds, sources, origin, by_group, pure, straight } = scratch;
    let n = sw.cells.len();
    assert!(n < NO_SOURCE as usize, "too many solid cells for 32-bit source indices");
    assert!(sw.ids.len() == n && sw.groups.len() == n, "the side lists follow the cells");
    // Depth 1 (the cells without a parent) comes first. Every entry of the scratch is written
    // below before it is read.
    let first = sw.layer(1).end;
    values.resize(n, 0.0);
    bounds.resize(n, [0.0; 2]);
    sources.resize(first, None);
    origin.resize(n, NO_SOURCE);
    by_group.iter_mut().for_each(Vec::clear);
    sw.pure_groups(c, pure);
    let cr: &[f64] = &*c;
    // Depth 1: each cell from the open cells around it.
    let within_two = Neighbours::new(&dom.block, dom.dims, 2);
    let ctx = SurfaceContext { dom, sw, open, c: cr, kappa, pure, within_two };
    (&mut values[..first], &mut bounds[..first], &mut sources[..first])
        .into_par_iter()
        .enumerate()
        .with_min_len(CELLS_PER_TASK)
        .for_each(|(at, (v, r, src))| (*v, *r, *src) = ctx.surface_cell(&sw.cells[at]));
    for (at, (src, o)) in sources.iter().zip(origin.iter_mut()).enumerate() {
        *o = if src.is_some() { at as u32 } else { NO_SOURCE };
    }
    straight.clear();
    if sw.nearest {
        straight.extend(sources.iter().map(|src| src.as_ref().map(|(w, _)| w.straight())));
        for (at, cell) in sw.cells[..first].iter().enumerate() {
            if sources[at].is_some() {
                let g = cell.group as usize;
                if by_group.len() <= g {
                    by_group.resize_with(g + 1, Vec::new);
                }
                by_group[g].push((cell.ijk, at as u32));
            }
        }
        by_group.iter_mut().for_each(|list| list.sort_unstable_by_key(|&(ijk, at)| (ijk[0], at)));
    }
    // Deeper cells, one depth at a time, from the shallower ones.
    let by_group: &[Vec<([isize; 3], u32)>] = by_group;
    let (pure, straight): (&[Option<f64>], &[Option<Plane>]) = (pure, straight);
    for depth in 2.. {
        let layer = sw.layer(depth);
        if layer.is_empty() {
            break;
        }
        let (start, len) = (layer.start, layer.len());
        let (done_v, rest_v) = values.split_at_mut(start);
        let (done_b, rest_b) = bounds.split_at_mut(start);
        let (done_o, rest_o) = origin.split_at_mut(start);
        let (done_v, done_b, done_o, sources) = (&*done_v, &*done_b, &*done_o, &*sources);
        (&mut rest_v[..len], &mut rest_b[..len], &mut rest_o[..len])
            .into_par_iter()
            .enumerate()
            .with_min_len(CELLS_PER_TASK)
            .for_each(|(i, (v, r, o))| {
                if let Some(&Some(colour)) = pure.get(sw.groups[start + i] as usize) {
                    // A pure group has no source: each cell takes its parent's colour, which
                    // is the group's.
                    (*v, *r, *o) = (colour, [colour, colour], NO_SOURCE);
                    return;
                }
                let cell = &sw.cells[start + i];
                // The parent: a masked solid's is listed, a grain's is found here.
                let parent = || {
                    cell.parent()
                        .or_else(|| sw.found_parent(&within_one, &dom.block, start + i, listed))
                        .expect("a cell below depth 1 has a parent")
                };
                let from = if sw.nearest {
                    nearest_source(by_group, cell)
                } else {
                    let p = parent();
                    (done_o[p] != NO_SOURCE).then_some(p)
                };
                // A source is found exactly where `from` is (it names a cell with one).
                let (value, range, root) = match from {
                    Some(k) => {
                        let root = done_o[k];
                        let src = sources[root as usize].as_ref().expect("a source");
                        // Across a grain the continuation is straight: bent by the curvature
                        // of the interface at the contact line, it curls over a grain's width.
                        let value = if sw.nearest {
                            let plane = straight[root as usize].as_ref().expect("a source's plane");
                            cut_straight(plane, src.1, cell.ijk)
                        } else {
                            cut(src, cell.ijk)
                        };
                        (value, done_b[k], root)
                    }
                    None => {
                        let p = parent();
                        (done_v[p], done_b[p], NO_SOURCE)
                    }
                };
                (*v, *r, *o) = (value.clamp(range[0], range[1]), range, root);
            });
    }
    if sw.nearest {
        // Grain cells next to the fluid but far from any interface continue the nearest
        // contact too: where a contact angle near 0 or 180 degrees lays the continued
        // interface along the surface, it crosses them. (They read only cells with a source,
        // and change only cells without one.)
        let (bounds, sources) = (&*bounds, &*sources);
        values[..first].par_iter_mut().enumerate().with_min_len(CELLS_PER_TASK).for_each(|(at, v)| {
            let cell = &sw.cells[at];
            if sources[at].is_none() {
                if let Some(k) = nearest_source(by_group, cell) {
                    if let (Some((_, src)), Some(plane)) = (sources[k], &straight[k]) {
                        // Bounded by the source's range; further than REACH cells from the
                        // source also by the cell's own, so that the plane continued across
                        // a grain puts no phase into a pure neighbourhood of the other.
                        let (own, range) = (bounds[at], bounds[k]);
                        let o = sw.cells[k].ijk;
                        let d2: isize = (0..3).map(|a| (o[a] - cell.ijk[a]) * (o[a] - cell.ijk[a])).sum();
                        let (lo, hi) = if d2 <= REACH * REACH {
                            (range[0], range[1])
                        } else {
                            (range[0].max(own[0]), range[1].min(own[1]))
                        };
                        *v = cut_straight(plane, src, cell.ijk).clamp(lo.min(hi), hi);
                    }
                }
            }
        });
    }
    for (&id, &v) in sw.ids.iter().zip(values.iter()) {
        c[id as usize] = v;
    }
}

/// The cell of `cell`'s group, one cell from the fluid and with a source, nearest to it (the
/// first listed of those equally near). The group's list is in order of i, so the search walks
/// out from the cell's i both ways and stops where i alone is further than the nearest found.
fn nearest_source(by_group: &[Vec<([isize; 3], u32)>], cell: &SolidCell) -> Option<usize> {
    let ijk = cell.ijk;
    let list = by_group.get(cell.group as usize)?;
    let start = list.partition_point(|&(o, _)| o[0] < ijk[0]);
    let mut best: Option<(isize, u32)> = None;
    let mut visit = |&(o, at): &([isize; 3], u32)| {
        let dx = o[0] - ijk[0];
        if best.is_some_and(|(d2, _)| dx * dx > d2) {
            return false;
        }
        let d2: isize = (0..3).map(|a| (o[a] - ijk[a]) * (o[a] - ijk[a])).sum();
        if best.is_none_or(|b| (d2, at) < b) {
            best = Some((d2, at));
        }
        true
    };
    for entry in &list[start..] {
        if !visit(entry) {
            break;
        }
    }
    for entry in list[..start].iter().rev() {
        if !visit(entry) {
            break;
        }
    }
    best.map(|(_, at)| at as usize)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vof::contact::ColourGhosts;
    use wetpack_grid::{Block, BoundaryKind};

    /// A 2D square of 40 x 40 unit cells in walls.
    fn walled_square() -> (Block, FlowDomain) {
        let n = 40;
        let block = Block::single([n as f64, n as f64, 1.0], [n, n, 1], [0.0; 3]).unwrap();
        let dom = FlowDomain::boxed(block.clone(), BoundaryKind::Wall).unwrap();
        (block, dom)
    }

    /// The cells of `block` whose centres lie inside the disks (centre, radius), the first
    /// disk that holds a centre taking the cell, at 1 radian.
    fn disk_cells(block: &Block, disks: &[([f64; 2], f64)]) -> Vec<GrainCell> {
        let mut cells = Vec::new();
        for (i, j, k) in block.owned() {
            let x = block.centre(i, j, k);
            let hit = disks.iter().enumerate().find(|(_, (d, r))| (x[0] - d[0]).hypot(x[1] - d[1]) < *r);
            if let Some((g, _)) = hit {
                cells.push(GrainCell { id: block.idx(i, j, k), theta: 1.0, group: g as u32 });
            }
        }
        cells
    }

    /// Two disks, one in pure oil and one cut by an interface: the fill that skips the pure
    /// grain's neighbourhoods (`set_rings`) gives every ghost the colour the full fill gives,
    /// to the bit.
    #[test]
    fn skipping_pure_grains_changes_no_ghost() {
        let (block, dom) = walled_square();
        let disks = [[12.0, 20.0], [28.0, 20.0]];
        let (mut cells, mut surfaces) = (Vec::new(), Vec::new());
        for (g, d) in disks.iter().enumerate() {
            surfaces.push(GrainSurface { centre: [d[0], d[1], 0.5], radius: 6.0, planar: true });
            for (i, j, k) in block.owned() {
                let x = block.centre(i, j, k);
                let (dx, dy) = (x[0] - d[0], x[1] - d[1]);
                let r = (dx * dx + dy * dy).sqrt();
                if r < 6.0 {
                    cells.push(GrainCell { id: block.idx(i, j, k), theta: 1.2, group: g as u32 });
                }
            }
        }
        let mut c = vec![0.0; block.len()];
        for (i, j, k) in block.owned() {
            let x = block.centre(i, j, k);
            if x[0] > 22.0 {
                c[block.idx(i, j, k)] = (20.4 - (x[1] - 0.5)).clamp(0.0, 1.0);
            }
        }
        let mut ghosts = ColourGhosts::new([None; 6]);
        ghosts.set_grain_cells(&dom, &cells, &surfaces);
        let mut full = ghosts.clone();
        full.grains.ring.clear();
        full.grains.ring_start.clear();
        let (mut fast_c, mut full_c) = (c.clone(), c);
        ghosts.fill(&dom, &mut fast_c, &[]);
        full.fill(&dom, &mut full_c, &[]);
        let mut pure = Vec::new();
        ghosts.grains.pure_groups(&fast_c, &mut pure);
        assert_eq!(pure, vec![Some(0.0), None], "the first disk lies in pure oil, the second at the interface");
        assert!(cells.iter().any(|g| g.group == 1 && full_c[g.id] > 0.0 && full_c[g.id] < 1.0), "ghosts cut");
        for g in &cells {
            assert_eq!(fast_c[g.id].to_bits(), full_c[g.id].to_bits(), "cell {}", g.id);
        }
    }

    /// Grains that move without changing the cells they hold fill as they would in a new
    /// ghost fill: the same ghosts, to the bit, as a layering built afresh with the moved
    /// surfaces (no parent kept from before the move), for a disk cut by an interface and for
    /// one in a faint trace of phase 1 (no interface near, not pure: its deep cells take their
    /// parents' colour, and the parents turn with the normals, so some ghost changes with the
    /// move).
    #[test]
    fn moved_grains_fill_as_a_new_layering() {
        let (block, dom) = walled_square();
        let disks = [([12.0, 20.0], 8.0), ([29.5, 21.0], 4.5)];
        let cells = disk_cells(&block, &disks);
        let surfaces = |shift: [f64; 2]| -> Vec<GrainSurface> {
            disks
                .iter()
                .map(|&(d, r)| GrainSurface {
                    centre: [d[0] + shift[0], d[1] + shift[1], 0.5],
                    radius: r,
                    planar: true,
                })
                .collect()
        };
        // A faint trace growing along x and y on the left, an interface at y = 20.6 on the right.
        let mut c = vec![0.0; block.len()];
        for (i, j, k) in block.owned() {
            let x = block.centre(i, j, k);
            c[block.idx(i, j, k)] =
                if x[0] < 22.0 { 1e-9 * (1.0 + x[0] + 2.0 * x[1]) } else { (20.6 - (x[1] - 0.5)).clamp(0.0, 1.0) };
        }
        let fill = |g: &mut ColourGhosts| {
            let mut out = c.clone();
            g.fill(&dom, &mut out, &[]);
            out
        };
        let mut kept = ColourGhosts::new([None; 6]);
        kept.set_grain_cells(&dom, &cells, &surfaces([0.0; 2]));
        let unmoved = fill(&mut kept);
        let moved = surfaces([0.31, -0.27]);
        kept.set_grain_cells(&dom, &cells, &moved);
        let mut fresh = ColourGhosts::new([None; 6]);
        fresh.set_grain_cells(&dom, &cells, &moved);
        let (a, b) = (fill(&mut kept), fill(&mut fresh));
        let mut pure = Vec::new();
        kept.grains.pure_groups(&c, &mut pure);
        assert_eq!(pure, vec![None, None], "neither disk is pure");
        for g in &cells {
            assert_eq!(a[g.id].to_bits(), b[g.id].to_bits(), "cell {}", g.id);
        }
        assert!(cells.iter().any(|g| g.group == 1 && a[g.id] > 0.01 && a[g.id] < 0.99), "the interface is continued");
        assert!(cells.iter().any(|g| g.group == 0 && a[g.id] != unmoved[g.id]), "the faint disk's ghosts follow");
        assert_eq!(kept.listed, fresh.listed);
    }

    /// The breadth-first layering gives every grain cell its Chebyshev distance to the open
    /// cells (two touching disks, one wholly covering a corner of the other's neighbourhood),
    /// lists the cells in order of depth, and gives each deeper cell a parent one layer up,
    /// adjacent to it and furthest along its normal; `listed` names each layered cell's index.
    #[test]
    fn layers_are_the_distance_to_the_fluid() {
        let (block, dom) = walled_square();
        let disks = [([14.0, 20.0], 8.0), ([25.5, 21.0], 5.5)];
        let cells = disk_cells(&block, &disks);
        let mut inside = vec![false; block.len()];
        cells.iter().for_each(|g| inside[g.id] = true);
        let open = |id: usize| dom.fluid[id] && !inside[id];
        let mut listed = vec![u32::MAX; block.len()];
        let surfaces: Vec<GrainSurface> =
            disks.iter().map(|&(d, r)| GrainSurface { centre: [d[0], d[1], 0.5], radius: r, planar: true }).collect();
        let mut layered = SolidWetting { surfaces: surfaces.clone(), ..Default::default() };
        layered.in_grains(&dom, &cells, &open, &mut listed, &mut LayerScratch::default());
        let out = &layered.cells;
        assert_eq!(out.len(), cells.len(), "every grain cell is layered");
        for (id, &at) in listed.iter().enumerate() {
            let expected = out.iter().position(|c| c.id == id).map_or(u32::MAX, |at| at as u32);
            assert_eq!(at, expected, "listed holds each layered cell's index");
        }
        assert!(out.windows(2).all(|w| w[0].depth <= w[1].depth), "listed in order of depth");
        let deepest = out.iter().map(|c| c.depth as usize).max().unwrap();
        let mut covered = 0;
        for d in 1..=deepest {
            let layer = layered.layer(d);
            assert_eq!(layer.start, covered, "layer {d} follows the one above");
            assert!(out[layer.clone()].iter().all(|c| c.depth as usize == d), "layer {d}");
            covered = layer.end;
        }
        assert_eq!(covered, out.len(), "the layers hold every cell");
        assert!(layered.layer(deepest + 1).is_empty() && layered.layer(0).is_empty());
        let opens: Vec<[isize; 3]> =
            block.owned().filter(|&(i, j, k)| open(block.idx(i, j, k))).map(|(i, j, k)| [i, j, k]).collect();
        let nbs = Neighbours::new(&block, 2, 1);
        for (at, cell) in out.iter().enumerate() {
            let distance = opens.iter().map(|o| (o[0] - cell.ijk[0]).abs().max((o[1] - cell.ijk[1]).abs())).min();
            assert_eq!(Some(cell.depth), distance, "cell {:?}", cell.ijk);
            match layered.grain_parent(&nbs, &block, at, &listed) {
                None => assert_eq!(cell.depth, 1),
                Some(p) => {
                    let q = &out[p];
                    let off = [q.ijk[0] - cell.ijk[0], q.ijk[1] - cell.ijk[1]];
                    assert_eq!(q.depth, cell.depth - 1, "parent one layer up");
                    assert!(off[0].abs() <= 1 && off[1].abs() <= 1, "parent adjacent");
                    // The normal of the grain whose cell it is, at the cell's centre.
                    let x = block.centre(cell.ijk[0], cell.ijk[1], 0);
                    let (d, _) = disks[cell.group as usize];
                    let r = (x[0] - d[0]).hypot(x[1] - d[1]);
                    let normal = [(x[0] - d[0]) / r, (x[1] - d[1]) / r];
                    let along = |o: [isize; 2]| {
                        (o[0] as f64 * normal[0] + o[1] as f64 * normal[1])
                            / ((o[0] * o[0] + o[1] * o[1]) as f64).sqrt()
                    };
                    let best = out
                        .iter()
                        .filter(|r| r.depth == cell.depth - 1)
                        .map(|r| [r.ijk[0] - cell.ijk[0], r.ijk[1] - cell.ijk[1]])
                        .filter(|o| o[0].abs() <= 1 && o[1].abs() <= 1)
                        .map(along)
                        .fold(f64::MIN, f64::max);
                    assert!((along(off) - best).abs() < 1e-12, "parent furthest along the normal");
                }
            }
        }
        assert!(out.iter().any(|c| c.depth >= 6), "the large disk is layered through its interior");
    }
}
