//! The fraction of a grid box that a grain covers (docs/method.md, "Solid fraction").
//!
//! A box of half-width `w` about `x` is wholly inside the ball (disk) of radius `r` about `c`
//! when its farthest point is, wholly outside when its nearest point is. A cut box is split
//! into 2^d children down to `depth` levels; at the last level the grain's surface is replaced
//! by its tangent plane at the point nearest the child's centre, `n . (y - c) <= r` with
//! `n = (x - c)/|x - c|`, whose volume in the box is the exact plane-cube volume of the PLIC
//! reconstruction: in the box's unit coordinates `s`, `m . s~ <= alpha` with
//! `m = |n| / |n|_1` and `alpha = 1/2 - (|x - c| - r) / (2 w |n|_1)`.
//!
//! The surface curves away from the tangent plane by `rho^2 / (2 r)` at a distance `rho` from
//! the foot point; the plane is moved inwards by the mean of that sag over the leaf,
//! `(d - 1) w_leaf^2 / (6 r)`, which leaves an error of third order in `w_leaf / r`. With two
//! level the cells of a grain of four cells' radius are within 7e-4 of a cell of exact, and
//! with two levels those of a grain of two cells' radius (tested against deep sampling in 2D
//! and the ball's volume in 3D).

use wetpack_fluid::vof::plic::cube_volume;
use wetpack_grid::geometry::{ball_box_side, refined_fraction};

/// Levels of refinement of a cut box for a grain of radius `r` on cells of edge `h`, never
/// fewer than one (the tracking shares the first level's children): one from four cells'
/// radius up, two below (the error of the module doc stays below 1e-3 of a
/// cell; tested at both).
pub fn depth_for(r: f64, h: f64) -> u32 {
    if r >= 4.0 * h {
        1
    } else {
        2
    }
}

/// Fraction of the box of half-width `w` about `x` inside the ball (`dims = 3`) or the disk
/// in the x-y plane (`dims = 2`, z ignored) of radius `r` about `c`.
pub fn covered_fraction(x: [f64; 3], w: f64, c: [f64; 3], r: f64, dims: usize, depth: u32) -> f64 {
    let side = |x: [f64; 3], w: f64| ball_box_side(x, w, c, r, dims);
    let leaf = |x: [f64; 3], w: f64| tangent_plane_fraction(x, w, c, r, dims);
    refined_fraction(x, w, dims, depth, &side, &leaf)
}

/// The leaf measure of the module doc: the box's volume below the grain's tangent plane at the
/// point nearest its centre, moved in by the mean sag of the surface.
pub(crate) fn tangent_plane_fraction(x: [f64; 3], w: f64, c: [f64; 3], r: f64, dims: usize) -> f64 {
    let dist = (0..dims).map(|a| (x[a] - c[a]).powi(2)).sum::<f64>().sqrt();
    if dist == 0.0 {
        return 1.0;
    }
    let mut m = [0.0; 3];
    let mut l1 = 0.0;
    for a in 0..dims {
        m[a] = (x[a] - c[a]).abs() / dist;
        l1 += m[a];
    }
    m.iter_mut().for_each(|v| *v /= l1);
    // The surface curves away from its tangent plane by rho^2 / (2 r) at a distance rho from
    // the foot point; over a leaf, rho^2 averages (dims - 1) w^2 / 3, so the plane is moved in
    // by that mean sag.
    let sag = (dims - 1) as f64 * w * w / (6.0 * r);
    cube_volume(m, 0.5 - (dist + sag - r) / (2.0 * w * l1))
}

#[cfg(test)]
mod tests {
    use super::*;
    use wetpack_grid::geometry::ball_fraction;

    /// Every cell of grains of 4 and 2 cells' radius at their depth against deep sampling (2D:
    /// 2^-12 of a cell; 3D: the ball's exact volume, since deep 3D sampling is too slow cell
    /// by cell).
    #[test]
    fn cells_within_1e_3_of_exact() {
        for r in [4.0, 2.0] {
            let depth = depth_for(r, 1.0);
            let c = [0.0137, -0.0211, 0.0049];
            let mut worst: f64 = 0.0;
            for j in -6..6 {
                for i in -6..6 {
                    let x = [i as f64 + 0.5, j as f64 + 0.5, 0.0];
                    let f = covered_fraction(x, 0.5, c, r, 2, depth);
                    worst = worst.max((f - ball_fraction(x, 0.5, c, r, 2, 12)).abs());
                }
            }
            assert!(worst < 1e-3, "r = {r}: 2D worst cell error {worst}");
            let mut vol = 0.0;
            for k in -6..6 {
                for j in -6..6 {
                    for i in -6..6 {
                        let x = [i as f64 + 0.5, j as f64 + 0.5, k as f64 + 0.5];
                        vol += covered_fraction(x, 0.5, c, r, 3, depth);
                    }
                }
            }
            let exact = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
            // About 4 pi r^2 cut cells: a mean error well below 1e-3 of a cell each.
            assert!(
                (vol - exact).abs() < 1e-3 * 4.0 * std::f64::consts::PI * r * r,
                "r = {r}: volume {vol} vs {exact}"
            );
        }
    }
}
