//! A drop on a fixed grain, no gravity (2D: a disk of radius R = 2 mm, the drop of initial
//! radius r0 = 1 mm centred on the disk's top; 3D: the same on a sphere): the contact line
//! slides over the curved surface until the drop is the circular arc (spherical cap) that
//! meets the grain at its contact angle. Without gravity the drop may also turn about the
//! grain, so the apparent angle is measured from the drop's shape alone, wherever it sits,
//! never from the imposed angle: the circle (sphere) fitted by Kasa's least squares to the
//! PLIC interface of the cells more than two cells from the grain, of radius rho and centre d
//! from the grain's, meets the grain at
//!
//! ```text
//! cos theta = (R^2 + rho^2 - d^2) / (2 R rho)            (through the drop).
//! ```

use super::{couple, domain, Check};
use crate::forcing::ForcingKind;
use crate::system::Mobility;
use wetpack_dem::{Grains, Shape};
use wetpack_fluid::vof::normal::myc_normal;
use wetpack_fluid::vof::plic::Plane;
use wetpack_fluid::{FlowParams, FlowSolver};
use wetpack_grid::BoundaryKind::Wall;

/// The circle through `points` (x, y) in the least-squares sense of Kasa (1976):
/// `x^2 + y^2 + D x + E y + F = 0`, linear in D, E, F. Returns (centre, radius).
pub fn fit_circle(points: &[[f64; 2]]) -> ([f64; 2], f64) {
    // Normal equations of the 3 unknowns, about the points' mean for conditioning.
    let n = points.len().max(1) as f64;
    let m = points.iter().fold([0.0; 2], |a, p| [a[0] + p[0] / n, a[1] + p[1] / n]);
    let (mut a, mut rhs) = ([[0.0f64; 3]; 3], [0.0f64; 3]);
    for p in points {
        let (x, y) = (p[0] - m[0], p[1] - m[1]);
        let row = [x, y, 1.0];
        let z = -(x * x + y * y);
        for i in 0..3 {
            for j in 0..3 {
                a[i][j] += row[i] * row[j];
            }
            rhs[i] += row[i] * z;
        }
    }
    let det = |a: &[[f64; 3]; 3]| {
        a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
    };
    let d0 = det(&a);
    let solve = |k: usize| {
        let mut ak = a;
        for (row, r) in ak.iter_mut().zip(rhs) {
            row[k] = r;
        }
        det(&ak) / d0
    };
    let (dd, ee, ff) = (solve(0), solve(1), solve(2));
    let centre = [m[0] - 0.5 * dd, m[1] - 0.5 * ee];
    (centre, (0.25 * (dd * dd + ee * ee) - ff).max(0.0).sqrt())
}

