//! Surface tension (paper eq. 8-10). So far: curvature from height functions ([`heights`]).

pub mod heights;
