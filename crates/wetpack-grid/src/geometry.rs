//! Exact-enough volume fractions of simple shapes in grid cells.

/// Fraction of the axis-aligned box with centre `x` and half-width `w` (a square when
/// `dims = 2`, the z coordinate then ignored) that lies inside the ball (disk) of radius `r`
/// about `centre`. A box wholly inside or outside is classified from its nearest and farthest
/// points; a cut box is split into 2^dims children down to `depth` levels, where the remaining
/// cut boxes count by their centres: the error is about 2^-depth of a cut box.
pub fn ball_fraction(x: [f64; 3], w: f64, centre: [f64; 3], r: f64, dims: usize, depth: u32) -> f64 {
    let side = |x: [f64; 3], w: f64| ball_box_side(x, w, centre, r, dims);
    let leaf = |x: [f64; 3], _: f64| {
        let d2: f64 = (0..dims).map(|a| (x[a] - centre[a]).powi(2)).sum();
        if d2 <= r * r {
            1.0
        } else {
            0.0
        }
    };
    refined_fraction(x, w, dims, depth, &side, &leaf)
}

/// 0 when the box of half-width `w` about `x` lies wholly outside the ball (disk in the x-y
/// plane when `dims = 2`) of radius `r` about `centre`, 1 when wholly inside (from its nearest
/// and farthest points), None when the surface cuts it.
#[inline]
pub fn ball_box_side(x: [f64; 3], w: f64, centre: [f64; 3], r: f64, dims: usize) -> Option<f64> {
    let (mut near, mut far) = (0.0, 0.0);
    for a in 0..dims {
        let d = (x[a] - centre[a]).abs();
        near += (d - w).max(0.0).powi(2);
        far += (d + w).powi(2);
    }
    if near >= r * r {
        Some(0.0)
    } else if far <= r * r {
        Some(1.0)
    } else {
        None
    }
}

/// Fraction of the box of half-width `w` about `x` inside a body: `side(x, w)` decides boxes
/// wholly in or out; a cut box is split into 2^dims children down to `depth` levels, and
/// `leaf(x, w)` measures the cut boxes of the last level.
pub fn refined_fraction<S, L>(x: [f64; 3], w: f64, dims: usize, depth: u32, side: &S, leaf: &L) -> f64
where
    S: Fn([f64; 3], f64) -> Option<f64>,
    L: Fn([f64; 3], f64) -> f64,
{
    if let Some(f) = side(x, w) {
        return f;
    }
    if depth == 0 {
        return leaf(x, w);
    }
    let q = 0.5 * w;
    let zs: &[f64] = if dims == 3 { &[-1.0, 1.0] } else { &[0.0] };
    let mut sum = 0.0;
    for &sz in zs {
        for sy in [-1.0, 1.0] {
            for sx in [-1.0, 1.0] {
                sum += refined_fraction([x[0] + sx * q, x[1] + sy * q, x[2] + sz * q], q, dims, depth - 1, side, leaf);
            }
        }
    }
    sum / if dims == 3 { 8.0 } else { 4.0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fractions_add_up_to_the_disk_and_ball() {
        let n = 20;
        let h = 1.0 / n as f64;
        let (mut area, mut vol) = (0.0, 0.0);
        for j in 0..n {
            for i in 0..n {
                let x = [(i as f64 + 0.5) * h, (j as f64 + 0.5) * h, 0.0];
                area += ball_fraction(x, 0.5 * h, [0.51, 0.49, 0.0], 0.3, 2, 12) * h * h;
                for k in 0..n {
                    let x = [x[0], x[1], (k as f64 + 0.5) * h];
                    vol += ball_fraction(x, 0.5 * h, [0.51, 0.49, 0.5], 0.3, 3, 6) * h * h * h;
                }
            }
        }
        let pi = std::f64::consts::PI;
        assert!((area / (pi * 0.09) - 1.0).abs() < 1e-5, "area {area}");
        assert!((vol / (4.0 / 3.0 * pi * 0.027) - 1.0).abs() < 1e-3, "volume {vol}");
    }
}
