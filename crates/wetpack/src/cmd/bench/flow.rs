//! `wetpack bench flow`: cell-steps per second of the single-phase solver on one thread and
//! on all, for the lid-driven cavity at 256^2 (Re 1000) and a 3D square duct of about one
//! million cells, and the pressure-solve time per unknown from 32^3 to 192^3.

use super::best_of;
use std::process::ExitCode;
use std::time::Instant;
use wetpack_fluid::poisson::Poisson;
use wetpack_fluid::{FlowDomain, FlowParams, FlowSolver};
use wetpack_grid::{Block, BoundaryKind, CellMask, Face, FaceBoundaries};

fn cavity(n: usize) -> FlowSolver {
    let block = Block::single([1.0, 1.0, 1.0 / n as f64], [n, n, 1], [0.0; 3]).expect("grid");
    let mask = CellMask::all_open(&block);
    let mut wv = [[0.0; 3]; 6];
    wv[Face::YMax as usize] = [1.0, 0.0, 0.0];
    let dom =
        FlowDomain::new(block, FaceBoundaries([BoundaryKind::Wall; 6]), wv, &mask, false, &[], 0.0).expect("domain");
    FlowSolver::new(dom, 1.0, 1e-3, FlowParams { dt_max: 1.0, ..Default::default() })
}

fn duct(n: [usize; 3]) -> FlowSolver {
    use BoundaryKind::*;
    let h = 1.0 / n[1] as f64;
    let block = Block::single([n[0] as f64 * h, 1.0, n[2] as f64 * h], n, [0.0; 3]).expect("grid");
    let mask = CellMask::all_open(&block);
    let dom = FlowDomain::new(
        block,
        FaceBoundaries([Periodic, Periodic, Wall, Wall, Wall, Wall]),
        [[0.0; 3]; 6],
        &mask,
        false,
        &[],
        0.0,
    )
    .expect("domain");
    FlowSolver::new(dom, 1.0, 0.01, FlowParams { gravity: [1.0, 0.0, 0.0], dt_max: 0.01, ..Default::default() })
}

/// Cell-steps per second of `steps` steps after `warm` warm-up steps.
fn rate(
    make: &(dyn Fn() -> FlowSolver + Sync),
    warm: usize,
    steps: usize,
    threads: usize,
) -> anyhow::Result<(f64, f64, f64)> {
    let mut iters = (0.0, 0.0);
    let mut cells = 0.0;
    let t = best_of(threads, 2, || {
        let mut s = make();
        cells = s.dom.block.cells() as f64;
        for _ in 0..warm {
            let dt = s.stable_dt(f64::MAX);
            s.step(dt);
        }
        let t0 = Instant::now();
        let (mut pi, mut vi) = (0usize, 0usize);
        for _ in 0..steps {
            let dt = s.stable_dt(f64::MAX);
            let st = s.step(dt);
            pi += st.pressure.iterations;
            vi += st.viscous.iter().map(|v| v.iterations).sum::<usize>();
        }
        iters = (pi as f64 / steps as f64, vi as f64 / steps as f64);
        t0.elapsed().as_secs_f64()
    })?;
    Ok((cells * steps as f64 / t, iters.0, iters.1))
}

/// The pressure operator of an n^3 box with a Dirichlet face and density jump 1000 across the
/// mid-plane, and a smooth right-hand side for it.
pub(super) fn density_jump_poisson(n: usize) -> (Poisson, Vec<f64>) {
    let block = Block::single([1.0; 3], [n; 3], [0.0; 3]).expect("grid");
    let active = vec![true; block.len()];
    let mut ps = Poisson::new(block.clone(), [false; 3], &active, 1e-8);
    let h2 = block.h * block.h;
    for (i, j, k) in block.owned() {
        let id = block.idx(i, j, k);
        let beta = if block.centre(i, j, k)[2] < 0.5 { 1.0 } else { 1e-3 };
        if i > 0 {
            ps.levels[0].c[0][id] = beta / h2;
        }
        if j > 0 {
            ps.levels[0].c[1][id] = beta / h2;
        }
        if k > 0 {
            let below = if block.centre(i, j, k - 1)[2] < 0.5 { 1.0 } else { 1e-3 };
            ps.levels[0].c[2][id] = 2.0 / (1.0 / beta + 1.0 / below) / h2;
        } else {
            ps.levels[0].dirichlet_mut(2)[id] = 2.0 * beta / h2;
        }
    }
    ps.update();
    let mut b = vec![0.0; block.len()];
    for (i, j, k) in block.owned() {
        let c = block.centre(i, j, k);
        b[block.idx(i, j, k)] = (7.0 * c[0]).sin() * (5.0 * c[1]).cos() + c[2];
    }
    (ps, b)
}

/// Seconds per unknown of one pressure solve (relative tolerance 1e-8) on
/// [`density_jump_poisson`]'s box.
fn poisson_time(n: usize) -> (f64, usize) {
    let (mut ps, mut b) = density_jump_poisson(n);
    let mut x = vec![0.0; b.len()];
    let t0 = Instant::now();
    let st = ps.solve(&mut b, &mut x, 1.0);
    (t0.elapsed().as_secs_f64() / (n * n * n) as f64, st.iterations)
}

/// Run the flow benchmark.
pub fn bench_flow(threads: Option<usize>, quick: bool) -> anyhow::Result<ExitCode> {
    let all = threads.unwrap_or_else(rayon::current_num_threads);
    let (nc, nd, steps) = if quick { (128, [32, 48, 48], 10) } else { (256, [112, 96, 96], 20) };
    println!(
        "bench flow: single-phase projection solver (TVD advection, implicit viscosity, MG-PCG pressure, tol 1e-8)"
    );
    for (name, make) in [
        (format!("cavity {nc}^2 Re 1000"), Box::new(move || cavity(nc)) as Box<dyn Fn() -> FlowSolver + Sync>),
        (format!("duct {}x{}x{} = {} cells", nd[0], nd[1], nd[2], nd[0] * nd[1] * nd[2]), Box::new(move || duct(nd))),
    ] {
        let (r1, pi, vi) = rate(make.as_ref(), 5, steps, 1)?;
        println!("{name}: 1 thread  {r1:.3e} cell-steps/s ({pi:.1} pressure, {vi:.1} viscous iterations per step)");
        if all > 1 {
            let (rn, _, _) = rate(make.as_ref(), 5, steps, all)?;
            println!("{name}: {all} threads {rn:.3e} cell-steps/s");
            println!("ratio {all} threads/1 thread ({name}, cell-steps/s): {:.2}x", rn / r1);
        }
    }
    let sizes: &[usize] = if quick { &[32, 64] } else { &[32, 64, 96, 128, 192] };
    let pool = rayon::ThreadPoolBuilder::new().num_threads(all).build()?;
    for &n in sizes {
        let (t, it) = pool.install(|| poisson_time(n));
        println!(
            "pressure solve {n}^3 (density jump 1000, {all} threads): {:.1} ns per unknown, {it} iterations",
            t * 1e9
        );
    }
    Ok(ExitCode::SUCCESS)
}
