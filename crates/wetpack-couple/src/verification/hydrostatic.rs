//! Hydrostatics: a fixed grain in still fluid under gravity feels the weight of the fluid it
//! displaces, upwards, and the fluid stays at rest.

use super::{couple, domain, fluid, Check};
use crate::system::Mobility;
use wetpack_dem::{Grains, Shape};
use wetpack_fluid::diagnostics::max_speed;
use wetpack_grid::BoundaryKind::Wall;

/// Buoyancy (N) and max|u| (m/s) after `steps` steps of a fixed grain of radius `r` at the
/// centre of a closed box of `n` cells a side (a sphere in 3D, a disk on a 2D grid with
/// gravity in the plane), water-like fluid, g = 9.81.
pub fn fixed_grain_at_rest(shape: Shape, n: usize, r: f64, steps: usize) -> (f64, f64, f64) {
    let l = 0.02;
    let h = l / n as f64;
    let planar = shape.is_planar();
    let (cells, size) = if planar { ([n, n, 1], [l, l, h]) } else { ([n; 3], [l; 3]) };
    let g = if planar { [0.0, -9.81, 0.0] } else { [0.0, 0.0, -9.81] };
    let rho = 1000.0;
    let flow = fluid(domain(size, cells, [Wall; 6]), rho, 1e-3, 1e-3, g);
    let mut grains = Grains::new(shape);
    let z = if planar { 0.5 * h } else { 0.51 * l };
    grains.push([0.503 * l, 0.497 * l, z], r, 2500.0, 0).expect("grain");
    let volume = match shape {
        Shape::Sphere => 4.0 / 3.0 * std::f64::consts::PI * r.powi(3),
        Shape::Disk { length } => std::f64::consts::PI * r * r * length,
    };
    let mut sys = couple(flow, grains, vec![], Mobility::Fixed, crate::forcing::ForcingKind::Ghost, true);
    for _ in 0..steps {
        sys.step(1e-3);
    }
    let up = if planar { 1 } else { 2 };
    let force = sys.dem.grains.ext_force[0][up];
    (force, rho * volume * 9.81, max_speed(&sys.flow.dom, &sys.flow.u))
}

/// Rows: a sphere (3D, 16 cells across) and a disk (2D, 16 cells across), 100 steps.
pub fn hydrostatic_checks() -> Vec<Check> {
    let mut rows = Vec::new();
    let l = 0.02;
    for (name, shape, n) in [("sphere", wetpack_dem::Shape::Sphere, 32), ("disk", Shape::Disk { length: l / 64.0 }, 64)]
    {
        let r = 8.0 * l / n as f64;
        let (f, exact, umax) = fixed_grain_at_rest(shape, n, r, 100);
        let case = format!("hydrostatic_{name}");
        rows.push(Check::new(&case, "upward fluid force, rho_f V g (N)", f, exact, 0.01));
        rows.push(Check::at_most(&case, "max |u| after 100 steps (m/s)", umax, 1e-8));
    }
    rows
}
