//! A fixed sphere at a flat interface between two fluids at rest, the interface through its
//! centre (the neutral, 90 degree contact): the coupling must not set the fluids moving.

use super::{couple, domain, Check};
use crate::forcing::ForcingKind;
use crate::system::Mobility;
use wetpack_dem::{Grains, Shape};
use wetpack_fluid::diagnostics::max_speed;
use wetpack_fluid::{FlowParams, FlowSolver};
use wetpack_grid::BoundaryKind::Wall;

/// max|u| (m/s) after `steps` steps: water below oil (sigma 0.013 N/m, g = 9.81), a sphere of
/// 6 cells' radius in a closed box of 24 cells a side, the interface through its centre.
pub fn neutral_sphere(steps: usize) -> f64 {
    let (n, l) = (24, 0.012);
    let h = l / n as f64;
    let params = FlowParams { gravity: [0.0, 0.0, -9.81], dt_max: 1e-3, theta: 1.0, ..Default::default() };
    let mut flow = FlowSolver::new(domain([l; 3], [n; 3], [Wall; 6]), 960.0, 0.034, params);
    let b = flow.dom.block.clone();
    let z0 = 0.5 * l + 0.3 * h;
    let mut c = vec![0.0; b.len()];
    for (i, j, k) in b.owned() {
        let z = b.centre(i, j, k)[2];
        c[b.idx(i, j, k)] = ((z0 - (z - 0.5 * h)) / h).clamp(0.0, 1.0);
    }
    flow.set_two_phase(c, [1000.0, 960.0], [1e-3, 0.034], 0.013);
    let mut grains = Grains::new(Shape::Sphere);
    grains.push([0.5 * l + 0.1 * h, 0.5 * l - 0.2 * h, z0], 6.0 * h, 2500.0, 0).expect("grain");
    let mut sys = couple(flow, grains, vec![], Mobility::Fixed, ForcingKind::Ghost, true);
    for _ in 0..steps {
        let dt = sys.stable_dt();
        sys.step(dt);
    }
    max_speed(&sys.flow.dom, &sys.flow.u)
}

/// Row: max|u| below 1e-6 m/s after 100 steps.
pub fn neutral_sphere_checks() -> Vec<Check> {
    vec![Check::at_most(
        "neutral_sphere",
        "max |u| after 100 steps, 90 degree contact (m/s)",
        neutral_sphere(100),
        1e-6,
    )]
}
