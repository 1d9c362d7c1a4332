//! Surface tension (paper eq. 8-10): the curvature cascade ([`curvature`]: height functions
//! [`heights`], neighbour means, parabola fits [`fit`]) and the balanced-force face
//! acceleration ([`force`]).

pub mod curvature;
pub mod fit;
pub mod force;
pub mod heights;
