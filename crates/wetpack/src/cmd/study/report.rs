//! The study report: report.md with the final metrics of every case, the trends the reference
//! paper reports checked against these runs, the pressure scale, and the figures.

use super::CaseState;
use anyhow::Context;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use wetpack_case::output::plot::{column_label, plain_number, write_curves, write_curves_scaled, Curve, Labels, Scale};
use wetpack_case::output::series::read_series;
use wetpack_case::study::Study;

/// The share of the shortest run, from its start, that the pressure's start figure shows.
const START_SHARE: f64 = 0.2;

/// Series columns drawn against time, one figure per value of the first axis.
const METRICS: &[&str] = &[
    "injection_pressure",
    "mean_drag",
    "mean_particle_speed",
    "mean_normal_contact_force",
    "mean_dislocation",
    "invading_volume",
];

/// What one finished case gave.
struct Result {
    summary: serde_json::Value,
    header: Vec<String>,
    rows: Vec<Vec<Option<f64>>>,
}

impl Result {
    fn column(&self, name: &str) -> Vec<(f64, f64)> {
        let Some(c) = self.header.iter().position(|h| h == name) else { return vec![] };
        self.rows.iter().filter_map(|r| Some((r[0]?, r[c]?))).collect()
    }
    fn number(&self, key: &str) -> Option<f64> {
        self.summary[key].as_f64()
    }
    fn last(&self, name: &str) -> Option<f64> {
        self.column(name).last().map(|p| p.1)
    }
}

/// A case's results: its summary.json and series.csv (a run that stopped on a fault writes its
/// summary too, with the fault in it). For a run that has not finished, or that faulted
/// without a summary (before runs wrote one at a fault), its series so far, with `end_time`
/// the fault's time or the series' last and `final_values` the series' last row (the metrics
/// computed at the end are then missing).
fn load(dir: &Path) -> Option<Result> {
    let read_json = |name: &str| -> Option<serde_json::Value> {
        serde_json::from_str(&std::fs::read_to_string(dir.join(name)).ok()?).ok()
    };
    let (header, rows) = read_series(&dir.join("series.csv")).ok()?;
    let summary = match read_json("summary.json") {
        Some(s) => s,
        None => {
            // Stopped on a fault, or not finished yet: what the series holds so far.
            let last = rows.last()?;
            let finals: serde_json::Map<String, serde_json::Value> = header
                .iter()
                .zip(last)
                .filter_map(|(h, v)| Some((h.clone(), serde_json::Value::from((*v)?))))
                .collect();
            match read_json("fault.json") {
                Some(fault) => serde_json::json!({ "end_time": fault["time"], "final_values": finals, "fault": fault }),
                None => serde_json::json!({ "end_time": last.first().copied().flatten(), "final_values": finals }),
            }
        }
    };
    Some(Result { summary, header, rows })
}

/// A measured value as a person writes it: three significant figures below 100 (42.7,
/// 0.0312), whole numbers from 100 (1623), exponent form outside 0.01..100 000 (1.42e5).
pub fn sig3(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || !x.is_finite() {
        format!("{x}")
    } else if (1e-2..1e5).contains(&a) {
        let decimals = (2 - a.log10().floor() as i32).max(0) as usize;
        format!("{x:.decimals$}")
    } else {
        format!("{x:.2e}")
    }
}

/// `value` as part of a file name: letters, digits, `-` and `.` kept, every run of other
/// characters one `_` (`[100, 100, 1]` gives `100_100_1`).
fn file_part(value: &str) -> String {
    let mut out = String::new();
    for ch in value.chars() {
        if ch.is_ascii_alphanumeric() || ch == '-' || ch == '.' {
            out.push(ch);
        } else if !out.is_empty() && !out.ends_with('_') {
            out.push('_');
        }
    }
    out.trim_end_matches('_').to_string()
}

fn cell(v: Option<f64>) -> String {
    v.map_or_else(|| "-".into(), sig3)
}

