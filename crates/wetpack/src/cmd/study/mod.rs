//! `wetpack study STUDY.toml`: run every case of a study, as many at once as the cores allow,
//! each in its own process and folder (`OUT/cases/NAME`), then write the report
//! (`OUT/report/report.md` and its figures).
//!
//! A finished case (its summary.json exists) is skipped on a second call; a case that was
//! stopped (a checkpoint without a summary) continues from its checkpoint. SIGINT or SIGTERM
//! to the study (or to its process group) stops the cases after their current step, each
//! with a checkpoint, so that the next call goes on where this one stopped: the study passes
//! the signal on to each case, which runs in a process group of its own.

mod report;
mod trends;

use trends::report_trends;

use anyhow::Context;
use signal_hook::consts::{SIGINT, SIGTERM};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitCode, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};
use wetpack_case::output::plot::plain_number;
use wetpack_case::study::{read_study, Study, StudyCase};

/// How a case of the study stands.
#[derive(Debug, Clone, PartialEq)]
pub enum CaseState {
    /// Not run yet, or stopped: to run.
    Pending,
    /// Finished (summary.json written).
    Done,
    /// Its run failed: exit status and the last line it printed.
    Failed(String),
}

/// Options of `wetpack study`.
pub struct StudyOptions {
    /// Preset (default: the study's).
    pub preset: Option<String>,
    /// Output folder (default runs/<study stem>-<preset>).
    pub out: Option<PathBuf>,
    /// Cases at once (default: one per core).
    pub jobs: Option<usize>,
    /// Overrides for every case.
    pub set: Vec<String>,
    /// No progress lines.
    pub quiet: bool,
}

fn folder(out: &Path, c: &StudyCase) -> PathBuf {
    out.join("cases").join(&c.name)
}

/// Start the run of one case; its output goes to the case folder's log.txt.
/// `exe` is the wetpack executable as found when the study started: a binary rebuilt in place
/// since then is still found at that path (the running process's own link would name the
/// replaced file).
fn launch(exe: &Path, study: &Study, c: &StudyCase, dir: &Path, threads: usize) -> anyhow::Result<Child> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let log = std::fs::File::create(dir.join("log.txt"))
        .with_context(|| format!("cannot write {}/log.txt", dir.display()))?;
    let mut cmd = Command::new(exe);
    cmd.arg("run").arg("--quiet").args(["--threads", &threads.to_string()]);
    if dir.join("checkpoint/state.bin").exists() && !dir.join("summary.json").exists() {
        cmd.arg("--restart").arg(dir);
    } else {
        cmd.arg(&study.case).arg("--out").arg(dir).arg("--force");
        for s in &c.set {
            cmd.args(["--set", s]);
        }
    }
    cmd.stdout(log.try_clone()?).stderr(log).stdin(Stdio::null());
    // Each case in a process group of its own: a signal reaches the cases through the study
    // alone ([`forward`]), once. A case signalled twice stops at once, without its checkpoint.
    use std::os::unix::process::CommandExt;
    cmd.process_group(0);
    cmd.spawn().with_context(|| format!("cannot start {}", exe.display()))
}

/// Pass the signal `sig` that stopped the study on to a running case, which then stops after
/// its step with a checkpoint.
fn forward(child: &Child, sig: usize) {
    let status = Command::new("kill").arg(format!("-{sig}")).arg(child.id().to_string()).stderr(Stdio::null()).status();
    if !status.is_ok_and(|s| s.success()) {
        eprintln!("wetpack study: could not pass signal {sig} to case process {}", child.id());
    }
}

/// Simulated time a running case has reached (its series' last row), s.
fn reached(dir: &Path) -> f64 {
    std::fs::read_to_string(dir.join("series.csv"))
        .ok()
        .and_then(|t| t.lines().last().and_then(|l| l.split(',').next()).and_then(|v| v.parse().ok()))
        .unwrap_or(0.0)
}

