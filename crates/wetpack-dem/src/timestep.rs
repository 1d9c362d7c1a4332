//! Time-step estimates for the grains.
//!
//! Rayleigh time: `t_R = pi R sqrt(rho / G) / (0.1631 nu + 0.8766)`; a stable, accurate DEM step
//! is at most 20 % of the smallest t_R. Hertz contact duration for an impact at relative speed v:
//! `t_c = 2.868 (m*^2 / (R* E*^2 v))^(1/5)`.

use crate::material::Material;
use crate::system::DemSystem;

/// Rayleigh time of a grain of radius `r` and density `rho` made of `m`, s.
pub fn rayleigh_time(m: &Material, r: f64, rho: f64) -> f64 {
    std::f64::consts::PI * r * (rho / m.shear_modulus()).sqrt() / (0.1631 * m.poisson + 0.8766)
}

/// Hertz contact duration for effective mass, radius, modulus and impact speed, s.
pub fn hertz_contact_time(m_star: f64, r_star: f64, e_star: f64, speed: f64) -> f64 {
    2.868 * (m_star * m_star / (r_star * e_star * e_star * speed)).powf(0.2)
}

/// Time-step estimates of a grain system.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DemTimeStep {
    /// Smallest Rayleigh time over all grains, s.
    pub rayleigh: f64,
    /// Recommended step: 20 % of the Rayleigh time, s.
    pub recommended: f64,
    /// Shortest Hertz contact time of two of the smallest grains meeting at `speed`, s.
    pub hertz: f64,
    /// Impact speed the Hertz estimate used, m/s.
    pub speed: f64,
}

impl DemTimeStep {
    /// Estimates for `sys`, with Hertz contacts at relative speed `speed`.
    pub fn of(sys: &DemSystem, speed: f64) -> Option<Self> {
        let g = &sys.grains;
        if g.is_empty() {
            return None;
        }
        let mut rayleigh = f64::MAX;
        let mut hertz = f64::MAX;
        for i in 0..g.len() {
            let m = &sys.materials[g.material[i]];
            rayleigh = rayleigh.min(rayleigh_time(m, g.radius[i], g.density[i]));
            let p = sys.pair_props(g.material[i], g.material[i]);
            hertz = hertz.min(hertz_contact_time(0.5 * g.mass[i], 0.5 * g.radius[i], p.e_star, speed.max(1e-12)));
        }
        Some(DemTimeStep { rayleigh, recommended: 0.2 * rayleigh, hertz, speed })
    }

    /// True when `dt` exceeds 20 % of the Rayleigh time.
    pub fn too_large(&self, dt: f64) -> bool {
        dt > self.recommended
    }
}
