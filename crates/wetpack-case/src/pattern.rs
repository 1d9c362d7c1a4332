//! The invasion pattern's metrics of the pore-scale benchmark of Zhao et al. (2019, PNAS 116),
//! measured on the image of the invading fluid in `output.view` (docs/method.md, "The invasion pattern"):
//!
//! * `displacement_efficiency`: the share of the pore volume that holds the invading fluid,
//!   `E = V_1 / V_pore`, with `V_pore` the volume of the fluid cells outside grains and solids;
//! * `fractal_dimension`: box counting on the invaded pixels (top-view colour above 1/2), boxes
//!   of `s = 2, 4, 8, ...` pixels aligned with the image up to a quarter of the pattern's extent,
//!   `D = -d ln N(s) / d ln s` by least squares (None with fewer than three box sizes);
//! * `finger_width`: `w = 2 A / L`, the width of a long straight finger of area `A` and
//!   perimeter `L`: `A` the invaded pixels' area, `L` the length of the colour's 1/2 contour
//!   (marching squares between pixel centres, over squares whose four pixels all hold fluid, so
//!   that the fluid's contact with grains and walls does not count).
//!
//! A pixel of the top view is a column of cells (one cell on a 2D grid), its colour the mean
//! over the column's fluid cells; of the side view, one cell of the x-z slice at mid-y; NaN
//! where it has no fluid, as in `images/volume_fraction_*.png`.

use crate::schema::View;
use wetpack_couple::{solid_fraction, SolidFractionScratch};
use wetpack_dem::Grains;
use wetpack_fluid::FlowSolver;

/// The metrics of the module doc for one state of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Invasion {
    /// `V_1 / V_pore`.
    pub efficiency: f64,
    /// Box-counting dimension and the box sizes of its fit (pixels).
    pub fractal: Option<(f64, Vec<usize>)>,
    /// `2 A / L`, m.
    pub finger_width: Option<f64>,
}

/// The invasion metrics of `flow`'s colour with `grains` where they are now, on the `view`'s
/// image (None for a single-phase flow). The pore volume is the void volume
/// `sum (1 - lambda) V_cell` of the fluid cells.
pub fn invasion(flow: &FlowSolver, grains: Option<&Grains>, view: View) -> Option<Invasion> {
    let tp = flow.two_phase.as_ref()?;
    let dom = &flow.dom;
    let b = &dom.block;
    let mut lambda = vec![0.0; b.len()];
    if let Some(g) = grains.filter(|g| !g.is_empty()) {
        solid_fraction(b, g, &mut lambda, &mut SolidFractionScratch::default());
    }
    let pore: f64 =
        b.owned().map(|(i, j, k)| b.idx(i, j, k)).filter(|&c| dom.fluid[c]).map(|c| 1.0 - lambda[c].min(1.0)).sum();
    let colour: Vec<f64> = b
        .owned()
        .map(|(i, j, k)| b.idx(i, j, k))
        .map(|c| if flow.colour_counts(c) { tp.c[c] } else { f64::NAN })
        .collect();
    let image = ViewImage { n: view.pixels(b.n), h: b.h, values: view.project(b.n, &colour) };
    Some(Invasion {
        efficiency: flow.phase_volume() / (pore * dom.cell_volume()).max(f64::MIN_POSITIVE),
        fractal: fractal_dimension(&image),
        finger_width: finger_width(&image),
    })
}

/// An image of the view: `nu` x `nv` pixels (width fastest) of side `h`, NaN where no fluid is.
#[derive(Debug, Clone)]
pub struct ViewImage {
    /// Pixels along the image's width and height.
    pub n: [usize; 2],
    /// Pixel side, m.
    pub h: f64,
    /// Value per pixel.
    pub values: Vec<f64>,
}

impl ViewImage {
    fn at(&self, i: usize, j: usize) -> f64 {
        self.values[i + self.n[0] * j]
    }

    fn invaded(&self, i: usize, j: usize) -> bool {
        self.at(i, j) > 0.5
    }
}

/// The box-counting dimension of the invaded pixels, with the box sizes it was fitted over
/// (pixels), or None when the pattern spans fewer than three of them.
pub fn fractal_dimension(view: &ViewImage) -> Option<(f64, Vec<usize>)> {
    let [nx, ny] = view.n;
    let (mut lo, mut hi) = ([usize::MAX; 2], [0usize; 2]);
    for j in 0..ny {
        for i in 0..nx {
            if view.invaded(i, j) {
                lo = [lo[0].min(i), lo[1].min(j)];
                hi = [hi[0].max(i), hi[1].max(j)];
            }
        }
    }
    if lo[0] == usize::MAX {
        return None;
    }
    let extent = (hi[0] - lo[0] + 1).max(hi[1] - lo[1] + 1);
    let sizes: Vec<usize> = (1..).map(|k| 1usize << k).take_while(|&s| 4 * s <= extent).collect();
    if sizes.len() < 3 {
        return None;
    }
    let points: Vec<(f64, f64)> = sizes
        .iter()
        .map(|&s| {
            let (bx, by) = (nx.div_ceil(s), ny.div_ceil(s));
            let mut hit = vec![false; bx * by];
            for j in 0..ny {
                for i in 0..nx {
                    if view.invaded(i, j) {
                        hit[i / s + bx * (j / s)] = true;
                    }
                }
            }
            let count = hit.iter().filter(|&&b| b).count();
            ((s as f64).ln(), (count as f64).ln())
        })
        .collect();
    let n = points.len() as f64;
    let (mx, my) = points.iter().fold((0.0, 0.0), |a, p| (a.0 + p.0 / n, a.1 + p.1 / n));
    let sxy: f64 = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = points.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
    Some((-sxy / sxx, sizes))
}

