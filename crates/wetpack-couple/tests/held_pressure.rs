//! The pressure of the cells the forcing holds on every face is forgotten: two fixed disks that
//! overlap (they share faces) in still fluid under gravity feel the weight of the fluid they
//! displace, also after their interiors' pressure was scrambled (docs/method.md section 3,
//! "The pressure inside grains").

use wetpack_couple::forcing::ForcingKind;
use wetpack_couple::system::Mobility;
use wetpack_couple::verification::{couple, domain, fluid};
use wetpack_dem::{Grains, Shape};
use wetpack_grid::BoundaryKind::Wall;

/// Two disks of radius 1 mm, their centres 1.9 mm apart, in a closed box of water 8 x 6 mm at
/// 20 cells per radius, gravity along -y; the loads (N) after each of `steps` steps, with the
/// pressure of the cells deeper than two cells inside the disks set to +-1e4 Pa (alternating)
/// before the first step when `scramble`.
fn loads(steps: usize, scramble: bool) -> (Vec<[[f64; 3]; 2]>, f64) {
    let (r, per_radius) = (1e-3, 20.0);
    let h = r / per_radius;
    let cells = [(8.0 * per_radius) as usize, (6.0 * per_radius) as usize, 1];
    let size = [cells[0] as f64 * h, cells[1] as f64 * h, h];
    let g = 9.81;
    let flow = fluid(domain(size, cells, [Wall; 6]), 1000.0, 1e-3, 1e-3, [0.0, -g, 0.0]);
    let mut grains = Grains::new(Shape::Disk { length: h });
    let y = 0.5 * size[1] + 0.31 * h;
    for x in [0.5 * size[0] - 0.95 * r + 0.17 * h, 0.5 * size[0] + 0.95 * r + 0.17 * h] {
        grains.push([x, y, 0.5 * h], r, 2500.0, 0).expect("grain");
    }
    let mut sys = couple(flow, grains, vec![], Mobility::Fixed, ForcingKind::Ghost, true);
    let mut out = Vec::new();
    for step in 0..steps {
        if step == 1 && scramble {
            let b = sys.flow.dom.block.clone();
            let centres = sys.dem.grains.pos.clone();
            for (i, j, k) in b.owned() {
                let x = b.centre(i, j, k);
                let deep = centres.iter().any(|c| ((x[0] - c[0]).powi(2) + (x[1] - c[1]).powi(2)).sqrt() < r - 2.0 * h);
                if deep {
                    sys.flow.p[b.idx(i, j, k)] += if (i + j) % 2 == 0 { 1e4 } else { -1e4 };
                }
            }
        }
        sys.step(1e-4);
        out.push([sys.dem.grains.ext_force[0], sys.dem.grains.ext_force[1]]);
    }
    // The weight of the fluid a disk displaces.
    (out, 1000.0 * g * std::f64::consts::PI * r * r * h)
}

/// Each disk's upward load is the displaced weight within 0.3 % and its sideways load below
/// 1 % of it. Measured at rest: 1e-6 of the weight off, sideways 3e-11 of it. Scrambled after
/// the first step, the next step's loads read the scrambled cells on the faces the disks share
/// (sideways 6.2e-6 N, four times the weight, pushing the disks apart); one step later they
/// are 4e-6 of the weight off, sideways 2e-3 of it. Without the extension the sideways loads
/// stay at 6.2e-6 N.
#[test]
fn a_scrambled_interior_pressure_is_forgotten_after_one_step() {
    let (calm, weight) = loads(3, false);
    let (scrambled, _) = loads(3, true);
    let within =
        |f: [[f64; 3]; 2]| f.iter().all(|d| (d[1] - weight).abs() < 3e-3 * weight && d[0].abs() < 1e-2 * weight);
    assert!(calm.iter().all(|&f| within(f)), "at rest: {calm:?} against {weight:e} N");
    assert!(!within(scrambled[1]), "the scrambled step's loads {:?} did not read the scrambled cells", scrambled[1]);
    assert!(within(scrambled[2]), "one step later: {:?} against {weight:e} N", scrambled[2]);
}
