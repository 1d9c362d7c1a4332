//! A sphere settling in a closed box (ten Cate et al. 2002): d = 15 mm, rho_p = 1120 kg/m3, box
//! 100 x 100 x 160 mm, released with its centre 120 mm above the floor. Case E1: rho_f 970,
//! mu 0.373 Pa s (Re 1.5); E4: rho_f 960, mu 0.058 (Re 31.9).
//!
//! The speeds of ten Cate's table, 0.038 and 0.128 m/s, are the terminal speeds in an
//! unbounded fluid that the drag correlation of Abraham (1970), `C_d = 24/9.06^2 (1 +
//! 9.06/sqrt(Re))^2`, gives for these spheres (0.0382 and 0.1281 m/s; [`unbounded_speed`]),
//! not speeds measured in the box: the box's walls hold the sphere below them. The rows
//! compare the largest settling speed in the box with the largest the experiments measured
//! there, the plateau of ten Cate's measured speed against time (digitised): 0.0367 m/s for
//! E1 and 0.1223 m/s for E4 (docs/method.md, "What the coupling is verified against"). E1
//! runs to 1.6 s (at 0.8 s it is still 8 % short of its largest speed), E4 to 1 s.

use super::{couple, domain, fluid, Check};
use crate::forcing::ForcingKind;
use crate::system::Mobility;
use wetpack_dem::{Grains, Shape, Wall};
use wetpack_grid::BoundaryKind::Wall as NoSlip;

/// ten Cate's cases: name, fluid density, viscosity, the largest settling speed measured in
/// the box (m/s).
pub const TEN_CATE: [(&str, f64, f64, f64); 2] = [("E1", 970.0, 0.373, 0.0367), ("E4", 960.0, 0.058, 0.1223)];

/// The sphere's density (kg/m3) and diameter (m).
const SPHERE: (f64, f64) = (1120.0, 0.015);

/// Terminal speed (m/s) of ten Cate's sphere in an unbounded fluid of density `rho_f` and
/// viscosity `mu` by Abraham's drag correlation: the root of
/// `(rho_p - rho_f) V g = C_d(Re) rho_f u^2 pi d^2 / 8` with `C_d = 24/9.06^2 (1 + 9.06/sqrt(Re))^2`
/// and `Re = rho_f u d / mu`, found by bisection (the drag grows with `u`).
pub fn unbounded_speed(rho_f: f64, mu: f64) -> f64 {
    let (rho_p, d) = SPHERE;
    let weight = (rho_p - rho_f) * std::f64::consts::PI * d.powi(3) / 6.0 * 9.81;
    let drag = |u: f64| {
        let re = rho_f * u * d / mu;
        24.0 / (9.06 * 9.06) * (1.0 + 9.06 / re.sqrt()).powi(2) * rho_f * u * u * std::f64::consts::PI * d * d / 8.0
    };
    wetpack_verify::bisect_increasing(drag, weight, 1e-9, 10.0, 200)
}

/// Time, height of the centre (m) and settling speed (m/s) of the sphere, every step, on a
/// grid of edge `h` (it must divide 100 mm and 160 mm), until `t_end`.
pub fn settle(rho_f: f64, mu: f64, h: f64, t_end: f64) -> Vec<(f64, f64, f64)> {
    settle_with(rho_f, mu, h, t_end, crate::system::GRAIN_CFL)
}

/// [`settle`] with the grain's largest surface travel per step `grain_cfl` (cells).
pub fn settle_with(rho_f: f64, mu: f64, h: f64, t_end: f64, grain_cfl: f64) -> Vec<(f64, f64, f64)> {
    let size = [0.1, 0.1, 0.16];
    let cells = size.map(|l| (l / h).round() as usize);
    let mut flow = fluid(domain(size, cells, [NoSlip; 6]), rho_f, mu, 5e-3, [0.0, 0.0, -9.81]);
    flow.params.cfl = 0.4;
    let mut grains = Grains::new(Shape::Sphere);
    grains.push([0.05, 0.05, 0.12], 0.5 * SPHERE.1, SPHERE.0, 0).expect("grain");
    let walls = (0..3)
        .flat_map(|a| {
            let mut n = [0.0; 3];
            n[a] = 1.0;
            let mut far = [0.0; 3];
            far[a] = size[a];
            [
                Wall::Plane { point: [0.0; 3], normal: n, material: 0 },
                Wall::Plane { point: far, normal: n.map(|v| -v), material: 0 },
            ]
        })
        .collect();
    let mut sys = couple(flow, grains, walls, Mobility::Mobile, ForcingKind::Ghost, true);
    sys.params.grain_cfl = grain_cfl;
    let mut out = Vec::new();
    while sys.flow.time < t_end {
        let dt = sys.stable_dt();
        sys.step(dt);
        let g = &sys.dem.grains;
        out.push((sys.flow.time, g.pos[0][2], -g.vel[0][2]));
    }
    out
}

