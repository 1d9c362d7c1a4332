//! Grain system from a case: the pack, its material, the walls of the box and cylinder rim.

use crate::build::grain_csv::{read_grain_angles, read_grain_csv};
use crate::error::CaseError;
use crate::schema::*;
use std::path::Path;
use wetpack_dem::pack::{hex_lattice, random_pack, ring_lattice, settle, PackTarget, Region};
use wetpack_dem::timestep::DemTimeStep;
use wetpack_dem::vec3::V3;
use wetpack_dem::{ContactOptions, DemParams, DemSystem, Grains, Material, PlateFriction, Shape, Wall};

fn material(name: &str, m: &MaterialSpec) -> Material {
    Material {
        name: name.into(),
        young: m.young,
        poisson: m.poisson,
        restitution: m.restitution,
        friction: m.friction,
        rolling_friction: m.rolling_friction,
    }
}

/// Centres and radii of the case's pack (before settling).
pub fn pack_of(spec: &GrainsSpec, case: &Case, base_dir: &Path) -> Result<Vec<(V3, f64)>, CaseError> {
    let d = &case.domain;
    let z_mid = d.origin[2] + 0.5 * d.size[2];
    let disk = spec.shape == GrainShape::Disk;
    let mut pack = if let Some(list) = &spec.list {
        list.iter().map(|r| ([r[0], r[1], r[2]], r[3])).collect()
    } else if let Some(file) = &spec.file {
        read_grain_csv(&base_dir.join(file)).map_err(|e| CaseError::invalid("grains.file", file, e))?
    } else if let Some(g) = &spec.generator {
        let region = match g.region {
            RegionKind::Annulus => {
                Region::Annulus { centre: g.centre, r_in: g.inner_radius, r_out: g.outer_radius, z: z_mid }
            }
            RegionKind::Rectangle => Region::Rectangle { lo: [g.lo[0], g.lo[1]], hi: [g.hi[0], g.hi[1]], z: z_mid },
            RegionKind::Box => Region::Box { lo: g.lo, hi: g.hi },
            RegionKind::Cylinder => {
                Region::Cylinder { centre: g.centre, radius: g.outer_radius, z_lo: g.lo[2], z_hi: g.hi[2] }
            }
        };
        let spacing = g.spacing.unwrap_or(2.2 * g.radius);
        let r = match g.kind {
            GeneratorKind::Random => {
                let target = match (g.count, g.solid_fraction) {
                    (Some(c), _) => PackTarget::Count(c),
                    (None, Some(f)) => PackTarget::SolidFraction(f),
                    (None, None) => PackTarget::Count(0),
                };
                random_pack(&region, g.radius, g.radius_max.unwrap_or(g.radius), target, g.seed, 200_000)
            }
            GeneratorKind::Hex => hex_lattice(&region, g.radius, spacing),
            GeneratorKind::Ring => ring_lattice(&region, g.radius, spacing),
        };
        let mut pack = r.map_err(|e| {
            CaseError::invalid("grains.generator", format!("{:?}", g.kind).to_lowercase(), e.to_string())
        })?;
        if g.jitter > 0.0 && g.kind != GeneratorKind::Random {
            jitter(&mut pack, g.jitter * 0.5 * (spacing - 2.0 * g.radius), disk, g.seed);
        }
        pack
    } else {
        Vec::new()
    };
    if disk {
        for (x, _) in &mut pack {
            x[2] = z_mid;
        }
    }
    // Every grain must lie in the box.
    for (i, (x, r)) in pack.iter().enumerate() {
        for a in 0..3 {
            if disk && a == 2 {
                continue;
            }
            if x[a] - r < d.origin[a] - 1e-12 || x[a] + r > d.origin[a] + d.size[a] + 1e-12 {
                return Err(CaseError::invalid(
                    format!("grains (grain {i})"),
                    format!("centre {x:?} radius {r}"),
                    "every grain must lie inside the domain box",
                ));
            }
        }
    }
    if let Some(c) = &d.cylinder {
        for (i, (x, r)) in pack.iter().enumerate() {
            let dist = ((x[0] - c.centre[0]).powi(2) + (x[1] - c.centre[1]).powi(2)).sqrt();
            if dist + r > c.radius + OVERLAP_TOLERANCE * r {
                return Err(CaseError::invalid(
                    format!("grains (grain {i})"),
                    format!("centre {x:?} radius {r}"),
                    format!(
                        "the grain crosses the cylinder rim (radius {}) by more than {} % of its radius",
                        c.radius,
                        100.0 * OVERLAP_TOLERANCE
                    ),
                ));
            }
        }
    }
    if let Some((i, j, overlap)) = first_overlap(&pack, disk) {
        return Err(CaseError::invalid(
            format!("grains (grain {i})"),
            format!("centre {:?} radius {}", pack[i].0, pack[i].1),
            format!(
                "it overlaps grain {j} by {overlap:e} m, more than {} % of the smaller radius",
                100.0 * OVERLAP_TOLERANCE
            ),
        ));
    }
    Ok(pack)
}

