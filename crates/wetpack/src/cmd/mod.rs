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
