//! `wetpack bench couple`: what the grain-fluid coupling costs. For 240 and 2 400 mobile disks
//! on a 2D grid and 1 000 mobile spheres in a 3D box, each in a periodic flow driven through
//! the pack, it prints the share of the step that grain tracking, forcing (with the second
//! projection) and the grain forces take, and the whole coupled step's cell-steps per second
//! on 1 and 2 threads. Last, a two-phase disk pack with and without the grains' contact angle
//! (without it the colour inside grains is carried like the fluid's), the two stepped in turn:
//! what the angle costs.
//! Then the two gap models side by side: a Hele-Shaw strip with fixed disks and a water-oil
//! front, the gap resolved by 4 cells or averaged on one layer at the same in-plane cells,
//! as wall time per simulated second.

use super::best_of;
use std::process::ExitCode;
use wetpack_couple::system::StageSeconds;
use wetpack_couple::verification::{couple, domain, fluid};
use wetpack_couple::{CoupledSystem, Mobility};
use wetpack_dem::{Grains, Shape};
use wetpack_grid::BoundaryKind::{Periodic, Wall};

/// A periodic box of `per_side`^dims grains of `d` cells' diameter on a lattice of `pitch`
/// cells, water driven along x at 1 m/s2.
fn pack(per_side: usize, d: f64, pitch: usize, three_d: bool) -> CoupledSystem {
    pack_of(per_side, d, pitch, three_d, None)
}

/// The same box, with `wet = Some(on)`: two-phase, water in the lower half and oil above
/// (sigma 0.013 N/m), grains at 60 degrees, their contact angle applied when `on`.
pub(super) fn pack_of(per_side: usize, d: f64, pitch: usize, three_d: bool, wet: Option<bool>) -> CoupledSystem {
    let h = 1e-4;
    let n = per_side * pitch;
    let (cells, size) =
        if three_d { ([n; 3], [n as f64 * h; 3]) } else { ([n, n, 1], [n as f64 * h, n as f64 * h, h]) };
    let mut flow = fluid(domain(size, cells, [Periodic; 6]), 1000.0, 1e-3, 1e-4, [0.0; 3]);
    flow.set_uniform_body(0, 1.0);
    if wet.is_some() {
        let b = flow.dom.block.clone();
        let mid = 0.5 * size[1] + 0.3 * h;
        let mut c = vec![0.0; b.len()];
        for (i, j, k) in b.owned() {
            let y = b.centre(i, j, k)[1];
            c[b.idx(i, j, k)] = ((mid - (y - 0.5 * h)) / h).clamp(0.0, 1.0);
        }
        flow.set_two_phase(c, [1000.0, 960.0], [1e-3, 0.034], 0.013);
    }
    let mut grains = Grains::new(if three_d { Shape::Sphere } else { Shape::Disk { length: h } });
    let at = |i: usize| (i as f64 + 0.5) * pitch as f64 * h;
    for k in 0..if three_d { per_side } else { 1 } {
        for j in 0..per_side {
            for i in 0..per_side {
                let z = if three_d { at(k) } else { 0.5 * h };
                grains.push([at(i), at(j), z], 0.5 * d * h, 2500.0, 0).expect("grain");
            }
        }
    }
    grains.contact_angle.iter_mut().for_each(|a| *a = 60f64.to_radians());
    let flow_ref = flow;
    let mut sys = couple(flow_ref, grains, vec![], Mobility::Mobile, wetpack_couple::forcing::ForcingKind::Ghost, true);
    if let Some(on) = wet {
        sys.params.grain_wetting = on;
        if !on {
            // Rebuilt without the grain cells (the constructor tracked them already).
            sys.flow.set_grain_cells(&[], &[], false);
        }
    }
    sys
}

