//! Ghost colour at the box faces, with the contact angle (paper eq. 11).
//!
//! Periodic faces wrap. Every other face first mirrors the colour into its ghost layers
//! (`c[-m] = c[m - 1]`: a symmetry plane, and a 90 degree angle at a wall). At a wall with a
//! contact angle theta (measured through phase 1), each ghost cell then takes the volume of
//! phase 1 that the interface of the nearest interfacial boundary cell S (itself, or one within
//! [`REACH`] cells along the wall) cuts from it when that interface is turned to meet the wall at
//! theta: the plane through S holding S's colour, with the normal (out of phase 1)
//!
//! ```text
//! n = n_w cos(theta) + t_w sin(theta),
//! ```
//! n_w the wall normal into the fluid and t_w the unit tangential part of S's own MYC normal.
//! Ghost columns with no such S continue their (pure) boundary cell. Below the wall the
//! interface is continued as a curve, not as that plane: a ghost cell whose centre lies an arc
//! length `s` beyond the contact line (along the interface, into the wall) takes the plane
//! through S's contact line at the chord angle `theta + kappa_n s / 2`, with `kappa_n` the
//! curvature of the interface's trace in that plane ([`normal_curvature`]; positive for a
//! convex phase 1), from the mean curvature of the previous step: on 2D walls that of the next
//! layer in from the wall ([`bend_curvature`]), not S's own, whose height columns hold the
//! ghosts the bend makes; on 3D walls still S's own. A straight
//! continuation would impose the angle half a column or more away from the contact line, which
//! shifts the line by O(kappa h) and makes the angle first-order (a 2D water drop in oil at 140
//! degrees and 16 cells per radius ended 2.4 degrees short from both sides).
//!
//! All three ghost layers and two columns either side of the contact line are filled because
//! the height columns of the contact-line cells reach that far: a 7-cell column from a cell next
//! to the wall ends three cells below it, and at shallow angles the continued interface lies
//! under the neighbouring columns. Where those columns could not close, the contact-line cells
//! fell back on their neighbours' curvature and never felt the angle, so the line stuck: a 3D
//! drop at 30 degrees stopped spreading with its base 5.4 % short. Masked solid cells and the
//! cells inside grains are filled the same way about the solid's surface normal
//! ([`super::solid`]).

use super::advect::GrainColour;
use super::normal::myc_normal;
use super::plic::Plane;
use super::solid::{solid_contact, ContactScratch, GrainCell, GrainSurface, LayerScratch, SolidWetting};
use crate::boundary::{extend_cells, mirror_cells_behind};
use crate::domain::FlowDomain;
use crate::tension::heights::{interfacial, REACHES};
use wetpack_grid::{BoundaryKind, Face};

/// How far along a wall (cells) a ghost column looks for the interfacial boundary cell whose
/// turned interface it continues.
const REACH: isize = 2;

/// How far along a wall (cells) the curvature that bends a contact's continuation is
/// gathered ([`bend_curvature`]).
const BEND_REACH: isize = 3;

/// The contact angles of the box walls and the scratch of the ghost fill.
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
pub struct ColourGhosts {
    /// Contact angle of each box face (radians, `Face::ALL` order); None: 90 degrees (mirror).
    pub angle: [Option<f64>; 6],
    /// Ghost cells behind inlet faces and the colour of the phase they inject.
    pub inlet: Vec<(usize, f64)>,
    /// Contact angle on masked solid cells.
    pub solid: Option<SolidWetting>,
    /// Contact angles on the grains' surfaces: the cells inside grains, layered.
    pub grains: SolidWetting,
    /// Per padded cell, whether it lies inside a grain (its colour is a ghost, not fluid);
    /// empty when no grain is set.
    inside: Vec<bool>,
    /// The cells `inside` marks, in the order they were handed over.
    marked: Vec<(usize, u32)>,
    /// Per padded cell, its index in the grains' layered cells (`u32::MAX`: none), as
    /// [`SolidWetting::in_grains`] leaves it; the fill finds grain cells' parents from it.
    pub(super) listed: Vec<u32>,
    #[serde(skip)]
    layering: LayerScratch,
    work: GhostScratch,
}

/// Scratch of the ghost fill.
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
pub struct GhostScratch {
    planes: Vec<Option<Wetting>>,
    nearest: Vec<(usize, isize)>,
    contact: ContactScratch,
}

