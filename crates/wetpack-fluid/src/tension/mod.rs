//! Surface tension (paper eq. 8-10): curvature from height functions ([`heights`]) and the
//! balanced-force face acceleration ([`force`]).

pub mod force;
pub mod heights;
