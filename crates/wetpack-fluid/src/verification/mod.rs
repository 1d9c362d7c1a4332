//! Verification scenarios of the flow solver (shared REFERENCES): plane Poiseuille and
//! square-duct flow, the Taylor-Green vortex's convergence order, the lid-driven cavity against
//! Ghia, Ghia & Shin (1982), and radial flow between plates against the Hele-Shaw law.

pub mod analytic;
pub mod apparent;
pub mod bubble;
pub mod capillary_step;
pub mod capillary_wave;
pub mod drops;
pub mod gap;
pub mod wetting;

use crate::domain::{FlowDomain, InletShape, InletSpec};
use crate::solver::{FlowParams, FlowSolver};
use wetpack_grid::{Block, BoundaryKind, CellMask, Face, FaceBoundaries};
pub use wetpack_verify::Check;

pub(crate) fn domain(size: [f64; 3], cells: [usize; 3], bc: [BoundaryKind; 6]) -> FlowDomain {
    let block = Block::single(size, cells, [0.0; 3]).expect("valid grid");
    let mask = CellMask::all_open(&block);
    FlowDomain::new(block, FaceBoundaries(bc), [[0.0; 3]; 6], &mask, false, &[], 0.0).expect("valid domain")
}

/// Run to steady state: until max|du|/dt < `tol` or `t_max`; returns the steps taken.
fn run_steady(s: &mut FlowSolver, t_max: f64, tol: f64) -> u64 {
    let mut prev = s.u.clone();
    while s.time < t_max {
        let dt = s.stable_dt(f64::MAX);
        s.step(dt);
        if s.steps.is_multiple_of(20) {
            let mut change: f64 = 0.0;
            for a in 0..s.dom.dims {
                for (x, y) in s.u[a].iter().zip(&prev[a]) {
                    change = change.max((x - y).abs());
                }
                prev[a].copy_from_slice(&s.u[a]);
            }
            if change / (20.0 * dt) < tol {
                break;
            }
        }
    }
    s.steps
}

/// Plane Poiseuille flow driven by a body force g between no-slip plates 16 cells apart:
/// u(y) = g y (H - y) / (2 nu). Error max|u - exact| / u_max.
pub fn plane_poiseuille() -> Vec<Check> {
    use BoundaryKind::*;
    let dom = domain([0.25, 1.0, 0.0625], [4, 16, 1], [Periodic, Periodic, Wall, Wall, Wall, Wall]);
    let params = FlowParams { gravity: [1.0, 0.0, 0.0], dt_max: 0.05, theta: 1.0, ..Default::default() };
    let mut s = FlowSolver::new(dom, 1.0, 1.0, params);
    run_steady(&mut s, 20.0, 1e-10);
    let b = &s.dom.block;
    let umax = 0.125;
    let mut err: f64 = 0.0;
    for (i, j, k) in b.owned() {
        let y = b.centre(i, j, k)[1];
        err = err.max((s.u[0][b.idx(i, j, k)] - 0.5 * y * (1.0 - y)).abs());
    }
    vec![Check::at_most("poiseuille_plane", "max |u - exact| / u_max (16 cells across)", err / umax, 0.005)]
}

/// Square duct of side a = 1 (16 x 16 cells), series solution
/// u = 4 g a^2 / (nu pi^3) sum_(n odd) n^-3 [1 - cosh(n pi (z - a/2)) / cosh(n pi / 2)] sin(n pi y).
pub fn square_duct() -> Vec<Check> {
    use BoundaryKind::*;
    let dom = domain([0.25, 1.0, 1.0], [4, 16, 16], [Periodic, Periodic, Wall, Wall, Wall, Wall]);
    let params = FlowParams { gravity: [1.0, 0.0, 0.0], dt_max: 0.05, theta: 1.0, ..Default::default() };
    let mut s = FlowSolver::new(dom, 1.0, 1.0, params);
    run_steady(&mut s, 20.0, 1e-10);
    let exact = |y: f64, z: f64| {
        let pi = std::f64::consts::PI;
        let mut u = 0.0;
        for n in (1..400).step_by(2) {
            let nf = n as f64;
            u += (1.0 - (nf * pi * (z - 0.5)).cosh() / (nf * pi / 2.0).cosh()) * (nf * pi * y).sin() / nf.powi(3);
        }
        4.0 / pi.powi(3) * u
    };
    let b = &s.dom.block;
    let umax = exact(0.5, 0.5);
    let mut err: f64 = 0.0;
    for (i, j, k) in b.owned() {
        let c = b.centre(i, j, k);
        err = err.max((s.u[0][b.idx(i, j, k)] - exact(c[1], c[2])).abs());
    }
    vec![Check::at_most("poiseuille_duct", "max |u - exact| / u_max (16 x 16 cells)", err / umax, 0.005)]
}

