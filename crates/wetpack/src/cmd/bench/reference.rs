//! `wetpack bench reference`: the reference case of `cases/reference/study.toml` at 120 degrees
//! with the pack mobile, at the study's `paper` preset (the gap resolved) and its `fine` preset
//! (the gap averaged at 0.1 mm), each from the start to breakthrough (or its `time.end`). For
//! each it prints the wall time, the steps, the mean step, the cell-steps per second and each
//! stage's share of the run, and two ratios: against the paper's cost (9 CPU hours for its case,
//! whose 120-degree run it shows to 14.25 s: 2 274 CPU seconds per simulated second), as CPU
//! time per simulated second with every thread counted; and against the target of 10 minutes of
//! wall time to breakthrough. `--quick`: the `quick` preset for one simulated second. Outputs go
//! to `runs/bench-reference-PRESET/`. Run it from the repository's root.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;
use wetpack_case::load::load_case;
use wetpack_case::run::{run_case, Silent};
use wetpack_case::study::read_study;

/// The paper's CPU time for its case, s.
const PAPER_CPU_SECONDS: f64 = 9.0 * 3600.0;
/// How far its 120-degree case is shown, simulated s.
const PAPER_SIMULATED: f64 = 14.25;
/// The target wall time from start to breakthrough, s.
const TARGET_WALL: f64 = 600.0;
/// The study case the benchmark runs.
const CASE: &str = "theta_120-mode_mobile";

/// Run the benchmark.
pub fn bench_reference(threads: Option<usize>, quick: bool) -> anyhow::Result<ExitCode> {
    let study_file = Path::new("cases/reference/study.toml");
    if !study_file.exists() {
        anyhow::bail!("{} not found: run `wetpack bench reference` from the repository's root", study_file.display());
    }
    let threads = threads.unwrap_or_else(rayon::current_num_threads).max(1);
    let runs: &[(&str, Option<f64>)] = if quick { &[("quick", Some(1.0))] } else { &[("paper", None), ("fine", None)] };
    for &(preset, end) in runs {
        let study = read_study(study_file, Some(preset), &[])?;
        let case = study
            .cases
            .iter()
            .find(|c| c.name == CASE)
            .ok_or_else(|| anyhow::anyhow!("{}: no case {CASE}", study_file.display()))?;
        let mut set = case.set.clone();
        set.extend(["output.images=false", "output.plots=false", "output.interval=1.0"].map(String::from));
        if let Some(e) = end {
            set.push(format!("time.end={e}"));
        }
        let loaded = load_case(&study.case, &set)?;
        let out = PathBuf::from(format!("runs/bench-reference-{preset}"));
        if out.exists() {
            std::fs::remove_dir_all(&out)?;
        }
        std::fs::create_dir_all(&out)?;
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build()?;
        let clock = Instant::now();
        let s = pool.install(|| run_case(&loaded, &out, &mut Silent))?;
        let wall = clock.elapsed().as_secs_f64();
        let simulated = s.end_time;
        println!(
            "reference case, preset {preset} ({}), {CASE}, {} cells, {} grains, {threads} threads:",
            study.about, s.cells, s.particles
        );
        println!("  wall: {wall:.1} s");
        match s.breakthrough_time {
            Some(t) => println!("  breakthrough at {t:.3} s"),
            None => println!("  no breakthrough by {simulated:.3} s (the run's end)"),
        }
        let steps = s.steps.max(1);
        println!("  steps: {}, mean dt {:.3e} s", s.steps, simulated / steps as f64);
        println!("  cell-steps per second: {:.3e}", s.cells as f64 * s.steps as f64 / wall);
        if let Some(stages) = &s.stage_seconds {
            let total: f64 = stages.values().sum();
            let shares: Vec<String> =
                stages.iter().map(|(k, v)| format!("{k} {:.1} %", 100.0 * v / total.max(f64::MIN_POSITIVE))).collect();
            println!("  stages: {}", shares.join(", "));
        }
        let ours = wall * threads as f64 / simulated.max(f64::MIN_POSITIVE);
        let paper = PAPER_CPU_SECONDS / PAPER_SIMULATED;
        println!(
            "ratio wetpack/paper (CPU time per simulated second, ours as wall x threads; paper {paper:.0} s, ours {ours:.0} s): {:.1}x",
            paper / ours
        );
        match s.breakthrough_time {
            Some(_) => println!(
                "ratio wetpack/target (wall to breakthrough, target {TARGET_WALL:.0} s): {:.2}x",
                TARGET_WALL / wall
            ),
            None => println!(
                "ratio wetpack/target (wall to breakthrough, target {TARGET_WALL:.0} s): not measured, no breakthrough"
            ),
        }
    }
    Ok(ExitCode::SUCCESS)
}