/// A running case's progress line: simulated time `t` of `end` s, and the wall time left at
/// the rate since it started (from `from` s, a restart's checkpoint) `wall` s ago. The end is
/// the latest it stops: a case that breaks through stops earlier.
fn progress(t: f64, from: f64, end: f64, wall: f64) -> String {
    let frac = (t / end).clamp(0.0, 1.0);
    let left = if t > from {
        format!("at most {:.0} s left", wall * (end - t).max(0.0) / (t - from))
    } else {
        "time left not known yet".into()
    };
    format!("t = {} of {} s ({:.0} %), {left}", plain_number(t), plain_number(end), 100.0 * frac)
}

/// What stopped a case that faulted (its fault.json): the quantity, its value and the time.
fn fault_of(dir: &Path) -> Option<String> {
    let text = std::fs::read_to_string(dir.join("fault.json")).ok()?;
    let f: serde_json::Value = serde_json::from_str(&text).ok()?;
    Some(format!("{} = {} at t = {} s", f["quantity"].as_str()?, f["value"], f["time"]))
}

/// The last line a failed case printed.
fn last_words(dir: &Path) -> String {
    std::fs::read_to_string(dir.join("log.txt"))
        .ok()
        .and_then(|t| t.lines().rev().find(|l| !l.trim().is_empty()).map(str::to_string))
        .unwrap_or_default()
}

/// Run the study and write its report; exit 1 when a case failed, 130/143 when stopped.
pub fn study(path: &Path, opts: StudyOptions) -> anyhow::Result<ExitCode> {
    let study = match read_study(path, opts.preset.as_deref(), &opts.set) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return Ok(ExitCode::from(2));
        }
    };
    let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "study".into());
    let out = opts.out.unwrap_or_else(|| PathBuf::from("runs").join(format!("{stem}-{}", study.preset)));
    if opts.jobs == Some(0) {
        anyhow::bail!("--jobs = 0: give at least 1");
    }
    let cores = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    let jobs = opts.jobs.unwrap_or(cores).clamp(1, study.cases.len().max(1));
    let threads = (cores / jobs).max(1);
    let exe = std::env::current_exe().context("cannot find the wetpack executable")?;
    let stop = Arc::new(AtomicUsize::new(0));
    for sig in [SIGINT, SIGTERM] {
        signal_hook::flag::register_usize(sig, Arc::clone(&stop), sig as usize)?;
    }
    let mut state: Vec<CaseState> = study
        .cases
        .iter()
        .map(|c| {
            let dir = folder(&out, c);
            // A faulted run writes its summary too (with the fault in it): the fault decides.
            if let Some(why) = fault_of(&dir) {
                CaseState::Failed(format!(
                    "stopped on a fault before ({why}); delete the case's folder to run it again"
                ))
            } else if dir.join("summary.json").exists() {
                CaseState::Done
            } else {
                CaseState::Pending
            }
        })
        .collect();
    let done_before = state.iter().filter(|s| **s == CaseState::Done).count();
    if !opts.quiet {
        eprintln!(
            "wetpack study: {} cases ({} finished before), preset {}, {jobs} at a time with {threads} thread(s) each, into {}",
            study.cases.len(),
            done_before,
            study.preset,
            out.display()
        );
        for (c, s) in study.cases.iter().zip(&state) {
            if let CaseState::Failed(why) = s {
                eprintln!("  {}: {why}", c.name);
            }
        }
    }
    // (case, process, start, simulated time it started from: a restart's checkpoint).
    let mut running: Vec<(usize, Child, Instant, f64)> = Vec::new();
    let mut next = 0;
    let mut last_report = Instant::now();
    let mut forwarded = false;
    loop {
        while stop.load(Ordering::Relaxed) == 0 && running.len() < jobs && next < study.cases.len() {
            if state[next] == CaseState::Pending {
                let c = &study.cases[next];
                let dir = folder(&out, c);
                let from = if dir.join("checkpoint/state.bin").exists() { reached(&dir) } else { 0.0 };
                match launch(&exe, &study, c, &dir, threads) {
                    Ok(child) => running.push((next, child, Instant::now(), from)),
                    Err(e) => {
                        // The other cases go on; this one is reported failed.
                        state[next] = CaseState::Failed(format!("{e:#}"));
                        if !opts.quiet {
                            eprintln!("  {}: {:?}", c.name, state[next]);
                        }
                    }
                }
            }
            next += 1;
        }
        if running.is_empty() {
            break;
        }
        let signal = stop.load(Ordering::Relaxed);
        if signal != 0 && !forwarded {
            running.iter().for_each(|(_, child, _, _)| forward(child, signal));
            forwarded = true;
        }
        std::thread::sleep(Duration::from_millis(200));
        let mut k = 0;
        while k < running.len() {
            let (i, child, _, _) = &mut running[k];
            match child.try_wait()? {
                Some(status) => {
                    let dir = folder(&out, &study.cases[*i]);
                    state[*i] = match status.code() {
                        Some(0) => CaseState::Done,
                        Some(130 | 143) => CaseState::Pending,
                        code => CaseState::Failed(format!("exit {code:?}: {}", last_words(&dir))),
                    };
                    if !opts.quiet {
                        eprintln!("  {}: {:?}", study.cases[*i].name, state[*i]);
                    }
                    running.remove(k);
                }
                None => k += 1,
            }
        }
        if !opts.quiet && last_report.elapsed() > Duration::from_secs(10) {
            for (i, _, started, from) in &running {
                let c = &study.cases[*i];
                let t = reached(&folder(&out, c));
                eprintln!("  {}: {}", c.name, progress(t, *from, c.end, started.elapsed().as_secs_f64()));
            }
            last_report = Instant::now();
        }
    }
    let signal = stop.load(Ordering::Relaxed);
    let written = report::write_report(&study, &out, &state)?;
    if signal != 0 {
        // The report holds the cases finished so far; the others read "not finished" (with
        // their series so far) or "not run".
        eprintln!(
            "wetpack study: stopped; every case left a checkpoint, the finished ones are in {}. Run the same command again to go on.",
            written.display()
        );
        return Ok(ExitCode::from(128 + signal as u8));
    }
    let failed = state.iter().filter(|s| matches!(s, CaseState::Failed(_))).count();
    if !opts.quiet {
        eprintln!(
            "wetpack study: report in {}{}",
            written.display(),
            if failed > 0 { format!("; {failed} case(s) failed") } else { String::new() }
        );
    }
    Ok(if failed > 0 { ExitCode::from(1) } else { ExitCode::SUCCESS })
}

