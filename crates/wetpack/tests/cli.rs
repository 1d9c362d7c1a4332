//! End-to-end tests of the `wetpack` binary: runs, bad cases, and the VTK files read back by
//! VTK's own readers.

use std::path::Path;
use std::process::Command;

mod common;
use common::{repo, wetpack, write_case, BOTTOM_INLET, GRAINS as GOOD};

#[test]
fn the_quickstart_injects_water_into_the_reference_cell() {
    // The README's main command, cut to 0.02 s: the reference cell at 120 degrees with its
    // disks free to move. It injects Q t of water (conserved near every grain, to the
    // solver's tolerance this early) and writes the images the README shows.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("qs");
    run_repo_case("cases/quickstart.toml", &["time.end=0.02"], &out);
    for f in ["images/volume_fraction_00001.png", "images/void_fraction_00001.png", "plots/injection_pressure.png"] {
        assert!(out.join(f).exists(), "{f} missing");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let f = &summary["final_values"];
    let (v, err) = (f["invading_volume"].as_f64().unwrap(), f["volume_error"].as_f64().unwrap());
    let (q, r0, b) = (5.0e-8, 0.004, 0.001);
    let start = std::f64::consts::PI * r0 * r0 * b;
    assert!(err.abs() < 1e-6, "volume error {err}");
    // The start region is drawn on the cells (within 2 % of pi r0^2 b at 8 cells per radius).
    assert!((v - start - q * 0.02).abs() < 0.02 * start, "invading volume {v} m3");
    assert!(f["injection_pressure"].as_f64().unwrap() > 0.0);
}

#[test]
fn a_grain_run_writes_the_run_folder() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("collapse");
    run_repo_case("cases/collapse.toml", &["time.end=0.05"], &out);
    for f in [
        "case.toml",
        "series.csv",
        "summary.json",
        "run.pvd",
        "fields/fields_00000.vti",
        "particles/particles_00005.vtp",
    ] {
        assert!(out.join(f).exists(), "{f} missing");
    }
    assert!(out.join("images/void_fraction_00005.png").exists());
    assert!(out.join("plots/mean_particle_speed.png").exists());
    let series = std::fs::read_to_string(out.join("series.csv")).unwrap();
    assert_eq!(series.lines().count(), 1 + 6, "header and rows at t = 0, 0.01, ..., 0.05");
    assert!(series.lines().next().unwrap().starts_with(
        "time,step,dt,injection_pressure,mean_drag,mean_particle_speed,mean_normal_contact_force,mean_dislocation,invading_volume,volume_error"
    ));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["particles"], 222);
    assert!((summary["end_time"].as_f64().unwrap() - 0.05).abs() < 1e-12);
    // The resolved case reloads and validates.
    let st = wetpack().arg("check").arg(out.join("case.toml")).output().unwrap();
    assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));
    // Plots can be redrawn from the folder.
    assert!(wetpack().arg("plot").arg(&out).status().unwrap().success());
}

#[test]
fn series_rows_come_between_outputs_at_their_own_interval() {
    // Outputs every 0.02 s, rows every 0.005 s: nine rows to 0.04 s, three field files, and a
    // restart goes on with the rows where the first run left them.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("rows");
    let sets = ["output.interval=0.02", "output.series_interval=0.005", "output.images=false"];
    run_repo_case("cases/collapse.toml", &[&["time.end=0.04"][..], &sets].concat(), &out);
    let times = |out: &Path| -> Vec<f64> {
        let series = std::fs::read_to_string(out.join("series.csv")).unwrap();
        series.lines().skip(1).map(|l| l.split(',').next().unwrap().parse().unwrap()).collect()
    };
    let t = times(&out);
    assert_eq!(t.len(), 9, "rows at {t:?}");
    // A row comes at the first step that reaches its time (the run's steps here are 2.0e-4
    // s, nine DEM steps each).
    for (k, t) in t.iter().enumerate() {
        assert!(*t >= 0.005 * k as f64 - 1e-12 && *t < 0.005 * k as f64 + 2.1e-4, "row {k} at {t} s");
    }
    assert!(out.join("fields/fields_00002.vti").exists());
    assert!(!out.join("fields/fields_00003.vti").exists(), "a row is not an output");
    let st =
        wetpack().args(["run", "--quiet", "--restart"]).arg(&out).args(["--set", "time.end=0.05"]).status().unwrap();
    assert!(st.success(), "restart failed");
    let t = times(&out);
    assert_eq!(t.len(), 11, "rows at {t:?}");
    assert!((t[10] - 0.05).abs() < 1e-12 && (t[9] - 0.045).abs() < 2.1e-4, "rows at {t:?}");
}

