//! Helpers shared by the DEM verification tests.
#![allow(dead_code)]

use wetpack_dem::{DemParams, DemSystem, Grains, Material, Shape, Wall};

/// A material with zero rolling friction.
pub fn material(name: &str, young: f64, poisson: f64, restitution: f64, friction: f64) -> Material {
    Material {
        name: name.into(),
        young,
        poisson,
        restitution,
        friction,
        rolling_friction: 0.0,
    }
}

/// A practically rigid wall material (E = 1e25 Pa).
pub fn rigid(friction: f64, restitution: f64) -> Material {
    material("rigid", 1e25, 0.3, restitution, friction)
}

/// Measured quantities of one collision.
#[derive(Debug, Clone, Copy)]
pub struct Impact {
    /// Largest overlap, m.
    pub max_overlap: f64,
    /// Largest normal contact force, N.
    pub max_force: f64,
    /// Duration of the overlap, s.
    pub duration: f64,
}

/// Run until the contact has started and ended; `overlap` gives the current overlap.
pub fn run_impact(
    sys: &mut DemSystem,
    dt: f64,
    max_steps: usize,
    overlap: impl Fn(&DemSystem) -> f64,
) -> Impact {
    let mut imp = Impact {
        max_overlap: 0.0,
        max_force: 0.0,
        duration: 0.0,
    };
    let mut t_start = None;
    for _ in 0..max_steps {
        let before = overlap(sys);
        sys.step(dt);
        let d = overlap(sys);
        if d > 0.0 {
            if t_start.is_none() {
                // linear interpolation of the moment the overlap became positive
                let frac = -before / (d - before);
                t_start = Some(sys.time - dt + frac * dt);
            }
            imp.max_overlap = imp.max_overlap.max(d);
            imp.max_force = imp.max_force.max(sys.grains.normal_force_sum[0]);
        } else if let Some(t0) = t_start {
            let frac = before / (before - d);
            imp.duration = sys.time - dt + frac * dt - t0;
            return imp;
        }
    }
    panic!("impact did not end within {max_steps} steps");
}

/// Two equal spheres approaching along x at +-v.
pub fn sphere_pair(m: Material, r: f64, rho: f64, v: f64, shape: Shape) -> DemSystem {
    let mut g = Grains::new(shape);
    g.push([-r - 1e-9, 0.0, 0.0], r, rho, 0).unwrap();
    g.push([r + 1e-9, 0.0, 0.0], r, rho, 0).unwrap();
    g.vel[0] = [v, 0.0, 0.0];
    g.vel[1] = [-v, 0.0, 0.0];
    DemSystem::new(g, vec![], vec![m], DemParams::default()).unwrap()
}

/// One sphere (or disk) just above a plane wall through the origin with normal `n`,
/// moving with velocity `vel`.
pub fn grain_on_plane(
    m: Material,
    wall: Material,
    r: f64,
    rho: f64,
    vel: [f64; 3],
    shape: Shape,
    n: [f64; 3],
) -> DemSystem {
    let mut g = Grains::new(shape);
    let gap = r + 1e-9;
    g.push([n[0] * gap, n[1] * gap, n[2] * gap], r, rho, 0)
        .unwrap();
    g.vel[0] = vel;
    let walls = vec![Wall::Plane {
        point: [0.0; 3],
        normal: n,
        material: 1,
    }];
    DemSystem::new(g, walls, vec![m, wall], DemParams::default()).unwrap()
}

/// Relative error.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Print a verification row.
pub fn row(name: &str, value: f64, reference: f64, tol: f64) {
    let e = rel(value, reference);
    println!("{name:40} value {value:.6e} reference {reference:.6e} rel_error {e:.3e} tolerance {tol:.0e}");
    assert!(
        e <= tol,
        "{name}: {value} vs {reference}, relative error {e} > {tol}"
    );
}
