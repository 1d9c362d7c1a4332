//! Flow diagnostics: injection pressure, extreme speeds, centred velocities, breakthrough.

use crate::domain::FlowDomain;
use crate::loops::{face_counts, max_abs, par_rows_max};

/// Injection pressure: mean pressure of the cells behind every inlet patch minus the outlet
/// pressure, Pa (None without inlets).
pub fn injection_pressure(dom: &FlowDomain, p: &[f64]) -> Option<f64> {
    let cells: Vec<usize> = dom.inlets.iter().flat_map(|i| i.cells.iter().copied()).collect();
    if cells.is_empty() {
        return None;
    }
    Some(cells.iter().map(|&c| p[c]).sum::<f64>() / cells.len() as f64 - dom.outlet_pressure)
}

/// Largest |u| over all faces of all components, m/s.
pub fn max_speed(dom: &FlowDomain, u: &[Vec<f64>; 3]) -> f64 {
    let b = &dom.block;
    (0..dom.dims).map(|a| par_rows_max(b, face_counts(b, a), |st, n| max_abs(&u[a][st..st + n]))).fold(0.0, f64::max)
}

/// Cell-centred velocity of owned cell `c` (mean of the two faces per axis).
pub fn centred_velocity(dom: &FlowDomain, u: &[Vec<f64>; 3], c: usize) -> [f64; 3] {
    let s = dom.block.stride();
    let mut v = [0.0; 3];
    for a in 0..dom.dims {
        v[a] = 0.5 * (u[a][c] + u[a][c + s[a]]);
    }
    v
}

/// The cells next to an outlet face (box face or cylinder rim) whose colour is the fluid's
/// (`counts`, false inside grains) and holds `c > 1/2`.
fn phase1_outlet_cells<'a>(
    dom: &'a FlowDomain,
    c: &'a [f64],
    counts: &'a impl Fn(usize) -> bool,
) -> impl Iterator<Item = usize> + 'a {
    let s = dom.block.stride();
    (0..dom.dims)
        .flat_map(move |a| {
            // The face's fluid side: the cell above it (index f) or below it (f - s[a]).
            dom.outlets[a].iter().flat_map(move |&f| [f, f.wrapping_sub(s[a])])
        })
        .filter(move |&cell| cell < c.len() && dom.fluid[cell] && counts(cell) && c[cell] > 0.5)
}

/// True when phase 1 has reached an outlet: some cell next to an outlet face (box face or
/// cylinder rim) whose colour is the fluid's (`counts`, false inside grains) holds `c > 1/2`.
pub fn phase1_at_outlet(dom: &FlowDomain, c: &[f64], counts: impl Fn(usize) -> bool) -> bool {
    phase1_outlet_cells(dom, c, &counts).next().is_some()
}

/// Scratch of [`phase1_path_to_outlet`], kept between calls.
#[derive(Debug, Clone, Default)]
pub struct PathScratch {
    /// Per padded cell: [`SEEN`], [`AT_OUTLET`].
    marks: Vec<u8>,
    queue: Vec<usize>,
}

/// A cell the search has reached.
const SEEN: u8 = 1;
/// A fluid cell next to an outlet face.
const AT_OUTLET: u8 = 2;

/// Phase-1 volume, in cells, that leaving through the outlets makes a breakthrough
/// ([`phase1_left`]).
pub const LEFT_CELLS: f64 = 1.0;

/// Breakthrough by what left: true when the phase 1 carried out through the outlets since the
/// start from cells holding at least [`BODY_COLOUR`] (`outflow`, m3; the traces the oil
/// carries out do not count) reaches [`LEFT_CELLS`] cell volumes. It catches a finger that
/// leaves before [`phase1_path_to_outlet`] sees it: one whose cells at the outlet hold less
/// than 1/2, or whose path dips below [`PATH_COLOUR`] in a throat narrower than a cell.
pub fn phase1_left(dom: &FlowDomain, outflow: f64) -> bool {
    outflow >= LEFT_CELLS * dom.cell_volume()
}

/// Least colour of a cell whose phase 1 leaving through an outlet counts for [`phase1_left`]:
/// the least colour of a breakthrough path's cells ([`PATH_COLOUR`]), so that one colour says
/// what belongs to the water's body. Below it lie the traces the oil carries out of a pack's
/// pores and the diffuse colour that moving grains spread ahead of the front: in
/// `cases/pack3d.toml` cells of up to 8 % of water reached the outlet while the body
/// (c > 1/2) was still a fifth of the box below it, and counted from 1 % they had made a
/// breakthrough at 0.513 s.
pub const BODY_COLOUR: f64 = PATH_COLOUR;

/// Least colour of the cells of a breakthrough path ([`phase1_path_to_outlet`]).
pub const PATH_COLOUR: f64 = 0.1;

