//! Forcing the fluid to the grains' rigid motion (paper eq. 13; docs/method.md, "Forcing").
//!
//! Every covered unknown face gets a target velocity and a weight `b` in (0, 1], and the
//! forcing is `u~_f = (1 - b) u_f + b target_f`, with the equivalent body force
//! `f_b = rho (u~ - u) / dt`. Two ways to choose them ([`ForcingKind`]):
//!
//! * `Fraction`, the paper's: `b = lambda_f`, the capped solid fraction of the face's control
//!   volume, and `target = u_p(x_f)`, the fraction-weighted mean of the covering grains' rigid
//!   velocities `u_p = v + omega x (x_f - X)`. The surface is smeared over the cut faces, and
//!   the fluid slips through them by an amount that grows with dt.
//! * `Ghost`: faces whose centre lies inside a grain are forced wholly (`b = 1`). Those next to
//!   a fluid face are ghost faces, whose target continues the fluid's velocity linearly
//!   through the surface so that it equals the grain's velocity exactly there: with `n` the
//!   outward normal, `x_B` the surface point nearest the face at depth `d` (< 0), and the image
//!   point `x_I = x_B + l n` (`l` = 1.5 h) in the fluid,
//!   `target = u_p(x_B) + (u(x_I) - u_p(x_B)) d / l`, with `u(x_I)` interpolated from the
//!   last velocity field (the ghost-cell method of Tseng & Ferziger 2003, J. Comput. Phys.
//!   192). Deeper faces take `u_p(x_f)`. The no-slip surface then sits where the grain's is,
//!   to second order, instead of at the first forced face.
//!
//!   Near a contact line on a fixed grain ([`ContactSlip`]) the surface slips instead (Navier):
//!   `u_B = u_p(x_B) + (u(x_I) - u_p(x_B))_t lambda / (l + lambda)`, the tangential part `_t`
//!   of the velocity relative to the grain at the image point, so that
//!   `(u - u_p)_t = lambda du_t/dn` at the surface with `du_t/dn` the linear profile's slope;
//!   the normal velocity still equals the grain's. A contact line moves on a grid only by
//!   slip; a box wall has the first row's half cell of it, but on a staircase the sharp ghost
//!   surface passes right by some faces and holds them still, and receding lines stuck there
//!   (docs/method.md, "Slip at grain contact lines").
//!
//! The implicit forcing ([`set_penalty`]) adds `(rho_f/dt) w (target - u*)` with
//! `w = b / (1 - b)` (capped at [`MAX_WEIGHT`]) to the momentum predictor, solved with the
//! viscous step: without viscosity it is exactly the blend above, and with it the fluid around
//! a grain feels the grain within the step rather than one step late (volume penalisation,
//! Angot, Bruneau & Fabrie 1999). The explicit forcing after the projection
//! ([`force_velocity`]) then corrects what the projection moved. Each change is kept per face
//! ([`crate::cover::Record::forced`]) for the force on the grains.

use crate::cover::{indexed_position, rigid_velocity, surface_normal, Cover, Record, CELL};
use rayon::prelude::*;
use wetpack_dem::Grains;
use wetpack_fluid::projection::face_density;
use wetpack_fluid::viscous::PenaltyFace;
use wetpack_fluid::FlowDomain;
use wetpack_grid::Block;

/// Largest implicit-forcing weight (faces forced wholly).
pub const MAX_WEIGHT: f64 = 1e8;

/// Distance of the ghost method's image point from the surface, in cells.
pub const IMAGE_DISTANCE: f64 = 1.5;

/// How the forcing chooses its targets and weights (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum ForcingKind {
    /// The paper's fraction-weighted forcing.
    Fraction,
    /// Sharp forcing with second-order ghost faces.
    Ghost,
}

