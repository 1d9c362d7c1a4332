//! The memory `wetpack check` estimates against the peak resident memory a run of the same
//! case reports (summary.json's `peak_memory_bytes`), for each kind of run: within 20 %.

use std::path::{Path, PathBuf};

mod common;
use common::{repo, wetpack, BOTTOM_INLET};

/// `check`'s estimate and the run's peak, bytes.
fn estimate_and_peak(case: &Path, sets: &[&str], out: &Path) -> (f64, f64) {
    let mut c = wetpack();
    c.arg("check").arg(case);
    for s in sets {
        c.args(["--set", s]);
    }
    let o = c.output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    let line = text.lines().find(|l| l.starts_with("memory estimate")).expect("an estimate");
    let mib: f64 = line.split_whitespace().nth(2).unwrap().parse().unwrap();
    let mut c = wetpack();
    c.args(["run", "--quiet"]).arg(case).arg("--out").arg(out);
    for s in sets {
        c.args(["--set", s]);
    }
    let o = c.output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    (mib * 1024.0 * 1024.0, s["peak_memory_bytes"].as_f64().expect("Linux reports the peak"))
}

#[test]
fn the_memory_estimate_is_within_20_percent_of_the_peak() {
    let dir = tempfile::tempdir().unwrap();
    let box3d = dir.path().join("box3d.toml");
    std::fs::write(&box3d, BOTTOM_INLET).unwrap();
    let two_steps = ["output.images=false", "output.plots=false"];
    let cases: Vec<(&str, PathBuf, Vec<&str>)> = vec![
        (
            "grains only, 2.6 M cells",
            repo().join("cases/collapse.toml"),
            vec![
                "domain.cells=[1600, 1600, 1]",
                "domain.size=[0.1, 0.1, 6.25e-5]",
                "time.end=2e-3",
                "output.interval=2e-3",
            ],
        ),
        (
            "two-phase 2D, 0.5 M cells",
            repo().join("cases/sessile.toml"),
            vec![
                "domain.cells=[1024, 512, 1]",
                "domain.size=[0.004, 0.002, 3.90625e-6]",
                "time.end=2e-7",
                "time.dt=1e-7",
                "output.interval=2e-7",
            ],
        ),
        (
            "two-phase 3D, 0.5 M cells",
            box3d,
            vec!["domain.cells=[128, 128, 32]", "time.end=2e-6", "time.dt=1e-6", "output.interval=2e-6"],
        ),
        (
            "grains in a gap-averaged two-phase flow, 0.8 M cells",
            repo().join("cases/pack-injection-averaged.toml"),
            vec!["domain.cells=[1536, 512, 1]", "time.end=2e-5", "time.dt=1e-5", "output.interval=2e-5"],
        ),
    ];
    for (k, (what, case, mut sets)) in cases.into_iter().enumerate() {
        sets.extend(two_steps);
        let (est, peak) = estimate_and_peak(&case, &sets, &dir.path().join(format!("run{k}")));
        let ratio = est / peak;
        eprintln!("{what}: estimate {:.1} MiB, peak {:.1} MiB, ratio {ratio:.3}", est / 1048576.0, peak / 1048576.0);
        assert!((ratio - 1.0).abs() < 0.2, "{what}: estimate {est:.3e} B against a peak of {peak:.3e} B");
    }
}