/// Write the report folder; the path of report.md.
pub fn write_report(study: &Study, out: &Path, state: &[CaseState]) -> anyhow::Result<PathBuf> {
    let dir = out.join("report");
    std::fs::create_dir_all(dir.join("figures")).with_context(|| format!("cannot create {}", dir.display()))?;
    std::fs::create_dir_all(dir.join("images"))?;
    let results: Vec<Option<Result>> = study.cases.iter().map(|c| load(&out.join("cases").join(&c.name))).collect();
    let mut md = String::new();
    let _ = writeln!(md, "# Study report: {}\n", study.case.display());
    let _ = writeln!(
        md,
        "Preset `{}`{}. {} cases.\n",
        study.preset,
        if study.about.is_empty() { String::new() } else { format!(": {}", study.about) },
        study.cases.len()
    );

    // Final metrics.
    let _ = writeln!(md, "## Final metrics\n");
    let mut head = study.axes.clone();
    head.extend(
        [
            "breakthrough (s)",
            "end (s)",
            "injection pressure at the end (Pa)",
            "largest injection pressure (Pa)",
            "fracture (%)",
            "displaced (%)",
            "displacement efficiency",
            "fractal dimension",
            "finger width (mm)",
            "mean drag (N)",
            "wall (s)",
            "state",
        ]
        .map(str::to_string),
    );
    let _ = writeln!(md, "| {} |", head.join(" | "));
    let _ = writeln!(md, "|{}", "---|".repeat(head.len()));
    for ((c, r), s) in study.cases.iter().zip(&results).zip(state) {
        let mut row = c.values.clone();
        match r {
            Some(r) => {
                let p_max = r.column("injection_pressure").iter().map(|p| p.1).fold(f64::NAN, f64::max);
                row.extend([
                    cell(r.number("breakthrough_time")),
                    cell(r.number("end_time")),
                    cell(r.last("injection_pressure")),
                    cell(Some(p_max).filter(|v| v.is_finite())),
                    cell(r.number("fracture_percent")),
                    cell(r.number("displaced_percent")),
                    cell(r.number("displacement_efficiency")),
                    cell(r.number("fractal_dimension")),
                    cell(r.number("finger_width").map(|w| 1e3 * w)),
                    cell(r.last("mean_drag")),
                    cell(r.number("wall_seconds")),
                ]);
            }
            None => row.extend(std::iter::repeat_n("-".to_string(), 11)),
        }
        row.push(match s {
            CaseState::Done => "finished".into(),
            CaseState::Pending if r.is_some() => "not finished (the same command goes on)".into(),
            CaseState::Pending => "not run".into(),
            CaseState::Failed(why) => format!("failed ({})", why.replace('|', "/")),
        });
        let _ = writeln!(md, "| {} |", row.join(" | "));
    }

    // Figures: per value of the first axis, one curve per combination of the others.
    let groups = group_by_first_axis(study);
    let _ = writeln!(md, "\n## Against time\n");
    for metric in METRICS {
        let label = column_label(metric);
        let _ = writeln!(md, "### {label}\n");
        for (value, members) in &groups {
            let curves: Vec<Curve> = members
                .iter()
                .filter_map(|&i| {
                    results[i].as_ref().map(|r| Curve { label: &study.cases[i].name, points: r.column(metric) })
                })
                .collect();
            let axis = study.axes.first().map(String::as_str).unwrap_or("case");
            let stem = format!("figures/{metric}_{}", file_part(value));
            figure(&dir, &mut md, &format!("{label}, {axis} = {value}"), &label, &format!("{stem}.png"), &curves)?;
            // The pressure's start on its own: a jam's pressure later can be a thousand times
            // the start's, where fixed and mobile packs differ (the paper's Fig. 4).
            if *metric == "injection_pressure" {
                let end = curves.iter().filter_map(|c| c.points.last().map(|p| p.0)).fold(f64::MAX, f64::min);
                if end < f64::MAX && end > 0.0 {
                    let window = round_down_1_2_5(START_SHARE * end);
                    let start: Vec<Curve> = curves
                        .iter()
                        .map(|c| Curve {
                            label: c.label,
                            points: c.points.iter().copied().filter(|p| p.0 <= window).collect(),
                        })
                        .collect();
                    let title = format!("{label}, first {} s, {axis} = {value}", plain_number(window));
                    figure(&dir, &mut md, &title, &label, &format!("{stem}_start.png"), &start)?;
                }
            }
        }
    }

    // Final values against the first axis (numeric values only).
    let _ = writeln!(md, "## Against {}\n", study.axes.first().map(String::as_str).unwrap_or("the case"));
    let others = other_combinations(study);
    for (key, label) in [
        ("fracture_percent", "fracture (%)"),
        ("breakthrough_time", "breakthrough time (s)"),
        ("displaced_percent", "grains displaced by more than a radius (%)"),
        ("displacement_efficiency", "displacement efficiency"),
        ("fractal_dimension", "fractal dimension"),
    ] {
        let curves: Vec<Curve> = others
            .iter()
            .map(|(name, members)| Curve {
                label: name,
                points: members
                    .iter()
                    .filter_map(|&i| {
                        let x: f64 = study.cases[i].values.first()?.parse().ok()?;
                        Some((x, results[i].as_ref()?.number(key)?))
                    })
                    .collect(),
            })
            .collect();
        let file = format!("figures/{key}.png");
        let axis = study.axes.first().cloned().unwrap_or_default();
        let labels = Labels { title: label, x: &axis, y: label };
        if write_curves(&dir.join(&file), &labels, &curves).map_err(anyhow::Error::msg)? {
            let _ = writeln!(md, "![{label}]({file})\n");
        }
    }

    // Image grid: the last volume-fraction image of every case.
    let _ = writeln!(md, "## Final volume fraction of the invading fluid\n");
    let names: Vec<&String> = others.iter().map(|o| &o.0).collect();
    let _ = writeln!(
        md,
        "| {} | {} |",
        study.axes.first().map(String::as_str).unwrap_or(""),
        names.iter().map(|s| s.as_str()).collect::<Vec<_>>().join(" | ")
    );
    let _ = writeln!(md, "|---|{}", "---|".repeat(names.len()));
    for (value, members) in &groups {
        let mut row = vec![value.clone()];
        for &i in members {
            let c = &study.cases[i];
            row.push(match last_image(&out.join("cases").join(&c.name)) {
                Some(img) => {
                    let to = format!("images/{}.png", c.name);
                    std::fs::copy(&img, dir.join(&to)).with_context(|| format!("cannot copy {}", img.display()))?;
                    format!("![{}]({to})", c.name)
                }
                None => "-".into(),
            });
        }
        let _ = writeln!(md, "| {} |", row.join(" | "));
    }

    let outcomes: Vec<super::trends::Outcome> =
        results.iter().map(|r| r.as_ref().map(|r| (r.summary.clone(), r.column("injection_pressure")))).collect();
    let _ = writeln!(md, "\n{}", super::report_trends(study, &outcomes));
    md.push_str(&super::trends::pressure_scale(study, &outcomes));
    let path = dir.join("report.md");
    wetpack_case::output::write_atomic(&path, md.as_bytes())
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(path)
}

