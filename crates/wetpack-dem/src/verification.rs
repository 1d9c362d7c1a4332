//! Verification scenarios of the grain engine against analytic and published numbers
//! (shared REFERENCES: Chung & Ooi 2011 tests 1-4, sphere on an incline, disk and cylinder-wall
//! contacts). Each returns [`Check`]s (value, reference, tolerance); the test suite asserts them
//! and `wetpack validate` prints them.

use crate::vec3::V3;
use crate::{DemParams, DemSystem, Grains, Material, Shape, Wall};

pub use wetpack_verify::Check;

/// A material with no rolling friction.
pub fn material(name: &str, young: f64, poisson: f64, restitution: f64, friction: f64) -> Material {
    Material { name: name.into(), young, poisson, restitution, friction, rolling_friction: 0.0 }
}

/// A practically rigid wall material (E = 1e25 Pa).
pub fn rigid(friction: f64, restitution: f64) -> Material {
    material("rigid", 1e25, 0.3, restitution, friction)
}

/// Hertz solution for an impact at relative speed v: (max overlap, peak force, duration).
pub fn hertz_impact(e_star: f64, r_star: f64, m_star: f64, v: f64) -> (f64, f64, f64) {
    let d = (15.0 * m_star * v * v / (16.0 * e_star * r_star.sqrt())).powf(0.4);
    let f = 4.0 / 3.0 * e_star * r_star.sqrt() * d.powf(1.5);
    let t = 2.868 * (m_star * m_star / (r_star * e_star * e_star * v)).powf(0.2);
    (d, f, t)
}

/// Measured quantities of one collision.
#[derive(Debug, Clone, Copy)]
pub struct Impact {
    /// Largest overlap, m.
    pub max_overlap: f64,
    /// Largest normal contact force on grain 0, N.
    pub max_force: f64,
    /// Duration of the overlap, s (interpolated at both ends).
    pub duration: f64,
}

/// Step until the contact measured by `overlap` has begun and ended (None if it never ends).
pub fn run_impact(
    sys: &mut DemSystem,
    dt: f64,
    max_steps: usize,
    overlap: impl Fn(&DemSystem) -> f64,
) -> Option<Impact> {
    let mut imp = Impact { max_overlap: 0.0, max_force: 0.0, duration: 0.0 };
    let mut t_start = None;
    for _ in 0..max_steps {
        let before = overlap(sys);
        sys.step(dt);
        let d = overlap(sys);
        if d > 0.0 {
            if t_start.is_none() {
                t_start = Some(sys.time - dt + (-before / (d - before)) * dt);
            }
            imp.max_overlap = imp.max_overlap.max(d);
            imp.max_force = imp.max_force.max(sys.grains.normal_force_sum[0]);
        } else if let Some(t0) = t_start {
            imp.duration = sys.time - dt + (before / (before - d)) * dt - t0;
            return Some(imp);
        }
    }
    None
}

/// Two equal grains approaching along x at +-v.
pub fn grain_pair(m: Material, r: f64, rho: f64, v: f64, shape: Shape) -> DemSystem {
    let mut g = Grains::new(shape);
    g.push([-r - 1e-9, 0.0, 0.0], r, rho, 0).expect("valid grain");
    g.push([r + 1e-9, 0.0, 0.0], r, rho, 0).expect("valid grain");
    g.vel[0] = [v, 0.0, 0.0];
    g.vel[1] = [-v, 0.0, 0.0];
    DemSystem::new(g, vec![], vec![m], DemParams::default()).expect("valid system")
}

/// One grain just off a plane wall through the origin with normal `n`, moving with `vel`.
pub fn grain_on_plane(m: Material, wall: Material, r: f64, rho: f64, vel: V3, shape: Shape, n: V3) -> DemSystem {
    let mut g = Grains::new(shape);
    let gap = r + 1e-9;
    g.push([n[0] * gap, n[1] * gap, n[2] * gap], r, rho, 0).expect("valid grain");
    g.vel[0] = vel;
    let walls = vec![Wall::Plane { point: [0.0; 3], normal: n, material: 1 }];
    DemSystem::new(g, walls, vec![m, wall], DemParams::default()).expect("valid system")
}