#[test]
fn bad_cases_name_the_key_and_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let cases: &[(&str, &str, &str)] = &[
        ("unknown key", "[time]\nend = 0.001\n", "[time]\nend = 0.001\nbogus = 3\n"),
        ("zero cells", "cells = [40, 20, 2]", "cells = [0, 20, 2]"),
        ("contact angle 200", "[output]", "[wetting]\ngrains = 200.0\n[output]"),
        ("missing file", "list = [[0.0071, 0.0052, 0.0005, 0.0031], [0.015, 0.005, 0.0005, 0.002]]", "file = \"nowhere.csv\""),
        (
            "negative viscosity",
            "[output]",
            "[fluids]\ninvading = { density = 1000.0, viscosity = 1e-3 }\ndefending = { density = 960.0, viscosity = -0.3 }\n[output]",
        ),
        ("restitution above one", "restitution = 0.5", "restitution = 1.5"),
        ("grain outside the box", "[0.015, 0.005, 0.0005, 0.002]", "[0.0195, 0.005, 0.0005, 0.002]"),
        ("averaged gap on two cells", "origin = [0.0, 0.0, 0.0]", "origin = [0.0, 0.0, 0.0]\ngap = { model = \"averaged\" }"),
        (
            "averaged gap thicker than the box",
            "cells = [40, 20, 2]\norigin = [0.0, 0.0, 0.0]",
            "cells = [40, 20, 1]\norigin = [0.0, 0.0, 0.0]\ngap = { model = \"averaged\", thickness = 0.002 }",
        ),
        ("unknown gap model", "origin = [0.0, 0.0, 0.0]", "origin = [0.0, 0.0, 0.0]\ngap = { model = \"darcy\" }"),
        (
            "inlet on a plate of a 2D grid",
            "size = [0.02, 0.01, 0.001]\ncells = [40, 20, 2]\norigin = [0.0, 0.0, 0.0]",
            "size = [0.02, 0.01, 0.0005]\ncells = [40, 20, 1]\norigin = [0.0, 0.0, 0.0]\n[[inlet]]\nface = \"z_min\"\nshape = \"disk\"\ncentre = [0.01, 0.005]\nradius = 0.001\nflow_rate = 1e-9",
        ),
    ];
    let expect = [
        "bogus",
        "domain.cells",
        "wetting.grains",
        "grains.file",
        "fluids.defending.viscosity",
        "grains.material.restitution",
        "grains",
        "domain.cells[2]",
        "domain.gap.thickness",
        "darcy",
        "inlet[0].face",
    ];
    for ((what, from, to), key) in cases.iter().zip(expect) {
        let text = GOOD.replace(from, to);
        assert_ne!(text, GOOD, "{what}: replacement did not apply");
        let p = write_case(dir.path(), &text);
        let out = wetpack().arg("check").arg(&p).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{what}: {err}");
        assert!(err.contains(key), "{what}: message `{err}` does not name `{key}`");
    }
    let p = write_case(dir.path(), GOOD);
    let out = wetpack().arg("check").arg(&p).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("cells           40 x 20 x 2 = 1600") && text.contains("grains          2"), "{text}");
    let out = wetpack().args(["run", "--set", "time.end=-1"]).arg(&p).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("time.end"));
}

#[test]
fn vtk_files_open_in_vtk() {
    let have_vtk = Command::new("python3").args(["-c", "import vtk"]).status().map(|s| s.success()).unwrap_or(false);
    // A test that passes by skipping would hide a broken reader: fail with the install hint.
    assert!(
        have_vtk,
        "this test reads the outputs back with Python's `vtk`: `python3 -m pip install vtk` (.ci/run does)"
    );
    let dir = tempfile::tempdir().unwrap();
    let p = write_case(dir.path(), GOOD);
    let out = dir.path().join("run");
    assert!(wetpack().args(["run", "--quiet", "--out"]).arg(&out).arg(&p).status().unwrap().success());
    let res = Command::new("python3")
        .arg(repo().join("crates/wetpack/tests/read_vtk.py"))
        .arg(out.join("fields/fields_00000.vti"))
        .arg(out.join("particles/particles_00000.vtp"))
        .output()
        .unwrap();
    assert!(res.status.success(), "{}", String::from_utf8_lossy(&res.stderr));
    let v: serde_json::Value = serde_json::from_slice(&res.stdout).unwrap();
    assert_eq!(v["dimensions"], serde_json::json!([41, 21, 3]), "point dimensions are cells + 1");
    for s in v["spacing"].as_array().unwrap() {
        assert!((s.as_f64().unwrap() - 5e-4).abs() < 1e-15);
    }
    let lam = &v["cells"]["solid_fraction"];
    assert_eq!(lam["tuples"], 1600);
    let h = 5e-4;
    let area = lam["sum"].as_f64().unwrap() * h * h / 2.0; // two layers in z
    let exact = std::f64::consts::PI * (0.0031f64.powi(2) + 0.002f64.powi(2));
    assert!(((area - exact) / exact).abs() < 2e-3, "disk area {area} vs {exact}");
    assert_eq!(v["cells"]["open"]["min"], 1.0);
    let pts = v["points"].as_array().unwrap();
    assert_eq!(pts.len(), 2);
    assert_eq!(v["verts"], 2);
    assert!((pts[0][0].as_f64().unwrap() - 0.0071).abs() < 1e-15);
    assert!((pts[1][2].as_f64().unwrap() - 0.0005).abs() < 1e-15);
    assert_eq!(v["point_data"]["radius"], serde_json::json!([0.0031, 0.002]));
    assert_eq!(v["point_data"]["velocity"].as_array().unwrap().len(), 2);
}

/// Run the repository case `case` (a path from the repository's root) with each of `sets` as a
/// `--set` into `out`, quietly, and require that it succeeds.
fn run_repo_case(case: &str, sets: &[&str], out: &Path) {
    let mut c = wetpack();
    c.args(["run", "--quiet"]);
    for s in sets {
        c.args(["--set", s]);
    }
    let st = c.arg("--out").arg(out).arg(repo().join(case)).status().unwrap();
    assert!(st.success(), "{case} failed");
}

/// Run the repository case `case` to `end` with outputs every `interval` into `out`; the last
/// series.csv row by column name.
fn run_to_last_row(case: &str, end: &str, interval: &str, out: &Path) -> std::collections::HashMap<String, String> {
    run_repo_case(case, &[&format!("time.end={end}"), &format!("output.interval={interval}")], out);
    let series = std::fs::read_to_string(out.join("series.csv")).unwrap();
    let header = series.lines().next().unwrap().split(',');
    let last = series.lines().last().unwrap().split(',');
    header.zip(last).map(|(h, v)| (h.to_string(), v.to_string())).collect()
}

