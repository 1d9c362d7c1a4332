//! Disks stay in their plane; the neighbour list misses no contact at high speed.

use wetpack_dem::pack::{random_pack, PackTarget, Region};
use wetpack_dem::rng::SplitMix64;
use wetpack_dem::verification::{grain_pair, material};
use wetpack_dem::{DemParams, DemSystem, Grains, Shape};

#[test]
fn oblique_disk_impact_stays_planar() {
    let (r, rho, v) = (0.0025, 25_000.0, 0.5);
    let shape = Shape::Disk { length: 0.001 };
    let mut sys = grain_pair(material("disk", 5e6, 0.45, 1.0, 0.1), r, rho, v, shape);
    sys.grains.pos[0][2] = 0.0005;
    sys.grains.pos[1][2] = 0.0005;
    sys.grains.vel[0][1] = 0.1; // oblique component: friction spins the disks about z only
    let m = sys.grains.mass[0];
    assert!((m - std::f64::consts::PI * r * r * 0.001 * rho).abs() < 1e-15);
    for _ in 0..20_000 {
        sys.step(1e-7);
    }
    for i in 0..2 {
        assert_eq!(sys.grains.pos[i][2], 0.0005);
        assert_eq!(sys.grains.vel[i][2], 0.0);
        assert_eq!(sys.grains.omega[i][0], 0.0);
        assert_eq!(sys.grains.omega[i][1], 0.0);
    }
    assert!(sys.grains.omega[0][2].abs() > 0.0, "friction must spin the disks");
}

#[test]
fn no_contact_missed_at_high_speed() {
    // Grains cross several skins per step; the list must still hold every overlapping pair.
    let region = Region::Box { lo: [0.0; 3], hi: [0.05; 3] };
    let pack = random_pack(&region, 0.001, 0.002, PackTarget::Count(400), 9, 100_000).unwrap();
    let mut g = Grains::new(Shape::Sphere);
    let mut rng = SplitMix64::new(2);
    for (x, r) in pack {
        let i = g.push(x, r, 2500.0, 0).unwrap();
        g.vel[i] = [rng.range(-50.0, 50.0), rng.range(-50.0, 50.0), rng.range(-50.0, 50.0)];
    }
    let mut sys = DemSystem::new(g, vec![], vec![material("m", 1e7, 0.3, 0.5, 0.3)], DemParams::default()).unwrap();
    let dt = 2e-5; // up to 1 mm per step, 2.5x the 0.4 mm skin
    let mut checked = 0;
    for _ in 0..50 {
        sys.step(dt);
        let g = &sys.grains;
        let mut brute = 0;
        for i in 0..g.len() {
            for j in i + 1..g.len() {
                let d: f64 = (0..3).map(|a| (g.pos[i][a] - g.pos[j][a]).powi(2)).sum::<f64>().sqrt();
                if d < g.radius[i] + g.radius[j] {
                    brute += 1;
                }
            }
        }
        assert_eq!(sys.contact_count(), brute, "step {}", sys.steps);
        checked += brute;
    }
    assert!(checked > 0, "the test must see contacts");
}

#[test]
fn fast_grain_from_afar_still_hits_the_wall() {
    // Walls are only tested for grains near them at the last list build; a grain crossing
    // many skins must still bounce off an elastic wall with its speed.
    let mut g = Grains::new(Shape::Sphere);
    g.push([0.0, 0.0, 0.05], 0.002, 2500.0, 0).unwrap();
    g.push([0.5, 0.5, 0.5], 0.002, 2500.0, 0).unwrap(); // a second grain, far away
    g.vel[0] = [0.0, 0.0, -20.0];
    let walls = vec![wetpack_dem::Wall::Plane { point: [0.0; 3], normal: [0.0, 0.0, 1.0], material: 0 }];
    let mut sys = DemSystem::new(g, walls, vec![material("m", 1e7, 0.3, 1.0, 0.0)], DemParams::default()).unwrap();
    for _ in 0..20_000 {
        sys.step(2e-7);
    }
    let vz = sys.grains.vel[0][2];
    assert!((vz - 20.0).abs() < 0.2, "rebound speed {vz}");
    assert!(sys.grains.pos[0][2] > 0.002);
}

/// Grains and walls added after the system was built take part like the others: the second
/// grain, pushed onto the floor after construction, and a wall added later both push back.
#[test]
fn grains_and_walls_added_after_construction_feel_their_contacts() {
    use wetpack_dem::verification::material;
    use wetpack_dem::{DemParams, DemSystem, Grains, Shape, Wall};
    let floor = || Wall::Plane { point: [0.0; 3], normal: [0.0, 0.0, 1.0], material: 0 };
    let mut g = Grains::new(Shape::Sphere);
    g.push([0.0, 0.0, 0.0009], 0.001, 2500.0, 0).unwrap();
    let params = DemParams { gravity: [0.0; 3], ..Default::default() };
    let mut sys = DemSystem::new(g, vec![floor()], vec![material("m", 1e7, 0.3, 0.6, 0.4)], params).unwrap();
    sys.step(1e-7);
    // A second grain, 0.1 mm into the floor, far from the first.
    sys.grains.push([0.01, 0.0, 0.0009], 0.001, 2500.0, 0).unwrap();
    // And a side wall the first grain overlaps by 0.1 mm.
    sys.walls.push(Wall::Plane { point: [-0.0009, 0.0, 0.0], normal: [1.0, 0.0, 0.0], material: 0 });
    sys.invalidate_forces();
    for _ in 0..10 {
        sys.step(1e-7);
    }
    let g = &sys.grains;
    let (a, b) = (g.id.iter().position(|&i| i == 0).unwrap(), g.id.iter().position(|&i| i == 1).unwrap());
    assert!(g.vel[b][2] > 0.0, "the late grain is pushed off the floor: {:?}", g.vel[b]);
    assert!(g.vel[a][0] > 0.0, "the late wall pushes the first grain: {:?}", g.vel[a]);
    // The late grain moves as it would in a system built with it.
    let mut g = Grains::new(Shape::Sphere);
    g.push([0.01, 0.0, 0.0009], 0.001, 2500.0, 0).unwrap();
    let params = DemParams { gravity: [0.0; 3], ..Default::default() };
    let mut alone = DemSystem::new(g, vec![floor()], vec![material("m", 1e7, 0.3, 0.6, 0.4)], params).unwrap();
    for _ in 0..10 {
        alone.step(1e-7);
    }
    assert_eq!(sys.grains.vel[b], alone.grains.vel[0], "same floor contact, same response");
}
