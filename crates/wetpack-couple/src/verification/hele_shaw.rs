//! A fixed disk spanning a Hele-Shaw gap in a mean flow: a periodic square array of disks
//! (radius 2 b, spacing 8 b, gap b between no-slip plates) driven by a uniform body
//! acceleration. At steady state the drag balances the drive on the cell; the mean velocity
//! gives the dimensionless drag `F / (mu U b)`, compared at 2, 4 and 8 cells across the gap
//! with its observed order and Richardson-extrapolated value (force and velocity averaged over
//! [`super::AVERAGE_STEPS`] steps once steady).

use super::{couple, domain, fluid, steady_drag, Check};
use crate::forcing::ForcingKind;
use crate::system::Mobility;
use wetpack_dem::{Grains, Shape};
use wetpack_grid::BoundaryKind::{Periodic, Wall};

/// `F / (mu U b)` with `n` cells across the gap.
pub fn disk_drag(n: usize) -> f64 {
    array_drag(n, false)
}

/// `F / (mu U b)` of the same array in the gap-averaged model ([`wetpack_fluid::gap`]), with
/// `n` in-plane cells per gap width b on one layer.
pub fn disk_drag_averaged(n: usize) -> f64 {
    array_drag(n, true)
}

/// The array's `F / (mu U b)` at `n` cells per gap width, the gap resolved by `n` cubic cells
/// or `averaged` on one layer.
fn array_drag(n: usize, averaged: bool) -> f64 {
    let (b, rho, mu, g) = (1.0, 1.0, 1.0, 1e-3);
    let l = 8.0 * b;
    let h = b / n as f64;
    let dt = 4.0 * h * h * rho / mu;
    let bc = [Periodic, Periodic, Periodic, Periodic, Wall, Wall];
    let dom = if averaged {
        domain([l, l, h], [8 * n, 8 * n, 1], bc).with_gap(b).expect("2D grid")
    } else {
        domain([l, l, b], [8 * n, 8 * n, n], bc)
    };
    let z = 0.5 * dom.block.global_size()[2];
    let mut flow = fluid(dom, rho, mu, dt, [0.0; 3]);
    flow.set_uniform_body(0, g);
    let mut grains = Grains::new(Shape::Disk { length: b });
    grains.push([0.5 * l + 0.013 * h, 0.5 * l - 0.021 * h, z], 2.0 * b, 2000.0, 0).expect("grain");
    let mut sys = couple(flow, grains, vec![], Mobility::Fixed, ForcingKind::Ghost, true);
    let (f, u) = steady_drag(&mut sys, dt, 1e-6, 20_000);
    f / (mu * u * b)
}

/// Rows: the 4-cell drag within 5 % of the extrapolation from 2, 4, 8 cells, and the observed
/// order (measured 1.0: the disk, 2 b in radius, is resolved by as many cells per gap as the
/// gap, and its drag converges at first order; at least 0.8 is asserted); beside them, the
/// gap-averaged model at 8 in-plane cells per gap width against the same extrapolation,
/// within 5 % (measured: resolved 506.6, 527.2, 537.5 at 2, 4, 8 cells, extrapolated 547.8;
/// averaged 532.7, 525.1, 531.2, 531.3 at 2, 4, 8, 16 in-plane cells per b, -3.0 %).
pub fn hele_shaw_disk() -> Vec<Check> {
    let f = [disk_drag(2), disk_drag(4), disk_drag(8)];
    let order = ((f[1] - f[0]) / (f[2] - f[1])).abs().log2();
    let extrapolated = f[2] + (f[2] - f[1]) / (2f64.powf(order) - 1.0);
    let averaged = disk_drag_averaged(8);
    vec![
        Check::new(
            "hele_shaw_disk_averaged",
            "F/(mu U b), gap-averaged, 8 cells per b, against the resolved extrapolation",
            averaged,
            extrapolated,
            0.05,
        ),
        Check::new("hele_shaw_disk", "F/(mu U b), 2 cells across the gap", f[0], extrapolated, 0.25),
        Check::new("hele_shaw_disk", "F/(mu U b), 4 cells across the gap", f[1], extrapolated, 0.05),
        Check::new("hele_shaw_disk", "F/(mu U b), 8 cells across the gap", f[2], extrapolated, 0.05),
        Check::at_least("hele_shaw_disk", "observed order of convergence", order, 0.8),
    ]
}

/// A free disk carried by a gap-averaged Darcy flow: a heavy disk (25 times the oil's
/// density) of radius `r_over_b` gaps on `per_radius` cells per radius, alone in a periodic
/// square 16 R across, oil driven along x at the Darcy speed U = 1 mm/s by a uniform body
/// acceleration. The disk does not rub on the plates, so it settles where the pressure
/// around it balances the drive on its own volume: in Darcy flow (potential flow of the
/// pressure, the disk's surface moving with it), at 2 U, the speed of an inviscid bubble in a
/// Hele-Shaw cell (Taylor & Saffman 1959). Returns (time s, disk speed over U) every step to
/// `t_end`.
pub fn carried_disk(r_over_b: f64, per_radius: usize, t_end: f64) -> Vec<(f64, f64)> {
    let (b, rho, mu, u) = (0.5e-3, 960.0, 0.34, 1.0e-3);
    let r = r_over_b * b;
    let n = 16 * per_radius;
    let h = r / per_radius as f64;
    let l = n as f64 * h;
    let bc = [Periodic, Periodic, Periodic, Periodic, Wall, Wall];
    let dom = domain([l, l, h], [n, n, 1], bc).with_gap(b).expect("2D grid");
    let mut flow = fluid(dom, rho, mu, 1.0e-3, [0.0; 3]);
    // Darcy: U = b^2 / (12 mu) rho a.
    let a = 12.0 * mu * u / (b * b * rho);
    flow.set_uniform_body(0, a);
    let mut grains = Grains::new(Shape::Disk { length: b });
    grains.push([0.5 * l + 0.17 * h, 0.5 * l - 0.23 * h, 0.5 * h], r, 25.0 * rho, 0).expect("grain");
    let mut sys = couple(flow, grains, vec![], Mobility::Mobile, ForcingKind::Ghost, true);
    let mut out = Vec::new();
    while sys.flow.time < t_end {
        let dt = sys.stable_dt();
        sys.step(dt);
        out.push((sys.flow.time, sys.dem.grains.vel[0][0] / u));
    }
    out
}

/// Rows: [`carried_disk`] at R = 20 b, 10 cells per radius, its mean speed over 0.15 to 0.3 s
/// within 5 % of 2 U. The in-plane viscous stress (Brinkman) of the averaged model slows it by
/// O(b/R) and the periodic images by O(area fraction, 1.2 %). Measured: 1.945 U (-2.7 %); at
/// R = 10 b, 1.909 U (-4.6 %).
pub fn carried_disk_checks() -> Vec<Check> {
    let track = carried_disk(20.0, 10, 0.3);
    let late: Vec<f64> = track.iter().filter(|t| t.0 > 0.15).map(|t| t.1).collect();
    let mean = late.iter().sum::<f64>() / late.len().max(1) as f64;
    vec![Check::new(
        "carried_disk_averaged",
        "speed of a free disk (R = 20 b) carried by gap-averaged Darcy flow, over U",
        mean,
        2.0,
        0.05,
    )]
}
