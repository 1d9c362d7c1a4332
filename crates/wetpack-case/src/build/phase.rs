//! Initial colour from the case's phase-1 regions: the fraction of every cell inside their
//! union. Boxes and half-spaces are exact (the half-space by the PLIC volume below a plane);
//! spheres and cylinders use the adaptive ball fraction (error about 2^-depth of a cut cell);
//! a cell cut by two or more regions is sampled on a 16^d lattice.

use crate::schema::PhaseRegion;
use wetpack_fluid::vof::plic::Plane;
use wetpack_grid::geometry::ball_fraction;
use wetpack_grid::Block;

/// Colour (padded layout, owned cells set) of the union of `regions` on `b`.
pub fn initial_colour(b: &Block, regions: &[PhaseRegion]) -> Vec<f64> {
    let dims = if b.is_2d() { 2 } else { 3 };
    let mut c = vec![0.0; b.len()];
    let mut partial = Vec::with_capacity(regions.len());
    for (i, j, k) in b.owned() {
        let x = b.centre(i, j, k);
        partial.clear();
        let mut full = false;
        for r in regions {
            let f = fraction(r, x, b.h, dims);
            if f >= 1.0 {
                full = true;
                break;
            }
            if f > 0.0 {
                partial.push((r, f));
            }
        }
        c[b.idx(i, j, k)] = match (full, partial.len()) {
            (true, _) => 1.0,
            (false, 0) => 0.0,
            (false, 1) => partial[0].1,
            _ => sampled(&partial.iter().map(|p| p.0).collect::<Vec<_>>(), x, b.h, dims),
        };
    }
    c
}

/// Whether the point `p` lies in region `r` (z ignored for spheres on a 2D grid).
fn contains(r: &PhaseRegion, p: [f64; 3], dims: usize) -> bool {
    match r {
        PhaseRegion::Sphere { centre, radius } => {
            (0..dims).map(|a| (p[a] - centre[a]).powi(2)).sum::<f64>() <= radius * radius
        }
        PhaseRegion::Box { min, max } => (0..dims).all(|a| p[a] >= min[a] && p[a] <= max[a]),
        PhaseRegion::Cylinder { centre, radius, z_range } => {
            (p[0] - centre[0]).powi(2) + (p[1] - centre[1]).powi(2) <= radius * radius
                && z_range.is_none_or(|z| dims == 2 || (p[2] >= z[0] && p[2] <= z[1]))
        }
        PhaseRegion::HalfSpace { point, normal } => (0..3).map(|a| (p[a] - point[a]) * normal[a]).sum::<f64>() <= 0.0,
    }
}

/// Fraction of the cell with centre `x` and size `h` inside region `r`.
fn fraction(r: &PhaseRegion, x: [f64; 3], h: f64, dims: usize) -> f64 {
    let depth = if dims == 3 { 8 } else { 16 };
    // Overlap of [x - h/2, x + h/2] with [lo, hi], as a fraction of h.
    let overlap = |x: f64, lo: f64, hi: f64| ((hi.min(x + 0.5 * h) - lo.max(x - 0.5 * h)) / h).clamp(0.0, 1.0);
    match r {
        PhaseRegion::Sphere { centre, radius } => ball_fraction(x, 0.5 * h, *centre, *radius, dims, depth),
        PhaseRegion::Box { min, max } => (0..dims).map(|a| overlap(x[a], min[a], max[a])).product(),
        PhaseRegion::Cylinder { centre, radius, z_range } => {
            let disk = ball_fraction(x, 0.5 * h, [centre[0], centre[1], 0.0], *radius, 2, 16);
            let along = match z_range {
                Some(z) if dims == 3 => overlap(x[2], z[0], z[1]),
                _ => 1.0,
            };
            disk * along
        }
        PhaseRegion::HalfSpace { point, normal } => {
            // In cell units y = (X - corner) / h, phase 1 is {n . y <= n . (point - corner) / h}.
            let mut n = *normal;
            if dims == 2 {
                n[2] = 0.0;
            }
            let l1 = n[0].abs() + n[1].abs() + n[2].abs();
            let alpha: f64 = (0..3).map(|a| n[a] * (point[a] - (x[a] - 0.5 * h)) / h).sum::<f64>() / l1;
            Plane { n: n.map(|v| v / l1), alpha }.volume_in([0.0; 3], [1.0; 3])
        }
    }
}

