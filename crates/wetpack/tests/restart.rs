//! Checkpoint and restart through the binary: a run continued from its checkpoint, or stopped
//! by a signal and continued, writes bit for bit what the uninterrupted run writes.

use std::path::{Path, PathBuf};
use std::process::Command;

mod common;
use common::{repo, wetpack};

/// Overrides shared by both runs: f64 fields, no images or plots (they hold nothing the
/// fields do not).
const QUIET_OUTPUT: &[&str] =
    &["output.precision=\"f64\"", "output.images=false", "output.plots=false", "output.particles=true"];

fn run(case: &str, out: &Path, sets: &[String]) -> std::process::Output {
    let mut c = wetpack();
    c.args(["run", "--quiet"]).arg(repo().join(case)).arg("--out").arg(out);
    for s in sets.iter().map(String::as_str).chain(QUIET_OUTPUT.iter().copied()) {
        c.args(["--set", s]);
    }
    c.output().unwrap()
}

fn restart(dir: &Path) -> std::process::Output {
    wetpack().args(["run", "--quiet", "--restart"]).arg(dir).output().unwrap()
}

/// series.csv without its wall_seconds column.
fn series_without_wall(dir: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(dir.join("series.csv")).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let wall = header.iter().position(|h| *h == "wall_seconds").unwrap();
    text.lines()
        .map(|l| l.split(',').enumerate().filter(|(i, _)| *i != wall).map(|(_, c)| c).collect::<Vec<_>>().join(","))
        .collect()
}

fn outputs(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    for sub in ["fields", "particles"] {
        if let Ok(rd) = std::fs::read_dir(dir.join(sub)) {
            files.extend(rd.map(|e| PathBuf::from(sub).join(e.unwrap().file_name())));
        }
    }
    files.sort();
    files
}

/// Files are written under a temporary name and renamed: none may be left behind.
fn assert_no_partial_files(dir: &Path) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            assert_no_partial_files(&p);
        } else {
            assert!(!p.to_string_lossy().contains(".partial"), "left behind: {}", p.display());
        }
    }
}

/// Every output file of `part` equals the one of `full`, byte for byte; series and summary
/// agree but for wall time. Returns how many output files `part` holds.
fn assert_identical(full: &Path, part: &Path) -> usize {
    assert_eq!(series_without_wall(full), series_without_wall(part), "series.csv differs");
    assert_eq!(common::summary_without_machine(full), common::summary_without_machine(part), "summary.json differs");
    let files = outputs(part);
    for f in &files {
        let (a, b) = (std::fs::read(full.join(f)).unwrap(), std::fs::read(part.join(f)).unwrap());
        assert!(a == b, "{} differs after the restart", f.display());
    }
    assert_eq!(std::fs::read(full.join("run.pvd")).unwrap(), std::fs::read(part.join("run.pvd")).unwrap());
    for dir in [full, part] {
        assert_no_partial_files(dir);
    }
    files.len()
}

/// Run `case` to `end` once straight through and once with a checkpoint at 0.6 `end`; wipe
/// everything the second run wrote but its checkpoint, restart it, and compare.
fn restart_reproduces(case: &str, end: f64, interval: f64) {
    let dir = tempfile::tempdir().unwrap();
    let (full, part) = (dir.path().join("full"), dir.path().join("part"));
    let sets = vec![format!("time.end={end}"), format!("output.interval={interval}")];
    let o = run(case, &full, &sets);
    assert!(o.status.success(), "{case}: {}", String::from_utf8_lossy(&o.stderr));
    let mut with_ckpt = sets.clone();
    with_ckpt.push(format!("output.checkpoint_interval={}", 0.6 * end));
    let o = run(case, &part, &with_ckpt);
    assert!(o.status.success(), "{case}: {}", String::from_utf8_lossy(&o.stderr));
    let total = outputs(&part).len();
    for sub in ["fields", "particles"] {
        let _ = std::fs::remove_dir_all(part.join(sub));
    }
    for f in ["series.csv", "summary.json", "run.pvd"] {
        std::fs::write(part.join(f), "").unwrap();
    }
    let o = restart(&part);
    assert!(o.status.success(), "{case} restart: {}", String::from_utf8_lossy(&o.stderr));
    let rewritten = assert_identical(&full, &part);
    assert!(rewritten > 0 && rewritten < total, "{case}: the restart wrote {rewritten} of {total} outputs");
}

