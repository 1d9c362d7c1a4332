//! The pack's fracture, measured on the void-fraction image of `output.view` as the reference
//! paper counts pixels: `fracture_percent` is the share of the pack region's pixels that are
//! open fluid at the end (void fraction above 1/2) but were grain at the start (below 1/2).
//!
//! A pixel of the top view is a column of cells (one cell on a 2D grid), its void fraction the
//! column mean of `1 - lambda` over open cells; of the side view, one cell of the x-z slice at
//! mid-y; as in `images/void_fraction_*.png`. The pack region is, from the top, the annulus
//! around the cylinder's axis from the innermost to the outermost grain edge at the start; else
//! the rectangle the start pack spans in the view's plane. Masked pixels (outside the rim) are
//! not counted. `displaced_percent` is a different quantity: the share of grains that moved more
//! than their radius.

use crate::schema::{Case, View};
use wetpack_couple::{solid_fraction, SolidFractionScratch};
use wetpack_dem::Grains;
use wetpack_grid::{Block, CellMask};

/// Void fraction `1 - lambda` of every owned cell (NaN in masked cells), x fastest.
fn void_fraction(block: &Block, mask: &CellMask, grains: &Grains) -> Vec<f64> {
    let mut lambda = vec![0.0; block.len()];
    solid_fraction(block, grains, &mut lambda, &mut SolidFractionScratch::default());
    block
        .owned()
        .map(|(i, j, k)| {
            let c = block.idx(i, j, k);
            if mask.open[c] < 0.5 {
                f64::NAN
            } else {
                1.0 - lambda[c]
            }
        })
        .collect()
}

/// `fracture_percent` of the grains now against their start positions (module doc).
pub fn fracture_percent(case: &Case, block: &Block, mask: &CellMask, grains: &Grains) -> f64 {
    if grains.is_empty() {
        return 0.0;
    }
    let mut start = grains.clone();
    start.pos.clone_from(&start.start_pos);
    let (cells, view) = (block.n, case.output.view);
    let before = view.project(cells, &void_fraction(block, mask, &start));
    let after = view.project(cells, &void_fraction(block, mask, grains));
    let in_pack = pack_region(case, view, &start);
    let [u, v] = view.axes();
    let [nu, nv] = view.pixels(cells);
    let (mut region, mut opened) = (0usize, 0usize);
    for j in 0..nv {
        for i in 0..nu {
            let p = i + nu * j;
            let [ci, cj, ck] = view.cell(cells, i, j);
            let x = block.centre(ci as isize, cj as isize, ck as isize);
            if !before[p].is_finite() || !in_pack(x[u], x[v]) {
                continue;
            }
            region += 1;
            if before[p] < 0.5 && after[p] > 0.5 {
                opened += 1;
            }
        }
    }
    100.0 * opened as f64 / region.max(1) as f64
}

/// Whether a point of the view's plane lies in the region the start pack spans.
fn pack_region(case: &Case, view: View, g: &Grains) -> Box<dyn Fn(f64, f64) -> bool> {
    match case.domain.cylinder.as_ref().filter(|_| view == View::Top) {
        Some(c) => {
            let centre = c.centre;
            let dist = |i: usize| ((g.pos[i][0] - centre[0]).powi(2) + (g.pos[i][1] - centre[1]).powi(2)).sqrt();
            let lo = (0..g.len()).map(|i| dist(i) - g.radius[i]).fold(f64::MAX, f64::min).max(0.0);
            let hi = (0..g.len()).map(|i| dist(i) + g.radius[i]).fold(0.0, f64::max);
            Box::new(move |x, y| {
                let r = ((x - centre[0]).powi(2) + (y - centre[1]).powi(2)).sqrt();
                r >= lo && r <= hi
            })
        }
        None => {
            let axes = view.axes();
            let lo = axes.map(|a| (0..g.len()).map(|i| g.pos[i][a] - g.radius[i]).fold(f64::MAX, f64::min));
            let hi = axes.map(|a| (0..g.len()).map(|i| g.pos[i][a] + g.radius[i]).fold(f64::MIN, f64::max));
            Box::new(move |x, y| x >= lo[0] && x <= hi[0] && y >= lo[1] && y <= hi[1])
        }
    }
}

/// Percentage of grains displaced by more than their radius from the start.
pub fn displaced_percent(g: &Grains) -> f64 {
    if g.is_empty() {
        return 0.0;
    }
    let moved = (0..g.len())
        .filter(|&i| ((0..3).map(|a| (g.pos[i][a] - g.start_pos[i][a]).powi(2)).sum::<f64>()).sqrt() > g.radius[i])
        .count();
    100.0 * moved as f64 / g.len() as f64
}
