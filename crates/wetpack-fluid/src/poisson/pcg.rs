//! Multigrid-preconditioned conjugate gradients for `M x = b`.

use super::level::Level;
use super::multigrid::{coarsen, restrict_operator, v_cycle};
use super::SolveStats;
use crate::loops::{par_for_each, par_for_each2};
use wetpack_grid::Block;

/// The Poisson solver: its level hierarchy and the CG work vectors (no allocation per solve).
///
/// Conjugate gradients keep three vectors besides x and b: the residual r, the direction p
/// and `w`, which holds the preconditioned residual z = V r until p is updated from it and
/// then the product q = M p (z is used up before q is formed).
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Poisson {
    /// Levels, finest first. Callers fill `levels[0]`'s `active`, `c`, `d`, then call
    /// [`Poisson::update`].
    pub levels: Vec<Level>,
    /// Relative tolerance on the residual max-norm.
    pub tol: f64,
    /// Iteration cap.
    pub max_iter: usize,
    /// True when the operator has no Dirichlet part (solution defined up to a constant).
    pub pure_neumann: bool,
    r: Vec<f64>,
    p: Vec<f64>,
    /// z, then q (see the type's doc).
    w: Vec<f64>,
}

impl Poisson {
    /// A solver on `block` whose active cells are `active`.
    pub fn new(block: Block, periodic: [bool; 3], active: &[bool], tol: f64) -> Self {
        let len = block.len();
        let mut fine = Level::new(block, periodic);
        fine.active.copy_from_slice(active);
        let mut levels = vec![fine];
        while levels.len() < 24 {
            match coarsen(levels.last().expect("one level")) {
                Some(c) => levels.push(c),
                None => break,
            }
        }
        // The V-cycle's work vectors live on the coarse levels; the finest level's x and b
        // are the solve's own, and no level keeps its residual: it is formed row by row where
        // it is restricted.
        levels[0].x = Vec::new();
        levels[0].b = Vec::new();
        Poisson {
            levels,
            tol,
            max_iter: 500,
            pure_neumann: true,
            r: vec![0.0; len],
            p: vec![0.0; len],
            w: vec![0.0; len],
        }
    }

    /// Lend the conjugate gradients' work vectors (r, p, w: scratch between solves; every
    /// solve writes them before it reads them) to another solver.
    pub fn lend_work(&mut self) -> [Vec<f64>; 3] {
        [std::mem::take(&mut self.r), std::mem::take(&mut self.p), std::mem::take(&mut self.w)]
    }

    /// Take back what [`Poisson::lend_work`] lent.
    pub fn take_back_work(&mut self, work: [Vec<f64>; 3]) {
        let len = self.levels[0].block.len();
        [self.r, self.p, self.w] = work;
        for v in [&mut self.r, &mut self.p, &mut self.w] {
            if v.len() != len {
                v.resize(len, 0.0);
            }
        }
    }

    /// Rebuild diagonals and coarse operators after the fine coefficients changed.
    pub fn update(&mut self) {
        self.levels[0].update_diag();
        self.pure_neumann = !self.levels[0].d.iter().any(|d| d.iter().any(|&v| v > 0.0));
        for l in 1..self.levels.len() {
            let (f, c) = self.levels.split_at_mut(l);
            restrict_operator(&f[l - 1], &mut c[0]);
        }
    }

    /// z = V r into `w`.
    fn precondition(&mut self) {
        let z = &mut self.w;
        z.iter_mut().for_each(|v| *v = 0.0);
        v_cycle(&mut self.levels, 0, z, &self.r);
        if self.pure_neumann {
            self.levels[0].remove_mean(z);
        }
    }

