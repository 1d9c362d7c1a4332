//! Global reductions. Every sum, maximum or mean over the domain goes through a
//! [`Communicator`], so that a domain-decomposed implementation can be added without touching
//! the kernels. [`SingleProcess`] is the one-block implementation.

/// Global reductions across all blocks of a run.
pub trait Communicator: Send + Sync {
    /// Sum of `x` over all blocks.
    fn sum(&self, x: f64) -> f64;
    /// Maximum of `x` over all blocks.
    fn max(&self, x: f64) -> f64;
    /// Minimum of `x` over all blocks.
    fn min(&self, x: f64) -> f64 {
        -self.max(-x)
    }
    /// This process's rank (0 for a single process).
    fn rank(&self) -> usize;
    /// Number of processes.
    fn size(&self) -> usize;
}

/// The communicator of a run on one process: reductions are the identity.
#[derive(Debug, Clone, Copy, Default, serde::Serialize, serde::Deserialize)]
pub struct SingleProcess;

impl Communicator for SingleProcess {
    fn sum(&self, x: f64) -> f64 {
        x
    }
    fn max(&self, x: f64) -> f64 {
        x
    }
    fn rank(&self) -> usize {
        0
    }
    fn size(&self) -> usize {
        1
    }
}
