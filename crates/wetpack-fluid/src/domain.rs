//! The flow domain: which cells hold fluid and what each face of the MAC grid is.
//!
//! A face is an unknown of the flow (`Interior`: both cells fluid, or a periodic boundary face;
//! `Outlet`: its pressure is prescribed across it) or fixed (`Wall`: zero normal velocity,
//! including every face that touches a solid cell of the mask; `Inlet`: a prescribed inflow).
//! `Image` marks face `n` of a periodic axis, the copy of face 0.

use crate::FluidError;
use wetpack_grid::{Block, BoundaryKind, CellMask, Face, FaceBoundaries};

/// What a face is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[repr(u8)]
pub enum FaceKind {
    /// Unknown normal velocity between two fluid cells (or across a periodic boundary).
    Interior = 0,
    /// Zero normal velocity.
    Wall = 1,
    /// Prescribed normal velocity.
    Inlet = 2,
    /// Unknown normal velocity; the pressure on the far side is prescribed.
    Outlet = 3,
    /// Copy of face 0 along a periodic axis.
    Image = 4,
}

/// Shape of an inlet patch, in the face's two in-plane coordinates (ascending axis order).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum InletShape {
    /// Disk of `radius` about `centre`.
    Disk {
        /// Centre, m.
        centre: [f64; 2],
        /// Radius, m.
        radius: f64,
    },
    /// Rectangle of `size` about `centre`.
    Rectangle {
        /// Centre, m.
        centre: [f64; 2],
        /// Edge lengths, m.
        size: [f64; 2],
    },
}

/// An inlet patch as asked for.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct InletSpec {
    /// Box face it sits on (a wall face).
    pub face: Face,
    /// Patch shape.
    pub shape: InletShape,
    /// Volumetric flow rate into the domain, m3/s.
    pub flow_rate: f64,
}

/// An inlet patch on the grid: the faces it covers and their velocity.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct InletPatch {
    /// Box face.
    pub face: Face,
    /// Flat indices of the covered faces (normal to `face.axis()`).
    pub faces: Vec<usize>,
    /// Flat indices of the fluid cells behind them.
    pub cells: Vec<usize>,
    /// Discrete patch area, m2.
    pub area: f64,
    /// Flow rate, m3/s.
    pub flow_rate: f64,
    /// Signed face velocity, m/s (positive along the axis).
    pub velocity: f64,
    /// Volumetric source per cell, 1/s: an inlet on a plate of a gap-averaged grid feeds the
    /// cells above it, `div u = Q / (N h^2 b)` there (0 for inlets through faces).
    pub source: f64,
}

/// Geometry, face kinds and boundary data of a flow problem.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct FlowDomain {
    /// The grid block.
    pub block: Block,
    /// Fluid cells (padded layout; ghost cells are fluid only across periodic faces).
    pub fluid: Vec<bool>,
    /// Kind of every face normal to each axis.
    pub kind: [Vec<FaceKind>; 3],
    /// Boundary kind of each box face.
    pub bc: FaceBoundaries,
    /// Tangential velocity of each box wall, m/s (a moving lid).
    pub wall_velocity: [[f64; 3]; 6],
    /// Periodic axes.
    pub periodic: [bool; 3],
    /// Pressure prescribed at outlets, Pa.
    pub outlet_pressure: f64,
    /// Inlet patches.
    pub inlets: Vec<InletPatch>,
    /// 2 for a 2D grid, 3 otherwise.
    pub dims: usize,
    /// The outlet faces normal to each axis (flat indices), for kernels that treat interior
    /// faces in bulk and then correct these.
    pub outlets: [Vec<usize>; 3],
    /// Plate spacing b of a gap-averaged Hele-Shaw grid, m (None: the grid resolves every
    /// direction); see [`FlowDomain::with_gap`].
    pub gap: Option<f64>,
    /// The slowest viscous mode across z plates that the grid resolves, 1/m2
    /// ([`FlowDomain::with_resolved_gap`]; None otherwise).
    #[serde(default)]
    pub resolved_plates: Option<f64>,
    /// The cells fed by a source, sorted ([`FlowDomain::sources`]).
    pub source_cells: Vec<usize>,
}