/// RMS velocity error of the 2D Taylor-Green vortex at t = 1 on an n x n periodic grid
/// (nu = 0.05, CFL 0.5, Crank-Nicolson viscosity).
pub fn taylor_green_error(n: usize) -> f64 {
    use BoundaryKind::*;
    let l = std::f64::consts::TAU;
    let dom = domain([l, l, l / n as f64], [n, n, 1], [Periodic, Periodic, Periodic, Periodic, Wall, Wall]);
    let nu = 0.05;
    let params = FlowParams { dt_max: 1.0, theta: 0.5, poisson_tol: 1e-12, viscous_tol: 1e-12, ..Default::default() };
    let mut s = FlowSolver::new(dom, 1.0, nu, params);
    let b = s.dom.block.clone();
    let h = b.h;
    let exact = |x: f64, y: f64, t: f64| {
        let f = (-2.0 * nu * t).exp();
        ((x).sin() * (y).cos() * f, -(x).cos() * (y).sin() * f, 0.25 * ((2.0 * x).cos() + (2.0 * y).cos()) * f * f)
    };
    for (i, j, k) in b.owned() {
        let id = b.idx(i, j, k);
        let (x, y) = ((i as f64 + 0.5) * h, (j as f64 + 0.5) * h);
        s.u[0][id] = exact(i as f64 * h, y, 0.0).0;
        s.u[1][id] = exact(x, j as f64 * h, 0.0).1;
        s.p[id] = exact(x, y, 0.0).2;
    }
    s.enforce_walls();
    let steps = (1.0 / (0.5 * h)).ceil() as usize;
    let dt = 1.0 / steps as f64;
    for _ in 0..steps {
        s.step(dt);
    }
    let mut e2 = 0.0;
    let mut cnt = 0.0;
    for (i, j, k) in b.owned() {
        let id = b.idx(i, j, k);
        let (x, y) = ((i as f64 + 0.5) * h, (j as f64 + 0.5) * h);
        e2 +=
            (s.u[0][id] - exact(i as f64 * h, y, 1.0).0).powi(2) + (s.u[1][id] - exact(x, j as f64 * h, 1.0).1).powi(2);
        cnt += 2.0;
    }
    (e2 / cnt).sqrt()
}

/// Observed order of the Taylor-Green velocity error between 32^2 and 64^2 (and 16^2 to 32^2).
pub fn taylor_green() -> Vec<Check> {
    let e = [taylor_green_error(16), taylor_green_error(32), taylor_green_error(64)];
    let o1 = (e[0] / e[1]).log2();
    let o2 = (e[1] / e[2]).log2();
    vec![
        Check::at_least(
            "taylor_green",
            &format!("observed order 16->32 (RMS errors {:.2e}, {:.2e})", e[0], e[1]),
            o1,
            1.8,
        ),
        Check::at_least(
            "taylor_green",
            &format!("observed order 32->64 (RMS errors {:.2e}, {:.2e})", e[1], e[2]),
            o2,
            1.8,
        ),
    ]
}

