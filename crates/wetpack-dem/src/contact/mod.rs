//! Contact laws between two grains or a grain and a wall.

pub mod batch;
pub mod hertz_mindlin;

pub use batch::{ContactBatch, LANES};
pub use hertz_mindlin::{hertz_mindlin, ContactForce, ContactGeometry};

/// Switches of the contact law.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct ContactOptions {
    /// Clamp the normal force at zero so that damping never pulls grains together. Off by
    /// default, as in LIGGGHTS: with the clamp the measured restitution exceeds the input e
    /// (0.25 for e = 0.1), without it the damping law reproduces e exactly.
    pub limit_attraction: bool,
    /// Apply the constant directional rolling-resistance torque.
    pub rolling_resistance: bool,
}
