//! Grain tracking: lambda, the fraction of each cell covered by grains.
//!
//! For each grain only the cells of its bounding box are visited (the cost is the sum of the
//! grains' box sizes, never grains x cells), each measured by
//! [`crate::fraction::covered_fraction`] (within 1e-3 of a cell of exact). Disks (vertical
//! cylinders spanning the grid's z extent) are tested in the x-y plane. Overlapping grains are
//! summed and lambda is capped at 1. A coupled run has the same fractions in its
//! [`crate::cover::Cover`]; this is for runs that draw grains without a fluid.

use crate::fraction::{covered_fraction, depth_for};
use wetpack_dem::Grains;
use wetpack_grid::Block;

/// Reusable scratch (none needed today; kept so callers own all memory of the kernel).
#[derive(Debug, Default)]
pub struct SolidFractionScratch;

/// Fill `lambda` (the block's padded layout, owned cells) with the grains' solid fraction.
pub fn solid_fraction(block: &Block, grains: &Grains, lambda: &mut [f64], _scratch: &mut SolidFractionScratch) {
    lambda.iter_mut().for_each(|v| *v = 0.0);
    let h = block.h;
    let planar = grains.shape.is_planar();
    let n = block.n.map(|v| v as isize);
    for g in 0..grains.len() {
        let x = grains.pos[g];
        let r = grains.radius[g];
        // Local index range of the grain's bounding box.
        let range = |a: usize| -> (isize, isize) {
            let lo = ((x[a] - r - block.origin[a]) / h).floor() as isize - block.offset[a] as isize;
            let hi = ((x[a] + r - block.origin[a]) / h).floor() as isize - block.offset[a] as isize;
            (lo.max(0), hi.min(n[a] - 1))
        };
        let (i0, i1) = range(0);
        let (j0, j1) = range(1);
        let (k0, k1) = if planar { (0, n[2] - 1) } else { range(2) };
        for k in k0..=k1 {
            for j in j0..=j1 {
                for i in i0..=i1 {
                    let c = block.centre(i, j, k);
                    let f = covered_fraction(c, 0.5 * h, x, r, if planar { 2 } else { 3 }, depth_for(r, h));
                    if f > 0.0 {
                        let id = block.idx(i, j, k);
                        lambda[id] = (lambda[id] + f).min(1.0);
                    }
                }
            }
        }
    }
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
        solid_fraction(&block, &g, &mut lam, &mut SolidFractionScratch);
        let area: f64 = lam.iter().sum::<f64>() * block.h * block.h;
        let exact = std::f64::consts::PI * 0.0041f64.powi(2);
        let cut_cells = lam.iter().filter(|&&v| v > 0.0 && v < 1.0).count() as f64;
        assert!(((area - exact) / (block.h * block.h)).abs() / cut_cells < 1e-3, "area {area} exact {exact}");

        let block = Block::single([0.02; 3], [20; 3], [0.0; 3]).unwrap();
        let mut g = Grains::new(Shape::Sphere);
        g.push([0.0101, 0.0097, 0.0102], 0.0061, 1000.0, 0).unwrap();
        let mut lam = vec![0.0; block.len()];
        solid_fraction(&block, &g, &mut lam, &mut SolidFractionScratch);
        let vol: f64 = lam.iter().sum::<f64>() * block.cell_volume();
        let exact = 4.0 / 3.0 * std::f64::consts::PI * 0.0061f64.powi(3);
        let cut_cells = lam.iter().filter(|&&v| v > 0.0 && v < 1.0).count() as f64;
        assert!(((vol - exact) / block.cell_volume()).abs() / cut_cells < 1e-3, "volume {vol} exact {exact}");
        assert!(((vol - exact) / exact).abs() < 1e-3);
    }
}