    /// Solve `M x = b` from the initial guess in `x`. Stops when the residual max-norm is at
    /// most `tol * scale` (`scale` > 0 sets what "small" means, e.g. max|u| / h).
    pub fn solve(&mut self, b: &mut [f64], x: &mut [f64], scale: f64) -> SolveStats {
        let lv = &self.levels[0];
        if self.pure_neumann {
            lv.remove_mean(b);
        }
        lv.halo(x);
        lv.residual(x, b, &mut self.r);
        let r0 = lv.max_abs(&self.r);
        let target = self.tol * scale.max(f64::MIN_POSITIVE);
        let mut stats = SolveStats { iterations: 0, initial_residual: r0, final_residual: r0, converged: r0 <= target };
        if stats.converged {
            return stats;
        }
        self.precondition();
        self.p.copy_from_slice(&self.w);
        let mut rz = self.levels[0].dot(&self.r, &self.w);
        for it in 1..=self.max_iter {
            let lv = &self.levels[0];
            lv.halo(&mut self.p);
            // q = M p into `w` (z is used up).
            let pq = lv.apply_dot(&self.p, &mut self.w);
            if pq <= 0.0 || !pq.is_finite() {
                break;
            }
            let alpha = rz / pq;
            let (p, q) = (&self.p, &self.w);
            let (rmax, _) = par_for_each2(&lv.block, lv.block.n, x, &mut self.r, |id, xi, ri| {
                *xi += alpha * p[id];
                *ri -= alpha * q[id];
                (ri.abs(), 0.0)
            });
            let mut rn = rmax;
            stats.iterations = it;
            if rn <= target {
                // The recursive residual drifts from b - M x by round-off: confirm with the
                // true residual and go on from it when it is still above the target.
                lv.halo(x);
                lv.residual(x, b, &mut self.r);
                rn = lv.max_abs(&self.r);
                if rn <= target {
                    stats.final_residual = rn;
                    stats.converged = true;
                    break;
                }
            }
            stats.final_residual = rn;
            self.precondition();
            let lv = &self.levels[0];
            let rz_new = lv.dot(&self.r, &self.w);
            let beta = rz_new / rz;
            rz = rz_new;
            let z = &self.w;
            par_for_each(&lv.block, lv.block.n, &mut self.p, |_, _, _, id, out| *out = z[id] + beta * *out);
        }
        if self.pure_neumann {
            self.levels[0].remove_mean(x);
        }
        self.levels[0].halo(x);
        stats
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 2D Poisson with a density jump: -div(beta grad x) = b with beta 1 / 1000 across a line,
    /// Dirichlet on the left face.
    fn problem(n: usize, jump: f64) -> Poisson {
        let block = Block::single([1.0, 1.0, 1.0 / n as f64], [n, n, 1], [0.0; 3]).unwrap();
        let active = vec![true; block.len()];
        let mut ps = Poisson::new(block.clone(), [false; 3], &active, 1e-9);
        let h2 = block.h * block.h;
        for (i, j, k) in block.owned() {
            let id = block.idx(i, j, k);
            let beta = |x: f64| if x < 0.5 { 1.0 } else { 1.0 / jump };
            let c = block.centre(i, j, k);
            if i > 0 {
                ps.levels[0].c[0][id] = 2.0 / (1.0 / beta(c[0] - block.h) + 1.0 / beta(c[0])) / h2;
            } else {
                ps.levels[0].dirichlet_mut(0)[id] = 2.0 * beta(c[0]) / h2;
            }
            if j > 0 {
                ps.levels[0].c[1][id] = beta(c[0]) / h2;
            }
        }
        ps.update();
        ps
    }

    #[test]
    fn residual_falls_tenfold_per_iteration_with_density_jump_1000() {
        let mut ps = problem(256, 1000.0);
        let b0 = &ps.levels[0].block;
        let mut b = vec![0.0; b0.len()];
        for (i, j, k) in b0.owned() {
            let c = b0.centre(i, j, k);
            b[b0.idx(i, j, k)] = (3.0 * c[0]).sin() * (2.0 * c[1]).cos() + 1.0;
        }
        let mut x = vec![0.0; b.len()];
        // Tolerance relative to max|b| = 2: 2e-9, well above the round-off floor (~1e-10).
        let st = ps.solve(&mut b, &mut x, 2.0);
        println!("{st:?} reduction per iteration {:.3}", st.reduction_per_iteration());
        assert!(st.converged);
        assert!(st.reduction_per_iteration() <= 0.1, "{st:?}");
        // True residual check.
        let mut r = vec![0.0; b.len()];
        ps.levels[0].residual(&x, &b, &mut r);
        let true_res = ps.levels[0].max_abs(&r);
        assert!(true_res <= 2e-9, "true residual {true_res:e}");
    }

    #[test]
    fn pure_neumann_periodic_is_solved_up_to_a_constant() {
        let n = 48;
        let block = Block::single([1.0, 1.0, 1.0], [n, n, n], [0.0; 3]).unwrap();
        let active = vec![true; block.len()];
        let mut ps = Poisson::new(block.clone(), [true, true, false], &active, 1e-10);
        let h2 = block.h * block.h;
        for (i, j, k) in block.owned() {
            let id = block.idx(i, j, k);
            ps.levels[0].c[0][id] = 1.0 / h2;
            ps.levels[0].c[1][id] = 1.0 / h2;
            if k > 0 {
                ps.levels[0].c[2][id] = 1.0 / h2;
            }
        }
        // Image faces of the periodic axes.
        for (i, j, k) in block.owned() {
            if i == 0 {
                let v = ps.levels[0].c[0][block.idx(0, j, k)];
                ps.levels[0].c[0][block.idx(n as isize, j, k)] = v;
            }
            if j == 0 {
                let v = ps.levels[0].c[1][block.idx(i, 0, k)];
                ps.levels[0].c[1][block.idx(i, n as isize, k)] = v;
            }
        }
        ps.update();
        assert!(ps.pure_neumann);
        let mut b = vec![0.0; block.len()];
        let tau = std::f64::consts::TAU;
        for (i, j, k) in block.owned() {
            let c = block.centre(i, j, k);
            b[block.idx(i, j, k)] = (tau * c[0]).cos() * (tau * c[1]).sin() * (std::f64::consts::PI * c[2]).cos();
        }
        let mut x = vec![0.0; b.len()];
        let st = ps.solve(&mut b, &mut x, 1.0);
        println!("{st:?}");
        assert!(st.converged && st.iterations < 30, "{st:?}");
    }
}