const GHIA_Y: [f64; 17] = [
    1.0, 0.9766, 0.9688, 0.9609, 0.9531, 0.8516, 0.7344, 0.6172, 0.5, 0.4531, 0.2813, 0.1719, 0.1016, 0.0703, 0.0625,
    0.0547, 0.0,
];
const GHIA_X: [f64; 17] = [
    1.0, 0.9688, 0.9609, 0.9531, 0.9453, 0.9063, 0.8594, 0.8047, 0.5, 0.2344, 0.2266, 0.1563, 0.0938, 0.0781, 0.0703,
    0.0625, 0.0,
];
const GHIA_U100: [f64; 17] = [
    1.0, 0.84123, 0.78871, 0.73722, 0.68717, 0.23151, 0.00332, -0.13641, -0.20581, -0.21090, -0.15662, -0.10150,
    -0.06434, -0.04775, -0.04192, -0.03717, 0.0,
];
const GHIA_V100: [f64; 17] = [
    0.0, -0.05906, -0.07391, -0.08864, -0.10313, -0.16914, -0.22445, -0.24533, 0.05454, 0.17527, 0.17507, 0.16077,
    0.12317, 0.10890, 0.10091, 0.09233, 0.0,
];
const GHIA_U1000: [f64; 17] = [
    1.0, 0.65928, 0.57492, 0.51117, 0.46604, 0.33304, 0.18719, 0.05702, -0.06080, -0.10648, -0.27805, -0.38289,
    -0.29730, -0.22220, -0.20196, -0.18109, 0.0,
];
const GHIA_V1000: [f64; 17] = [
    0.0, -0.21388, -0.27669, -0.33714, -0.39188, -0.51550, -0.42665, -0.31966, 0.02526, 0.32235, 0.33075, 0.37095,
    0.32627, 0.30353, 0.29012, 0.27485, 0.0,
];

/// Linear interpolation of `values` sampled at `(k + 1/2) h` (with `wall` at both ends).
fn sample(values: &[f64], h: f64, at: f64, lo_wall: f64, hi_wall: f64) -> f64 {
    let n = values.len();
    let s = at / h - 0.5;
    if s <= 0.0 {
        return lo_wall + (values[0] - lo_wall) * (at / (0.5 * h));
    }
    if s >= (n - 1) as f64 {
        return hi_wall + (values[n - 1] - hi_wall) * ((1.0 - at) / (0.5 * h));
    }
    let k = s.floor() as usize;
    let f = s - k as f64;
    values[k] * (1.0 - f) + values[k + 1] * f
}

/// Lid-driven cavity at Reynolds number `re` on n x n cells: centreline velocities at Ghia's
/// points, errors relative to the lid speed, tolerance 2 %.
pub fn cavity(re: u32, n: usize) -> Vec<Check> {
    use BoundaryKind::*;
    let block = Block::single([1.0, 1.0, 1.0 / n as f64], [n, n, 1], [0.0; 3]).expect("grid");
    let mask = CellMask::all_open(&block);
    let mut wall_velocity = [[0.0; 3]; 6];
    wall_velocity[Face::YMax as usize] = [1.0, 0.0, 0.0];
    let dom = FlowDomain::new(block, FaceBoundaries([Wall; 6]), wall_velocity, &mask, false, &[], 0.0).expect("domain");
    let params = FlowParams { dt_max: 1.0, theta: 0.5, ..Default::default() };
    let mut s = FlowSolver::new(dom, 1.0, 1.0 / re as f64, params);
    let t_max = if re <= 100 { 40.0 } else { 120.0 };
    run_steady(&mut s, t_max, 1e-6);
    let b = &s.dom.block;
    let h = b.h;
    let mid = (n / 2) as isize;
    // u on the vertical centreline x = 1/2 (faces i = n/2), v on y = 1/2 (faces j = n/2).
    let ucol: Vec<f64> = (0..n as isize).map(|j| s.u[0][b.idx(mid, j, 0)]).collect();
    let vrow: Vec<f64> = (0..n as isize).map(|i| s.u[1][b.idx(i, mid, 0)]).collect();
    let (ur, vr) = if re <= 100 { (GHIA_U100, GHIA_V100) } else { (GHIA_U1000, GHIA_V1000) };
    let case = format!("cavity_re{re}");
    let mut c = Vec::new();
    let (mut eu, mut ev): (f64, f64) = (0.0, 0.0);
    for k in 1..16 {
        eu = eu.max((sample(&ucol, h, GHIA_Y[k], 0.0, 1.0) - ur[k]).abs());
        ev = ev.max((sample(&vrow, h, GHIA_X[k], 0.0, 0.0) - vr[k]).abs());
    }
    c.push(Check::at_most(&case, &format!("max |u - Ghia| / U_lid on x = 0.5 ({n}^2)"), eu, 0.02));
    c.push(Check::at_most(&case, &format!("max |v - Ghia| / U_lid on y = 0.5 ({n}^2)"), ev, 0.02));
    c
}

