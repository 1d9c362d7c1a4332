//! Fixed solid regions of the grid (the rim of a cylindrical cell, obstacles).
//!
//! A [`CellMask`] holds, per cell, the fraction of the cell that is open to the fluid, in
//! [0, 1]; a cell is treated as solid by the flow solver when its open fraction is below 1/2.

use crate::geometry::ball_fraction;
use crate::Block;

/// Open (fluid) fraction of each cell.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CellMask {
    /// Open fraction per cell in the block's padded layout (ghosts copy their nearest owned cell).
    pub open: Vec<f64>,
}

impl CellMask {
    /// No solid anywhere.
    pub fn all_open(block: &Block) -> Self {
        CellMask { open: vec![1.0; block.len()] }
    }

    /// Open inside the vertical cylinder (axis along z) of `radius` through `(cx, cy)`, solid
    /// outside; cut cells are resolved by [`crate::geometry::ball_fraction`] to `depth` levels.
    pub fn cylinder_z(block: &Block, centre: [f64; 2], radius: f64, depth: u32) -> Self {
        let mut open = vec![1.0; block.len()];
        let g = block.ghost.map(|v| v as isize);
        let c3 = [centre[0], centre[1], 0.0];
        for k in -g[2]..(block.n[2] as isize + g[2]) {
            for j in -g[1]..(block.n[1] as isize + g[1]) {
                for i in -g[0]..(block.n[0] as isize + g[0]) {
                    open[block.idx(i, j, k)] =
                        ball_fraction(block.centre(i, j, k), 0.5 * block.h, c3, radius, 2, depth);
                }
            }
        }
        CellMask { open }
    }

    /// Open area (2D) or volume (3D) of the owned cells, in cell units.
    pub fn open_cells(&self, block: &Block) -> f64 {
        block.owned().map(|(i, j, k)| self.open[block.idx(i, j, k)]).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cylinder_area_matches_pi_r2() {
        let b = Block::single([1.0, 1.0, 0.01], [100, 100, 1], [0.0; 3]).unwrap();
        let m = CellMask::cylinder_z(&b, [0.5, 0.5], 0.4, 10);
        let area = m.open_cells(&b) * b.h * b.h;
        let exact = std::f64::consts::PI * 0.16;
        assert!(((area - exact) / exact).abs() < 1e-4, "area {area} vs {exact}");
    }
}
