//! One module per subcommand.

pub mod bench;
pub mod check;
pub mod plot;
pub mod run;
pub mod study;
pub mod validate;

/// Set the size of the global thread pool (once per process).
pub fn set_threads(threads: Option<usize>) -> anyhow::Result<()> {
    if let Some(n) = threads {
        if n == 0 {
            anyhow::bail!("--threads = 0: give at least 1");
        }
        rayon::ThreadPoolBuilder::new().num_threads(n).build_global()?;
    }
    Ok(())
}

/// Run `f` on one of the worker threads of the global pool (see [`set_threads`]), so that the
/// parallel loops inside it run on the pool directly. Called from a thread outside the pool,
/// every loop hands its work over and puts the calling thread to sleep until it is done: a
/// wake-up per loop, thousands per step, 8 % of a one-thread run of the reference cell.
pub fn on_pool<T: Send>(f: impl FnOnce() -> T + Send) -> T {
    // A scope's body runs on a worker thread of the pool.
    rayon::scope(|_| f())
}
