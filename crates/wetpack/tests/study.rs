//! `wetpack study`: every combination of the axes runs once, in parallel, into its own folder;
//! finished cases are skipped and stopped ones continued on a second call; the report holds a
//! row per case, the figures and the trend statements.

mod common;
use common::{repo, wetpack};

fn tiny_study(dir: &std::path::Path, values: &str, extra: &str) -> std::path::PathBuf {
    let text = format!(
        r#"
case = "{}"
preset = "short"
[presets.short]
set = ["time.end=0.01", "output.interval=0.005"]
about = "two outputs"
[[vary]]
name = "theta"
keys = ["wetting.walls", "wetting.grains"]
values = {values}
[[vary]]
name = "mode"
keys = ["coupling.mode"]
values = ["fixed", "mobile"]
{extra}
"#,
        repo().join("cases/pack-injection-averaged.toml").display()
    );
    let p = dir.join("study.toml");
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn a_study_runs_every_case_once_and_reports_them() {
    let dir = tempfile::tempdir().unwrap();
    let plates = r#"
[[extra]]
name = "theta_120-mode_mobile_plates"
values = ["120", "mobile, plate friction 0.1"]
set = ["wetting.walls=120", "wetting.grains=120", "coupling.mode=mobile", "grains.plate_friction=0.1",
       "physics.gravity=[0, 0, -9.81]"]
"#;
    let study = tiny_study(dir.path(), "[60, 120]", plates);
    let out = dir.path().join("out");
    let o = wetpack().arg("study").arg(&study).arg("--out").arg(&out).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "{err}");
    let names = [
        "theta_60-mode_fixed",
        "theta_60-mode_mobile",
        "theta_120-mode_fixed",
        "theta_120-mode_mobile",
        "theta_120-mode_mobile_plates",
    ];
    for n in names {
        let s: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("cases").join(n).join("summary.json")).unwrap())
                .unwrap();
        assert_eq!(s["end_time"].as_f64(), Some(0.01), "{n}");
        let case = std::fs::read_to_string(out.join("cases").join(n).join("case.toml")).unwrap();
        let theta = if n.contains("60") { "60.0" } else { "120.0" };
        assert!(case.contains(&format!("walls = {theta}")) && case.contains(&format!("grains = {theta}")), "{n}");
    }
    let report = std::fs::read_to_string(out.join("report/report.md")).unwrap();
    assert_eq!(report.matches("| finished |").count(), 5, "{report}");
    assert!(report.contains("mobile, plate friction 0.1"), "{report}");
    let plates = std::fs::read_to_string(out.join("cases/theta_120-mode_mobile_plates/case.toml")).unwrap();
    assert!(plates.contains("plate_friction = 0.1"), "{plates}");
    for f in ["figures/injection_pressure_60.png", "figures/fracture_percent.png", "images/theta_120-mode_mobile.png"] {
        assert!(out.join("report").join(f).exists(), "{f} missing");
        assert!(report.contains(f), "{f} not in the report");
    }
    assert!(report.contains("mode mobile: fracture rises with theta"), "{report}");
    assert!(report.contains("## Pressure scale") && report.contains("no radial estimate"), "{report}");

    // A second call finds every case finished; a case stopped with a checkpoint continues.
    std::fs::remove_file(out.join("cases/theta_60-mode_mobile/summary.json")).unwrap();
    let o = wetpack().arg("study").arg(&study).arg("--out").arg(&out).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success() && err.contains("4 finished before"), "{err}");
    assert!(out.join("cases/theta_60-mode_mobile/summary.json").exists());
}

#[test]
fn a_study_with_a_bad_value_is_refused_before_anything_runs() {
    let dir = tempfile::tempdir().unwrap();
    let study = tiny_study(dir.path(), "[60, 200]", "");
    let out = dir.path().join("out");
    let o = wetpack().arg("study").arg(&study).arg("--out").arg(&out).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("theta_200-mode_fixed") && err.contains("wetting.walls"), "{err}");
    assert!(!out.exists(), "nothing was written");
    let o = wetpack().arg("study").arg(&study).args(["--preset", "huge"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("short"));
    let lone = "[[extra]]\nname = \"lone\"\nvalues = [\"120\"]\nset = []";
    let study = tiny_study(dir.path(), "[60, 120]", lone);
    let o = wetpack().arg("study").arg(&study).arg("--out").arg(&out).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("extra[0].values") && err.contains("one value per axis (2)"), "{err}");
}