#[test]
fn fluid_run_writes_velocity_pressure_and_injection_pressure() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("cav");
    let last = run_to_last_row("cases/cavity.toml", "0.5", "0.25", &out);
    let col = |n: &str| last[n].as_str();
    assert!(col("max_speed").parse::<f64>().unwrap() > 0.5, "the lid drives the flow");
    let div: f64 = col("max_divergence").parse().unwrap();
    let umax: f64 = col("max_speed").parse().unwrap();
    assert!(div * (1.0 / 64.0) / umax < 1e-7, "projection leaves max|div u| h / max|u| = {}", div / 64.0 / umax);
    assert_eq!(col("injection_pressure"), "", "no inlet, no injection pressure");
    assert!(out.join("images/speed_00002.png").exists());
    let vti = String::from_utf8_lossy(&std::fs::read(out.join("fields/fields_00002.vti")).unwrap()).into_owned();
    assert!(vti.contains("Name=\"velocity\" NumberOfComponents=\"3\"") && vti.contains("Name=\"pressure\""));

    // An inlet needs an outlet: a clear error naming the key.
    let text = std::fs::read_to_string(repo().join("cases/cavity.toml")).unwrap()
        + "\n[[inlet]]\nface = \"y_min\"\nshape = \"rectangle\"\ncentre = [0.5, 0.0078125]\nsize = [0.2, 0.015625]\nflow_rate = 1e-3\n";
    let p = dir.path().join("inlet.toml");
    std::fs::write(&p, text).unwrap();
    let o = wetpack().arg("check").arg(&p).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("`inlet`"), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn two_phase_run_injects_the_invading_fluid_and_writes_its_colour() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("inj");
    let last = run_to_last_row("cases/injection.toml", "0.1", "0.05", &out);
    let col = |n: &str| last[n].parse::<f64>().unwrap();
    // Injected: flow_rate x t = 5e-9 m3/s x 0.1 s. The colour transport conserves volume up to
    // the projection's tolerance (pressure_tol 1e-8).
    assert!((col("invading_volume") / 5e-10 - 1.0).abs() < 1e-8, "{}", col("invading_volume"));
    assert!(col("volume_error").abs() < 1e-8, "{}", col("volume_error"));
    assert!(col("injection_pressure") > 0.0);
    assert!(out.join("images/volume_fraction_00002.png").exists());
    let vti = String::from_utf8_lossy(&std::fs::read(out.join("fields/fields_00002.vti")).unwrap()).into_owned();
    assert!(vti.contains("Name=\"colour\"") && vti.contains("Name=\"curvature\""));

    // Bad regions and fields name their key.
    let text = std::fs::read_to_string(repo().join("cases/sessile.toml")).unwrap();
    for (bad, key) in [
        (text.replace("radius = 1.0e-3", "radius = -1.0"), "initial_phase[0].radius"),
        (text.replace("shape = \"sphere\"", "shape = \"cone\""), "initial_phase"),
        (
            std::fs::read_to_string(repo().join("cases/cavity.toml")).unwrap() + "fields = [\"colour\"]\n",
            "output.fields",
        ),
    ] {
        let p = write_case(dir.path(), &bad);
        let o = wetpack().arg("check").arg(&p).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr).into_owned();
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains(key), "{key}: {err}");
    }
}

#[test]
fn coupled_runs_report_the_fluid_force_on_grains() {
    let dir = tempfile::tempdir().unwrap();
    // The settling sphere: after 0.1 s it falls, held up by the oil (buoyancy and drag).
    let out = dir.path().join("settle");
    let last = run_to_last_row("cases/settling.toml", "0.1", "0.05", &out);
    let col = |n: &str| last[n].parse::<f64>().unwrap();
    let (rho_p, rho_f, v) = (1120.0, 960.0, 4.0 / 3.0 * std::f64::consts::PI * 0.0075f64.powi(3));
    let buoyancy = rho_f * v * 9.81;
    assert!(col("mean_drag") > buoyancy && col("mean_drag") < rho_p * v * 9.81, "fluid force {}", col("mean_drag"));
    assert!(col("mean_particle_speed") > 0.01 && col("mean_particle_speed") < 0.128, "{}", col("mean_particle_speed"));
    assert!(col("dem_steps") > 0.0);
    let vtp = String::from_utf8_lossy(&std::fs::read(out.join("particles/particles_00002.vtp")).unwrap()).into_owned();
    for name in ["fluid_force", "fluid_torque", "contact_force", "displacement", "spin"] {
        assert!(vtp.contains(&format!("Name=\"{name}\"")), "{name} missing in the .vtp");
    }

    // The strip with fixed disks: the water is pushed through them, the grains stay put and
    // feel the flow; the images draw them.
    let out = dir.path().join("pack");
    let last = run_to_last_row("cases/pack-injection.toml", "0.02", "0.01", &out);
    let col = |n: &str| last[n].parse::<f64>().unwrap();
    assert!(col("mean_drag") > 0.0 && col("injection_pressure") > 0.0);
    assert_eq!(col("mean_dislocation"), 0.0);
    assert!(col("max_divergence") * 1.25e-4 / col("max_speed") < 1e-6, "{}", col("max_divergence"));
    assert!(out.join("images/volume_fraction_00002.png").exists());

    // check reports the grain resolution and warns on coarse grains.
    let case = repo().join("cases/pack-injection.toml");
    let o = wetpack().arg("check").arg(&case).output().unwrap();
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(text.contains("9.6 to 9.6 cells per diameter") && !text.contains("warning"), "{text}");
    let o = wetpack().args(["check", "--set", "domain.cells=[48, 16, 2]"]).arg(&case).output().unwrap();
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(text.contains("4.8 to 4.8 cells per diameter") && text.contains("warning"), "{text}");
}

