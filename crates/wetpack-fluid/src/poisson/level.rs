//! One grid level of the Poisson operator: active cells, face and Dirichlet coefficients, and
//! the stencil kernels (apply, red-black Gauss-Seidel sweep) over them.

use crate::halo;
use crate::loops::{par_for_each, par_sum};
use wetpack_grid::Block;

/// A raw pointer shared by the tasks of one colour sweep.
#[derive(Clone, Copy)]
struct SweepPtr(*mut f64);
unsafe impl Send for SweepPtr {}
unsafe impl Sync for SweepPtr {}

/// Operator on one level.
#[derive(Debug, Clone)]
pub struct Level {
    /// Geometry of the level.
    pub block: Block,
    /// Periodic axes.
    pub periodic: [bool; 3],
    /// Cells that carry an unknown.
    pub active: Vec<bool>,
    /// Coefficient of the low face of each cell along each axis.
    pub c: [Vec<f64>; 3],
    /// Dirichlet coefficient of each cell along each axis.
    pub d: [Vec<f64>; 3],
    /// Diagonal.
    pub diag: Vec<f64>,
    /// Axes with neighbours (more than one cell and a ghost layer).
    pub axes: Vec<usize>,
    /// Work vectors of coarse levels: solution, right-hand side, residual.
    pub x: Vec<f64>,
    /// Right-hand side.
    pub b: Vec<f64>,
    /// Residual.
    pub r: Vec<f64>,
}

impl Level {
    /// An all-zero operator on `block`.
    pub fn new(block: Block, periodic: [bool; 3]) -> Self {
        let len = block.len();
        let axes = (0..3).filter(|&a| block.n[a] > 1 && block.ghost[a] > 0).collect();
        Level {
            periodic,
            active: vec![false; len],
            c: [vec![0.0; len], vec![0.0; len], vec![0.0; len]],
            d: [vec![0.0; len], vec![0.0; len], vec![0.0; len]],
            diag: vec![0.0; len],
            axes,
            x: vec![0.0; len],
            b: vec![0.0; len],
            r: vec![0.0; len],
            block,
        }
    }

    /// Recompute the diagonal from `c` and `d`.
    pub fn update_diag(&mut self) {
        let b = &self.block;
        let s = b.stride();
        let (c, d, active, axes) = (&self.c, &self.d, &self.active, &self.axes);
        par_for_each(b, b.n, &mut self.diag, |_, _, _, id, out| {
            if !active[id] {
                *out = 0.0;
                return;
            }
            let mut v = d[0][id] + d[1][id] + d[2][id];
            for &a in axes {
                v += c[a][id] + c[a][id + s[a]];
            }
            *out = v;
        });
    }

    /// y = M x on the owned cells (x's periodic ghosts must be filled).
    pub fn apply(&self, x: &[f64], y: &mut [f64]) {
        let b = &self.block;
        let s = b.stride();
        let (c, diag, active, axes) = (&self.c, &self.diag, &self.active, &self.axes);
        par_for_each(b, b.n, y, |_, _, _, id, out| {
            if !active[id] {
                *out = 0.0;
                return;
            }
            let mut v = diag[id] * x[id];
            for &a in axes {
                v -= c[a][id] * x[id - s[a]] + c[a][id + s[a]] * x[id + s[a]];
            }
            *out = v;
        });
    }

    /// y = M x like [`Level::apply`], returning x . y (one pass).
    pub fn apply_dot(&self, x: &[f64], y: &mut [f64]) -> f64 {
        let b = &self.block;
        let s = b.stride();
        let (c, diag, active, axes) = (&self.c, &self.diag, &self.active, &self.axes);
        crate::loops::par_for_each_sum(b, b.n, y, |id, out| {
            if !active[id] {
                *out = 0.0;
                return 0.0;
            }
            let mut v = diag[id] * x[id];
            for &a in axes {
                v -= c[a][id] * x[id - s[a]] + c[a][id + s[a]] * x[id + s[a]];
            }
            *out = v;
            x[id] * v
        })
    }

    /// Fill the periodic ghosts of a vector of this level.
    pub fn halo(&self, x: &mut [f64]) {
        halo::periodic_cells(&self.block, self.periodic, x);
    }

    /// One red-black Gauss-Seidel sweep on `x` for `M x = rhs`, colours in the given order.
    pub fn sweep(&self, x: &mut [f64], rhs: &[f64], colours: [usize; 2]) {
        let b = &self.block;
        let s = b.stride();
        let parity0 = b.offset.iter().sum::<usize>();
        for colour in colours {
            self.halo(x);
            let ptr = SweepPtr(x.as_mut_ptr());
            let (c, diag, active, axes) = (&self.c, &self.diag, &self.active, &self.axes);
            let rows = b.n[1] * b.n[2];
            use rayon::prelude::*;
            let row = |r: usize| {
                let p = ptr;
                let j = (r % b.n[1]) as isize;
                let k = (r / b.n[1]) as isize;
                let start = ((j + k) as usize + parity0 + colour) % 2;
                let mut i = start as isize;
                while i < b.n[0] as isize {
                    let id = b.idx(i, j, k);
                    if active[id] && diag[id] > 0.0 {
                        // SAFETY: cells of one colour are never neighbours (periodic neighbours
                        // are read from ghost copies made before the sweep), so this task alone
                        // writes `id` and reads only cells no task writes in this colour.
                        unsafe {
                            let mut v = rhs[id];
                            for &a in axes {
                                v += c[a][id] * *p.0.add(id - s[a]) + c[a][id + s[a]] * *p.0.add(id + s[a]);
                            }
                            *p.0.add(id) = v / diag[id];
                        }
                    }
                    i += 2;
                }
            };
            if b.cells() < crate::loops::SERIAL_BELOW {
                (0..rows).for_each(row);
            } else {
                (0..rows)
                    .into_par_iter()
                    .with_min_len((rows / (4 * rayon::current_num_threads())).max(1))
                    .for_each(row);
            }
        }
    }

    /// r = rhs - M x.
    pub fn residual(&self, x: &[f64], rhs: &[f64], r: &mut [f64]) {
        self.apply(x, r);
        let b = &self.block;
        let active = &self.active;
        par_for_each(b, b.n, r, |_, _, _, id, out| {
            *out = if active[id] { rhs[id] - *out } else { 0.0 };
        });
    }

    /// Dot product over active owned cells.
    pub fn dot(&self, x: &[f64], y: &[f64]) -> f64 {
        let active = &self.active;
        par_sum(&self.block, self.block.n, |_, _, _, id| if active[id] { x[id] * y[id] } else { 0.0 })
    }

    /// Max-norm over active owned cells.
    pub fn max_abs(&self, x: &[f64]) -> f64 {
        let active = &self.active;
        crate::loops::par_max(&self.block, self.block.n, |_, _, _, id| if active[id] { x[id].abs() } else { 0.0 })
    }

    /// Subtract the mean over active cells (the null space of a pure-Neumann operator).
    pub fn remove_mean(&self, x: &mut [f64]) {
        let active = &self.active;
        let b = &self.block;
        let count = par_sum(b, b.n, |_, _, _, id| active[id] as u8 as f64);
        if count == 0.0 {
            return;
        }
        let mean = par_sum(b, b.n, |_, _, _, id| if active[id] { x[id] } else { 0.0 }) / count;
        par_for_each(b, b.n, x, |_, _, _, id, out| {
            if active[id] {
                *out -= mean;
            }
        });
    }
}