/// A Hele-Shaw strip 24 x 12 mm with plates 1 mm apart (120 degrees through water), periodic
/// in the plane, on cells of b/4 = 0.25 mm: the gap resolved by 4 cells (`averaged` false) or
/// gap-averaged on one layer. Water in the left third pushed along x by a mean pressure
/// gradient of 2 kPa/m through a square lattice of 18 fixed disks, radius 1.25 mm.
fn gap_strip(averaged: bool) -> CoupledSystem {
    let (b, h) = (1.0e-3, 0.25e-3);
    let (nx, ny) = (96, 48);
    let (lx, ly) = (nx as f64 * h, ny as f64 * h);
    let bc = [Periodic, Periodic, Periodic, Periodic, Wall, Wall];
    let dom = if averaged {
        domain([lx, ly, h], [nx, ny, 1], bc).with_gap(b).expect("2D grid")
    } else {
        domain([lx, ly, b], [nx, ny, 4], bc)
    };
    let mut flow = fluid(dom, 960.0, 0.34, 1e-2, [0.0; 3]);
    let bl = flow.dom.block.clone();
    let mut c = vec![0.0; bl.len()];
    for (i, j, k) in bl.owned() {
        c[bl.idx(i, j, k)] = if bl.centre(i, j, k)[0] < lx / 3.0 { 1.0 } else { 0.0 };
    }
    flow.set_two_phase(c, [1000.0, 960.0], [1e-3, 0.34], 0.013);
    let theta = 120f64.to_radians();
    if averaged {
        flow.set_plate_angles(theta, theta);
    } else {
        let mut walls = [None; 6];
        walls[4] = Some(theta);
        walls[5] = Some(theta);
        flow.set_wall_angles(walls);
    }
    // 2 kPa/m over the mean density.
    flow.set_uniform_body(0, 2000.0 / 980.0);
    let mut grains = Grains::new(Shape::Disk { length: b });
    for j in 0..3 {
        for i in 0..6 {
            let x = [(i as f64 + 0.5) * lx / 6.0, (j as f64 + 0.5) * ly / 3.0, 0.5 * bl.global_size()[2]];
            grains.push(x, 1.25e-3, 2500.0, 0).expect("grain");
        }
    }
    grains.contact_angle.iter_mut().for_each(|a| *a = theta);
    couple(flow, grains, vec![], Mobility::Fixed, wetpack_couple::forcing::ForcingKind::Ghost, true)
}

/// Wall seconds per simulated second over `steps` steps at each model's own stable time step
/// (after 2 warm-up steps), best of two runs, and the simulated time of one run.
fn per_simulated_second(
    make: &(dyn Fn() -> CoupledSystem + Sync),
    steps: usize,
    threads: usize,
) -> anyhow::Result<(f64, f64)> {
    let mut simulated = 0.0;
    let best = best_of(threads, 2, || {
        let mut s = make();
        for _ in 0..2 {
            let dt = s.stable_dt();
            s.step(dt);
        }
        let (t0, clock) = (s.flow.time, std::time::Instant::now());
        for _ in 0..steps {
            let dt = s.stable_dt();
            s.step(dt);
        }
        simulated = s.flow.time - t0;
        clock.elapsed().as_secs_f64() / simulated
    })?;
    Ok((best, simulated))
}

/// Rounds of the comparison with and without the grains' contact angle.
const ANGLE_ROUNDS: usize = 3;

/// Steps of each round of that comparison: the angle's cost grows over the first steps as the
/// ghost's interfaces form (one binary read +21.6 % over ten steps and +24.7 % over thirty;
/// docs/performance.md).
const ANGLE_STEPS: usize = 30;

/// Rounds of a single system's measurement.
const ROUNDS: usize = 2;

/// Summed stage times of `steps` steps (after 2 warm-up steps each) of the `N` systems
/// `make(0..N)`, stepped in turn, one step of each at a time, so that a slow spell of the
/// machine weighs on all alike; each system's best of `rounds` rounds, and the cell-steps of
/// one system.
fn measure_in_turn<const N: usize>(
    make: &(dyn Fn(usize) -> CoupledSystem + Sync),
    steps: usize,
    threads: usize,
    rounds: usize,
) -> anyhow::Result<([StageSeconds; N], f64)> {
    let mut best = [StageSeconds::default(); N];
    let mut cells = 0.0;
    best_of(threads, rounds, || {
        let mut systems: [CoupledSystem; N] = std::array::from_fn(make);
        cells = systems[0].flow.dom.block.cells() as f64;
        for s in systems.iter_mut() {
            for _ in 0..2 {
                s.step(1e-4);
            }
        }
        let mut sum = [StageSeconds::default(); N];
        for _ in 0..steps {
            for (s, t) in systems.iter_mut().zip(sum.iter_mut()) {
                t.add(&s.step(1e-4).seconds);
            }
        }
        for (b, t) in best.iter_mut().zip(sum) {
            if b.total() == 0.0 || t.total() < b.total() {
                *b = t;
            }
        }
        sum.iter().map(StageSeconds::total).sum()
    })?;
    Ok((best, cells * steps as f64))
}