/// Velocity component `a` at `x`, trilinear between the faces normal to `a` around it.
pub fn interpolate_face(block: &Block, dims: usize, u: &[f64], a: usize, x: [f64; 3]) -> f64 {
    let g = block.ghost.map(|v| v as isize);
    let mut base = [0isize; 3];
    let mut t = [0.0; 3];
    for d in 0..dims {
        // Faces normal to `a` sit at integer positions along `a`, at half positions across.
        let shift = if d == a { 0.0 } else { 0.5 };
        let s = (x[d] - block.origin[d]) / block.h - block.offset[d] as f64 - shift;
        let lo = -g[d];
        let hi = block.n[d] as isize + g[d] - 2;
        let i = (s.floor() as isize).clamp(lo, hi);
        base[d] = i;
        t[d] = (s - i as f64).clamp(0.0, 1.0);
    }
    let mut v = 0.0;
    let corners = 1 << dims;
    for m in 0..corners {
        let mut w = 1.0;
        let mut ijk = base;
        for d in 0..dims {
            let up = (m >> d) & 1 == 1;
            ijk[d] += up as isize;
            w *= if up { t[d] } else { 1.0 - t[d] };
        }
        v += w * u[block.idx(ijk[0], ijk[1], ijk[2])];
    }
    v
}

/// True when a same-component neighbour of the face at `idx` is not forced wholly (the face
/// borders the fluid).
fn borders_fluid(dom: &FlowDomain, cover: &Cover, a: usize, idx: usize) -> bool {
    let s = dom.block.stride();
    (0..dom.dims).any(|d| {
        [idx + s[d], idx - s[d]].into_iter().any(|nb| match cover.record(a, nb) {
            Some(r) => r.depth >= 0.0,
            None => dom.is_unknown(a, nb),
        })
    })
}

/// A colour that marks a cell as near a contact line: the cells around a ghost face holding
/// more than this of each phase.
const LINE_COLOUR: f64 = 1e-3;

/// The Navier slip of ghost faces near contact lines: the colour (ghost colours inside grains
/// included) and the slip length, m. A ghost face slips where a cell within one cell of either
/// cell it bounds holds both phases ([`LINE_COLOUR`]).
#[derive(Debug, Clone, Copy)]
pub struct ContactSlip<'a> {
    /// Colour per padded cell.
    pub c: &'a [f64],
    /// Slip length, m.
    pub length: f64,
}

impl ContactSlip<'_> {
    /// Whether the face of axis `a` at `idx` (between cells `idx - s[a]` and `idx`) lies near
    /// a contact line.
    fn near_line(&self, dom: &FlowDomain, a: usize, idx: usize) -> bool {
        let s = dom.block.stride().map(|v| v as isize);
        let mixed = |id: isize| {
            usize::try_from(id)
                .ok()
                .and_then(|id| self.c.get(id))
                .is_some_and(|&v| v > LINE_COLOUR && v < 1.0 - LINE_COLOUR)
        };
        // The cells within one cell of both: from two below `idx` to one above along `a`.
        let range = |d: usize| match d {
            _ if d >= dom.dims => 0..=0,
            _ if d == a => -2..=1,
            _ => -1..=1,
        };
        range(2).any(|z| range(1).any(|y| range(0).any(|x| mixed(idx as isize + x * s[0] + y * s[1] + z * s[2]))))
    }
}

/// Choose every covered face's target and weight for this step, from the grains' motion and,
/// for ghost faces, the current velocity `u`; `slip`: the Navier slip of ghost faces near
/// contact lines (none: no slip anywhere).
pub fn set_targets(
    dom: &FlowDomain,
    u: &[Vec<f64>; 3],
    cover: &mut Cover,
    grains: &Grains,
    kind: ForcingKind,
    slip: Option<ContactSlip>,
) {
    // Each record's choice reads the cover (its neighbours' depths) and writes only its own
    // target, weight and depth flag: chosen in parallel into a scratch, then set.
    let mut chosen = std::mem::take(&mut cover.chosen);
    for a in 0..dom.dims {
        let len = cover.records[a].len();
        for start in (0..len).step_by(CHOSEN_AT_ONCE) {
            let end = (start + CHOSEN_AT_ONCE).min(len);
            let view = &*cover;
            view.records[a][start..end]
                .par_iter()
                .with_min_len(RECORDS_PER_TASK)
                .map(|r| choose_target(dom, u, view, grains, kind, slip, a, r))
                .collect_into_vec(&mut chosen);
            let records = cover.records[a][start..end].iter_mut().zip(&mut cover.deep[a][start..end]);
            for ((r, is_deep), &(target, blend, deep)) in records.zip(&chosen) {
                r.target = target;
                r.blend = blend;
                *is_deep = deep;
            }
        }
    }
    cover.chosen = chosen;
}

