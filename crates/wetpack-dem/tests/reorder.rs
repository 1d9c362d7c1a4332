//! Large systems are reordered in memory for locality; the physics must not notice: a run
//! with reordering follows the same trajectories as one without, to round-off.

use wetpack_dem::pack::{random_pack, PackTarget, Region};
use wetpack_dem::rng::SplitMix64;
use wetpack_dem::verification::material;
use wetpack_dem::{DemParams, DemSystem, Grains, Shape, Wall};

fn system() -> (DemSystem, Vec<[f64; 3]>) {
    let region = Region::Box { lo: [0.0; 3], hi: [0.04; 3] };
    let pack = random_pack(&region, 0.001, 0.0012, PackTarget::Count(2000), 4, 1_000_000).unwrap();
    let mut g = Grains::new(Shape::Sphere);
    let mut rng = SplitMix64::new(8);
    let mut vels = vec![[0.0; 3]; pack.len()];
    for (k, _) in pack.iter().enumerate() {
        vels[k] = [rng.range(-0.3, 0.3), rng.range(-0.3, 0.3), rng.range(-0.3, 0.3)];
    }
    let start: Vec<[f64; 3]> = pack.iter().map(|p| p.0).collect();
    for ((x, r), v) in pack.into_iter().zip(vels) {
        let i = g.push(x, r, 2500.0, 0).unwrap();
        g.vel[i] = v;
    }
    let mut walls = Vec::new();
    for a in 0..3 {
        let mut n = [0.0; 3];
        n[a] = 1.0;
        walls.push(Wall::Plane { point: [0.0; 3], normal: n, material: 0 });
        n[a] = -1.0;
        walls.push(Wall::Plane { point: [0.04; 3], normal: n, material: 0 });
    }
    let params = DemParams { gravity: [0.0, 0.0, -9.81], ..Default::default() };
    (DemSystem::new(g, walls, vec![material("m", 1e7, 0.3, 0.6, 0.4)], params).unwrap(), start)
}

#[test]
fn reordering_keeps_ids_histories_and_trajectories() {
    // a reorders (its default), b keeps the input order: only summation order differs.
    let (mut a, start) = system();
    let (mut b, _) = system();
    b.params.reorder = false;
    for _ in 0..3000 {
        a.step(5e-6);
        b.step(5e-6);
    }
    assert!(a.neighbours.builds() >= 2, "the run must rebuild the list");
    assert!(a.grains.id.iter().enumerate().any(|(k, &id)| k != id), "the grains must have been reordered");
    // Every grain keeps its own start position.
    for k in 0..a.grains.len() {
        assert_eq!(a.grains.start_pos[k], start[a.grains.id[k]]);
    }
    let n = a.grains.len();
    let ka = a.grains.kinetic_energy();
    let kb = b.grains.kinetic_energy();
    assert!(a.contact_count() > 0);
    assert!(((ka - kb) / ka).abs() < 1e-12, "kinetic energy {ka} vs {kb}");
    // Same grain, same place (b's grain m is at index m).
    let mut worst: f64 = 0.0;
    for k in 0..n {
        let id = a.grains.id[k];
        assert_eq!(b.grains.id[id], id);
        for c in 0..3 {
            worst = worst.max((a.grains.pos[k][c] - b.grains.pos[id][c]).abs());
        }
    }
    assert!(worst < 1e-12, "positions differ by {worst} m");
}

#[test]
fn advance_over_many_steps_equals_single_steps() {
    // advance() fuses each step's closing half kick with the next step's opening kick and
    // drift; it must give the very same numbers as separate steps, list rebuilds and
    // reorderings included.
    let (mut a, _) = system();
    let (mut b, _) = system();
    a.advance(5e-6, 3000);
    for _ in 0..3000 {
        b.step(5e-6);
    }
    assert!(a.neighbours.builds() >= 2, "the run must rebuild the list");
    assert_eq!(a.steps, b.steps);
    assert_eq!(a.time, b.time);
    assert_eq!(a.grains.pos, b.grains.pos);
    assert_eq!(a.grains.vel, b.grains.vel);
    assert_eq!(a.grains.omega, b.grains.omega);
    assert_eq!(a.grains.force, b.grains.force);
    // The per-grain outputs are stored only at a run's last step, so they must match too.
    assert_eq!(a.grains.torque, b.grains.torque);
    assert_eq!(a.grains.contact_force, b.grains.contact_force);
    assert_eq!(a.grains.normal_force_sum, b.grains.normal_force_sum);
    assert!(a.grains.normal_force_sum.iter().any(|&v| v > 0.0));
    // External loads (read only when some are set) enter both the same way.
    for s in [&mut a, &mut b] {
        s.grains.ext_force[3] = [1e-4, 0.0, 2e-4];
        s.grains.ext_torque[5] = [0.0, 1e-7, 0.0];
        s.invalidate_forces();
    }
    a.advance(5e-6, 200);
    for _ in 0..200 {
        b.step(5e-6);
    }
    assert_eq!(a.grains.pos, b.grains.pos);
    assert_eq!(a.grains.omega, b.grains.omega);
    assert_eq!(a.grains.force, b.grains.force);
    assert_eq!(a.grains.torque, b.grains.torque);
    let g = &a.grains;
    let k = (0..g.len()).find(|&k| g.ext_force[k][0] != 0.0).expect("the loaded grain");
    let gravity = a.params.gravity;
    for c in 0..3 {
        let load = g.force[k][c] - g.contact_force[k][c] - g.mass[k] * gravity[c];
        assert!((load - g.ext_force[k][c]).abs() < 1e-12, "external force {c}: {load}");
    }
}
