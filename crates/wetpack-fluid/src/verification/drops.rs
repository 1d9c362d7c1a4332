//! The 3D static drop: Popinet's setup (rho = sigma = 1, La = sigma rho D / mu^2 = 12000,
//! D = 0.4) on one octant of the box, symmetry planes through the drop's centre, at
//! D/h = 12.8 and 25.6, run to t = 0.5 (about 2 capillary times sqrt(rho R^3 / sigma)).

use super::{disk_colour, domain, laplace_jump, Check};
use crate::solver::{FlowParams, FlowSolver};
use wetpack_grid::BoundaryKind;

/// Static drop in 3D at `per_diameter` cells across D: (largest max|u| sqrt(D/sigma) over the run,
/// Laplace jump relative error against 2 sigma / R at the end).
pub fn static_drop_3d(per_diameter: f64, t_end: f64) -> (f64, f64) {
    use BoundaryKind::*;
    let (d, sigma, rho) = (0.4, 1.0, 1.0);
    let h = d / per_diameter;
    let n = (0.5 / h).round() as usize;
    let side = n as f64 * h;
    let dom = domain([side; 3], [n; 3], [Slip, Wall, Slip, Wall, Slip, Wall]);
    let b = dom.block.clone();
    let mu = (sigma * rho * d / 12000.0f64).sqrt();
    let r = 0.5 * d;
    let c = disk_colour(&b, [0.0; 3], r);
    let params = FlowParams { dt_max: 1.0, theta: 0.5, ..Default::default() };
    let mut s = FlowSolver::new(dom, rho, mu, params);
    s.set_two_phase(c, [rho, rho], [mu, mu], sigma);
    let mut worst: f64 = 0.0;
    while s.time < t_end - 1e-12 {
        let dt = s.stable_dt(f64::MAX).min(t_end - s.time);
        s.step(dt);
        worst = worst.max(crate::diagnostics::max_speed(&s.dom, &s.u));
    }
    let jump = laplace_jump(&b, &s.p, [0.0; 3], r);
    (worst * (d / sigma).sqrt(), (jump * r / (2.0 * sigma) - 1.0).abs())
}

/// 3D static drop at D/h = 12.8 and 25.6: Laplace jump within 2 % at both, and the spurious
/// speed falls with resolution.
pub fn static_drop_3d_checks() -> Vec<Check> {
    let (u1, e1) = static_drop_3d(12.8, 0.5);
    let (u2, e2) = static_drop_3d(25.6, 0.5);
    let case = "static_drop_3d";
    vec![
        Check::at_most(case, "Laplace jump relative error, D/h 12.8", e1, 0.02),
        Check::at_most(case, "Laplace jump relative error, D/h 25.6", e2, 0.02),
        Check::at_most(case, "max|u| sqrt(D/sigma) up to t = 0.5, D/h 12.8", u1, 1e-2),
        Check::at_most(case, "spurious speed ratio D/h 25.6 : 12.8 (falls with resolution)", u2 / u1, 1.0),
    ]
}