/// The target, weight and depth flag [`set_targets`] chooses for the face record `r` of axis
/// `a`.
#[allow(clippy::too_many_arguments)]
fn choose_target(
    dom: &FlowDomain,
    u: &[Vec<f64>; 3],
    cover: &Cover,
    grains: &Grains,
    kind: ForcingKind,
    slip: Option<ContactSlip>,
    a: usize,
    r: &Record,
) -> (f64, f64, bool) {
    let b = &dom.block;
    let h = b.h;
    match kind {
        ForcingKind::Fraction => (r.mean_rigid(), r.capped(), r.lambda >= 1.0),
        ForcingKind::Ghost if r.depth >= 0.0 => (0.0, 0.0, false),
        ForcingKind::Ghost => {
            let x = indexed_position(b, a, r.face());
            let g = r.grain as usize;
            if !borders_fluid(dom, cover, a, r.face()) {
                return (rigid_velocity(grains, g, x)[a], 1.0, true);
            }
            let n = surface_normal(grains, g, x);
            let d = r.depth;
            let xb = [x[0] - d * n[0], x[1] - d * n[1], x[2] - d * n[2]];
            let l = IMAGE_DISTANCE * h;
            let xi = [xb[0] + l * n[0], xb[1] + l * n[1], xb[2] + l * n[2]];
            let up = rigid_velocity(grains, g, xb);
            let ui = interpolate_face(b, dom.dims, &u[a], a, xi);
            let ub = match slip.filter(|sl| sl.length > 0.0 && sl.near_line(dom, a, r.face())) {
                Some(sl) => {
                    let mut w = [0.0; 3];
                    for (c, wc) in w.iter_mut().enumerate().take(dom.dims) {
                        let uc = if c == a { ui } else { interpolate_face(b, dom.dims, &u[c], c, xi) };
                        *wc = uc - up[c];
                    }
                    let wn = w[0] * n[0] + w[1] * n[1] + w[2] * n[2];
                    up[a] + (w[a] - wn * n[a]) * sl.length / (l + sl.length)
                }
                None => up[a],
            };
            (ub + (ui - ub) * d / l, 1.0, false)
        }
    }
}

/// Records per parallel task of [`set_targets`].
const RECORDS_PER_TASK: usize = 512;

/// Records [`set_targets`] chooses before it sets them (its scratch holds this many).
const CHOSEN_AT_ONCE: usize = 1 << 16;

/// The implicit forcing of every forced unknown face into `penalty`.
pub fn set_penalty(dom: &FlowDomain, cover: &Cover, penalty: &mut [Vec<PenaltyFace>; 3]) {
    for a in 0..3 {
        penalty[a].clear();
        if a >= dom.dims {
            continue;
        }
        for r in cover.records[a].iter().filter(|r| r.blend > 0.0 && dom.is_unknown(a, r.face())) {
            let weight = if r.blend >= 1.0 { MAX_WEIGHT } else { (r.blend / (1.0 - r.blend)).min(MAX_WEIGHT) };
            penalty[a].push(PenaltyFace { idx: r.face(), weight, target: r.target, inertia: 0.0 });
        }
    }
}

/// Density added to the projection's on the faces of a held grain, as a multiple of the
/// face's fluid density: the held grain then takes in a pressure change `1 + HELD_INERTIA`
/// times less than the fictitious fluid would, and the fluid goes round it.
pub const HELD_INERTIA: f64 = 1e3;

