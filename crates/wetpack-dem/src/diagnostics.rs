//! Per-grain diagnostics and their means over the pack (written to series.csv).

use crate::grains::Grains;
use crate::vec3::{norm, sub};

/// Means over all grains.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct PackMeans {
    /// Mean speed |v|, m/s.
    pub speed: f64,
    /// Mean over grains of the sum of normal contact force magnitudes on the grain, N.
    pub normal_contact_force: f64,
    /// Mean dislocation |x - x_start|, m.
    pub dislocation: f64,
    /// Largest dislocation, m.
    pub max_dislocation: f64,
    /// Mean magnitude of the external (fluid) force, N.
    pub external_force: f64,
}

/// Compute the means (zero for an empty pack).
pub fn pack_means(g: &Grains) -> PackMeans {
    let n = g.len();
    if n == 0 {
        return PackMeans::default();
    }
    let mut m = PackMeans::default();
    for i in 0..n {
        m.speed += norm(g.vel[i]);
        m.normal_contact_force += g.normal_force_sum[i];
        let d = norm(sub(g.pos[i], g.start_pos[i]));
        m.dislocation += d;
        m.max_dislocation = m.max_dislocation.max(d);
        m.external_force += norm(g.ext_force[i]);
    }
    let inv = 1.0 / n as f64;
    m.speed *= inv;
    m.normal_contact_force *= inv;
    m.dislocation *= inv;
    m.external_force *= inv;
    m
}
