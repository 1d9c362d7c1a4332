//! Verification of the gap-averaged Hele-Shaw model ([`crate::gap`]): radial flow from a
//! source between plates against the Hele-Shaw law, and the pressure jump of the meniscus
//! across the gap.

use super::analytic::finger::{mclean_saffman, FingerSpeed};
use super::analytic::plate_wave::brinkman_decay_rate;
use super::{ring_pressure, run_steady, Check};
use crate::domain::{FlowDomain, InletShape, InletSpec};
use crate::solver::{FlowParams, FlowSolver};
use wetpack_grid::{Block, BoundaryKind, CellMask, Face, FaceBoundaries};

/// Water and the reference problem's oil: (name, density kg/m3, viscosity Pa s).
pub const REFERENCE_FLUIDS: [(&str, f64, f64); 2] = [("water", 1000.0, 1.0e-3), ("oil", 960.0, 0.34)];

/// Radial flow in the reference cell, gap-averaged: plates `b` = 1 mm apart, rim of radius
/// 5 cm the outlet, Q = 3 ml/min from a 2 mm source disk at the centre, in-plane cells of
/// 0.5 mm. Returns the mean pressure at r = 1.5 cm minus that at r = 3.5 cm and the law's
/// `6 mu Q ln(r2/r1) / (pi b^3)`, Pa.
pub fn radial_averaged(density: f64, viscosity: f64) -> (f64, f64) {
    use BoundaryKind::*;
    let (radius, gap, h, q): (f64, f64, f64, f64) = (0.05, 1.0e-3, 5.0e-4, 3.0e-6 / 60.0);
    let n = (2.0 * radius / h).round() as usize + 4;
    let side = n as f64 * h;
    let block = Block::single([side, side, h], [n, n, 1], [0.0; 3]).expect("grid");
    let centre = [0.5 * side, 0.5 * side];
    let mask = CellMask::cylinder_z(&block, centre, radius, 6);
    let inlet = InletSpec { face: Face::ZMin, shape: InletShape::Disk { centre, radius: 2.0e-3 }, flow_rate: q };
    let dom = FlowDomain::new(block, FaceBoundaries([Wall; 6]), [[0.0; 3]; 6], &mask, true, &[inlet], 0.0)
        .and_then(|d| d.with_gap(gap))
        .expect("domain");
    let params = FlowParams { dt_max: 0.02, theta: 1.0, ..Default::default() };
    let mut s = FlowSolver::new(dom, density, viscosity, params);
    run_steady(&mut s, 2.0, 1e-9);
    let (r1, r2): (f64, f64) = (0.015, 0.035);
    let exact = 6.0 * viscosity * q * (r2 / r1).ln() / (std::f64::consts::PI * gap.powi(3));
    (ring_pressure(&s, centre, r1) - ring_pressure(&s, centre, r2), exact)
}

/// [`radial_averaged`] for both reference fluids, within 1 %.
pub fn radial_averaged_checks() -> Vec<Check> {
    REFERENCE_FLUIDS
        .iter()
        .map(|&(name, rho, mu)| {
            let (dp, exact) = radial_averaged(rho, mu);
            Check::new(
                &format!("hele_shaw_averaged_radial_{name}"),
                "gap-averaged pressure drop r = 1.5 -> 3.5 cm (Pa)",
                dp,
                exact,
                0.01,
            )
        })
        .collect()
}

/// Water and the reference oil (sigma 0.013 N/m) on `dom`: water in the cells whose centre
/// lies at x < `front`, oil elsewhere.
fn water_left_of(dom: FlowDomain, front: f64, params: FlowParams) -> FlowSolver {
    let [(_, rho1, mu1), (_, rho2, mu2)] = REFERENCE_FLUIDS;
    let mut s = FlowSolver::new(dom, rho2, mu2, params);
    let b = &s.dom.block;
    let mut c = vec![0.0; b.len()];
    for (i, j, k) in b.owned() {
        c[b.idx(i, j, k)] = if b.centre(i, j, k)[0] < front { 1.0 } else { 0.0 };
    }
    s.set_two_phase(c, [rho1, rho2], [mu1, mu2], 0.013);
    s
}