/// Move every centre by a seeded random offset of length below `reach`, uniform over the disk
/// (in the plane for disks) or the ball of that radius.
fn jitter(pack: &mut [(V3, f64)], reach: f64, disk: bool, seed: u64) {
    let mut rng = wetpack_dem::rng::SplitMix64::new(seed);
    for (x, _) in pack.iter_mut() {
        let d = loop {
            let d = [rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), if disk { 0.0 } else { rng.range(-1.0, 1.0) }];
            if d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < 1.0 {
                break d;
            }
        };
        for a in 0..3 {
            x[a] += reach * d[a];
        }
    }
}

/// Largest overlap of two grains at the start, as a fraction of the smaller radius.
pub const OVERLAP_TOLERANCE: f64 = 0.01;

/// The first pair `(i, j)` (i > j) whose overlap exceeds [`OVERLAP_TOLERANCE`] of the smaller
/// radius, and the overlap; binned on a grid of the largest diameter (disks in the x-y plane).
fn first_overlap(pack: &[(V3, f64)], disk: bool) -> Option<(usize, usize, f64)> {
    let r_max = pack.iter().map(|p| p.1).fold(0.0, f64::max);
    if pack.len() < 2 || !(r_max > 0.0) {
        return None;
    }
    let cell = 2.0 * r_max;
    let key = |x: &V3| {
        let k = |v: f64| (v / cell).floor() as i64;
        (k(x[0]), k(x[1]), if disk { 0 } else { k(x[2]) })
    };
    let mut bins: std::collections::HashMap<(i64, i64, i64), Vec<usize>> = std::collections::HashMap::new();
    for (i, (x, _)) in pack.iter().enumerate() {
        let (a, b, c) = key(x);
        for dz in if disk { 0..=0 } else { -1..=1 } {
            for dy in -1..=1 {
                for dx in -1..=1 {
                    for &j in bins.get(&(a + dx, b + dy, c + dz)).into_iter().flatten() {
                        let (y, rj) = pack[j];
                        let dims = if disk { 2 } else { 3 };
                        let dist = (0..dims).map(|q| (x[q] - y[q]).powi(2)).sum::<f64>().sqrt();
                        let overlap = pack[i].1 + rj - dist;
                        if overlap > OVERLAP_TOLERANCE * pack[i].1.min(rj) {
                            return Some((i, j, overlap));
                        }
                    }
                }
            }
        }
        bins.entry((a, b, c)).or_default().push(i);
    }
    None
}

