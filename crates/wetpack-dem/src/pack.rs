//! Pack builders: random placement without overlap, lattices, and settling.
//!
//! Random packs use random sequential addition: candidate centres are drawn uniformly in the
//! region and kept when the grain lies inside the region and overlaps no grain placed before
//! (checked in a hash grid, so the cost is O(N) in the grains placed). Random addition jams
//! near a solid fraction of 0.55 (disks) or 0.38 (spheres); denser packs come from settling a
//! random pack under gravity ([`settle`]) or from a lattice.

use crate::rng::SplitMix64;
use crate::system::DemSystem;
use crate::vec3::V3;
use crate::DemError;
use std::collections::HashMap;
use std::f64::consts::PI;

/// Where grains may be placed. Planar regions place disk centres at a fixed z.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Region {
    /// Annulus `r_in <= |x - centre| <= r_out` in the plane z = `z` (a disk when r_in = 0).
    Annulus {
        /// Centre (x, y), m.
        centre: [f64; 2],
        /// Inner radius, m.
        r_in: f64,
        /// Outer radius, m.
        r_out: f64,
        /// Plane of the disk centres, m.
        z: f64,
    },
    /// Rectangle `lo <= (x, y) <= hi` in the plane z = `z`.
    Rectangle {
        /// Low corner (x, y), m.
        lo: [f64; 2],
        /// High corner (x, y), m.
        hi: [f64; 2],
        /// Plane of the centres, m.
        z: f64,
    },
    /// Box `lo <= x <= hi` (spheres).
    Box {
        /// Low corner, m.
        lo: V3,
        /// High corner, m.
        hi: V3,
    },
    /// Vertical cylinder of `radius` about (cx, cy), `z_lo <= z <= z_hi` (spheres).
    Cylinder {
        /// Axis position, m.
        centre: [f64; 2],
        /// Radius, m.
        radius: f64,
        /// Bottom, m.
        z_lo: f64,
        /// Top, m.
        z_hi: f64,
    },
}

impl Region {
    /// True for regions of disk centres in a plane.
    pub fn is_planar(&self) -> bool {
        matches!(self, Region::Annulus { .. } | Region::Rectangle { .. })
    }

    /// Area (planar) or volume of the region, m2 or m3.
    pub fn measure(&self) -> f64 {
        match *self {
            Region::Annulus { r_in, r_out, .. } => PI * (r_out * r_out - r_in * r_in),
            Region::Rectangle { lo, hi, .. } => (hi[0] - lo[0]) * (hi[1] - lo[1]),
            Region::Box { lo, hi } => (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]),
            Region::Cylinder { radius, z_lo, z_hi, .. } => PI * radius * radius * (z_hi - z_lo),
        }
    }

    fn sample(&self, rng: &mut SplitMix64) -> V3 {
        match *self {
            Region::Annulus { centre, r_in, r_out, z } => {
                let r = (rng.range(r_in * r_in, r_out * r_out)).sqrt();
                let t = rng.range(0.0, 2.0 * PI);
                [centre[0] + r * t.cos(), centre[1] + r * t.sin(), z]
            }
            Region::Rectangle { lo, hi, z } => [rng.range(lo[0], hi[0]), rng.range(lo[1], hi[1]), z],
            Region::Box { lo, hi } => [rng.range(lo[0], hi[0]), rng.range(lo[1], hi[1]), rng.range(lo[2], hi[2])],
            Region::Cylinder { centre, radius, z_lo, z_hi } => {
                let r = rng.uniform().sqrt() * radius;
                let t = rng.range(0.0, 2.0 * PI);
                [centre[0] + r * t.cos(), centre[1] + r * t.sin(), rng.range(z_lo, z_hi)]
            }
        }
    }

    /// True when a grain of radius `r` at `x` lies wholly inside.
    pub fn holds(&self, x: V3, r: f64) -> bool {
        match *self {
            Region::Annulus { centre, r_in, r_out, .. } => {
                let d = ((x[0] - centre[0]).powi(2) + (x[1] - centre[1]).powi(2)).sqrt();
                d - r >= r_in && d + r <= r_out
            }
            Region::Rectangle { lo, hi, .. } => (0..2).all(|a| x[a] - r >= lo[a] && x[a] + r <= hi[a]),
            Region::Box { lo, hi } => (0..3).all(|a| x[a] - r >= lo[a] && x[a] + r <= hi[a]),
            Region::Cylinder { centre, radius, z_lo, z_hi } => {
                let d = ((x[0] - centre[0]).powi(2) + (x[1] - centre[1]).powi(2)).sqrt();
                d + r <= radius && x[2] - r >= z_lo && x[2] + r <= z_hi
            }
        }
    }

    /// Solid measure of one grain of radius r: pi r^2 (planar) or 4/3 pi r^3.
    pub fn grain_measure(&self, r: f64) -> f64 {
        if self.is_planar() {
            PI * r * r
        } else {
            4.0 / 3.0 * PI * r * r * r
        }
    }
}