/// Length of the 1/2 contour of the colour over the squares between four fluid pixel centres,
/// in pixels (marching squares, the crossing on each edge by linear interpolation).
pub fn contour_length(view: &ViewImage) -> f64 {
    let [nx, ny] = view.n;
    let mut total = 0.0;
    for j in 0..ny.saturating_sub(1) {
        for i in 0..nx.saturating_sub(1) {
            // Corners counter-clockwise from the low corner: (0,0), (1,0), (1,1), (0,1).
            let v = [view.at(i, j), view.at(i + 1, j), view.at(i + 1, j + 1), view.at(i, j + 1)];
            if v.iter().any(|x| !x.is_finite()) {
                continue;
            }
            let corner = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
            let (mut cross, mut count) = ([[0.0; 2]; 4], 0);
            for e in 0..4 {
                let (a, b) = (v[e] - 0.5, v[(e + 1) % 4] - 0.5);
                if (a > 0.0) != (b > 0.0) {
                    let t = a / (a - b);
                    let (p, q) = (corner[e], corner[(e + 1) % 4]);
                    cross[count] = [p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])];
                    count += 1;
                }
            }
            let seg = |a: [f64; 2], b: [f64; 2]| ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
            total += match count {
                2 => seg(cross[0], cross[1]),
                // A saddle: the two crossings of each invaded corner are joined (the invading
                // fluid's corners kept apart).
                4 => {
                    if v[0] > 0.5 {
                        seg(cross[3], cross[0]) + seg(cross[1], cross[2])
                    } else {
                        seg(cross[0], cross[1]) + seg(cross[2], cross[3])
                    }
                }
                _ => 0.0,
            };
        }
    }
    total
}

/// `w = 2 A / L` (module doc), m; None without an interface.
pub fn finger_width(view: &ViewImage) -> Option<f64> {
    let [nx, ny] = view.n;
    let area = (0..ny).flat_map(|j| (0..nx).map(move |i| (i, j))).filter(|&(i, j)| view.invaded(i, j)).count();
    let length = contour_length(view);
    (length > 0.0).then(|| 2.0 * area as f64 * view.h / length)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn view(n: usize, on: impl Fn(usize, usize) -> bool) -> ViewImage {
        ViewImage { n: [n, n], h: 1.0, values: (0..n * n).map(|p| if on(p % n, p / n) { 1.0 } else { 0.0 }).collect() }
    }

    /// Box counting gives 2 for a filled square, 1 for a straight line and log2(3) for the
    /// Sierpinski triangle (Pascal's triangle mod 2), exactly on boxes aligned with the image.
    #[test]
    fn box_counting_recovers_known_dimensions() {
        let square = view(256, |i, j| i < 128 && j < 128);
        let line = view(256, |i, _| i == 100);
        let sierpinski = view(256, |i, j| i & j == 0);
        let d = |v: &ViewImage| fractal_dimension(v).unwrap().0;
        assert!((d(&square) - 2.0).abs() < 1e-12, "{}", d(&square));
        assert!((d(&line) - 1.0).abs() < 1e-12, "{}", d(&line));
        assert!((d(&sierpinski) - 3f64.log2()).abs() < 1e-12, "{}", d(&sierpinski));
        let (_, sizes) = fractal_dimension(&sierpinski).unwrap();
        assert_eq!(sizes, vec![2, 4, 8, 16, 32, 64]);
        // Too small a pattern for three box sizes.
        assert!(fractal_dimension(&view(256, |i, j| i < 10 && j < 10)).is_none());
    }

    /// A straight strip of w x l pixels: its contour runs half a pixel outside the pixel
    /// centres with its four corners cut, L = 2 (l + w) - 4 + 2 sqrt 2, and w = 2 w l / L; a
    /// strip against a solid (NaN) border loses that side from L.
    #[test]
    fn finger_width_of_a_strip() {
        let (w, l) = (6usize, 100usize);
        let strip = view(128, |i, j| (10..10 + l).contains(&i) && (20..20 + w).contains(&j));
        let length = 2.0 * (l + w) as f64 - 4.0 + 2.0 * 2f64.sqrt();
        assert!((contour_length(&strip) - length).abs() < 1e-9, "{}", contour_length(&strip));
        let expected = 2.0 * (w * l) as f64 / length;
        assert!((finger_width(&strip).unwrap() - expected).abs() < 1e-9);
        // Against a solid row below the strip: the bottom edge and two quarter corners go.
        let mut walled = strip.clone();
        for i in 0..128 {
            walled.values[i + 128 * 19] = f64::NAN;
        }
        let cut = contour_length(&walled);
        assert!(cut < length - (l as f64 - 2.0), "{cut}");
        assert!(finger_width(&view(16, |_, _| false)).is_none());
    }
}
