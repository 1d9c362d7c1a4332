//! Builders that turn a case into physics objects.

pub mod flow;
pub mod grain_csv;
pub mod grains;
pub mod phase;
