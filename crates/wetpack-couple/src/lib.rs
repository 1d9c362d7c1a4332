//! Grain-fluid coupling for Wetpack: the fictitious-domain method of the paper's section II.D
//! (steps 4-6, eq. 13-16), step by step in docs/method.md.
//!
//! Grain tracking finds the cells and faces each grain covers ([`cover`], [`fraction`]); the
//! fluid there is forced to the grains' rigid motion and projected again ([`forcing`]); the
//! momentum the forcing exchanged, with the covered fluid's inertia and the displaced weight,
//! is the fluid's force and torque on each grain ([`force`]), with the pressure inside the grains
//! kept as the fluid around them continues it ([`held_pressure`]); [`system::CoupledSystem`] puts
//! the DEM sub-steps, the flow step and these together. In two-phase flow the colour inside
//! the grains carries each grain's contact angle ([`wetting`]).

pub mod cover;
pub mod force;
pub mod forcing;
pub mod fraction;
pub mod held_pressure;
pub mod solid_fraction;
pub mod system;
pub mod verification;
pub mod wetting;

pub use solid_fraction::{solid_fraction, SolidFractionScratch};
pub use system::{CoupledStats, CoupledSystem, CouplingParams, Mobility};
