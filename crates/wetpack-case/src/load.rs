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
    let mut cur = table;
    for p in &parts[..parts.len() - 1] {
        let entry = cur.entry(p.to_string()).or_insert_with(|| toml::Value::Table(toml::Table::new()));
        cur = entry.as_table_mut().ok_or_else(|| bad(&format!("`{p}` is not a table")))?;
    }
    cur.insert(parts[parts.len() - 1].to_string(), value);
    Ok(())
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
        assert!(apply_override(&mut t, "time..end=1").is_err());
    }
}