/// Walls for the grains: every box face (x and y faces only for disks) and the cylinder rim.
pub fn walls_of(case: &Case, disk: bool, material: usize) -> Vec<Wall> {
    let d = &case.domain;
    let mut walls = Vec::new();
    for a in 0..3 {
        if disk && a == 2 {
            continue;
        }
        let faces = case.boundary.faces();
        if faces[2 * a] == BoundaryName::Periodic {
            continue;
        }
        let mut n = [0.0; 3];
        n[a] = 1.0;
        walls.push(Wall::Plane { point: d.origin, normal: n, material });
        let mut p = d.origin;
        p[a] += d.size[a];
        n[a] = -1.0;
        walls.push(Wall::Plane { point: p, normal: n, material });
    }
    if let Some(c) = &d.cylinder {
        walls.push(Wall::CylinderInner { centre: c.centre, radius: c.radius, material });
    }
    walls
}

/// The grain system of a case, settled when the case asks, with its time step.
#[derive(serde::Serialize, serde::Deserialize)]
pub struct BuiltGrains {
    /// The system.
    pub system: DemSystem,
    /// Grain time step, s.
    pub dt: f64,
    /// Time-step estimates.
    pub estimates: Option<DemTimeStep>,
    /// Steps spent settling.
    pub settle_steps: usize,
}

/// Build the grains of a case.
pub fn build_grains(case: &Case, base_dir: &Path) -> Result<Option<BuiltGrains>, CaseError> {
    let Some(spec) = &case.grains else { return Ok(None) };
    let pack = pack_of(spec, case, base_dir)?;
    let shape = match spec.shape {
        GrainShape::Sphere => Shape::Sphere,
        GrainShape::Disk => Shape::Disk { length: spec.length.unwrap_or(case.domain.size[2]) },
    };
    let mut grains = Grains::new(shape);
    for (i, (x, r)) in pack.iter().enumerate() {
        grains
            .push(*x, *r, spec.density, 0)
            .map_err(|e| CaseError::invalid(format!("grains (grain {i})"), r, e.to_string()))?;
    }
    // Contact angles: the file's theta column where it gives one, else wetting.grains.
    let per_grain = match &spec.file {
        Some(file) => {
            read_grain_angles(&base_dir.join(file)).map_err(|e| CaseError::invalid("grains.file", file, e))?
        }
        None => None,
    };
    for (i, a) in grains.contact_angle.iter_mut().enumerate() {
        let deg = per_grain.as_ref().and_then(|t| t.get(i).copied().flatten()).unwrap_or(case.wetting.grains);
        *a = deg.to_radians();
    }
    let materials = vec![
        material("grains", &spec.material),
        material("walls", spec.wall_material.as_ref().unwrap_or(&spec.material)),
    ];
    let params = DemParams {
        gravity: case.physics.gravity,
        skin_fraction: spec.skin_fraction,
        contact: ContactOptions {
            limit_attraction: spec.limit_attraction,
            rolling_resistance: spec.rolling_resistance,
        },
        reorder: true,
        plate_friction: spec.plate_friction.map(|coefficient| PlateFriction {
            coefficient,
            // The disks start in the defending fluid.
            fluid_density: case.fluids.as_ref().map_or(0.0, |f| f.defending.density),
        }),
    };
    let walls = walls_of(case, shape.is_planar(), 1);
    let mut system = DemSystem::new(grains, walls, materials, params)
        .map_err(|e| CaseError::invalid("grains", "material", e.to_string()))?;
    let estimates = DemTimeStep::of(&system, 1.0);
    let dt = case.time.dem_dt.or(estimates.map(|e| e.recommended)).unwrap_or(case.time.dt_max);
    let mut settle_steps = 0;
    if let Some(s) = &spec.settle {
        let g0 = system.params.gravity;
        if let Some(g) = s.gravity {
            system.params.gravity = g;
        }
        settle_steps = settle(&mut system, dt, s.max_steps, s.kinetic_energy);
        system.params.gravity = g0;
        system.time = 0.0;
        system.steps = 0;
    }
    if case.coupling.mode == CouplingMode::Fixed {
        system.grains.fixed.iter_mut().for_each(|f| *f = true);
    }
    Ok(Some(BuiltGrains { system, dt, estimates, settle_steps }))
}