/// A flat water-oil interface across a closed channel 4 x 1 mm at 1/16 mm cells, water on
/// the left, gap-averaged with plates `gap` apart at `theta_deg` through water (None: a plain
/// 2D grid), run to `t_end` at the capillary time step with a velocity `seed` (m/s) put on
/// one face at the start. Returns the mean pressure of the water minus that of the oil away
/// from the interface and the largest speed at the end, m/s.
pub fn flat_interface(gap: Option<f64>, theta_deg: f64, seed: f64, t_end: f64) -> (f64, f64) {
    use BoundaryKind::*;
    let n = 16usize;
    let h = 1.0e-3 / n as f64;
    let block = Block::single([4.0e-3, 1.0e-3, h], [4 * n, n, 1], [0.0; 3]).expect("grid");
    let mask = CellMask::all_open(&block);
    let dom = FlowDomain::new(block, FaceBoundaries([Wall; 6]), [[0.0; 3]; 6], &mask, false, &[], 0.0)
        .and_then(|d| match gap {
            Some(g) => d.with_gap(g),
            None => Ok(d),
        })
        .expect("domain");
    let params = FlowParams { dt_max: 1.0e-4, ..Default::default() };
    let mut s = water_left_of(dom, 2.0e-3, params);
    let b = s.dom.block.clone();
    let theta = theta_deg.to_radians();
    s.set_plate_angles(theta, theta);
    let f = b.idx(2 * n as isize + 4, n as isize / 2, 0);
    s.u[0][f] = seed;
    s.u[1][f] = seed;
    while s.time < t_end {
        let dt = s.stable_dt(f64::MAX);
        s.step(dt);
    }
    let mean = |lo: f64, hi: f64| {
        let (mut sum, mut cnt) = (0.0, 0.0);
        for (i, j, k) in b.owned() {
            let x = b.centre(i, j, k)[0];
            if x > lo && x < hi {
                sum += s.p[b.idx(i, j, k)];
                cnt += 1.0;
            }
        }
        sum / cnt
    };
    (mean(0.0, 1.0e-3) - mean(3.0e-3, 4.0e-3), crate::diagnostics::max_speed(&s.dom, &s.u))
}

/// The jump a flat interface across a gap-averaged channel settles to, against
/// `-2 sigma cos(theta) / b` (plates 1 mm apart), and the largest speed left.
pub fn plate_meniscus_jump(theta_deg: f64) -> (f64, f64, f64) {
    let gap = 1.0e-3;
    let (jump, speed) = flat_interface(Some(gap), theta_deg, 0.0, 0.05);
    (jump, -2.0 * 0.013 * theta_deg.to_radians().cos() / gap, speed)
}

/// Water pushing the reference oil at a constant mean speed `speed` (m/s) along a straight
/// strip between plates 1 mm apart at `theta_deg` through water: 14 mm long, water first up
/// to 2 mm, outlet at the far end, run to `t_end` (s). `averaged`: the gap-averaged model on
/// 1/8 mm in-plane cells over a periodic width of four cells; else the gap resolved by 16
/// cells on a 2D grid across it, the plates its y walls. Returns the difference of the mean
/// pressures over the cross-sections at x = 1.5 mm (in the water) and x = 12 mm (in the oil)
/// at the end, Pa: the pressure that pushes the front, without the entrance and exit lengths
/// of the resolved gap (its plug inlet profile costs 2 Pa more in the first gap width).
pub fn strip_front_pressure(theta_deg: f64, averaged: bool, speed: f64, t_end: f64) -> f64 {
    use BoundaryKind::*;
    let (gap, length): (f64, f64) = (1.0e-3, 14.0e-3);
    let theta = theta_deg.to_radians();
    let (h, cells_y) = if averaged { (gap / 8.0, 4) } else { (gap / 16.0, 16) };
    let n_x = (length / h).round() as usize;
    let width = cells_y as f64 * h;
    let block = Block::single([length, width, h], [n_x, cells_y, 1], [0.0; 3]).expect("grid");
    let mask = CellMask::all_open(&block);
    let y_kind = if averaged { Periodic } else { Wall };
    let bc = [Wall, Outlet { pressure: 0.0 }, y_kind, y_kind, Wall, Wall];
    let depth = if averaged { gap } else { h };
    let inlet = InletSpec {
        face: Face::XMin,
        shape: InletShape::Rectangle { centre: [0.5 * width, 0.5 * h], size: [width, h] },
        flow_rate: speed * width * depth,
    };
    let dom = FlowDomain::new(block, FaceBoundaries(bc), [[0.0; 3]; 6], &mask, false, &[inlet], 0.0)
        .and_then(|d| if averaged { d.with_gap(gap) } else { Ok(d) })
        .expect("domain");
    let params = FlowParams { dt_max: 1.0e-3, theta: 1.0, ..Default::default() };
    let mut s = water_left_of(dom, 2.0e-3, params);
    s.set_inlet_colours(&[1.0]);
    if averaged {
        s.set_plate_angles(theta, theta);
    } else {
        let mut walls = [None; 6];
        walls[2] = Some(theta);
        walls[3] = Some(theta);
        s.set_wall_angles(walls);
    }
    while s.time < t_end {
        let dt = s.stable_dt(f64::MAX).min(t_end - s.time);
        s.step(dt);
    }
    section_pressure(&s, 1.5e-3) - section_pressure(&s, 12.0e-3)
}