#[test]
fn overlapping_grains_are_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let case = std::fs::read_to_string(repo().join("cases/pack-injection.toml")).unwrap();
    for (from, to, key) in [
        ("[0.0055, 0.0020, 0.0, 0.0006]", "[0.0045, 0.0012, 0.0, 0.0006]", "grain 2"),
        ("shape = \"disk\"", "shape = \"disk\"\nlength = 0.0004", "grains.length"),
        ("mode = \"fixed\"", "mode = \"fixed\"\ngrain_cfl = 0.0", "coupling.grain_cfl"),
        ("mode = \"fixed\"", "mode = \"fixed\"\nforcing_iterations = 0", "coupling.forcing_iterations"),
        ("mode = \"fixed\"", "mode = \"fixed\"\ncontact_slip = -0.5", "coupling.contact_slip"),
    ] {
        let text = case.replace(from, to);
        assert_ne!(text, case);
        let p = write_case(dir.path(), &text);
        for cmd in ["check", "run"] {
            let mut c = wetpack();
            c.arg(cmd).arg(&p);
            if cmd == "run" {
                c.arg("--out").arg(dir.path().join("never"));
            }
            let o = c.output().unwrap();
            let err = String::from_utf8_lossy(&o.stderr).into_owned();
            assert_eq!(o.status.code(), Some(2), "{cmd} {key}: {err}");
            assert!(err.contains(key), "{cmd}: `{err}` does not name {key}");
        }
    }
}

/// Invading volume of every series row.
fn invading_volumes(out: &Path) -> Vec<(f64, f64)> {
    let series = std::fs::read_to_string(out.join("series.csv")).unwrap();
    let header: Vec<&str> = series.lines().next().unwrap().split(',').collect();
    let (t, v) = (
        header.iter().position(|h| *h == "time").unwrap(),
        header.iter().position(|h| *h == "invading_volume").unwrap(),
    );
    series
        .lines()
        .skip(1)
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            (c[t].parse().unwrap(), c[v].parse().unwrap())
        })
        .collect()
}

#[test]
fn the_first_step_injects_like_every_other() {
    // A plate inlet of the gap-averaged cell (a source) and a bottom-face inlet of a resolved
    // 3D box: each step, the first included, adds Q dt of water (to the digits series.csv prints).
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (repo().join("cases/hele-shaw-averaged.toml"), 5.0e-8, vec!["time.end=5e-4", "output.interval=1e-4"]),
        (write_case(dir.path(), BOTTOM_INLET), 5.0e-10, vec![]),
    ];
    for (k, (case, q, sets)) in cases.iter().enumerate() {
        let out = dir.path().join(format!("run{k}"));
        let mut c = wetpack();
        c.args(["run", "--quiet", "--set", "output.images=false", "--out"]).arg(&out).arg(case);
        for s in sets {
            c.args(["--set", s]);
        }
        assert!(c.status().unwrap().success());
        let rows = invading_volumes(&out);
        assert!(rows.len() >= 6, "{} rows", rows.len());
        for w in rows.windows(2) {
            let (dt, dv) = (w[1].0 - w[0].0, w[1].1 - w[0].1);
            // series.csv prints 11 significant digits: each volume is rounded by 5e-11 of itself.
            let tol = 1e-10 * w[1].1 / (q * dt) + 1e-9;
            assert!(
                (dv / (q * dt) - 1.0).abs() < tol,
                "{}: step to t = {:e} injected {:e} of Q dt",
                case.display(),
                w[1].0,
                dv / (q * dt)
            );
        }
    }
}

#[test]
fn a_flat_front_breaks_through_when_it_has_filled_the_channel() {
    // Water displacing water-like oil (equal properties, no tension) along a channel with slip
    // walls, fed across its whole inlet face: the front stays flat, so phase 1 fills the cell
    // next to the outlet past half (breakthrough) when the injected volume is the channel's
    // minus half a column of cells, V_b = (L - h/2) W b. The run stops there.
    let dir = tempfile::tempdir().unwrap();
    let case = r#"
name = "plug"
[domain]
size = [0.02, 0.005, 2.5e-4]
cells = [80, 20, 1]
[boundary]
x_max = "outlet"
y_min = "slip"
y_max = "slip"
[[inlet]]
face = "x_min"
shape = "rectangle"
centre = [0.0025, 1.25e-4]
size = [0.005, 2.5e-4]
flow_rate = 1.25e-8
phase = 1
[fluids]
invading = { density = 1000.0, viscosity = 1.0e-3 }
defending = { density = 1000.0, viscosity = 1.0e-3 }
surface_tension = 0.0
[time]
end = 10.0
dt_max = 2e-3
stop_at_breakthrough = true
[output]
interval = 0.5
images = false
plots = false
"#;
    let p = write_case(dir.path(), case);
    let out = dir.path().join("run");
    let o = wetpack().args(["run", "--quiet"]).arg(&p).arg("--out").arg(&out).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let tb = s["breakthrough_time"].as_f64().expect("a breakthrough");
    let (l, h, w, b, q) = (0.02, 2.5e-4, 0.005, 2.5e-4, 1.25e-8);
    let exact = (l - 0.5 * h) * w * b / q;
    // Within one step of dt_max (the front crosses a cell in 0.025 s).
    assert!((tb - exact).abs() < 2e-3 + 1e-9, "breakthrough at {tb} s, the plug gives {exact} s");
    assert_eq!(s["end_time"].as_f64(), Some(tb), "the run stops at breakthrough");
    // The plug then holds (L - h/2) / L of the channel: the displacement efficiency, within
    // the water one step of dt_max brings (Q dt_max / V = 1e-3). No interface is left inside
    // the channel, so there is no finger width.
    let e = s["displacement_efficiency"].as_f64().expect("an efficiency");
    assert!((e - (1.0 - 0.5 * h / l)).abs() < 1e-3 + 1e-9, "efficiency {e}");
    assert!(s["finger_width"].is_null(), "{}", s["finger_width"]);
    // The front stops the run when it fills the outlet's cells past half: less than one cell of
    // water has left by then (else the outflow would have stopped it first), and the volume
    // error counts what left (it stays at the level of the pressure tolerance, 1e-8).
    let series = std::fs::read_to_string(out.join("series.csv")).unwrap();
    let head: Vec<&str> = series.lines().next().unwrap().split(',').collect();
    let col = |name: &str| head.iter().position(|h| *h == name).expect(name);
    let last: Vec<f64> = series.lines().last().unwrap().split(',').map(|v| v.parse().unwrap_or(f64::NAN)).collect();
    let out_v = last[col("phase1_outflow")];
    assert!((0.0..h * h * b).contains(&out_v), "outflow {out_v} m3 at breakthrough");
    assert!(last[col("volume_error")].abs() < 1e-8, "volume error {}", last[col("volume_error")]);
}