/// The inertia of every forced face in the projection ([`PenaltyFace::inertia`];
/// docs/method.md section 4, "Grains in the projection"): the grain's density in place of the
/// fictitious fluid's, `max(rho_p - rho_f, 0)`, or `HELD_INERTIA rho_f` for `held` grains.
/// Between plates the open fluid answers a pressure change with `rho + 12 mu dt / b^2`, many
/// times the fictitious fluid's `rho`; without this the pressure pushed fluid through the
/// grains and a pack's pressure built up over many steps, the more slowly the larger the
/// step. The coupled step uses it between plates only (docs/method.md, "Grains in the
/// projection").
pub fn set_projection_inertia(
    dom: &FlowDomain,
    rho: &[f64],
    cover: &Cover,
    grains: &Grains,
    held: bool,
    penalty: &mut [Vec<PenaltyFace>; 3],
) {
    for (a, faces) in penalty.iter_mut().enumerate().take(dom.dims) {
        for pf in faces.iter_mut() {
            let rf = face_density(dom, rho, a, pf.idx);
            pf.inertia = match cover.record(a, pf.idx) {
                Some(_) if held => HELD_INERTIA * rf,
                Some(r) => (grains.density[r.grain as usize] - rf).max(0.0),
                None => 0.0,
            };
        }
    }
}

/// Keep the velocity of every face with projection inertia before a projection, in `kept`.
pub fn keep_inertial(u: &[Vec<f64>; 3], penalty: &[Vec<PenaltyFace>; 3], kept: &mut Vec<f64>) {
    kept.clear();
    for (a, faces) in penalty.iter().enumerate() {
        kept.extend(faces.iter().filter(|pf| pf.inertia > 0.0).map(|pf| u[a][pf.idx]));
    }
}

/// After a projection: the momentum its pressure gave a grain's faces beyond what the
/// fictitious fluid kept, `inertia V du` with `du` the face's change since [`keep_inertial`],
/// goes to the grain, booked as the forcing change `-(inertia / rho_f) du`.
pub fn record_inertial(
    dom: &FlowDomain,
    rho: &[f64],
    u: &[Vec<f64>; 3],
    cover: &mut Cover,
    penalty: &[Vec<PenaltyFace>; 3],
    kept: &[f64],
) {
    let mut before = kept.iter();
    for (a, faces) in penalty.iter().enumerate() {
        for pf in faces.iter().filter(|pf| pf.inertia > 0.0) {
            let du = u[a][pf.idx] - before.next().expect("kept before the projection");
            let rf = face_density(dom, rho, a, pf.idx);
            if let Some(r) = cover.record_mut(a, pf.idx) {
                r.inertial -= pf.inertia / rf * du;
            }
        }
    }
}

/// After the predictor: the velocity change the implicit forcing made at each face,
/// `w (target - u*)`, added to the records.
pub fn record_penalty(dom: &FlowDomain, u: &[Vec<f64>; 3], cover: &mut Cover, penalty: &[Vec<PenaltyFace>; 3]) {
    for a in 0..dom.dims {
        for pf in &penalty[a] {
            if let Some(r) = cover.record_mut(a, pf.idx) {
                r.forced += pf.weight * (pf.target - u[a][pf.idx]);
            }
        }
    }
}

/// The explicit forcing `u~ = (1 - b) u + b target` on every covered unknown face; the
/// largest change, m/s.
pub fn force_velocity(dom: &FlowDomain, u: &mut [Vec<f64>; 3], cover: &mut Cover) -> f64 {
    let mut largest: f64 = 0.0;
    for a in 0..dom.dims {
        for r in cover.records[a].iter_mut() {
            if r.blend == 0.0 || !dom.is_unknown(a, r.face()) {
                continue;
            }
            let du = r.blend * (r.target - u[a][r.face()]);
            u[a][r.face()] += du;
            r.forced += du;
            largest = largest.max(du.abs());
        }
    }
    largest
}

/// After the last projection: the faces wholly inside the grains take their rigid velocity
/// again (the projection's correction reaches into the grains). The fluid's faces, and with
/// them its divergence, are left as projected.
pub fn force_interior(dom: &FlowDomain, u: &mut [Vec<f64>; 3], cover: &mut Cover) {
    for a in 0..dom.dims {
        let records = cover.records[a].iter_mut().zip(&cover.deep[a]);
        for (r, _) in records.filter(|(r, &deep)| deep && dom.is_unknown(a, r.face())) {
            let du = r.target - u[a][r.face()];
            u[a][r.face()] += du;
            r.forced += du;
            r.interior_shift = du;
        }
    }
}