/// [`strip_front_pressure`] of both models side by side at 60 and 120 degrees, the front
/// pushed at 0.1 mm/s (capillary number 0.0026 in the oil) for 1 s: the averaged pressure
/// within 5 % of the resolved one. Measured: -8.935 against -8.872 Pa at 60 degrees (+0.7 %)
/// and 17.07 against 17.43 Pa at 120 (-2.1 %); at 0.5 s the two differ from these by less
/// than 0.5 %, so the front is steady.
///
/// The averaged model imposes the static angle on the plates. At ten times the speed
/// (1 mm/s, capillary number 0.026) the resolved meniscus meets the plates at a dynamic
/// angle and the averaged pressure is short: 19.93 against 21.07 Pa at 60 degrees (-5.4 %),
/// 45.93 against 49.46 Pa at 120 (-7.1 %); docs/method.md, "Gap-averaged Hele-Shaw model".
pub fn strip_front_checks() -> Vec<Check> {
    [60.0, 120.0]
        .iter()
        .map(|&theta| {
            let averaged = strip_front_pressure(theta, true, 1.0e-4, 1.0);
            let resolved = strip_front_pressure(theta, false, 1.0e-4, 1.0);
            Check::new(
                &format!("hele_shaw_front_{theta:.0}"),
                "pressure pushing a water-oil front at 0.1 mm/s, gap-averaged against 16 cells across the gap (Pa)",
                averaged,
                resolved,
                0.05,
            )
        })
        .collect()
}

/// A capillary wave between plates b = 1 mm apart (gap-averaged): water below the reference
/// oil in a box periodic in x, one wavelength `l` = 1 cm long and 2 cm high (closed at y = 0
/// and 2 cm), `n` cells per wavelength, the interface `y = 1 cm + a0 cos(2 pi x / l)` with
/// `a0` = h/2, plus a zigzag of amplitude `zigzag` (m) alternating from column to column. Run
/// for `t_end` at `dt_factor` times the capillary step between plates
/// ([`crate::timestep::capillary_dt`]). Returns the decay rate of the first
/// Fourier mode of the column heights between `t_end/4` and `t_end` (1/s), the rate of the
/// model's own equations ([`brinkman_decay_rate`]: unbounded fluids; the walls, a wavelength
/// away, change it by `e^(-4 pi)`), and the zigzag's amplitude over its initial one.
pub fn plate_capillary_wave(n: usize, zigzag: f64, dt_factor: f64, t_end: f64) -> (f64, f64, f64) {
    use BoundaryKind::*;
    let (gap, l, sigma) = (1.0e-3f64, 0.01f64, 0.013);
    let h = l / n as f64;
    let block = Block::single([l, 2.0 * l, h], [n, 2 * n, 1], [0.0; 3]).expect("grid");
    let mask = CellMask::all_open(&block);
    let bc = [Periodic, Periodic, Wall, Wall, Wall, Wall];
    let dom = FlowDomain::new(block, FaceBoundaries(bc), [[0.0; 3]; 6], &mask, false, &[], 0.0)
        .and_then(|d| d.with_gap(gap))
        .expect("domain");
    let [(_, rho1, mu1), (_, rho2, mu2)] = REFERENCE_FLUIDS;
    let params = FlowParams { dt_max: 1.0, theta: 1.0, ..Default::default() };
    let mut s = FlowSolver::new(dom, rho2, mu2, params);
    let b = s.dom.block.clone();
    let k = std::f64::consts::TAU / l;
    let a0 = 0.5 * h;
    let height = |i: isize| l + a0 * (k * (i as f64 + 0.5) * h).cos() + if i % 2 == 0 { zigzag } else { -zigzag };
    let mut c = vec![0.0; b.len()];
    for (i, j, kk) in b.owned() {
        let (lo, hi) = (j as f64 * h, (j + 1) as f64 * h);
        c[b.idx(i, j, kk)] = ((height(i) - lo) / (hi - lo)).clamp(0.0, 1.0);
    }
    s.set_two_phase(c, [rho1, rho2], [mu1, mu2], sigma);
    let columns = |s: &FlowSolver| -> Vec<f64> {
        let c = &s.two_phase.as_ref().expect("two-phase").c;
        (0..n as isize).map(|i| (0..2 * n as isize).map(|j| c[b.idx(i, j, 0)]).sum::<f64>() * h).collect()
    };
    let cosine = |y: &[f64]| {
        2.0 / n as f64 * y.iter().enumerate().map(|(i, v)| v * (k * (i as f64 + 0.5) * h).cos()).sum::<f64>()
    };
    let alternating =
        |y: &[f64]| y.iter().enumerate().map(|(i, v)| if i % 2 == 0 { *v } else { -*v }).sum::<f64>() / n as f64;
    let zig0 = alternating(&columns(&s));
    let plates = crate::timestep::CapillaryDamping { plates: Some(gap), ..crate::timestep::CapillaryDamping::NONE };
    let bound = crate::timestep::capillary_dt(h, [rho1, rho2], [mu1, mu2], sigma, plates);
    let mut first = None;
    while s.time < t_end {
        let dt = (dt_factor * bound).min(t_end - s.time);
        s.step(dt);
        if first.is_none() && s.time >= 0.25 * t_end {
            first = Some((s.time, cosine(&columns(&s))));
        }
    }
    let y = columns(&s);
    let (t1, a1) = first.expect("a quarter of the run");
    let rate = (a1 / cosine(&y)).ln() / (s.time - t1);
    let zig = if zig0 != 0.0 { alternating(&y) / zig0 } else { 0.0 };
    (rate, brinkman_decay_rate(k, gap, sigma, [mu1, mu2]), zig)
}