#[test]
fn fracture_percent_counts_the_pixels_a_moved_grain_left_open() {
    // One disk (radius 20 cells) falls freely in the plane. The pack region is the square the
    // start disk spans; the pixels it opened are the start disk minus its lens with the moved
    // disk: (pi r^2 - A_lens(d)) / (2 r)^2, with A_lens = 2 r^2 acos(d / 2r) - d/2 sqrt(4r^2 - d^2)
    // and d the displacement the run reports.
    let dir = tempfile::tempdir().unwrap();
    let case = r#"
name = "falling"
[domain]
size = [0.04, 0.04, 2.5e-4]
cells = [160, 160, 1]
[physics]
gravity = [0.0, -9.81, 0.0]
[time]
end = 0.03
[grains]
shape = "disk"
density = 2500.0
material = { young = 1e7, poisson = 0.3, restitution = 0.5, friction = 0.3 }
list = [[0.02, 0.025, 0.0, 0.005]]
[output]
interval = 0.03
images = false
plots = false
"#;
    let p = write_case(dir.path(), case);
    let out = dir.path().join("run");
    assert!(wetpack().args(["run", "--quiet"]).arg(&p).arg("--out").arg(&out).status().unwrap().success());
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let d = s["final_values"]["max_dislocation"].as_f64().unwrap();
    let r = 0.005f64;
    assert!((d - 0.5 * 9.81 * 0.03f64.powi(2)).abs() < 1e-6, "free fall: {d}");
    let lens = 2.0 * r * r * (d / (2.0 * r)).acos() - 0.5 * d * (4.0 * r * r - d * d).sqrt();
    let expected = 100.0 * (std::f64::consts::PI * r * r - lens) / (4.0 * r * r);
    let got = s["fracture_percent"].as_f64().unwrap();
    // Pixels on the two circles' edges go either way: half a pixel along each perimeter.
    let tol = 100.0 * (2.0 * std::f64::consts::PI * r * 2.5e-4 * 0.5) / (4.0 * r * r);
    assert!((got - expected).abs() < tol, "fracture {got} %, geometry gives {expected} % (tolerance {tol})");
    assert_eq!(s["displaced_percent"].as_f64(), Some(0.0), "it moved less than its radius");
}

/// The reference cell with its 241 disks mobile, at the plates' capillary step (3.9e-3 s),
/// for 0.1 s: the oil carries the disks smoothly. With the plates' friction of the open fluid
/// also in the projection's density on the grains' faces, the grains received the pressure
/// impulse damped sixfold and the run oscillated with growing amplitude: within 0.1 s the
/// injection pressure swung by 20 kPa and the largest speed reached 0.27 m/s, 36 times the
/// inlet's. The impulsive start still rings through the explicit coupling for a few steps
/// and decays, at either step: at Brackbill's 1.7e-3 s the pressure read 313, 142, -86 and
/// -52 Pa at the first four steps and 52-54 Pa from 0.04 s; at 3.9e-3 s, 199, 60, -66, 41
/// and 141 Pa and 45-58 Pa from 0.085 s (the swing shrinks by about 0.86 a step).
#[test]
fn mobile_disks_in_the_gap_averaged_reference_cell_run_smoothly() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("mobile");
    let sets =
        ["coupling.mode=mobile", "time.end=0.1", "output.interval=0.01", "output.images=false", "output.plots=false"];
    run_repo_case("cases/reference/reference.toml", &sets, &out);
    let series = std::fs::read_to_string(out.join("series.csv")).unwrap();
    let header: Vec<&str> = series.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (t, p, speed, dt) = (col("time"), col("injection_pressure"), col("max_speed"), col("dt"));
    let rows: Vec<Vec<f64>> =
        series.lines().skip(2).map(|line| line.split(',').map(|x| x.parse().unwrap()).collect()).collect();
    let swing = |from: f64, to: f64| {
        let ps = rows.iter().filter(|v| v[t] > from && v[t] <= to).map(|v| v[p]);
        ps.clone().fold(f64::MIN, f64::max) - ps.fold(f64::MAX, f64::min)
    };
    for v in &rows {
        // The inlet's own speed (7.5e-3 m/s at its rim) bounds the flow; the carried pack
        // needs a few tens of Pa once the start has rung out.
        assert!(v[speed] < 1.0e-2, "max speed {} m/s in {v:?}", v[speed]);
        assert!(v[p].abs() < 400.0, "injection pressure {} Pa in {v:?}", v[p]);
        if v[t] > 0.06 {
            assert!(v[p] > 20.0 && v[p] < 100.0, "injection pressure {} Pa in {v:?}", v[p]);
        }
    }
    // The plates' step (3.9e-3 s) is taken; the rows' steps are the ones cut to the outputs.
    let largest = rows.iter().map(|v| v[dt]).fold(0.0, f64::max);
    assert!(largest > 3.0e-3, "largest step {largest} s");
    let (early, late) = (swing(0.0, 0.05), swing(0.05, 0.1));
    assert!(late < 0.5 * early, "the start's swing grew: {early} Pa in the first 0.05 s, {late} Pa after");
    // summary.json splits the run's wall time over the stages of the coupled step and the
    // outputs: every stage is there, DEM and the pressure took time, and the stages add up
    // to no more than the run's wall time.
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let stages = summary["stage_seconds"].as_object().expect("stage_seconds");
    let names = ["DEM", "tracking", "VOF", "curvature", "predictor", "pressure", "forcing", "forces", "output"];
    assert_eq!(stages.len(), names.len(), "{stages:?}");
    let secs = |name: &str| stages[name].as_f64().unwrap_or_else(|| panic!("{name} in {stages:?}"));
    assert!(names.iter().all(|n| secs(n) >= 0.0), "{stages:?}");
    assert!(secs("DEM") > 0.0 && secs("pressure") > 0.0, "{stages:?}");
    let wall = summary["wall_seconds"].as_f64().unwrap();
    assert!(names.iter().map(|n| secs(n)).sum::<f64>() <= wall, "{stages:?} over {wall} s");
}