/// The sphere through `points` in the least-squares sense of Kasa (1976), in 3D:
/// `|x|^2 + D x + E y + F z + G = 0`, linear in D, E, F, G. Returns (centre, radius); None
/// when the points do not fix a sphere (fewer than four, or all in one plane).
pub fn fit_sphere(points: &[[f64; 3]]) -> Option<([f64; 3], f64)> {
    let n = points.len() as f64;
    if points.len() < 4 {
        return None;
    }
    let m = points.iter().fold([0.0; 3], |a, p| [0, 1, 2].map(|k| a[k] + p[k] / n));
    let (mut a, mut rhs) = ([0.0f64; 16], [0.0f64; 4]);
    for p in points {
        let x = [0, 1, 2].map(|k| p[k] - m[k]);
        let row = [x[0], x[1], x[2], 1.0];
        let z = -(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
        for i in 0..4 {
            for j in 0..4 {
                a[4 * i + j] += row[i] * row[j];
            }
            rhs[i] += row[i] * z;
        }
    }
    wetpack_fluid::dense::solve(&mut a, &mut rhs, 1e-12)?;
    let centre = [0, 1, 2].map(|k| m[k] - 0.5 * rhs[k]);
    let r2 = 0.25 * (rhs[0] * rhs[0] + rhs[1] * rhs[1] + rhs[2] * rhs[2]) - rhs[3];
    Some((centre, r2.max(0.0).sqrt()))
}

/// The angle (radians, through the drop) at which a drop circle of radius `rho`, its centre
/// `d` from the centre of a disk of radius `r`, meets the disk.
pub fn drop_angle_on_disk(r: f64, rho: f64, d: f64) -> f64 {
    ((r * r + rho * rho - d * d) / (2.0 * r * rho)).clamp(-1.0, 1.0).acos()
}

/// What a drop-on-a-disk run gives.
#[derive(Debug, Clone, Copy)]
pub struct GrainDrop {
    /// The apparent angle from the drop's shape, degrees.
    pub apparent: f64,
    /// The drop's area at the end over its area at the start, minus 1.
    pub area_change: f64,
}

/// The drop of the module doc on a disk at `theta_deg`, `per_radius` cells per r0, equal
/// fluids (rho 1000 kg/m3, mu 0.1 Pa s, sigma 0.05 N/m: Ohnesorge number 0.45), run to
/// `t_end` s (the capillary time sqrt(rho r0^3 / sigma) is 4.5 ms). `held`: the disk is a
/// fixed grain (`coupling.mode = "fixed"`); else a mobile grain a million times denser than
/// the fluids, which the drop cannot move (it moves by 3e-8 m in 0.05 s).
pub fn drop_on_disk(theta_deg: f64, per_radius: f64, t_end: f64, held: bool) -> GrainDrop {
    let (r0, r) = (1e-3, 2e-3);
    let h = r0 / per_radius;
    let cells = |len: f64| (len / h).round() as usize;
    // The disk's centre on a face between two columns and its top on a face between two rows,
    // so that the axis column stands on the disk's top with whole open cells.
    let (nx, ny) = (2 * cells(r + 2.5 * r0), cells(2.0 * r + 4.0 * r0));
    let size = [nx as f64 * h, ny as f64 * h, h];
    let centre = [0.5 * size[0], r + r0, 0.5 * h];
    let params = FlowParams { dt_max: 1e-3, theta: 1.0, ..Default::default() };
    let mu = 0.1;
    let mut flow = FlowSolver::new(domain(size, [nx, ny, 1], [Wall; 6]), 1000.0, mu, params);
    let b = flow.dom.block.clone();
    let top = [centre[0], centre[1] + r, centre[2]];
    let mut c = vec![0.0; b.len()];
    for (i, j, k) in b.owned() {
        c[b.idx(i, j, k)] = wetpack_grid::geometry::ball_fraction(b.centre(i, j, k), 0.5 * h, top, r0, 2, 16);
    }
    flow.set_two_phase(c, [1000.0, 1000.0], [mu, mu], 0.05);
    let grains = Grains::new(Shape::Disk { length: h });
    let (sys, volume) = run_drop(flow, grains, centre, r, theta_deg, held, t_end);
    let points: Vec<[f64; 2]> = interface_points(&sys, centre, r, 2).iter().map(|p| [p[0], p[1]]).collect();
    let (fit, rho) = fit_circle(&points);
    let d = ((fit[0] - centre[0]).powi(2) + (fit[1] - centre[1]).powi(2)).sqrt();
    GrainDrop { apparent: drop_angle_on_disk(r, rho, d).to_degrees(), area_change: volume }
}

/// The drop in `flow` on the one grain of `grains` (its shape), radius `r` about `centre`, at
/// `theta_deg`, fixed (`held`) or a mobile grain of 1e9 kg/m3, run to `t_end`: the coupled
/// system and the drop's volume change (end over start, minus 1).
#[allow(clippy::too_many_arguments)]
fn run_drop(
    flow: FlowSolver,
    mut grains: Grains,
    centre: [f64; 3],
    r: f64,
    theta_deg: f64,
    held: bool,
    t_end: f64,
) -> (crate::CoupledSystem, f64) {
    grains.push(centre, r, if held { 1000.0 } else { 1e9 }, 0).expect("grain");
    grains.contact_angle[0] = theta_deg.to_radians();
    let mode = if held { Mobility::Fixed } else { Mobility::Mobile };
    let mut sys = couple(flow, grains, vec![], mode, ForcingKind::Ghost, true);
    let start = sys.flow.phase_volume();
    while sys.flow.time < t_end {
        let dt = sys.stable_dt();
        sys.step(dt);
    }
    let change = sys.flow.phase_volume() / start - 1.0;
    (sys, change)
}

/// The centres of the PLIC interface (`dims`-D) of the cells holding 1e-3 to 1 - 1e-3 of
/// phase 1 whose centres lie more than two cells from the grain of radius `r` about `centre`.
fn interface_points(sys: &crate::CoupledSystem, centre: [f64; 3], r: f64, dims: usize) -> Vec<[f64; 3]> {
    let b = &sys.flow.dom.block;
    let h = b.h;
    let tp = sys.flow.two_phase.as_ref().expect("two-phase");
    let s3 = b.stride();
    let mut points = Vec::new();
    for (i, j, k) in b.owned() {
        let id = b.idx(i, j, k);
        let x = b.centre(i, j, k);
        let from_grain = (0..dims).map(|a| (x[a] - centre[a]).powi(2)).sum::<f64>().sqrt() - r;
        if tp.c[id] > 1e-3 && tp.c[id] < 1.0 - 1e-3 && from_grain > 2.0 * h {
            let plane = Plane::from_fraction(myc_normal(&tp.c, id, s3, dims), tp.c[id]);
            if let Some(p) = plane.interface_centre(dims) {
                points.push([0, 1, 2].map(|a| x[a] + (p[a] - 0.5) * h));
            }
        }
    }
    points
}

/// The drop of the module doc on a sphere (3D), `per_radius` cells per r0, the same fluids,
/// run to `t_end` s; `held`: a fixed grain, else a mobile grain a million times denser than
/// the fluids. The sphere (R = 2 r0) has its centre on the floor of a box
/// 7 r0 wide and 5 r0 high, walls all round, its centre on a vertex of the cells and its top
/// on a face between two layers; the drop (a ball of r0 about the sphere's top) spreads over
/// the upper half. The apparent angle comes from the sphere fitted to the PLIC interface of
/// the cells more than two cells from the grain (two intersecting spheres meet at the angle
/// of [`drop_angle_on_disk`] in every plane through their centres).
pub fn drop_on_sphere(theta_deg: f64, per_radius: f64, t_end: f64, held: bool) -> GrainDrop {
    let (r0, r) = (1e-3, 2e-3);
    let h = r0 / per_radius;
    let cells = |len: f64| (len / h).round() as usize;
    let (nx, nz) = (2 * cells(3.5 * r0), cells(r + 3.0 * r0));
    let size = [nx as f64 * h, nx as f64 * h, nz as f64 * h];
    let centre = [0.5 * size[0], 0.5 * size[1], 0.0];
    let params = FlowParams { dt_max: 1e-3, theta: 1.0, ..Default::default() };
    let mu = 0.1;
    let mut flow = FlowSolver::new(domain(size, [nx, nx, nz], [Wall; 6]), 1000.0, mu, params);
    let b = flow.dom.block.clone();
    let top = [centre[0], centre[1], r];
    let mut c = vec![0.0; b.len()];
    for (i, j, k) in b.owned() {
        c[b.idx(i, j, k)] = wetpack_grid::geometry::ball_fraction(b.centre(i, j, k), 0.5 * h, top, r0, 3, 8);
    }
    flow.set_two_phase(c, [1000.0, 1000.0], [mu, mu], 0.05);
    let (sys, volume) = run_drop(flow, Grains::new(Shape::Sphere), centre, r, theta_deg, held, t_end);
    let apparent = fit_sphere(&interface_points(&sys, centre, r, 3)).map_or(f64::NAN, |(fit, rho)| {
        let d = (0..3).map(|a| (fit[a] - centre[a]).powi(2)).sum::<f64>().sqrt();
        drop_angle_on_disk(r, rho, d).to_degrees()
    });
    GrainDrop { apparent, area_change: volume }
}

/// Rows: the apparent angle of a drop on a fixed disk at 30, 60, 90, 120 and 150 degrees, and
/// on the immovable mobile disk at 30 and 150, 16 cells per drop radius, after 40 capillary
/// times (0.18 s), within 1 % of the angle or 0.5 degree. Measured on the fixed disk, with the
/// ghost fluxes and the local correction of docs/method.md section 3 ("The colour at grain
/// surfaces") and the slip at its contact lines ("Slip at grain contact lines"): 39.4, 60.1,
/// 90.3, 120.1 and 151.4 (all but 30 pass, the 150 degree drop still receding: 151.6 at
/// 0.36 s; 39.3 for 30 before the fixed grains' non-wetting bound; 33.6, 60.1, 90.3, 104.3
/// and 144.4 without the slip), the area kept to 1e-10; on the mobile disk (no slip): 33.2 and
/// 148.75 (30 fails; 33.6 and 148.45 before the surface cells far from their contact were
/// bounded; 33.7 and 148.6 with the global correction of moving grains' colour before the
/// band). With the banks the fixed disk's drops had
/// stopped at 57.0 for 30 and 77.9 for 150.
pub fn drop_on_disk_checks() -> Vec<Check> {
    drop_rows("drop_on_disk", "disk", 16.0, drop_on_disk)
}

/// The rows `case` of a drop on a `grain` (its shape's name) run by `run(theta, per_radius,
/// t_end, held)` to 0.18 s at `per_radius` cells per drop radius: fixed at 30, 60, 90, 120
/// and 150 degrees, immovable mobile at 30 and 150, each within 1 % of the angle or 0.5 degree.
fn drop_rows(case: &str, grain: &str, per_radius: f64, run: fn(f64, f64, f64, bool) -> GrainDrop) -> Vec<Check> {
    let runs = [30.0, 60.0, 90.0, 120.0, 150.0].map(|t| (t, true)).into_iter().chain([(30.0, false), (150.0, false)]);
    runs.map(|(theta, held)| {
        let d = run(theta, per_radius, 0.18, held);
        let kind = if held { "fixed" } else { "immovable mobile" };
        Check::scaled(
            case,
            &format!(
                "theta {theta}: apparent angle of a drop on a {kind} {grain}, {per_radius} cells per drop radius (deg)"
            ),
            d.apparent,
            theta,
            1.0,
            wetpack_fluid::verification::apparent::angle_tolerance(theta),
        )
    })
    .collect()
}

/// Rows: the apparent angle of a drop on a fixed sphere ([`drop_on_sphere`]) at 30, 60, 90,
/// 120 and 150 degrees, and on the immovable mobile sphere at 30 and 150, 8 cells per drop
/// radius (16 per sphere radius), after 40 capillary times (0.18 s), within 1 % of the angle
/// or 0.5 degree; about ten minutes a row on one thread. Measured on the fixed sphere: 47.3,
/// 59.8, 87.8, 95.5 and 25.5; before the fixed grains' non-wetting
/// bound 26.4, 59.8, 87.8, 29.9 and 38.6, a drop started at 75.5 degrees spreading over an
/// oil-wet sphere as far as over a water-wet one. With the bound the 120-degree line recedes
/// part of the way and stops; the 150-degree drop still spreads. On the immovable mobile
/// sphere 35.5 and 44.2; see docs/method.md, section 3, "A drop on a sphere (3D)".
pub fn drop_on_sphere_checks() -> Vec<Check> {
    drop_rows("drop_on_sphere", "sphere", 8.0, drop_on_sphere)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The fit returns a sphere through exact points of a cap, and the angle its place gives
    /// is the angle that placed it.
    #[test]
    fn sphere_fit_and_angle_invert_a_drop() {
        let r = 2.0f64;
        for deg in [20.0f64, 60.0, 90.0, 135.0, 170.0] {
            let t = deg.to_radians();
            let rho = 1.1f64;
            let d = (r * r + rho * rho - 2.0 * r * rho * t.cos()).sqrt();
            let c = [0.2 * d, -0.1 * d, (1.0f64 - 0.05).sqrt() * d];
            let mut points = Vec::new();
            for a in 0..12 {
                for q in 0..10 {
                    let (polar, azimuth) = (0.1 + 0.08 * q as f64, 0.5 * a as f64);
                    let dir = [polar.sin() * azimuth.cos(), polar.sin() * azimuth.sin(), polar.cos()];
                    points.push([0, 1, 2].map(|k| c[k] + rho * dir[k]));
                }
            }
            let (fit, fitted) = fit_sphere(&points).expect("a sphere");
            assert!((0..3).all(|k| (fit[k] - c[k]).abs() < 1e-9) && (fitted - rho).abs() < 1e-9, "{deg}");
            let dd = (fit[0] * fit[0] + fit[1] * fit[1] + fit[2] * fit[2]).sqrt();
            assert!((drop_angle_on_disk(r, fitted, dd).to_degrees() - deg).abs() < 1e-6, "{deg}");
        }
        assert!(fit_sphere(&[[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0]]).is_none(), "coplanar");
    }

    /// The fit returns a circle through exact points of an arc, and the angle its place
    /// gives is the angle that placed it.
    #[test]
    fn circle_fit_and_angle_invert_a_drop() {
        let r = 2.0f64;
        for deg in [20.0f64, 60.0, 90.0, 135.0, 170.0] {
            let t = deg.to_radians();
            let rho = 1.1f64;
            let d = (r * r + rho * rho - 2.0 * r * rho * t.cos()).sqrt();
            // The drop's centre d from the disk's, turned off the vertical.
            let (cx, cy) = (0.3 * d, (1.0f64 - 0.09).sqrt() * d);
            let points: Vec<[f64; 2]> =
                (0..40).map(|k| 0.5 + 0.05 * k as f64).map(|a: f64| [cx + rho * a.cos(), cy + rho * a.sin()]).collect();
            let (c, fitted) = fit_circle(&points);
            assert!((c[0] - cx).abs() < 1e-9 && (c[1] - cy).abs() < 1e-9 && (fitted - rho).abs() < 1e-9, "{deg}");
            let dd = (c[0] * c[0] + c[1] * c[1]).sqrt();
            assert!((drop_angle_on_disk(r, fitted, dd).to_degrees() - deg).abs() < 1e-6, "{deg}");
        }
    }
}
