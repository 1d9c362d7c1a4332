//! A liquid bridge between two fixed, touching equal spheres, no gravity: phase 1 starts as a
//! cylinder about the line of centres, relaxes to the static bridge of its volume, and pulls
//! the spheres together (theta < 90 through phase 1) or pushes them apart. The force the
//! coupling gives the grains is measured against the exact Young-Laplace bridge of the same
//! volume ([`super::bridge_profile`]); the bridge's neck radius, read from the colour, against
//! the same bridge's neck.

use super::bridge_profile::{bridge_of_volume, Bridge};
use super::{couple, domain, Check};
use crate::forcing::ForcingKind;
use crate::system::Mobility;
use std::f64::consts::PI;
use wetpack_dem::{Grains, Shape};
use wetpack_fluid::{FlowParams, FlowSolver};
use wetpack_grid::geometry::refined_fraction;
use wetpack_grid::BoundaryKind::Wall;

/// Sphere radius, m.
pub const RADIUS: f64 = 1e-3;
/// Surface tension, N/m.
pub const SIGMA: f64 = 0.05;

/// What a bridge run gives.
#[derive(Debug, Clone)]
pub struct BridgeRun {
    /// (time s, each sphere's pull towards the other, N), every step.
    pub track: Vec<(f64, f64, f64)>,
    /// The attractive force (the mean of the two pulls) averaged over the last tenth of the
    /// run, N.
    pub force: f64,
    /// Phase-1 volume at the end, m3.
    pub volume: f64,
    /// Neck radius from the colour: sqrt(A / pi), A the phase-1 area of the cells' layer
    /// through the contact point, m.
    pub neck: f64,
    /// The share of phase 1 at the end in open cells more than two cells further from the
    /// line of centres than the exact bridge reaches (its contact line R sin beta, or its neck
    /// where it bulges): what left the bridge (along the spheres' surfaces).
    pub outside: f64,
    /// The exact bridge of the end volume, when one exists.
    pub exact: Option<Bridge>,
}

/// Two spheres of radius R = 1 mm touching at the grid's centre along x, `per_radius` cells
/// per R, in a closed box 0.2 R clear of them; phase 1 a cylinder of radius 0.45 R about the
/// line of centres between them; both fluids rho 1000 kg/m3, mu 0.1 Pa s, sigma 0.05 N/m
/// (viscous-capillary time mu R / sigma = 2 ms); run to `t_end` s.
pub fn bridge(theta_deg: f64, per_radius: f64, t_end: f64) -> BridgeRun {
    let r = RADIUS;
    let h = r / per_radius;
    let n = |k: f64| (k * per_radius).round() as usize;
    let cells = [n(4.4), n(2.4), n(2.4)];
    let size = cells.map(|c| c as f64 * h);
    let params = FlowParams { dt_max: 1e-3, theta: 1.0, ..Default::default() };
    let mu = 0.1;
    let mut flow = FlowSolver::new(domain(size, cells, [Wall; 6]), 1000.0, mu, params);
    let b = flow.dom.block.clone();
    // The contact point off the cells' faces and centres.
    let touch = [0.5 * size[0] + 0.13 * h, 0.5 * size[1] - 0.21 * h, 0.5 * size[2] + 0.07 * h];
    let centres = [[touch[0] - r, touch[1], touch[2]], [touch[0] + r, touch[1], touch[2]]];
    let a0 = 0.45 * r;
    // The cylinder |x| < R, y^2 + z^2 < a0^2 about the line of centres (a box wholly in or
    // out from its nearest and farthest points, cut boxes by 4 x 4 x 4 sub-cells).
    let side = |x: [f64; 3], w: f64| {
        let along = (x[0] - touch[0]).abs();
        let (mut near, mut far) = (0.0, 0.0);
        for a in 1..3 {
            let d = (x[a] - touch[a]).abs();
            near += (d - w).max(0.0).powi(2);
            far += (d + w).powi(2);
        }
        if near >= a0 * a0 || along - w >= r {
            Some(0.0)
        } else if far <= a0 * a0 && along + w <= r {
            Some(1.0)
        } else {
            None
        }
    };
    let leaf = |x: [f64; 3], _: f64| {
        let radial = (x[1] - touch[1]).powi(2) + (x[2] - touch[2]).powi(2);
        if radial < a0 * a0 && (x[0] - touch[0]).abs() < r {
            1.0
        } else {
            0.0
        }
    };
    let mut c = vec![0.0; b.len()];
    for (i, j, k) in b.owned() {
        c[b.idx(i, j, k)] = refined_fraction(b.centre(i, j, k), 0.5 * h, 3, 2, &side, &leaf);
    }
    flow.set_two_phase(c, [1000.0, 1000.0], [mu, mu], SIGMA);
    let mut grains = Grains::new(Shape::Sphere);
    for centre in centres {
        grains.push(centre, r, 1000.0, 0).expect("grain");
    }
    grains.contact_angle.iter_mut().for_each(|t| *t = theta_deg.to_radians());
    let mut sys = couple(flow, grains, vec![], Mobility::Fixed, ForcingKind::Ghost, true);
    let mut track = Vec::new();
    while sys.flow.time < t_end {
        let dt = sys.stable_dt();
        sys.step(dt);
        let f = &sys.dem.grains.ext_force;
        track.push((sys.flow.time, f[0][0], -f[1][0]));
    }
    let tail: Vec<_> = track.iter().filter(|p| p.0 >= 0.9 * t_end).collect();
    let force = tail.iter().map(|p| 0.5 * (p.1 + p.2)).sum::<f64>() / tail.len().max(1) as f64;
    let volume = sys.flow.phase_volume();
    // The neck: phase 1 in the layer of cells through the contact point (every cell there
    // is open but the few at the contact itself).
    let tp = sys.flow.two_phase.as_ref().expect("two-phase");
    let layer = ((touch[0] / h).floor()) as isize;
    let area: f64 = b
        .owned()
        .filter(|&(i, _, _)| i == layer)
        .map(|(i, j, k)| {
            let id = b.idx(i, j, k);
            if sys.flow.colour_counts(id) {
                tp.c[id]
            } else {
                1.0
            }
        })
        .sum::<f64>()
        * h
        * h;
    let exact = bridge_of_volume(r, 0.0, theta_deg.to_radians(), volume);
    let reach = exact.map_or(f64::NAN, |e| (r * e.beta.sin()).max(e.neck) + 2.0 * h);
    let outside = b
        .owned()
        .map(|(i, j, k)| (b.centre(i, j, k), b.idx(i, j, k)))
        .filter(|&(x, id)| {
            sys.flow.colour_counts(id) && ((x[1] - touch[1]).powi(2) + (x[2] - touch[2]).powi(2)).sqrt() > reach
        })
        .map(|(_, id)| tp.c[id])
        .sum::<f64>()
        * b.cell_volume()
        / volume;
    BridgeRun { track, force, volume, neck: (area / PI).sqrt(), outside, exact }
}

