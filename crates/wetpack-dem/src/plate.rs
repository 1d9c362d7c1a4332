//! Coulomb friction of disks on the plates of a Hele-Shaw cell (docs/method.md, "Plate
//! friction").
//!
//! With gravity normal to the plates, a disk rests on the lower plate (on the upper one if it
//! is lighter than the fluid) with its submerged weight
//!
//! ```text
//! N = m (1 - rho_f / rho_p) |g_z|.
//! ```
//!
//! Sliding, the plate resists with `mu_p N` against the in-plane velocity; spinning, with the
//! torque `2/3 mu_p N R` of a uniform pressure over the face, against the spin. Both are
//! applied implicitly, inside each half kick of the velocity-Verlet step: the kick first gives
//! the trial velocity `v* = v + h F / m` from every other force, then
//!
//! ```text
//! v = 0                              if |v*| <= h mu_p N / m   (stick),
//! v = v* (1 - h mu_p N / (m |v*|))   otherwise                 (slip),
//! ```
//!
//! and likewise for the spin with `h 2/3 mu_p N R / I`. A disk held by less than `mu_p N` stays
//! exactly at rest, with no creep and no stiffness to resolve; a sliding disk decelerates at
//! `mu_p N / m`. Translation and spin are resisted independently (a disk that both slides and
//! spins is resisted a little more than a real one).

use crate::vec3::V3;

/// The plates' friction on disks.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PlateFriction {
    /// Coulomb coefficient mu_p between a disk's face and the plate, >= 0.
    pub coefficient: f64,
    /// Density of the fluid around the disks rho_f, kg/m3 (0 when dry): it lightens the disk
    /// by its buoyancy.
    pub fluid_density: f64,
}

impl PlateFriction {
    /// The largest deceleration the plate gives a disk of `density` and `radius` under the
    /// acceleration `g_z` normal to the plates: `[mu_p N / m, 2/3 mu_p N R / I]` with
    /// `I = m R^2 / 2`, in m/s2 and rad/s2.
    pub fn capacity(&self, density: f64, radius: f64, g_z: f64) -> [f64; 2] {
        let per_mass = self.coefficient * (1.0 - self.fluid_density / density).abs() * g_z.abs();
        [per_mass, 4.0 / 3.0 * per_mass / radius]
    }
}

/// Apply the plate's friction to the trial in-plane velocity `v` and spin `w[2]` of one disk
/// after a kick: `dv` and `dw` are the kick's friction capacities `h mu_p N / m` and
/// `h 2/3 mu_p N R / I`. Stick sets the component to zero; slip reduces it by the capacity.
#[inline(always)]
pub fn resist(v: &mut V3, w: &mut V3, dv: f64, dw: f64) {
    let speed = (v[0] * v[0] + v[1] * v[1]).sqrt();
    if speed <= dv {
        v[0] = 0.0;
        v[1] = 0.0;
    } else {
        let keep = 1.0 - dv / speed;
        v[0] *= keep;
        v[1] *= keep;
    }
    w[2] = if w[2].abs() <= dw { 0.0 } else { w[2] - dw.copysign(w[2]) };
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_disk_lighter_than_the_fluid_presses_on_the_upper_plate_with_its_lift() {
        let p = PlateFriction { coefficient: 0.5, fluid_density: 1000.0 };
        let heavy = p.capacity(2000.0, 1e-3, -9.81);
        let light = p.capacity(500.0, 1e-3, -9.81);
        assert!((heavy[0] - 0.5 * 0.5 * 9.81).abs() < 1e-12);
        assert!((light[0] - 0.5 * 1.0 * 9.81).abs() < 1e-12);
        assert!((heavy[1] - 4.0 / 3.0 * heavy[0] / 1e-3).abs() < 1e-9);
    }

    #[test]
    fn resist_sticks_below_the_capacity_and_slips_above_it() {
        let (mut v, mut w) = ([3e-3, 4e-3, 0.0], [0.0, 0.0, -2.0]);
        resist(&mut v, &mut w, 1e-3, 0.5);
        assert!((v[0] - 3e-3 * 0.8).abs() < 1e-15 && (v[1] - 4e-3 * 0.8).abs() < 1e-15);
        assert_eq!(w[2], -1.5);
        resist(&mut v, &mut w, 1e-2, 2.0);
        assert_eq!((v, w[2]), ([0.0; 3], 0.0));
    }
}
