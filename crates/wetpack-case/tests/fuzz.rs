//! Fuzzing the inputs a user types: case files, `--set` overrides and grain CSV files. Whatever
//! the input, the reader returns a case or an error, never a panic.
//!
//! The default test run tries a few hundred inputs per reader. For a long campaign:
//!
//! ```sh
//! PROPTEST_CASES=100000 cargo test --release -p wetpack-case --test fuzz
//! ```

use proptest::prelude::*;
use std::path::Path;
use wetpack_case::build::grain_csv::{parse_grain_angles, parse_grain_csv};
use wetpack_case::build::grains::build_grains;
use wetpack_case::load::parse_case;
use wetpack_case::validate::validate;

/// A valid two-phase case with grains, an inlet, a cylinder and most sections, to mutate.
const BASE: &str = r#"name = "fuzz"
[domain]
size = [0.02, 0.02, 0.001]
cells = [20, 20, 1]
cylinder = { centre = [0.01, 0.01], radius = 0.009 }
gap = { model = "averaged", thickness = 0.001 }
[boundary]
rim = "outlet"
[[inlet]]
face = "z_min"
shape = "disk"
centre = [0.01, 0.01]
radius = 0.001
flow_rate = 5.0e-9
phase = 1
[[initial_phase]]
shape = "sphere"
centre = [0.01, 0.01, 0.0005]
radius = 0.002
[fluids]
invading = { density = 1000.0, viscosity = 1.0e-3 }
defending = { density = 960.0, viscosity = 0.034 }
surface_tension = 0.013
[wetting]
walls = 120.0
grains = 60.0
[physics]
gravity = [0.0, 0.0, -9.81]
[time]
end = 0.01
dt_max = 1.0e-3
[grains]
shape = "disk"
density = 2500.0
material = { young = 5.0e6, poisson = 0.45, restitution = 0.3, friction = 0.1 }
list = [[0.005, 0.01, 0.0005, 0.001], [0.015, 0.01, 0.0005, 0.001]]
[coupling]
mode = "mobile"
[output]
interval = 0.005
fields = ["colour", "pressure"]
"#;

/// Keys of the schema, and values of every TOML type, for the generated overrides and lines.
const KEYS: &[&str] = &[
    "name",
    "domain.size",
    "domain.cells",
    "domain.origin",
    "domain.cylinder.radius",
    "domain.gap.model",
    "domain.gap.thickness",
    "boundary.x_min",
    "boundary.rim",
    "inlet",
    "fluids.surface_tension",
    "fluids.invading.density",
    "wetting.walls",
    "wetting.grains",
    "wetting.z_min",
    "time.end",
    "time.dt",
    "time.cfl",
    "time.dem_dt",
    "grains.shape",
    "grains.list",
    "grains.file",
    "grains.generator.kind",
    "grains.generator.radius",
    "grains.settle.steps",
    "coupling.mode",
    "coupling.forcing_iterations",
    "coupling.contact_slip",
    "output.interval",
    "output.fields",
    "output.checkpoint_interval",
    "solver.pressure_tol",
    "physics.gravity",
];
const VALUES: &[&str] = &[
    "0",
    "-1",
    "1e308",
    "-1e-308",
    "nan",
    "inf",
    "-inf",
    "1.5",
    "0.0",
    "18446744073709551615",
    "-9223372036854775808",
    "\"\"",
    "\"disk\"",
    "\"averaged\"",
    "true",
    "[]",
    "[0, 0, 0]",
    "[1e9, 1e9, 1e9]",
    "[[0.0, 0.0, 0.0, 0.0]]",
    "{}",
    "{ model = \"resolved\" }",
    "[\"colour\"]",
    "\"../../etc/passwd\"",
    "[4294967296, 4294967296, 1]",
];

/// Grow and mutate text: each edit deletes, replaces or inserts at a position.
fn mutate(base: &str, edits: &[(usize, u8, char)]) -> String {
    let mut chars: Vec<char> = base.chars().collect();
    for &(at, kind, c) in edits {
        if chars.is_empty() {
            chars.push(c);
            continue;
        }
        let at = at % chars.len();
        match kind % 3 {
            0 => {
                chars.remove(at);
            }
            1 => chars[at] = c,
            _ => chars.insert(at, c),
        }
    }
    chars.into_iter().collect()
}

/// Read, default and validate a case the way `wetpack check` does, then build its grains.
fn read(text: &str, overrides: &[String], dir: &Path) {
    if let Ok(mut case) = parse_case(text, &dir.join("case.toml"), overrides) {
        case.resolve_defaults();
        if validate(&case, dir).is_ok() {
            let _ = build_grains(&case, dir);
            let _ = wetpack_case::memory::estimate(&case, 2);
        }
    }
}

fn edit() -> impl Strategy<Value = (usize, u8, char)> {
    (
        any::<usize>(),
        any::<u8>(),
        prop_oneof![any::<char>(), "[=\\[\\]{},.\"0-9a-z\\-]".prop_map(|s| s.chars().next().unwrap_or('0'))],
    )
}

proptest! {
    #![proptest_config(ProptestConfig { failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn mutated_case_files_never_panic(edits in prop::collection::vec(edit(), 0..12)) {
        let dir = tempfile::tempdir().unwrap();
        read(&mutate(BASE, &edits), &[], dir.path());
    }

    #[test]
    fn appended_lines_never_panic(lines in prop::collection::vec((0..KEYS.len(), 0..VALUES.len()), 1..6)) {
        let dir = tempfile::tempdir().unwrap();
        let mut text = BASE.to_string();
        for (k, v) in lines {
            let key = KEYS[k];
            let (section, leaf) = key.rsplit_once('.').unwrap_or(("", key));
            text.push_str(&format!("\n[{}]\n{leaf} = {}\n", if section.is_empty() { "extra" } else { section }, VALUES[v]));
        }
        read(&text, &[], dir.path());
    }

    #[test]
    fn overrides_never_panic(sets in prop::collection::vec((0..KEYS.len(), 0..VALUES.len(), "[a-z.=\\[\\]0-9\"]{0,12}"), 1..5)) {
        let dir = tempfile::tempdir().unwrap();
        let overrides: Vec<String> = sets
            .iter()
            .map(|(k, v, junk)| if junk.len() % 3 == 0 { junk.clone() } else { format!("{}={}", KEYS[*k], VALUES[*v]) })
            .collect();
        read(BASE, &overrides, dir.path());
    }

    #[test]
    fn grain_csv_text_never_panics(text in "(x|y|z|radius|theta|,|[0-9.e\\-]{1,8}|nan|inf|#|\n| ){0,60}") {
        let _ = parse_grain_csv(&text);
        let _ = parse_grain_angles(&text);
    }

    #[test]
    fn grain_csv_files_never_panic(rows in prop::collection::vec(prop::collection::vec(prop_oneof![
        Just(String::new()), Just("nan".to_string()), Just("-1".to_string()), Just("1e400".to_string()),
        (-0.05f64..0.05).prop_map(|v| v.to_string()),
    ], 0..6), 0..6)) {
        let dir = tempfile::tempdir().unwrap();
        let mut csv = "x,y,z,radius,theta\n".to_string();
        for r in rows {
            csv.push_str(&r.join(","));
            csv.push('\n');
        }
        std::fs::write(dir.path().join("g.csv"), csv).unwrap();
        let text = BASE.replace("list = [[0.005, 0.01, 0.0005, 0.001], [0.015, 0.01, 0.0005, 0.001]]", "file = \"g.csv\"");
        read(&text, &[], dir.path());
    }
}