impl ColourGhosts {
    /// Ghost fill with these wall angles (radians).
    pub fn new(angle: [Option<f64>; 6]) -> Self {
        ColourGhosts { angle, ..Default::default() }
    }

    /// Fill the ghost colour of every box face; behind inlets, the injected phase. `kappa` is
    /// the latest curvature per cell (NaN or an empty slice: none), which bends the interface's
    /// continuation below contact-angle walls.
    pub fn fill(&mut self, dom: &FlowDomain, c: &mut [f64], kappa: &[f64]) {
        let mut work = std::mem::take(&mut self.work);
        self.fill_with(dom, c, kappa, &mut work);
        self.work = work;
    }

    /// [`ColourGhosts::fill`] with the scratch `work` held apart (so that the fill can run
    /// while the grain cells are lent to the advection, see [`ColourGhosts::take_work`]).
    pub fn fill_with(&self, dom: &FlowDomain, c: &mut [f64], kappa: &[f64], work: &mut GhostScratch) {
        fill_colour_ghosts(dom, &self.angle, c, kappa, &mut work.planes, &mut work.nearest);
        for &(id, v) in &self.inlet {
            c[id] = v;
        }
        let open = |id: usize| self.is_open(dom, id);
        if let Some(sw) = &self.solid {
            solid_contact(dom, sw, &open, c, kappa, &[], &mut work.contact);
        }
        if !self.grains.cells.is_empty() {
            solid_contact(dom, &self.grains, &open, c, kappa, &self.listed, &mut work.contact);
        }
    }

    /// Take the fill's scratch out (give it back with [`ColourGhosts::put_work`]).
    pub fn take_work(&mut self) -> GhostScratch {
        std::mem::take(&mut self.work)
    }

    /// Give the fill's scratch back.
    pub fn put_work(&mut self, work: GhostScratch) {
        self.work = work;
    }

    /// Per padded cell, whether it lies inside a grain (empty when no grain is set).
    pub fn inside(&self) -> &[bool] {
        &self.inside
    }

    /// The grains as the colour advection sees them (None before any grain is set).
    pub fn grain_colour<'a>(&'a self, dom: &'a FlowDomain) -> Option<GrainColour<'a>> {
        (!self.inside.is_empty()).then_some(GrainColour {
            inside: &self.inside,
            fluid: &dom.fluid,
            wetting: &self.grains,
            listed: &self.listed,
        })
    }

    /// The cells inside grains, (cell, grain), as handed over by
    /// [`ColourGhosts::set_grain_cells`].
    pub fn grain_cell_ids(&self) -> &[(usize, u32)] {
        &self.marked
    }

    /// Whether the colour of cell `id` is the fluid's: a fluid cell outside every grain.
    pub fn is_open(&self, dom: &FlowDomain, id: usize) -> bool {
        dom.fluid[id] && !self.inside.get(id).copied().unwrap_or(false)
    }

    /// The cells inside grains (their centres inside a grain, fluid cells of `dom`) and the
    /// grains' surfaces (indexed by the cells' group). From now on the cells' colour is a
    /// ghost that carries each grain's contact angle, and they no longer count as fluid
    /// ([`ColourGhosts::is_open`]).
    pub fn set_grain_cells(&mut self, dom: &FlowDomain, cells: &[GrainCell], surfaces: &[GrainSurface]) {
        let len = dom.block.len();
        self.listed.resize(len, u32::MAX);
        for cell in &self.grains.cells {
            self.listed[cell.id] = u32::MAX;
        }
        for &(id, _) in &self.marked {
            self.inside[id] = false;
        }
        self.marked.clear();
        self.inside.resize(len, false);
        for g in cells {
            self.inside[g.id] = true;
            self.marked.push((g.id, g.group));
        }
        let inside = &self.inside;
        let open = |id: usize| dom.fluid[id] && !inside[id];
        self.grains.in_grains(dom, cells, &open, &mut self.listed, &mut self.layering);
        // The rings take the open cells' entries as scratch.
        self.grains.set_rings(dom, &open, &mut self.listed);
        self.grains.nearest = true;
        self.grains.surfaces.clear();
        self.grains.surfaces.extend_from_slice(surfaces);
        self.grains.forget_parents();
    }