/// Radial flow between plates: gap H = 1 resolved by 8 cells, cell radius 9 H, inlet disk of
/// radius 1 on the bottom plate at the centre, pressure outlet at the rim. Gap-averaged
/// pressure drop between r = 4 and 6 against 6 mu Q ln(r2/r1) / (pi H^3).
pub fn hele_shaw_radial() -> Vec<Check> {
    use BoundaryKind::*;
    let (r_cell, n_gap) = (9.0, 8usize);
    let h = 1.0 / n_gap as f64;
    let n = (2.0 * r_cell / h).round() as usize;
    let block = Block::single([2.0 * r_cell, 2.0 * r_cell, 1.0], [n, n, n_gap], [0.0; 3]).expect("grid");
    let mask = CellMask::cylinder_z(&block, [r_cell, r_cell], r_cell, 6);
    let inlet = InletSpec {
        face: Face::ZMin,
        shape: InletShape::Disk { centre: [r_cell, r_cell], radius: 1.0 },
        flow_rate: 1.0,
    };
    let dom =
        FlowDomain::new(block, FaceBoundaries([Wall; 6]), [[0.0; 3]; 6], &mask, true, &[inlet], 0.0).expect("domain");
    let params = FlowParams { dt_max: 0.5, theta: 1.0, ..Default::default() };
    let mut s = FlowSolver::new(dom, 1.0, 1.0, params);
    run_steady(&mut s, 30.0, 1e-5);
    let (r1, r2) = (4.0, 6.0);
    let dp = ring_pressure(&s, [r_cell, r_cell], r1) - ring_pressure(&s, [r_cell, r_cell], r2);
    let exact = 6.0 * 1.0 * 1.0 * (r2 / r1).ln() / std::f64::consts::PI;
    vec![Check::new("hele_shaw_radial", "pressure drop r = 4 -> 6 gaps (Pa)", dp, exact, 0.03)]
}

/// Mean pressure of the cells whose centres lie within half a cell of the circle of radius
/// `r` about `centre` (x, y), Pa.
pub(crate) fn ring_pressure(s: &FlowSolver, centre: [f64; 2], r: f64) -> f64 {
    let b = &s.dom.block;
    let (mut sum, mut cnt) = (0.0, 0.0);
    for (i, j, k) in b.owned() {
        let c = b.centre(i, j, k);
        let rr = ((c[0] - centre[0]).powi(2) + (c[1] - centre[1]).powi(2)).sqrt();
        if (rr - r).abs() < 0.5 * b.h {
            sum += s.p[b.idx(i, j, k)];
            cnt += 1.0;
        }
    }
    sum / cnt
}