/// The last series row of a run of the reference cell for 0.05 s with `sets`, as (column, value).
fn reference_row(out: &Path, sets: &[&str]) -> Vec<(String, f64)> {
    let mut c = wetpack();
    c.args(["run", "--quiet", "--set", "time.end=0.05", "--set", "output.interval=0.05"]);
    c.args(["--set", "output.images=false", "--set", "output.plots=false"]);
    for s in sets {
        c.args(["--set", s]);
    }
    let st = c.arg("--out").arg(out).arg(repo().join("cases/reference/reference.toml")).status().unwrap();
    assert!(st.success(), "{sets:?}");
    let series = std::fs::read_to_string(out.join("series.csv")).unwrap();
    let header: Vec<String> = series.lines().next().unwrap().split(',').map(String::from).collect();
    let last: Vec<f64> = series.lines().last().unwrap().split(',').map(|x| x.parse().unwrap_or(f64::NAN)).collect();
    header.into_iter().zip(last).collect()
}

#[test]
fn plates_that_hold_mobile_disks_give_the_fixed_packs_pressure() {
    // Mobile disks on plates of friction 100: the fluid's drag (below 1e-3 N) never reaches
    // mu_p N (0.45 N), so no disk moves and the injection pressure is the fixed pack's. With
    // the plates' friction off, the same disks are carried with the oil (at the plates'
    // capillary step). Measured at 0.05 s: held 918.1 Pa, fixed 921.6 Pa (0.4 % apart; the
    // fixed pack steps at the plates' step, the held disks at Brackbill's, since the
    // projection does not see the plates' friction: at the plates' step they let the oil
    // through, 791.2 Pa; the fixed grains' contact lines slip). Before the grains' faces took
    // the grains' inertia in the projection both read 420 Pa, 55 % below the pressure at a
    // tenth of the step.
    let dir = tempfile::tempdir().unwrap();
    let value = |row: &[(String, f64)], name: &str| row.iter().find(|(h, _)| h == name).unwrap().1;
    let gravity = "physics.gravity=[0, 0, -9.81]";
    let fixed = reference_row(&dir.path().join("fixed"), &[]);
    let held = reference_row(&dir.path().join("held"), &["coupling.mode=mobile", gravity, "grains.plate_friction=100"]);
    let free = reference_row(&dir.path().join("free"), &["coupling.mode=mobile", gravity]);
    assert_eq!(value(&held, "mean_dislocation"), 0.0);
    assert!(value(&free, "mean_dislocation") > 1e-7, "{}", value(&free, "mean_dislocation"));
    let (p_fixed, p_held, p_free) =
        (value(&fixed, "injection_pressure"), value(&held, "injection_pressure"), value(&free, "injection_pressure"));
    assert!((p_held / p_fixed - 1.0).abs() < 0.02, "held {p_held} Pa, fixed {p_fixed} Pa");
    assert!(p_free < 0.5 * p_fixed, "carried {p_free} Pa, fixed {p_fixed} Pa");
}

/// The RGB pixels of a PNG written by the image writer (8-bit RGB), with its width.
fn png_pixels(path: &Path) -> (Vec<[u8; 3]>, usize) {
    let decoder = png::Decoder::new(std::fs::File::open(path).unwrap());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!((info.color_type, info.bit_depth), (png::ColorType::Rgb, png::BitDepth::Eight), "{path:?}");
    (buf[..info.buffer_size()].chunks(3).map(|c| [c[0], c[1], c[2]]).collect(), info.width as usize)
}

#[test]
fn pressure_and_speed_images_show_the_fluid_and_draw_grains_as_solid() {
    // Inside a fixed grain the pressure is held (it moves no fluid and wanders, to 1e5 Pa in
    // one disk of the quick study's 120-degree pack) and the velocity is the grain's: the
    // images draw those cells in the solid's grey, and their colour range is the fluid's.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fixed");
    run_repo_case(
        "cases/reference/reference.toml",
        &["time.end=0.02", "output.interval=0.02", "output.plots=false"],
        &out,
    );
    let (void, width) = png_pixels(&out.join("images/void_fraction_00001.png"));
    // The void fraction's map at 0: the cells wholly inside grains.
    let inside: Vec<usize> = (0..void.len()).filter(|&k| void[k] == [68, 1, 84]).collect();
    assert!(inside.len() > 10_000, "{} pixels wholly in grains", inside.len());
    for name in ["pressure", "speed"] {
        let (img, w) = png_pixels(&out.join(format!("images/{name}_00001.png")));
        assert_eq!((w, img.len()), (width, void.len()));
        let coloured = inside.iter().filter(|&&k| img[k] != [200, 200, 200] && img[k] != [255, 255, 255]).count();
        assert_eq!(coloured, 0, "{name}: {coloured} of {} grain pixels coloured by the field", inside.len());
        let fluid = img.iter().filter(|p| **p != [200, 200, 200] && **p != [255, 255, 255]).count();
        assert!(fluid > 50_000, "{name}: {fluid} fluid pixels");
    }
}

