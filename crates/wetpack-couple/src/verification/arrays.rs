//! Stokes flow through a simple cubic array of fixed spheres (Zick & Homsy 1982): a periodic
//! cube of edge L with one sphere, driven by a uniform body acceleration G along x. At steady
//! state the fluid's force on the sphere balances the drive on the whole cell, and
//! `F = 6 pi mu a K U` with U the superficial velocity (the mean over the cell, grain
//! included) defines the drag coefficient K. The steady state is reached when the mean
//! velocity changes by less than 1e-5 over 10 steps; force and velocity are then averaged over
//! [`super::AVERAGE_STEPS`] steps.

use super::{couple, domain, fluid, steady_drag, Check};
use crate::forcing::ForcingKind;
use crate::system::Mobility;
use wetpack_dem::{Grains, Shape};
use wetpack_grid::BoundaryKind::Periodic;

/// Zick & Homsy's K for the solid fractions of REFERENCES.
pub const ZICK_HOMSY: [(f64, f64); 3] = [(0.064, 2.810), (0.125, 4.292), (0.45, 28.1)];

/// What one array run measured.
#[derive(Debug, Clone, Copy)]
pub struct ArrayRun {
    /// Drag coefficient K from the measured force and superficial velocity.
    pub k: f64,
    /// Measured force over the drive on the cell, rho G L^3 (1 at steady state).
    pub force_balance: f64,
    /// Sphere diameter in cells.
    pub cells_per_diameter: f64,
}

/// The array at solid fraction `phi` on `n^3` cells, with `iterations` forcing-projection
/// pairs per step, run to steady state.
pub fn cubic_array(phi: f64, n: usize) -> ArrayRun {
    cubic_array_dt(phi, n, ForcingKind::Ghost, true, 4.0)
}

/// As [`cubic_array`] with the given forcing and the time step `viscous` h^2 rho / mu.
pub fn cubic_array_dt(phi: f64, n: usize, forcing: ForcingKind, implicit: bool, viscous: f64) -> ArrayRun {
    let (l, rho, mu, g) = (1.0, 1.0, 1.0, 1e-3);
    let a = l * (3.0 * phi / (4.0 * std::f64::consts::PI)).cbrt();
    let h = l / n as f64;
    let dt = viscous * h * h * rho / mu;
    let mut flow = fluid(domain([l; 3], [n; 3], [Periodic; 6]), rho, mu, dt, [0.0; 3]);
    flow.set_uniform_body(0, g);
    let mut grains = Grains::new(Shape::Sphere);
    grains.push([0.5 * l + 0.01 * h, 0.5 * l - 0.02 * h, 0.5 * l + 0.03 * h], a, 2000.0, 0).expect("grain");
    let mut sys = couple(flow, grains, vec![], Mobility::Fixed, forcing, implicit);
    let (f, u) = steady_drag(&mut sys, dt, 1e-5, 4000);
    ArrayRun {
        k: f / (6.0 * std::f64::consts::PI * mu * a * u),
        force_balance: f / (rho * g * l * l * l),
        cells_per_diameter: 2.0 * a / h,
    }
}

/// Rows: K within 5 % for phi = 0.064 and 0.125 at about 16 cells per diameter.
pub fn zick_homsy_16() -> Vec<Check> {
    let mut rows = Vec::new();
    for &(phi, k) in &ZICK_HOMSY[..2] {
        // 16 cells per diameter: n = 16 L / d.
        let n = (16.0 / (2.0 * (3.0 * phi / (4.0 * std::f64::consts::PI)).cbrt())).round() as usize;
        let run = cubic_array(phi, n);
        let case = format!("zick_homsy_{phi}");
        rows.push(Check::new(&case, &format!("K at {:.1} cells per diameter", run.cells_per_diameter), run.k, k, 0.05));
        rows.push(Check::new(&case, "force / drive on the cell (steady state)", run.force_balance, 1.0, 1e-3));
    }
    rows
}

/// Rows of `--full`: K within 5 % for all three solid fractions at about 32 cells per
/// diameter. Measured: 2.797 (-0.47 %), 4.265 (-0.62 %) and 27.61 (-1.7 %) for phi = 0.064,
/// 0.125 and 0.45, against -1.2 %, -1.8 % and -6.7 % at 16 (observed orders 1.4, 1.5, 1.9).
pub fn zick_homsy_32() -> Vec<Check> {
    ZICK_HOMSY
        .iter()
        .map(|&(phi, k)| {
            let n = (32.0 / (2.0 * (3.0 * phi / (4.0 * std::f64::consts::PI)).cbrt())).round() as usize;
            let run = cubic_array(phi, n);
            Check::new(
                &format!("zick_homsy_{phi}"),
                &format!("K at {:.1} cells per diameter", run.cells_per_diameter),
                run.k,
                k,
                0.05,
            )
        })
        .collect()
}
