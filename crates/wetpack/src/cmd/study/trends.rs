//! The report's statements on the trends the reference paper reports, and the pressure scale:
//! each one computed from the runs, with the numbers, whatever they show.

use super::report::{other_combinations, sig3};
use std::fmt::Write as _;
use wetpack_case::study::Study;

/// What the report needs of one finished case: summary.json and its injection pressure series.
pub type Outcome = Option<(serde_json::Value, Vec<(f64, f64)>)>;

fn final_value(o: &Outcome, key: &str) -> Option<f64> {
    let (s, _) = o.as_ref()?;
    s[key].as_f64().or_else(|| s["final_values"][key].as_f64())
}

/// "yes" when `v` rises strictly along the axis, "no change" when it is constant, "largest at
/// the highest value" when only the end is the largest, "no" otherwise.
fn rises(v: &[(f64, f64)]) -> &'static str {
    if v.len() < 2 {
        return "too few values";
    }
    if v.iter().all(|p| p.1 == v[0].1) {
        return "no change";
    }
    if v.windows(2).all(|w| w[1].1 > w[0].1) {
        "yes"
    } else if v.iter().all(|p| p.1 <= v[v.len() - 1].1) {
        "largest at the highest value, not monotone"
    } else {
        "no"
    }
}

fn list(v: &[(f64, f64)]) -> String {
    v.iter().map(|(x, y)| format!("{x}: {}", sig3(*y))).collect::<Vec<_>>().join(", ")
}

/// The trends section of report.md.
pub fn report_trends(study: &Study, outcomes: &[Outcome]) -> String {
    let mut md = String::new();
    let axis = study.axes.first().cloned().unwrap_or_default();
    let _ = writeln!(md, "## Trends the reference paper reports, in these runs\n");
    let _ = writeln!(md, "Each line is computed from the runs above; nothing is scaled or fitted.\n");
    let numeric = |i: usize| study.cases[i].values.first().and_then(|v| v.parse::<f64>().ok());
    for (combo, members) in other_combinations(study) {
        for (key, what) in [
            ("fracture_percent", "fracture"),
            ("mean_drag", "mean drag at the end"),
            ("mean_particle_speed", "mean grain speed at the end"),
            ("mean_normal_contact_force", "mean contact force at the end"),
        ] {
            let v: Vec<(f64, f64)> =
                members.iter().filter_map(|&i| Some((numeric(i)?, final_value(&outcomes[i], key)?))).collect();
            if v.is_empty() {
                continue;
            }
            let _ = writeln!(md, "- {combo}: {what} rises with {axis}: **{}** ({})", rises(&v), list(&v));
        }
    }
    // Mobile against fixed at the start.
    if let Some(k) = study.cases.first().and_then(|c| {
        (0..c.values.len()).find(|&k| {
            let vals: Vec<&str> = study.cases.iter().map(|c| c.values[k].as_str()).collect();
            vals.contains(&"fixed") && vals.contains(&"mobile")
        })
    }) {
        let _ = writeln!(md, "\nInjection pressure of mobile against fixed packs at the first row of series.csv after the start (the paper: 10 to 25 % below):\n");
        for (i, c) in study.cases.iter().enumerate() {
            if c.values[k] != "mobile" {
                continue;
            }
            let twin = study.cases.iter().position(|d| {
                d.values.iter().enumerate().all(|(a, v)| if a == k { v == "fixed" } else { *v == c.values[a] })
            });
            let first = |o: &Outcome| o.as_ref().and_then(|(_, p)| p.iter().find(|q| q.0 > 0.0).copied());
            if let (Some((t, m)), Some((_, f))) = (first(&outcomes[i]), twin.and_then(|j| first(&outcomes[j]))) {
                let _ = writeln!(
                    md,
                    "- {} at {} s: mobile {} Pa, fixed {} Pa: mobile {:.1} % {}",
                    c.name,
                    sig3(t),
                    sig3(m),
                    sig3(f),
                    100.0 * (1.0 - m / f).abs(),
                    if m < f { "below" } else { "above" }
                );
            }
        }
    }
    // Jamming: does the pressure rise again after its lowest value past the start?
    let _ = writeln!(md, "\nPressure rising again late in the run (the paper: as the pack jams at the rim):\n");
    for (c, o) in study.cases.iter().zip(outcomes) {
        let Some((_, p)) = o else { continue };
        let later: Vec<&(f64, f64)> = p.iter().filter(|q| q.0 > 0.0).collect();
        let Some(low) = later.iter().min_by(|a, b| a.1.total_cmp(&b.1)) else { continue };
        let last = later.last().map(|q| q.1).unwrap_or(low.1);
        let scale = low.1.abs().max(last.abs());
        let up = if scale > 0.0 { (last - low.1) / scale } else { 0.0 };
        let _ = writeln!(
            md,
            "- {}: lowest {} Pa at {} s, last {} Pa: {}",
            c.name,
            sig3(low.1),
            sig3(low.0),
            sig3(last),
            if up > 0.1 {
                format!("rises again by {:.0} % of the larger of the two", 100.0 * up)
            } else {
                "no rise of more than 10 %".into()
            }
        );
    }
    md
}

