//! One grid level of the Poisson operator: active cells, face and Dirichlet coefficients, and
//! the stencil kernels (apply, red-black Gauss-Seidel sweep) over them.

use crate::halo;
use crate::loops::{dot, par_for_each, par_rows2, par_rows_sum, par_sum};
use wetpack_grid::Block;

/// A raw pointer shared by the tasks of one colour sweep.
#[derive(Clone, Copy)]
struct SweepPtr(*mut f64);
unsafe impl Send for SweepPtr {}
unsafe impl Sync for SweepPtr {}

/// A read-only raw pointer shared by the tasks of one colour sweep.
#[derive(Clone, Copy)]
struct ConstPtr(*const f64);
unsafe impl Send for ConstPtr {}
unsafe impl Sync for ConstPtr {}

/// Operator on one level.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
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
    /// 1 / diagonal on active cells with a positive diagonal, 0 elsewhere (the sweep's
    /// multiplier: no division in the smoother).
    pub inv_diag: Vec<f64>,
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
            inv_diag: vec![0.0; len],
            axes,
            x: vec![0.0; len],
            b: vec![0.0; len],
            r: vec![0.0; len],
            block,
        }
    }

    /// Recompute the diagonal from `c` and `d`, and 1/diag, in one pass over whole rows.
    pub fn update_diag(&mut self) {
        let b = &self.block;
        let s = b.stride();
        let (c, d, active, axes) = (&self.c, &self.d, &self.active, &self.axes);
        let inv = &mut self.inv_diag;
        par_rows2(b, b.n, &mut self.diag, inv, |st, dg, iv| {
            let n = dg.len();
            for i in 0..n {
                dg[i] = d[0][st + i] + d[1][st + i] + d[2][st + i];
            }
            for &a in axes {
                let (lo, hi) = (&c[a][st..st + n], &c[a][st + s[a]..st + s[a] + n]);
                for i in 0..n {
                    dg[i] += lo[i] + hi[i];
                }
            }
            for i in 0..n {
                let on = active[st + i];
                dg[i] = if on { dg[i] } else { 0.0 };
                iv[i] = if on && dg[i] > 0.0 { 1.0 / dg[i] } else { 0.0 };
            }
            (0.0, 0.0)
        });
    }

    /// y = M x on the owned cells (x's periodic ghosts must be filled).
    pub fn apply(&self, x: &[f64], y: &mut [f64]) {
        self.apply_dot(x, y);
    }

    /// One row of y = M x: `out = y[st..st + n]`, each axis added in its own pass over the
    /// row (the row stays in cache, every pass vectorises).
    #[inline(always)]
    fn apply_row(&self, x: &[f64], st: usize, out: &mut [f64]) {
        let s = self.block.stride();
        let n = out.len();
        let (xc, dg, act) = (&x[st..st + n], &self.diag[st..st + n], &self.active[st..st + n]);
        for i in 0..n {
            out[i] = dg[i] * xc[i];
        }
        for &a in &self.axes {
            let sa = s[a];
            let (cl, ch) = (&self.c[a][st..st + n], &self.c[a][st + sa..st + sa + n]);
            let (xl, xh) = (&x[st - sa..st - sa + n], &x[st + sa..st + sa + n]);
            for i in 0..n {
                out[i] -= cl[i] * xl[i] + ch[i] * xh[i];
            }
        }
        for i in 0..n {
            if !act[i] {
                out[i] = 0.0;
            }
        }
    }

    /// y = M x like [`Level::apply`], returning x . y (one pass).
    pub fn apply_dot(&self, x: &[f64], y: &mut [f64]) -> f64 {
        let b = &self.block;
        par_rows_sum(b, b.n, y, |st, out| {
            self.apply_row(x, st, out);
            dot(&x[st..st + out.len()], out)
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
            // Raw pointers held in locals: the stores through `x` cannot then be taken to
            // alias the vectors' own pointers, so nothing is reloaded per cell.
            let cp = [ConstPtr(self.c[0].as_ptr()), ConstPtr(self.c[1].as_ptr()), ConstPtr(self.c[2].as_ptr())];
            let (inv_diag, rhs_p) = (ConstPtr(self.inv_diag.as_ptr()), ConstPtr(rhs.as_ptr()));
            assert!(rhs.len() >= self.inv_diag.len() && x.len() >= self.inv_diag.len());
            let axes = &self.axes;
            let rows = b.n[1] * b.n[2];
            use rayon::prelude::*;
            let row = |r: usize| {
                let (p, cp, inv_diag, rhs_p) = (ptr, cp, inv_diag, rhs_p);
                let j = (r % b.n[1]) as isize;
                let k = (r / b.n[1]) as isize;
                let start = ((j + k) as usize + parity0 + colour) % 2;
                let base = b.idx(0, j, k);
                let end = base + b.n[0];
                // SAFETY: cells of one colour are never neighbours (periodic neighbours are read
                // from ghost copies made before the sweep), so this task alone writes `id` and
                // reads only cells no task writes in this colour; every index is a cell of the
                // row or its face neighbour, inside the padded block that all fields cover
                // (the lengths are asserted above).
                unsafe {
                    let x = p.0;
                    // One cell: rhs + sum over the listed axes of both neighbours, times 1/diag.
                    // (`$s`, `$c`: stride and coefficient pointer of each axis, held in locals.)
                    macro_rules! update {
                        ($id:expr, $(($s:expr, $c:expr)),+) => {{
                            let id = $id;
                            let inv = *inv_diag.0.add(id);
                            if inv != 0.0 {
                                let mut v = *rhs_p.0.add(id);
                                $(
                                    v += *$c.add(id) * *x.add(id - $s) + *$c.add(id + $s) * *x.add(id + $s);
                                )+
                                *x.add(id) = v * inv;
                            }
                        }};
                    }
                    let mut id = base + start;
                    match axes[..] {
                        [a0, a1] => {
                            let (s0, c0, s1, c1) = (s[a0], cp[a0].0, s[a1], cp[a1].0);
                            while id < end {
                                update!(id, (s0, c0), (s1, c1));
                                id += 2;
                            }
                        }
                        [a0, a1, a2] => {
                            let (s0, c0, s1, c1, s2, c2) = (s[a0], cp[a0].0, s[a1], cp[a1].0, s[a2], cp[a2].0);
                            while id < end {
                                update!(id, (s0, c0), (s1, c1), (s2, c2));
                                id += 2;
                            }
                        }
                        _ => {
                            while id < end {
                                let inv = *inv_diag.0.add(id);
                                if inv != 0.0 {
                                    let mut v = *rhs_p.0.add(id);
                                    for &a in axes {
                                        let (sa, ca) = (s[a], cp[a].0);
                                        v += *ca.add(id) * *x.add(id - sa) + *ca.add(id + sa) * *x.add(id + sa);
                                    }
                                    *x.add(id) = v * inv;
                                }
                                id += 2;
                            }
                        }
                    }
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
        let b = &self.block;
        par_rows_sum(b, b.n, r, |st, out| {
            self.apply_row(x, st, out);
            let n = out.len();
            let (f, act) = (&rhs[st..st + n], &self.active[st..st + n]);
            for i in 0..n {
                out[i] = if act[i] { f[i] - out[i] } else { 0.0 };
            }
            0.0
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
