//! The plates' Coulomb friction on disks against Coulomb's law: a disk held by less than
//! mu_p N stays put, one pushed harder accelerates at (F - mu_p N) / m, a sliding disk stops
//! after v0^2 / (2 mu_p N / m) and a spinning one after its spin over 2/3 mu_p N R / I.

use wetpack_dem::verification::material;
use wetpack_dem::{DemParams, DemSystem, Grains, PlateFriction, Shape};

const MU: f64 = 0.4;
const RHO_FLUID: f64 = 960.0;
const RHO: f64 = 25_000.0;
const R: f64 = 2.5e-3;
const DT: f64 = 1e-4;

/// One disk 1 mm long on the plates, gravity normal to them, and its deceleration mu_p N / m.
fn disk() -> (DemSystem, f64) {
    let mut g = Grains::new(Shape::Disk { length: 1e-3 });
    g.push([0.0; 3], R, RHO, 0).unwrap();
    let plate_friction = Some(PlateFriction { coefficient: MU, fluid_density: RHO_FLUID });
    let params = DemParams { gravity: [0.0, 0.0, -9.81], plate_friction, ..Default::default() };
    let sys = DemSystem::new(g, vec![], vec![material("m", 5e6, 0.45, 0.3, 0.1)], params).unwrap();
    (sys, MU * (1.0 - RHO_FLUID / RHO) * 9.81)
}

#[test]
fn a_disk_held_below_the_friction_limit_stays_exactly_at_rest() {
    let (mut sys, a) = disk();
    let m = sys.grains.mass[0];
    let push = 0.99 * m * a;
    sys.set_external_loads(&[[push * 0.6, push * 0.8, 0.0]], &[[0.0, 0.0, 0.99 * m * R * R / 2.0 * 4.0 / 3.0 * a / R]]);
    sys.advance(DT, 5000);
    assert_eq!(sys.grains.pos[0], [0.0; 3]);
    assert_eq!((sys.grains.vel[0], sys.grains.omega[0]), ([0.0; 3], [0.0; 3]));
}

#[test]
fn a_disk_pushed_past_the_limit_accelerates_at_the_force_less_friction() {
    let (mut sys, a) = disk();
    let m = sys.grains.mass[0];
    sys.set_external_loads(&[[3.0 * m * a, 0.0, 0.0]], &[[0.0; 3]]);
    let steps = 2000;
    sys.advance(DT, steps);
    let t = steps as f64 * DT;
    let exact = 0.5 * 2.0 * a * t * t;
    let x = sys.grains.pos[0][0];
    assert!((x / exact - 1.0).abs() < 1e-9, "x = {x} m against {exact} m");
    assert!((sys.grains.vel[0][0] / (2.0 * a * t) - 1.0).abs() < 1e-9);
}

#[test]
fn a_sliding_disk_stops_where_coulomb_says_and_a_spinning_one_when_it_says() {
    let (mut sys, a) = disk();
    let (v0, w0) = (0.02, 30.0);
    sys.grains.vel[0] = [0.6 * v0, -0.8 * v0, 0.0];
    sys.grains.omega[0] = [0.0, 0.0, w0];
    sys.invalidate_forces();
    let a_w = 4.0 / 3.0 * a / R;
    let (t_slide, t_spin) = (v0 / a, w0 / a_w);
    let (mut stopped, mut still) = (None, None);
    let mut t = 0.0;
    while t < 1.5 * t_slide.max(t_spin) {
        sys.step(DT);
        t += DT;
        let g = &sys.grains;
        if stopped.is_none() && g.vel[0] == [0.0; 3] {
            stopped = Some(t);
        }
        if still.is_none() && g.omega[0][2] == 0.0 {
            still = Some(t);
        }
    }
    let (stopped, still) = (stopped.expect("the disk stops"), still.expect("the spin stops"));
    assert!((stopped - t_slide).abs() <= DT, "stopped after {stopped} s against {t_slide} s");
    assert!((still - t_spin).abs() <= DT, "spin stopped after {still} s against {t_spin} s");
    let p = sys.grains.pos[0];
    let travel = (p[0] * p[0] + p[1] * p[1]).sqrt();
    let exact = v0 * v0 / (2.0 * a);
    assert!((travel - exact).abs() <= v0 * DT, "slid {travel} m against {exact} m");
    assert!((p[1] / p[0] + 0.8 / 0.6).abs() < 1e-9, "along its velocity: {p:?}");
}

#[test]
fn without_gravity_normal_to_the_plates_nothing_presses_the_disk_on_them() {
    let (mut sys, _) = disk();
    sys.params.gravity = [0.0; 3];
    sys.invalidate_forces();
    sys.grains.vel[0] = [1e-3, 0.0, 0.0];
    sys.advance(DT, 100);
    assert_eq!(sys.grains.vel[0], [1e-3, 0.0, 0.0]);
}
