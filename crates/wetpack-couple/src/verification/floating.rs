//! A free, neutrally buoyant grain at an interface, no gravity: the contact line slides
//! over the grain until the interface meets it at the contact angle, with the far interface
//! flat (the side faces are periodic, so no other contact line bends it). The grain's centre
//! then rests at `y_c = H - R cos(theta)` (H the flat interface's height, phase 1 below, theta
//! through phase 1): a wetting grain (theta < 90) sinks into phase 1, a non-wetting one rises
//! out of it.

use super::{couple, domain, Check};
use crate::forcing::ForcingKind;
use crate::system::Mobility;
use wetpack_dem::{Grains, Shape};
use wetpack_fluid::{FlowParams, FlowSolver};
use wetpack_grid::BoundaryKind::{Periodic, Wall};

/// What a floating run gives.
#[derive(Debug, Clone)]
pub struct Floating {
    /// (time s, centre height above the flat interface in radii), every step.
    pub track: Vec<(f64, f64)>,
    /// The equilibrium `-cos(theta)`.
    pub exact: f64,
    /// max|u| at the end, m/s.
    pub max_speed: f64,
}

/// A disk of radius R = `per_radius` cells on a 2D grid 8 R wide (periodic) and 6 R tall
/// (walls), the interface at mid-height and the disk's centre `start` radii above it; both
/// fluids rho 1000 kg/m3, mu 0.1 Pa s, sigma 0.05 N/m, R = 1 mm, the grain as dense as the
/// fluids; run to `t_end`. `fixed` holds the grain (it then reports the load without moving).
pub fn floating_disk(theta_deg: f64, per_radius: f64, t_end: f64, start: f64, fixed: bool) -> Floating {
    floating_disk_shifted(theta_deg, per_radius, t_end, start, 0.0, fixed)
}

/// The disk of [`floating_disk`] with the interface and the disk moved together by `shift`
/// cells up and across the grid (another placement of the same geometry on the cells).
pub fn floating_disk_shifted(
    theta_deg: f64,
    per_radius: f64,
    t_end: f64,
    start: f64,
    shift: f64,
    fixed: bool,
) -> Floating {
    floating(false, theta_deg, per_radius, t_end, [start, shift], fixed, None, false)
}

/// The free disk of [`floating_disk`] in the gap-averaged model: plates `gap` (m) apart at 90
/// degrees (no plate angle is set, so no meniscus jump across the gap), the disk as long as the gap, the plates'
/// friction `12 mu u / b^2` on the fluid only. The in-plane angle on the disk alone sets
/// where it rests.
pub fn floating_disk_averaged(theta_deg: f64, per_radius: f64, t_end: f64, start: f64, gap: f64) -> Floating {
    floating(false, theta_deg, per_radius, t_end, [start, 0.0], false, Some(gap), false)
}

/// The same with a sphere on a 3D grid 6 R x 6 R (periodic) by 5 R (walls).
pub fn floating_sphere(theta_deg: f64, per_radius: f64, t_end: f64, start: f64, fixed: bool) -> Floating {
    floating(true, theta_deg, per_radius, t_end, [start, 0.0], fixed, None, false)
}

/// Time over which a grain at rest moves less than [`REST_BAND`], s.
pub const REST_WINDOW: f64 = 0.1;
/// How far a grain at rest may move over [`REST_WINDOW`], radii.
pub const REST_BAND: f64 = 2e-3;
/// The longest a free disk is given to come to rest, s.
pub const REST_LIMIT: f64 = 1.5;

/// The free disk of [`floating_disk_shifted`] (released on the interface, placed `shift` cells
/// over) run until it has come to rest: its centre moved less than [`REST_BAND`] over the last
/// [`REST_WINDOW`], or [`REST_LIMIT`] passed. Its track ends there.
pub fn floating_disk_at_rest(theta_deg: f64, per_radius: f64, shift: f64) -> Floating {
    floating(false, theta_deg, per_radius, REST_LIMIT, [0.0, shift], false, None, true)
}