/// [`plate_capillary_wave`] at the capillary step between plates, which is 2.9 times
/// Brackbill's at 16 cells per wavelength (0.625 mm cells, 1 mm gap): the rate at 32 cells per
/// wavelength within 2 % of the Darcy-Brinkman rate (measured -1.1 %; -4.2 % at 16, -0.3 % at
/// 64); at 16 cells the rate at that step within 0.5 % of the rate at a quarter of it; and a
/// grid-scale zigzag, stepped at twice the step, shrunk to at most 1 % after 2 s (measured
/// 3e-6; it still decays at three times the step).
pub fn plate_capillary_wave_checks() -> Vec<Check> {
    let (rate, exact, _) = plate_capillary_wave(32, 0.0, 1.0, 2.0);
    let (coarse, _, _) = plate_capillary_wave(16, 0.0, 1.0, 2.0);
    let (small_step, _, _) = plate_capillary_wave(16, 0.0, 0.25, 2.0);
    let (_, _, zigzag) = plate_capillary_wave(16, 1.0e-5, 2.0, 2.0);
    vec![
        Check::new(
            "plate_capillary_wave",
            "decay rate of a 1 cm capillary wave between plates 1 mm apart, 32 cells per wavelength (1/s)",
            rate,
            exact,
            0.02,
        ),
        Check::new(
            "plate_capillary_wave_step",
            "decay rate at the capillary step between plates against a quarter of it, 16 cells per wavelength (1/s)",
            coarse,
            small_step,
            0.005,
        ),
        Check::at_most(
            "plate_capillary_wave_zigzag",
            "grid-scale zigzag after 2 s at twice the capillary step, over its start",
            zigzag.abs(),
            0.01,
        ),
    ]
}

/// A Saffman-Taylor finger in the gap-averaged model: water displacing the reference oil
/// (viscosity ratio 1/340) along a channel of width W = 2 cm between slip walls, plates
/// b = 1 mm apart, `n` cells across W, 6 W long, at the mean speed V that gives
/// `1/B = 12 Ca (W/b)^2` (`Ca = mu_oil V / sigma`; with the finger's own speed `V / lambda`,
/// the usual definition, 1/B is `1/lambda` times larger). The water starts up to 0.5 W with a
/// Gaussian bump of 0.1 W at the centre line, and is injected across the whole inlet end;
/// the run stops when the finger tip reaches 4.5 W. Returns the relative finger width
/// lambda: the water's share of the cross-sections from 1.5 W to 0.5 W behind the tip.
/// The width is steady by then: with the tip stopped at 3.5 W or 7.5 W (in a channel 9 W
/// long) it differs by 0.15 % and 0.0 % at 1/B = 100.
pub fn saffman_taylor(inverse_b: f64, n: usize) -> f64 {
    saffman_taylor_in(inverse_b, n, 6.0, 4.5)
}