fn impact_checks(case: &str, imp: Option<Impact>, hertz: (f64, f64, f64), tol: f64) -> Vec<Check> {
    let Some(imp) = imp else {
        return vec![Check::new(case, "contact ended", 0.0, 1.0, 0.0)];
    };
    vec![
        Check::new(case, "max overlap d_max (m)", imp.max_overlap, hertz.0, tol),
        Check::new(case, "peak force F_max (N)", imp.max_force, hertz.1, tol),
        Check::new(case, "contact time t_c (s)", imp.duration, hertz.2, tol),
    ]
}

/// Chung & Ooi test 1: two glass spheres R = 10 mm at +-10 m/s. The analytic values are first
/// checked against the published d_max 274.11 um, F_max 10.697 kN, t_c 40.34 us.
pub fn chung_ooi_1() -> Vec<Check> {
    let (r, rho, v) = (0.01, 2800.0, 10.0);
    let mut sys = grain_pair(material("glass", 4.8e10, 0.2, 1.0, 0.0), r, rho, v, Shape::Sphere);
    let h = hertz_impact(sys.pair_props(0, 0).e_star, r / 2.0, sys.grains.mass[0] / 2.0, 2.0 * v);
    let mut c = vec![
        Check::new("chung_ooi_1", "analytic d_max vs published (m)", h.0, 274.11e-6, 1e-3),
        Check::new("chung_ooi_1", "analytic F_max vs published (N)", h.1, 10.697e3, 1e-3),
        Check::new("chung_ooi_1", "analytic t_c vs published (s)", h.2, 40.34e-6, 1e-3),
    ];
    let imp = run_impact(&mut sys, h.2 / 2000.0, 100_000, |s| 2.0 * r - (s.grains.pos[1][0] - s.grains.pos[0][0]));
    c.extend(impact_checks("chung_ooi_1", imp, h, 0.01));
    c
}

/// Chung & Ooi test 2: Al-alloy sphere R = 0.1 m at 0.2 m/s on a rigid plane (published
/// 49.72 um, 11.370 kN, 731.7 us).
pub fn chung_ooi_2() -> Vec<Check> {
    let (r, rho, v) = (0.1, 2699.0, 0.2);
    let al = material("al", 7.0e10, 0.3, 1.0, 0.0);
    let mut sys = grain_on_plane(al, rigid(0.0, 1.0), r, rho, [0.0, 0.0, -v], Shape::Sphere, [0.0, 0.0, 1.0]);
    let h = hertz_impact(sys.pair_props(0, 1).e_star, r, sys.grains.mass[0], v);
    let mut c = vec![
        Check::new("chung_ooi_2", "analytic d_max vs published (m)", h.0, 49.72e-6, 1e-3),
        Check::new("chung_ooi_2", "analytic F_max vs published (N)", h.1, 11.370e3, 1e-3),
        Check::new("chung_ooi_2", "analytic t_c vs published (s)", h.2, 731.7e-6, 1e-3),
    ];
    let imp = run_impact(&mut sys, h.2 / 2000.0, 100_000, |s| r - s.grains.pos[0][2]);
    c.extend(impact_checks("chung_ooi_2", imp, h, 0.01));
    c
}

/// Chung & Ooi test 3: measured normal restitution equals the input e, e = 0.1 .. 0.9.
pub fn chung_ooi_3() -> Vec<Check> {
    (1..=9)
        .map(|k| {
            let e = k as f64 / 10.0;
            let (r, rho, v) = (0.1, 2699.0, 0.2);
            let al = material("al", 7.0e10, 0.3, e, 0.0);
            let mut sys = grain_on_plane(al, rigid(0.0, 1.0), r, rho, [0.0, 0.0, -v], Shape::Sphere, [0.0, 0.0, 1.0]);
            let t = hertz_impact(sys.pair_props(0, 1).e_star, r, sys.grains.mass[0], v).2;
            let _ = run_impact(&mut sys, t / 2000.0, 100_000, |s| r - s.grains.pos[0][2]);
            Check::new("chung_ooi_3", &format!("restitution, input e = {e:.1}"), sys.grains.vel[0][2] / v, e, 0.01)
        })
        .collect()
}