/// Run the benchmark.
pub fn bench_couple(threads: Option<usize>, quick: bool) -> anyhow::Result<ExitCode> {
    let all = threads.unwrap_or_else(rayon::current_num_threads).max(1);
    let steps = if quick { 3 } else { 10 };
    type Make = Box<dyn Fn() -> CoupledSystem + Sync>;
    let cases: Vec<(&str, Make)> = if quick {
        vec![
            ("64 disks, 2D", Box::new(|| pack(8, 10.0, 16, false))),
            ("125 spheres, 3D", Box::new(|| pack(5, 8.0, 12, true))),
        ]
    } else {
        vec![
            ("240 disks, 2D", Box::new(|| pack(16, 20.0, 25, false))),
            ("2 400 disks, 2D", Box::new(|| pack(49, 10.0, 13, false))),
            ("1 000 spheres, 3D", Box::new(|| pack(10, 8.0, 10, true))),
        ]
    };
    for (name, make) in &cases {
        let ([one], work) = measure_in_turn(&|_| make(), steps, 1, ROUNDS)?;
        let ([many], _) = measure_in_turn(&|_| make(), steps, all, ROUNDS)?;
        let share = |x: f64| 100.0 * x / many.total();
        println!("{name}: {:.0} cells, {steps} steps", work / steps as f64);
        println!(
            "  shares on {all} threads: coupling {:.1} % (tracking {:.1} %, forcing and second projection {:.1} %, forces {:.1} %), DEM {:.1} %, flow step {:.1} %",
            share(many.coupling()),
            share(many.tracking),
            share(many.forcing),
            share(many.forces),
            share(many.dem),
            share(many.flow())
        );
        let split: Vec<String> = many.named().iter().map(|(n, t)| format!("{n} {:.1} %", share(*t))).collect();
        println!("  stages on {all} threads: {}", split.join(", "));
        println!(
            "  cell-steps per second: {:.3e} (1 thread), {:.3e} ({all} threads)",
            work / one.total(),
            work / many.total()
        );
        println!("ratio {all} threads/1 thread ({name}): {:.2}x", one.total() / many.total());
    }
    // What the grains' contact angle adds to a two-phase coupled step.
    let (per_side, pitch) = if quick { (8, 16) } else { (16, 25) };
    let name = format!("{} disks, 2D, two-phase", per_side * per_side);
    let d = if quick { 10.0 } else { 20.0 };
    let angle_steps = if quick { steps } else { ANGLE_STEPS };
    let ([off, on], work) =
        measure_in_turn(&|wet| pack_of(per_side, d, pitch, false, Some(wet == 1)), angle_steps, all, ANGLE_ROUNDS)?;
    println!("{name}: {:.0} cells, {angle_steps} steps", work / angle_steps as f64);
    println!(
        "  grain contact angle: {:.3e} s per step with, {:.3e} s without: {:+.1} % (limit +15 %)",
        on.total() / angle_steps as f64,
        off.total() / angle_steps as f64,
        100.0 * (on.total() / off.total() - 1.0)
    );
    let added: Vec<String> = on
        .named()
        .iter()
        .zip(off.named())
        .map(|((n, t), (_, t0))| format!("{n} {:+.1} %", 100.0 * (t - t0) / off.total()))
        .collect();
    println!("  what the angle adds, by stage (of the step without it): {}", added.join(", "));
    // At least 1/1.15 = 0.87x meets the limit.
    println!("ratio without/with (grain contact angle, {name}): {:.2}x", off.total() / on.total());
    // The two gap models at the same in-plane cells.
    let gap_steps = if quick { 10 } else { 40 };
    let (resolved, t_r) = per_simulated_second(&|| gap_strip(false), gap_steps, all)?;
    let (averaged, t_a) = per_simulated_second(&|| gap_strip(true), gap_steps, all)?;
    println!("Hele-Shaw strip with 18 fixed disks, water-oil, 0.25 mm cells, {gap_steps} steps:");
    println!("  gap resolved by 4 cells: {resolved:.3e} wall s per simulated s ({t_r:.3e} s simulated)");
    println!("  gap-averaged, one layer: {averaged:.3e} wall s per simulated s ({t_a:.3e} s simulated)");
    println!("ratio resolved/averaged (cost per simulated second, target 4x): {:.2}x", resolved / averaged);
    Ok(ExitCode::SUCCESS)
}
