//! Study files: one base case, named presets of overrides, and axes of values whose every
//! combination is one case (`wetpack study`).
//!
//! ```toml
//! case = "reference.toml"          # the base case, relative to the study file
//! preset = "quick"                 # the default preset (`--preset` chooses another)
//! [presets.quick]
//! set = []                         # --set overrides of the base case
//! [[vary]]
//! name = "theta"                   # short name, used in case folder names
//! keys = ["wetting.walls", "wetting.grains"]   # varied together
//! values = [30, 60, 90, 120, 150]
//! [[vary]]
//! name = "mode"
//! keys = ["coupling.mode"]
//! values = ["fixed", "mobile"]
//! [[extra]]                        # one more case outside the grid of the axes
//! name = "theta_120-mode_mobile_plates"
//! values = ["120", "mobile, plate friction 0.1"]   # what the report shows for each axis
//! set = ["wetting.walls=120", "coupling.mode=mobile", "grains.plate_friction=0.1"]
//! ```

use crate::error::CaseError;
use crate::load::load_case;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A study file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudySpec {
    /// The base case, relative to the study file.
    pub case: PathBuf,
    /// The preset used when the command line names none.
    pub preset: Option<String>,
    /// Named sets of overrides.
    #[serde(default)]
    pub presets: BTreeMap<String, Preset>,
    /// The axes: every combination of their values is one case.
    #[serde(default)]
    pub vary: Vec<Axis>,
    /// Cases beside the axes' combinations.
    #[serde(default)]
    pub extra: Vec<ExtraCase>,
}

/// One case outside the grid of the axes.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExtraCase {
    /// Folder name.
    pub name: String,
    /// What the report shows for each axis, in axis order.
    pub values: Vec<String>,
    /// Its overrides, after the preset's.
    pub set: Vec<String>,
}

/// Overrides of the base case.
#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Preset {
    /// `key=value` overrides, as `--set` takes them.
    #[serde(default)]
    pub set: Vec<String>,
    /// What the preset is (for the report).
    #[serde(default)]
    pub about: String,
}

/// One axis of the study.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axis {
    /// Short name, used in case folder names.
    pub name: String,
    /// Case keys set to each value together.
    pub keys: Vec<String>,
    /// The values (numbers, strings, booleans).
    pub values: Vec<toml::Value>,
}

/// One case of a study: its folder name, the axis values and the overrides that make it.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyCase {
    /// Folder name, `theta_120-mode_mobile` style.
    pub name: String,
    /// The value of each axis, rendered (in axis order).
    pub values: Vec<String>,
    /// All overrides: the preset's, then the axes'.
    pub set: Vec<String>,
    /// The case's `time.end`, s (for progress).
    pub end: f64,
}

/// A study read and expanded.
#[derive(Debug, Clone)]
pub struct Study {
    /// The base case file.
    pub case: PathBuf,
    /// The preset chosen.
    pub preset: String,
    /// Its description.
    pub about: String,
    /// Axis names, in order.
    pub axes: Vec<String>,
    /// Every combination, the first axis varying slowest.
    pub cases: Vec<StudyCase>,
}

/// A value as `--set` takes it (strings quoted) and as a folder name shows it.
fn render(v: &toml::Value) -> (String, String) {
    match v {
        toml::Value::String(s) => (format!("\"{s}\""), s.clone()),
        other => (other.to_string(), other.to_string()),
    }
}

