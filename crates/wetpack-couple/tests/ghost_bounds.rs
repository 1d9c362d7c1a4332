//! A moving oil-wet disk in oil next to a faint trace of water (c = 1e-5 in one cell): the
//! colour its contact angle continues inside it holds no more water than the fluid around it
//! (ghost colours are bounded by their neighbourhood), so the moving disk carries out no
//! whole cells of water.

use wetpack_couple::forcing::ForcingKind;
use wetpack_couple::system::Mobility;
use wetpack_couple::verification::{couple, domain};
use wetpack_dem::{Grains, Shape};
use wetpack_fluid::{FlowParams, FlowSolver};
use wetpack_grid::BoundaryKind::Wall;

#[test]
fn a_faint_trace_next_to_a_moving_oil_wet_disk_stays_faint() {
    let (r, per_radius) = (1e-3, 10.0);
    let h = r / per_radius;
    let cells = [60, 60, 1];
    let size = [60.0 * h, 60.0 * h, h];
    let params = FlowParams { dt_max: 1e-3, theta: 1.0, gravity: [5.0, 0.0, 0.0], ..Default::default() };
    let mut flow = FlowSolver::new(domain(size, cells, [Wall; 6]), 960.0, 0.034, params);
    let b = flow.dom.block.clone();
    let mut c = vec![0.0; b.len()];
    // The trace: the fluid cell just left of the disk's surface.
    let (i0, j0) = (30 - 11, 30);
    c[b.idx(i0, j0, 0)] = 1e-5;
    flow.set_two_phase(c, [1000.0, 960.0], [1e-3, 0.034], 0.013);
    let trace = flow.phase_volume();
    let mut grains = Grains::new(Shape::Disk { length: h });
    grains.push([30.0 * h, 30.0 * h + 0.5 * h, 0.5 * h], r, 2500.0, 0).unwrap();
    grains.contact_angle[0] = 120f64.to_radians();
    let mut sys = couple(flow, grains, vec![], Mobility::Mobile, ForcingKind::Fraction, true);
    let start = sys.dem.grains.pos[0];
    for _ in 0..120 {
        let dt = sys.stable_dt();
        sys.step(dt);
    }
    let moved = (sys.dem.grains.pos[0][0] - start[0]) / h;
    assert!(moved > 0.2, "the disk must move across cells: {moved} cells");
    let tp = sys.flow.two_phase.as_ref().unwrap();
    let c_max = b.owned().map(|(i, j, k)| tp.c[b.idx(i, j, k)]).fold(0.0, f64::max);
    // Advection may gather the trace a little; without the bound the continued contact line
    // filled cells inside the disk with up to a whole cell of water.
    assert!(c_max < 1e-4, "a cell holds {c_max} of water");
    // The cells the disk uncovers still bring their ghost colour into the fluid (measured: the
    // trace doubles), but no longer whole cells of water: a hundred thousand times the trace.
    let v = sys.flow.phase_volume();
    assert!(v < 10.0 * trace, "water volume {v:e} from a trace of {trace:e}");
}
