//! Interface curvature from height functions (Popinet 2009, the first level of the cascade).
//!
//! In an interfacial cell (0 < c < 1) the column direction d is the largest component of the
//! interface normal. Summing c over the 7-cell columns along d through the cell and its
//! neighbours gives heights H (in cells) of phase 1; with centred differences of H across the
//! columns,
//!
//! ```text
//! 2D: kappa = -H'' / (1 + H'^2)^(3/2)
//! 3D: kappa = -[H_xx (1 + H_y^2) + H_yy (1 + H_x^2) - 2 H_xy H_x H_y] / (1 + H_x^2 + H_y^2)^(3/2)
//! ```
//! (divided by h), positive for a drop of phase 1. A column is valid when its two end cells are
//! pure and of opposite phases. Cells without valid heights take the mean curvature of
//! interfacial neighbours that have them. |kappa| <= 1/h everywhere.

use crate::vof::normal::myc_normal;
use wetpack_grid::Block;

/// Half-length of a height column: 3 cells on each side of the centre.
const HALF: isize = 3;
/// Tolerance for a pure cell at a column end.
const PURE: f64 = 1e-6;

/// Curvature of every interfacial owned cell of `b` into `kappa` (others 0), from the colour
/// `c` (ghosts filled); `valid` marks the cells whose own heights were usable. Columns that
/// would leave the padded block are not used.
pub fn curvature(b: &Block, dims: usize, c: &[f64], kappa: &mut [f64], valid: &mut [bool]) {
    let s = b.stride();
    let h = b.h;
    let lim = |a: usize| (-(b.ghost[a] as isize), b.n[a] as isize + b.ghost[a] as isize - 1);
    for (i, j, k) in b.owned() {
        let id = b.idx(i, j, k);
        kappa[id] = 0.0;
        valid[id] = false;
        let v = c[id];
        if v <= PURE || v >= 1.0 - PURE {
            continue;
        }
        let ijk = [i, j, k];
        let fits = |d: usize, reach: isize| {
            let (lo, hi) = lim(d);
            ijk[d] - reach >= lo && ijk[d] + reach <= hi
        };
        // Every axis must hold a full column (3 cells) or a transverse neighbour (1 cell).
        if !(0..dims).all(|d| fits(d, 1)) {
            continue;
        }
        let reach: [bool; 3] = [fits(0, HALF), fits(1, HALF), dims == 3 && fits(2, HALF)];
        if let Some(k) = height_curvature(c, id, s, dims, reach) {
            kappa[id] = (k / h).clamp(-1.0 / h, 1.0 / h);
            valid[id] = true;
        }
    }
    // Fallback: mean of valid interfacial neighbours.
    let zr: std::ops::RangeInclusive<isize> = if dims == 3 { -1..=1 } else { 0..=0 };
    for (i, j, k) in b.owned() {
        let id = b.idx(i, j, k);
        let ijk = [i, j, k];
        if !(0..dims).all(|d| ijk[d] >= 1 - b.ghost[d] as isize && ijk[d] <= b.n[d] as isize + b.ghost[d] as isize - 2)
        {
            continue;
        }
        let v = c[id];
        if valid[id] || v <= PURE || v >= 1.0 - PURE {
            continue;
        }
        let (mut sum, mut n) = (0.0, 0.0);
        for dz in zr.clone() {
            for dy in -1..=1isize {
                for dx in -1..=1isize {
                    let nb = (id as isize + dx * s[0] as isize + dy * s[1] as isize + dz * s[2] as isize) as usize;
                    if valid[nb] {
                        sum += kappa[nb];
                        n += 1.0;
                    }
                }
            }
        }
        if n > 0.0 {
            kappa[id] = sum / n;
        }
    }
}

