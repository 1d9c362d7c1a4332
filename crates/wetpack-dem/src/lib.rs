//! Grains for Wetpack: the discrete element method of the paper's eq. (1)-(2),
//!
//! ```text
//! m_i dv_i/dt = sum_j F_ij + F_i^fluid + m_i g,        I_i dw_i/dt = sum_j T_ij + T_i^fluid,
//! ```
//!
//! with Hertz normal and Mindlin tangential contacts capped by Coulomb friction
//! ([`contact::hertz_mindlin`]), plane and cylindrical walls ([`walls`]), a cell-list Verlet
//! neighbour search ([`neighbour`]) and velocity-Verlet integration ([`system::DemSystem`]).
//!
//! Grains are spheres (3D) or disks: vertical cylinders spanning a Hele-Shaw gap, which move in
//! the x-y plane and spin about z. Disk-disk and disk-wall contacts use the Hertz law with the
//! in-plane radii, as 2D DEM codes do.

pub mod contact;
pub mod diagnostics;
pub mod grains;
pub mod material;
pub mod neighbour;
pub mod pack;
pub mod plate;
pub mod rng;
pub mod system;
pub mod timestep;
pub mod vec3;
pub mod verification;
pub mod walls;

pub use contact::ContactOptions;
pub use grains::{Grains, Shape};
pub use material::{Material, PairProps};
pub use plate::PlateFriction;
pub use system::{DemParams, DemSystem};
pub use walls::Wall;

/// Errors from building grain systems.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum DemError {
    /// A material property is outside its physical range.
    #[error("material {name}: {key} = {value} is not allowed; {allowed}")]
    BadMaterial {
        /// Material name.
        name: String,
        /// Property name.
        key: &'static str,
        /// Value given.
        value: f64,
        /// What is allowed.
        allowed: &'static str,
    },
    /// A grain has a non-positive radius or density, or a non-finite position.
    #[error("grain {index}: {what}")]
    BadGrain {
        /// Index of the grain.
        index: usize,
        /// What is wrong.
        what: String,
    },
    /// A pack builder could not place the grains asked for.
    #[error("pack: {0}")]
    Pack(String),
}
