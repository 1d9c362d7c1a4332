//! `wetpack bench dem`: 20 000 spheres (d = 2 mm, E 5e6 Pa, nu 0.45, e 0.5, mu 0.5, density 2500) are poured
//! into a box and settled under gravity with dt = 1e-5 s; then 3 000 steps of the settled bed
//! are timed on one thread and on all threads. The same bed, parameters and skin run in
//! LIGGGHTS (`pair_style gran model hertz tangential history`, walls `wall/gran`) from a script
//! this command writes, and particle-steps per second of both are compared.
//!
//! Then the reference case's grains: its rings of 240 disks (d = 5 mm, 1 mm long, the paper's material:
//! density 25 000, E 5e6 Pa, nu 0.45, e 0.3, mu 0.1) in the cell's rim (radius 50 mm), the cell
//! tilted so that gravity (9.81 m/s2 along -y) heaps them against the rim; settled, then 20 000
//! steps timed on one thread. LIGGGHTS has no disks: its peer is the same pack as spheres of
//! the same diameter in one layer between two plates a diameter apart, inside the same
//! cylinder (`zcylinder`); each grain then has the same in-plane contacts.

use anyhow::{anyhow, bail, Context};
use std::path::Path;
use std::process::{Command, ExitCode};
use std::time::Instant;
use wetpack_dem::pack::{random_pack, ring_lattice, settle, PackTarget, Region};
use wetpack_dem::verification::material;
use wetpack_dem::{DemParams, DemSystem, Grains, Shape, Wall};

struct Bed {
    sys: DemSystem,
    lo: [f64; 3],
    hi: [f64; 3],
}

fn bed(count: usize) -> anyhow::Result<Bed> {
    let r = 0.001;
    // Footprint so that the settled bed is about 40 diameters... as deep as it is wide / 1.5.
    let width = ((count as f64) * 4.19e-9 / 0.6 * 1.5).cbrt().max(0.01);
    let (lo, hi) = ([0.0; 3], [width, width, 3.0 * width]);
    let pack = random_pack(&Region::Box { lo, hi }, r, r, PackTarget::Count(count), 42, 1_000_000)
        .map_err(|e| anyhow!("{e}"))?;
    let mut g = Grains::new(Shape::Sphere);
    for (x, r) in pack {
        g.push(x, r, 2500.0, 0).map_err(|e| anyhow!("{e}"))?;
    }
    let mut walls = Vec::new();
    for a in 0..3 {
        let mut n = [0.0; 3];
        n[a] = 1.0;
        walls.push(Wall::Plane { point: lo, normal: n, material: 0 });
        n[a] = -1.0;
        walls.push(Wall::Plane { point: hi, normal: n, material: 0 });
    }
    let params = DemParams { gravity: [0.0, 0.0, -9.81], skin_fraction: 0.2, ..Default::default() };
    let sys =
        DemSystem::new(g, walls, vec![material("bench", 5e6, 0.45, 0.5, 0.5)], params).map_err(|e| anyhow!("{e}"))?;
    Ok(Bed { sys, lo, hi })
}

/// Best of `REPEATS` timings of `steps` steps from the settled bed.
const REPEATS: usize = 3;

fn time_steps(sys: &DemSystem, steps: usize, threads: usize) -> anyhow::Result<f64> {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build()?;
    let mut best = f64::MAX;
    for _ in 0..REPEATS {
        let mut s = sys.clone();
        s.invalidate_forces();
        let t = pool.install(|| {
            s.step(1e-5); // warm-up: forces and list
            let t0 = Instant::now();
            s.advance(1e-5, steps);
            t0.elapsed().as_secs_f64()
        });
        best = best.min(t);
    }
    Ok(best)
}

/// What the LIGGGHTS script needs of a settled scene: its box, its grains (positions,
/// diameters, densities; disks as spheres of their diameter), the wall fixes, the gravity
/// direction and the material (E, nu, e, mu).
struct PeerScene<'a> {
    lo: [f64; 3],
    hi: [f64; 3],
    grains: &'a Grains,
    /// z of every grain's centre, where the scene moves the disks to the middle of a layer.
    z: Option<f64>,
    walls: Vec<String>,
    gravity: [f64; 3],
    material: [f64; 4],
    skin: f64,
}

