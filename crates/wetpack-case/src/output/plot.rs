//! PNG line plots: a series.csv column against time, or several labelled curves in one figure
//! (the study report).

use super::font::ensure_font;
use plotters::prelude::*;
use std::path::Path;

/// One labelled curve.
pub struct Curve<'a> {
    /// Legend label (empty: no legend entry).
    pub label: &'a str,
    /// Points (x, y); non-finite ones are dropped.
    pub points: Vec<(f64, f64)>,
}

/// A figure's title and axis labels (with units).
pub struct Labels<'a> {
    /// Title above the plot.
    pub title: &'a str,
    /// x axis, e.g. "time (s)".
    pub x: &'a str,
    /// y axis, e.g. "injection pressure (Pa)".
    pub y: &'a str,
}

const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
];

/// Human label with units of a series.csv column (the raw name for a column not listed).
pub fn column_label(name: &str) -> String {
    let label = match name {
        "time" => "time (s)",
        "dt" => "time step (s)",
        "injection_pressure" => "injection pressure (Pa)",
        "mean_drag" => "mean fluid force on a grain (N)",
        "mean_particle_speed" => "mean grain speed (m/s)",
        "mean_normal_contact_force" => "mean normal contact force (N)",
        "mean_dislocation" => "mean grain displacement (m)",
        "max_dislocation" => "largest grain displacement (m)",
        "invading_volume" => "invading volume (m3)",
        "volume_error" => "relative volume error",
        "volume_relocated" => "water taken back away from the grains (relative)",
        "phase1_outflow" => "water out through the outlets (m3)",
        "kinetic_energy" => "grain kinetic energy (J)",
        "contacts" => "grain contacts",
        "max_speed" => "largest fluid speed (m/s)",
        "max_divergence" => "largest divergence (1/s)",
        "pressure_iterations" => "pressure iterations per step",
        "viscous_iterations" => "viscous iterations per step",
        "max_cfl" => "largest CFL number",
        "grains_lost" => "grains outside the domain",
        other => other,
    };
    label.to_string()
}

/// A number as a person writes it (axis ticks, times in titles): plain to three decimals where
/// that reads well (0.25, 12.5, 60), else in exponent form with three significant figures at
/// most (3.9e-3, 1e4, 2.55e5).
pub fn plain_number(v: f64) -> String {
    let a = v.abs();
    let trim = |s: &str| s.trim_end_matches('0').trim_end_matches('.').to_string();
    if v == 0.0 {
        "0".into()
    } else if (1e-2..1e4).contains(&a) {
        trim(&format!("{v:.3}"))
    } else {
        let s = format!("{v:.2e}");
        match s.split_once('e') {
            Some((mantissa, exponent)) => format!("{}e{exponent}", trim(mantissa)),
            None => s,
        }
    }
}

/// How the y axis maps values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scale {
    /// Evenly spaced values.
    Linear,
    /// Evenly spaced decades; values at or below zero are not drawn (a curve breaks there).
    Log,
}

impl Scale {
    /// The scale that shows every curve: logarithmic when the largest `|y|` of all is more
    /// than `LOG_SPAN` times the median `|y|` of some curve (a curve would lie flat along the
    /// axis on a linear one), linear otherwise.
    pub fn for_curves(curves: &[Curve]) -> Scale {
        const LOG_SPAN: f64 = 100.0;
        let mut top = 0.0f64;
        let mut lowest_median = f64::MAX;
        for c in curves {
            let mut a: Vec<f64> = c.points.iter().map(|p| p.1.abs()).filter(|v| v.is_finite()).collect();
            if a.is_empty() {
                continue;
            }
            a.sort_by(f64::total_cmp);
            top = top.max(a[a.len() - 1]);
            lowest_median = lowest_median.min(a[a.len() / 2]);
        }
        if top > 0.0 && top > LOG_SPAN * lowest_median {
            Scale::Log
        } else {
            Scale::Linear
        }
    }
}

/// Draw `curves` into `path` on a linear y axis; false (no file) when no curve holds a
/// finite point.
pub fn write_curves(path: &Path, labels: &Labels, curves: &[Curve]) -> Result<bool, String> {
    write_curves_scaled(path, labels, curves, Scale::Linear)
}

