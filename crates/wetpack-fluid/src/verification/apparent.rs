//! The apparent contact angle of a sessile drop, measured from the drop's shape alone: its
//! area (2D) or volume (3D) and the height of the interface next to the axis, fitted by the
//! spherical cap that has both. The imposed angle enters only the solver, never the measure,
//! so a contact line that sticks short of its angle (a pinning window) shows as an error.
//!
//! ```text
//! 2D: A = R^2 (theta - sin theta cos theta),            y(x) = sqrt(R^2 - x^2) - R cos theta
//! 3D: V = pi/3 R^3 (1 - cos theta)^2 (2 + cos theta),   y(r) = sqrt(R^2 - r^2) - R cos theta
//! ```
//! For a given theta the area (volume) fixes R, and the height at the axis column's centre
//! (x = h/2 in 2D, r = h/sqrt(2) in 3D) grows with theta, so theta follows by bisection.

use super::{disk_colour, domain, run_until};
use crate::solver::{FlowParams, FlowSolver};
use rayon::prelude::*;
use wetpack_grid::BoundaryKind;

/// The two fluids of a sessile run (dimensionless: R0 = 1, sigma = 1, phase-1 density 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DropFluids {
    /// Equal fluids, rho 1 and mu 0.1 in both.
    Equal,
    /// The reference fluids, water drop in oil (`cases/sessile.toml`): density ratio 1/0.96,
    /// viscosity ratio 1/34, Ohnesorge number of the oil 0.3.
    WaterInOil,
}

impl DropFluids {
    /// (densities, viscosities) of phase 1 and phase 2.
    pub fn properties(self) -> ([f64; 2], [f64; 2]) {
        match self {
            DropFluids::Equal => ([1.0, 1.0], [0.1, 0.1]),
            DropFluids::WaterInOil => ([1.0, 0.96], [0.3 / 34.0, 0.3]),
        }
    }
}

/// The cap angle (radians) with area or volume `size` (of the whole drop) whose interface
/// stands `y` above the wall at distance `x` from the axis.
pub fn cap_angle(dims: usize, size: f64, x: f64, y: f64) -> f64 {
    let radius = |t: f64| {
        let (s, c) = t.sin_cos();
        if dims == 2 {
            (size / (t - s * c)).sqrt()
        } else {
            (size / (std::f64::consts::PI / 3.0 * (1.0 - c).powi(2) * (2.0 + c))).cbrt()
        }
    };
    let height = |t: f64| {
        let r = radius(t);
        (r * r - x * x).max(0.0).sqrt() - r * t.cos()
    };
    wetpack_verify::bisect_increasing(height, y, 1e-3, std::f64::consts::PI - 1e-3, 100)
}

/// A sessile drop of unit area (2D: the half-disk of radius 1, area pi/2; 3D: the
/// hemisphere, volume 2 pi / 3) with contact angle `theta_deg` on the floor, started as the
/// cap of angle `start_deg` with that area or volume, at `per_radius` cells per unit length.
pub struct SessileRun {
    solver: FlowSolver,
    dims: usize,
}

