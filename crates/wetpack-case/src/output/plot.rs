//! PNG line plots of series.csv columns against time.

use super::font::ensure_font;
use plotters::prelude::*;
use std::path::Path;

/// Plot column `col` of `rows` against column 0 (time); rows with an empty cell are skipped.
/// Returns `Ok(false)` when the column holds no values.
pub fn write_series_plot(path: &Path, name: &str, rows: &[Vec<Option<f64>>], col: usize) -> Result<bool, String> {
    ensure_font();
    let pts: Vec<(f64, f64)> =
        rows.iter().filter_map(|r| Some((r[0]?, r[col]?))).filter(|(t, v)| t.is_finite() && v.is_finite()).collect();
    if pts.is_empty() {
        return Ok(false);
    }
    let (t0, t1) = pts.iter().fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.0), b.max(p.0)));
    let (v0, v1) = pts.iter().fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.1), b.max(p.1)));
    let (t0, t1) = if t1 > t0 { (t0, t1) } else { (t0 - 0.5, t0 + 0.5) };
    let pad = if v1 > v0 { 0.05 * (v1 - v0) } else { 0.5 * v0.abs().max(1e-30) };
    let err = |e: &dyn std::fmt::Display| format!("cannot plot {}: {e}", path.display());
    let tmp = super::partial_path(path);
    let root = BitMapBackend::new(&tmp, (800, 500)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(name, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(90)
        .build_cartesian_2d(t0..t1, (v0 - pad)..(v1 + pad))
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc("time (s)")
        .y_desc(name)
        .y_label_formatter(&|v| format!("{v:.3e}"))
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(|e| err(&e))?;
    chart.draw_series(LineSeries::new(pts, &BLUE)).map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))?;
    drop(chart);
    drop(root);
    std::fs::rename(&tmp, path).map_err(|e| err(&e))?;
    Ok(true)
}
