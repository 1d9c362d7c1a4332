//! `wetpack bench capillary-rise`: OpenFOAM's capillaryRise tutorial (interFoam, Debian packages
//! `openfoam` and `openfoam-examples`) against the same slit in wetpack (1 mm x 20 mm, 20 x 400
//! cells, water under air, sigma 0.0707106 N/m, theta 45 degrees, water up to 8 mm at the start,
//! g = 10 m/s2), both to the same end time, one process on one thread each: wall time, steps,
//! cell-steps per second, mean rise height V / d, its error against Jurin's
//! 2 sigma cos(theta) / (drho g d), and max|u| at the end. Then the same slit at 4 times the
//! tutorial's cells in each direction of the plane (80 x 1600), both codes to a shorter end
//! time, so that the ratios do not rest on a tiny mesh.

use anyhow::{anyhow, bail, Context};
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::time::Instant;
use wetpack_fluid::verification::wetting::capillary_rise;

/// What interFoam gave: wall time s, time steps, mean height m, max|U| m/s.
struct FoamResult {
    wall: f64,
    steps: usize,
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

/// Run the tutorial to `t_end` in a scratch copy, its 20 x 400 cells refined `refine` times
/// along both axes of the plane; None when OpenFOAM is not installed.
fn run_interfoam(t_end: f64, length: f64, refine: usize) -> anyhow::Result<Option<FoamResult>> {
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
        .map(|l| {
            // The end time, and a write there (the tutorial writes every 0.05 s).
            if l.trim_start().starts_with("endTime") {
                format!("endTime         {t_end};")
            } else if l.trim_start().starts_with("writeInterval") {
                format!("writeInterval   {t_end};")
            } else {
                l.into()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(&control, text)?;
    let mesh = dir.join("system/blockMeshDict");
    let text = std::fs::read_to_string(&mesh)?;
    if !text.contains("(20 400 1)") {
        bail!("{}: the tutorial's block is not 20 x 400 x 1 cells", mesh.display());
    }
    std::fs::write(&mesh, text.replace("(20 400 1)", &format!("({} {} 1)", 20 * refine, 400 * refine)))?;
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
    // interFoam logs one `Time = t` line per step (and `ExecutionTime` lines, not counted).
    let log = std::fs::read_to_string(dir.join("log.interFoam"))?;
    let steps = log.lines().filter(|l| l.starts_with("Time = ")).count();
    let max_speed = u.chunks(3).map(|v| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()).fold(0.0, f64::max);
    let _ = std::fs::remove_dir_all(&dir);
    Ok(Some(FoamResult { wall, steps, height, max_speed }))
}

/// One mesh of the comparison: `across` cells across the slit (the tutorial's 20 times
/// `refine`), both codes to `t_end`.
fn compare(refine: usize, t_end: f64) -> anyhow::Result<()> {
    let across = 20 * refine;
    let cells = (across * 20 * across) as f64;
    println!("slit {across} x {} cells, to t = {t_end} s:", 20 * across);
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build()?;
    let t0 = Instant::now();
    let ours = pool.install(|| capillary_rise(across, t_end));
    let wall = t0.elapsed().as_secs_f64();
    let jurin = ours.jurin;
    let row = |name: &str, wall: f64, steps: usize, height: f64, speed: f64| {
        println!(
            "  {name:<9} wall {wall:8.2} s  {steps:>6} steps  {:.3e} cell-steps/s  mean height {:.4} mm (Jurin {:.4} mm, {:+.2} %)  max|u| at end {speed:.3e} m/s",
            cells * steps as f64 / wall,
            1e3 * height,
            1e3 * jurin,
            100.0 * (height / jurin - 1.0)
        );
    };
    row("wetpack", wall, ours.steps as usize, ours.height(), ours.max_speed);
    match run_interfoam(t_end, 20e-3, refine)? {
        None => println!(
            "  interFoam not found (install the Debian packages `openfoam` and `openfoam-examples`); skipping the comparison"
        ),
        Some(f) => {
            row("interFoam", f.wall, f.steps, f.height, f.max_speed);
            let what = format!("{across} x {} cells, to {t_end} s", 20 * across);
            // Larger is better for Wetpack in both.
            println!("ratio wetpack/interFoam (wall time, interFoam's over ours, {what}; target 10x): {:.2}x", f.wall / wall);
            println!(
                "ratio wetpack/interFoam (cell-steps per second, {what}; target 5x): {:.2}x",
                (ours.steps as f64 / wall) / (f.steps as f64 / f.wall)
            );
        }
    }
    Ok(())
}

/// Run the capillary-rise comparison: the tutorial's mesh to its 0.5 s and the 4x mesh to
/// 2 ms (`quick`: 0.05 s and 0.25 ms). interFoam's step is held near 1e-5 s on the tutorial's
/// mesh by its Courant limit on the spurious currents (about 1 m/s), and shrinks with the
/// cells: the 4x mesh costs it about 64 times as much per simulated second.
pub fn bench_capillary(quick: bool) -> anyhow::Result<ExitCode> {
    println!(
        "bench capillary-rise: slit 1 x 20 mm, water/air, sigma 0.0707106, theta 45, OpenFOAM's capillaryRise tutorial; one process on one thread each"
    );
    let (t_tutorial, t_fine) = if quick { (0.05, 2.5e-4) } else { (0.5, 2e-3) };
    compare(1, t_tutorial)?;
    compare(4, t_fine)?;
    Ok(ExitCode::SUCCESS)
}