#[test]
fn grains_only_run_restarts_bitwise() {
    restart_reproduces("cases/collapse.toml", 0.1, 0.02);
}

#[test]
fn single_phase_flow_restarts_bitwise() {
    restart_reproduces("cases/cavity.toml", 0.3, 0.05);
}

#[test]
fn two_phase_flow_restarts_bitwise() {
    restart_reproduces("cases/injection.toml", 0.1, 0.02);
}

#[test]
fn coupled_mobile_grains_in_two_phase_flow_restart_bitwise() {
    // The pack strip with its disks free and pulled across the flow, so that contacts, their
    // history and the grains' fluid momentum all carry over.
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(repo().join("cases/pack-injection.toml"))
        .unwrap()
        .replace("mode = \"fixed\"", "mode = \"mobile\"")
        + "\n[physics]\ngravity = [0.0, -9.81, 0.0]\n";
    let case = dir.path().join("mobile.toml");
    std::fs::write(&case, text).unwrap();
    restart_reproduces(case.to_str().unwrap(), 0.012, 0.003);
}

#[test]
fn coupled_fixed_wettable_grains_in_two_phase_flow_restart_bitwise() {
    // The reference cell with its pack held, the water meeting the first ring of oil-wet
    // disks: each fixed grain's colour account is taken back beside it after the restart too.
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(repo().join("cases/quickstart.toml"))
        .unwrap()
        .replace("mode = \"mobile\"", "mode = \"fixed\"");
    assert!(text.contains("mode = \"fixed\""));
    let case = dir.path().join("fixed.toml");
    std::fs::write(&case, text).unwrap();
    restart_reproduces(case.to_str().unwrap(), 0.2, 0.05);
}

#[test]
fn a_signal_stops_the_run_with_a_checkpoint_and_the_restart_finishes_it() {
    let dir = tempfile::tempdir().unwrap();
    let (full, part) = (dir.path().join("full"), dir.path().join("part"));
    let sets = vec!["time.end=0.2".to_string(), "output.interval=0.02".to_string()];
    let o = run("cases/injection.toml", &full, &sets);
    assert!(o.status.success());
    for (signal, code) in [("TERM", 143), ("INT", 130)] {
        let _ = std::fs::remove_dir_all(&part);
        let mut c = wetpack();
        c.args(["run", "--quiet"]).arg(repo().join("cases/injection.toml")).arg("--out").arg(&part);
        for s in sets.iter().map(String::as_str).chain(QUIET_OUTPUT.iter().copied()) {
            c.args(["--set", s]);
        }
        let child = c.stderr(std::process::Stdio::piped()).spawn().unwrap();
        // Wait until the run has written a few rows, then signal it.
        let t0 = std::time::Instant::now();
        while std::fs::read_to_string(part.join("series.csv")).map(|s| s.lines().count()).unwrap_or(0) < 3 {
            assert!(t0.elapsed().as_secs() < 120, "the run never got going");
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        let st = Command::new("kill").arg(format!("-{signal}")).arg(child.id().to_string()).status().unwrap();
        assert!(st.success());
        let o = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr).into_owned();
        assert_eq!(o.status.code(), Some(code), "SIG{signal}: {err}");
        assert!(err.contains(&format!("stopped by SIG{signal}")) && err.contains("--restart"), "{err}");
        let o = restart(&part);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        assert_identical(&full, &part);
    }
}

