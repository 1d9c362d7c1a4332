//! A sphere spinning at a fixed position in a fluid at rest, Stokes flow: the torque is
//! 8 pi mu R^3 omega, raised by the walls of the closed box. For a sphere in a concentric
//! spherical container of radius b the factor is 1 / (1 - (R/b)^3); the cube of edge 10 R lies
//! between its inscribed (b = 5 R, +0.8 %) and circumscribed (b = 8.7 R, +0.15 %) spheres, and
//! the inscribed one is taken as the reference.

use super::AVERAGE_STEPS;
use super::{couple, domain, fluid, Check};
use crate::forcing::ForcingKind;
use crate::system::Mobility;
use wetpack_dem::{Grains, Shape};
use wetpack_grid::BoundaryKind::Wall;

/// Measured torque over 8 pi mu R^3 omega / (1 - (1/5)^3), the sphere `cells_per_radius`
/// cells in radius.
pub fn rotating_sphere(cells_per_radius: usize) -> f64 {
    let (r, rho, mu, omega) = (1.0, 1.0, 1.0, 1e-3);
    let n = 10 * cells_per_radius;
    let l = 10.0 * r;
    let h = l / n as f64;
    let dt = 4.0 * h * h * rho / mu;
    let flow = fluid(domain([l; 3], [n; 3], [Wall; 6]), rho, mu, dt, [0.0; 3]);
    let mut grains = Grains::new(Shape::Sphere);
    grains.push([0.5 * l + 0.02 * h, 0.5 * l - 0.01 * h, 0.5 * l + 0.03 * h], r, 2000.0, 0).expect("grain");
    grains.omega[0] = [0.0, 0.0, omega];
    let mut sys = couple(flow, grains, vec![], Mobility::Fixed, ForcingKind::Ghost, true);
    sys.velocities_changed();
    let mut prev = 0.0;
    for step in 1..=5000 {
        sys.step(dt);
        if step % 10 == 0 {
            let torque = -sys.dem.grains.ext_torque[0][2];
            if ((torque - prev) / torque).abs() < 1e-4 {
                break;
            }
            prev = torque;
        }
    }
    let mut torque = 0.0;
    for _ in 0..AVERAGE_STEPS {
        sys.step(dt);
        torque -= sys.dem.grains.ext_torque[0][2] / AVERAGE_STEPS as f64;
    }
    let exact = 8.0 * std::f64::consts::PI * mu * r.powi(3) * omega / (1.0 - 0.2f64.powi(3));
    torque / exact
}

/// Row: the torque within 5 % at 6 cells per radius (measured -5.6 % at 4, -3.6 % at 6: first
/// order in h / R).
pub fn rotating_sphere_checks() -> Vec<Check> {
    let ratio = rotating_sphere(6);
    vec![Check::new("rotating_sphere", "torque / 8 pi mu R^3 omega (box of 10 R), R = 6 cells", ratio, 1.0, 0.05)]
}