/// Chung & Ooi test 4 style: alumina sphere (R 2.5 mm, 3.9 m/s, mu 0.092, e 0.98) on a rigid
/// plate at incidence angles in gross sliding: e_t = 1 - mu (1+e) / tan(theta) and
/// omega = 5 mu (1+e) v_n / (2R), with e the measured normal restitution.
pub fn chung_ooi_4() -> Vec<Check> {
    let (r, rho, speed, mu, e) = (0.0025, 4000.0, 3.9, 0.092, 0.98);
    let mut c = Vec::new();
    for angle_deg in [45.0f64, 60.0, 75.0] {
        let a = angle_deg.to_radians();
        debug_assert!(a.tan() >= 3.5 * mu * (1.0 + e));
        let (vt, vn) = (speed * a.sin(), speed * a.cos());
        let mut sys = grain_on_plane(
            material("alumina", 3.8e11, 0.23, e, mu),
            rigid(mu, 1.0),
            r,
            rho,
            [vt, 0.0, -vn],
            Shape::Sphere,
            [0.0, 0.0, 1.0],
        );
        let t = hertz_impact(sys.pair_props(0, 1).e_star, r, sys.grains.mass[0], vn).2;
        let _ = run_impact(&mut sys, t / 2000.0, 100_000, |s| r - s.grains.pos[0][2]);
        let e_meas = sys.grains.vel[0][2] / vn;
        let et_ref = 1.0 - mu * (1.0 + e_meas) / a.tan();
        let spin_ref = 5.0 * mu * (1.0 + e_meas) * vn / (2.0 * r);
        c.push(Check::new(
            "chung_ooi_4",
            &format!("tangential restitution at {angle_deg} deg"),
            sys.grains.vel[0][0] / vt,
            et_ref,
            0.02,
        ));
        c.push(Check::new(
            "chung_ooi_4",
            &format!("spin after impact at {angle_deg} deg (rad/s)"),
            sys.grains.omega[0][1],
            spin_ref,
            0.02,
        ));
    }
    c
}

/// Acceleration along an incline of `angle_deg` with friction `mu`, fitted by least squares to
/// the downhill speed over t in [0.1, 0.4] s.
pub fn incline_acceleration(angle_deg: f64, mu: f64) -> f64 {
    let a = angle_deg.to_radians();
    let r = 0.01;
    let n = [-a.sin(), 0.0, a.cos()]; // the plane z = x tan a
    let down = [-a.cos(), 0.0, -a.sin()];
    let mut grains = Grains::new(Shape::Sphere);
    grains.push([n[0] * r, n[1] * r, n[2] * r], r, 2500.0, 0).expect("valid grain");
    let walls = vec![Wall::Plane { point: [0.0; 3], normal: n, material: 1 }];
    let params = DemParams { gravity: [0.0, 0.0, -9.81], ..Default::default() };
    let mats = vec![material("grain", 1e7, 0.3, 0.5, mu), material("plane", 1e7, 0.3, 0.5, mu)];
    let mut sys = DemSystem::new(grains, walls, mats, params).expect("valid system");
    let (mut st, mut sv, mut stt, mut stv, mut k) = (0.0, 0.0, 0.0, 0.0, 0.0);
    while sys.time < 0.4 {
        sys.step(2e-6);
        if sys.time > 0.1 && sys.steps.is_multiple_of(50) {
            let v = sys.grains.vel[0];
            let s = v[0] * down[0] + v[1] * down[1] + v[2] * down[2];
            st += sys.time;
            sv += s;
            stt += sys.time * sys.time;
            stv += sys.time * s;
            k += 1.0;
        }
    }
    (k * stv - st * sv) / (k * stt - st * st)
}