/// How many grains a random pack should have.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum PackTarget {
    /// Exactly this many grains.
    Count(usize),
    /// Grains until their total measure reaches this fraction of the region's.
    SolidFraction(f64),
}

/// Random sequential addition of grains with radii uniform in `[r_min, r_max]`.
/// Returns `(centre, radius)` pairs, or an error when `max_attempts` candidates in a row fail.
pub fn random_pack(
    region: &Region,
    r_min: f64,
    r_max: f64,
    target: PackTarget,
    seed: u64,
    max_attempts: usize,
) -> Result<Vec<(V3, f64)>, DemError> {
    if !(r_min > 0.0 && r_max >= r_min) {
        return Err(DemError::Pack(format!("radius range [{r_min}, {r_max}] must satisfy 0 < r_min <= r_max")));
    }
    let mut rng = SplitMix64::new(seed);
    let cell = 2.0 * r_max;
    let key = |x: V3| -> [i64; 3] {
        [(x[0] / cell).floor() as i64, (x[1] / cell).floor() as i64, (x[2] / cell).floor() as i64]
    };
    let mut grid: HashMap<[i64; 3], Vec<usize>> = HashMap::new();
    let mut out: Vec<(V3, f64)> = Vec::new();
    let total = region.measure();
    let mut solid = 0.0;
    let done = |n: usize, solid: f64| match target {
        PackTarget::Count(c) => n >= c,
        PackTarget::SolidFraction(f) => solid >= f * total,
    };
    let mut fails = 0usize;
    while !done(out.len(), solid) {
        let r = rng.range(r_min, r_max);
        let x = region.sample(&mut rng);
        let ok = region.holds(x, r) && {
            let k = key(x);
            let mut free = true;
            'search: for dz in -1..=1 {
                for dy in -1..=1 {
                    for dx in -1..=1 {
                        if let Some(list) = grid.get(&[k[0] + dx, k[1] + dy, k[2] + dz]) {
                            for &g in list {
                                let (y, s) = out[g];
                                let d2 = (x[0] - y[0]).powi(2) + (x[1] - y[1]).powi(2) + (x[2] - y[2]).powi(2);
                                if d2 < (r + s) * (r + s) {
                                    free = false;
                                    break 'search;
                                }
                            }
                        }
                    }
                }
            }
            free
        };
        if ok {
            grid.entry(key(x)).or_default().push(out.len());
            out.push((x, r));
            solid += region.grain_measure(r);
            fails = 0;
        } else {
            fails += 1;
            if fails >= max_attempts {
                return Err(DemError::Pack(format!(
                    "placed {} grains (solid fraction {:.3}) but {max_attempts} candidates in a row overlapped; \
                     random addition jams near 0.55 (disks) or 0.38 (spheres): ask for fewer grains or settle",
                    out.len(),
                    solid / total
                )));
            }
        }
    }
    Ok(out)
}

/// Hexagonal lattice of disks of radius `r` with centre spacing `spacing` inside `region`
/// (planar regions only), one lattice site at the region's centre or low corner.
pub fn hex_lattice(region: &Region, r: f64, spacing: f64) -> Result<Vec<(V3, f64)>, DemError> {
    if spacing < 2.0 * r {
        return Err(DemError::Pack(format!("lattice spacing {spacing} is below the grain diameter {}", 2.0 * r)));
    }
    let (origin, half, z) = match *region {
        Region::Annulus { centre, r_out, z, .. } => (centre, [r_out, r_out], z),
        Region::Rectangle { lo, hi, z } => (lo, [hi[0] - lo[0], hi[1] - lo[1]], z),
        _ => return Err(DemError::Pack("a hexagonal lattice needs a planar region (annulus or rectangle)".into())),
    };
    let dy = spacing * 3f64.sqrt() / 2.0;
    let nx = (half[0] / spacing).ceil() as i64 + 1;
    let ny = (half[1] / dy).ceil() as i64 + 1;
    let mut out = Vec::new();
    for j in -ny..=ny {
        for i in -nx..=nx {
            let x = origin[0] + (i as f64 + 0.5 * (j.rem_euclid(2)) as f64) * spacing;
            let y = origin[1] + j as f64 * dy;
            let p = [x, y, z];
            if region.holds(p, r) {
                out.push((p, r));
            }
        }
    }
    Ok(out)
}