/// Set the deep faces to the velocity the last projection gave them, `target - interior_shift`:
/// the colour is advected with the projected field, which is divergence free in every cell,
/// the grains' included, while the momentum keeps the rigid interior, put back afterwards by
/// [`restore_rigid`] (docs/method.md, section 3, "The colour at grain surfaces").
pub fn projected_interior(dom: &FlowDomain, u: &mut [Vec<f64>; 3], cover: &Cover) {
    for a in 0..dom.dims {
        for r in deep_records(dom, cover, a) {
            u[a][r.face()] = r.target - r.interior_shift;
        }
    }
}

/// The deep faces of `cover` with their rigid velocity, `(axis, face, target)`, into `out`,
/// as [`force_interior`] left them, kept so that they get it back after the colour has been
/// advected, also the faces a moving grain leaves when it is tracked again (docs/method.md,
/// section 3, "The colour at grain surfaces").
pub fn rigid_interior(dom: &FlowDomain, cover: &Cover, out: &mut Vec<(usize, usize, f64)>) {
    out.clear();
    for a in 0..dom.dims {
        out.extend(deep_records(dom, cover, a).map(|r| (a, r.face(), r.target)));
    }
}

/// The records of the deep unknown faces normal to `a`.
fn deep_records<'a>(dom: &'a FlowDomain, cover: &'a Cover, a: usize) -> impl Iterator<Item = &'a Record> {
    let records = cover.records[a].iter().zip(&cover.deep[a]);
    records.filter(move |(r, &deep)| deep && dom.is_unknown(a, r.face())).map(|(r, _)| r)
}

/// Put back the rigid velocities [`rigid_interior`] kept, whatever cover the grains have now.
pub fn restore_rigid(u: &mut [Vec<f64>; 3], rigid: &[(usize, usize, f64)]) {
    for &(a, i, target) in rigid {
        u[a][i] = target;
    }
}

/// Clear the per-face changes before the first forcing of a step.
pub fn clear_forced(cover: &mut Cover) {
    for recs in &mut cover.records[..CELL] {
        recs.iter_mut().for_each(|r| {
            r.forced = 0.0;
            r.inertial = 0.0;
        });
    }
}