/// [`saffman_taylor`] in a channel `length` channel widths long, stopped when the tip
/// reaches `stop` widths.
pub fn saffman_taylor_in(inverse_b: f64, n: usize, length: f64, stop: f64) -> f64 {
    use BoundaryKind::*;
    let (gap, width, sigma, mu) = (1.0e-3f64, 0.02f64, 0.013, 0.34);
    let h = width / n as f64;
    let cells_x = (length * n as f64).round() as usize;
    let length = length * width;
    let speed = inverse_b * sigma / (12.0 * mu * (width / gap).powi(2));
    let block = Block::single([length, width, h], [cells_x, n, 1], [0.0; 3]).expect("grid");
    let mask = CellMask::all_open(&block);
    let bc = [Wall, Outlet { pressure: 0.0 }, Slip, Slip, Wall, Wall];
    let inlet = InletSpec {
        face: Face::XMin,
        shape: InletShape::Rectangle { centre: [0.5 * width, 0.5 * h], size: [width, h] },
        flow_rate: speed * width * gap,
    };
    let dom = FlowDomain::new(block, FaceBoundaries(bc), [[0.0; 3]; 6], &mask, false, &[inlet], 0.0)
        .and_then(|d| d.with_gap(gap))
        .expect("domain");
    let params = FlowParams { dt_max: 1.0e-2, theta: 1.0, ..Default::default() };
    let mut s = FlowSolver::new(dom, 960.0, mu, params);
    let b = s.dom.block.clone();
    let front = |y: f64| width * (0.5 + 0.1 * (-((y - 0.5 * width) / (0.15 * width)).powi(2)).exp());
    let mut c = vec![0.0; b.len()];
    let m = 8;
    for (i, j, k) in b.owned() {
        let x = b.centre(i, j, k);
        let mut inside = 0;
        for q in 0..m {
            for p in 0..m {
                let (dx, dy) = ((p as f64 + 0.5) / m as f64 - 0.5, (q as f64 + 0.5) / m as f64 - 0.5);
                inside += (x[0] + dx * h < front(x[1] + dy * h)) as usize;
            }
        }
        c[b.idx(i, j, k)] = inside as f64 / (m * m) as f64;
    }
    s.set_two_phase(c, [1000.0, 960.0], [1.0e-3, mu], sigma);
    s.set_inlet_colours(&[1.0]);
    let water_share = |s: &FlowSolver, i: isize| {
        (0..n as isize).map(|j| s.two_phase.as_ref().unwrap().c[b.idx(i, j, 0)]).sum::<f64>() / n as f64
    };
    let tip = |s: &FlowSolver| (0..cells_x as isize).rev().find(|&i| water_share(s, i) > 1e-3).unwrap_or(0);
    let t_max = 20.0 * length / speed;
    while s.time < t_max && (tip(&s) as f64 + 0.5) * h < stop * width {
        let dt = s.stable_dt(f64::MAX);
        s.step(dt);
    }
    let i_tip = tip(&s);
    let (from, to) = (i_tip - (1.5 * n as f64) as isize, i_tip - (0.5 * n as f64) as isize);
    (from..to).map(|i| water_share(&s, i)).sum::<f64>() / (to - from) as f64
}

/// The rows of the Saffman-Taylor finger: [`saffman_taylor`] with 32 cells across the
/// channel against McLean & Saffman's steady finger ([`mclean_saffman`], 40 terms), its width
/// averaged over the same stretch behind the tip, within 3 % at each of `inverse_b` (mean
/// speed). Measured: +2.1 % at 1/B = 50 and 70, +2.7 % at 100 (+2.2 % with 48 cells); the
/// runs take 140, 50 and 60 s on one core. Where the tip's capillary length `d0 W/2` falls
/// below half a cell the finger comes out too wide: +5.0 % at 200 with 32 cells, and with 64
/// cells +4.5 % at 300, +10 % at 1000, +18 % at 3000 (docs/method.md).
pub fn saffman_taylor_checks(inverse_b: &[f64]) -> Vec<Check> {
    use rayon::prelude::*;
    inverse_b
        .par_iter()
        .map(|&ib| {
            let measured = saffman_taylor(ib, 32);
            let finger = mclean_saffman(ib, FingerSpeed::Mean, 40).expect("McLean-Saffman finger converges");
            Check::new(
                &format!("saffman_taylor_{ib:.0}"),
                &format!(
                    "finger width 0.5-1.5 W behind the tip at 1/B = {ib:.0} by the mean speed ({:.0} by the finger's), 32 cells across",
                    ib / finger.lambda
                ),
                measured,
                finger.mean_width(0.5, 1.5),
                0.03,
            )
        })
        .collect()
}