/// Breakthrough: true when the injected phase 1 reaches an outlet, that is, when a cell next
/// to an outlet face holds `c > 1/2` ([`phase1_at_outlet`]) and a path of face neighbours,
/// every one an owned fluid cell whose colour counts (`counts`) and holds
/// `c > PATH_COLOUR`, joins it to the cells behind an inlet. (A finger's cell in a throat
/// narrower than a cell may hold less than half.) Phase 1 that is not joined to an inlet (a
/// detached drop, a speck left in a pore) does not count. Without inlets, any cell next to
/// an outlet with `c > 1/2` counts.
pub fn phase1_path_to_outlet(
    dom: &FlowDomain,
    c: &[f64],
    counts: impl Fn(usize) -> bool,
    scratch: &mut PathScratch,
) -> bool {
    if phase1_outlet_cells(dom, c, &counts).next().is_none() {
        return false;
    }
    if dom.inlets.is_empty() {
        return true;
    }
    let b = &dom.block;
    let s = b.stride();
    let n = b.n.map(|v| v as isize);
    let wet = |cell: usize| {
        let ijk = b.ijk_of(cell);
        (0..3).all(|a| ijk[a] >= 0 && ijk[a] < n[a]) && dom.fluid[cell] && counts(cell) && c[cell] > PATH_COLOUR
    };
    let PathScratch { marks, queue } = scratch;
    marks.clear();
    marks.resize(c.len(), 0);
    for cell in phase1_outlet_cells(dom, c, &counts) {
        marks[cell] |= AT_OUTLET;
    }
    queue.clear();
    for &cell in dom.inlets.iter().flat_map(|i| i.cells.iter()) {
        if marks[cell] & SEEN == 0 && wet(cell) {
            marks[cell] |= SEEN;
            queue.push(cell);
        }
    }
    let mut next = 0;
    while next < queue.len() {
        let cell = queue[next];
        next += 1;
        if marks[cell] & AT_OUTLET != 0 {
            return true;
        }
        for a in 0..dom.dims {
            for nb in [cell - s[a], cell + s[a]] {
                if marks[nb] & SEEN == 0 && wet(nb) {
                    marks[nb] |= SEEN;
                    queue.push(nb);
                }
            }
        }
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain::{InletShape, InletSpec};
    use wetpack_grid::{Block, BoundaryKind, CellMask, Face, FaceBoundaries};

    /// A channel of 20 x 5 cells, an inlet on its left face (rows 1-3), an outlet on its right.
    fn channel() -> FlowDomain {
        use BoundaryKind::*;
        let h = 1e-3;
        let block = Block::single([20.0 * h, 5.0 * h, h], [20, 5, 1], [0.0; 3]).unwrap();
        let mask = CellMask::all_open(&block);
        let bc = [Wall, Outlet { pressure: 0.0 }, Wall, Wall, Wall, Wall];
        let shape = InletShape::Rectangle { centre: [2.5 * h, 0.5 * h], size: [3.0 * h, h] };
        let inlet = InletSpec { face: Face::XMin, shape, flow_rate: 1e-9 };
        FlowDomain::new(block, FaceBoundaries(bc), [[0.0; 3]; 6], &mask, false, &[inlet], 0.0).unwrap()
    }

    /// A speck of phase 1 at the outlet is not breakthrough; the same cells joined to the inlet
    /// by a finger are, also through a cell at c = 0.4 (a throat), but not through one at
    /// c = 0.05; a finger that reaches the outlet with c = 0.4 is not breakthrough either.
    #[test]
    fn breakthrough_needs_a_path_from_the_inlet() {
        let dom = channel();
        let b = &dom.block;
        let mut scratch = PathScratch::default();
        let mut c = vec![0.0; b.len()];
        let at = |i: isize, j: isize| b.idx(i, j, 0);
        // The injected body at the inlet, and a speck at the outlet.
        for i in 0..4 {
            c[at(i, 2)] = 1.0;
        }
        c[at(19, 2)] = 0.9;
        c[at(18, 2)] = 0.7;
        assert!(phase1_at_outlet(&dom, &c, |_| true));
        assert!(!phase1_path_to_outlet(&dom, &c, |_| true, &mut scratch), "a speck counted");
        // A finger along row 2 joins them.
        for i in 4..18 {
            c[at(i, 2)] = 0.8;
        }
        assert!(phase1_path_to_outlet(&dom, &c, |_| true, &mut scratch), "the finger did not count");
        // One cell of the finger at 0.4 holds it; at 0.05 the path breaks.
        c[at(10, 2)] = 0.4;
        assert!(phase1_path_to_outlet(&dom, &c, |_| true, &mut scratch), "a throat at 0.4 broke the finger");
        c[at(10, 2)] = 0.05;
        assert!(!phase1_path_to_outlet(&dom, &c, |_| true, &mut scratch), "a broken finger counted");
        // A cell whose colour does not count (inside a grain) breaks it the same way.
        c[at(10, 2)] = 1.0;
        assert!(!phase1_path_to_outlet(&dom, &c, |id| id != at(10, 2), &mut scratch), "a grain cell counted");
        // The finger whole, its end at the outlet at 0.4: not yet.
        c[at(19, 2)] = 0.4;
        assert!(!phase1_path_to_outlet(&dom, &c, |_| true, &mut scratch), "c = 0.4 at the outlet counted");
    }
}
