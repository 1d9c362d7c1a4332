//! One grid level of the Poisson operator: active cells, face and Dirichlet coefficients, and
//! the stencil kernels (apply, red-black Gauss-Seidel sweep) over them.

use crate::halo;
use crate::loops::{dot, par_for_each, par_rows_sum, par_sum};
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
    /// Dirichlet coefficient of each cell along each axis; empty along an axis without one
    /// (all zero there: most axes of most grids carry no outlet), see [`Level::dirichlet_mut`].
    pub d: [Vec<f64>; 3],
    /// 1 / diagonal on active cells with a positive diagonal, 0 elsewhere (the sweep's
    /// multiplier: no division in the smoother).
    pub inv_diag: Vec<f64>,
    /// Axes with neighbours (more than one cell and a ghost layer).
    pub axes: Vec<usize>,
    /// Work vectors of coarse levels: solution and right-hand side.
    pub x: Vec<f64>,
    /// Right-hand side.
    pub b: Vec<f64>,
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
            d: Default::default(),
            inv_diag: vec![0.0; len],
            axes,
            x: vec![0.0; len],
            b: vec![0.0; len],
            block,
        }
    }

    /// The Dirichlet coefficients along axis `a`, allocated (zero) on the first call.
    pub fn dirichlet_mut(&mut self, a: usize) -> &mut [f64] {
        if self.d[a].is_empty() {
            self.d[a].resize(self.block.len(), 0.0);
        }
        &mut self.d[a]
    }

    /// The diagonal of one row times `xc` into `out` (`xc = x[st..st + n]`; None: the
    /// diagonal itself), inactive cells left unmasked (callers mask them). The diagonal is
    /// `sum_a d_a + sum_a (c_a,lo + c_a,hi)`, its terms in that order, one pass per term: the
    /// first assigned (`0 + t` is `t` for these non-negative terms), the last added and
    /// multiplied by x in the same pass. It is formed where it is used, never stored: the
    /// coefficients it reads are those the off-diagonal part reads next.
    #[inline(always)]
    fn diag_times(&self, xc: Option<&[f64]>, st: usize, out: &mut [f64]) {
        let s = self.block.stride();
        let n = out.len();
        let ds = self.d.iter().filter(|da| !da.is_empty());
        let terms = ds.clone().count() + self.axes.len();
        if terms == 0 {
            out.iter_mut().for_each(|v| *v = 0.0);
            if let Some(xc) = xc {
                for i in 0..n {
                    out[i] *= xc[i];
                }
            }
            return;
        }
        let mut k = 0;
        for da in ds {
            let da = &da[st..st + n];
            diag_pass(out, xc.filter(|_| k + 1 == terms), k == 0, |i| da[i]);
            k += 1;
        }
        for &a in &self.axes {
            let (lo, hi) = (&self.c[a][st..st + n], &self.c[a][st + s[a]..st + s[a] + n]);
            diag_pass(out, xc.filter(|_| k + 1 == terms), k == 0, |i| lo[i] + hi[i]);
            k += 1;
        }
    }

    /// Recompute 1/diag from `c` and `d` ([`Level::diag_times`]), in one pass over whole rows.
    pub fn update_diag(&mut self) {
        let mut inv = std::mem::take(&mut self.inv_diag);
        par_rows_sum(&self.block, self.block.n, &mut inv, |st, iv| {
            self.diag_times(None, st, iv);
            let active = &self.active[st..st + iv.len()];
            for (v, &on) in iv.iter_mut().zip(active) {
                *v = if on && *v > 0.0 { 1.0 / *v } else { 0.0 };
            }
            0.0
        });
        self.inv_diag = inv;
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
        let (xc, act) = (&x[st..st + n], &self.active[st..st + n]);
        self.diag_times(Some(xc), st, out);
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
    ///
    /// Without periodic axes the two colours are fused into one pass over the grid: the
    /// lines (planes in 3D, rows in 2D) are taken in order, and after the first colour of line
    /// L the second colour of line L - 1 is updated, whose neighbours of the first colour are
    /// then all new. Each array is read once from memory instead of twice, and every cell sees
    /// exactly the values of the two-pass sweep, so the result is the same to the bit. In
    /// parallel each task takes a run of lines and leaves the second colour of its first and
    /// last line, which read the neighbouring runs, to a second short pass. With a periodic
    /// axis the ghost copies must be refilled between the colours, and the sweep makes two
    /// passes.
    pub fn sweep(&self, x: &mut [f64], rhs: &[f64], colours: [usize; 2]) {
        assert!(rhs.len() >= self.inv_diag.len() && x.len() >= self.inv_diag.len());
        if self.periodic.iter().zip(self.block.ghost).any(|(&p, g)| p && g > 0) {
            self.sweep_by_colour(x, rhs, colours);
        } else {
            self.sweep_fused(x, rhs, colours);
        }
    }

    /// The two-pass sweep: each colour over the whole grid, the periodic ghosts filled first.
    /// It leaves the ghosts of the second colour as they were before its pass; a caller that
    /// reads across periodic faces next ([`Level::residual`]) fills them first.
    fn sweep_by_colour(&self, x: &mut [f64], rhs: &[f64], colours: [usize; 2]) {
        let b = &self.block;
        let rows = b.n[1] * b.n[2];
        for colour in colours {
            self.halo(x);
            let (xp, rp) = (SweepPtr(x.as_mut_ptr()), ConstPtr(rhs.as_ptr()));
            // SAFETY: cells of one colour are never neighbours (periodic neighbours are read
            // from the ghost copies made above), so each row's task alone writes its cells and
            // reads only cells no task writes in this colour; the lengths are asserted in
            // `sweep`.
            let row = |r: usize| unsafe { self.relax_row(xp, rp, r, colour) };
            if b.cells() < crate::loops::SERIAL_BELOW {
                (0..rows).for_each(row);
            } else {
                use rayon::prelude::*;
                (0..rows)
                    .into_par_iter()
                    .with_min_len((rows / (4 * rayon::current_num_threads())).max(1))
                    .for_each(row);
            }
        }
    }

    /// The fused sweep of [`Level::sweep`] (no periodic axis).
    fn sweep_fused(&self, x: &mut [f64], rhs: &[f64], colours: [usize; 2]) {
        let b = &self.block;
        let rows = b.n[1] * b.n[2];
        // A line is a plane of rows in 3D, one row in 2D.
        let per_line = if b.n[2] > 1 { b.n[1] } else { 1 };
        let lines = rows / per_line;
        let (xp, rp) = (SweepPtr(x.as_mut_ptr()), ConstPtr(rhs.as_ptr()));
        let [first, second] = colours;
        // SAFETY (both closures): a cell of one colour reads only its neighbours, all of the
        // other colour, and itself. In `run`, the first colour of lines a..z reads the second
        // colour of lines a-1..=z, which no task writes in this pass (the second colour is
        // written only on lines a+1..=z-2 of each run, after their neighbours' first colour),
        // and the second colour of a line reads the first colour of lines of its own run. In
        // `edges`, only the second colour is written, reading only the first, which no task
        // writes then. Every index lies inside the padded block (lengths asserted in `sweep`).
        let line = |l: usize, colour: usize| {
            for r in l * per_line..(l + 1) * per_line {
                unsafe { self.relax_row(xp, rp, r, colour) };
            }
        };
        let run = |(a, z): (usize, usize)| {
            for l in a..z {
                line(l, first);
                if l >= a + 2 {
                    line(l - 1, second);
                }
            }
        };
        let edges = |(a, z): (usize, usize)| {
            line(a, second);
            if z - 1 > a {
                line(z - 1, second);
            }
        };
        let tasks = if b.cells() < crate::loops::SERIAL_BELOW {
            1
        } else {
            (4 * rayon::current_num_threads()).min(lines / 4).max(1)
        };
        let span = |t: usize| (t * lines / tasks, (t + 1) * lines / tasks);
        if tasks == 1 {
            run(span(0));
            edges(span(0));
        } else {
            use rayon::prelude::*;
            (0..tasks).into_par_iter().map(span).for_each(run);
            (0..tasks).into_par_iter().map(span).for_each(edges);
        }
    }

    /// Update the cells of `colour` on row `r` (`r = j + k n_y`) of `x` for `M x = rhs`:
    /// `x_c = (rhs_c + sum over the axes of both neighbours c_a x_nb) / diag_c`.
    ///
    /// # Safety
    /// `x` and `rhs` point to vectors at least as long as the level's; while this runs, no
    /// other thread writes the row's cells of this colour or their face neighbours, nor reads
    /// the row's cells of this colour.
    #[inline(always)]
    unsafe fn relax_row(&self, x: SweepPtr, rhs: ConstPtr, r: usize, colour: usize) {
        let b = &self.block;
        let s = b.stride();
        let parity0 = b.offset.iter().sum::<usize>();
        // Raw pointers held in locals: the stores through `x` cannot then be taken to alias
        // the vectors' own pointers, so nothing is reloaded per cell.
        let cp = [self.c[0].as_ptr(), self.c[1].as_ptr(), self.c[2].as_ptr()];
        let (inv_diag, rhs_p, x) = (self.inv_diag.as_ptr(), rhs.0, x.0);
        let axes = &self.axes;
        let j = (r % b.n[1]) as isize;
        let k = (r / b.n[1]) as isize;
        let start = ((j + k) as usize + parity0 + colour) % 2;
        let base = b.idx(0, j, k);
        let end = base + b.n[0];
        // SAFETY: every index is a cell of the row or its face neighbour, inside the padded
        // block that all fields cover (the caller's contract).
        unsafe {
            // One cell: rhs + sum over the listed axes of both neighbours, times 1/diag.
            // (`$s`, `$c`: stride and coefficient pointer of each axis, held in locals.)
            macro_rules! update {
                ($id:expr, $(($s:expr, $c:expr)),+) => {{
                    let id = $id;
                    let inv = *inv_diag.add(id);
                    if inv != 0.0 {
                        let mut v = *rhs_p.add(id);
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
                    let (s0, c0, s1, c1) = (s[a0], cp[a0], s[a1], cp[a1]);
                    while id < end {
                        update!(id, (s0, c0), (s1, c1));
                        id += 2;
                    }
                }
                [a0, a1, a2] => {
                    let (s0, c0, s1, c1, s2, c2) = (s[a0], cp[a0], s[a1], cp[a1], s[a2], cp[a2]);
                    while id < end {
                        update!(id, (s0, c0), (s1, c1), (s2, c2));
                        id += 2;
                    }
                }
                _ => {
                    while id < end {
                        let inv = *inv_diag.add(id);
                        if inv != 0.0 {
                            let mut v = *rhs_p.add(id);
                            for &a in axes {
                                let (sa, ca) = (s[a], cp[a]);
                                v += *ca.add(id) * *x.add(id - sa) + *ca.add(id + sa) * *x.add(id + sa);
                            }
                            *x.add(id) = v * inv;
                        }
                        id += 2;
                    }
                }
            }
        }
    }

    /// r = rhs - M x.
    pub fn residual(&self, x: &[f64], rhs: &[f64], r: &mut [f64]) {
        let b = &self.block;
        par_rows_sum(b, b.n, r, |st, out| {
            self.residual_row(x, rhs, st, out);
            0.0
        });
    }

    /// One row of [`Level::residual`]: `out = (rhs - M x)[st..st + n]` on active cells, 0
    /// elsewhere.
    #[inline(always)]
    pub fn residual_row(&self, x: &[f64], rhs: &[f64], st: usize, out: &mut [f64]) {
        self.apply_row(x, st, out);
        let n = out.len();
        let (f, act) = (&rhs[st..st + n], &self.active[st..st + n]);
        for i in 0..n {
            out[i] = if act[i] { f[i] - out[i] } else { 0.0 };
        }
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

/// One term `t` of a row's diagonal into `out` ([`Level::diag_times`]): assigned when `first`,
/// added otherwise, and the sum multiplied by `times` when given (the last term).
#[inline(always)]
fn diag_pass(out: &mut [f64], times: Option<&[f64]>, first: bool, t: impl Fn(usize) -> f64) {
    let n = out.len();
    match (first, times) {
        (true, Some(xc)) => {
            let xc = &xc[..n];
            for i in 0..n {
                out[i] = t(i) * xc[i];
            }
        }
        (true, None) => {
            for i in 0..n {
                out[i] = t(i);
            }
        }
        (false, Some(xc)) => {
            let xc = &xc[..n];
            for i in 0..n {
                out[i] = (out[i] + t(i)) * xc[i];
            }
        }
        (false, None) => {
            for i in 0..n {
                out[i] += t(i);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A level on `n` cells with varied coefficients, a few inactive cells and Dirichlet
    /// faces on the low x side, and a varied right-hand side and start.
    fn varied(n: [usize; 3]) -> (Level, Vec<f64>, Vec<f64>) {
        let block = Block::single(n.map(|v| v as f64), n, [0.0; 3]).expect("grid");
        let mut lv = Level::new(block.clone(), [false; 3]);
        let wave =
            |i: isize, j: isize, k: isize, a: f64| 1.0 + 0.5 * (a * i as f64 + 1.3 * j as f64 + 0.7 * k as f64).sin();
        for (i, j, k) in block.owned() {
            let id = block.idx(i, j, k);
            lv.active[id] = (i + 2 * j + 3 * k) % 17 != 5;
            for a in 0..3 {
                let low = [i, j, k][a];
                if low > 0 && block.n[a] > 1 {
                    lv.c[a][id] = wave(i, j, k, 0.9 + a as f64);
                }
            }
            if i == 0 {
                lv.dirichlet_mut(0)[id] = 2.0 * wave(i, j, k, 0.4);
            }
        }
        for (i, j, k) in block.owned() {
            let id = block.idx(i, j, k);
            if !lv.active[id] {
                for a in 0..3 {
                    lv.c[a][id] = 0.0;
                    let mut up = [i, j, k];
                    up[a] += 1;
                    if up[a] < block.n[a] as isize {
                        lv.c[a][block.idx(up[0], up[1], up[2])] = 0.0;
                    }
                }
            }
        }
        lv.update_diag();
        let mut rhs = vec![0.0; block.len()];
        let mut x = vec![0.0; block.len()];
        for (i, j, k) in block.owned() {
            let id = block.idx(i, j, k);
            rhs[id] = wave(i, j, k, 2.1) - 1.0;
            x[id] = wave(i, j, k, 0.3);
        }
        (lv, rhs, x)
    }

    #[test]
    fn the_fused_sweep_gives_the_two_pass_result_to_the_bit() {
        // Serial and parallel (above SERIAL_BELOW), 2D and 3D, both colour orders.
        for n in [[24, 20, 1], [16, 12, 10], [210, 190, 1], [40, 36, 30]] {
            for threads in [1, 2, 3] {
                let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("pool");
                pool.install(|| {
                    let (lv, rhs, x0) = varied(n);
                    for colours in [[0, 1], [1, 0]] {
                        let (mut fused, mut two_pass) = (x0.clone(), x0.clone());
                        for _ in 0..3 {
                            lv.sweep_fused(&mut fused, &rhs, colours);
                            lv.sweep_by_colour(&mut two_pass, &rhs, colours);
                        }
                        assert!(fused != x0, "the sweep changed nothing on {n:?}");
                        let same = fused.iter().zip(&two_pass).all(|(a, b)| a.to_bits() == b.to_bits());
                        assert!(same, "fused and two-pass sweeps differ on {n:?}, {threads} threads, {colours:?}");
                    }
                });
            }
        }
    }
}
