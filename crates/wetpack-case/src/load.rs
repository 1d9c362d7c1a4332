//! Reading a case file: TOML parse, `--set` overrides on dotted paths, typed deserialisation
//! with the path of any offending key, then validation.

use crate::error::CaseError;
use crate::schema::Case;
use crate::validate::validate;
use std::path::{Path, PathBuf};

/// A case read from disk, validated, with the folder relative paths resolve against.
#[derive(Debug, Clone)]
pub struct LoadedCase {
    /// The case with defaults filled in.
    pub case: Case,
    /// Folder of the case file.
    pub base_dir: PathBuf,
    /// The case file.
    pub path: PathBuf,
}

/// Read, override, deserialise and validate a case file.
pub fn load_case(path: &Path, overrides: &[String]) -> Result<LoadedCase, CaseError> {
    let text = std::fs::read_to_string(path).map_err(|source| CaseError::Read { path: path.into(), cause: source })?;
    let base_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let mut case = parse_case(&text, path, overrides)?;
    case.resolve_defaults();
    validate(&case, &base_dir)?;
    Ok(LoadedCase { case, base_dir, path: path.into() })
}

/// Parse case text (no validation).
pub fn parse_case(text: &str, path: &Path, overrides: &[String]) -> Result<Case, CaseError> {
    let mut table: toml::Table =
        text.parse().map_err(|e: toml::de::Error| CaseError::Syntax { path: path.into(), message: e.to_string() })?;
    for arg in overrides {
        apply_override(&mut table, arg)?;
    }
    let de = toml::Value::Table(table);
    serde_path_to_error::deserialize(de).map_err(|e| {
        let key = e.path().to_string();
        CaseError::Schema {
            key: if key == "." { "(top level)".into() } else { key },
            message: e.into_inner().to_string(),
        }
    })
}

/// Apply `key.path=value`; the value is read as TOML (number, bool, array, string in quotes)
/// and taken as a bare string when it is not valid TOML.
pub fn apply_override(table: &mut toml::Table, arg: &str) -> Result<(), CaseError> {
    let bad = |message: &str| CaseError::Override { arg: arg.into(), message: message.into() };
    let (key, raw) = arg.split_once('=').ok_or_else(|| bad("expected key=value, e.g. time.end=0.5"))?;
    let key = key.trim();
    if key.is_empty() || key.split('.').any(str::is_empty) {
        return Err(bad("the key must be a dotted path such as time.end"));
    }
    let value = match format!("v = {}", raw.trim()).parse::<toml::Table>() {
        Ok(mut t) => t.remove("v").unwrap_or_else(|| toml::Value::String(raw.trim().into())),
        Err(_) => toml::Value::String(raw.trim().into()),
    };
    let parts: Vec<&str> = key.split('.').collect();
    // On a clone, so that a bad path leaves the table as it was (cases are small).
    set_path(&mut toml::Value::Table(table.clone()), &parts, value, &bad).map(|t| *table = t)
}

/// Set `parts` (a dotted path; a number indexes an array, as in `inlet.0.flow_rate`) in `root`
/// to `value`, creating tables on the way; the table back.
fn set_path(
    root: &mut toml::Value,
    parts: &[&str],
    value: toml::Value,
    bad: &dyn Fn(&str) -> CaseError,
) -> Result<toml::Table, CaseError> {
    let mut cur = &mut *root;
    for (n, p) in parts.iter().enumerate() {
        let last = n + 1 == parts.len();
        cur = match cur {
            toml::Value::Table(t) => {
                if last {
                    t.insert(p.to_string(), value);
                    break;
                }
                t.entry(p.to_string()).or_insert_with(|| toml::Value::Table(toml::Table::new()))
            }
            toml::Value::Array(a) => {
                let len = a.len();
                let i: usize = p.parse().map_err(|_| {
                    bad(&format!(
                        "`{}` is an array: index it with a number, 0 to {}",
                        parts[..n].join("."),
                        len.saturating_sub(1)
                    ))
                })?;
                let slot = a.get_mut(i).ok_or_else(|| {
                    bad(&format!("`{}` has {len} entries; index {i} is past its end", parts[..n].join(".")))
                })?;
                if last {
                    *slot = value;
                    break;
                }
                slot
            }
            _ => return Err(bad(&format!("`{}` is not a table", parts[..n].join(".")))),
        };
    }
    match std::mem::replace(root, toml::Value::Boolean(false)) {
        toml::Value::Table(t) => Ok(t),
        _ => unreachable!("the root is a table"),
    }
}

/// The resolved case as TOML text (written to `case.toml` in the run folder).
pub fn case_to_toml(case: &Case) -> String {
    toml::to_string_pretty(case).unwrap_or_else(|e| format!("# could not serialise the case: {e}\n"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overrides_set_nested_keys() {
        let mut t: toml::Table = "[time]\nend = 1.0\n".parse().unwrap();
        apply_override(&mut t, "time.end=0.25").unwrap();
        apply_override(&mut t, "output.fields=[\"open\"]").unwrap();
        apply_override(&mut t, "name=my run").unwrap();
        assert_eq!(t["time"]["end"].as_float(), Some(0.25));
        assert_eq!(t["output"]["fields"][0].as_str(), Some("open"));
        assert_eq!(t["name"].as_str(), Some("my run"));
        assert!(apply_override(&mut t, "novalue").is_err());
        // Entries of arrays of tables by index.
        let mut t: toml::Table = "[[inlet]]\nflow_rate = 1.0\n[[inlet]]\nflow_rate = 2.0\n".parse().unwrap();
        apply_override(&mut t, "inlet.1.flow_rate=3e-9").unwrap();
        assert_eq!(t["inlet"][1]["flow_rate"].as_float(), Some(3e-9));
        assert_eq!(t["inlet"][0]["flow_rate"].as_float(), Some(1.0));
        let e = apply_override(&mut t, "inlet.2.flow_rate=1").unwrap_err().to_string();
        assert!(e.contains("2 entries"), "{e}");
        let e = apply_override(&mut t, "inlet.first.flow_rate=1").unwrap_err().to_string();
        assert!(e.contains("index it with a number"), "{e}");
        assert!(apply_override(&mut t, "time..end=1").is_err());
    }
}