    /// Put a contact angle `theta` (radians) on the masked solid of `dom`, whose surface normal
    /// (into the fluid) at a solid cell centre `x` is `normal(x)`.
    pub fn set_solid(&mut self, dom: &FlowDomain, theta: f64, normal: &dyn Fn([f64; 3]) -> [f64; 3]) {
        self.solid = Some(SolidWetting::on_mask(dom, theta, normal));
    }

    /// Inject colour `colour[k]` (1 phase 1, 0 phase 2) through inlet `k` of `dom`: every ghost
    /// layer behind its faces holds it, so the upwind fluxes carry that phase in.
    pub fn set_inlets(&mut self, dom: &FlowDomain, colour: &[f64]) {
        self.inlet.clear();
        let s = dom.block.stride();
        for (patch, &v) in dom.inlets.iter().zip(colour) {
            let a = patch.face.axis();
            for &f in &patch.faces {
                for m in 0..dom.block.ghost[a] {
                    // Face f sits between cells f - s[a] and f.
                    let id = if patch.face.is_max() { f + m * s[a] } else { f - (m + 1) * s[a] };
                    self.inlet.push((id, v));
                }
            }
        }
    }
}

/// Curvature of the interface's trace in the plane of the wall normal and the interface normal
/// (the plane the continuation below the wall bends in), estimated from the mean curvature
/// `kappa` (the sum of the principal curvatures) as that of an umbilic surface:
/// `kappa_n = kappa / (dims - 1)`. In 3D, bending by the full sum bent a spherical cap's
/// continuation twice too hard and held a 150 degree drop at about 152.5 degrees.
pub fn normal_curvature(kappa: f64, dims: usize) -> f64 {
    if dims == 3 {
        0.5 * kappa
    } else {
        kappa
    }
}