/// Sphere on an incline: rolling at 20 deg with mu 0.5 (5/7 g sin a) and sliding at 30 deg with
/// mu 0.1 (g (sin a - mu cos a)).
pub fn incline() -> Vec<Check> {
    let g = 9.81;
    let (ar, mr) = (20.0f64, 0.5);
    let (as_, ms) = (30.0f64, 0.1);
    vec![
        Check::new(
            "incline",
            "rolling acceleration (m/s2)",
            incline_acceleration(ar, mr),
            5.0 / 7.0 * g * ar.to_radians().sin(),
            0.01,
        ),
        Check::new(
            "incline",
            "sliding acceleration (m/s2)",
            incline_acceleration(as_, ms),
            g * (as_.to_radians().sin() - ms * as_.to_radians().cos()),
            0.01,
        ),
    ]
}

/// Disk-disk, disk-plate and sphere-on-cylinder-wall impacts against Hertz with the disk mass
/// pi R^2 L rho and the concave radius R* = R Rc / (Rc - R).
pub fn wall_and_disk_contacts() -> Vec<Check> {
    let mut c = Vec::new();
    let (r, rho, v) = (0.0025, 25_000.0, 0.5);
    let shape = Shape::Disk { length: 0.001 };
    let m = material("disk", 5e6, 0.45, 1.0, 0.1);
    let mut sys = grain_pair(m.clone(), r, rho, v, shape);
    let h = hertz_impact(sys.pair_props(0, 0).e_star, r / 2.0, sys.grains.mass[0] / 2.0, 2.0 * v);
    let imp = run_impact(&mut sys, 1e-7, 1_000_000, |s| 2.0 * r - (s.grains.pos[1][0] - s.grains.pos[0][0]));
    c.push(Check::new("disk_disk", "max overlap (m)", imp.map_or(0.0, |i| i.max_overlap), h.0, 0.01));

    let mut sys = grain_on_plane(m, rigid(0.1, 1.0), r, rho, [0.0, -v, 0.0], shape, [0.0, 1.0, 0.0]);
    let h = hertz_impact(sys.pair_props(0, 1).e_star, r, sys.grains.mass[0], v);
    let imp = run_impact(&mut sys, 1e-7, 1_000_000, |s| r - s.grains.pos[0][1]);
    c.push(Check::new("disk_plate", "max overlap (m)", imp.map_or(0.0, |i| i.max_overlap), h.0, 0.01));
    c.push(Check::new("disk_plate", "rebound speed (m/s)", sys.grains.vel[0][1], v, 0.01));

    let (r, rho, v, rc) = (0.005, 2500.0, 0.3, 0.02);
    let mut g = Grains::new(Shape::Sphere);
    g.push([rc - r - 1e-9, 0.0, 0.0], r, rho, 0).expect("valid grain");
    g.vel[0] = [v, 0.0, 0.0];
    let walls = vec![Wall::CylinderInner { centre: [0.0, 0.0], radius: rc, material: 1 }];
    let mats = vec![material("s", 1e7, 0.3, 1.0, 0.0), rigid(0.0, 1.0)];
    let mut sys = DemSystem::new(g, walls, mats, DemParams::default()).expect("valid system");
    let h = hertz_impact(sys.pair_props(0, 1).e_star, r * rc / (rc - r), sys.grains.mass[0], v);
    let imp = run_impact(&mut sys, 1e-7, 1_000_000, |s| s.grains.pos[0][0] + r - rc);
    c.push(Check::new("sphere_cylinder_wall", "max overlap (m)", imp.map_or(0.0, |i| i.max_overlap), h.0, 0.01));
    c.push(Check::new("sphere_cylinder_wall", "rebound speed (m/s)", -sys.grains.vel[0][0], v, 0.01));
    c
}

/// All grain verification checks (a few seconds in release).
pub fn all() -> Vec<Check> {
    let mut c = chung_ooi_1();
    c.extend(chung_ooi_2());
    c.extend(chung_ooi_3());
    c.extend(chung_ooi_4());
    c.extend(incline());
    c.extend(wall_and_disk_contacts());
    c
}