#[test]
fn a_fixed_packs_pressure_does_not_depend_on_the_step() {
    // Between plates the open oil answers a pressure change with `rho + 12 mu dt / b^2`. With
    // the fictitious fluid's `rho` on the disks' faces, the pressure pushed oil through the
    // disks and the pack's pressure built up over many steps: 420 Pa at 0.05 s at the
    // adaptive step (Brackbill's, 1.7e-3 s), 924 Pa at 2e-4 s. With the disks' faces held in
    // the projection, and at the plates' capillary step (3.9e-3 s): 921.6 Pa against 917.8
    // Pa (0.4 %).
    let dir = tempfile::tempdir().unwrap();
    let value = |row: &[(String, f64)], name: &str| row.iter().find(|(h, _)| h == name).unwrap().1;
    let adaptive = value(&reference_row(&dir.path().join("adaptive"), &[]), "injection_pressure");
    let small = value(&reference_row(&dir.path().join("small"), &["time.dt_max=2e-4"]), "injection_pressure");
    assert!((adaptive / small - 1.0).abs() < 0.02, "{adaptive} Pa at the adaptive step, {small} Pa at 2e-4 s");
}

#[test]
fn a_fixed_packs_pressure_on_a_resolved_gap_does_not_depend_on_the_step() {
    // The `paper` preset's grid: the gap resolved by two 0.5 mm cells. The projection counts
    // the friction of the gap's slowest viscous mode on the in-plane faces and the fixed disks'
    // faces hold, as between averaged plates, and the step is the resolved plates' capillary
    // step (3.61e-3 s, 2.09 times Brackbill's; 14 steps to 0.05 s). Measured at 0.05 s: 865.6
    // Pa against 865.9 Pa at 2e-4 s (0.04 %); before, with the plain density in the
    // projection, 406 Pa at Brackbill's step.
    let dir = tempfile::tempdir().unwrap();
    let value = |row: &[(String, f64)], name: &str| row.iter().find(|(h, _)| h == name).unwrap().1;
    let sets = ["domain.gap.model=\"resolved\"", "domain.cells=[200, 200, 2]"];
    let adaptive = reference_row(&dir.path().join("adaptive"), &sets);
    let small = reference_row(&dir.path().join("small"), &[&sets[..], &["time.dt_max=2e-4"]].concat());
    assert!(value(&adaptive, "step") <= 15.0, "{} steps", value(&adaptive, "step"));
    let (a, b) = (value(&adaptive, "injection_pressure"), value(&small, "injection_pressure"));
    assert!((a / b - 1.0).abs() < 0.01, "{a} Pa at the adaptive step, {b} Pa at 2e-4 s");
}

#[test]
fn a_mobile_packs_pressure_does_not_depend_on_the_step() {
    // Disks that only the oil moves step at the plates' capillary step (3.9e-3 s), as a fixed
    // pack does: their faces answer a pressure change with the disks' own density, as the
    // disks do. Once the impulsive start has rung out, at 0.3 s: 50.08 Pa against 49.80 Pa
    // at 5e-4 s (0.6 %), the mean grain speed within 0.1 %.
    let dir = tempfile::tempdir().unwrap();
    let value = |row: &[(String, f64)], name: &str| row.iter().find(|(h, _)| h == name).unwrap().1;
    let sets = ["coupling.mode=mobile", "time.end=0.3", "output.interval=0.3"];
    let adaptive = reference_row(&dir.path().join("adaptive"), &sets);
    let small = reference_row(&dir.path().join("small"), &[&sets[..], &["time.dt_max=5e-4"]].concat());
    assert!(value(&adaptive, "step") < 0.2 * value(&small, "step"), "{} steps", value(&adaptive, "step"));
    for (name, tol) in [("injection_pressure", 0.02), ("mean_particle_speed", 0.01)] {
        let (a, b) = (value(&adaptive, name), value(&small, name));
        assert!((a / b - 1.0).abs() < tol, "{name}: {a} at the adaptive step, {b} at 5e-4 s");
    }
}

#[test]
fn plate_friction_without_gravity_or_below_zero_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    for (set, says) in [("grains.plate_friction=0.2", "physics.gravity"), ("grains.plate_friction=-1", "must be >= 0")]
    {
        let out = wetpack()
            .args(["run", "--quiet", "--set", set, "--out"])
            .arg(dir.path().join("x"))
            .arg(repo().join("cases/reference/reference.toml"))
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && err.contains("grains.plate_friction") && err.contains(says), "{err}");
    }
}

