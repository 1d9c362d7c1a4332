//! Bad input, table-driven: every malformed or inconsistent case is refused by `wetpack check`
//! and by `wetpack run` alike, with exit status 2 and a message that names the key (or the
//! CSV line), and nothing is allocated or written for it.

use std::path::{Path, PathBuf};
use std::process::Command;

mod common;
use common::{wetpack, GRAINS};

/// Water pushed into an oil-filled 2D channel.
const FLOW: &str = r#"
name = "flow"
[domain]
size = [0.02, 0.005, 1.25e-4]
cells = [160, 40, 1]
[boundary]
x_max = "outlet"
[[inlet]]
face = "x_min"
shape = "rectangle"
centre = [0.0025, 6.25e-5]
size = [0.004, 1.25e-4]
flow_rate = 5.0e-9
phase = 1
[fluids]
invading = { density = 1000.0, viscosity = 1.0e-3 }
defending = { density = 960.0, viscosity = 0.034 }
surface_tension = 0.013
[wetting]
walls = 120.0
[time]
end = 0.001
[output]
interval = 0.001
"#;

/// The grains of [`GRAINS`] read from a CSV file instead.
const CSV_LIST: &str = "file = \"grains.csv\"";
const GOOD_CSV: &str = "x,y,z,radius\n0.0071,0.0052,0.0005,0.0031\n0.015,0.005,0.0005,0.002\n";

/// One malformed case: what is wrong, the base case, the text replaced and its replacement,
/// the grains CSV (if the case reads one), and what the message must contain.
struct Bad {
    what: &'static str,
    base: &'static str,
    from: &'static str,
    to: &'static str,
    csv: Option<&'static str>,
    says: &'static [&'static str],
}

const fn bad(
    what: &'static str,
    base: &'static str,
    from: &'static str,
    to: &'static str,
    says: &'static [&'static str],
) -> Bad {
    Bad { what, base, from, to, csv: None, says }
}

const fn csv(what: &'static str, text: &'static str, says: &'static [&'static str]) -> Bad {
    Bad {
        what,
        base: GRAINS,
        from: "list = [[0.0071, 0.0052, 0.0005, 0.0031], [0.015, 0.005, 0.0005, 0.002]]",
        to: CSV_LIST,
        csv: Some(text),
        says,
    }
}

