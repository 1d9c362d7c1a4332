//! Chung & Ooi (2011) benchmark tests 1-4 against the analytic Hertz solution.

mod common;
use common::*;
use wetpack_dem::{DemParams, DemSystem, Grains, Shape, Wall};

/// Hertz solution for relative speed v: (max overlap, peak force, contact time).
fn hertz(e_star: f64, r_star: f64, m_star: f64, v: f64) -> (f64, f64, f64) {
    let d = (15.0 * m_star * v * v / (16.0 * e_star * r_star.sqrt())).powf(0.4);
    let f = 4.0 / 3.0 * e_star * r_star.sqrt() * d.powf(1.5);
    let t = 2.868 * (m_star * m_star / (r_star * e_star * e_star * v)).powf(0.2);
    (d, f, t)
}

#[test]
fn test1_two_glass_spheres_head_on() {
    let (r, rho, v) = (0.01, 2800.0, 10.0);
    let mut sys = sphere_pair(
        material("glass", 4.8e10, 0.2, 1.0, 0.0),
        r,
        rho,
        v,
        Shape::Sphere,
    );
    let m = sys.grains.mass[0];
    let e_star = sys.pair_props(0, 0).e_star;
    let (d, f, t) = hertz(e_star, r / 2.0, m / 2.0, 2.0 * v);
    // Published values of the test.
    row("chung_ooi_1 analytic d_max", d, 274.11e-6, 1e-3);
    row("chung_ooi_1 analytic F_max", f, 10.697e3, 1e-3);
    row("chung_ooi_1 analytic t_c", t, 40.34e-6, 1e-3);
    let imp = run_impact(&mut sys, t / 2000.0, 100_000, |s| {
        2.0 * r - (s.grains.pos[1][0] - s.grains.pos[0][0])
    });
    row("chung_ooi_1 d_max", imp.max_overlap, d, 0.01);
    row("chung_ooi_1 F_max", imp.max_force, f, 0.01);
    row("chung_ooi_1 t_c", imp.duration, t, 0.01);
}

#[test]
fn test2_aluminium_sphere_on_rigid_plane() {
    let (r, rho, v) = (0.1, 2699.0, 0.2);
    let al = material("al", 7.0e10, 0.3, 1.0, 0.0);
    let mut sys = grain_on_plane(
        al,
        rigid(0.0, 1.0),
        r,
        rho,
        [0.0, 0.0, -v],
        Shape::Sphere,
        [0.0, 0.0, 1.0],
    );
    let m = sys.grains.mass[0];
    let e_star = sys.pair_props(0, 1).e_star;
    let (d, f, t) = hertz(e_star, r, m, v);
    row("chung_ooi_2 analytic d_max", d, 49.72e-6, 1e-3);
    row("chung_ooi_2 analytic F_max", f, 11.370e3, 1e-3);
    row("chung_ooi_2 analytic t_c", t, 731.7e-6, 1e-3);
    let imp = run_impact(&mut sys, t / 2000.0, 100_000, |s| r - s.grains.pos[0][2]);
    row("chung_ooi_2 d_max", imp.max_overlap, d, 0.01);
    row("chung_ooi_2 F_max", imp.max_force, f, 0.01);
    row("chung_ooi_2 t_c", imp.duration, t, 0.01);
}

/// Normal restitution after a sphere-plane impact with input restitution e.
fn measured_restitution(e: f64) -> f64 {
    let (r, rho, v) = (0.1, 2699.0, 0.2);
    let al = material("al", 7.0e10, 0.3, e, 0.0);
    let mut sys = grain_on_plane(
        al,
        rigid(0.0, 1.0),
        r,
        rho,
        [0.0, 0.0, -v],
        Shape::Sphere,
        [0.0, 0.0, 1.0],
    );
    let t = hertz(sys.pair_props(0, 1).e_star, r, sys.grains.mass[0], v).2;
    run_impact(&mut sys, t / 2000.0, 100_000, |s| r - s.grains.pos[0][2]);
    sys.grains.vel[0][2] / v
}

#[test]
fn test3_restitution_equals_input() {
    for e in [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9] {
        row(
            &format!("chung_ooi_3 restitution e={e}"),
            measured_restitution(e),
            e,
            0.01,
        );
    }
}

#[test]
fn test4_oblique_impact_gross_sliding() {
    // Alumina sphere on an aluminium-like plate (Chung & Ooi test 4 materials, rigid plate).
    let (r, rho, speed, mu, e) = (0.0025, 4000.0, 3.9, 0.092, 0.98);
    for angle_deg in [45.0f64, 60.0, 75.0] {
        let a = angle_deg.to_radians();
        let (vt, vn) = (speed * a.sin(), speed * a.cos());
        let alumina = material("alumina", 3.8e11, 0.23, e, mu);
        let mut g = Grains::new(Shape::Sphere);
        g.push([0.0, 0.0, r + 1e-9], r, rho, 0).unwrap();
        g.vel[0] = [vt, 0.0, -vn];
        let walls = vec![Wall::Plane {
            point: [0.0; 3],
            normal: [0.0, 0.0, 1.0],
            material: 1,
        }];
        let mut sys = DemSystem::new(
            g,
            walls,
            vec![alumina, rigid(mu, 1.0)],
            DemParams::default(),
        )
        .unwrap();
        let m = sys.grains.mass[0];
        let t = hertz(sys.pair_props(0, 1).e_star, r, m, vn).2;
        run_impact(&mut sys, t / 2000.0, 100_000, |s| r - s.grains.pos[0][2]);
        let e_meas = sys.grains.vel[0][2] / vn;
        let e_t = sys.grains.vel[0][0] / vt;
        let e_t_ref = 1.0 - mu * (1.0 + e_meas) / a.tan();
        let spin = sys.grains.omega[0][1];
        let spin_ref = 5.0 * mu * (1.0 + e_meas) * vn / (2.0 * r);
        assert!(
            a.tan() >= 3.5 * mu * (1.0 + e),
            "angle must be in gross sliding"
        );
        row(
            &format!("chung_ooi_4 e_t at {angle_deg} deg"),
            e_t,
            e_t_ref,
            0.02,
        );
        row(
            &format!("chung_ooi_4 spin at {angle_deg} deg"),
            spin,
            spin_ref,
            0.02,
        );
    }
}