fn write_liggghts(dir: &Path, scene: &PeerScene, steps: usize) -> anyhow::Result<()> {
    let g = scene.grains;
    let (lo, hi) = (scene.lo, scene.hi);
    let mut data = format!(
        "LIGGGHTS data file: settled grains\n\n{} atoms\n1 atom types\n\n{:e} {:e} xlo xhi\n{:e} {:e} ylo yhi\n{:e} {:e} zlo zhi\n\nAtoms\n\n",
        g.len(),
        lo[0],
        hi[0],
        lo[1],
        hi[1],
        lo[2],
        hi[2]
    );
    for i in 0..g.len() {
        let x = g.pos[i];
        data.push_str(&format!(
            "{} 1 {:e} {:e} {:.17e} {:.17e} {:.17e}\n",
            i + 1,
            2.0 * g.radius[i],
            g.density[i],
            x[0],
            x[1],
            scene.z.unwrap_or(x[2])
        ));
    }
    std::fs::write(dir.join("bed.data"), data)?;
    let [e, nu, rest, mu] = scene.material;
    let gn = (scene.gravity[0].powi(2) + scene.gravity[1].powi(2) + scene.gravity[2].powi(2)).sqrt();
    let gd = scene.gravity.map(|v| v / gn);
    let walls: String = scene
        .walls
        .iter()
        .enumerate()
        .map(|(k, w)| format!("fix w{} all wall/gran model hertz tangential history primitive type 1 {w}\n", k + 1))
        .collect();
    let script = format!(
        "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\ncommunicate single vel yes\nunits si\n\
         read_data bed.data\nneighbor {:e} bin\nneigh_modify delay 0\n\
         fix m1 all property/global youngsModulus peratomtype {e:e}\n\
         fix m2 all property/global poissonsRatio peratomtype {nu}\n\
         fix m3 all property/global coefficientRestitution peratomtypepair 1 {rest}\n\
         fix m4 all property/global coefficientFriction peratomtypepair 1 {mu}\n\
         pair_style gran model hertz tangential history\npair_coeff * *\ntimestep 1e-5\n\
         fix gravi all gravity {gn} vector {} {} {}\n{walls}\
         fix integr all nve/sphere\nthermo 1000\nrun 1\nrun {steps}\n",
        scene.skin, gd[0], gd[1], gd[2]
    );
    std::fs::write(dir.join("in.bench"), script)?;
    Ok(())
}

/// The box walls of the bed, as LIGGGHTS primitives.
fn box_walls(lo: [f64; 3], hi: [f64; 3]) -> Vec<String> {
    (0..3).flat_map(|a| [lo[a], hi[a]].map(|v| format!("{}plane {v:e}", ["x", "y", "z"][a]))).collect()
}

/// LIGGGHTS wall time of the timed run, from its "Loop time of T on P procs for N steps" line.
fn run_liggghts(dir: &Path, steps: usize) -> anyhow::Result<Option<f64>> {
    let out = match Command::new("liggghts")
        .args(["-in", "in.bench", "-echo", "none", "-log", "none"])
        .current_dir(dir)
        .output()
    {
        Ok(o) => o,
        Err(_) => return Ok(None),
    };
    let text = String::from_utf8_lossy(&out.stdout);
    let needle = format!("for {steps} steps");
    for line in text.lines() {
        if line.starts_with("Loop time of") && line.contains(&needle) {
            let t: f64 = line
                .split_whitespace()
                .nth(3)
                .and_then(|s| s.parse().ok())
                .ok_or_else(|| anyhow!("cannot read `{line}`"))?;
            return Ok(Some(t));
        }
    }
    bail!("LIGGGHTS ran but printed no loop time; its output:\n{}{}", text, String::from_utf8_lossy(&out.stderr))
}