const TABLE: &[Bad] = &[
    // Keys and types.
    bad("unknown key", GRAINS, "end = 0.001\n", "end = 0.001\nbogus = 3\n", &["bogus"]),
    bad("unknown section", GRAINS, "[time]", "[timing]\nend = 1.0\n[time]", &["timing"]),
    bad("string for a number", GRAINS, "end = 0.001", "end = \"soon\"", &["time.end"]),
    bad("bool for a number", GRAINS, "interval = 0.0005", "interval = true", &["output.interval"]),
    bad("array of two for three", GRAINS, "size = [0.02, 0.01, 0.001]", "size = [0.02, 0.01]", &["domain.size"]),
    bad("unknown grain shape", GRAINS, "shape = \"disk\"", "shape = \"cube\"", &["grains.shape", "cube"]),
    bad("unknown boundary kind", FLOW, "x_max = \"outlet\"", "x_max = \"drain\"", &["boundary.x_max", "drain"]),
    bad("unknown coupling mode", GRAINS, "[output]", "[coupling]\nmode = \"glued\"\n[output]", &["coupling.mode"]),
    bad(
        "unknown gap model",
        GRAINS,
        "cells = [40, 20, 2]",
        "cells = [40, 20, 2]\ngap = { model = \"darcy\" }",
        &["darcy"],
    ),
    bad("unknown precision", GRAINS, "precision = \"f64\"", "precision = \"f16\"", &["precision", "f16"]),
    bad(
        "unknown view",
        GRAINS,
        "precision = \"f64\"",
        "precision = \"f64\"\nview = \"front\"",
        &["output.view", "front"],
    ),
    bad(
        "side view of a 2D grid",
        FLOW,
        "interval = 0.001\n",
        "interval = 0.001\nview = \"side\"\n",
        &["output.view", "side", "along z"],
    ),
    bad(
        "unknown output field",
        GRAINS,
        "interval = 0.0005",
        "interval = 0.0005\nfields = [\"vorticity\"]",
        &["output.fields", "vorticity"],
    ),
    // Non-finite and out-of-range numbers.
    bad("end is nan", GRAINS, "end = 0.001", "end = nan", &["time.end", "NaN"]),
    bad("interval is infinite", GRAINS, "interval = 0.0005", "interval = inf", &["output.interval", "inf"]),
    bad("negative end", GRAINS, "end = 0.001", "end = -1.0", &["time.end", "-1"]),
    bad("zero cells", GRAINS, "cells = [40, 20, 2]", "cells = [0, 20, 2]", &["domain.cells"]),
    bad("negative size", GRAINS, "size = [0.02, 0.01, 0.001]", "size = [0.02, -0.01, 0.001]", &["domain.size"]),
    bad("cfl above 0.5", GRAINS, "end = 0.001", "end = 0.001\ncfl = 0.7", &["time.cfl", "0.7"]),
    bad("dt_max zero", FLOW, "end = 0.001", "end = 0.001\ndt_max = 0.0", &["time.dt_max"]),
    bad("dt growth below 1", GRAINS, "end = 0.001", "end = 0.001\ndt_growth = 0.5", &["time.dt_growth"]),
    bad("negative grain step", GRAINS, "end = 0.001", "end = 0.001\ndem_dt = -1e-6", &["time.dem_dt"]),
    bad(
        "negative checkpoint interval",
        GRAINS,
        "interval = 0.0005",
        "interval = 0.0005\ncheckpoint_interval = -1.0",
        &["output.checkpoint_interval"],
    ),
    bad(
        "zero series interval",
        GRAINS,
        "interval = 0.0005",
        "interval = 0.0005\nseries_interval = 0.0",
        &["output.series_interval"],
    ),
    bad(
        "zero wall checkpoint interval",
        GRAINS,
        "interval = 0.0005",
        "interval = 0.0005\ncheckpoint_wall_interval = 0.0",
        &["output.checkpoint_wall_interval"],
    ),
    bad("zero Young's modulus", GRAINS, "young = 1e7", "young = 0.0", &["grains.material.young"]),
    bad("Poisson ratio 0.5", GRAINS, "poisson = 0.3", "poisson = 0.5", &["grains.material.poisson"]),
    bad("restitution above one", GRAINS, "restitution = 0.5", "restitution = 1.5", &["grains.material.restitution"]),
    bad("negative friction", GRAINS, "friction = 0.3", "friction = -0.1", &["grains.material.friction"]),
    bad("zero grain density", GRAINS, "density = 2500.0", "density = 0.0", &["grains.density"]),
    bad("negative viscosity", FLOW, "viscosity = 0.034", "viscosity = -0.3", &["fluids.defending.viscosity"]),
    bad("zero density", FLOW, "density = 1000.0", "density = 0.0", &["fluids.invading.density"]),
    bad(
        "negative surface tension",
        FLOW,
        "surface_tension = 0.013",
        "surface_tension = -0.01",
        &["fluids.surface_tension"],
    ),
    // Contact angles.
    bad("grain angle 200", GRAINS, "[output]", "[wetting]\ngrains = 200.0\n[output]", &["wetting.grains", "200"]),
    bad("wall angle -10", FLOW, "walls = 120.0", "walls = -10.0", &["wetting.walls", "-10"]),
    // Geometry that does not fit.
    bad(
        "grain outside the box",
        GRAINS,
        "[0.015, 0.005, 0.0005, 0.002]",
        "[0.0195, 0.005, 0.0005, 0.002]",
        &["grain 1"],
    ),
    bad(
        "grains overlapping",
        GRAINS,
        "[0.015, 0.005, 0.0005, 0.002]",
        "[0.0110, 0.005, 0.0005, 0.002]",
        &["grain", "overlap"],
    ),
    bad(
        "grain through a wall",
        GRAINS,
        "[0.015, 0.005, 0.0005, 0.002]",
        "[0.015, 0.0015, 0.0005, 0.002]",
        &["grain 1"],
    ),
    bad(
        "negative grain radius",
        GRAINS,
        "[0.015, 0.005, 0.0005, 0.002]",
        "[0.015, 0.005, 0.0005, -0.002]",
        &["grains.list[1]"],
    ),
    bad("inlet patch off its face", FLOW, "centre = [0.0025, 6.25e-5]", "centre = [0.0075, 6.25e-5]", &["inlet[0]"]),
    bad("negative flow rate", FLOW, "flow_rate = 5.0e-9", "flow_rate = -5.0e-9", &["inlet[0].flow_rate"]),
    bad("inlet of phase 3", FLOW, "phase = 1", "phase = 3", &["inlet[0].phase"]),
    bad("inlet without an outlet", FLOW, "x_max = \"outlet\"", "x_max = \"wall\"", &["inlet", "outlet"]),
    bad(
        "periodic on one side",
        FLOW,
        "x_max = \"outlet\"",
        "x_max = \"outlet\"\ny_min = \"periodic\"",
        &["boundary.y_min", "periodic"],
    ),
    bad(
        "averaged gap on two cells",
        GRAINS,
        "cells = [40, 20, 2]",
        "cells = [40, 20, 2]\ngap = { model = \"averaged\" }",
        &["domain.cells[2]"],
    ),
    bad(
        "resolved gap on one cell",
        GRAINS,
        "cells = [40, 20, 2]",
        "cells = [40, 20, 1]\ngap = { model = \"resolved\" }",
        &["domain.cells[2]", "resolved"],
    ),
    bad(
        "resolved gap between a wall and a slip face",
        GRAINS,
        "origin = [0.0, 0.0, 0.0]",
        "origin = [0.0, 0.0, 0.0]\ngap = { model = \"resolved\" }\n[boundary]\nz_max = \"slip\"",
        &["boundary.z_max", "slip", "wall"],
    ),
    bad(
        "averaged gap thicker than the box",
        GRAINS,
        "cells = [40, 20, 2]",
        "cells = [40, 20, 1]\ngap = { model = \"averaged\", thickness = 0.002 }",
        &["domain.gap.thickness"],
    ),
    bad("plate inlet on a 2D grid", FLOW, "face = \"x_min\"", "face = \"z_min\"", &["inlet[0].face"]),
    bad(
        "a settling pack across a periodic axis",
        GRAINS,
        "[time]",
        "[boundary]\nx_min = \"periodic\"\nx_max = \"periodic\"\n[grains.settle]\nmax_steps = 10\n[time]",
        &["boundary.x_min", "periodic", "periodic images", "grains.settle"],
    ),
    bad(
        "grid too large for this machine",
        GRAINS,
        "size = [0.02, 0.01, 0.001]\ncells = [40, 20, 2]",
        "size = [0.02, 0.01, 5e-7]\ncells = [40000, 20000, 1]",
        &["domain.cells", "memory", "bytes per cell"],
    ),
    // The grains CSV.
    csv("missing CSV", "", &["grains.file", "grains.csv"]),
    csv("empty CSV", "\n", &["grains.file", "empty"]),
    csv("CSV header without radius", "x,y,z\n0.0071,0.0052,0.0005\n", &["grains.file", "radius"]),
    csv("CSV value not a number", "x,y,z,radius\n0.0071,abc,0.0005,0.0031\n", &["grains.file", "line 2", "abc"]),
    csv("CSV row too short", "x,y,z,radius\n0.0071,0.0052\n", &["grains.file", "line 2"]),
    csv("CSV radius nan", "x,y,z,radius\n0.0071,0.0052,0.0005,nan\n", &["grains.file", "line 2"]),
    csv("CSV angle 200", "x,y,z,radius,theta\n0.0071,0.0052,0.0005,0.0031,200\n", &["grains.file", "theta"]),
    csv(
        "CSV grains overlapping",
        "x,y,z,radius\n0.0071,0.0052,0.0005,0.0031\n0.0080,0.0052,0.0005,0.002\n",
        &["grain", "overlap"],
    ),
];

