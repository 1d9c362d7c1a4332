//! Exact solutions that the verification cases are measured against.

pub mod complex;
pub mod faddeeva;
pub mod finger;
pub mod plate_wave;
pub mod prosperetti;
