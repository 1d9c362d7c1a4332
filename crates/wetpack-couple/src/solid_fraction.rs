//! Grain tracking: lambda, the fraction of each cell covered by grains.
//!
//! For each grain only the cells of its bounding box are visited (the cost is the sum of the
//! grains' box sizes, never grains x cells): the cells of a [`crate::cover::Cover`], each
//! measured by [`crate::fraction::covered_fraction`] (within 1e-3 of a cell of exact), summed
//! over overlapping grains and capped at 1. A coupled run keeps its own cover; this is for runs
//! that draw grains without a fluid.

use crate::cover::{covered_cells, Entry};
use rayon::prelude::*;
use wetpack_dem::Grains;
use wetpack_grid::Block;

/// Grains measured together by [`solid_fraction`]: their cell lists are the only memory it
/// holds.
const BATCH: usize = 256;

/// Reusable scratch: one batch of grains' cell lists.
#[derive(Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct SolidFractionScratch {
    lists: Vec<Vec<Entry>>,
}

/// Fill `lambda` (the block's padded layout, owned cells) with the grains' solid fraction:
/// each cell's fractions summed over the grains in their order and capped at 1, the values of
/// a [`crate::cover::Cover`]'s cell records, without the cover's face volumes and indices.
pub fn solid_fraction(block: &Block, grains: &Grains, lambda: &mut [f64], scratch: &mut SolidFractionScratch) {
    let dims = if block.is_2d() { 2 } else { 3 };
    lambda.iter_mut().for_each(|v| *v = 0.0);
    let lists = &mut scratch.lists;
    lists.resize_with(BATCH.min(grains.len()), Vec::new);
    for start in (0..grains.len()).step_by(BATCH) {
        let n = BATCH.min(grains.len() - start);
        lists[..n].par_iter_mut().enumerate().for_each(|(k, list)| covered_cells(block, dims, grains, start + k, list));
        for list in &lists[..n] {
            for e in list {
                lambda[e.idx as usize] += e.frac as f64;
            }
        }
    }
    lambda.iter_mut().for_each(|v| *v = v.min(1.0));
}

#[cfg(test)]
mod tests {
    use super::*;
    use wetpack_dem::Shape;

    #[test]
    fn disk_area_and_sphere_volume_within_1e_3() {
        let block = Block::single([0.02, 0.02, 0.0005], [40, 40, 1], [0.0; 3]).unwrap();
        let mut g = Grains::new(Shape::Disk { length: 0.001 });
        g.push([0.01013, 0.00987, 0.00025], 0.0041, 1000.0, 0).unwrap();
        let mut lam = vec![0.0; block.len()];
        solid_fraction(&block, &g, &mut lam, &mut SolidFractionScratch::default());
        let area: f64 = lam.iter().sum::<f64>() * block.h * block.h;
        let exact = std::f64::consts::PI * 0.0041f64.powi(2);
        let cut_cells = lam.iter().filter(|&&v| v > 0.0 && v < 1.0).count() as f64;
        assert!(((area - exact) / (block.h * block.h)).abs() / cut_cells < 1e-3, "area {area} exact {exact}");

        let block = Block::single([0.02; 3], [20; 3], [0.0; 3]).unwrap();
        let mut g = Grains::new(Shape::Sphere);
        g.push([0.0101, 0.0097, 0.0102], 0.0061, 1000.0, 0).unwrap();
        let mut lam = vec![0.0; block.len()];
        solid_fraction(&block, &g, &mut lam, &mut SolidFractionScratch::default());
        let vol: f64 = lam.iter().sum::<f64>() * block.cell_volume();
        let exact = 4.0 / 3.0 * std::f64::consts::PI * 0.0061f64.powi(3);
        let cut_cells = lam.iter().filter(|&&v| v > 0.0 && v < 1.0).count() as f64;
        assert!(((vol - exact) / block.cell_volume()).abs() / cut_cells < 1e-3, "volume {vol} exact {exact}");
        assert!(((vol - exact) / exact).abs() < 1e-3);
    }
}
