//! Case files, builders, metrics and outputs for Wetpack: the only crate besides the binary
//! that touches the outside world.
//!
//! A case is a TOML file ([`schema::Case`], documented key by key in `docs/case-reference.md`)
//! that [`load::load_case`] reads, overrides and validates; [`run::run_case`] builds the physics
//! from it, advances it and writes the run folder of DESIGN section 3.

pub mod build;
pub mod checkpoint;
pub mod error;
pub mod faults;
pub mod fracture;
pub mod load;
pub mod memory;
pub mod model;
pub mod output;
pub mod pattern;
pub mod run;
pub mod schema;
pub mod study;
pub mod summary;
pub mod validate;

pub use error::CaseError;
pub use load::{load_case, LoadedCase};
