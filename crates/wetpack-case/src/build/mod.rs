//! Builders: the physics objects a case describes.

pub mod coupled;
pub mod flow;
pub mod grain_csv;
pub mod grains;
pub mod phase;