/// Whether the grain of `track` has come to rest (see [`floating_disk_at_rest`]).
fn at_rest(track: &[(f64, f64)]) -> bool {
    let Some(&(now, z)) = track.last() else { return false };
    if now < REST_WINDOW {
        return false;
    }
    let from = track.partition_point(|&(t, _)| t < now - REST_WINDOW);
    track[from..].iter().all(|&(_, y)| (y - z).abs() < REST_BAND)
}

/// The runs above; `place`: the grain's centre above the interface (radii), and the shift of
/// interface and grain together across the cells (cells); `settle`: stop once the grain has
/// come to rest ([`floating_disk_at_rest`]).
#[allow(clippy::too_many_arguments)]
fn floating(
    sphere: bool,
    theta_deg: f64,
    per_radius: f64,
    t_end: f64,
    place: [f64; 2],
    fixed: bool,
    gap: Option<f64>,
    settle: bool,
) -> Floating {
    let r = 1e-3;
    let h = r / per_radius;
    let n = |k: f64| (k * per_radius).round() as usize;
    let (cells, up) = if sphere { ([n(6.0), n(6.0), n(5.0)], 2) } else { ([n(8.0), n(6.0), 1], 1) };
    let size = cells.map(|c| c as f64 * h);
    let mut bc = [Periodic; 6];
    bc[2 * up] = Wall;
    bc[2 * up + 1] = Wall;
    let params = FlowParams { dt_max: 1e-3, theta: 1.0, ..Default::default() };
    let mu = 0.1;
    let dom = match gap {
        Some(g) => domain(size, cells, bc).with_gap(g).expect("a 2D grid takes a gap"),
        None => domain(size, cells, bc),
    };
    let mut flow = FlowSolver::new(dom, 1000.0, mu, params);
    let b = flow.dom.block.clone();
    let [start, shift] = place;
    let y0 = 0.5 * size[up] + (0.3 + shift) * h;
    let mut c = vec![0.0; b.len()];
    for (i, j, k) in b.owned() {
        let y = b.centre(i, j, k)[up];
        c[b.idx(i, j, k)] = ((y0 - (y - 0.5 * h)) / h).clamp(0.0, 1.0);
    }
    flow.set_two_phase(c, [1000.0, 1000.0], [mu, mu], 0.05);
    let mut grains = Grains::new(if sphere { Shape::Sphere } else { Shape::Disk { length: gap.unwrap_or(h) } });
    let mut centre = [0.5 * size[0] + (0.13 + shift) * h, 0.5 * size[1] - 0.21 * h, 0.5 * size[2]];
    centre[up] = y0 + start * r;
    grains.push(centre, r, 1000.0, 0).expect("grain");
    grains.contact_angle[0] = theta_deg.to_radians();
    let mobility = if fixed { Mobility::Fixed } else { Mobility::Mobile };
    let mut sys = couple(flow, grains, vec![], mobility, ForcingKind::Ghost, true);
    let mut track = Vec::new();
    // The flat interface's height: the colour summed up the columns at the periodic edges
    // (corners in 3D), 4 R (3 R) from the grain.
    let edges: Vec<[isize; 2]> = if sphere {
        let m = cells[0] as isize - 1;
        vec![[0, 0], [m, 0], [0, m], [m, m]]
    } else {
        vec![[0, 0], [cells[0] as isize - 1, 0]]
    };
    while sys.flow.time < t_end {
        let dt = sys.stable_dt();
        sys.step(dt);
        let Some(tp) = sys.flow.two_phase.as_ref() else { break };
        let mut height = 0.0;
        for &[i, j] in &edges {
            for k in 0..cells[up] as isize {
                let id = if sphere { b.idx(i, j, k) } else { b.idx(i, k, 0) };
                height += tp.c[id] * h / edges.len() as f64;
            }
        }
        track.push((sys.flow.time, (sys.dem.grains.pos[0][up] - height) / r));
        if settle && at_rest(&track) {
            break;
        }
    }
    let max_speed = wetpack_fluid::diagnostics::max_speed(&sys.flow.dom, &sys.flow.u);
    Floating { track, exact: -theta_deg.to_radians().cos(), max_speed }
}