impl SessileRun {
    /// The drop at t = 0.
    pub fn new(dims: usize, theta_deg: f64, start_deg: f64, per_radius: f64, fluids: DropFluids) -> Self {
        use BoundaryKind::*;
        let theta = theta_deg.to_radians();
        let (r_end, r_start) =
            (super::wetting::cap_radius(dims, theta), super::wetting::cap_radius(dims, start_deg.to_radians()));
        let h = 1.0 / per_radius;
        // Room for both caps (and the flow between): the wider base and the taller top.
        let reach = |r: f64, t: f64| if t >= std::f64::consts::FRAC_PI_2 { r } else { r * t.sin() };
        let half = reach(r_end, theta).max(reach(r_start, start_deg.to_radians())).max(1.0) + 0.5;
        let top = (r_end * (1.0 - theta.cos())).max(r_start * (1.0 - start_deg.to_radians().cos())).max(1.0) + 0.5;
        let cells = |len: f64| (len / h).ceil() as usize;
        let (size, n, bc, axis) = if dims == 2 {
            let nx = 2 * cells(half);
            let ny = cells(top);
            ([nx as f64 * h, ny as f64 * h, h], [nx, ny, 1], [Wall; 6], [0.5 * nx as f64 * h, 0.0, 0.0])
        } else {
            let nx = cells(half);
            let nz = cells(top);
            (
                [nx as f64 * h, nx as f64 * h, nz as f64 * h],
                [nx, nx, nz],
                [Slip, Wall, Slip, Wall, Wall, Wall],
                [0.0; 3],
            )
        };
        let dom = domain(size, n, bc);
        let b = dom.block.clone();
        let wall = dims - 1;
        // The starting cap: a circle (ball) of radius r_start whose centre lies
        // -r_start cos(start) above the wall.
        let mut centre = axis;
        centre[wall] = -r_start * start_deg.to_radians().cos();
        let c = disk_colour(&b, centre, r_start);
        let (rho, mu) = fluids.properties();
        let params = FlowParams { dt_max: 1.0, theta: 0.5, ..Default::default() };
        let mut solver = FlowSolver::new(dom, rho[1], mu[1], params);
        solver.set_two_phase(c, rho, mu, 1.0);
        let mut angle = [None; 6];
        angle[2 * wall] = Some(theta);
        solver.set_wall_angles(angle);
        SessileRun { solver, dims }
    }

    /// Run on to `t` (capillary times).
    pub fn run_to(&mut self, t: f64) {
        run_until(&mut self.solver, t);
    }

    /// The time reached (capillary times).
    pub fn time(&self) -> f64 {
        self.solver.time
    }

    /// The apparent angle now (degrees), from the drop's area or volume and the height of its
    /// axis column ([`cap_angle`]).
    pub fn angle(&self) -> f64 {
        let (s, dims) = (&self.solver, self.dims);
        let b = &s.dom.block;
        let (n, h) = (b.n, b.h);
        let tp = s.two_phase.as_ref().expect("two-phase");
        let mut column = 0.0;
        for (i, j, k) in b.owned() {
            let on_axis = if dims == 2 { i == (n[0] / 2) as isize } else { i == 0 && j == 0 };
            if on_axis {
                column += tp.c[b.idx(i, j, k)] * h;
            }
        }
        let volume = s.phase_volume() / h.powi(3 - dims as i32) * if dims == 3 { 4.0 } else { 1.0 };
        let x = if dims == 2 { 0.5 * h } else { std::f64::consts::FRAC_1_SQRT_2 * h };
        cap_angle(dims, volume, x, column).to_degrees()
    }
}

/// The apparent angle (degrees) of a [`SessileRun`] at `t_end` capillary times.
pub fn apparent_angle(
    dims: usize,
    theta_deg: f64,
    start_deg: f64,
    per_radius: f64,
    fluids: DropFluids,
    t_end: f64,
) -> f64 {
    let mut run = SessileRun::new(dims, theta_deg, start_deg, per_radius, fluids);
    run.run_to(t_end);
    run.angle()
}

/// Capillary times a sessile run is advanced between two looks at its angle.
pub const RELAX_CHUNK: f64 = 40.0;

/// Change of the apparent angle over one [`RELAX_CHUNK`] (degrees) below which a sessile run
/// counts as at rest: a twenty-fifth of the smallest tolerance, 0.5 degree.
pub const RELAXED: f64 = 0.02;

/// The longest a sessile run is given to come to rest (capillary times).
pub const RELAX_LIMIT: f64 = 400.0;

/// The apparent angle (degrees) of a [`SessileRun`] once it has come to rest, and the time it
/// took: run in chunks of [`RELAX_CHUNK`] until the angle changes by less than [`RELAXED`]
/// over one, or to [`RELAX_LIMIT`]. How fast a contact line moves is set by the slip the grid
/// allows it (about half a cell) and by the viscous oil: a water drop in oil receding from
/// 15 to 25 degrees took about 280 capillary times. A line that is stuck stops changing at
/// once and is reported where it stuck.
pub fn relaxed_angle(dims: usize, theta_deg: f64, start_deg: f64, per_radius: f64, fluids: DropFluids) -> (f64, f64) {
    let mut run = SessileRun::new(dims, theta_deg, start_deg, per_radius, fluids);
    run.run_to(RELAX_CHUNK);
    let mut angle = run.angle();
    while run.time() < RELAX_LIMIT - 1e-9 {
        run.run_to(run.time() + RELAX_CHUNK);
        let next = run.angle();
        let change = (next - angle).abs();
        angle = next;
        if change < RELAXED {
            break;
        }
    }
    (angle, run.time())
}

