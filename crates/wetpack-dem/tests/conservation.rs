//! Elastic systems (e = 1, mu = 0): total energy drift and linear momentum.

use wetpack_dem::pack::{random_pack, PackTarget, Region};
use wetpack_dem::rng::SplitMix64;
use wetpack_dem::verification::material;
use wetpack_dem::{DemParams, DemSystem, Grains, Shape, Wall};

fn gas(with_walls: bool, seed: u64) -> DemSystem {
    let region = Region::Box { lo: [0.0; 3], hi: [0.02; 3] };
    let pack = random_pack(&region, 0.001, 0.0012, PackTarget::Count(150), seed, 100_000).unwrap();
    let mut g = Grains::new(Shape::Sphere);
    let mut rng = SplitMix64::new(seed + 1);
    for (x, r) in pack {
        let i = g.push(x, r, 2500.0, 0).unwrap();
        g.vel[i] = [rng.range(-0.2, 0.2), rng.range(-0.2, 0.2), rng.range(-0.2, 0.2)];
    }
    let mut walls = vec![];
    if with_walls {
        for a in 0..3 {
            let mut n = [0.0; 3];
            n[a] = 1.0;
            walls.push(Wall::Plane { point: [0.0; 3], normal: n, material: 0 });
            n[a] = -1.0;
            let mut p = [0.0; 3];
            p[a] = 0.02;
            walls.push(Wall::Plane { point: p, normal: n, material: 0 });
        }
    }
    DemSystem::new(g, walls, vec![material("elastic", 1e7, 0.3, 1.0, 0.0)], DemParams::default()).unwrap()
}

#[test]
fn energy_drift_below_1e_4_over_1e5_steps() {
    let mut sys = gas(true, 11);
    let dt = 3e-6; // about 1/100 of the Hertz contact time at these speeds
    sys.refresh_forces();
    let e0 = sys.grains.kinetic_energy() + sys.elastic_energy();
    let mut collisions = 0;
    for _ in 0..100_000 {
        sys.step(dt);
        if sys.steps.is_multiple_of(1000) {
            collisions += sys.contact_count();
        }
    }
    let e1 = sys.grains.kinetic_energy() + sys.elastic_energy();
    assert!(collisions > 0, "the gas must collide");
    let drift = ((e1 - e0) / e0).abs();
    println!(
        "energy drift {drift:.3e} (tolerance 1e-4), contacts sampled {collisions}, list builds {}",
        sys.neighbours.builds()
    );
    assert!(drift < 1e-4, "energy drift {drift}");
}

#[test]
fn momentum_conserved_to_round_off() {
    let mut sys = gas(false, 5);
    let p0 = sys.grains.momentum();
    let scale: f64 = (0..sys.grains.len()).map(|i| sys.grains.mass[i] * 0.2).sum();
    for _ in 0..20_000 {
        sys.step(3e-6);
    }
    let p1 = sys.grains.momentum();
    let err = (0..3).map(|a| (p1[a] - p0[a]).abs()).fold(0.0, f64::max) / scale;
    println!("momentum error {err:.3e} (tolerance 1e-12)");
    assert!(err < 1e-12, "momentum error {err}");
}
