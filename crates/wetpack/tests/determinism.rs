//! Determinism: a case run twice gives the same bytes, and so does a case run on one thread
//! and on two (the reductions combine in a fixed order, the grain engine's pair loop is cut
//! into a fixed number of chunks), so results never depend on the machine's core count.

use std::path::Path;

mod common;
use common::{repo, wetpack};

fn run(case: &str, out: &Path, threads: usize, sets: &[&str]) {
    let mut c = wetpack();
    c.args(["run", "--quiet", "--threads", &threads.to_string()]).arg(repo().join(case)).arg("--out").arg(out);
    for s in sets.iter().chain(&["output.precision=\"f64\"", "output.images=false", "output.plots=false"]) {
        c.args(["--set", s]);
    }
    let o = c.output().unwrap();
    assert!(o.status.success(), "{case}: {}", String::from_utf8_lossy(&o.stderr));
}

/// Every file of the run but the wall-clock column and field: series.csv without
/// wall_seconds, summary.json without its wall_seconds lines, the fields and grains.
fn contents(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files = Vec::new();
    let series = std::fs::read_to_string(dir.join("series.csv")).unwrap();
    let wall = series.lines().next().unwrap().split(',').position(|h| h == "wall_seconds").unwrap();
    let series: Vec<String> = series
        .lines()
        .map(|l| l.split(',').enumerate().filter(|(i, _)| *i != wall).map(|(_, c)| c).collect::<Vec<_>>().join(","))
        .collect();
    files.push(("series.csv".into(), series.join("\n").into_bytes()));
    files.push(("summary.json".into(), common::summary_without_machine(dir).into_bytes()));
    for sub in ["fields", "particles"] {
        let mut names: Vec<_> = std::fs::read_dir(dir.join(sub)).unwrap().map(|e| e.unwrap().path()).collect();
        names.sort();
        for p in names {
            files.push((p.display().to_string(), std::fs::read(&p).unwrap()));
        }
    }
    files
}

fn assert_same(a: &Path, b: &Path, what: &str) {
    let (ca, cb) = (contents(a), contents(b));
    assert_eq!(ca.len(), cb.len(), "{what}: different file counts");
    assert!(ca.len() > 3, "{what}: nothing to compare");
    for ((na, xa), (_, xb)) in ca.iter().zip(&cb) {
        assert!(xa == xb, "{what}: {na} differs");
    }
}

fn reproducible(case: &str, sets: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let (a, b, c) = (dir.path().join("a"), dir.path().join("b"), dir.path().join("c"));
    run(case, &a, 2, sets);
    run(case, &b, 2, sets);
    assert_same(&a, &b, &format!("{case}, twice on 2 threads"));
    run(case, &c, 1, sets);
    assert_same(&a, &c, &format!("{case}, 2 threads against 1"));
}

#[test]
fn two_phase_injection_is_bitwise_reproducible_on_any_thread_count() {
    // 200 x 200 cells: large enough that the loops run in parallel.
    reproducible("cases/hele-shaw-averaged.toml", &["time.end=0.02", "output.interval=0.01"]);
}

#[test]
fn coupled_settling_is_bitwise_reproducible_on_any_thread_count() {
    reproducible("cases/settling.toml", &["time.end=0.02", "output.interval=0.01"]);
}

#[test]
fn a_pack_of_1260_disks_is_bitwise_reproducible_on_any_thread_count() {
    // Above the size at which the grain engine splits its pair loop and reorders the grains.
    reproducible(
        "cases/collapse.toml",
        &["time.end=0.05", "output.interval=0.01", "grains.generator.radius=0.0012", "grains.generator.spacing=0.0026"],
    );
}