/// Height-function curvature (in 1/cells) at cell `id`, or None when a column is not valid or
/// would leave the block (`reach[d]` false).
fn height_curvature(c: &[f64], id: usize, s: [usize; 3], dims: usize, reach: [bool; 3]) -> Option<f64> {
    let n = myc_normal(c, id, s, dims);
    let d = (0..dims).max_by(|&a, &b| n[a].abs().partial_cmp(&n[b].abs()).unwrap_or(std::cmp::Ordering::Equal))?;
    if !reach[d] {
        return None;
    }
    let (a1, a2) = match d {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    };
    let at = |off: [isize; 3]| -> f64 {
        let o = off[0] * s[0] as isize + off[1] * s[1] as isize + off[2] * s[2] as isize;
        c[(id as isize + o) as usize]
    };
    // Height of the column at transverse offsets (p, q), None when it does not span the interface.
    let height = |p: isize, q: isize| -> Option<f64> {
        let mut off = [0isize; 3];
        off[a1] = p;
        off[a2] = q;
        let mut sum = 0.0;
        for k in -HALF..=HALF {
            off[d] = k;
            sum += at(off);
        }
        off[d] = -HALF;
        let lo = at(off);
        off[d] = HALF;
        let hi = at(off);
        let spans = (lo >= 1.0 - PURE && hi <= PURE) || (lo <= PURE && hi >= 1.0 - PURE);
        spans.then_some(sum)
    };
    if dims == 2 {
        let (hm, h0, hp) = (height(-1, 0)?, height(0, 0)?, height(1, 0)?);
        let hx = 0.5 * (hp - hm);
        let hxx = hp - 2.0 * h0 + hm;
        // Orientation: H counts phase 1 from its own side, so -H'' is the curvature of phase 1.
        Some(-hxx / (1.0 + hx * hx).powf(1.5))
    } else {
        let mut hh = [[0.0; 3]; 3];
        for (qi, q) in (-1..=1).enumerate() {
            for (pi, p) in (-1..=1).enumerate() {
                hh[pi][qi] = height(p, q)?;
            }
        }
        let hx = 0.5 * (hh[2][1] - hh[0][1]);
        let hy = 0.5 * (hh[1][2] - hh[1][0]);
        let hxx = hh[2][1] - 2.0 * hh[1][1] + hh[0][1];
        let hyy = hh[1][2] - 2.0 * hh[1][1] + hh[1][0];
        let hxy = 0.25 * (hh[2][2] - hh[2][0] - hh[0][2] + hh[0][0]);
        Some(
            -(hxx * (1.0 + hy * hy) + hyy * (1.0 + hx * hx) - 2.0 * hxy * hx * hy)
                / (1.0 + hx * hx + hy * hy).powf(1.5),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn disk_fractions(b: &Block, centre: [f64; 3], r: f64, dims: usize) -> Vec<f64> {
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

    /// Popinet's static-drop geometry: D = 0.8 in a unit box at D/h = 25.6; every interfacial
    /// cell's curvature within 1 % of 1/R (2D).
    #[test]
    fn circle_curvature_within_one_percent() {
        let b = Block::new([32, 32, 1], [32, 32, 1], [0; 3], 1.0 / 32.0, [0.0; 3], 4);
        let r = 0.4;
        let c = disk_fractions(&b, [0.5, 0.5, 0.0], r, 2);
        let (mut kappa, mut valid) = (vec![0.0; b.len()], vec![false; b.len()]);
        curvature(&b, 2, &c, &mut kappa, &mut valid);
        let mut worst: f64 = 0.0;
        let mut cells = 0;
        for (i, j, k) in b.owned() {
            let id = b.idx(i, j, k);
            if c[id] > PURE && c[id] < 1.0 - PURE {
                cells += 1;
                worst = worst.max((kappa[id] * r - 1.0).abs());
            }
        }
        assert!(cells > 50);
        assert!(worst < 1e-2, "worst relative curvature error {worst}");
    }

    /// A sphere of radius 0.3 at R/h = 6: mean curvature 2/R within 5 % in every cell.
    #[test]
    fn sphere_curvature_3d() {
        let n = 20;
        let b = Block::new([n; 3], [n; 3], [0; 3], 1.0 / n as f64, [0.0; 3], 4);
        let r = 0.3;
        let c = disk_fractions(&b, [0.5; 3], r, 3);
        let (mut kappa, mut valid) = (vec![0.0; b.len()], vec![false; b.len()]);
        curvature(&b, 3, &c, &mut kappa, &mut valid);
        let mut worst: f64 = 0.0;
        for (i, j, k) in b.owned() {
            let id = b.idx(i, j, k);
            if c[id] > PURE && c[id] < 1.0 - PURE {
                worst = worst.max((kappa[id] * r / 2.0 - 1.0).abs());
            }
        }
        assert!(worst < 0.05, "worst relative curvature error {worst}");
    }
}