impl FlowDomain {
    /// Classify cells and faces. `mask` marks solid regions (open fraction < 1/2 is solid);
    /// with `rim_outlet` every face between fluid and a masked solid cell is an outlet.
    pub fn new(
        block: Block,
        bc: FaceBoundaries,
        wall_velocity: [[f64; 3]; 6],
        mask: &CellMask,
        rim_outlet: bool,
        inlets: &[InletSpec],
        outlet_pressure: f64,
    ) -> Result<Self, FluidError> {
        let dims = if block.is_2d() { 2 } else { 3 };
        let mut periodic = [false; 3];
        for a in 0..3 {
            let lo = bc.0[2 * a] == BoundaryKind::Periodic;
            let hi = bc.0[2 * a + 1] == BoundaryKind::Periodic;
            if lo != hi {
                return Err(FluidError::HalfPeriodic { axis: ['x', 'y', 'z'][a] });
            }
            periodic[a] = lo && a < dims;
        }
        let n = block.n.map(|v| v as isize);
        let g = block.ghost.map(|v| v as isize);
        let len = block.len();
        // Fluid cells: owned cells by the mask, ghosts by periodic wrap.
        let mut fluid = vec![false; len];
        for k in -g[2]..n[2] + g[2] {
            for j in -g[1]..n[1] + g[1] {
                for i in -g[0]..n[0] + g[0] {
                    let mut ijk = [i, j, k];
                    let mut inside = true;
                    for a in 0..3 {
                        if ijk[a] < 0 || ijk[a] >= n[a] {
                            if periodic[a] {
                                ijk[a] = ijk[a].rem_euclid(n[a]);
                            } else {
                                inside = false;
                            }
                        }
                    }
                    if inside {
                        fluid[block.idx(i, j, k)] = mask.open[block.idx(ijk[0], ijk[1], ijk[2])] >= 0.5;
                    }
                }
            }
        }
        let mut kind = [vec![FaceKind::Wall; len], vec![FaceKind::Wall; len], vec![FaceKind::Wall; len]];
        for a in 0..dims {
            let mut cnt = block.n;
            cnt[a] += 1;
            for k in 0..cnt[2] as isize {
                for j in 0..cnt[1] as isize {
                    for i in 0..cnt[0] as isize {
                        let ijk = [i, j, k];
                        let f = block.idx(i, j, k);
                        let mut l = ijk;
                        l[a] -= 1;
                        let left = block.idx(l[0], l[1], l[2]);
                        let at_lo = ijk[a] == 0;
                        let at_hi = ijk[a] == n[a];
                        kind[a][f] = if periodic[a] && at_hi {
                            FaceKind::Image
                        } else if (at_lo || at_hi) && !periodic[a] {
                            let face = Face::ALL[2 * a + at_hi as usize];
                            let inner = if at_lo { f } else { left };
                            match bc.get(face) {
                                BoundaryKind::Outlet { .. } if fluid[inner] => FaceKind::Outlet,
                                _ => FaceKind::Wall,
                            }
                        } else {
                            match (fluid[left], fluid[f]) {
                                (true, true) => FaceKind::Interior,
                                (true, false) | (false, true) if rim_outlet => FaceKind::Outlet,
                                _ => FaceKind::Wall,
                            }
                        };
                    }
                }
            }
        }
        let mut dom = FlowDomain {
            block,
            fluid,
            kind,
            bc,
            wall_velocity,
            periodic,
            outlet_pressure,
            inlets: vec![],
            dims,
            outlets: [vec![], vec![], vec![]],
            gap: None,
            resolved_plates: None,
            source_cells: vec![],
        };
        for (index, spec) in inlets.iter().enumerate() {
            let patch = dom.inlet_patch(spec).ok_or(FluidError::EmptyInlet { index, face: spec.face.name() })?;
            for &f in &patch.faces {
                dom.kind[spec.face.axis()][f] = FaceKind::Inlet;
            }
            dom.inlets.push(patch);
        }
        for a in 0..3 {
            dom.outlets[a] = (0..len).filter(|&f| dom.kind[a][f] == FaceKind::Outlet).collect();
        }
        let q: f64 = dom.inlets.iter().map(|p| p.flow_rate).sum();
        let has_outlet = dom.kind.iter().any(|k| k.contains(&FaceKind::Outlet));
        if q > 0.0 && !has_outlet {
            return Err(FluidError::NoOutlet { flow_rate: q });
        }
        Ok(dom)
    }

