//! Exact-enough volume fractions of simple shapes in grid cells.

/// Fraction of the axis-aligned box with centre `x` and half-width `w` (a square when
/// `dims = 2`, the z coordinate then ignored) that lies inside the ball (disk) of radius `r`
/// about `centre`. A box wholly inside or outside is classified from its nearest and farthest
/// points; a cut box is split into 2^dims children down to `depth` levels, where the remaining
/// cut boxes count by their centres: the error is about 2^-depth of a cut box.
pub fn ball_fraction(x: [f64; 3], w: f64, centre: [f64; 3], r: f64, dims: usize, depth: u32) -> f64 {
    let mut near = 0.0;
    let mut far = 0.0;
    for a in 0..dims {
        let d = (x[a] - centre[a]).abs();
        near += (d - w).max(0.0).powi(2);
        far += (d + w).powi(2);
    }
    if near >= r * r {
        return 0.0;
    }
    if far <= r * r {
        return 1.0;
    }
    if depth == 0 {
        let d2: f64 = (0..dims).map(|a| (x[a] - centre[a]).powi(2)).sum();
        return if d2 <= r * r { 1.0 } else { 0.0 };
    }
    let q = 0.5 * w;
    let zs: &[f64] = if dims == 3 { &[-1.0, 1.0] } else { &[0.0] };
    let mut sum = 0.0;
    for &sz in zs {
        for sy in [-1.0, 1.0] {
            for sx in [-1.0, 1.0] {
                sum += ball_fraction([x[0] + sx * q, x[1] + sy * q, x[2] + sz * q], q, centre, r, dims, depth - 1);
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