#[test]
fn water_meeting_a_fixed_wettable_pack_keeps_its_volume() {
    // The front of `cases/pack-injection-wet.toml` reaches the first disks within 0.05 s. The
    // fictitious flow through the disks' surface cells carries the ghost's water out and the
    // fluid's in, with the projected (divergence-free) field, and what it makes or loses is
    // taken back along the interface away from the disks. Between outputs, the first
    // included, the water volume grows by Q dt to 1e-4 of it, and after 0.1 s it is within
    // 1e-5 of what was injected. Carried with the fluid cell's own colour both ways, 0.6 %
    // of the water was lost by 0.15 s, about 5 % of each interval's injection; before the
    // first step projected the rest state, it injected nothing.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("wet");
    let sets = ["time.end=0.1", "output.interval=0.025", "output.images=false", "output.plots=false"];
    run_repo_case("cases/pack-injection-wet.toml", &sets, &out);
    let rows = invading_volumes(&out);
    for w in rows.windows(2) {
        let (added, injected) = (w[1].1 - w[0].1, 6.0e-9 * (w[1].0 - w[0].0));
        assert!((added / injected - 1.0).abs() < 1e-4, "{added} m3 added in {w:?}, {injected} m3 injected");
    }
    let (t, v) = *rows.last().unwrap();
    let expected = 6.4e-9 + 6.0e-9 * t;
    assert!((v / expected - 1.0).abs() < 1e-5, "{v} m3 of water at {t} s against {expected} m3");
}

/// The number a `ratio wetpack/...: N.NNx` line of `text` containing `what` ends with.
fn ratio_line(text: &str, what: &str) -> f64 {
    let line = text
        .lines()
        .find(|l| l.starts_with("ratio ") && l.contains(what))
        .unwrap_or_else(|| panic!("no ratio line with `{what}` in:\n{text}"));
    let value = line.rsplit(' ').next().and_then(|v| v.strip_suffix('x')).and_then(|v| v.parse::<f64>().ok());
    value.unwrap_or_else(|| panic!("`{line}` does not end with a ratio"))
}

#[test]
fn the_machine_benchmarks_print_their_figures() {
    let run = |name: &str| {
        let out = wetpack().args(["bench", name, "--quick"]).output().expect("wetpack runs");
        assert!(out.status.success(), "bench {name} failed: {}", String::from_utf8_lossy(&out.stderr));
        String::from_utf8_lossy(&out.stdout).into_owned()
    };
    let roofline = run("roofline");
    for what in ["pressure smoother bandwidth, 1 thread", "VOF step bandwidth, 1 thread"] {
        let r = ratio_line(&roofline, what);
        // A fraction of the measured bandwidth: positive and finite (the kernels move at least
        // the bytes they count, so far above the bandwidth would be a miscount).
        assert!(r > 0.0 && r < 5.0, "{what}: {r}");
    }
    let scaling = run("scaling");
    let spread = ratio_line(&scaling, "largest over smallest size");
    assert!(spread.is_finite() && spread > 0.0, "spread ratio {spread}");
    let memory = ratio_line(&scaling, "bytes per cell");
    // 400 / bytes per cell: a two-phase coupled system holds more than 100 and less than 4 000
    // bytes per cell.
    assert!(memory > 0.1 && memory < 4.0, "memory ratio {memory}");
}

/// Width and height of a PNG, from its IHDR chunk.
fn png_size(path: &Path) -> (u32, u32) {
    let b = std::fs::read(path).unwrap();
    let be = |o: usize| u32::from_be_bytes([b[o], b[o + 1], b[o + 2], b[o + 3]]);
    (be(16), be(20))
}

#[test]
fn the_3d_pack_writes_side_views_and_a_paraview_state() {
    // cases/pack3d.toml on a grid twice as coarse, for 0.01 s: the spheres settle, the water
    // comes in from below, the images are x-z slices (nx by nz pixels, not nx by ny), the
    // pattern and fracture metrics are measured on them, and the ParaView state reads the run.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("pack3d");
    run_repo_case("cases/pack3d.toml", &["domain.cells=[24, 24, 28]", "time.end=0.01", "output.interval=0.005"], &out);
    // Side view: 24 x 28 pixels drawn at 600 / 28 per pixel, plus the margins and the bar.
    let scale = 600.0 / 28.0;
    let (w, h) = png_size(&out.join("images/volume_fraction_00002.png"));
    assert_eq!((w, h), ((24.0 * scale) as u32 + 140, (28.0 * scale) as u32 + 60));
    for f in ["fields.pvd", "particles.pvd", "paraview_state.py", "images/void_fraction_00002.png"] {
        assert!(out.join(f).exists(), "{f} missing");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["particles"], 200);
    let efficiency = summary["displacement_efficiency"].as_f64().unwrap();
    assert!(efficiency > 0.0 && efficiency < 0.05, "displacement efficiency {efficiency}");
    assert!(summary["fracture_percent"].as_f64().unwrap() >= 0.0);
    // pvpython renders through a display: a virtual one (xvfb-run) where there is none.
    let have =
        |tool: &str, arg: &str| Command::new(tool).arg(arg).output().map(|o| o.status.success()).unwrap_or(false);
    let display = std::env::var_os("DISPLAY").is_some();
    if !have("pvpython", "--version") || !(display || have("xvfb-run", "--help")) {
        eprintln!("skipping the ParaView half: no `pvpython` or no display and no `xvfb-run` (Debian: apt-get install paraview xvfb; .ci/run does)");
        return;
    }
    let render = || {
        let mut pv = if display { Command::new("pvpython") } else { Command::new("xvfb-run") };
        if !display {
            pv.args(["-a", "pvpython", "--force-offscreen-rendering"]);
        }
        pv.args(["paraview_state.py", "--screenshot"]).current_dir(&out).output().unwrap()
    };
    // pvpython under xvfb-run sometimes fails to open the virtual display ("bad X server
    // connection": 1 run in 15 here with offscreen rendering, half without, the same with a
    // script that draws one sphere). That is the display's failure, not the state's: only
    // it is tried again, up to three runs in all.
    let mut o = render();
    for _ in 0..2 {
        if o.status.success() || !String::from_utf8_lossy(&o.stderr).contains("bad X server connection") {
            break;
        }
        o = render();
    }
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in ["images/paraview_slices.png", "images/paraview_3d.png"] {
        let (w, h) = png_size(&out.join(f));
        assert_eq!((w, h), (800, 600), "{f}");
    }
}