/// Momentum the forcing gave the fluid in this step, `sum_f rho_f V (u~_f - u_f)`, kg m/s.
pub fn forcing_momentum(dom: &FlowDomain, rho: &[f64], cover: &Cover) -> [f64; 3] {
    let v = dom.cell_volume();
    let mut p = [0.0; 3];
    for a in 0..dom.dims {
        p[a] = cover.records[a].iter().map(|r| face_density(dom, rho, a, r.face()) * v * r.forced).sum();
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::verification::domain;
    use wetpack_dem::Shape;
    use wetpack_grid::BoundaryKind::Wall;

    /// A disk of radius 0.2 at the centre of a closed unit box of 40 x 40 cells, tracked.
    fn disk_in_box(fixed: bool) -> (FlowDomain, Grains, Cover) {
        let n = 40;
        let h = 1.0 / n as f64;
        let dom = domain([1.0, 1.0, h], [n, n, 1], [Wall; 6]);
        let mut grains = Grains::new(Shape::Disk { length: h });
        grains.push([0.5, 0.5, 0.5 * h], 0.2, 1000.0, 0).unwrap();
        grains.fixed[0] = fixed;
        let mut cover = Cover::new(&dom.block);
        cover.update(&dom.block, 2, &grains);
        (dom, grains, cover)
    }

    /// The colour's round trip through the projected interior leaves the momentum where the
    /// last step left it: the deep faces shifted back to their projected velocity, the grain
    /// moved two cells and tracked again, the kept rigid velocities put back give the field
    /// before the shift to round-off (the forced faces were `u + (target - u)`, now `target`),
    /// also on the faces the grain has left, and every other face to the bit.
    #[test]
    fn rigid_interior_round_trip_survives_a_new_cover() {
        let (dom, mut grains, mut cover) = disk_in_box(false);
        let (b, h) = (&dom.block, dom.block.h);
        grains.vel[0] = [0.3, -0.1, 0.0];
        grains.omega[0] = [0.0, 0.0, 2.0];
        cover.update(b, 2, &grains);
        let wave = |a: usize, i: usize| ((i * 7 + a * 3) as f64 * 0.37).sin();
        let mut u = [0, 1, 2].map(|a| (0..b.len()).map(|i| wave(a, i)).collect::<Vec<f64>>());
        set_targets(&dom, &u, &mut cover, &grains, ForcingKind::Ghost, None);
        force_interior(&dom, &mut u, &mut cover);
        let before = u.clone();
        let mut rigid = Vec::new();
        rigid_interior(&dom, &cover, &mut rigid);
        projected_interior(&dom, &mut u, &cover);
        let shifted = (0..2).map(|a| u[a].iter().zip(&before[a]).filter(|(x, y)| x != y).count()).sum::<usize>();
        assert!(shifted > 100, "{shifted} deep faces shifted");
        grains.pos[0][0] += 2.0 * h;
        cover.update(b, 2, &grains);
        set_targets(&dom, &u, &mut cover, &grains, ForcingKind::Ghost, None);
        restore_rigid(&mut u, &rigid);
        let kept: std::collections::HashSet<(usize, usize)> = rigid.iter().map(|&(a, i, _)| (a, i)).collect();
        for a in 0..2 {
            for (i, (x, y)) in u[a].iter().zip(&before[a]).enumerate() {
                if kept.contains(&(a, i)) {
                    assert!((x - y).abs() <= 4.0 * f64::EPSILON * y.abs().max(1.0), "face {i} of axis {a}: {x} vs {y}");
                } else {
                    assert_eq!(x.to_bits(), y.to_bits(), "face {i} of axis {a}");
                }
            }
        }
    }

    /// A fixed disk in a uniform stream along x, the colour holding both phases only in a
    /// strip over the disk's top: the ghost faces by the strip slip (their x targets move
    /// towards the stream, as a positive slip velocity at the surface requires), and every
    /// other covered face keeps its no-slip target to the bit.
    #[test]
    fn ghost_faces_slip_only_near_a_contact_line() {
        let (dom, grains, mut cover) = disk_in_box(true);
        let (b, h) = (&dom.block, dom.block.h);
        let u = [vec![1.0; b.len()], vec![0.0; b.len()], vec![0.0; b.len()]];
        let mut c = vec![0.0; b.len()];
        for (i, j, k) in b.owned() {
            let x = b.centre(i, j, k);
            if (x[0] - 0.5).abs() < 0.06 && (x[1] - 0.72).abs() < 0.03 {
                c[b.idx(i, j, k)] = 0.5;
            }
        }
        let mut plain = cover.clone();
        set_targets(&dom, &u, &mut plain, &grains, ForcingKind::Ghost, None);
        let slip = ContactSlip { c: &c, length: 0.5 * h };
        set_targets(&dom, &u, &mut cover, &grains, ForcingKind::Ghost, Some(slip));
        let (mut slipping, mut kept) = (0, 0);
        for a in 0..2 {
            for ((r, &deep), p) in cover.records[a].iter().zip(&cover.deep[a]).zip(&plain.records[a]) {
                let ghost = r.depth < 0.0 && !deep;
                if ghost && slip.near_line(&dom, a, r.face()) {
                    slipping += 1;
                    if a == 0 {
                        assert!(r.target > p.target + 1e-3, "x face {} slips: {} vs {}", r.face(), r.target, p.target);
                    }
                } else {
                    kept += 1;
                    assert_eq!(
                        r.target.to_bits(),
                        p.target.to_bits(),
                        "face {} of axis {a} far from the line",
                        r.face()
                    );
                }
            }
        }
        assert!(slipping >= 4 && kept > 10 * slipping, "{slipping} slipping, {kept} kept");
    }
}