#[test]
fn damaged_or_foreign_checkpoints_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let part = dir.path().join("part");
    let sets = vec!["time.end=0.004".to_string(), "output.checkpoint_interval=0.002".to_string()];
    let o = run("cases/injection.toml", &part, &sets);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let ckpt = part.join("checkpoint/state.bin");
    let good = std::fs::read(&ckpt).unwrap();
    let mut flipped = good.clone();
    let n = flipped.len();
    flipped[n / 2] ^= 0x10;
    let mut version = good.clone();
    version[12] = 99;
    for (bytes, says) in [
        (flipped, "corrupt"),
        (good[..n - 100].to_vec(), "cut short"),
        (version, "format version 99"),
        (b"not a checkpoint".to_vec(), "not a Wetpack checkpoint"),
    ] {
        std::fs::write(&ckpt, bytes).unwrap();
        let o = restart(&part);
        let err = String::from_utf8_lossy(&o.stderr).into_owned();
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains(says) && err.contains("state.bin"), "expected `{says}` in: {err}");
    }
    std::fs::remove_file(&ckpt).unwrap();
    let o = restart(&part);
    assert!(String::from_utf8_lossy(&o.stderr).contains("cannot be read"));
    // Only time.end and output keys may change on a restart.
    std::fs::write(&ckpt, &good).unwrap();
    let o = wetpack()
        .args(["run", "--quiet", "--restart"])
        .arg(&part)
        .args(["--set", "fluids.surface_tension=0.02"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(2));
    assert!(err.contains("fluids.surface_tension") && err.contains("only time.end and output"), "{err}");
}

#[test]
fn an_existing_run_folder_is_kept_without_force() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let sets = vec!["time.end=0.004".to_string()];
    assert!(run("cases/injection.toml", &out, &sets).status.success());
    let o = run("cases/injection.toml", &out, &sets);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("already holds a run") && err.contains("--force"), "{err}");
    let mut c = wetpack();
    c.args(["run", "--quiet", "--force"]).arg(repo().join("cases/injection.toml")).arg("--out").arg(&out);
    c.args(["--set", "time.end=0.004"]);
    assert!(c.status().unwrap().success());
}

#[test]
fn a_fault_exits_3_with_a_diagnostic_and_keeps_the_last_good_state() {
    let dir = tempfile::tempdir().unwrap();
    // A fixed step 40 times the CFL limit of the water inlet: caught after the first step.
    let out = dir.path().join("cfl");
    let o = run("cases/injection.toml", &out, &["time.dt=0.02".into(), "time.end=0.2".into()]);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "one line: {err}");
    assert!(err.contains("step 1") && err.contains("cfl = ") && err.contains("fault.json"), "{err}");
    let diag: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("fault.json")).unwrap()).unwrap();
    assert_eq!(diag["quantity"], "cfl");
    assert!(diag["value"].as_f64().unwrap() > 0.5);
    // summary.json keeps what the run reached, with the fault.
    let summary = || -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
    };
    assert_eq!((summary()["fault"]["quantity"].clone(), summary()["steps"].clone()), ("cfl".into(), 1.into()));
    assert!(summary()["end_time"].as_f64().unwrap() > 0.0 && summary()["final_values"]["invading_volume"].is_f64());
    // The last good state is the start; the restart from it meets the same fault.
    let o = restart(&out);
    assert_eq!(o.status.code(), Some(3));
    assert!(String::from_utf8_lossy(&o.stderr).contains("step 1"));
    assert_eq!(summary()["fault"]["step"], 1);

    // Grains: a grain step a hundred times the Rayleigh limit drives the pack into itself.
    let out = dir.path().join("dem");
    let o = run("cases/collapse.toml", &out, &["time.dem_dt=2e-3".into(), "time.end=0.5".into()]);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert!(err.contains("grain") && !err.contains("panicked"), "{err}");
    let diag: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("fault.json")).unwrap()).unwrap();
    assert!(diag["place"]["grain"]["id"].is_u64(), "{diag}");
}
