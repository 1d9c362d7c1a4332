//! The curvature cascade (Popinet 2009): in each interfacial cell,
//!
//! 1. height functions along the axes in order of the normal's components, 7-cell columns
//!    first, then 11-cell ones ([`height_curvature`], [`REACHES`]);
//! 2. where none is valid, the mean of the height-function curvatures of interfacial neighbours
//!    in the 3 x 3 (x 3) block;
//! 3. where there are none, a parabola fitted to mixed heights or interface centres
//!    ([`fit_curvature`]).
//!
//! Contact-line cells (the cell layer next to a wall with a contact angle) skip level 2: where
//! their columns do not close, the fit, whose points include the interface continued into the
//! wall's ghost cells, still feels the angle, while the neighbours' mean is the bulk curvature
//! whatever the angle. With the mean, a 3D drop receding from 90 to 150 degrees at 12 cells
//! per radius stopped with its base 73 % too wide; with the fit it came within 6.5 % (and within
//! 2 % once the continuation bends by the normal curvature, see `vof::contact`).
//!
//! Results are in 1/m, clamped to |kappa| <= 1/h; cells without curvature (pure cells, and
//! interfacial cells where every level fails) hold NaN.

use super::fit::fit_curvature;
use super::heights::{height_curvature, interfacial, Stencil, REACHES};
use crate::loops::par_for_each;
use crate::vof::normal::myc_normal;
use wetpack_grid::Block;

/// How many interfacial cells each level of the cascade served.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct CascadeStats {
    /// Height functions.
    pub heights: usize,
    /// Mean of neighbours.
    pub averaged: usize,
    /// Parabola fit.
    pub fitted: usize,
    /// No curvature.
    pub failed: usize,
}

/// Height-function curvature (1/cells) of the interfacial cell `ijk` (index `id`), trying the
/// axes in order of the normal's components.
fn heights_at(c: &[f64], st: &Stencil, ijk: [isize; 3], id: usize, dims: usize, reach: isize) -> Option<f64> {
    let n = myc_normal(c, id, st.strides(), dims);
    let mut order = [0usize, 1, 2];
    order[..dims].sort_by(|&a, &b| n[b].abs().total_cmp(&n[a].abs()));
    order[..dims]
        .iter()
        .take_while(|&&d| n[d] != 0.0)
        .find_map(|&d| height_curvature(c, st, ijk, dims, d, if n[d] > 0.0 { -1 } else { 1 }, reach))
}

/// Mean of `value(nb)` over the interfacial cells `nb` of the 3^dims block around `ijk` where it is
/// defined.
fn neighbour_mean(
    c: &[f64],
    st: &Stencil,
    ijk: [isize; 3],
    dims: usize,
    value: impl Fn(usize) -> Option<f64>,
) -> Option<f64> {
    let zr: std::ops::RangeInclusive<isize> = if dims == 3 { -1..=1 } else { 0..=0 };
    let (mut sum, mut n) = (0.0, 0.0);
    for dz in zr {
        for dy in -1..=1isize {
            for dx in -1..=1isize {
                let Some(nb) = st.at(ijk, [dx, dy, dz]) else { continue };
                if let Some(v) = value(nb).filter(|_| interfacial(c[nb])) {
                    sum += v;
                    n += 1.0;
                }
            }
        }
    }
    (n > 0.0).then(|| sum / n)
}

/// Curvature of every owned interfacial cell of `b` into `kappa` (NaN elsewhere), from the
/// colour `c` (ghosts filled); `contact` marks the box faces with a contact angle
/// (`Face::ALL` order); `work` is scratch of the same length.
pub fn curvature(b: &Block, dims: usize, c: &[f64], contact: [bool; 6], kappa: &mut [f64], work: &mut [f64]) {
    let st = Stencil::new(b).with_contact(contact);
    let inv_h = 1.0 / b.h;
    let clamp = |k: f64| (k * inv_h).clamp(-inv_h, inv_h);
    kappa.fill(f64::NAN);
    work.fill(f64::NAN);
    par_for_each(b, b.n, kappa, |i, j, k, id, out| {
        if interfacial(c[id]) {
            if let Some(k) = REACHES.iter().find_map(|&r| heights_at(c, &st, [i, j, k], id, dims, r)) {
                *out = clamp(k);
            }
        }
    });
    let hf = &*kappa;
    par_for_each(b, b.n, work, |i, j, k, id, out| {
        if hf[id].is_finite() || !interfacial(c[id]) {
            *out = hf[id];
            return;
        }
        let ijk = [i, j, k];
        if st.on_contact(ijk) {
            if let Some(k) = fit_curvature(c, &st, ijk, dims) {
                *out = clamp(k);
                return;
            }
        }
        if let Some(m) = neighbour_mean(c, &st, ijk, dims, |nb| hf[nb].is_finite().then_some(hf[nb])) {
            *out = m;
        } else if let Some(k) = fit_curvature(c, &st, ijk, dims) {
            *out = clamp(k);
        }
    });
    kappa.copy_from_slice(work);
}

