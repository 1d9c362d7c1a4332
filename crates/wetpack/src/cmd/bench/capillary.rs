//! `wetpack bench capillary-rise`: OpenFOAM's capillaryRise tutorial (interFoam, Debian packages
//! `openfoam` and `openfoam-examples`) against the same slit in wetpack (1 mm x 20 mm, 20 x 400
//! cells, water under air, sigma 0.0707106 N/m, theta 45 degrees, water up to 8 mm at the start,
//! g = 10 m/s2), both to the same end time: wall time, mean rise height V / d, its error against
//! Jurin's 2 sigma cos(theta) / (drho g d), and max|u| at the end.

use anyhow::{anyhow, bail, Context};
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::time::Instant;
use wetpack_fluid::verification::wetting::capillary_rise;

/// What interFoam gave: wall time s, mean height m, max|U| m/s.
struct FoamResult {
    wall: f64,
    height: f64,
    max_speed: f64,
}

/// A file of a Debian package (`dpkg -L`) whose path ends with `suffix`.
fn package_file(package: &str, suffix: &str) -> Option<PathBuf> {
    let out = Command::new("dpkg").args(["-L", package]).output().ok()?;
    String::from_utf8_lossy(&out.stdout).lines().find(|l| l.ends_with(suffix)).map(PathBuf::from)
}

/// The values of `internalField nonuniform List<...> N ( ... )` in an OpenFOAM ascii field
/// (vectors flattened); a uniform field gives its one value.
fn read_field(path: &Path) -> anyhow::Result<Vec<f64>> {
    let text = std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let at = text.find("internalField").ok_or_else(|| anyhow!("{}: no internalField", path.display()))?;
    let rest = &text[at..];
    let line_end = rest.find(';').unwrap_or(rest.len());
    if rest[..line_end].contains("uniform") && !rest[..line_end].contains("nonuniform") {
        let v: Vec<f64> = rest[..line_end]
            .split(|c: char| c.is_whitespace() || c == '(' || c == ')')
            .filter_map(|s| s.parse().ok())
            .collect();
        return Ok(v);
    }
    let open = rest.find('(').ok_or_else(|| anyhow!("{}: no list", path.display()))?;
    let close = rest.find(";\n").or_else(|| rest.find(';')).ok_or_else(|| anyhow!("{}: no end", path.display()))?;
    Ok(rest[open..close]
        .split(|c: char| c.is_whitespace() || c == '(' || c == ')')
        .filter_map(|s| s.parse::<f64>().ok())
        .collect())
}

/// Run the tutorial to `t_end` in a scratch copy; None when OpenFOAM is not installed.
fn run_interfoam(t_end: f64, length: f64) -> anyhow::Result<Option<FoamResult>> {
    let (Some(bashrc), Some(tutorial)) = (
        package_file("openfoam", "/etc/bashrc"),
        package_file("openfoam-examples", "/interFoam/laminar/capillaryRise"),
    ) else {
        return Ok(None);
    };
    let dir = std::env::temp_dir().join(format!("wetpack-bench-capillary-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let st = Command::new("cp").arg("-r").arg(&tutorial).arg(&dir).status()?;
    if !st.success() {
        bail!("cannot copy {} to {}", tutorial.display(), dir.display());
    }
    // The packaged copy also holds a gzipped initial field; the case uses the plain one.
    let _ = std::fs::remove_file(dir.join("0/alpha.water.gz"));
    let control = dir.join("system/controlDict");
    let text = std::fs::read_to_string(&control)?;
    let text: String = text
        .lines()
        .map(|l| if l.trim_start().starts_with("endTime") { format!("endTime         {t_end};") } else { l.into() })
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(&control, text)?;
    let prep = format!(
        ". {} >/dev/null 2>&1; cd {} && blockMesh > log.blockMesh 2>&1 && cp 0/alpha.water.orig 0/alpha.water && setFields > log.setFields 2>&1",
        bashrc.display(),
        dir.display()
    );
    if !Command::new("bash").args(["-c", &prep]).status()?.success() {
        bail!("blockMesh/setFields failed; see {}", dir.display());
    }
    let run = format!(". {} >/dev/null 2>&1; cd {} && interFoam > log.interFoam 2>&1", bashrc.display(), dir.display());
    let t0 = Instant::now();
    if !Command::new("bash").args(["-c", &run]).status()?.success() {
        bail!("interFoam failed; see {}/log.interFoam", dir.display());
    }
    let wall = t0.elapsed().as_secs_f64();
    // The last time directory.
    let last = std::fs::read_dir(&dir)?
        .filter_map(|e| e.ok())
        .filter_map(|e| e.file_name().to_str().and_then(|n| n.parse::<f64>().ok()).map(|t| (t, e.path())))
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .ok_or_else(|| anyhow!("interFoam wrote no time directory in {}", dir.display()))?;
    if (last.0 - t_end).abs() > 1e-6 * t_end.max(1.0) {
        bail!("interFoam stopped at t = {} instead of {t_end}; see {}/log.interFoam", last.0, dir.display());
    }
    let alpha = read_field(&last.1.join("alpha.water"))?;
    let u = read_field(&last.1.join("U"))?;
    let height = alpha.iter().sum::<f64>() / alpha.len() as f64 * length;
    let max_speed = u.chunks(3).map(|v| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()).fold(0.0, f64::max);
    let _ = std::fs::remove_dir_all(&dir);
    Ok(Some(FoamResult { wall, height, max_speed }))
}

/// Run the capillary-rise comparison (`quick`: to 0.05 s instead of the tutorial's 0.5 s).
pub fn bench_capillary(quick: bool) -> anyhow::Result<ExitCode> {
    let t_end = if quick { 0.05 } else { 0.5 };
    println!(
        "bench capillary-rise: slit 1 x 20 mm, 20 x 400 cells, water/air, sigma 0.0707106, theta 45, to t = {t_end} s"
    );
    let t0 = Instant::now();
    let ours = capillary_rise(20, t_end);
    let wall = t0.elapsed().as_secs_f64();
    let jurin = ours.jurin;
    println!("Jurin height 2 sigma cos(theta) / (drho g d): {:.4} mm", 1e3 * jurin);
    let row = |name: &str, wall: f64, height: f64, speed: f64| {
        println!(
            "{name:<9} wall {wall:8.1} s  mean height {:.4} mm  error vs Jurin {:+.2} %  max|u| at end {speed:.3e} m/s",
            1e3 * height,
            100.0 * (height / jurin - 1.0)
        );
    };
    println!("wetpack runs on {} threads, interFoam as 1 process", rayon::current_num_threads());
    row("wetpack", wall, ours.height(), ours.max_speed);
    match run_interfoam(t_end, 20e-3)? {
        None => println!(
            "interFoam not found (install the Debian packages `openfoam` and `openfoam-examples`); skipping the comparison"
        ),
        Some(f) => {
            row("interFoam", f.wall, f.height, f.max_speed);
            // Larger is better for Wetpack: interFoam's wall time over ours.
            println!("ratio wetpack/interFoam (wall time to t_end, interFoam's over ours): {:.2}x", f.wall / wall);
        }
    }
    Ok(ExitCode::SUCCESS)
}