/// The interface normal (out of phase 1) at a wall normal to axis `a`, from a cell's own normal
/// `m`: `n = n_w cos(theta) + t_w sin(theta)`, `n_w` the unit wall normal into the fluid
/// (`+e_a` at the low wall when `low`), `t_w` the unit tangential part of `m`; None when `m` has
/// no tangential part.
pub fn contact_normal(m: [f64; 3], a: usize, low: bool, theta: f64) -> Option<[f64; 3]> {
    let mut t = m;
    t[a] = 0.0;
    let tl = (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt();
    if tl == 0.0 {
        return None;
    }
    let mut n = t.map(|v| v / tl * theta.sin());
    n[a] = if low { theta.cos() } else { -theta.cos() };
    Some(n)
}

/// The interface of an interfacial boundary cell S turned to meet its wall at the contact
/// angle, in S's cell coordinates, and how it is continued below the wall.
#[derive(Debug, Clone, Copy, serde::Serialize, serde::Deserialize)]
pub struct Wetting {
    /// Wall normal into the fluid (a unit axis vector).
    n_w: [f64; 3],
    /// Unit tangential direction out of phase 1.
    t_w: [f64; 3],
    /// Contact angle, radians.
    theta: f64,
    /// A point of the contact line (on the wall face of S), cell units.
    line: [f64; 3],
    /// Curvature of the interface's trace in the (n_w, t_w) plane times the cell size
    /// (positive for a convex phase 1; see [`normal_curvature`]).
    kappa_h: f64,
    /// See [`Wetting::anchored`].
    anchored: bool,
}

impl Wetting {
    /// From S's own normal `m`, its wall (axis `a`, the low face when `low`), the angle, S's
    /// colour and the curvature of its trace in the (n_w, t_w) plane times h. None when `m` has
    /// no tangential part.
    pub fn new(m: [f64; 3], a: usize, low: bool, theta: f64, colour: f64, kappa_h: f64) -> Option<Self> {
        let mut n_w = [0.0; 3];
        n_w[a] = if low { 1.0 } else { -1.0 };
        let mut face = [0.5; 3];
        face[a] = if low { 0.0 } else { 1.0 };
        Wetting::on_surface(m, n_w, face, theta, colour, kappa_h)
    }

    /// As [`Wetting::new`] for any solid surface: unit normal `n_w` into the fluid and a point
    /// `p_w` of the surface, in S's cell coordinates.
    pub fn on_surface(
        m: [f64; 3],
        n_w: [f64; 3],
        p_w: [f64; 3],
        theta: f64,
        colour: f64,
        kappa_h: f64,
    ) -> Option<Self> {
        let along = m[0] * n_w[0] + m[1] * n_w[1] + m[2] * n_w[2];
        let t = [0, 1, 2].map(|i| m[i] - along * n_w[i]);
        let tl = (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt();
        let st = theta.sin();
        if tl == 0.0 || st.abs() < 1e-12 {
            return None;
        }
        let t_w = t.map(|v| v / tl);
        let n = [0, 1, 2].map(|i| n_w[i] * theta.cos() + t_w[i] * st);
        // The plane of S: n . x = alpha (unit n); the contact line is where it meets the
        // surface, reached from p_w along t_w. (At a box wall the interface is then moved to
        // the boundary layer's height crossing, [`Wetting::through`].)
        let pl = Plane::from_fraction(n, colour);
        let l1 = n[0].abs() + n[1].abs() + n[2].abs();
        let alpha = pl.alpha * l1;
        let np = n[0] * p_w[0] + n[1] * p_w[1] + n[2] * p_w[2];
        let lambda = (alpha - np) / st;
        let line = [0, 1, 2].map(|i| p_w[i] + lambda * t_w[i]);
        Some(Wetting { n_w, t_w, theta, line, kappa_h, anchored: false })
    }

    /// The same turned interface made to pass through `anchor` (S's cell coordinates), a point
    /// of S's interface on the line through S's centre along t_w.
    pub fn through(&self, anchor: [f64; 3]) -> Self {
        let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        // Distance of the anchor from the surface (which passes through the old contact
        // line), and the chord from the anchor to the contact line: on a circle of curvature
        // kappa that meets the surface at theta, a point an arc s into the fluid is reached at
        // the chord angle theta - kappa s / 2 (the continuation into the wall bends the other
        // way, see `ghost_fraction`).
        let d = dot(self.n_w, anchor) - dot(self.n_w, self.line);
        let arc = d / self.theta.sin();
        let th = (self.theta - 0.5 * self.kappa_h * arc).clamp(1e-6, std::f64::consts::PI - 1e-6);
        let (st, ct) = th.sin_cos();
        let tau = [0, 1, 2].map(|i| self.t_w[i] * ct - self.n_w[i] * st);
        let mu = d / st;
        Wetting { line: [0, 1, 2].map(|i| anchor[i] + mu * tau[i]), anchored: true, ..*self }
    }

    /// Whether the turned interface passes through the boundary layer's height-function
    /// crossing ([`Wetting::through`]).
    pub fn anchored(&self) -> bool {
        self.anchored
    }

    /// A point of the contact line, in the source cell's coordinates (cell units).
    pub fn contact_point(&self) -> [f64; 3] {
        self.line
    }

    /// The same contact continued straight, as the plane at the contact angle itself.
    pub fn unbent(&self) -> Self {
        Wetting { kappa_h: 0.0, ..*self }
    }

    /// Phase-1 fraction of the ghost cell at offset `off` (cell units) from S: the plane through
    /// the contact line at the chord angle theta + kappa s / 2, s the arc length from the line
    /// to the cell centre along the interface, continued into the wall.
    pub fn ghost_fraction(&self, off: [f64; 3]) -> f64 {
        let (ct, st) = (self.theta.cos(), self.theta.sin());
        // Interface tangent in the (n_w, t_w) plane, pointing into the wall.
        let tau = [0, 1, 2].map(|i| self.t_w[i] * ct - self.n_w[i] * st);
        let centre = [0, 1, 2].map(|i| off[i] + 0.5 - self.line[i]);
        let arc = (centre[0] * tau[0] + centre[1] * tau[1] + centre[2] * tau[2]).max(0.0);
        let th = (self.theta + 0.5 * self.kappa_h * arc).clamp(1e-6, std::f64::consts::PI - 1e-6);
        self.chord(th).volume_in(off, [1.0; 3])
    }

    /// The plane through the contact line at the chord angle `th` (radians), in the source
    /// cell's coordinates: `n = n_w cos(th) + t_w sin(th)`, L1-normalised.
    fn chord(&self, th: f64) -> Plane {
        let n = [0, 1, 2].map(|i| self.n_w[i] * th.cos() + self.t_w[i] * th.sin());
        let alpha = n[0] * self.line[0] + n[1] * self.line[1] + n[2] * self.line[2];
        let l1 = n[0].abs() + n[1].abs() + n[2].abs();
        Plane { n: n.map(|v| v / l1), alpha: alpha / l1 }
    }

    /// The plane that [`Wetting::unbent`]'s [`Wetting::ghost_fraction`] cuts from every cell:
    /// `unbent().ghost_fraction(off) == straight().volume_in(off, [1; 3])`, to the bit (with no
    /// bend the chord angle is theta wherever the cell lies).
    pub fn straight(&self) -> Plane {
        self.chord(self.theta.clamp(1e-6, std::f64::consts::PI - 1e-6))
    }
}

/// The curvature (1/m) that bends the continuation of the contact at the boundary cell `ijk`
/// of a 2D wall normal to `a` (`inward` the step along `a` into the fluid, `t` the axis along
/// the wall): the mean curvature of the interfacial cells of the next layer in from the wall
/// within [`BEND_REACH`] cells along it, 0 where there are none. Not the contact-line cell's
/// own: its height columns hold the ghosts the bend makes, and fed back its curvature held
/// receding lines (a 35 degree water drop in oil started at 25 stopped at 25.6 with
/// `kappa h = -0.67` in its contact-line cell, the drop's own being 0.012). 3D walls still bend
/// by the contact-line cell's own curvature (docs/method.md, "How closely the wall angle is
/// met").
fn bend_curvature(
    b: &wetpack_grid::Block,
    c: &[f64],
    kappa: &[f64],
    ijk: [isize; 3],
    a: usize,
    inward: isize,
    t: usize,
) -> f64 {
    let (mut sum, mut count) = (0.0, 0.0);
    for d in -BEND_REACH..=BEND_REACH {
        let mut q = ijk;
        q[a] += inward;
        q[t] += d;
        if (0..3).any(|x| q[x] < 0 || q[x] >= b.n[x] as isize) {
            continue;
        }
        let id = b.idx(q[0], q[1], q[2]);
        if interfacial(c[id]) && kappa.get(id).is_some_and(|k| k.is_finite()) {
            sum += kappa[id];
            count += 1.0;
        }
    }
    if count > 0.0 {
        sum / count
    } else {
        0.0
    }
}

/// Where the interface crosses the centre line of the boundary layer next to a wall normal to
/// `a`, as the height function along the wall samples it: the column of 7 (else 11) cells
/// through `ijk` along the tangential axis of the largest component of S's normal `m`. Returns the point in
/// S's cell coordinates, None where the column does not close. Every boundary cell of one
/// contact line then continues the same crossing, whatever the piecewise planes of the cells.
fn layer_height(
    c: &[f64],
    st: &crate::tension::heights::Stencil,
    ijk: [isize; 3],
    m: [f64; 3],
    a: usize,
    dims: usize,
) -> Option<[f64; 3]> {
    let d = (0..dims).filter(|&d| d != a).max_by(|&x, &y| m[x].abs().total_cmp(&m[y].abs()))?;
    if m[d] == 0.0 {
        return None;
    }
    let side = if m[d] > 0.0 { -1 } else { 1 };
    let h = REACHES.iter().find_map(|&r| crate::tension::heights::column_height(c, st, ijk, [0; 3], d, side, r))?;
    let mut p = [0.5; 3];
    p[d] += -(side as f64) * h;
    Some(p)
}

/// Fill the ghost colour of every box face; `angle[face]` (radians, Face::ALL order) is the
/// contact angle of a wall, None for 90 degrees (mirror); `planes` is scratch.
pub fn fill_colour_ghosts(
    dom: &FlowDomain,
    angle: &[Option<f64>; 6],
    c: &mut [f64],
    kappa: &[f64],
    planes: &mut Vec<Option<Wetting>>,
    nearest: &mut Vec<(usize, isize)>,
) {
    extend_cells(dom, c, true);
    let g = dom.block.ghost.map(|v| v as isize);
    let wets = |fi: usize| {
        let face = Face::ALL[fi];
        angle[fi].is_some() && dom.bc.get(face) == BoundaryKind::Wall && g[face.axis()] > 0
    };
    if !(0..6).any(wets) {
        return;
    }
    for (fi, face) in Face::ALL.iter().enumerate() {
        if let (true, Some(theta)) = (wets(fi), angle[fi]) {
            contact_ghosts(dom, face.axis(), fi % 2 == 1, theta, c, kappa, planes, nearest);
        }
    }
    // The first pass mirrored the other faces' ghost layers, corners included, before the
    // contact fill was written; mirrored again, the corners continue it. Without this the
    // columns along a symmetry plane never closed, so the contact-line cells next to it had no
    // height-function curvature and never felt the angle.
    mirror_cells_behind(dom, c, &|fi| !wets(fi));
}

/// Contact-angle ghosts of the wall normal to `a` at the low (`high` false) or high end: first
/// the turned plane of every interfacial boundary cell, then each ghost column from the
/// nearest of them (itself, then face neighbours, then diagonals).
fn contact_ghosts(
    dom: &FlowDomain,
    a: usize,
    high: bool,
    theta: f64,
    c: &mut [f64],
    kappa: &[f64],
    planes: &mut Vec<Option<Wetting>>,
    nearest: &mut Vec<(usize, isize)>,
) {
    let b = &dom.block;
    let dims = dom.dims;
    let s = b.stride();
    let g = b.ghost[a] as isize;
    let n = b.n.map(|v| v as isize);
    let (t1, t2) = match a {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    };
    let layer0 = if high { n[a] - 1 } else { 0 };
    let outward = if high { 1 } else { -1 };
    let cell = |p: isize, q: isize| {
        let mut ijk = [0isize; 3];
        ijk[a] = layer0;
        ijk[t1] = p;
        ijk[t2] = q;
        ijk
    };
    let at = |p: isize, q: isize| (q * n[t1] + p) as usize;
    let st = crate::tension::heights::Stencil::new(b);
    planes.clear();
    planes.resize((n[t1] * n[t2]) as usize, None);
    for q in 0..n[t2] {
        for p in 0..n[t1] {
            let ijk = cell(p, q);
            let id = b.idx(ijk[0], ijk[1], ijk[2]);
            if interfacial(c[id]) {
                let k = if dims == 2 {
                    bend_curvature(b, c, kappa, ijk, a, -outward, t1)
                } else {
                    kappa.get(id).copied().filter(|k| k.is_finite()).unwrap_or(0.0)
                };
                let m = myc_normal(c, id, s, dims);
                let w = Wetting::new(m, a, !high, theta, c[id], normal_curvature(k, dims) * b.h);
                planes[at(p, q)] = w.map(|w| match layer_height(c, &st, ijk, m, a, dims) {
                    Some(anchor) => w.through(anchor),
                    None => w,
                });
            }
        }
    }
    // Each ghost column takes the nearest source within REACH cells along the wall (ties: the
    // first in scan order); columns without one continue their boundary cell's pure colour.
    nearest.clear();
    nearest.resize(planes.len(), (usize::MAX, isize::MAX));
    let r2: std::ops::RangeInclusive<isize> = if dims == 3 { -REACH..=REACH } else { 0..=0 };
    for sq in 0..n[t2] {
        for sp in 0..n[t1] {
            let src = at(sp, sq);
            if planes[src].is_none() {
                continue;
            }
            for dq in r2.clone() {
                for dp in -REACH..=REACH {
                    let (p, q) = (sp + dp, sq + dq);
                    if p < 0 || p >= n[t1] || q < 0 || q >= n[t2] {
                        continue;
                    }
                    // Sources whose interface crosses their centre line come first.
                    let far = if planes[src].is_some_and(|w| w.anchored) { 0 } else { 1 << 20 };
                    let dist = dp * dp + dq * dq + far;
                    let slot = &mut nearest[at(p, q)];
                    if dist < slot.1 {
                        *slot = (src, dist);
                    }
                }
            }
        }
    }
    for q in 0..n[t2] {
        for p in 0..n[t1] {
            let (src, _) = nearest[at(p, q)];
            let own = cell(p, q);
            if src == usize::MAX {
                let v = c[b.idx(own[0], own[1], own[2])];
                for layer in 1..=g {
                    let mut gi = own;
                    gi[a] = layer0 + outward * layer;
                    c[b.idx(gi[0], gi[1], gi[2])] = v;
                }
                continue;
            }
            let Some(w) = planes[src] else { continue };
            let (sp, sq) = (src as isize % n[t1], src as isize / n[t1]);
            let src = cell(sp, sq);
            for layer in 1..=g {
                let mut gi = own;
                gi[a] = layer0 + outward * layer;
                let off = [0, 1, 2].map(|i| (gi[i] - src[i]) as f64);
                c[b.idx(gi[0], gi[1], gi[2])] = w.ghost_fraction(off);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Phase 1 below the line through (8.3, 0) meeting the floor at `theta` (n . x <= n . x0):
    /// the owned colour of `b`, and the cut of that line from cell (i, j), ghosts included.
    fn straight_line(b: &wetpack_grid::Block, theta: f64) -> (Vec<f64>, impl Fn(isize, isize) -> f64) {
        let n = [theta.sin(), theta.cos(), 0.0];
        let l1 = n[0] + n[1];
        let line = Plane { n: n.map(|v| v / l1), alpha: n[0] * 8.3 / l1 };
        let cut = move |i: isize, j: isize| {
            Plane { n: line.n, alpha: line.alpha - line.n[0] * i as f64 - line.n[1] * j as f64 }
                .volume_in([0.0; 3], [1.0; 3])
        };
        let mut c = vec![0.0; b.len()];
        for (i, j, k) in b.owned() {
            c[b.idx(i, j, k)] = cut(i, j);
        }
        (c, cut)
    }

    /// A straight interface meeting the floor at exactly the wall's angle is its own
    /// continuation: every ghost cell within REACH columns of the contact-line cells, in all
    /// three layers, holds the cut of that line; columns further away continue their pure
    /// boundary cell.
    #[test]
    fn ghost_columns_continue_the_contact_line_within_reach() {
        use wetpack_grid::BoundaryKind::Wall;
        let theta = 30f64.to_radians();
        let dom = crate::verification::domain([24.0, 8.0, 1.0], [24, 8, 1], [Wall; 6]);
        let b = &dom.block;
        let (mut c, cut) = straight_line(b, theta);
        let mut angle = [None; 6];
        angle[2] = Some(theta);
        let (mut planes, mut nearest) = (Vec::new(), Vec::new());
        fill_colour_ghosts(&dom, &angle, &mut c, &[], &mut planes, &mut nearest);
        let contact: Vec<isize> = (0..24).filter(|&i| interfacial(c[b.idx(i, 0, 0)])).collect();
        assert_eq!(contact, vec![6, 7, 8]);
        assert_eq!(b.ghost[1], 3);
        for i in 0..24isize {
            for layer in 1..=3isize {
                let v = c[b.idx(i, -layer, 0)];
                let want = if (6 - REACH..=8 + REACH).contains(&i) { cut(i, -layer) } else { c[b.idx(i, 0, 0)] };
                assert!((v - want).abs() < 1e-12, "ghost ({i}, {}): {v} vs {want}", -layer);
            }
        }
        // Column 10, two beyond the last contact-line cell, is cut by the line in its second
        // layer: a reach of one column would miss it.
        assert!(interfacial(cut(10, -2)));
    }

    /// The bend takes the curvature of the next layer in, not the contact-line cells' own: a
    /// straight 30 degree interface whose layer-1 cells hold zero curvature is continued
    /// straight even when its wall-row cells hold a wild curvature (as the slivers at a stuck
    /// receding line did); bent by the wall row's own, the ghosts differ from the cut.
    #[test]
    fn the_bend_ignores_the_contact_line_cells_own_curvature() {
        use wetpack_grid::BoundaryKind::Wall;
        let theta = 30f64.to_radians();
        let dom = crate::verification::domain([24.0, 8.0, 1.0], [24, 8, 1], [Wall; 6]);
        let b = &dom.block;
        let (c, cut) = straight_line(b, theta);
        let mut kappa = vec![f64::NAN; b.len()];
        for (i, j, k) in b.owned() {
            let id = b.idx(i, j, k);
            if interfacial(c[id]) {
                kappa[id] = if j == 0 { -0.5 } else { 0.0 };
            }
        }
        let mut angle = [None; 6];
        angle[2] = Some(theta);
        let (mut planes, mut nearest) = (Vec::new(), Vec::new());
        let mut straight = c.clone();
        fill_colour_ghosts(&dom, &angle, &mut straight, &kappa, &mut planes, &mut nearest);
        for i in 4..=10isize {
            for layer in 1..=3isize {
                let v = straight[b.idx(i, -layer, 0)];
                assert!((v - cut(i, -layer)).abs() < 1e-12, "ghost ({i}, {}): {v}", -layer);
            }
        }
        // The wall row's own curvature, bending the continuation, would have changed them.
        for (i, j, k) in b.owned() {
            let id = b.idx(i, j, k);
            if j == 1 && interfacial(c[id]) {
                kappa[id] = -0.5;
            }
        }
        let mut bent = c.clone();
        fill_colour_ghosts(&dom, &angle, &mut bent, &kappa, &mut planes, &mut nearest);
        let moved = (4..=10isize).any(|i| (bent[b.idx(i, -2, 0)] - cut(i, -2)).abs() > 1e-3);
        assert!(moved, "a bend of kappa h = -0.5 must show in the ghosts");
    }

    /// Where a symmetry plane meets a contact-angle floor, the corner ghosts (behind both) hold
    /// the floor's contact fill mirrored across the symmetry plane, in all three layers, so the
    /// height columns of the contact-line cells next to the plane close.
    #[test]
    fn corner_ghosts_mirror_the_contact_fill() {
        use wetpack_grid::BoundaryKind::{Slip, Wall};
        let theta = 150f64.to_radians();
        let dom = crate::verification::domain([12.0, 6.0, 6.0], [12, 6, 6], [Wall, Wall, Slip, Wall, Wall, Wall]);
        let b = &dom.block;
        // Phase 1 above the plane through x = 5.3 on the floor, at 150 degrees in the x-z plane.
        let n = [theta.sin(), 0.0, theta.cos()];
        let l1 = n[0].abs() + n[2].abs();
        let plane = |i: isize, k: isize| {
            let alpha = (n[0] * (5.3 - i as f64) - n[2] * k as f64) / l1;
            Plane { n: n.map(|v| v / l1), alpha }.volume_in([0.0; 3], [1.0; 3])
        };
        let mut c = vec![0.0; b.len()];
        for (i, j, k) in b.owned() {
            c[b.idx(i, j, k)] = plane(i, k);
        }
        let mut angle = [None; 6];
        angle[4] = Some(theta);
        let (mut planes, mut nearest) = (Vec::new(), Vec::new());
        fill_colour_ghosts(&dom, &angle, &mut c, &[], &mut planes, &mut nearest);
        let mut filled = 0;
        for i in 0..12isize {
            for layer in 1..=3isize {
                let (wall, corner) = (c[b.idx(i, 0, -layer)], c[b.idx(i, -1, -layer)]);
                assert_eq!(corner.to_bits(), wall.to_bits(), "corner ({i}, -1, {}): {corner} vs {wall}", -layer);
                filled += usize::from(interfacial(wall));
            }
        }
        // The floor's ghosts do continue the interface (they are not a plain mirror).
        assert!(filled >= 3, "{filled} interfacial ghost cells");
        assert!((c[b.idx(3, 0, -1)] - c[b.idx(3, 0, 0)]).abs() > 1e-3);
    }

    /// Without curvature the continuation is S's turned plane itself; with curvature it follows
    /// the circle the interface belongs to.
    #[test]
    fn ghost_continuation_is_the_turned_plane_bent_by_the_curvature() {
        let m = [0.6, -0.8, 0.0];
        for theta in [30f64, 90.0, 150.0].map(f64::to_radians) {
            let c = 0.4;
            let straight = Wetting::new(m, 1, true, theta, c, 0.0).expect("tangential part");
            let plane = Plane::from_fraction(contact_normal(m, 1, true, theta).expect("normal"), c);
            for off in [[0.0, -1.0, 0.0], [-1.0, -1.0, 0.0], [1.0, -2.0, 0.0], [-1.0, -2.0, 0.0]] {
                let (a, b) = (straight.ghost_fraction(off), plane.volume_in(off, [1.0; 3]));
                assert!((a - b).abs() < 1e-12, "theta {theta}: {a} vs {b} at {off:?}");
            }
            // The contact line of the plane lies on the wall face (y = 0) and in the plane.
            assert!(straight.line[1].abs() < 1e-12);
        }
        // A 90 degree contact of a circle of radius 10 cells centred on the wall at
        // (0.5 - 10, 0): below the wall the circle bends back, x = 0.5 - y^2 / 20, so the two
        // ghost cells under S hold 0.5 - 1/60 and 0.5 - 7/60; the bent continuation must be
        // far closer to that than the straight one (0.5 both).
        let r = 10.0;
        let bent = Wetting::new([1.0, 0.0, 0.0], 1, true, 90f64.to_radians(), 0.5, 1.0 / r).expect("normal");
        for (layer, exact) in [(1.0, 0.5 - 1.0 / 60.0), (2.0, 0.5 - 7.0 / 60.0)] {
            let v = bent.ghost_fraction([0.0, -layer, 0.0]);
            assert!((v - exact).abs() < 0.3 * (0.5 - exact), "layer {layer}: {v} vs circle {exact}");
        }
    }
}
