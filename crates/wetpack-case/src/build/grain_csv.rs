//! Grain CSV files: a header line naming the columns `x,y,z,radius` (in any order, more columns
//! allowed), then one grain per line, SI units. An optional `theta` column gives each grain its
//! own contact angle (degrees through phase 1, in [5, 175]; an empty field takes
//! `wetting.grains`).

use std::path::Path;
use wetpack_dem::vec3::V3;

/// Read `(centre, radius)` rows; the error message names the line and column.
pub fn read_grain_csv(path: &Path) -> Result<Vec<(V3, f64)>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    parse_grain_csv(&text)
}

/// Parse grain CSV text.
pub fn parse_grain_csv(text: &str) -> Result<Vec<(V3, f64)>, String> {
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let (_, header) = lines.next().ok_or("the file is empty; expected a header line x,y,z,radius")?;
    let cols: Vec<String> = header.split(',').map(|c| c.trim().to_lowercase()).collect();
    let find = |name: &str| cols.iter().position(|c| c == name).ok_or(format!("the header lacks a `{name}` column"));
    let idx = [find("x")?, find("y")?, find("z")?, find("radius")?];
    let mut out = Vec::new();
    for (n, line) in lines {
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let mut v = [0.0f64; 4];
        for (k, &c) in idx.iter().enumerate() {
            let s = fields.get(c).ok_or(format!("line {}: missing column {}", n + 1, cols[c]))?;
            v[k] = s.parse().map_err(|_| format!("line {}: `{s}` in column {} is not a number", n + 1, cols[c]))?;
        }
        if !(v[3] > 0.0) || v.iter().any(|x| !x.is_finite()) {
            return Err(format!("line {}: radius must be > 0 and all values finite", n + 1));
        }
        out.push(([v[0], v[1], v[2]], v[3]));
    }
    Ok(out)
}

/// The `theta` column of grain CSV text, one entry per grain (None where the field is empty),
/// or None when there is no such column.
pub fn parse_grain_angles(text: &str) -> Result<Option<Vec<Option<f64>>>, String> {
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let Some((_, header)) = lines.next() else { return Ok(None) };
    let Some(col) = header.split(',').position(|c| c.trim().eq_ignore_ascii_case("theta")) else { return Ok(None) };
    let mut out = Vec::new();
    for (n, line) in lines {
        let field = line.split(',').nth(col).map(str::trim).unwrap_or("");
        if field.is_empty() {
            out.push(None);
            continue;
        }
        let v: f64 = field.parse().map_err(|_| format!("line {}: `{field}` in column theta is not a number", n + 1))?;
        if !(5.0..=175.0).contains(&v) {
            return Err(format!(
                "line {}: theta {v} is outside [5, 175] (contact angles are degrees through phase 1)",
                n + 1
            ));
        }
        out.push(Some(v));
    }
    Ok(Some(out))
}

/// The `theta` column of a grain CSV file (see [`parse_grain_angles`]).
pub fn read_grain_angles(path: &Path) -> Result<Option<Vec<Option<f64>>>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    parse_grain_angles(&text)
}

/// Grain rows as CSV text (the format [`parse_grain_csv`] reads).
pub fn grain_csv_text(grains: &[(V3, f64)]) -> String {
    let mut s = String::from("x,y,z,radius\n");
    for (x, r) in grains {
        s.push_str(&format!("{:.17e},{:.17e},{:.17e},{:.17e}\n", x[0], x[1], x[2], r));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_errors() {
        let g = vec![([0.1, 0.2, 0.3], 0.01), ([1.0, -2.0, 3.5], 0.002)];
        assert_eq!(parse_grain_csv(&grain_csv_text(&g)).unwrap(), g);
        assert!(parse_grain_csv("x,y,radius\n1,2,3\n").unwrap_err().contains("`z`"));
        assert!(parse_grain_csv("x,y,z,radius\n1,2,a,3\n").unwrap_err().contains("line 2"));
    }

    #[test]
    fn angles_column_is_optional_and_checked() {
        assert_eq!(parse_grain_angles("x,y,z,radius\n1,2,3,4\n").unwrap(), None);
        let t = "x,y,z,radius,theta\n1,2,3,4,30\n1,2,3,4,\n1,2,3,4,150\n";
        assert_eq!(parse_grain_angles(t).unwrap(), Some(vec![Some(30.0), None, Some(150.0)]));
        let e = parse_grain_angles("x,y,z,radius,theta\n1,2,3,4,190\n").unwrap_err();
        assert!(e.contains("line 2") && e.contains("190") && e.contains("[5, 175]"), "{e}");
        assert!(parse_grain_angles("theta,x,y,z,radius\nwet,1,2,3,4\n").unwrap_err().contains("`wet`"));
    }
}