    /// A box with the same `kind` of boundary on all six faces: no mask, no inlets, walls at
    /// rest, outlets at zero pressure.
    pub fn boxed(block: Block, kind: BoundaryKind) -> Result<Self, FluidError> {
        let mask = CellMask::all_open(&block);
        FlowDomain::new(block, FaceBoundaries([kind; 6]), [[0.0; 3]; 6], &mask, false, &[], 0.0)
    }

    fn inlet_patch(&self, spec: &InletSpec) -> Option<InletPatch> {
        let b = &self.block;
        let a = spec.face.axis();
        let (t1, t2) = match a {
            0 => (1, 2),
            1 => (0, 2),
            _ => (0, 1),
        };
        let fi = if spec.face.is_max() { b.n[a] as isize } else { 0 };
        let mut faces = Vec::new();
        let mut cells = Vec::new();
        let h = b.h;
        for q in 0..b.n[t2] as isize {
            for p in 0..b.n[t1] as isize {
                let mut ijk = [0isize; 3];
                ijk[a] = fi;
                ijk[t1] = p;
                ijk[t2] = q;
                let c = b.centre(ijk[0], ijk[1], ijk[2]);
                let (x, y) = (c[t1], c[t2]);
                let inside = match spec.shape {
                    InletShape::Disk { centre, radius } => {
                        (x - centre[0]).powi(2) + (y - centre[1]).powi(2) <= radius * radius
                    }
                    InletShape::Rectangle { centre, size } => {
                        (x - centre[0]).abs() <= 0.5 * size[0] && (y - centre[1]).abs() <= 0.5 * size[1]
                    }
                };
                let f = b.idx(ijk[0], ijk[1], ijk[2]);
                let mut cell = ijk;
                if spec.face.is_max() {
                    cell[a] -= 1;
                }
                let ci = b.idx(cell[0], cell[1], cell[2]);
                if inside && self.fluid[ci] && self.kind[a][f] == FaceKind::Wall {
                    faces.push(f);
                    cells.push(ci);
                }
            }
        }
        if faces.is_empty() {
            return None;
        }
        let area = faces.len() as f64 * h * h;
        let speed = spec.flow_rate / area;
        let velocity = if spec.face.is_max() { -speed } else { speed };
        Some(InletPatch { face: spec.face, faces, cells, area, flow_rate: spec.flow_rate, velocity, source: 0.0 })
    }

    /// Make this 2D grid the mid-plane of a Hele-Shaw cell whose plates are `thickness` apart
    /// (the gap-averaged model, docs/method.md section 4): a cell holds `h^2 b` of fluid, an
    /// inlet through an in-plane face spreads its flow rate over faces of area `h b`, and an
    /// inlet on a plate (`z_min` or `z_max`) becomes a source `Q / (N h^2 b)` in the `N` cells
    /// above it.
    pub fn with_gap(mut self, thickness: f64) -> Result<Self, FluidError> {
        if self.dims != 2 {
            return Err(FluidError::GapNeeds2d { cells_z: self.block.global_n[2] });
        }
        if !(thickness.is_finite() && thickness > 0.0) {
            return Err(FluidError::BadGap { thickness });
        }
        let h = self.block.h;
        self.gap = Some(thickness);
        for patch in &mut self.inlets {
            let a = patch.face.axis();
            if a == 2 {
                for &f in &patch.faces {
                    self.kind[2][f] = FaceKind::Wall;
                }
                patch.faces.clear();
                patch.area = patch.cells.len() as f64 * h * h;
                patch.velocity = 0.0;
                patch.source = patch.flow_rate / (patch.area * thickness);
                self.source_cells.extend(&patch.cells);
            } else {
                patch.area = patch.faces.len() as f64 * h * thickness;
                let speed = patch.flow_rate / patch.area;
                patch.velocity = if patch.face.is_max() { -speed } else { speed };
            }
        }
        self.source_cells.sort_unstable();
        Ok(self)
    }

