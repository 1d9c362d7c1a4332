//! `wetpack bench dem`: 20 000 spheres (d = 2 mm, E 5e6 Pa, nu 0.45, e 0.5, mu 0.5, density 2500) are poured
//! into a box and settled under gravity with dt = 1e-5 s; then 3 000 steps of the settled bed
//! are timed on one thread and on all threads. The same bed, parameters and skin run in
//! LIGGGHTS (`pair_style gran model hertz tangential history`, walls `wall/gran`) from a script
//! this command writes, and particle-steps per second of both are compared.

use anyhow::{anyhow, bail, Context};
use std::path::Path;
use std::process::{Command, ExitCode};
use std::time::Instant;
use wetpack_dem::pack::{random_pack, settle, PackTarget, Region};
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

fn write_liggghts(dir: &Path, bed: &Bed, steps: usize) -> anyhow::Result<()> {
    let g = &bed.sys.grains;
    let mut data = format!(
        "LIGGGHTS data file: settled bed\n\n{} atoms\n1 atom types\n\n{:e} {:e} xlo xhi\n{:e} {:e} ylo yhi\n{:e} {:e} zlo zhi\n\nAtoms\n\n",
        g.len(),
        bed.lo[0],
        bed.hi[0],
        bed.lo[1],
        bed.hi[1],
        bed.lo[2],
        bed.hi[2]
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
            x[2]
        ));
    }
    std::fs::write(dir.join("bed.data"), data)?;
    let skin = bed.sys.neighbours.skin();
    let (lo, hi) = (bed.lo, bed.hi);
    let script = format!(
        "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\ncommunicate single vel yes\nunits si\n\
         read_data bed.data\nneighbor {skin:e} bin\nneigh_modify delay 0\n\
         fix m1 all property/global youngsModulus peratomtype 5e6\n\
         fix m2 all property/global poissonsRatio peratomtype 0.45\n\
         fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5\n\
         fix m4 all property/global coefficientFriction peratomtypepair 1 0.5\n\
         pair_style gran model hertz tangential history\npair_coeff * *\ntimestep 1e-5\n\
         fix gravi all gravity 9.81 vector 0.0 0.0 -1.0\n\
         fix w1 all wall/gran model hertz tangential history primitive type 1 xplane {:e}\n\
         fix w2 all wall/gran model hertz tangential history primitive type 1 xplane {:e}\n\
         fix w3 all wall/gran model hertz tangential history primitive type 1 yplane {:e}\n\
         fix w4 all wall/gran model hertz tangential history primitive type 1 yplane {:e}\n\
         fix w5 all wall/gran model hertz tangential history primitive type 1 zplane {:e}\n\
         fix w6 all wall/gran model hertz tangential history primitive type 1 zplane {:e}\n\
         fix integr all nve/sphere\nthermo 1000\nrun 1\nrun {steps}\n",
        lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]
    );
    std::fs::write(dir.join("in.bench"), script)?;
    Ok(())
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
    let dir = std::env::temp_dir().join(format!("wetpack-bench-dem-{}", std::process::id()));
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    write_liggghts(&dir, &b, steps)?;
    let mut liggghts: Option<f64> = None;
    for _ in 0..REPEATS {
        match run_liggghts(&dir, steps)? {
            Some(t) => liggghts = Some(liggghts.map_or(t, |b: f64| b.min(t))),
            None => break,
        }
    }
    match liggghts {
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
    let _ = std::fs::remove_dir_all(&dir);
    Ok(ExitCode::SUCCESS)
}
