//! A block of the global grid: owned cells, ghost layers, global offset, geometry.

use crate::GridError;

/// A coordinate axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Axis {
    /// x
    X = 0,
    /// y
    Y = 1,
    /// z
    Z = 2,
}

impl Axis {
    /// The three axes in order.
    pub const ALL: [Axis; 3] = [Axis::X, Axis::Y, Axis::Z];
    /// Index 0, 1 or 2.
    pub fn index(self) -> usize {
        self as usize
    }
    /// Lower-case letter.
    pub fn letter(self) -> char {
        ['x', 'y', 'z'][self as usize]
    }
}

/// One block of a uniform grid of cubic cells of edge `h`.
///
/// Cell `(i, j, k)` (local indices, `0 <= i < n[0]` for owned cells, negative or `>= n` for
/// ghosts) has its centre at `origin + h (offset + (i, j, k) + 1/2)`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Block {
    /// Owned cells per axis.
    pub n: [usize; 3],
    /// Cells of the whole (global) grid per axis.
    pub global_n: [usize; 3],
    /// Global index of this block's first owned cell.
    pub offset: [usize; 3],
    /// Ghost layers per axis (zero along z for a 2D grid).
    pub ghost: [usize; 3],
    /// Cell edge, m.
    pub h: f64,
    /// Position of the global grid's low corner, m.
    pub origin: [f64; 3],
    /// Strides of the padded storage: `idx = (i+gx) + s[1] (j+gy) + s[2] (k+gz)`.
    stride: [usize; 3],
    len: usize,
}

impl Block {
    /// Default ghost width: three cells. The 7-cell height-function columns of the cells next to
    /// a wall reach three cells past it, into the ghost continuation of the contact line.
    pub const DEFAULT_GHOST: usize = 3;

    /// The single block covering a box of `size` metres with `cells` cubic cells.
    pub fn single(size: [f64; 3], cells: [usize; 3], origin: [f64; 3]) -> Result<Self, GridError> {
        for a in 0..3 {
            if cells[a] == 0 {
                return Err(GridError::ZeroCells { axis: Axis::ALL[a].letter(), value: 0 });
            }
            if !(size[a].is_finite() && size[a] > 0.0) {
                return Err(GridError::BadLength { axis: Axis::ALL[a].letter(), value: size[a] });
            }
        }
        let hs = [size[0] / cells[0] as f64, size[1] / cells[1] as f64, size[2] / cells[2] as f64];
        let h = hs[0];
        if hs.iter().any(|&x| ((x - h) / h).abs() > 1e-6) {
            return Err(GridError::NonCubic { hx: hs[0], hy: hs[1], hz: hs[2] });
        }
        Ok(Self::new(cells, cells, [0; 3], h, origin, Self::DEFAULT_GHOST))
    }

    /// A block of `n` cells at global `offset` in a grid of `global_n` cells.
    pub fn new(
        n: [usize; 3],
        global_n: [usize; 3],
        offset: [usize; 3],
        h: f64,
        origin: [f64; 3],
        ghost: usize,
    ) -> Self {
        let g = [ghost, ghost, if global_n[2] == 1 { 0 } else { ghost }];
        let p = [n[0] + 2 * g[0], n[1] + 2 * g[1], n[2] + 2 * g[2]];
        let stride = [1, p[0], p[0] * p[1]];
        Block { n, global_n, offset, ghost: g, h, origin, stride, len: p[0] * p[1] * p[2] }
    }

    /// True for a 2D grid (one cell along z).
    pub fn is_2d(&self) -> bool {
        self.global_n[2] == 1
    }

    /// Length of the padded storage (owned + ghost cells).
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when the block has no cells (never for a valid block).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Number of owned cells.
    pub fn cells(&self) -> usize {
        self.n[0] * self.n[1] * self.n[2]
    }

    /// Storage strides along x, y, z.
    pub fn stride(&self) -> [usize; 3] {
        self.stride
    }