/// Read a study file, choose the preset (`preset` or the file's default), expand the axes and
/// check every case loads (so that a bad value is refused before anything runs).
pub fn read_study(path: &Path, preset: Option<&str>, extra: &[String]) -> Result<Study, CaseError> {
    let text = std::fs::read_to_string(path).map_err(|cause| CaseError::Read { path: path.into(), cause })?;
    let spec: StudySpec =
        toml::from_str(&text).map_err(|e| CaseError::Syntax { path: path.into(), message: e.to_string() })?;
    let base_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let case = base_dir.join(&spec.case);
    let chosen = preset.map(str::to_string).or(spec.preset.clone());
    let (name, p) = match chosen {
        Some(n) => {
            let p = spec.presets.get(&n).cloned().ok_or_else(|| {
                CaseError::invalid(
                    "preset",
                    &n,
                    format!(
                        "one of the study's presets: {}",
                        spec.presets.keys().cloned().collect::<Vec<_>>().join(", ")
                    ),
                )
            })?;
            (n, p)
        }
        None => ("default".to_string(), Preset::default()),
    };
    for (k, a) in spec.vary.iter().enumerate() {
        if a.keys.is_empty() || a.values.is_empty() {
            return Err(CaseError::invalid(
                format!("vary[{k}]"),
                &a.name,
                "an axis needs at least one key and one value",
            ));
        }
    }
    let set = [p.set.clone(), extra.to_vec()].concat();
    let mut cases = vec![StudyCase { name: String::new(), values: vec![], set, end: 0.0 }];
    for a in &spec.vary {
        let mut next = Vec::new();
        for c in &cases {
            for v in &a.values {
                let (arg, shown) = render(v);
                let mut c = c.clone();
                // A folder name: an array's entries joined by x ([100, 100, 1] -> 100x100x1).
                let folder: String = match v {
                    toml::Value::Array(items) => items.iter().map(|i| render(i).1).collect::<Vec<_>>().join("x"),
                    _ => shown.clone(),
                };
                let part = format!("{}_{}", a.name, folder.replace(['/', ' ', '"', '[', ']', ','], "_"));
                c.name = if c.name.is_empty() { part } else { format!("{}-{part}", c.name) };
                c.values.push(shown);
                c.set.extend(a.keys.iter().map(|k| format!("{k}={arg}")));
                next.push(c);
            }
        }
        cases = next;
    }
    if spec.vary.is_empty() {
        cases[0].name = "case".into();
    }
    for (k, e) in spec.extra.iter().enumerate() {
        if e.values.len() != spec.vary.len() {
            return Err(CaseError::invalid(
                format!("extra[{k}].values"),
                format!("{:?}", e.values),
                format!("one value per axis ({})", spec.vary.len()),
            ));
        }
        let bad_name = e.name.is_empty() || e.name.contains(['/', '\\']) || e.name.starts_with('.');
        if bad_name || cases.iter().any(|c| c.name == e.name) {
            return Err(CaseError::invalid(
                format!("extra[{k}].name"),
                &e.name,
                "a folder name of its own (no slash, not taken by another case)",
            ));
        }
        let set = [p.set.clone(), extra.to_vec(), e.set.clone()].concat();
        cases.push(StudyCase { name: e.name.clone(), values: e.values.clone(), set, end: 0.0 });
    }
    for c in &mut cases {
        let loaded = load_case(&case, &c.set)
            .map_err(|e| CaseError::invalid(format!("study case {}", c.name), e, "a valid case"))?;
        c.end = loaded.case.time.end;
    }
    Ok(Study { case, preset: name, about: p.about, axes: spec.vary.iter().map(|a| a.name.clone()).collect(), cases })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The shipped study files read, with every preset, into cases that each load and
    /// validate: the reference study's ten cases and its extra one, the grid study's three
    /// averaged and two resolved grids, the averaged grid study's three grids by two modes.
    #[test]
    fn shipped_studies_expand_into_valid_cases() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../cases/reference");
        for (file, presets, count) in [
            ("study.toml", &["quick", "paper", "fine"][..], 11),
            ("grid.toml", &["full", "early"][..], 5),
            ("grid-averaged.toml", &["breakthrough"][..], 6),
        ] {
            for preset in presets {
                let study =
                    read_study(&root.join(file), Some(preset), &[]).unwrap_or_else(|e| panic!("{file} {preset}: {e}"));
                assert_eq!(study.cases.len(), count, "{file} {preset}");
            }
        }
        let grid = read_study(&root.join("grid.toml"), Some("early"), &[]).unwrap();
        let names: Vec<&str> = grid.cases.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(
            names,
            ["cells_100x100x1", "cells_200x200x1", "cells_400x400x1", "resolved_200x200x2", "resolved_400x400x4"]
        );
        assert!(grid.cases.iter().all(|c| (c.end - 1.0).abs() < 1e-12), "the early preset stops at 1 s");
    }
}
