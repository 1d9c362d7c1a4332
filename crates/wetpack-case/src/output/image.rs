//! PNG views of a cell field (from the top or the side, `output.view`) with a colour bar.

use super::font::ensure_font;
use crate::schema::View;
use plotters::prelude::*;
use std::path::Path;

/// Where a column holds no fluid (masked solid, grains): light grey, apart from every value
/// of the map.
const SOLID: RGBColor = RGBColor(200, 200, 200);

/// Viridis-like colour map of t in [0, 1] (piecewise linear through five viridis stops).
pub fn colour_map(t: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] =
        [(68.0, 1.0, 84.0), (59.0, 82.0, 139.0), (33.0, 145.0, 140.0), (94.0, 201.0, 98.0), (253.0, 231.0, 37.0)];
    let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 0.0 };
    let x = t * 4.0;
    let k = (x.floor() as usize).min(3);
    let f = x - k as f64;
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    RGBColor((a.0 + f * (b.0 - a.0)) as u8, (a.1 + f * (b.1 - a.1)) as u8, (a.2 + f * (b.2 - a.2)) as u8)
}

/// Write the `view` (x right; y or z up) of `values` (x fastest, `cells` cells), coloured
/// between `range` (or the data's min and max), with a titled colour bar, and the `outlines`
/// (circles `[u, v, r]` in pixels from the image's low corner, [`View::outline`]) drawn in
/// white.
pub fn write_view(
    path: &Path,
    title: &str,
    view: View,
    cells: [usize; 3],
    values: &[f64],
    range: Option<(f64, f64)>,
    outlines: &[[f64; 3]],
) -> Result<(), String> {
    ensure_font();
    let [nx, ny] = view.pixels(cells);
    let top = view.project(cells, values);
    let (lo, hi) = range.unwrap_or_else(|| {
        top.iter().filter(|v| v.is_finite()).fold((f64::MAX, f64::MIN), |(a, b), &v| (a.min(v), b.max(v)))
    });
    let (lo, hi) = if hi > lo { (lo, hi) } else { (lo - 0.5, lo + 0.5) };
    let scale = (600.0 / nx.max(ny) as f64).max(1.0);
    let (w, h) = ((nx as f64 * scale) as u32, (ny as f64 * scale) as u32);
    let (width, height) = (w + 140, h + 60);
    let tmp = super::partial_path(path);
    let root = BitMapBackend::new(&tmp, (width, height)).into_drawing_area();
    let err = |e: &dyn std::fmt::Display| format!("cannot draw {}: {e}", path.display());
    root.fill(&WHITE).map_err(|e| err(&e))?;
    root.draw(&Text::new(title.to_string(), (10, 8), ("sans-serif", 18).into_font())).map_err(|e| err(&e))?;
    let y0 = 40i32;
    // One rectangle per pixel column block: draw pixels directly for speed.
    for py in 0..h {
        let j = ny - 1 - ((py as f64 / scale) as usize).min(ny - 1);
        for px in 0..w {
            let i = ((px as f64 / scale) as usize).min(nx - 1);
            let v = top[i + nx * j];
            let c = if v.is_finite() { colour_map((v - lo) / (hi - lo)) } else { SOLID };
            root.draw_pixel((px as i32 + 10, py as i32 + y0), &c).map_err(|e| err(&e))?;
        }
    }
    // Grain outlines: one white pixel per step of half a pixel along each circle.
    for &[cx, cy, r] in outlines {
        let steps = ((std::f64::consts::TAU * r * scale * 2.0).ceil() as usize).max(8);
        for s in 0..steps {
            let a = std::f64::consts::TAU * s as f64 / steps as f64;
            let (px, py) = ((cx + r * a.cos()) * scale, h as f64 - (cy + r * a.sin()) * scale);
            if px >= 0.0 && py >= 0.0 && px < w as f64 && py < h as f64 {
                root.draw_pixel((px as i32 + 10, py as i32 + y0), &WHITE).map_err(|e| err(&e))?;
            }
        }
    }
    // Colour bar with its range.
    let bx = w as i32 + 30;
    for py in 0..h as i32 {
        let t = 1.0 - py as f64 / h as f64;
        root.draw(&Rectangle::new([(bx, py + y0), (bx + 20, py + y0 + 1)], colour_map(t).filled()))
            .map_err(|e| err(&e))?;
    }
    let label =
        |v: f64| if v.abs() >= 1e-2 && v.abs() < 1e4 || v == 0.0 { format!("{v:.3}") } else { format!("{v:.2e}") };
    root.draw(&Text::new(label(hi), (bx + 24, y0), ("sans-serif", 14).into_font())).map_err(|e| err(&e))?;
    root.draw(&Text::new(label(lo), (bx + 24, y0 + h as i32 - 14), ("sans-serif", 14).into_font()))
        .map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))?;
    drop(root);
    std::fs::rename(&tmp, path).map_err(|e| err(&e))
}