/// Largest settling speed of a trajectory (the terminal speed in the box, before the floor
/// slows the sphere).
pub fn terminal_speed(track: &[(f64, f64, f64)]) -> f64 {
    track.iter().map(|t| t.2).fold(0.0, f64::max)
}

/// One settling trajectory: (time, centre height, settling speed) per step.
pub type Track = Vec<(f64, f64, f64)>;

/// Rows: E1's and E4's largest settling speeds at grid edge `h` against the measured ones,
/// with tolerances `tol` (E1, E4), and the trajectories.
pub fn ten_cate_runs(h: f64, tol: [f64; 2]) -> (Vec<Check>, Vec<(&'static str, Track)>) {
    let mut rows = Vec::new();
    let mut tracks = Vec::new();
    for (&(name, rho, mu, u), tol) in TEN_CATE.iter().zip(tol) {
        let track = settle(rho, mu, h, if name == "E1" { 1.6 } else { 1.0 });
        let quantity = format!("largest settling speed at {:.2} cells per diameter (m/s)", SPHERE.1 / h);
        rows.push(Check::new(&format!("ten_cate_{name}"), &quantity, terminal_speed(&track), u, tol));
        tracks.push((name, track));
    }
    (rows, tracks)
}

/// Rows: E1's and E4's largest settling speeds at grid edge `h` with tolerances `tol` (E1, E4).
pub fn ten_cate(h: f64, tol: [f64; 2]) -> Vec<Check> {
    ten_cate_runs(h, tol).0
}

/// The coarse run of the default tests: 3.75 cells per diameter (h = 4 mm), both within the
/// tolerance recorded for this grid, 10 % (measured +8.4 % for E1, +6.6 % for E4: the coarse
/// sphere settles fast, and the error falls below 5 % at 7.5 cells per diameter).
pub fn ten_cate_coarse() -> Vec<Check> {
    ten_cate(0.004, [0.10, 0.10])
}

/// Grid edge and tolerances of the fine run of `wetpack validate --full`: 7.5 cells per
/// diameter (h = 2 mm), both within 5 %.
pub const TEN_CATE_FINE: (f64, [f64; 2]) = (0.002, [0.05, 0.05]);

/// The fine run's rows.
pub fn ten_cate_fine() -> Vec<Check> {
    ten_cate(TEN_CATE_FINE.0, TEN_CATE_FINE.1)
}

/// Rows of E1's convergence (about 75 minutes on two threads): at 15 cells per diameter
/// (h = 1 mm, 1.6 M cells, run to 1.6 s) within 5 % of the measured 0.0367 m/s, and at 7.5
/// cells per diameter the largest speed with the grain moving at most 0.02 cells per step
/// within 1 % of that at the default 0.05 (both run to 1.2 s). Measured: 0.03509 m/s (-4.4 %;
/// 0.03977, 0.03566 and 0.03509 at 3.75, 7.5 and 15 cells per diameter extrapolate to
/// 0.0350), and 0.03544 against 0.03556 m/s (-0.3 %).
pub fn ten_cate_e1_convergence() -> Vec<Check> {
    let (_, rho, mu, u) = TEN_CATE[0];
    let fine = terminal_speed(&settle(rho, mu, 0.001, 1.6));
    let small = terminal_speed(&settle_with(rho, mu, 0.002, 1.2, 0.02));
    let default = terminal_speed(&settle(rho, mu, 0.002, 1.2));
    vec![
        Check::new("ten_cate_E1", "largest settling speed at 15.00 cells per diameter (m/s)", fine, u, 0.05),
        Check::new(
            "ten_cate_E1_step",
            "largest settling speed at 7.50 cells per diameter, grain_cfl 0.02 against 0.05 (m/s)",
            small,
            default,
            0.01,
        ),
    ]
}

#[cfg(test)]
mod tests {
    use super::unbounded_speed;

    /// ten Cate's four cases (fluid density, viscosity, the speed of their table): Abraham's
    /// unbounded terminal speed reproduces every one to 1 %, so the table's speeds are
    /// unbounded-fluid speeds, not measurements in the box.
    #[test]
    fn table_speeds_are_unbounded_terminal_speeds() {
        for (rho_f, mu, u_table) in
            [(970.0, 0.373, 0.038), (965.0, 0.212, 0.06), (962.0, 0.113, 0.091), (960.0, 0.058, 0.128)]
        {
            let u = unbounded_speed(rho_f, mu);
            assert!((u / u_table - 1.0).abs() < 0.01, "mu {mu}: {u:.5} against {u_table}");
        }
    }
}