/// Count the cascade level that serves each owned interfacial cell (diagnostics and tests).
pub fn cascade_stats(b: &Block, dims: usize, c: &[f64]) -> CascadeStats {
    let st = Stencil::new(b);
    let mut hf = vec![false; b.len()];
    for (i, j, k) in b.owned() {
        let id = b.idx(i, j, k);
        hf[id] = interfacial(c[id]) && REACHES.iter().any(|&r| heights_at(c, &st, [i, j, k], id, dims, r).is_some());
    }
    let mut out = CascadeStats::default();
    for (i, j, k) in b.owned() {
        let id = b.idx(i, j, k);
        if !interfacial(c[id]) {
            continue;
        }
        let ijk = [i, j, k];
        if hf[id] {
            out.heights += 1;
        } else if neighbour_mean(c, &st, ijk, dims, |nb| hf[nb].then_some(0.0)).is_some() {
            out.averaged += 1;
        } else if fit_curvature(c, &st, ijk, dims).is_some() {
            out.fitted += 1;
        } else {
            out.failed += 1;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(crate) fn ball_colour(b: &Block, centre: [f64; 3], r: f64, dims: usize) -> Vec<f64> {
        let mut c = vec![0.0; b.len()];
        let g = b.ghost.map(|v| v as isize);
        let depth = if dims == 3 { 8 } else { 16 };
        for k in -g[2]..b.n[2] as isize + g[2] {
            for j in -g[1]..b.n[1] as isize + g[1] {
                for i in -g[0]..b.n[0] as isize + g[0] {
                    c[b.idx(i, j, k)] =
                        wetpack_grid::geometry::ball_fraction(b.centre(i, j, k), 0.5 * b.h, centre, r, dims, depth);
                }
            }
        }
        c
    }

    /// Worst |kappa / exact - 1| over the interfacial cells, their count and the cascade use.
    fn worst(b: &Block, dims: usize, c: &[f64], exact: f64) -> (f64, usize, CascadeStats) {
        let (mut kappa, mut work) = (vec![0.0; b.len()], vec![0.0; b.len()]);
        curvature(b, dims, c, [false; 6], &mut kappa, &mut work);
        let (mut w, mut cells) = (0.0f64, 0);
        for (i, j, k) in b.owned() {
            let id = b.idx(i, j, k);
            if interfacial(c[id]) {
                cells += 1;
                w = w.max((kappa[id] / exact - 1.0).abs());
            } else {
                assert!(kappa[id].is_nan());
            }
        }
        (w, cells, cascade_stats(b, dims, c))
    }

    /// Popinet's static-drop geometry: D = 0.8 in a unit box at D/h = 25.6; every interfacial
    /// cell's curvature within 1 % of 1/R (2D), at least 90 % of them from height functions.
    #[test]
    fn circle_curvature_within_one_percent() {
        let b = Block::new([32, 32, 1], [32, 32, 1], [0; 3], 1.0 / 32.0, [0.0; 3], 4);
        let r = 0.4;
        let c = ball_colour(&b, [0.5, 0.5, 0.0], r, 2);
        let (w, cells, stats) = worst(&b, 2, &c, 1.0 / r);
        assert!(cells > 50);
        assert!(w < 1e-2, "worst relative curvature error {w}");
        assert!(stats.heights * 10 >= cells * 9 && stats.failed == 0, "{cells} cells: {stats:?}");
    }

    /// Spheres at R/h = 6.4 and 12.8 (the 3D static drop's D/h = 12.8 and 25.6): mean
    /// curvature 2/R within 2 % in every interfacial cell (1.1 % and 1.7 % measured).
    #[test]
    fn sphere_curvature_3d() {
        for (n, tol) in [(24, 0.02), (48, 0.02)] {
            let b = Block::new([n; 3], [n; 3], [0; 3], 1.0 / n as f64, [0.0; 3], 4);
            let r = 6.4 * n as f64 / 24.0 / n as f64;
            let (w, cells, stats) = worst(&b, 3, &ball_colour(&b, [0.5; 3], r, 3), 2.0 / r);
            assert!(w < tol, "n {n}: worst relative curvature error {w} ({stats:?})");
            assert_eq!(stats.failed, 0, "{cells} cells: {stats:?}");
        }
    }

    /// The parabola fit alone, in every interfacial cell of a circle (R/h = 8) and a sphere
    /// (R/h = 6.4): within 10 % and 15 % of the exact curvature (5.8 % and 11.5 % measured; the
    /// fit serves only cells where no height function is valid).
    #[test]
    fn parabola_fit_alone() {
        for (dims, n, r, tol) in [(2usize, 32usize, 0.25, 0.10), (3, 24, 6.4 / 24.0, 0.15)] {
            let nz = if dims == 3 { n } else { 1 };
            let b = Block::new([n, n, nz], [n, n, nz], [0; 3], 1.0 / n as f64, [0.0; 3], 4);
            let ctr = [0.5, 0.5, if dims == 3 { 0.5 } else { 0.0 }];
            let c = ball_colour(&b, ctr, r, dims);
            let st = Stencil::new(&b);
            let exact = (dims - 1) as f64 / r * b.h;
            let mut w = 0.0f64;
            for (i, j, k) in b.owned() {
                if interfacial(c[b.idx(i, j, k)]) {
                    let k = fit_curvature(&c, &st, [i, j, k], dims).expect("a fit");
                    w = w.max((k / exact - 1.0).abs());
                }
            }
            assert!(w < tol, "{dims}D: worst fitted curvature error {w}");
        }
    }

    /// Under-resolved circles (R/h = 3.2, D/h = 6.4) defeat the height columns in places: the
    /// neighbour means and fits still give every interfacial cell a curvature within 25 % of 1/R (5.5 %
    /// measured).
    #[test]
    fn coarse_circle_uses_the_cascade() {
        let b = Block::new([16, 16, 1], [16, 16, 1], [0; 3], 1.0 / 16.0, [0.0; 3], 4);
        let r = 3.2 / 16.0;
        let (w, cells, stats) = worst(&b, 2, &ball_colour(&b, [0.51, 0.47, 0.0], r, 2), 1.0 / r);
        assert!(stats.heights < cells, "{stats:?}");
        assert_eq!(stats.failed, 0, "{stats:?}");
        assert!(w < 0.25, "worst relative error {w} ({stats:?})");
    }
}