/// The Derjaguin force 2 pi R sigma cos(theta), N.
pub fn derjaguin(theta_deg: f64) -> f64 {
    2.0 * PI * RADIUS * SIGMA * theta_deg.to_radians().cos()
}

/// Contact angles of the rows, degrees.
pub const ROWS: [f64; 3] = [30.0, 60.0, 120.0];

/// Rows: the bridge of [`bridge`] at 12 cells per radius after 0.03 s (15 viscous-capillary
/// times) at each of [`ROWS`]:
/// - its attractive force (the mean over the last tenth of the run) within 10 % of the exact
///   Young-Laplace bridge of the same volume; repulsive above 90 degrees;
/// - its neck radius within 0.05 R of that bridge's;
/// - at most 1 % of phase 1 more than two cells outside that bridge (its contact line, or its
///   neck where it bulges).
///
/// The Derjaguin force 2 pi R sigma cos(theta) is the limit of the exact bridge as it
/// shrinks (unit tests of [`super::bridge_profile`]); a bridge small enough to be within 10 %
/// of it (a filling angle below 16 degrees at theta = 0 and 11 at 30, the meridian's radius
/// then 0.04 R and 0.02 R) is not resolved on any grid this row can afford, so the row
/// compares with the exact bridge the grid resolves. Measured in docs/method.md, section 3,
/// "A liquid bridge between two spheres".
pub fn bridge_checks() -> Vec<Check> {
    let mut rows = Vec::new();
    for theta in ROWS {
        let run = bridge(theta, 12.0, 0.03);
        let (force, neck) = run.exact.map_or((f64::NAN, f64::NAN), |e| (e.force_per_sigma * SIGMA, e.neck));
        rows.push(Check::new(
            "capillary_bridge",
            &format!(
                "theta {theta}: force pulling two touching spheres together, against the exact bridge of its volume \
                 (N; Derjaguin {:.3e})",
                derjaguin(theta)
            ),
            run.force,
            force,
            0.1,
        ));
        rows.push(Check::scaled(
            "capillary_bridge",
            &format!("theta {theta}: neck radius against the exact bridge's (R)"),
            run.neck / RADIUS,
            neck / RADIUS,
            1.0,
            0.05,
        ));
        rows.push(Check::at_most(
            "capillary_bridge",
            &format!("theta {theta}: share of phase 1 more than two cells outside the exact bridge"),
            run.outside,
            0.01,
        ));
    }
    rows
}