/// The pressure scale of each case next to what it measured: the radial Hele-Shaw pressure
/// drop of the defending fluid from the inlet to the rim, `6 mu Q ln(R / r0) / (pi b^3)`, and
/// the meniscus jump across the gap, `-2 sigma cos(theta) / b` (through phase 1).
pub fn pressure_scale(study: &Study, outcomes: &[Outcome]) -> String {
    let mut md = String::new();
    let _ = writeln!(md, "\n## Pressure scale\n");
    let _ = writeln!(
        md,
        "The single-phase radial Hele-Shaw drop of the oil, `6 mu Q ln(R/r0) / (pi b^3)`, and the meniscus jump across the gap, `-2 sigma cos(theta) / b`, against the injection pressure measured at the first row of series.csv after the start and the largest one:\n"
    );
    let _ = writeln!(md, "| case | Hele-Shaw (Pa) | meniscus (Pa) | sum (Pa) | first (Pa) | largest (Pa) |");
    let _ = writeln!(md, "|---|---|---|---|---|---|");
    for (c, o) in study.cases.iter().zip(outcomes) {
        let Ok(loaded) = wetpack_case::load_case(&study.case, &c.set) else { continue };
        let case = &loaded.case;
        let (Some(f), Some(cyl), Some(inlet)) = (&case.fluids, &case.domain.cylinder, case.inlet.first()) else {
            let _ = writeln!(md, "| {} | (no cylinder with an inlet: no radial estimate) | | | | |", c.name);
            continue;
        };
        let b = case.domain.averaged_gap().unwrap_or(case.domain.size[2]);
        let r0 = if inlet.radius > 0.0 { inlet.radius } else { 0.5 * inlet.size[0].max(inlet.size[1]) };
        let q: f64 = case.inlet.iter().map(|i| i.flow_rate).sum();
        let hele_shaw = 6.0 * f.defending.viscosity * q * (cyl.radius / r0).ln() / (std::f64::consts::PI * b.powi(3));
        let meniscus = -2.0 * f.surface_tension * case.wetting.walls.to_radians().cos() / b;
        // cos(90 degrees) in floating point is 6e-17, not 0.
        let meniscus = if meniscus.abs() < 1e-9 * f.surface_tension / b { 0.0 } else { meniscus };
        let p = o.as_ref().map(|(_, p)| p.as_slice()).unwrap_or(&[]);
        let first = p.iter().find(|q| q.0 > 0.0).map(|q| sig3(q.1)).unwrap_or_else(|| "-".into());
        let largest = p.iter().map(|q| q.1).fold(f64::NAN, f64::max);
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {first} | {} |",
            c.name,
            sig3(hele_shaw),
            sig3(meniscus),
            sig3(hele_shaw + meniscus),
            if largest.is_finite() { sig3(largest) } else { "-".into() }
        );
    }
    let _ = writeln!(
        md,
        "\nThe grains narrow the oil's path (throats of about a cell at the quick preset), which raises the pressure above the open cell's; the numbers are what the runs give, not scaled to the paper's Fig. 4."
    );
    md
}