/// Draw `curves` into `path` with the y axis on `scale`; false (no file) when no curve holds
/// a point that the scale can show.
pub fn write_curves_scaled(path: &Path, labels: &Labels, curves: &[Curve], scale: Scale) -> Result<bool, String> {
    ensure_font();
    let shown = |p: &(f64, f64)| p.0.is_finite() && p.1.is_finite() && (scale == Scale::Linear || p.1 > 0.0);
    let all: Vec<(f64, f64)> = curves.iter().flat_map(|c| c.points.iter().filter(|p| shown(p)).copied()).collect();
    if all.is_empty() {
        return Ok(false);
    }
    let (t0, t1) = all.iter().fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.0), b.max(p.0)));
    let (v0, v1) = all.iter().fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.1), b.max(p.1)));
    let (t0, t1) = if t1 > t0 { (t0, t1) } else { (t0 - 0.5, t0 + 0.5) };
    let err = |e: &dyn std::fmt::Display| format!("cannot plot {}: {e}", path.display());
    let tmp = super::partial_path(path);
    let root = BitMapBackend::new(&tmp, (800, 500)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let mut builder = ChartBuilder::on(&root);
    builder.caption(labels.title, ("sans-serif", 22)).margin(12).x_label_area_size(40).y_label_area_size(80);
    // Each curve as runs of points the scale shows: a value it cannot show breaks the line.
    let runs = |c: &Curve| -> Vec<Vec<(f64, f64)>> {
        let mut out = vec![Vec::new()];
        for p in &c.points {
            if shown(p) {
                out.last_mut().expect("a run").push(*p);
            } else if !out.last().expect("a run").is_empty() {
                out.push(Vec::new());
            }
        }
        out.retain(|r| !r.is_empty());
        out
    };
    match scale {
        Scale::Linear => {
            let pad = if v1 > v0 { 0.05 * (v1 - v0) } else { 0.5 * v0.abs().max(1e-30) };
            let chart = builder.build_cartesian_2d(t0..t1, (v0 - pad)..(v1 + pad)).map_err(|e| err(&e))?;
            draw(chart, labels, curves, runs).map_err(|e| err(&e))?;
        }
        Scale::Log => {
            let (lo, hi) = if v1 > v0 { (v0 / 1.2, v1 * 1.2) } else { (v0 / 2.0, v0 * 2.0) };
            let chart = builder.build_cartesian_2d(t0..t1, (lo..hi).log_scale()).map_err(|e| err(&e))?;
            draw(chart, labels, curves, runs).map_err(|e| err(&e))?;
        }
    }
    root.present().map_err(|e| err(&e))?;
    drop(root);
    std::fs::rename(&tmp, path).map_err(|e| err(&e))?;
    Ok(true)
}

/// Mesh, curves and legend of one figure on a y axis of either scale.
fn draw<'a, Y>(
    mut chart: ChartContext<'a, BitMapBackend<'a>, Cartesian2d<plotters::coord::types::RangedCoordf64, Y>>,
    labels: &Labels,
    curves: &[Curve],
    runs: impl Fn(&Curve) -> Vec<Vec<(f64, f64)>>,
) -> Result<(), String>
where
    Y: Ranged<ValueType = f64> + plotters::coord::ranged1d::ValueFormatter<f64>,
{
    let e = |e: &dyn std::fmt::Display| e.to_string();
    chart
        .configure_mesh()
        .x_desc(labels.x)
        .y_desc(labels.y)
        .x_label_formatter(&|v| plain_number(*v))
        .y_label_formatter(&|v| plain_number(*v))
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(|x| e(&x))?;
    let mut legend = false;
    for (k, c) in curves.iter().enumerate() {
        let colour = PALETTE[k % PALETTE.len()];
        for (j, run) in runs(c).into_iter().enumerate() {
            let series = chart.draw_series(LineSeries::new(run, colour.stroke_width(2))).map_err(|x| e(&x))?;
            if j == 0 && !c.label.is_empty() {
                legend = true;
                series.label(c.label).legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], colour));
            }
        }
    }
    if legend {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 13))
            .draw()
            .map_err(|x| e(&x))?;
    }
    Ok(())
}

/// Plot column `col` (named `name`) of `rows` against column 0 (time); rows with an empty cell
/// are skipped. Returns `Ok(false)` when the column holds no values.
pub fn write_series_plot(path: &Path, name: &str, rows: &[Vec<Option<f64>>], col: usize) -> Result<bool, String> {
    let points = rows.iter().filter_map(|r| Some((r[0]?, r[col]?))).collect();
    let y = column_label(name);
    let labels = Labels { title: &y, x: "time (s)", y: &y };
    write_curves(path, &labels, &[Curve { label: "", points }])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn curve(points: &[(f64, f64)]) -> Curve<'static> {
        Curve { label: "c", points: points.to_vec() }
    }

    #[test]
    fn numbers_read_as_a_person_writes_them() {
        let cases = [
            (0.0, "0"),
            (0.25, "0.25"),
            (60.0, "60"),
            (12.5, "12.5"),
            (1000.0, "1000"),
            (1e4, "1e4"),
            (2.55e5, "2.55e5"),
            (-1.5e4, "-1.5e4"),
            (3.9e-3, "3.9e-3"),
            (1e-5, "1e-5"),
        ];
        for (v, text) in cases {
            assert_eq!(plain_number(v), text, "{v}");
        }
    }

    #[test]
    fn a_curve_a_thousand_times_below_another_gets_a_log_axis() {
        let start = curve(&[(0.0, 0.0), (1.0, 50.0), (2.0, 45.0), (3.0, 48.0)]);
        let jam = curve(&[(0.0, 0.0), (1.0, 40.0), (2.0, 2e4), (3.0, 1e5)]);
        assert_eq!(Scale::for_curves(&[start, jam]), Scale::Log);
        let fixed = curve(&[(0.0, 0.0), (1.0, 800.0), (2.0, 700.0)]);
        let mobile = curve(&[(0.0, 0.0), (1.0, 650.0), (2.0, 600.0)]);
        assert_eq!(Scale::for_curves(&[fixed, mobile]), Scale::Linear);
    }

    #[test]
    fn a_log_axis_leaves_out_what_it_cannot_show() {
        let dir = tempfile::tempdir().unwrap();
        let labels = Labels { title: "p", x: "time (s)", y: "p (Pa)" };
        let path = dir.path().join("p.png");
        let ringing = curve(&[(0.0, 0.0), (0.1, 300.0), (0.2, -80.0), (0.3, 50.0), (1.0, 1e5)]);
        assert!(write_curves_scaled(&path, &labels, &[ringing], Scale::Log).unwrap());
        assert!(path.exists());
        let none = curve(&[(0.0, 0.0), (0.1, -1.0)]);
        assert!(!write_curves_scaled(&dir.path().join("q.png"), &labels, &[none], Scale::Log).unwrap());
    }
}