/// Fraction of the cell inside the union of `regions`, from a 16^dims lattice of points.
fn sampled(regions: &[&PhaseRegion], x: [f64; 3], h: f64, dims: usize) -> f64 {
    const M: usize = 16;
    let zs = if dims == 3 { M } else { 1 };
    let mut inside = 0usize;
    for q in 0..zs {
        for pj in 0..M {
            for pi in 0..M {
                let at = |v: usize, m: usize| (v as f64 + 0.5) / m as f64 - 0.5;
                let p = [x[0] + at(pi, M) * h, x[1] + at(pj, M) * h, x[2] + if dims == 3 { at(q, M) * h } else { 0.0 }];
                inside += regions.iter().any(|r| contains(r, p, dims)) as usize;
            }
        }
    }
    inside as f64 / (M * M * zs) as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    fn total(b: &Block, c: &[f64]) -> f64 {
        b.owned().map(|(i, j, k)| c[b.idx(i, j, k)]).sum::<f64>() * b.h.powi(if b.is_2d() { 2 } else { 3 })
    }

    /// Areas and volumes against geometry: a box and a tilted half-plane exactly, a disk within
    /// 1e-4, a sphere within 1e-3, two overlapping disks as their union (lens subtracted).
    #[test]
    fn region_volumes() {
        let b = Block::single([1.0, 1.0, 1.0 / 64.0], [64, 64, 1], [0.0; 3]).unwrap();
        let boxed = initial_colour(&b, &[PhaseRegion::Box { min: [0.1, 0.2, 0.0], max: [0.43, 0.77, 1.0] }]);
        assert!((total(&b, &boxed) - 0.33 * 0.57).abs() < 1e-12);
        // y <= 0.3 + 0.2 x over the unit square: area 0.4.
        let half = initial_colour(&b, &[PhaseRegion::HalfSpace { point: [0.0, 0.3, 0.0], normal: [-0.2, 1.0, 0.0] }]);
        assert!((total(&b, &half) - 0.4).abs() < 1e-12, "{}", total(&b, &half));
        let r = 0.2;
        let disk = initial_colour(&b, &[PhaseRegion::Sphere { centre: [0.5, 0.5, 0.0], radius: r }]);
        let area = std::f64::consts::PI * r * r;
        assert!((total(&b, &disk) / area - 1.0).abs() < 1e-4);
        // Two disks of radius r, centres d = r apart: union = 2 pi r^2 - lens,
        // lens = 2 r^2 acos(d / 2r) - (d / 2) sqrt(4 r^2 - d^2).
        let two = [
            PhaseRegion::Sphere { centre: [0.4, 0.5, 0.0], radius: r },
            PhaseRegion::Sphere { centre: [0.6, 0.5, 0.0], radius: r },
        ];
        let lens = 2.0 * r * r * (0.5f64).acos() - 0.5 * r * (3.0 * r * r).sqrt();
        let union = initial_colour(&b, &two);
        assert!((total(&b, &union) / (2.0 * area - lens) - 1.0).abs() < 1e-3);
        let b3 = Block::single([1.0; 3], [24; 3], [0.0; 3]).unwrap();
        let ball = initial_colour(&b3, &[PhaseRegion::Sphere { centre: [0.5; 3], radius: 0.3 }]);
        let vol = 4.0 / 3.0 * std::f64::consts::PI * 0.027;
        assert!((total(&b3, &ball) / vol - 1.0).abs() < 1e-3);
        let cyl = initial_colour(
            &b3,
            &[PhaseRegion::Cylinder { centre: [0.5, 0.5], radius: 0.25, z_range: Some([0.0, 0.5]) }],
        );
        assert!((total(&b3, &cyl) / (std::f64::consts::PI * 0.0625 * 0.5) - 1.0).abs() < 1e-3);
    }
}