#[test]
fn a_case_that_faults_is_reported_up_to_its_fault_and_not_run_again() {
    let dir = tempfile::tempdir().unwrap();
    // A fixed step far above the inlet's CFL limit: the case faults after its first step.
    let faulting = r#"
[[extra]]
name = "theta_60-mode_fixed_big_step"
values = ["60", "fixed, dt 0.05"]
set = ["wetting.walls=60", "wetting.grains=60", "coupling.mode=fixed", "time.dt=0.05", "time.end=0.5"]
"#;
    let study = tiny_study(dir.path(), "[60]", faulting);
    let out = dir.path().join("out");
    let o = wetpack().arg("study").arg(&study).arg("--out").arg(&out).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(1), "{err}");
    let case = out.join("cases/theta_60-mode_fixed_big_step");
    // What it reached is kept: summary.json with the fault in it.
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(case.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["fault"]["quantity"], "cfl", "{summary}");
    let report = std::fs::read_to_string(out.join("report/report.md")).unwrap();
    let row = report.lines().find(|l| l.contains("fixed, dt 0.05")).expect("the faulted case's row");
    // Its end is the fault's time, from its series; its state says why it stopped.
    let fault: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(case.join("fault.json")).unwrap()).unwrap();
    let cells: Vec<&str> = row.split('|').map(str::trim).collect();
    let end: f64 = cells[4].parse().unwrap_or_else(|_| panic!("end time in {row}"));
    let t = fault["time"].as_f64().unwrap();
    assert!(row.contains("failed") && (end / t - 1.0).abs() < 1e-2, "{row}: fault at {t} s");
    // The end-state metrics are those of the state at the fault (a finite value: the CFL).
    assert!(cells[7].parse::<f64>().is_ok(), "fracture at the fault in {row}");
    assert_eq!(summary["fracture_percent"].as_f64().map(|f| f.is_finite()), Some(true), "{summary}");
    assert_eq!(report.matches("| finished |").count(), 2, "{report}");
    // A second call leaves it alone and says so.
    let o = wetpack().arg("study").arg(&study).arg("--out").arg(&out).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("2 finished before") && err.contains("stopped on a fault before"), "{err}");
}

#[test]
fn a_stopped_study_reports_the_cases_it_has_not_finished() {
    // Signalled as a terminal's Ctrl-C signals its foreground group, and by its pid alone (a
    // batch system's TERM): the study passes the signal on to its cases.
    stop_study(true);
    stop_study(false);
}

fn stop_study(whole_group: bool) {
    let dir = tempfile::tempdir().unwrap();
    let study = tiny_study(dir.path(), "[60]", "");
    let out = dir.path().join("out");
    // Long enough that SIGTERM finds the cases running; the study in a process group of its
    // own (its cases have theirs).
    use std::os::unix::process::CommandExt;
    let child = wetpack()
        .process_group(0)
        .arg("study")
        .arg(&study)
        .args(["--out"])
        .arg(&out)
        .args(["--set", "time.end=5", "--set", "output.interval=0.5"])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let started = std::time::Instant::now();
    while !out.join("cases/theta_60-mode_fixed/series.csv").exists() && started.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(100));
    }
    std::thread::sleep(std::time::Duration::from_millis(500));
    let target = if whole_group { format!("-{}", child.id()) } else { child.id().to_string() };
    let killed = std::process::Command::new("kill").args(["-TERM", "--", &target]).status().unwrap();
    assert!(killed.success());
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(143), "{err}");
    assert!(err.contains("stopped; every case left a checkpoint"), "{err}");
    let report = std::fs::read_to_string(out.join("report/report.md")).unwrap();
    // Each case reads "not finished" when its series has rows, with its curves so far, and
    // "not run" before.
    let open =
        report.matches("| not run |").count() + report.matches("not finished (the same command goes on)").count();
    assert_eq!(open, 2, "{report}");
    assert_eq!(report.matches("| finished |").count(), 0, "{report}");
    assert!(out.join("cases/theta_60-mode_fixed/checkpoint/state.bin").exists());
}