    /// Flat index of local cell `(i, j, k)`; ghosts have negative or past-the-end indices.
    #[inline(always)]
    pub fn idx(&self, i: isize, j: isize, k: isize) -> usize {
        let g = self.ghost;
        debug_assert!(i >= -(g[0] as isize) && i < (self.n[0] + g[0]) as isize);
        debug_assert!(j >= -(g[1] as isize) && j < (self.n[1] + g[1]) as isize);
        debug_assert!(k >= -(g[2] as isize) && k < (self.n[2] + g[2]) as isize);
        (i + g[0] as isize) as usize
            + self.stride[1] * (j + g[1] as isize) as usize
            + self.stride[2] * (k + g[2] as isize) as usize
    }

    /// Local `(i, j, k)` of flat index `id` (the inverse of [`Block::idx`]).
    #[inline(always)]
    pub fn ijk_of(&self, id: usize) -> [isize; 3] {
        let (j, k) = self.row_of(id);
        [(id % self.stride[1]) as isize - self.ghost[0] as isize, j, k]
    }

    /// Local `(j, k)` of the row that holds flat index `id` (`id = idx(i, j, k)` for some `i`).
    #[inline(always)]
    pub fn row_of(&self, id: usize) -> (isize, isize) {
        let row = id / self.stride[1];
        let py = self.stride[2] / self.stride[1];
        ((row % py) as isize - self.ghost[1] as isize, (row / py) as isize - self.ghost[2] as isize)
    }

    /// Centre of local cell `(i, j, k)`, m.
    pub fn centre(&self, i: isize, j: isize, k: isize) -> [f64; 3] {
        let h = self.h;
        [
            self.origin[0] + h * (self.offset[0] as f64 + i as f64 + 0.5),
            self.origin[1] + h * (self.offset[1] as f64 + j as f64 + 0.5),
            self.origin[2] + h * (self.offset[2] as f64 + k as f64 + 0.5),
        ]
    }

    /// Volume of one cell, m3.
    pub fn cell_volume(&self) -> f64 {
        self.h * self.h * self.h
    }

    /// Physical size of the global box, m.
    pub fn global_size(&self) -> [f64; 3] {
        [self.global_n[0] as f64 * self.h, self.global_n[1] as f64 * self.h, self.global_n[2] as f64 * self.h]
    }

    /// Iterate over the owned cells as `(i, j, k)`, x fastest.
    pub fn owned(&self) -> impl Iterator<Item = (isize, isize, isize)> + '_ {
        let [nx, ny, nz] = self.n.map(|v| v as isize);
        (0..nz).flat_map(move |k| (0..ny).flat_map(move |j| (0..nx).map(move |i| (i, j, k))))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indexing_is_dense_and_unique() {
        let b = Block::single([1.0, 0.5, 0.25], [8, 4, 2], [0.0; 3]).unwrap();
        let mut seen = vec![false; b.len()];
        let g = b.ghost.map(|v| v as isize);
        for k in -g[2]..(b.n[2] as isize + g[2]) {
            for j in -g[1]..(b.n[1] as isize + g[1]) {
                for i in -g[0]..(b.n[0] as isize + g[0]) {
                    let id = b.idx(i, j, k);
                    assert!(!seen[id]);
                    seen[id] = true;
                }
            }
        }
        assert!(seen.iter().all(|&s| s));
        assert_eq!(b.centre(0, 0, 0), [0.0625, 0.0625, 0.0625]);
    }

    #[test]
    fn two_d_has_no_z_ghosts() {
        let b = Block::single([1.0, 1.0, 0.1], [10, 10, 1], [0.0; 3]).unwrap();
        assert!(b.is_2d());
        let side = 10 + 2 * Block::DEFAULT_GHOST;
        assert_eq!(b.len(), side * side);
    }

    #[test]
    fn rejects_bad_grids() {
        assert!(matches!(
            Block::single([1.0, 1.0, 1.0], [0, 1, 1], [0.0; 3]),
            Err(GridError::ZeroCells { axis: 'x', .. })
        ));
        assert!(matches!(Block::single([1.0, 2.0, 1.0], [4, 4, 4], [0.0; 3]), Err(GridError::NonCubic { .. })));
        assert!(matches!(Block::single([-1.0, 1.0, 1.0], [1, 1, 1], [0.0; 3]), Err(GridError::BadLength { .. })));
    }
}
