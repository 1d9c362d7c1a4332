//! `wetpack run`: run a case with a progress bar.

use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use signal_hook::consts::{SIGINT, SIGTERM};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, AtomicUsize};
use std::sync::Arc;
use std::time::Instant;
use wetpack_case::run::{restart_case, run_case_until, RunEnd, RunObserver};
use wetpack_case::CaseError;

/// Progress bar over simulated time: time / end, dt, steps per second, ETA.
struct Bar {
    bar: Option<ProgressBar>,
    end: f64,
    started: Instant,
    quiet: bool,
}

impl RunObserver for Bar {
    fn start(&mut self, end: f64) {
        self.end = end;
        self.started = Instant::now();
        if !self.quiet {
            let bar = ProgressBar::new(1000);
            bar.set_style(
                ProgressStyle::with_template("{bar:40.cyan/blue} {msg} ETA {eta}")
                    .unwrap_or_else(|_| ProgressStyle::default_bar()),
            );
            self.bar = Some(bar);
        }
    }
    fn progress(&mut self, time: f64, dt: f64, steps: u64) {
        if let Some(b) = &self.bar {
            let rate = steps as f64 / self.started.elapsed().as_secs_f64().max(1e-9);
            b.set_position(((time / self.end) * 1000.0).round() as u64);
            b.set_message(format!("t {time:.4e}/{:.4e} s  dt {dt:.2e} s  {rate:.0} steps/s", self.end));
        }
    }
    fn warn(&mut self, message: &str) {
        if !self.quiet {
            match &self.bar {
                Some(b) => b.println(format!("warning: {message}")),
                None => eprintln!("warning: {message}"),
            }
        }
    }
    fn finish(&mut self) {
        if let Some(b) = self.bar.take() {
            b.finish();
        }
    }
}

/// How `run` and `restart` behave besides the case.
pub struct RunOptions {
    /// Output folder (default runs/<stem>).
    pub out: Option<PathBuf>,
    /// Overwrite a folder that already holds a run.
    pub force: bool,
    /// Worker threads.
    pub threads: Option<usize>,
    /// No progress bar or messages.
    pub quiet: bool,
}

/// A flag that SIGINT and SIGTERM set to their number, so the run stops after a whole step.
fn stop_flag() -> anyhow::Result<Arc<AtomicUsize>> {
    let flag = Arc::new(AtomicUsize::new(0));
    // A second signal, while the first waits for the step to end, stops at once.
    let pending = Arc::new(AtomicBool::new(false));
    for sig in [SIGINT, SIGTERM] {
        signal_hook::flag::register_conditional_shutdown(sig, 128 + sig, Arc::clone(&pending))
            .and_then(|_| signal_hook::flag::register(sig, Arc::clone(&pending)))
            .and_then(|_| signal_hook::flag::register_usize(sig, Arc::clone(&flag), sig as usize))
            .with_context(|| format!("cannot install the handler of signal {sig}"))?;
    }
    Ok(flag)
}

/// True when `dir` already holds a run's files.
fn holds_run(dir: &Path) -> bool {
    ["series.csv", "summary.json", "case.toml", "checkpoint"].iter().any(|f| dir.join(f).exists())
}

/// Run `case` into its output folder.
pub fn run(case: &Path, set: &[String], opts: RunOptions) -> anyhow::Result<ExitCode> {
    super::set_threads(opts.threads)?;
    let loaded = wetpack_case::load_case(case, set)?;
    let out = opts.out.unwrap_or_else(|| {
        PathBuf::from("runs")
            .join(case.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "case".into()))
    });
    if holds_run(&out) && !opts.force {
        anyhow::bail!(
            "output folder {} already holds a run; pass --force to overwrite it, --restart {} to continue it, or --out to choose another folder",
            out.display(),
            out.display()
        );
    }
    if opts.force && out.join("checkpoint").exists() {
        std::fs::remove_dir_all(out.join("checkpoint"))
            .with_context(|| format!("cannot remove the old checkpoint in {}", out.display()))?;
    }
    std::fs::create_dir_all(&out).with_context(|| format!("cannot create output folder {}", out.display()))?;
    if !opts.quiet {
        eprintln!("wetpack: running {} into {}", case.display(), out.display());
    }
    let stop = stop_flag()?;
    let mut bar = Bar { bar: None, end: 1.0, started: Instant::now(), quiet: opts.quiet };
    finish(wetpack_verify::on_pool(|| run_case_until(&loaded, &out, &mut bar, &stop)), &out, opts.quiet)
}

/// Continue the run in `dir` from its checkpoint.
pub fn restart(dir: &Path, set: &[String], opts: RunOptions) -> anyhow::Result<ExitCode> {
    super::set_threads(opts.threads)?;
    if opts.out.as_deref().is_some_and(|o| o != dir) {
        anyhow::bail!(
            "--out {}: a restart continues in its own folder ({})",
            opts.out.unwrap_or_default().display(),
            dir.display()
        );
    }
    if !opts.quiet {
        eprintln!("wetpack: continuing the run in {}", dir.display());
    }
    let stop = stop_flag()?;
    let mut bar = Bar { bar: None, end: 1.0, started: Instant::now(), quiet: opts.quiet };
    finish(wetpack_verify::on_pool(|| restart_case(dir, set, &mut bar, &stop)), dir, opts.quiet)
}

/// A fault exits with status 3 and its one-line message; other errors go up (status 2).
fn finish(end: Result<RunEnd, CaseError>, out: &Path, quiet: bool) -> anyhow::Result<ExitCode> {
    match end {
        Ok(end) => Ok(report(end, out, quiet)),
        Err(e @ CaseError::Fault { .. }) => {
            eprintln!("error: {e}");
            Ok(ExitCode::from(3))
        }
        Err(e) => Err(e.into()),
    }
}

/// Say how the run ended; the exit status (0 finished, 128 + the signal when interrupted).
fn report(end: RunEnd, out: &Path, quiet: bool) -> ExitCode {
    match end {
        RunEnd::Finished(summary) => {
            if !quiet {
                eprintln!(
                    "wetpack: {} steps, {} grains, {} cells, {:.1} s wall; results in {}",
                    summary.steps,
                    summary.particles,
                    summary.cells,
                    summary.wall_seconds,
                    out.display()
                );
            }
            ExitCode::SUCCESS
        }
        RunEnd::Interrupted { signal, time, steps, checkpoint } => {
            let name = if signal == SIGTERM as usize { "SIGTERM" } else { "SIGINT" };
            eprintln!(
                "wetpack: stopped by {name} at t = {time:e} s after step {steps}; state saved in {}; continue with: wetpack run --restart {}",
                checkpoint.display(),
                out.display()
            );
            ExitCode::from(128 + signal as u8)
        }
    }
}
