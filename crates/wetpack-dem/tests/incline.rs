//! Sphere on an incline: rolling without slip (tan a <= 3.5 mu, acceleration 5/7 g sin a) and
//! sliding (g (sin a - mu cos a)).

mod common;
use common::*;
use wetpack_dem::{DemParams, DemSystem, Grains, Shape, Wall};

/// Acceleration along the slope, fitted by least squares to the speed over t in [0.1, 0.4] s.
fn slope_acceleration(angle_deg: f64, mu: f64) -> f64 {
    let a = angle_deg.to_radians();
    let g = 9.81;
    let r = 0.01;
    let n = [-a.sin(), 0.0, a.cos()]; // plane z = x tan a; downhill is -x along it
    let down = [-a.cos(), 0.0, -a.sin()];
    let m = material("grain", 1e7, 0.3, 0.5, mu);
    let mut grains = Grains::new(Shape::Sphere);
    // Start at the static overlap so the normal transient is small.
    grains
        .push([n[0] * r, n[1] * r, n[2] * r], r, 2500.0, 0)
        .unwrap();
    let walls = vec![Wall::Plane {
        point: [0.0; 3],
        normal: n,
        material: 1,
    }];
    let params = DemParams {
        gravity: [0.0, 0.0, -g],
        ..Default::default()
    };
    let mut sys = DemSystem::new(
        grains,
        walls,
        vec![m, material("plane", 1e7, 0.3, 0.5, mu)],
        params,
    )
    .unwrap();
    let dt = 2e-6;
    let (mut st, mut sv, mut stt, mut stv, mut k) = (0.0, 0.0, 0.0, 0.0, 0.0);
    while sys.time < 0.4 {
        sys.step(dt);
        if sys.time > 0.1 && sys.steps % 50 == 0 {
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

#[test]
fn rolls_without_slip_below_critical_angle() {
    let (angle, mu) = (20.0f64, 0.5);
    assert!(angle.to_radians().tan() <= 3.5 * mu);
    let reference = 5.0 / 7.0 * 9.81 * angle.to_radians().sin();
    row(
        "incline rolling acceleration",
        slope_acceleration(angle, mu),
        reference,
        0.01,
    );
}

#[test]
fn slides_above_critical_angle() {
    let (angle, mu) = (30.0f64, 0.1);
    let a = angle.to_radians();
    assert!(a.tan() > 3.5 * mu);
    let reference = 9.81 * (a.sin() - mu * a.cos());
    row(
        "incline sliding acceleration",
        slope_acceleration(angle, mu),
        reference,
        0.01,
    );
}