    /// Declare the no-slip walls at `z_min` and `z_max` of this 3D grid the plates of a
    /// Hele-Shaw cell whose gap the grid resolves (docs/method.md section 4, "A resolved gap"):
    /// the projection and the capillary step then count the friction `mu lambda` that a
    /// velocity change uniform across the gap meets there, `lambda` the column's slowest
    /// viscous mode ([`crate::gap::resolved_gap_mode`]).
    pub fn with_resolved_gap(mut self) -> Result<Self, FluidError> {
        if self.dims != 3 {
            return Err(FluidError::ResolvedGapNeeds3d);
        }
        let walls = [Face::ALL[4], Face::ALL[5]].map(|f| self.bc.get(f) == BoundaryKind::Wall);
        if walls != [true, true] {
            return Err(FluidError::ResolvedGapNeedsWalls);
        }
        self.resolved_plates = Some(crate::gap::resolved_gap_mode(self.block.global_n[2], self.block.h));
        Ok(self)
    }

    /// Whether plates bound the fluid in z: averaged over the gap ([`FlowDomain::with_gap`]) or
    /// resolved by the grid ([`FlowDomain::with_resolved_gap`]).
    pub fn has_plates(&self) -> bool {
        self.gap.is_some() || self.resolved_plates.is_some()
    }

    /// Extent of a cell across the plane of a 2D grid, m: the gap b of a gap-averaged grid,
    /// else h.
    pub fn depth(&self) -> f64 {
        self.gap.unwrap_or(self.block.h)
    }

    /// Fluid volume a cell holds, m3: `h^2 depth`.
    pub fn cell_volume(&self) -> f64 {
        self.block.h * self.block.h * self.depth()
    }

    /// The cells fed by a source and their rate, 1/s (inlets on the plates of a gap-averaged
    /// grid), with the index of their inlet.
    pub fn sources(&self) -> impl Iterator<Item = (usize, usize, f64)> + '_ {
        self.inlets
            .iter()
            .enumerate()
            .filter(|(_, p)| p.source != 0.0)
            .flat_map(|(k, p)| p.cells.iter().map(move |&c| (k, c, p.source)))
    }

    /// For an outlet face normal to `axis` at `idx`: the inverse distance factor to the
    /// prescribed pressure, 2 at a box face (the pressure sits on the face) and 1 at a masked
    /// rim (the pressure sits on the solid cell's centre).
    #[inline]
    pub fn outlet_factor(&self, axis: usize, idx: usize) -> f64 {
        let at = self.block.ijk_of(idx)[axis];
        if at == 0 || at == self.block.n[axis] as isize {
            2.0
        } else {
            1.0
        }
    }

    /// True when the face normal to `axis` at `idx` carries an unknown velocity.
    #[inline(always)]
    pub fn is_unknown(&self, axis: usize, idx: usize) -> bool {
        matches!(self.kind[axis][idx], FaceKind::Interior | FaceKind::Outlet)
    }

    /// True when the pressure problem has no Dirichlet condition (pressure defined up to a constant).
    pub fn pure_neumann(&self) -> bool {
        !self.kind.iter().any(|k| k.contains(&FaceKind::Outlet))
    }
}
