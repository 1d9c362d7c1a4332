//! Cell-centred and face-staggered fields stored on a [`Block`](crate::Block).

use crate::Block;

/// A scalar per cell (owned and ghost), flat in the block's padded layout.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CellField {
    /// Values, indexed by [`Block::idx`].
    pub data: Vec<f64>,
}

impl CellField {
    /// A field filled with `value`.
    pub fn new(block: &Block, value: f64) -> Self {
        CellField { data: vec![value; block.len()] }
    }

    /// Value at local cell `(i, j, k)`.
    #[inline]
    pub fn at(&self, block: &Block, i: isize, j: isize, k: isize) -> f64 {
        self.data[block.idx(i, j, k)]
    }

    /// The owned values in x-fastest order (for output).
    pub fn owned_values(&self, block: &Block) -> Vec<f64> {
        block.owned().map(|(i, j, k)| self.data[block.idx(i, j, k)]).collect()
    }
}

/// Three staggered components: `comp[a]` at cell `(i, j, k)` is the value on the low face of
/// the cell normal to axis `a` (MAC layout).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FaceField {
    /// Components normal to x, y and z.
    pub comp: [Vec<f64>; 3],
}

impl FaceField {
    /// A face field filled with `value`.
    pub fn new(block: &Block, value: f64) -> Self {
        FaceField { comp: [vec![value; block.len()], vec![value; block.len()], vec![value; block.len()]] }
    }

    /// Cell-centred average of the two faces along each axis at owned cell `(i, j, k)`.
    pub fn centre_value(&self, block: &Block, i: isize, j: isize, k: isize) -> [f64; 3] {
        let c = block.idx(i, j, k);
        let s = block.stride();
        let mut out = [0.0; 3];
        for a in 0..3 {
            if a == 2 && block.is_2d() {
                out[a] = self.comp[a][c];
            } else {
                out[a] = 0.5 * (self.comp[a][c] + self.comp[a][c + s[a]]);
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn centre_average_of_linear_field_is_exact() {
        let b = Block::single([1.0, 1.0, 1.0], [4, 4, 4], [0.0; 3]).unwrap();
        let mut f = FaceField::new(&b, 0.0);
        let g = b.ghost.map(|v| v as isize);
        for k in -g[2]..(b.n[2] as isize + g[2]) {
            for j in -g[1]..(b.n[1] as isize + g[1]) {
                for i in -g[0]..(b.n[0] as isize + g[0]) {
                    // u = x on x-faces, whose position is i h
                    f.comp[0][b.idx(i, j, k)] = i as f64 * b.h;
                }
            }
        }
        let c = f.centre_value(&b, 1, 2, 3);
        assert!((c[0] - b.centre(1, 2, 3)[0]).abs() < 1e-15);
    }
}
