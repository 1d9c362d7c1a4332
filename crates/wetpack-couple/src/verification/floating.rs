//! A free, neutrally buoyant grain at an interface, no gravity: the contact line slides
//! over the grain until the interface meets it at the contact angle, with the far interface
//! flat. The grain's centre then rests at `y_c = H - R cos(theta)` (H the flat interface's
//! height, phase 1 below, theta through phase 1): a wetting grain (theta < 90) sinks into
//! phase 1, a non-wetting one rises out of it.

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

/// A disk of radius R = `per_radius` cells on a 2D grid 8 R wide and 6 R tall, its centre
/// starting on the interface at mid-height; both fluids rho 1000 kg/m3, mu 0.02 Pa s,
/// sigma 0.05 N/m, R = 1 mm, the grain as dense as the fluids; run to `t_end`. `fixed` holds
/// the grain (it then reports the load without moving).
pub fn floating_disk(theta_deg: f64, per_radius: f64, t_end: f64, fixed: bool) -> Floating {
    let r = 1e-3;
    let h = r / per_radius;
    let (nx, ny) = ((8.0 * per_radius).round() as usize, (6.0 * per_radius).round() as usize);
    let size = [nx as f64 * h, ny as f64 * h, h];
    let params = FlowParams { dt_max: 1e-3, theta: 1.0, ..Default::default() };
    let mu = 0.1;
    let mut flow =
        FlowSolver::new(domain(size, [nx, ny, 1], [Periodic, Periodic, Wall, Wall, Wall, Wall]), 1000.0, mu, params);
    let b = flow.dom.block.clone();
    let y0 = 0.5 * size[1] + 0.3 * h;
    let mut c = vec![0.0; b.len()];
    for (i, j, k) in b.owned() {
        let y = b.centre(i, j, k)[1];
        c[b.idx(i, j, k)] = ((y0 - (y - 0.5 * h)) / h).clamp(0.0, 1.0);
    }
    flow.set_two_phase(c, [1000.0, 1000.0], [mu, mu], 0.05);
    let mut grains = Grains::new(Shape::Disk { length: h });
    let start: f64 = std::env::var("START").map(|s| s.parse().unwrap()).unwrap_or(0.0);
    grains.push([0.5 * size[0] + 0.13 * h, y0 + start * r, 0.5 * h], r, 1000.0, 0).expect("grain");
    grains.contact_angle[0] = theta_deg.to_radians();
    let mobility = if fixed { Mobility::Fixed } else { Mobility::Mobile };
    let mut sys = couple(flow, grains, vec![], mobility, ForcingKind::Ghost, true);
    let mut track = Vec::new();
    while sys.flow.time < t_end {
        let dt = sys.stable_dt();
        sys.step(dt);
        // The flat interface's height from the colour of the columns next to the side walls.
        let (mut left, mut right) = (0.0, 0.0);
        for j in 0..ny as isize {
            left += sys.flow.two_phase.as_ref().map_or(0.0, |tp| tp.c[b.idx(0, j, 0)]) * h;
            right += sys.flow.two_phase.as_ref().map_or(0.0, |tp| tp.c[b.idx(nx as isize - 1, j, 0)]) * h;
        }
        let height = 0.5 * (left + right);
        if fixed && track.len() % 50 == 0 {
            let g = &sys.dem.grains;
            eprintln!(
                "F t {:.4} fy/(sigma h) {:.4} forcing {:.4}",
                sys.flow.time,
                g.ext_force[0][1] / (0.05 * h),
                sys.loads.forcing[0][1] / (0.05 * h)
            );
        }
        track.push((sys.flow.time, (sys.dem.grains.pos[0][1] - height) / r));
    }
    if std::env::var("DUMP").is_ok() {
        let tp = sys.flow.two_phase.as_ref().unwrap();
        for j in (0..ny as isize).rev() {
            let row: String = (0..nx as isize)
                .map(|i| {
                    let id = b.idx(i, j, 0);
                    let v = tp.c[id];
                    let ins = !tp.ghosts.is_open(&sys.flow.dom, id);
                    match (ins, v) {
                        (true, v) if v > 0.5 => 'O',
                        (true, _) => 'o',
                        (false, v) if v > 0.99 => '#',
                        (false, v) if v < 0.01 => '.',
                        _ => '+',
                    }
                })
                .collect();
            eprintln!("{row}");
        }
        let jc = ((y0 / h) as isize) + 0;
        for j in [jc - 1, jc, jc + 1] {
            let row: Vec<String> = (28..52).map(|i| format!("{:.2}", tp.c[b.idx(i, j, 0)])).collect();
            eprintln!("ROW {j}: {}", row.join(" "));
        }
    }
    let max_speed = wetpack_fluid::diagnostics::max_speed(&sys.flow.dom, &sys.flow.u);
    Floating { track, exact: -theta_deg.to_radians().cos(), max_speed }
}

/// Rows: the rest height of a floating disk at theta = 30, 60, 120, 150 within 0.05 R.
pub fn floating_disk_checks() -> Vec<Check> {
    [30.0, 60.0, 120.0, 150.0]
        .into_iter()
        .map(|theta| {
            let f = floating_disk(theta, 10.0, 0.3, false);
            let end = f.track.last().map_or(f64::NAN, |t| t.1);
            Check::scaled(
                "floating_disk",
                &format!("theta {theta}: rest height of the centre above the interface (R)"),
                end,
                f.exact,
                1.0,
                0.05,
            )
        })
        .collect()
}