/// Rows: the rest height of a floating disk at theta = 30, 60, 120, 150 within 0.05 R.
pub fn floating_disk_checks() -> Vec<Check> {
    [30.0, 60.0, 120.0, 150.0]
        .into_iter()
        .map(|theta| free_disk_row("floating_disk", &format!("theta {theta}"), theta, 0.0))
        .collect()
}

/// The row of a free disk at `theta` released on the interface, placed `shift` cells over
/// (10 cells per radius, run until at rest, [`floating_disk_at_rest`]): its rest height within
/// 0.05 R of `-R cos(theta)`. A disk still moving at [`REST_LIMIT`] is reported where it is.
fn free_disk_row(case: &str, label: &str, theta: f64, shift: f64) -> Check {
    let f = floating_disk_at_rest(theta, 10.0, shift);
    let (t, end) = f.track.last().copied().unwrap_or((f64::NAN, f64::NAN));
    let state = if at_rest(&f.track) { format!("at rest by {t:.2} s") } else { format!("still moving at {t:.2} s") };
    Check::scaled(
        case,
        &format!("{label}: rest height of the centre above the interface, {state} (R)"),
        end,
        f.exact,
        1.0,
        0.05,
    )
}

/// Rows: a free sphere of [`floating_sphere`] (6 cells per radius) at theta = 30, 60, 120, 150,
/// released with its centre 0.2 R from its rest height on the interface's side, rests at
/// `-R cos(theta)` within 0.05 R after 0.3 s. Measured: -0.8628, -0.4998, 0.4999 and 0.8651 R
/// (exact -0.8660, -0.5, 0.5, 0.8660). Released with its centre on the interface (0.5 R and
/// more from rest) it does not come to rest at 6 cells per radius: at 60 degrees it sinks to
/// -1.27 R by 0.3 s (docs/method.md, section 3).
pub fn floating_sphere_checks() -> Vec<Check> {
    [30.0, 60.0, 120.0, 150.0]
        .into_iter()
        .map(|theta: f64| {
            let exact = -theta.to_radians().cos();
            let f = floating_sphere(theta, 6.0, 0.3, exact - 0.2 * exact.signum(), false);
            let end = f.track.last().map_or(f64::NAN, |t| t.1);
            Check::scaled(
                "floating_sphere",
                &format!("theta {theta}: rest height of a sphere's centre above the interface, released 0.2 R off (R)"),
                end,
                f.exact,
                1.0,
                0.05,
            )
        })
        .collect()
}

/// Rows: the free disk of [`floating_disk_averaged`] (plates 1 mm apart, as far apart as the
/// disk's radius) at each of `angles` (degrees), released with its centre on the interface,
/// rests at `-R cos(theta)` within 0.05 R after 2.4 s. The disk overshoots by about 0.04 R
/// within 0.4 s and comes back while the far interface, slowed by the plates' friction,
/// flattens (by 1.8 s). Measured at 10 cells per radius: 30 degrees -0.8660 (error below
/// 1e-4 R), 150 degrees 0.8656 (0.0004 R).
pub fn floating_disk_averaged_checks(angles: &[f64]) -> Vec<Check> {
    angles
        .iter()
        .map(|&theta| {
            let f = floating_disk_averaged(theta, 10.0, 2.4, 0.0, 1e-3);
            let end = f.track.last().map_or(f64::NAN, |t| t.1);
            Check::scaled(
                "floating_disk_averaged",
                &format!("theta {theta}: rest height of the centre above the interface, gap-averaged (R)"),
                end,
                f.exact,
                1.0,
                0.05,
            )
        })
        .collect()
}