/// The start angles that approach `theta` (degrees) from below and from above: 10 degrees away,
/// or half-way to 0 or 180 where that is nearer.
pub fn approaches(theta: f64) -> [f64; 2] {
    [(theta - 10.0).max(0.5 * theta), (theta + 10.0).min(0.5 * (180.0 + theta))]
}

/// The tolerance of an apparent angle (degrees): 1 % of the angle or 0.5 degree, whichever is
/// larger.
pub fn angle_tolerance(theta: f64) -> f64 {
    (0.01 * theta).max(0.5)
}

/// Rows: the apparent angle of sessile drops (`fluids`, `per_radius` cells per unit radius,
/// once at rest, [`relaxed_angle`]) at each of `angles`, approached from below and from above
/// ([`approaches`]), within [`angle_tolerance`]. Returns the rows and (theta, start, apparent)
/// per run.
pub fn sweep(
    dims: usize,
    angles: &[f64],
    per_radius: f64,
    fluids: DropFluids,
) -> (Vec<super::Check>, Vec<(f64, f64, f64)>) {
    let name = match fluids {
        DropFluids::Equal => format!("wetting_sweep_{dims}d_equal"),
        DropFluids::WaterInOil => format!("wetting_sweep_{dims}d_water_oil"),
    };
    let pairs: Vec<(f64, f64)> = angles.iter().flat_map(|&t| approaches(t).map(|s| (t, s))).collect();
    let rested: Vec<(f64, f64)> =
        pairs.par_iter().map(|&(theta, start)| relaxed_angle(dims, theta, start, per_radius, fluids)).collect();
    let mut rows = Vec::new();
    let mut runs = Vec::new();
    for (&(theta, start), &(a, t)) in pairs.iter().zip(&rested) {
        let what = format!(
            "theta {theta} from {start}: apparent angle at {per_radius} cells per radius, at rest by t = {t:.0} (deg)"
        );
        rows.push(super::Check::scaled(&name, &what, a, theta, 1.0, angle_tolerance(theta)));
        runs.push((theta, start, a));
    }
    (rows, runs)
}

/// The default run's rows: a 2D water drop in oil at 16 cells per radius, approached from
/// below and from above ([`approaches`]), each within [`angle_tolerance`] once at rest: at 50
/// degrees, where the window of stuck angles was widest (46.2 to 52.3 degrees before the wall
/// ghosts were anchored at the boundary layer's height crossing), and where a receding line
/// stuck while the contact-line cell's own curvature bent the ghosts: water receding at 35
/// degrees (from 25 it stopped at 25.6) and oil receding at 155 (from 165 the drop stopped at
/// 166.9).
pub fn pinning_window() -> Vec<super::Check> {
    sweep(2, &[35.0, 50.0, 155.0], 16.0, DropFluids::WaterInOil).0
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The measure inverts the cap exactly: the area and the height at x of a known cap give
    /// its angle back.
    #[test]
    fn cap_angle_inverts_the_cap() {
        for deg in [10.0f64, 45.0, 90.0, 135.0, 170.0] {
            let t = deg.to_radians();
            let (r, x) = (1.7f64, 0.05f64);
            let y = (r * r - x * x).sqrt() - r * t.cos();
            let area = r * r * (t - t.sin() * t.cos());
            assert!((cap_angle(2, area, x, y).to_degrees() - deg).abs() < 1e-9, "2D {deg}");
            let vol = std::f64::consts::PI / 3.0 * r.powi(3) * (1.0 - t.cos()).powi(2) * (2.0 + t.cos());
            assert!((cap_angle(3, vol, x, y).to_degrees() - deg).abs() < 1e-9, "3D {deg}");
        }
    }
}