/// Best of `REPEATS` LIGGGHTS wall times of `steps` steps of `scene`, None without LIGGGHTS.
fn liggghts_seconds(scene: &PeerScene, steps: usize) -> anyhow::Result<Option<f64>> {
    let dir = std::env::temp_dir().join(format!("wetpack-bench-dem-{}", std::process::id()));
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    write_liggghts(&dir, scene, steps)?;
    let mut best: Option<f64> = None;
    for _ in 0..REPEATS {
        match run_liggghts(&dir, steps)? {
            Some(t) => best = Some(best.map_or(t, |b: f64| b.min(t))),
            None => break,
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    Ok(best)
}

/// The reference case's 240 disks heaped against the rim of a tilted cell (see the module
/// doc), `steps` steps timed on one thread, against LIGGGHTS on the same pack as one layer of
/// spheres.
fn hele_shaw_pack(steps: usize) -> anyhow::Result<()> {
    let (r, length, rim, centre) = (2.5e-3, 1e-3, 0.05, [0.05, 0.05]);
    // The reference case's rings (cases/reference/reference.toml, without its jitter).
    let region = Region::Annulus { centre, r_in: 0.005, r_out: 0.049, z: 0.5 * length };
    let pack = ring_lattice(&region, r, 0.0054).map_err(|e| anyhow!("{e}"))?;
    let count = pack.len();
    let mut g = Grains::new(Shape::Disk { length });
    for (x, r) in pack {
        g.push(x, r, 25_000.0, 0).map_err(|e| anyhow!("{e}"))?;
    }
    let walls = vec![Wall::CylinderInner { centre, radius: rim, material: 0 }];
    let params = DemParams { gravity: [0.0, -9.81, 0.0], skin_fraction: 0.2, ..Default::default() };
    let mut sys =
        DemSystem::new(g, walls, vec![material("paper", 5e6, 0.45, 0.3, 0.1)], params).map_err(|e| anyhow!("{e}"))?;
    let settle_steps = settle(&mut sys, 1e-5, 200_000, 1e-12);
    sys.refresh_forces();
    println!(
        "Hele-Shaw pack: {count} disks d = 5 mm (density 25 000, E 5e6 Pa, nu 0.45, e 0.3, mu 0.1) heaped against a 50 mm rim by g along -y, settled in {settle_steps} steps, {} contacts",
        sys.contact_count()
    );
    let t1 = time_steps(&sys, steps, 1)?;
    let rate1 = (count * steps) as f64 / t1;
    println!("wetpack 1 thread:  {t1:.3} s for {steps} steps, {rate1:.3e} particle-steps/s");
    let scene = PeerScene {
        lo: [0.0, 0.0, 0.0],
        hi: [2.0 * centre[0], 2.0 * centre[1], 2.0 * r],
        grains: &sys.grains,
        z: Some(r),
        walls: vec![
            "zplane 0".into(),
            format!("zplane {:e}", 2.0 * r),
            format!("zcylinder {rim:e} {:e} {:e}", centre[0], centre[1]),
        ],
        gravity: [0.0, -9.81, 0.0],
        material: [5e6, 0.45, 0.3, 0.1],
        skin: sys.neighbours.skin(),
    };
    match liggghts_seconds(&scene, steps)? {
        None => println!("LIGGGHTS not found (install the Debian package `liggghts`); skipping the comparison"),
        Some(tl) => {
            let rate_l = (count * steps) as f64 / tl;
            println!("LIGGGHTS 1 process (the pack as one layer of spheres): {tl:.3} s for {steps} steps, {rate_l:.3e} particle-steps/s");
            println!(
                "ratio wetpack/LIGGGHTS (particle-steps/s, {count}-disk Hele-Shaw pack, 1 thread): {:.2}x",
                rate1 / rate_l
            );
        }
    }
    Ok(())
}

/// Run the grain benchmark.
pub fn bench_dem(threads: Option<usize>, quick: bool) -> anyhow::Result<ExitCode> {
    let (count, steps) = if quick { (2_000, 500) } else { (20_000, 3_000) };
    let all = threads.unwrap_or_else(rayon::current_num_threads);
    println!("bench dem: {count} spheres d = 2 mm, E 5e6 Pa, nu 0.45, e 0.5, mu 0.5, dt 1e-5 s, box walls");
    let mut b = bed(count)?;
    let t0 = Instant::now();
    let settle_steps = settle(&mut b.sys, 1e-5, 40_000, 1e-12);
    b.sys.refresh_forces();
    println!(
        "settled in {settle_steps} steps ({:.1} s), {} contacts, bed top at {:.1} mm",
        t0.elapsed().as_secs_f64(),
        b.sys.contact_count(),
        1e3 * b.sys.grains.pos.iter().map(|p| p[2]).fold(0.0, f64::max)
    );
    let t1 = time_steps(&b.sys, steps, 1)?;
    let rate1 = (count * steps) as f64 / t1;
    println!("timings are the best of {REPEATS} runs");
    println!("wetpack 1 thread:  {t1:.2} s for {steps} steps, {rate1:.3e} particle-steps/s");
    let mut rate_n = rate1;
    if all > 1 {
        let tn = time_steps(&b.sys, steps, all)?;
        rate_n = (count * steps) as f64 / tn;
        println!("wetpack {all} threads: {tn:.2} s for {steps} steps, {rate_n:.3e} particle-steps/s");
        println!("ratio wetpack {all} threads/1 thread (particle-steps/s): {:.2}x", rate_n / rate1);
    }
    let scene = PeerScene {
        lo: b.lo,
        hi: b.hi,
        grains: &b.sys.grains,
        z: None,
        walls: box_walls(b.lo, b.hi),
        gravity: [0.0, 0.0, -9.81],
        material: [5e6, 0.45, 0.5, 0.5],
        skin: b.sys.neighbours.skin(),
    };
    match liggghts_seconds(&scene, steps)? {
        None => println!("LIGGGHTS not found (install the Debian package `liggghts`); skipping the comparison"),
        Some(tl) => {
            let rate_l = (count * steps) as f64 / tl;
            println!("LIGGGHTS 1 process: {tl:.2} s for {steps} steps, {rate_l:.3e} particle-steps/s");
            println!("ratio wetpack/LIGGGHTS (particle-steps/s, 1 thread): {:.2}x", rate1 / rate_l);
            if all > 1 {
                println!(
                    "ratio wetpack/LIGGGHTS (particle-steps/s, wetpack {all} threads vs 1 process): {:.2}x",
                    rate_n / rate_l
                );
            }
        }
    }
    hele_shaw_pack(if quick { 2_000 } else { 20_000 })?;
    Ok(ExitCode::SUCCESS)
}
