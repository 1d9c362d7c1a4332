//! Ghost filling as assignments between whole layers of a padded field.
//!
//! Every ghost rule of the solver (periodic wrap, odd or even reflection, the quadratic
//! no-slip closure, zero gradient) sets one layer normal to an axis from at most two other
//! layers of the same axis and a constant:
//!
//! ```text
//! f[.., dst, ..] = a0 f[.., s0, ..] + a1 f[.., s1, ..] + w
//! ```
//! over the whole padded plane, ghosts of the other axes included (so corners are filled when
//! the axes are done in order). Layers normal to y and z are contiguous runs of memory and
//! are copied run by run; layers normal to x take one value per row.

use rayon::prelude::*;
use wetpack_grid::Block;

/// `f[dst] = a0 f[s0] + a1 f[s1] + w` along one axis (indices along that axis).
#[derive(Debug, Clone, Copy, Default, serde::Serialize, serde::Deserialize)]
pub struct LayerOp {
    /// Layer written.
    pub dst: isize,
    /// Source layers and their weights.
    pub src: [(isize, f64); 2],
    /// Constant term.
    pub w: f64,
}

impl LayerOp {
    /// `f[dst] = f[src]`.
    pub fn copy(dst: isize, src: isize) -> Self {
        LayerOp { dst, src: [(src, 1.0), (src, 0.0)], w: 0.0 }
    }
}

/// Up to eight layer assignments along one axis, applied in order.
#[derive(Debug, Clone, Copy, Default, serde::Serialize, serde::Deserialize)]
pub struct LayerOps {
    ops: [LayerOp; 8],
    len: usize,
}

impl LayerOps {
    /// Append `op`.
    pub fn push(&mut self, op: LayerOp) {
        assert!(self.len < self.ops.len(), "more than eight ghost layers along one axis");
        self.ops[self.len] = op;
        self.len += 1;
    }

    /// The assignments.
    pub fn as_slice(&self) -> &[LayerOp] {
        &self.ops[..self.len]
    }

    /// Ops of a periodic wrap along an axis of `n` cells with `g` ghost layers: every index
    /// below 0 or from `n` on takes the value at `i mod n`.
    pub fn wrap(n: isize, g: isize) -> Self {
        let mut ops = LayerOps::default();
        for t in (-g..0).chain(n..n + g) {
            ops.push(LayerOp::copy(t, t.rem_euclid(n)));
        }
        ops
    }
}

/// Below this many values a plane is done on the calling thread.
const SERIAL_BELOW: usize = 1 << 15;

/// Apply `ops` (indices along axis `a`) to `field` over the whole padded plane.
pub fn apply(b: &Block, a: usize, field: &mut [f64], ops: &LayerOps) {
    assert_eq!(field.len(), b.len());
    let s = b.stride();
    let g = b.ghost.map(|v| v as isize);
    let ops = ops.as_slice();
    if ops.is_empty() {
        return;
    }
    // Offset of layer t along `a` from the start of the padded storage.
    let at = |t: isize| (t + g[a]) as usize * s[a];
    match a {
        0 => {
            let row = |r: &mut [f64]| {
                for op in ops {
                    let v = op.src[0].1 * r[at(op.src[0].0)] + op.src[1].1 * r[at(op.src[1].0)] + op.w;
                    r[at(op.dst)] = v;
                }
            };
            if b.cells() < SERIAL_BELOW * 8 {
                field.chunks_mut(s[1]).for_each(row);
            } else {
                field.par_chunks_mut(s[1]).with_min_len(64).for_each(row);
            }
        }
        _ => {
            // Runs of `run` contiguous values, one per `period` of storage.
            let (run, period) = (s[a], s[a] * (b.n[a] + 2 * b.ghost[a]));
            for op in ops {
                let (d, s0, s1) = (at(op.dst), at(op.src[0].0), at(op.src[1].0));
                let (a0, a1, w) = (op.src[0].1, op.src[1].1, op.w);
                let chunks = field.len() / period;
                let one = |c: usize, f: &mut [f64]| {
                    let base = c * period;
                    for i in 0..run {
                        f[base + d + i] = a0 * f[base + s0 + i] + a1 * f[base + s1 + i] + w;
                    }
                };
                if run * chunks < SERIAL_BELOW || chunks == 1 {
                    (0..chunks).for_each(|c| one(c, field));
                } else {
                    field.par_chunks_mut(period).for_each(|f| one(0, f));
                }
            }
        }
    }
}
