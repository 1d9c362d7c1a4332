//! `wetpack bench scaling`: how the cost of a two-phase coupled step grows with the grid. A
//! periodic 3D box of mobile spheres (5 cells across, one per 8^3 cells, at 60 degrees) with
//! water below oil is stepped at 32^3, 64^3, 96^3 and 128^3 cells (32 768 to 2 097 152), and
//! the benchmark prints the time per cell-step at each size, the spread between the largest
//! and the smallest size (multigrid makes the step O(N): target at most 1.5), two threads
//! against one at the largest size (target at least 1.7) and the resident memory per cell of
//! the largest system (target at most 400 bytes).

use super::couple::pack_of;
use std::process::ExitCode;
use std::time::Instant;
use wetpack_couple::system::StageSeconds;

/// Resident memory of this process, bytes, if known.
fn resident_bytes() -> Option<f64> {
    wetpack_case::memory::resident_bytes().map(|b| b as f64)
}

/// What stepping one size measured.
struct Sized {
    cells: f64,
    /// Seconds per cell-step on each thread count asked for.
    per_cell_step: Vec<f64>,
    /// Each stage's seconds over the timed steps, on each thread count.
    stages: Vec<StageSeconds>,
    /// Resident bytes the system added, per cell (measured on the first size only).
    bytes_per_cell: Option<f64>,
}

/// Build the pack of `per_side`^3 spheres and time `steps` steps of 1e-4 s after one warm-up
/// step, on each of `threads`.
fn step_size(per_side: usize, steps: usize, threads: &[usize], memory: bool) -> anyhow::Result<Sized> {
    let before = if memory { resident_bytes() } else { None };
    let mut per_cell_step = Vec::new();
    let mut stages = Vec::new();
    let mut bytes_per_cell = None;
    let mut cells = 0.0;
    for &t in threads {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(t).build()?;
        let mut split = StageSeconds::default();
        let seconds = pool.install(|| {
            let mut sys = pack_of(per_side, 5.0, 8, true, Some(true));
            cells = sys.flow.dom.block.cells() as f64;
            sys.step(1e-4);
            let t0 = Instant::now();
            for _ in 0..steps {
                split.add(&sys.step(1e-4).seconds);
            }
            let seconds = t0.elapsed().as_secs_f64();
            if bytes_per_cell.is_none() {
                bytes_per_cell = before.zip(resident_bytes()).map(|(b, a)| (a - b) / cells);
            }
            seconds
        });
        per_cell_step.push(seconds / (cells * steps as f64));
        stages.push(split);
    }
    Ok(Sized { cells, per_cell_step, stages, bytes_per_cell })
}

/// Run the scaling benchmark.
pub fn bench_scaling(threads: Option<usize>, quick: bool) -> anyhow::Result<ExitCode> {
    let all = threads.unwrap_or_else(rayon::current_num_threads).max(1);
    // Spheres per side (8 cells apart): the grid is 8 x per_side cells along each axis.
    let (sides, steps): (&[usize], usize) = if quick { (&[6, 4], 2) } else { (&[16, 12, 8, 4], 3) };
    println!(
        "bench scaling: periodic 3D pack of mobile spheres (d = 5 cells, one per 8^3 cells, 60 degrees), water below oil, dt 1e-4 s, {steps} steps per size"
    );
    // The largest first, so that its resident memory is measured before any other system has
    // grown the heap; it alone runs on one thread as well.
    let mut rows = Vec::new();
    for (i, &side) in sides.iter().enumerate() {
        let counts: Vec<usize> = if i == 0 && all > 1 { vec![all, 1] } else { vec![all] };
        let r = step_size(side, steps, &counts, i == 0)?;
        println!(
            "{:>9.0} cells, {:>5} spheres: {:.3e} s per cell-step on {all} thread(s) ({:.3e} cell-steps/s)",
            r.cells,
            side * side * side,
            r.per_cell_step[0],
            1.0 / r.per_cell_step[0]
        );
        rows.push(r);
    }
    let (large, small) = (&rows[0], &rows[rows.len() - 1]);
    let spread = large.per_cell_step[0] / small.per_cell_step[0];
    println!(
        "time per cell-step at {:.0} cells over that at {:.0} cells: {spread:.2} (target at most 1.5)",
        large.cells, small.cells
    );
    println!("ratio target/spread (time per cell-step, largest over smallest size, target 1.5): {:.2}x", 1.5 / spread);
    if large.per_cell_step.len() > 1 {
        let (many, one) = (&large.stages[0], &large.stages[1]);
        let each: Vec<String> =
            many.named().iter().zip(one.named()).map(|((name, t), (_, t1))| format!("{name} {:.2}x", t1 / t)).collect();
        println!("  {all} threads/1 thread by stage ({:.0} cells): {}", large.cells, each.join(", "));
        let share: Vec<String> =
            one.named().iter().map(|(name, t)| format!("{name} {:.1} %", 100.0 * t / one.total())).collect();
        println!("  stage shares on 1 thread ({:.0} cells): {}", large.cells, share.join(", "));
        println!(
            "ratio {all} threads/1 thread ({:.0} cells, cell-steps/s, target 1.7): {:.2}x",
            large.cells,
            large.per_cell_step[1] / large.per_cell_step[0]
        );
    }
    match large.bytes_per_cell {
        Some(b) => {
            println!("memory: {b:.0} bytes per cell (resident, {:.0} cells; target at most 400)", large.cells);
            println!("ratio target/wetpack (bytes per cell, target 400): {:.2}x", 400.0 / b);
        }
        None => println!("memory: resident size not readable on this system (/proc/self/status)"),
    }
    Ok(ExitCode::SUCCESS)
}