/// Advect the shape `inside(x, y)` (cell fractions by 64^2 sub-sampling) on an n x n grid of
/// the unit square with the stream function `psi(x, y, t)` (face velocities from its
/// differences, so the discrete divergence is zero) from 0 to `period` at CFL 0.5 of `umax`.
/// Returns (sum |c(T) - c(0)| h^2, sum c(0) h^2, relative volume error, min c, max c).
fn advect_shape(
    n: usize,
    period: f64,
    umax: f64,
    inside: &dyn Fn(f64, f64) -> bool,
    psi: &dyn Fn(f64, f64, f64) -> f64,
) -> (f64, f64, f64, f64, f64) {
    use crate::boundary::fill_cell_ghosts;
    use crate::vof::advect::VofAdvection;
    use BoundaryKind::*;
    let dom = domain([1.0, 1.0, 1.0 / n as f64], [n, n, 1], [Wall; 6]);
    let b = dom.block.clone();
    let h = b.h;
    let mut c = vec![0.0; b.len()];
    let m = 64;
    for (i, j, k) in b.owned() {
        let ctr = b.centre(i, j, k);
        let mut cnt = 0usize;
        for q in 0..m {
            for p in 0..m {
                let x = ctr[0] - 0.5 * h + (p as f64 + 0.5) * h / m as f64;
                let y = ctr[1] - 0.5 * h + (q as f64 + 0.5) * h / m as f64;
                cnt += inside(x, y) as usize;
            }
        }
        c[b.idx(i, j, k)] = cnt as f64 / (m * m) as f64;
    }
    let c0 = c.clone();
    let mut u = [vec![0.0; b.len()], vec![0.0; b.len()], vec![0.0; b.len()]];
    let set_u = |u: &mut [Vec<f64>; 3], t: f64| {
        let psi = |x: f64, y: f64| psi(x, y, t);
        for j in 0..n as isize {
            for i in 0..=n as isize {
                let (x, y0, y1) = (i as f64 * h, j as f64 * h, (j + 1) as f64 * h);
                u[0][b.idx(i, j, 0)] = -(psi(x, y1) - psi(x, y0)) / h;
            }
        }
        for j in 0..=n as isize {
            for i in 0..n as isize {
                let (y, x0, x1) = (j as f64 * h, i as f64 * h, (i + 1) as f64 * h);
                u[1][b.idx(i, j, 0)] = (psi(x1, y) - psi(x0, y)) / h;
            }
        }
    };
    let steps = (period * umax / (0.5 * h)).ceil() as usize;
    let dt = period / steps as f64;
    let mut adv = VofAdvection::new(&b);
    let mut flux = vec![0.0; b.len()];
    let mut fill = |f: &mut [f64]| fill_cell_ghosts(&dom, f);
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    for s in 0..steps {
        set_u(&mut u, (s as f64 + 0.5) * dt);
        adv.advect(&b, 2, &mut c, &u, dt, &mut fill, None, &mut flux);
        for (i, j, k) in b.owned() {
            let v = c[b.idx(i, j, k)];
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    let (mut l1, mut v0, mut v1) = (0.0, 0.0, 0.0);
    for (i, j, k) in b.owned() {
        let id = b.idx(i, j, k);
        l1 += (c[id] - c0[id]).abs() * h * h;
        v0 += c0[id];
        v1 += c[id];
    }
    (l1, v0 * h * h, (v1 - v0).abs() / v0, lo, hi)
}

/// Rider-Kothe reversed single vortex on an n x n grid: a disk of radius 0.15 at (0.5, 0.75),
/// psi = sin^2(pi x) sin^2(pi y) cos(pi t / T) / pi, T = 3, CFL 0.5. Returns (absolute L1
/// shape error, relative volume error, min c, max c).
pub fn reversed_vortex_error(n: usize) -> (f64, f64, f64, f64) {
    use std::f64::consts::PI;
    let period = 3.0;
    let inside = |x: f64, y: f64| (x - 0.5).powi(2) + (y - 0.75).powi(2) <= 0.15 * 0.15;
    let psi = |x: f64, y: f64, t: f64| (PI * x).sin().powi(2) * (PI * y).sin().powi(2) / PI * (PI * t / period).cos();
    let (l1, _, dv, lo, hi) = advect_shape(n, period, 1.0, &inside, &psi);
    (l1, dv, lo, hi)
}

/// Zalesak's slotted disk (radius 0.15 at (0.5, 0.75), slot 0.05 wide and 0.25 deep) in solid
/// rotation about (0.5, 0.5), one revolution, n x n cells: relative error
/// E1 = sum |c(T) - c(0)| / sum c(0), and the volume error.
pub fn zalesak_error(n: usize) -> (f64, f64) {
    let inside = |x: f64, y: f64| {
        let disk = (x - 0.5).powi(2) + (y - 0.75).powi(2) <= 0.15 * 0.15;
        let slot = (x - 0.5).abs() <= 0.025 && y <= 0.85;
        disk && !slot
    };
    let period = std::f64::consts::TAU;
    // u = -(y - 1/2), v = x - 1/2 from psi = ((x - 1/2)^2 + (y - 1/2)^2) / 2.
    let psi = |x: f64, y: f64, _t: f64| 0.5 * ((x - 0.5).powi(2) + (y - 0.5).powi(2));
    let (l1, vol, dv, _, _) = advect_shape(n, period, 0.5f64.sqrt(), &inside, &psi);
    (l1 / vol, dv)
}

/// Zalesak's disk at 200^2: E1 at most 0.02 (geometric VOF 0.014, MULES 0.06-0.21), volume
/// conserved to 1e-12.
pub fn zalesak() -> Vec<Check> {
    let (e1, dv) = zalesak_error(200);
    vec![
        Check::at_most("zalesak", "relative E1 after one revolution at 200^2", e1, 0.02),
        Check::at_most("zalesak", "relative volume error at 200^2", dv, 1e-12),
    ]
}

/// Reversed vortex at 32, 64, 128 cells: L1 shape error at 128 at most 4e-4 (geometric VOF
/// reference 3.5e-4), volume conserved to 1e-12, c within [0, 1].
pub fn reversed_vortex() -> Vec<Check> {
    let mut c = Vec::new();
    for n in [32usize, 64, 128] {
        let (l1, dv, lo, hi) = reversed_vortex_error(n);
        let reference = match n {
            32 => 6.1e-3,
            64 => 1.5e-3,
            _ => 3.5e-4,
        };
        if n == 128 {
            c.push(Check::at_most("reversed_vortex", "L1 shape error at 128^2 (limit 4e-4)", l1, 4e-4));
        } else {
            c.push(Check::at_most(
                "reversed_vortex",
                &format!("L1 shape error at {n}^2 (geometric VOF {reference:.1e}, limit 2x)"),
                l1,
                2.0 * reference,
            ));
        }
        c.push(Check::at_most("reversed_vortex", &format!("relative volume error at {n}^2"), dv, 1e-12));
        c.push(Check::at_most(
            "reversed_vortex",
            &format!("overshoot max(c) - 1 + undershoot -min(c) at {n}^2"),
            (hi - 1.0).max(0.0) + (-lo).max(0.0),
            1e-12,
        ));
    }
    c
}

/// Laplace pressure of a 2D drop held still (Popinet's geometry: D = 0.8 in a unit box,
/// D/h = 25.6, rho = sigma = 1, mu = 0.1): after 20 steps of dt = 1e-3 the pressure inside
/// minus outside is sigma / R within 1 %, and the balanced-force discretisation leaves the
/// fluid almost at rest.
pub fn laplace_pressure_2d() -> Vec<Check> {
    use crate::boundary::fill_cell_ghosts;
    use crate::tension::curvature::curvature;
    use crate::tension::force::surface_tension_acceleration;
    use BoundaryKind::*;
    let n = 32;
    let dom = domain([1.0, 1.0, 1.0 / n as f64], [n, n, 1], [Wall; 6]);
    let b = dom.block.clone();
    let r = 0.4;
    let mut c = disk_colour(&b, [0.5, 0.5, 0.0], r);
    fill_cell_ghosts(&dom, &mut c);
    let (mut kappa, mut work) = (vec![0.0; b.len()], vec![0.0; b.len()]);
    curvature(&b, 2, &c, [false; 6], &mut kappa, &mut work);
    let params = FlowParams { dt_max: 1e-3, theta: 1.0, ..Default::default() };
    let mut s = FlowSolver::new(dom, 1.0, 0.1, params);
    let len = b.len();
    let mut body = [vec![0.0; len], vec![0.0; len], vec![0.0; len]];
    surface_tension_acceleration(&s.dom, &c, &kappa, 0.0, 1.0, &s.rho, &mut body);
    for (a, v) in body.into_iter().enumerate() {
        s.body_mut(a).copy_from_slice(&v);
    }
    for _ in 0..20 {
        s.step(1e-3);
    }
    let jump = laplace_jump(&b, &s.p, [0.5, 0.5, 0.0], r);
    let umax = crate::diagnostics::max_speed(&s.dom, &s.u);
    vec![
        Check::new("laplace_2d", "pressure jump inside - outside, sigma/R = 2.5 (Pa)", jump, 1.0 / r, 0.01),
        Check::at_most("laplace_2d", "max |u| after 20 steps (m/s; balanced force)", umax, 1e-3),
    ]
}

/// The water-air static drop of REFERENCES: a 2D drop D = 2 mm at the centre of a 10 mm box,
/// N = 128, rho 1000/1.2, mu 1e-3/1.8e-5, sigma 0.072, no gravity, run to t = 0.1 s with the
/// full two-phase step (VOF transport, height-function curvature, balanced-force tension).
/// max|u| must stay below 1e-4 m/s (interFoam leaves 0.09 m/s; balanced-force height-function
/// codes about 3e-6), and the Laplace jump sigma/R = 72 Pa holds within 2 %.
pub fn static_drop_water_air() -> Vec<Check> {
    use BoundaryKind::*;
    let n = 128;
    let l = 0.01;
    let dom = domain([l, l, l / n as f64], [n, n, 1], [Wall; 6]);
    let b = dom.block.clone();
    let r = 0.001;
    let c = disk_colour(&b, [0.005, 0.005, 0.0], r);
    let params = FlowParams { dt_max: 1e-3, theta: 0.5, ..Default::default() };
    let mut s = FlowSolver::new(dom, 1.2, 1.8e-5, params);
    s.set_two_phase(c, [1000.0, 1.2], [1e-3, 1.8e-5], 0.072);
    run_until(&mut s, 0.1);
    let jump = laplace_jump(&b, &s.p, [0.005, 0.005, 0.0], r);
    let final_u = crate::diagnostics::max_speed(&s.dom, &s.u);
    vec![
        Check::at_most("static_drop_water_air", "max |u| at t = 0.1 s, N = 128 (m/s)", final_u, 1e-4),
        Check::new("static_drop_water_air", "Laplace jump at t = 0.1 s, sigma/R = 72 Pa", jump, 72.0, 0.02),
    ]
}

/// Popinet's static drop (2009; Basilisk spurious.c): D = 0.8 in a unit box, rho = sigma = 1,
/// La = sigma rho D / mu^2 = 12000, D/h = 25.6, run to t = D^2/mu with the full two-phase step.
/// Returns (max|u| sqrt(D/sigma) at the end, Laplace jump relative error).
pub fn popinet_static_drop(t_end_fraction: f64) -> (f64, f64) {
    use BoundaryKind::*;
    let n = 32;
    let dom = domain([1.0, 1.0, 1.0 / n as f64], [n, n, 1], [Wall; 6]);
    let b = dom.block.clone();
    let (d, sigma, rho) = (0.8, 1.0, 1.0);
    let mu = (sigma * rho * d / 12000.0f64).sqrt();
    let r = 0.5 * d;
    let c = disk_colour(&b, [0.5, 0.5, 0.0], r);
    let params = FlowParams { dt_max: 1.0, theta: 0.5, ..Default::default() };
    let mut s = FlowSolver::new(dom, rho, mu, params);
    s.set_two_phase(c, [rho, rho], [mu, mu], sigma);
    let t_end = t_end_fraction * d * d / mu;
    run_until(&mut s, t_end);
    let jump = laplace_jump(&b, &s.p, [0.5, 0.5, 0.0], r);
    let umax = crate::diagnostics::max_speed(&s.dom, &s.u);
    (umax * (d / sigma).sqrt(), (jump * r / sigma - 1.0).abs())
}

/// Popinet's static drop at t = D^2/mu: max|u| sqrt(D/sigma) below 1e-10 (best codes ~1e-14)
/// and the Laplace jump within 1 %.
pub fn static_drop_popinet() -> Vec<Check> {
    let (u, e) = popinet_static_drop(1.0);
    vec![
        Check::at_most("static_drop_popinet", "max|u| sqrt(D/sigma) at t = D^2/mu (La 12000, D/h 25.6)", u, 1e-10),
        Check::at_most("static_drop_popinet", "Laplace jump relative error (2 sigma/D)", e, 0.01),
    ]
}

/// Colour of a disk (2D) or ball (3D) of radius `r` about `centre` on the owned cells of `b`.
pub(crate) fn disk_colour(b: &Block, centre: [f64; 3], r: f64) -> Vec<f64> {
    let (dims, depth) = if b.is_2d() { (2, 16) } else { (3, 8) };
    let mut c = vec![0.0; b.len()];
    for (i, j, k) in b.owned() {
        c[b.idx(i, j, k)] = wetpack_grid::geometry::ball_fraction(b.centre(i, j, k), 0.5 * b.h, centre, r, dims, depth);
    }
    c
}

/// Mean pressure of the cells more than 3 cells inside a circle (2D) or sphere of radius `r`
/// minus that of the cells more than 3 cells outside it.
pub(crate) fn laplace_jump(b: &Block, p: &[f64], centre: [f64; 3], r: f64) -> f64 {
    let dims = if b.is_2d() { 2 } else { 3 };
    let (mut pin, mut nin, mut pout, mut nout) = (0.0, 0.0, 0.0, 0.0);
    for (i, j, k) in b.owned() {
        let ctr = b.centre(i, j, k);
        let d = (0..dims).map(|a| (ctr[a] - centre[a]).powi(2)).sum::<f64>().sqrt();
        let v = p[b.idx(i, j, k)];
        if d < r - 3.0 * b.h {
            pin += v;
            nin += 1.0;
        } else if d > r + 3.0 * b.h {
            pout += v;
            nout += 1.0;
        }
    }
    pin / nin - pout / nout
}

/// Advance `s` with its adaptive step, landing exactly on time `t`.
pub(crate) fn run_until(s: &mut FlowSolver, t: f64) {
    while s.time < t - 1e-12 {
        let dt = s.stable_dt(f64::MAX).min(t - s.time);
        s.step(dt);
    }
}
