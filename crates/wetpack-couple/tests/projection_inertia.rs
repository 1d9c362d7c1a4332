//! A face with projection inertia answers a pressure change `rho / (rho + inertia)` times as
//! much as a plain face, on resolved and on gap-averaged grids (`PenaltyFace::inertia`).

use wetpack_couple::verification::domain;
use wetpack_fluid::viscous::PenaltyFace;
use wetpack_fluid::{FlowParams, FlowSolver};
use wetpack_grid::BoundaryKind::Wall;

/// The change the projection makes to one face that starts at 1 m/s in a fluid at rest, with
/// `inertia` on that face (the face's weight and target do not enter the projection).
fn change(inertia: f64, gap: bool) -> f64 {
    let h = 1e-4;
    let dom = domain([16.0 * h, 16.0 * h, h], [16, 16, 1], [Wall; 6]);
    let dom = if gap { dom.with_gap(1e-3).expect("2D grid") } else { dom };
    let mut flow = FlowSolver::new(dom, 1000.0, 1e-3, FlowParams::default());
    let b = flow.dom.block.clone();
    let f = b.idx(8, 8, 0);
    flow.u[0][f] = 1.0;
    flow.penalty[0] = vec![PenaltyFace { idx: f, weight: 0.0, target: 0.0, inertia }];
    flow.project(1e-4);
    flow.u[0][f] - 1.0
}

#[test]
fn an_inertial_face_answers_the_pressure_by_its_density() {
    for gap in [false, true] {
        let (plain, held) = (change(0.0, gap), change(1e6, gap));
        // The plain face gives up part of its flow to the others; the held one keeps nearly
        // all of it, and its own change is its density's share of what the pressure asks.
        assert!(plain < -0.1, "plain face changed by {plain} (gap: {gap})");
        assert!(held.abs() < 1e-2 * plain.abs(), "held face changed by {held} against {plain} (gap: {gap})");
    }
}
