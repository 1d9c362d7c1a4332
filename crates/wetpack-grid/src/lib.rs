//! Uniform Cartesian grid for Wetpack.
//!
//! The domain is a box of `nx x ny x nz` cubic cells of edge `h`; `nz = 1` is a 2D problem.
//! Every field is stored on a [`Block`] of the global grid: the cells the block owns plus a
//! ghost layer (two cells wide by default, as the VOF and height-function stencils need),
//! and the block's offset in the global grid. A single-process run has one block that is the
//! whole grid; a domain-decomposed run gives each process one block, with ghost filling and
//! global reductions going through [`comm::Communicator`].
//!
//! Cell fields are flat `Vec<f64>` indexed by [`Block::idx`]. Face fields use the same layout:
//! the x-face value stored at cell `(i, j, k)` is the face between cells `(i-1, j, k)` and
//! `(i, j, k)` (the low-x face of the cell), and likewise in y and z (MAC staggering).

pub mod block;
pub mod boundary;
pub mod comm;
pub mod field;
pub mod geometry;
pub mod mask;

pub use block::{Axis, Block};
pub use boundary::{BoundaryKind, Face, FaceBoundaries};
pub use comm::{Communicator, SingleProcess};
pub use field::{CellField, FaceField};
pub use mask::CellMask;

/// Errors raised when a grid is described with impossible numbers.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum GridError {
    /// A cell count was zero.
    #[error("cell count along {axis} is {value}; it must be at least 1")]
    ZeroCells {
        /// Axis name (x, y or z).
        axis: char,
        /// The count given.
        value: usize,
    },
    /// The cells are not cubes: the box size divided by the cell counts differs between axes.
    #[error("cells are not cubic: spacing {hx:e} (x), {hy:e} (y), {hz:e} (z) m differ by more than 1e-6 relative")]
    NonCubic {
        /// Spacing along x.
        hx: f64,
        /// Spacing along y.
        hy: f64,
        /// Spacing along z.
        hz: f64,
    },
    /// A length was not positive and finite.
    #[error("box length along {axis} is {value}; it must be positive and finite")]
    BadLength {
        /// Axis name.
        axis: char,
        /// The length given.
        value: f64,
    },
}
