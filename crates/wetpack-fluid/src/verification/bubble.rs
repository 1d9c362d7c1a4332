//! Hysing et al. (2009) rising bubble, test case 2: a bubble of radius 0.25 at (0.5, 0.5) in
//! [0, 1] x [0, 2], surrounding fluid rho 1000, mu 10, bubble rho 1, mu 0.1, sigma 1.96,
//! g = 0.98; no-slip top and bottom, free-slip sides. The bubble is phase 1. Reference (shared
//! REFERENCES): the first maximum of the rise velocity 0.2502 at t = 0.7317, the centroid at
//! t = 3 y = 1.1376.
//!
//! Rise velocity and centroid are the phase-1 means `sum c v / sum c` and `sum c y / sum c`.

use super::{disk_colour, domain, Check};
use crate::diagnostics::centred_velocity;
use crate::solver::{FlowParams, FlowSolver};
use wetpack_grid::BoundaryKind;

/// Rising-bubble run at `per_unit` cells per unit length to t = 3 with dt <= 0.01 and
/// backward-Euler viscosity: (first maximum of the rise velocity, its time, centroid height at
/// t = 3), the velocity sampled every step.
pub fn hysing_case2(per_unit: usize) -> (f64, f64, f64) {
    hysing_case2_dt(per_unit, 0.01, 1.0)
}

/// [`hysing_case2`] with the largest time step `dt_max` and viscous implicitness `theta`.
/// Crank-Nicolson (`theta` 0.5) at dt = 0.01 leaves the stiff viscous modes of the light
/// bubble ringing (dt nu / h^2 = 64 inside it at h = 1/80): the rise velocity then overshoots
/// (0.2561 at t = 0.858 with dt 0.002); it needs dt <= 0.001 to match backward Euler at 0.01.
pub fn hysing_case2_dt(per_unit: usize, dt_max: f64, theta: f64) -> (f64, f64, f64) {
    use BoundaryKind::*;
    let n = [per_unit, 2 * per_unit, 1];
    let h = 1.0 / per_unit as f64;
    let dom = domain([1.0, 2.0, h], n, [Slip, Slip, Wall, Wall, Wall, Wall]);
    let b = dom.block.clone();
    let c = disk_colour(&b, [0.5, 0.5, 0.0], 0.25);
    let params = FlowParams { gravity: [0.0, -0.98, 0.0], dt_max, theta, ..Default::default() };
    let mut s = FlowSolver::new(dom, 1000.0, 10.0, params);
    s.set_two_phase(c, [1.0, 1000.0], [0.1, 10.0], 1.96);
    let means = |s: &FlowSolver| {
        let tp = s.two_phase.as_ref().expect("two-phase");
        let (mut m, mut v, mut y) = (0.0, 0.0, 0.0);
        for (i, j, k) in b.owned() {
            let id = b.idx(i, j, k);
            let w = tp.c[id];
            if w > 0.0 {
                m += w;
                v += w * centred_velocity(&s.dom, &s.u, id)[1];
                y += w * b.centre(i, j, k)[1];
            }
        }
        (v / m, y / m)
    };
    let (mut vmax, mut tmax, mut falling) = (f64::MIN, 0.0, false);
    let t_end = 3.0;
    while s.time < t_end - 1e-12 {
        let dt = s.stable_dt(f64::MAX).min(t_end - s.time);
        s.step(dt);
        let (v, _) = means(&s);
        if !falling {
            if v > vmax {
                vmax = v;
                tmax = s.time;
            } else if v < vmax - 1e-3 {
                falling = true;
            }
        }
    }
    (vmax, tmax, means(&s).1)
}

/// Hysing case 2 at h = 1/80: v_max1, its time and the centroid at t = 3 within 2 %.
pub fn hysing_case2_checks() -> Vec<Check> {
    let (v, t, y) = hysing_case2(80);
    let case = "hysing_case2";
    vec![
        Check::new(case, "first maximum of the rise velocity (h = 1/80)", v, 0.2502, 0.02),
        Check::new(case, "time of that maximum", t, 0.7317, 0.02),
        Check::new(case, "centroid height at t = 3", y, 1.1376, 0.02),
    ]
}