/// Write the case (and its CSV) into a fresh folder; the case path.
fn write(dir: &Path, k: usize, row: &Bad) -> PathBuf {
    let sub = dir.join(format!("case{k}"));
    std::fs::create_dir_all(&sub).unwrap();
    let text = row.base.replace(row.from, row.to);
    assert_ne!(text, row.base, "{}: the replacement did not apply", row.what);
    if let Some(csv) = row.csv {
        if !csv.is_empty() {
            std::fs::write(sub.join("grains.csv"), csv).unwrap();
        }
    }
    let p = sub.join("case.toml");
    std::fs::write(&p, text).unwrap();
    p
}

/// The refusal's message, or what is wrong with it.
fn try_refused(cmd: &mut Command, what: &str, says: &[&str]) -> Result<String, String> {
    let o = cmd.output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    if o.status.code() != Some(2) || err.contains("panicked") {
        return Err(format!("{what}: exit {:?}: {}", o.status.code(), err.trim()));
    }
    for s in says {
        if !err.contains(s) {
            return Err(format!("{what}: `{}` does not say `{s}`", err.trim()));
        }
    }
    Ok(err)
}

fn refused(cmd: &mut Command, what: &str, says: &[&str]) -> String {
    try_refused(cmd, what, says).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn every_bad_case_is_refused_by_check_and_run_alike() {
    assert!(TABLE.len() >= 40, "{} rows", TABLE.len());
    // Each base case is good as it stands.
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("grains.csv"), GOOD_CSV).unwrap();
    let from_csv = GRAINS.replace("list = [[0.0071, 0.0052, 0.0005, 0.0031], [0.015, 0.005, 0.0005, 0.002]]", CSV_LIST);
    for base in [GRAINS, FLOW, &from_csv] {
        let p = dir.path().join("good.toml");
        std::fs::write(&p, base).unwrap();
        let o = wetpack().arg("check").arg(&p).output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let mut wrong = Vec::new();
    for (k, row) in TABLE.iter().enumerate() {
        let p = write(dir.path(), k, row);
        let out = dir.path().join(format!("run{k}"));
        let check = try_refused(wetpack().arg("check").arg(&p), row.what, row.says);
        let run = try_refused(wetpack().arg("run").arg("--quiet").arg(&p).arg("--out").arg(&out), row.what, row.says);
        match (check, run) {
            (Ok(a), Ok(b)) if a.trim() != b.trim() => {
                wrong.push(format!("{}: check says `{}`, run says `{}`", row.what, a.trim(), b.trim()))
            }
            (Ok(_), Ok(_)) if out.join("series.csv").exists() => wrong.push(format!("{}: run wrote results", row.what)),
            (Ok(_), Ok(_)) => {}
            (a, b) => wrong.extend([a.err(), b.err().map(|e| format!("(run) {e}"))].into_iter().flatten()),
        }
    }
    assert!(wrong.is_empty(), "{} of {} rows wrong:\n{}", wrong.len(), TABLE.len(), wrong.join("\n"));
}

#[test]
fn malformed_overrides_are_refused_by_check_and_run_alike() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("case.toml");
    std::fs::write(&p, GRAINS).unwrap();
    for (arg, says) in [
        ("time.end", &["--set time.end", "key=value"][..]),
        ("time..end=1", &["--set time..end=1", "dotted"][..]),
        ("time.end=abc", &["time.end"][..]),
        ("time.end.x=1", &["--set time.end.x=1", "not a table"][..]),
    ] {
        let a = refused(wetpack().arg("check").arg(&p).args(["--set", arg]), arg, says);
        let out = dir.path().join("never");
        let b = refused(wetpack().arg("run").arg(&p).args(["--set", arg]).arg("--out").arg(&out), arg, says);
        assert_eq!(a.trim(), b.trim(), "{arg}");
    }
}

#[test]
fn an_output_folder_that_cannot_be_written_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("case.toml");
    std::fs::write(&p, GRAINS).unwrap();
    // A file where the folder should be.
    let blocker = dir.path().join("file");
    std::fs::write(&blocker, "").unwrap();
    let out = blocker.join("run");
    let err = refused(
        wetpack().arg("run").arg(&p).arg("--out").arg(&out),
        "output under a file",
        &["cannot create output folder"],
    );
    assert!(err.contains(&out.display().to_string()), "{err}");
}
