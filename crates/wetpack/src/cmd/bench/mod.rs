//! `wetpack bench NAME`: speed figures and ratios against peer runs, printed.

mod capillary;
mod couple;
mod dem;
mod flow;
mod reference;
mod roofline;
mod scaling;

use anyhow::bail;
use std::process::ExitCode;

/// Run benchmark `name`.
pub fn bench(name: &str, threads: Option<usize>, quick: bool) -> anyhow::Result<ExitCode> {
    match name {
        "dem" => dem::bench_dem(threads, quick),
        "flow" => flow::bench_flow(threads, quick),
        "capillary-rise" => capillary::bench_capillary(quick),
        "couple" => couple::bench_couple(threads, quick),
        "reference" => reference::bench_reference(threads, quick),
        "scaling" => scaling::bench_scaling(threads, quick),
        "roofline" => roofline::bench_roofline(threads, quick),
        other => bail!(
            "unknown benchmark `{other}`; available: dem, flow, capillary-rise, couple, reference, scaling, roofline"
        ),
    }
}

/// Best of `repeats` timings of `f` on a pool of `threads` threads, seconds.
pub fn best_of<F: FnMut() -> f64 + Send>(threads: usize, repeats: usize, mut f: F) -> anyhow::Result<f64> {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build()?;
    let mut best = f64::MAX;
    for _ in 0..repeats {
        best = best.min(pool.install(&mut f));
    }
    Ok(best)
}
