//! `wetpack bench roofline`: this machine's memory bandwidth, measured by a stream-like kernel,
//! and the fraction of it that two kernels of a step reach: the pressure smoother (one
//! red-black Gauss-Seidel sweep) and the colour advection (one 3D VOF step).
//!
//! The bandwidth kernel is `a += s b` over two arrays of 2^26 doubles (24 bytes per element:
//! read a and b, write a). It writes only lines it has read, as the two kernels do, so no
//! write-allocate traffic hides in any of the three counts (a plain copy `a = b` moves 24
//! bytes per element, not the 16 the STREAM convention counts, and made the smoother seem
//! faster than memory). Bytes are counted as every array a kernel passes over, once per pass
//! it makes over it, a read as 8 bytes per cell and a write of the same array as 8 more;
//! neighbour reads that hit the cache are not counted. A red-black sweep without periodic
//! axes makes one fused pass over `c_x, c_y, c_z, 1/diag, rhs` and `x`, writing `x`: 7 x 8 =
//! 56 bytes per cell (the two colours of one sweep each passing over the grid would move 112).
//! A VOF step marks the cells with `c > 1/2`
//! (read `c`, write `c_c`: 16 bytes) and then, per direction, computes the face fluxes (read
//! `c`, `u_d`, write the flux: 24 bytes) and updates the colour (read flux, `c_c`, `u_d`, `c`,
//! write `c`: 40 bytes): 16 + 3 x 64 = 208 bytes per cell.

use super::best_of;
use super::flow::density_jump_poisson;
use rayon::prelude::*;
use std::process::ExitCode;
use std::time::Instant;
use wetpack_fluid::vof::advect::VofAdvection;
use wetpack_grid::Block;

/// Bytes per cell of one red-black sweep, counted as the module's doc says.
const SWEEP_BYTES: f64 = 56.0;
/// Bytes per cell of one 3D colour advection step, counted as the module's doc says.
const VOF_BYTES: f64 = 208.0;

/// Bytes per second of `a += s b` over `len` doubles (24 bytes per element), best of five
/// after one pass that touches every page, on the current pool.
fn stream_bandwidth(len: usize) -> f64 {
    let b = vec![1.0f64; len];
    let mut a = vec![0.0f64; len];
    let chunk = (len / (8 * rayon::current_num_threads())).max(1 << 14);
    let pass = |a: &mut [f64], s: f64| {
        a.par_chunks_mut(chunk).zip(b.par_chunks(chunk)).for_each(|(x, y)| {
            for (x, y) in x.iter_mut().zip(y) {
                *x += s * y;
            }
        })
    };
    pass(&mut a, 1.0);
    let mut best = f64::MAX;
    for _ in 0..5 {
        let t0 = Instant::now();
        pass(&mut a, 0.5);
        best = best.min(t0.elapsed().as_secs_f64());
    }
    assert_eq!(a[len - 1], 3.5);
    24.0 * len as f64 / best
}

/// Seconds of one red-black sweep (both colours) on the finest level of the n^3 density-jump
/// operator of `bench flow`, best of `repeats` after one warm-up sweep.
fn sweep_seconds(n: usize, repeats: usize) -> f64 {
    let (ps, b) = density_jump_poisson(n);
    let level = &ps.levels[0];
    let mut x = vec![0.0; b.len()];
    level.sweep(&mut x, &b, [0, 1]);
    let mut best = f64::MAX;
    for _ in 0..repeats {
        let t0 = Instant::now();
        level.sweep(&mut x, &b, [0, 1]);
        best = best.min(t0.elapsed().as_secs_f64());
    }
    best
}

/// Seconds of one 3D colour advection step on an n^3 unit box holding a sphere of phase 1
/// (radius 0.3) moved diagonally at 0.3 cells per step along each axis, best of `repeats`
/// after one warm-up step.
fn vof_seconds(n: usize, repeats: usize) -> f64 {
    let block = Block::single([1.0; 3], [n; 3], [0.0; 3]).expect("grid");
    let mut c = vec![0.0; block.len()];
    for (i, j, k) in block.owned() {
        let x = block.centre(i, j, k);
        let r = ((x[0] - 0.5).powi(2) + (x[1] - 0.5).powi(2) + (x[2] - 0.5).powi(2)).sqrt();
        c[block.idx(i, j, k)] = ((0.3 - r) / block.h + 0.5).clamp(0.0, 1.0);
    }
    let dt = 1.0;
    let speed = 0.3 * block.h / dt;
    let u = [vec![speed; block.len()], vec![speed; block.len()], vec![speed; block.len()]];
    let mut vof = VofAdvection::new(&block);
    let mut flux = vec![0.0; block.len()];
    // The sphere stays far from the box's faces over the steps timed: no ghost to fill.
    let mut fill = |_: &mut [f64]| {};
    vof.advect(&block, 3, &mut c, &u, dt, &mut fill, None, &mut flux);
    let mut best = f64::MAX;
    for _ in 0..repeats {
        let t0 = Instant::now();
        vof.advect(&block, 3, &mut c, &u, dt, &mut fill, None, &mut flux);
        best = best.min(t0.elapsed().as_secs_f64());
    }
    best
}

/// Run the roofline benchmark.
pub fn bench_roofline(threads: Option<usize>, quick: bool) -> anyhow::Result<ExitCode> {
    let all = threads.unwrap_or_else(rayon::current_num_threads).max(1);
    let (len, n) = if quick { (1 << 23, 64) } else { (1 << 26, 128) };
    println!(
        "bench roofline: stream kernel a += s b over {} doubles ({:.0} MiB per array), kernels on {n}^3 = {} cells",
        len,
        len as f64 * 8.0 / 1048576.0,
        n * n * n
    );
    let mut counts = vec![1];
    if all > 1 {
        counts.push(all);
    }
    for t in counts {
        let stream = best_of(t, 1, || stream_bandwidth(len))?;
        let sweep = best_of(t, 1, || sweep_seconds(n, 5))?;
        let vof = best_of(t, 1, || vof_seconds(n, 3))?;
        let cells = (n * n * n) as f64;
        let (bw_sweep, bw_vof) = (SWEEP_BYTES * cells / sweep, VOF_BYTES * cells / vof);
        println!("{t} thread(s):");
        println!("  stream a += s b: {:.2} GB/s", stream * 1e-9);
        println!(
            "  pressure smoother (red-black sweep, {SWEEP_BYTES:.0} B/cell): {:.2} ns per cell, {:.2} GB/s, {:.0} % of the stream kernel",
            1e9 * sweep / cells,
            bw_sweep * 1e-9,
            100.0 * bw_sweep / stream
        );
        println!(
            "  VOF step (3 sweeps, {VOF_BYTES:.0} B/cell): {:.2} ns per cell, {:.2} GB/s, {:.0} % of the stream kernel",
            1e9 * vof / cells,
            bw_vof * 1e-9,
            100.0 * bw_vof / stream
        );
        println!("ratio wetpack/stream (pressure smoother bandwidth, {t} thread(s)): {:.2}x", bw_sweep / stream);
        println!("ratio wetpack/stream (VOF step bandwidth, {t} thread(s)): {:.2}x", bw_vof / stream);
    }
    Ok(ExitCode::SUCCESS)
}
