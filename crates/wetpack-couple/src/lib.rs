//! Grain-fluid coupling for Wetpack (paper steps 4-6, eq. 13-16). This crate grows with the
//! fictitious-domain method; today it holds grain tracking: the solid fraction lambda of each
//! cell ([`solid_fraction`]).

pub mod solid_fraction;

pub use solid_fraction::{solid_fraction, SolidFractionScratch};
