//! Builders that turn a case into physics objects.

pub mod grain_csv;
pub mod flow;
pub mod grains;