/// Rows: a free disk released at its equilibrium height (theta = 60 and 120, 10 cells per
/// radius) stays there: its centre drifts by less than 0.01 R over 0.1 s (about 40
/// viscous-capillary times mu R / sigma).
pub fn equilibrium_drift_checks() -> Vec<Check> {
    [60.0, 120.0]
        .into_iter()
        .map(|theta: f64| {
            let exact = -theta.to_radians().cos();
            let f = floating_disk(theta, 10.0, 0.1, exact, false);
            let first = f.track.first().map_or(f64::NAN, |t| t.1);
            let drift = f.track.iter().map(|t| (t.1 - first).abs()).fold(0.0, f64::max);
            Check::at_most(
                "floating_disk_drift",
                &format!("theta {theta}: largest drift of a disk released at rest height (R)"),
                drift,
                0.01,
            )
        })
        .collect()
}

/// Placements of the held disk on the cells (shifts of interface and disk together, cells).
pub const HELD_SHIFTS: [f64; 4] = [0.0, 0.25, 0.5, 0.75];

/// Rows: a disk held at its rest height (theta = 60), the spurious max|u| after 0.02 s at 5,
/// 10 and 20 cells per radius, each the largest over the placements [`HELD_SHIFTS`], each
/// finer grid below the coarser one. One placement alone is a sample of a quantity that
/// scatters with where the contact line falls in its cell: at the first placement 10 cells
/// per radius read 9.8e-8 m/s against 1.7e-8 at 5 and 6.1e-11 at 20, while over the four the
/// largest are 5.7e-6, 9.8e-8 and 2.8e-8 m/s.
pub fn held_equilibrium_checks() -> Vec<Check> {
    let theta: f64 = 60.0;
    let exact = -theta.to_radians().cos();
    let speeds: Vec<(f64, f64)> = [5.0, 10.0, 20.0]
        .into_iter()
        .map(|n| {
            let worst = HELD_SHIFTS
                .iter()
                .map(|&shift| floating_disk_shifted(theta, n, 0.02, exact, shift, true).max_speed)
                .fold(0.0, f64::max);
            (n, worst)
        })
        .collect();
    speeds
        .windows(2)
        .map(|w| {
            Check::at_most(
                "floating_disk_held",
                &format!(
                    "largest max |u| over {} placements at {} cells per radius, below {:.3e} at {} (m/s)",
                    HELD_SHIFTS.len(),
                    w[1].0,
                    w[0].1,
                    w[0].0
                ),
                w[1].1,
                w[0].1,
            )
        })
        .collect()
}

/// Placements of the free disk of [`placement_checks`] (shifts of interface and disk
/// together, cells), besides the default one of [`floating_disk_checks`].
pub const PLACEMENT_SHIFTS: [f64; 2] = [0.3, 0.6];

/// Rows: the free disk of [`floating_disk_checks`] (10 cells per radius, released on the
/// interface, 0.3 s) at each of `angles` (degrees), placed on the cells by each of
/// [`PLACEMENT_SHIFTS`], rests at `-R cos(theta)` within 0.05 R. One placement is one sample
/// of a run whose path depends on where the contact lines fall in their cells: taking a
/// moving disk's colour account back at its contact line let it rest at the default
/// placement (-0.5105 R at 60 degrees) but not from these (-0.556 and -0.187 R).
pub fn placement_checks(angles: &[f64]) -> Vec<Check> {
    angles
        .iter()
        .flat_map(|&theta| PLACEMENT_SHIFTS.iter().map(move |&shift| (theta, shift)))
        .map(|(theta, shift)| {
            free_disk_row("floating_disk_placed", &format!("theta {theta}, placed {shift} cells over"), theta, shift)
        })
        .collect()
}
