//! The pressure Poisson equation `div(beta grad phi) = b` (beta = dt / rho on faces), written as
//! the symmetric positive (semi-)definite system
//!
//! ```text
//! (M x)_c = diag_c x_c - sum_a [ c_a(c) x(c - e_a) + c_a(c + e_a) x(c + e_a) ],
//! diag_c  = sum_a [ c_a(c) + c_a(c + e_a) + d_a(c) ],
//! ```
//! where `c_a` is beta / h^2 on the low face of each cell (zero across walls) and `d_a` collects
//! Dirichlet faces (outlets). It is solved by conjugate gradients ([`pcg`]) preconditioned with
//! one geometric multigrid V-cycle ([`multigrid`]); with no Dirichlet face the constant is
//! removed from the residual and the solution.

pub mod level;
pub mod multigrid;
pub mod pcg;

pub use level::Level;
pub use pcg::Poisson;

/// What a linear solve did.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct SolveStats {
    /// Iterations taken.
    pub iterations: usize,
    /// Residual max-norm before the first iteration.
    pub initial_residual: f64,
    /// Residual max-norm at the end.
    pub final_residual: f64,
    /// True when the tolerance was met.
    pub converged: bool,
}

impl SolveStats {
    /// Mean residual reduction factor per iteration (1 when no iteration ran).
    pub fn reduction_per_iteration(&self) -> f64 {
        if self.iterations == 0 || self.initial_residual == 0.0 {
            return 1.0;
        }
        (self.final_residual / self.initial_residual).powf(1.0 / self.iterations as f64)
    }
}