/// The last volume-fraction image of a case folder.
fn last_image(dir: &Path) -> Option<PathBuf> {
    let mut imgs: Vec<PathBuf> = std::fs::read_dir(dir.join("images"))
        .ok()?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.file_name().is_some_and(|n| n.to_string_lossy().starts_with("volume_fraction_")))
        .collect();
    imgs.sort();
    imgs.pop()
}

/// Cases grouped by the value of the first axis, in order.
fn group_by_first_axis(study: &Study) -> Vec<(String, Vec<usize>)> {
    let mut groups: Vec<(String, Vec<usize>)> = Vec::new();
    for (i, c) in study.cases.iter().enumerate() {
        let v = c.values.first().cloned().unwrap_or_else(|| c.name.clone());
        match groups.iter_mut().find(|g| g.0 == v) {
            Some(g) => g.1.push(i),
            None => groups.push((v, vec![i])),
        }
    }
    groups
}

/// Cases grouped by the values of every axis but the first, in order.
pub fn other_combinations(study: &Study) -> Vec<(String, Vec<usize>)> {
    let mut groups: Vec<(String, Vec<usize>)> = Vec::new();
    for (i, c) in study.cases.iter().enumerate() {
        let rest: Vec<String> = study.axes.iter().zip(&c.values).skip(1).map(|(a, v)| format!("{a} {v}")).collect();
        let key = if rest.is_empty() { "all".to_string() } else { rest.join(", ") };
        match groups.iter_mut().find(|g| g.0 == key) {
            Some(g) => g.1.push(i),
            None => groups.push((key, vec![i])),
        }
    }
    groups
}

/// One figure of curves against time, on the y scale that shows them all
/// ([`Scale::for_curves`]), embedded in `md` when it holds a point.
fn figure(dir: &Path, md: &mut String, title: &str, y: &str, file: &str, curves: &[Curve]) -> anyhow::Result<()> {
    let scale = Scale::for_curves(curves);
    let title = if scale == Scale::Log { format!("{title} (log axis)") } else { title.to_string() };
    let labels = Labels { title: &title, x: "time (s)", y };
    if write_curves_scaled(&dir.join(file), &labels, curves, scale).map_err(anyhow::Error::msg)? {
        let _ = writeln!(md, "![{title}]({file})\n");
    }
    Ok(())
}

/// The largest of 1, 2 and 5 times a power of ten not above `x > 0` (2.4 gives 2).
fn round_down_1_2_5(x: f64) -> f64 {
    let decade = 10f64.powf(x.log10().floor());
    [5.0, 2.0, 1.0].into_iter().map(|m| m * decade).find(|v| *v <= x * (1.0 + 1e-12)).unwrap_or(decade)
}

#[cfg(test)]
mod tests {
    use super::{file_part, round_down_1_2_5};

    #[test]
    fn axis_values_make_plain_file_names() {
        for (value, want) in [
            ("[100, 100, 1]", "100_100_1"),
            ("120", "120"),
            ("mobile, plate friction 0.1", "mobile_plate_friction_0.1"),
            ("a/b", "a_b"),
        ] {
            assert_eq!(file_part(value), want);
        }
    }

    #[test]
    fn windows_round_down_to_one_two_or_five() {
        for (x, want) in [(2.399, 2.0), (0.7, 0.5), (19.9, 10.0), (5.0, 5.0), (0.0123, 0.01)] {
            assert!((round_down_1_2_5(x) - want).abs() < 1e-12 * want, "{x} gave {}", round_down_1_2_5(x));
        }
    }
}
