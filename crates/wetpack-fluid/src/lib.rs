//! Incompressible flow for Wetpack: the Navier-Stokes part of the paper's eq. (3)-(4),
//!
//! ```text
//! rho (du/dt + u . grad u) = -grad p + div(mu (grad u + grad u^T)) + rho g + f,   div u = 0,
//! ```
//!
//! on a staggered (MAC) grid of cubic cells ([`domain::FlowDomain`]), advanced by a projection
//! method ([`solver::FlowSolver`]): a momentum predictor with bounded second-order advection
//! (Adams-Bashforth 2 in time, [`advect`]) and implicit viscosity (theta scheme, [`viscous`]),
//! then a variable-coefficient pressure Poisson equation solved by conjugate gradients
//! preconditioned with a geometric multigrid V-cycle ([`poisson`]).
//!
//! Velocities live on faces (`u[a][idx]` is the low-`a` face of cell `idx`), pressure at cell
//! centres. `nz = 1` is 2D. All kernels are plain functions over slices, parallel over grid rows.

pub mod advect;
pub mod boundary;
pub mod dense;
pub mod diagnostics;
pub mod domain;
pub mod gap;
pub mod halo;
pub mod layers;
pub mod loops;
pub mod poisson;
pub mod projection;
pub mod solver;
pub mod tension;
pub mod timestep;
pub mod verification;
pub mod viscous;
pub mod vof;

pub use domain::{FaceKind, FlowDomain, InletShape, InletSpec};
pub use poisson::SolveStats;
pub use solver::{FlowParams, FlowSolver, StepStats};

/// Errors from setting up a flow problem.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum FluidError {
    /// An inlet patch covers no boundary face of the fluid.
    #[error("inlet {index} on {face} covers no open boundary face; enlarge it or move it onto the fluid")]
    EmptyInlet {
        /// Index of the inlet.
        index: usize,
        /// Face name.
        face: &'static str,
    },
    /// Fluid is injected but can leave nowhere.
    #[error("inlets inject {flow_rate:e} m3/s but the domain has no outlet; add an outlet face or rim")]
    NoOutlet {
        /// Total flow rate.
        flow_rate: f64,
    },
    /// A periodic face is paired with a non-periodic one.
    #[error("axis {axis} is periodic on one face only")]
    HalfPeriodic {
        /// Axis name.
        axis: char,
    },
    /// The gap-averaged model was asked for on a grid with more than one cell across the gap.
    #[error("the gap-averaged model needs one cell in z, the grid has {cells_z}")]
    GapNeeds2d {
        /// Cells in z.
        cells_z: usize,
    },
    /// A resolved gap was asked for on a grid with one cell in z.
    #[error("a resolved gap needs at least two cells in z")]
    ResolvedGapNeeds3d,
    /// A resolved gap was asked for without no-slip walls at both z faces.
    #[error("a resolved gap needs no-slip walls at z_min and z_max")]
    ResolvedGapNeedsWalls,
    /// The plate spacing is not a positive length.
    #[error("gap thickness {thickness} is not a positive length in metres")]
    BadGap {
        /// The thickness given.
        thickness: f64,
    },
}
