//! `wetpack run`: run a case with a progress bar.

use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;
use wetpack_case::run::{run_case, RunObserver};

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

/// Run `case` into `out` (default runs/<stem>).
pub fn run(
    case: &Path,
    out: Option<PathBuf>,
    set: &[String],
    threads: Option<usize>,
    quiet: bool,
) -> anyhow::Result<ExitCode> {
    super::set_threads(threads)?;
    let loaded = wetpack_case::load_case(case, set)?;
    let out = out.unwrap_or_else(|| {
        PathBuf::from("runs")
            .join(case.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "case".into()))
    });
    std::fs::create_dir_all(&out).with_context(|| format!("cannot create output folder {}", out.display()))?;
    if !quiet {
        eprintln!("wetpack: running {} into {}", case.display(), out.display());
    }
    let mut bar = Bar { bar: None, end: 1.0, started: Instant::now(), quiet };
    let summary = run_case(&loaded, &out, &mut bar)?;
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
    Ok(ExitCode::SUCCESS)
}
