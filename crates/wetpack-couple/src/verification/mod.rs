//! Verification scenarios of the coupling (rows of `wetpack validate`), against the numbers of
//! REFERENCES: hydrostatics, Zick & Homsy's sphere arrays, the rotating sphere, a disk across
//! a Hele-Shaw gap, a sphere at a neutral interface, and the momentum the forcing exchanges.

pub mod arrays;
pub mod bridge;
pub mod bridge_profile;
pub mod floating;
pub mod grain_drop;
pub mod hele_shaw;
pub mod hydrostatic;
pub mod neutral;
pub mod rotating;
pub mod settling;

use crate::forcing::ForcingKind;
use crate::system::{CoupledSystem, CouplingParams, Mobility};
use wetpack_dem::{DemParams, DemSystem, Grains, Material, Wall};
use wetpack_fluid::{FlowDomain, FlowParams, FlowSolver};
use wetpack_grid::{Block, BoundaryKind, CellMask, FaceBoundaries};
pub use wetpack_verify::Check;

/// A box of `cells` over `size` with boundary kinds `bc`, no mask, no inlets.
pub fn domain(size: [f64; 3], cells: [usize; 3], bc: [BoundaryKind; 6]) -> FlowDomain {
    let block = Block::single(size, cells, [0.0; 3]).expect("valid grid");
    let mask = CellMask::all_open(&block);
    FlowDomain::new(block, FaceBoundaries(bc), [[0.0; 3]; 6], &mask, false, &[], 0.0).expect("valid domain")
}

/// A soft glass-like material for the scenarios' grains.
pub fn material() -> Material {
    Material { name: "grain".into(), young: 1e7, poisson: 0.3, restitution: 0.5, friction: 0.3, rolling_friction: 0.0 }
}

/// Couple `flow` with `grains` (no DEM walls unless given) in the given mode.
pub fn couple(
    flow: FlowSolver,
    grains: Grains,
    walls: Vec<Wall>,
    mobility: Mobility,
    forcing: ForcingKind,
    implicit: bool,
) -> CoupledSystem {
    let gravity = flow.params.gravity;
    let mut grains = grains;
    if mobility == Mobility::Fixed {
        grains.fixed.iter_mut().for_each(|f| *f = true);
    }
    let dem = DemSystem::new(grains, walls, vec![material()], DemParams { gravity, ..Default::default() })
        .expect("valid grains");
    let params = CouplingParams { mobility, forcing, implicit, ..Default::default() };
    CoupledSystem::new(flow, dem, 1e-4, params)
}

/// A flow solver with uniform density and viscosity, backward-Euler viscosity.
pub fn fluid(dom: FlowDomain, rho: f64, mu: f64, dt_max: f64, gravity: [f64; 3]) -> FlowSolver {
    let params = FlowParams { gravity, dt_max, theta: 1.0, ..Default::default() };
    FlowSolver::new(dom, rho, mu, params)
}

/// Steps over which a steady force is averaged.
pub const AVERAGE_STEPS: usize = 50;

/// Step a fixed-grain flow driven along x to steady state (the mean x velocity changing by
/// less than `tol` relative over 10 steps, at most `max_steps`), then the x force on grain 0
/// and the mean x velocity, averaged over [`AVERAGE_STEPS`] further steps.
pub fn steady_drag(sys: &mut CoupledSystem, dt: f64, tol: f64, max_steps: usize) -> (f64, f64) {
    let mean_u = |sys: &CoupledSystem| {
        let b = &sys.flow.dom.block;
        b.owned().map(|(i, j, k)| sys.flow.u[0][b.idx(i, j, k)]).sum::<f64>() / b.cells() as f64
    };
    let mut prev = 0.0;
    for step in 1..=max_steps {
        sys.step(dt);
        if step % 10 == 0 {
            let u = mean_u(sys);
            if ((u - prev) / u).abs() < tol {
                break;
            }
            prev = u;
        }
    }
    let (mut f, mut u) = (0.0, 0.0);
    for _ in 0..AVERAGE_STEPS {
        sys.step(dt);
        f += sys.dem.grains.ext_force[0][0] / AVERAGE_STEPS as f64;
        u += mean_u(sys) / AVERAGE_STEPS as f64;
    }
    (f, u)
}