/// Mean pressure over the column of cells whose centres lie nearest to `x`, Pa.
fn section_pressure(s: &FlowSolver, x: f64) -> f64 {
    let b = &s.dom.block;
    let i = ((x - b.origin[0]) / b.h).floor() as isize;
    let cells: Vec<f64> = (0..b.n[1] as isize).map(|j| s.p[b.idx(i, j, 0)]).collect();
    cells.iter().sum::<f64>() / cells.len() as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The meniscus across the gap lowers the pressure of phase 1 where it wets the plates and
    /// raises it where it does not, by `2 sigma |cos theta| / b`, and the balanced-force
    /// stencil holds the interface still.
    #[test]
    fn plate_meniscus_sets_the_pressure_jump_through_phase_1() {
        for theta in [30.0, 60.0, 120.0, 150.0] {
            let (jump, exact, speed) = plate_meniscus_jump(theta);
            assert!((jump - exact).abs() < 1e-6 * exact.abs(), "theta {theta}: jump {jump} Pa, exact {exact} Pa");
            assert!(speed < 1e-9, "theta {theta}: max |u| {speed} m/s");
        }
    }

    /// A flat interface between water and the reference oil (viscosity ratio 340) on a plain
    /// 2D grid of 1/16 mm cells, seeded with 1e-12 m/s, stays at rest at the capillary time
    /// step: the seed decays (with the own-component part of the transpose stress explicit it
    /// grew past 1 m/s within 0.01 s).
    /// Oil through a strip between no-slip walls 16 cells apart, out through an outlet, at
    /// Crank-Nicolson (theta = 1/2): with the variable-viscosity operator (a two-phase solver
    /// holding only oil) the flow keeps its Poiseuille profile and the injection pressure of
    /// the uniform-viscosity operator. With the own-component transpose part at weight theta
    /// it grew 1.5 m/s at the outlet column within 500 steps.
    #[test]
    fn crank_nicolson_with_variable_viscosity_is_stable_at_an_outlet() {
        use BoundaryKind::*;
        let run = |two_phase: bool| {
            let h = 1.0e-3 / 16.0;
            let block = Block::single([14.0e-3, 1.0e-3, h], [224, 16, 1], [0.0; 3]).unwrap();
            let mask = CellMask::all_open(&block);
            let bc = [Wall, Outlet { pressure: 0.0 }, Wall, Wall, Wall, Wall];
            let shape = InletShape::Rectangle { centre: [0.5e-3, 0.5 * h], size: [1.0e-3, h] };
            let inlet = InletSpec { face: Face::XMin, shape, flow_rate: 1e-3 * 1e-3 * h };
            let dom = FlowDomain::new(block, FaceBoundaries(bc), [[0.0; 3]; 6], &mask, false, &[inlet], 0.0).unwrap();
            let params = FlowParams { dt_max: 7.5e-5, theta: 0.5, ..Default::default() };
            let mut s = FlowSolver::new(dom, 960.0, 0.34, params);
            if two_phase {
                s.set_two_phase(vec![0.0; s.dom.block.len()], [1000.0, 960.0], [1.0e-3, 0.34], 0.013);
            }
            for _ in 0..600 {
                let dt = s.stable_dt(f64::MAX);
                s.step(dt);
            }
            let p = crate::diagnostics::injection_pressure(&s.dom, &s.p).unwrap();
            (p, crate::diagnostics::max_speed(&s.dom, &s.u))
        };
        let (p_uniform, _) = run(false);
        let (p, speed) = run(true);
        assert!(speed < 1.6e-3, "max |u| {speed} m/s (Poiseuille peak 1.5e-3)");
        assert!((p / p_uniform - 1.0).abs() < 1e-3, "injection pressure {p} Pa against {p_uniform} Pa");
    }

    #[test]
    fn interface_between_fluids_of_viscosity_ratio_340_is_stable() {
        let seed = 1.0e-12;
        let (_, speed) = flat_interface(None, 90.0, seed, 0.015);
        assert!(speed < seed, "max |u| {speed} m/s from a seed of {seed} m/s");
    }
}