/// Concentric rings of disks of radius `r`: rings at radii `r_in + r + k * spacing` while they fit
/// in the annulus, each ring holding as many disks as fit with centre-to-centre chords >= `spacing`.
pub fn ring_lattice(region: &Region, r: f64, spacing: f64) -> Result<Vec<(V3, f64)>, DemError> {
    let Region::Annulus { centre, r_in, r_out, z } = *region else {
        return Err(DemError::Pack("a ring lattice needs an annulus region".into()));
    };
    if spacing < 2.0 * r {
        return Err(DemError::Pack(format!("ring spacing {spacing} is below the grain diameter {}", 2.0 * r)));
    }
    let mut out = Vec::new();
    let mut rho = r_in + r * (1.0 + 1e-9);
    let mut ring = 0;
    while rho + r <= r_out {
        // Largest count whose chord 2 rho sin(pi / count) is at least the spacing.
        let count =
            if spacing >= 2.0 * rho { 1 } else { ((PI / (spacing / (2.0 * rho)).asin()).floor() as usize).max(1) };
        let phase = if ring % 2 == 1 { PI / count as f64 } else { 0.0 };
        for k in 0..count {
            let t = phase + 2.0 * PI * k as f64 / count as f64;
            out.push(([centre[0] + rho * t.cos(), centre[1] + rho * t.sin(), z], r));
        }
        rho += spacing;
        ring += 1;
    }
    Ok(out)
}

/// Run the system until the mean kinetic energy per grain falls below `ke_per_grain` (J) or
/// `max_steps` steps pass; velocities are zeroed at the end and the start positions reset, so
/// dislocation counts from the settled pack. Returns the steps taken.
pub fn settle(sys: &mut DemSystem, dt: f64, max_steps: usize, ke_per_grain: f64) -> usize {
    let n = sys.grains.len().max(1) as f64;
    let mut steps = 0;
    while steps < max_steps {
        sys.step(dt);
        steps += 1;
        if steps.is_multiple_of(100) && sys.grains.kinetic_energy() / n < ke_per_grain {
            break;
        }
    }
    for i in 0..sys.grains.len() {
        sys.grains.vel[i] = [0.0; 3];
        sys.grains.omega[i] = [0.0; 3];
        sys.grains.start_pos[i] = sys.grains.pos[i];
    }
    sys.invalidate_forces();
    steps
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn random_disks_fill_to_target_without_overlap() {
        let region = Region::Annulus { centre: [0.05, 0.05], r_in: 0.005, r_out: 0.05, z: 0.0005 };
        let pack = random_pack(&region, 0.0025, 0.0025, PackTarget::SolidFraction(0.4), 1, 100_000).unwrap();
        let solid: f64 = pack.iter().map(|&(_, r)| PI * r * r).sum();
        assert!(solid / region.measure() >= 0.4);
        for (a, &(x, r)) in pack.iter().enumerate() {
            assert!(region.holds(x, r));
            for &(y, s) in &pack[a + 1..] {
                assert!(((x[0] - y[0]).powi(2) + (x[1] - y[1]).powi(2)).sqrt() >= r + s);
            }
        }
    }

    #[test]
    fn spheres_in_cylinder_count() {
        let region = Region::Cylinder { centre: [0.0, 0.0], radius: 0.02, z_lo: 0.0, z_hi: 0.04 };
        let pack = random_pack(&region, 0.001, 0.0015, PackTarget::Count(300), 3, 100_000).unwrap();
        assert_eq!(pack.len(), 300);
        assert!(pack.iter().all(|&(x, r)| region.holds(x, r)));
    }

    #[test]
    fn hex_and_ring_lattices_do_not_overlap() {
        let region = Region::Annulus { centre: [0.0, 0.0], r_in: 0.005, r_out: 0.05, z: 0.0 };
        for pack in [hex_lattice(&region, 0.0025, 0.0055).unwrap(), ring_lattice(&region, 0.0025, 0.0055).unwrap()] {
            assert!(pack.len() > 100);
            for (a, &(x, r)) in pack.iter().enumerate() {
                assert!(region.holds(x, r));
                for &(y, s) in &pack[a + 1..] {
                    assert!(((x[0] - y[0]).powi(2) + (x[1] - y[1]).powi(2)).sqrt() >= r + s - 1e-12);
                }
            }
        }
    }

    #[test]
    fn impossible_target_is_an_error() {
        let region = Region::Rectangle { lo: [0.0, 0.0], hi: [0.01, 0.01], z: 0.0 };
        let e = random_pack(&region, 0.001, 0.001, PackTarget::SolidFraction(0.9), 1, 2000).unwrap_err();
        assert!(e.to_string().contains("jams"));
    }
}
