//! What the binary's test files share: the binary, the repository, and small cases.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;

/// The `wetpack` binary under test.
pub fn wetpack() -> Command {
    Command::new(env!("CARGO_BIN_EXE_wetpack"))
}

/// The repository root.
pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Two disks in a small box, grains only, f64 fields.
pub const GRAINS: &str = r#"
name = "one-disk"
[domain]
size = [0.02, 0.01, 0.001]
cells = [40, 20, 2]
origin = [0.0, 0.0, 0.0]
[time]
end = 0.001
[grains]
shape = "disk"
density = 2500.0
material = { young = 1e7, poisson = 0.3, restitution = 0.5, friction = 0.3 }
list = [[0.0071, 0.0052, 0.0005, 0.0031], [0.015, 0.005, 0.0005, 0.002]]
[output]
interval = 0.0005
precision = "f64"
"#;

/// Water injected through a disk inlet in the floor of a 3D box of oil (32 x 32 x 8 cells).
pub const BOTTOM_INLET: &str = r#"
name = "bottom"
[domain]
size = [0.004, 0.004, 0.001]
cells = [32, 32, 8]
[boundary]
x_max = "outlet"
[[inlet]]
face = "z_min"
shape = "disk"
centre = [0.002, 0.002]
radius = 0.0004
flow_rate = 5.0e-10
phase = 1
[fluids]
invading = { density = 1000.0, viscosity = 1.0e-3 }
defending = { density = 960.0, viscosity = 0.034 }
surface_tension = 0.013
[wetting]
walls = 120.0
[time]
end = 5e-5
dt_max = 1.0e-5
[output]
interval = 1e-5
images = false
"#;

/// Write `text` as `case.toml` in `dir`; its path.
pub fn write_case(dir: &Path, text: &str) -> PathBuf {
    let p = dir.join("case.toml");
    std::fs::write(&p, text).unwrap();
    p
}

/// `summary.json` of the run in `dir` without what measures the machine and the session: the
/// wall times (the run's, the last row's and the stages'), the peak memory and the
/// checkpoint's size.
pub fn summary_without_machine(dir: &Path) -> String {
    let text = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    let mut summary: serde_json::Value = serde_json::from_str(&text).unwrap();
    let o = summary.as_object_mut().unwrap();
    for k in ["wall_seconds", "peak_memory_bytes", "state_bytes", "stage_seconds"] {
        o.remove(k);
    }
    if let Some(f) = o.get_mut("final_values").and_then(|f| f.as_object_mut()) {
        f.remove("wall_seconds");
    }
    summary.to_string()
}