#[cfg(test)]
mod tests {
    use super::progress;
    use super::report::sig3;

    /// Report values read as a person writes them: three significant figures below 100, whole
    /// numbers up to 100 000, exponents beyond.
    #[test]
    fn report_numbers_have_three_significant_figures() {
        let cases =
            [(42.6843, "42.7"), (0.031249, "0.0312"), (1623.4, "1623"), (142_000.0, "1.42e5"), (-52.2, "-52.2")];
        for (x, want) in cases {
            assert_eq!(sig3(x), want, "{x}");
        }
        assert_eq!(sig3(0.0), "0");
        assert_eq!(sig3(3.9e-3), "3.90e-3");
    }

    /// The time left comes from the rate since the case started, not from the time a
    /// restart's checkpoint had already reached.
    #[test]
    fn progress_counts_the_rate_since_the_start() {
        // Restarted at 10 s, at 12 s after 60 s of wall: 2 simulated s a minute, 48 s to go.
        assert_eq!(progress(12.0, 10.0, 60.0, 60.0), "t = 12 of 60 s (20 %), at most 1440 s left");
        assert_eq!(progress(0.25, 0.0, 60.0, 5.0), "t = 0.25 of 60 s (0 %), at most 1195 s left");
        assert_eq!(progress(10.0, 10.0, 60.0, 30.0), "t = 10 of 60 s (17 %), time left not known yet");
    }
}
