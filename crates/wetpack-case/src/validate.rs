//! Range checks of a parsed case. Each check names the key, the value and what is allowed.

use crate::error::CaseError;
use crate::schema::*;
use std::path::Path;
use wetpack_grid::{Block, GridError};

fn positive(key: &str, v: f64) -> Result<(), CaseError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(CaseError::invalid(key, v, "must be a finite number > 0"))
    }
}

fn non_negative(key: &str, v: f64) -> Result<(), CaseError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(CaseError::invalid(key, v, "must be a finite number >= 0"))
    }
}

fn angle(key: &str, v: f64) -> Result<(), CaseError> {
    if (5.0..=175.0).contains(&v) {
        Ok(())
    } else {
        Err(CaseError::invalid(key, v, "contact angles are degrees in [5, 175], measured through phase 1"))
    }
}

/// Validate a whole case; `base_dir` resolves relative file names.
pub fn validate(case: &Case, base_dir: &Path) -> Result<(), CaseError> {
    let d = &case.domain;
    for (a, axis) in ['x', 'y', 'z'].iter().enumerate() {
        positive(&format!("domain.size[{a}] ({axis})"), d.size[a])?;
        if d.cells[a] == 0 {
            return Err(CaseError::invalid(format!("domain.cells[{a}] ({axis})"), 0, "must be at least 1"));
        }
        if !d.origin[a].is_finite() {
            return Err(CaseError::invalid(format!("domain.origin[{a}]"), d.origin[a], "must be finite"));
        }
    }
    let cells: usize = d.cells.iter().product();
    if cells > 2_000_000_000 {
        return Err(CaseError::invalid("domain.cells", format!("{:?}", d.cells), "at most 2e9 cells in total"));
    }
    if let Some(g) = &d.gap {
        if let Some(t) = g.thickness {
            positive("domain.gap.thickness", t)?;
        }
        if g.model == GapModel::Resolved {
            if d.cells[2] < 2 {
                return Err(CaseError::invalid(
                    "domain.cells[2] (z)",
                    d.cells[2],
                    "at least 2 with domain.gap.model = \"resolved\" (the grid resolves the gap)",
                ));
            }
            let b = &case.boundary;
            for (key, face) in [("boundary.z_min", b.z_min), ("boundary.z_max", b.z_max)] {
                if face != BoundaryName::Wall {
                    return Err(CaseError::invalid(
                        key,
                        format!("{face:?}").to_lowercase(),
                        "\"wall\" with domain.gap.model = \"resolved\" (the plates are no-slip walls)",
                    ));
                }
            }
        }
        if g.model == GapModel::Averaged {
            if d.cells[2] != 1 {
                return Err(CaseError::invalid(
                    "domain.cells[2] (z)",
                    d.cells[2],
                    "1 with domain.gap.model = \"averaged\" (one layer of cells stands for the gap)",
                ));
            }
            if let Some(t) = g.thickness {
                if ((t - d.size[2]) / d.size[2]).abs() > 1e-9 {
                    return Err(CaseError::invalid(
                        "domain.gap.thickness",
                        t,
                        format!("the plate spacing domain.size[2] = {} (or leave it out)", d.size[2]),
                    ));
                }
            }
        }
    }
    match Block::single(d.grid_size(), d.cells, d.origin) {
        Err(GridError::NonCubic { hx, hy, hz }) => {
            return Err(CaseError::invalid(
                "domain.cells",
                format!("{:?}", d.cells),
                format!("cells must be cubic: size/cells gives {hx:e}, {hy:e}, {hz:e} m"),
            ))
        }
        Err(e) => return Err(CaseError::invalid("domain", format!("{:?}", d.cells), e.to_string())),
        Ok(_) => {}
    }
    if let Some(c) = &d.cylinder {
        positive("domain.cylinder.radius", c.radius)?;
        for a in 0..2 {
            if c.centre[a] - c.radius < d.origin[a] - 1e-12 || c.centre[a] + c.radius > d.origin[a] + d.size[a] + 1e-12
            {
                return Err(CaseError::invalid(
                    "domain.cylinder",
                    format!("centre {:?} radius {}", c.centre, c.radius),
                    "the cylinder must lie inside the box in x and y",
                ));
            }
        }
    }

    let b = &case.boundary;
    let names = ["x_min", "x_max", "y_min", "y_max", "z_min", "z_max"];
    let faces = b.faces();
    for a in 0..3 {
        let (lo, hi) = (faces[2 * a], faces[2 * a + 1]);
        if (lo == BoundaryName::Periodic) != (hi == BoundaryName::Periodic) {
            return Err(CaseError::invalid(
                format!("boundary.{}", names[2 * a]),
                format!("{lo:?} with {} = {hi:?}", names[2 * a + 1]).to_lowercase(),
                "periodic faces come in pairs: set both faces of the axis to periodic",
            ));
        }
    }
    if b.rim != BoundaryName::Wall && d.cylinder.is_none() {
        return Err(CaseError::invalid(
            "boundary.rim",
            format!("{:?}", b.rim).to_lowercase(),
            "a rim needs domain.cylinder",
        ));
    }
    if b.rim == BoundaryName::Periodic {
        return Err(CaseError::invalid("boundary.rim", "periodic", "the rim is wall, slip or outlet"));
    }
    if !b.outlet_pressure.is_finite() {
        return Err(CaseError::invalid("boundary.outlet_pressure", b.outlet_pressure, "must be finite"));
    }

    for (k, inlet) in case.inlet.iter().enumerate() {
        let key = |s: &str| format!("inlet[{k}].{s}");
        let Some(f) = names.iter().position(|n| *n == inlet.face) else {
            return Err(CaseError::invalid(
                key("face"),
                &inlet.face,
                "one of x_min, x_max, y_min, y_max, z_min, z_max",
            ));
        };
        if faces[f] != BoundaryName::Wall && faces[f] != BoundaryName::Slip {
            return Err(CaseError::invalid(
                key("face"),
                &inlet.face,
                "an inlet patch sits on a wall or slip face; that face is an outlet or periodic",
            ));
        }
        if f >= 4 && d.cells[2] == 1 && d.averaged_gap().is_none() {
            return Err(CaseError::invalid(
                key("face"),
                &inlet.face,
                "an in-plane face on a 2D grid (x_min, x_max, y_min, y_max); an inlet on a plate needs \
                 cells across the gap or domain.gap.model = \"averaged\"",
            ));
        }
        positive(&key("flow_rate"), inlet.flow_rate)?;
        match inlet.shape {
            InletShape::Disk => positive(&key("radius"), inlet.radius)?,
            InletShape::Rectangle => {
                positive(&key("size[0]"), inlet.size[0])?;
                positive(&key("size[1]"), inlet.size[1])?;
            }
        }
        if inlet.phase != 1 && inlet.phase != 2 {
            return Err(CaseError::invalid(key("phase"), inlet.phase, "1 (invading) or 2 (defending)"));
        }
        let axis = f / 2;
        let plane: Vec<usize> = (0..3).filter(|&a| a != axis).collect();
        for (q, &a) in plane.iter().enumerate() {
            let half = match inlet.shape {
                InletShape::Disk => inlet.radius,
                InletShape::Rectangle => 0.5 * inlet.size[q],
            };
            if inlet.centre[q] - half < d.origin[a] - 1e-12 || inlet.centre[q] + half > d.origin[a] + d.size[a] + 1e-12
            {
                return Err(CaseError::invalid(
                    key("centre"),
                    format!("{:?}", inlet.centre),
                    "the patch must lie on its face",
                ));
            }
        }
    }

    if let Some(fl) = &case.fluids {
        for (name, f) in [("invading", &fl.invading), ("defending", &fl.defending)] {
            positive(&format!("fluids.{name}.density"), f.density)?;
            positive(&format!("fluids.{name}.viscosity"), f.viscosity)?;
        }
        non_negative("fluids.surface_tension", fl.surface_tension)?;
    }
    for (k, r) in case.initial_phase.iter().enumerate() {
        let key = |s: &str| format!("initial_phase[{k}].{s}");
        if case.fluids.is_none() {
            return Err(CaseError::invalid(
                format!("initial_phase[{k}]"),
                "a region",
                "phase regions need a [fluids] section",
            ));
        }
        match r {
            PhaseRegion::Sphere { radius, .. } | PhaseRegion::Cylinder { radius, .. } => {
                positive(&key("radius"), *radius)?
            }
            PhaseRegion::Box { min, max } => {
                if (0..3).any(|a| min[a] >= max[a]) {
                    return Err(CaseError::invalid(
                        key("max"),
                        format!("{max:?}"),
                        format!("above min = {min:?} on every axis"),
                    ));
                }
            }
            PhaseRegion::HalfSpace { normal, .. } => {
                if normal.iter().all(|v| *v == 0.0) || normal.iter().any(|v| !v.is_finite()) {
                    return Err(CaseError::invalid(key("normal"), format!("{normal:?}"), "a finite, non-zero vector"));
                }
            }
        }
        if let PhaseRegion::Cylinder { z_range: Some(z), .. } = r {
            if z[0] >= z[1] {
                return Err(CaseError::invalid(
                    key("z_range"),
                    format!("{z:?}"),
                    "[z_low, z_high] with z_low < z_high",
                ));
            }
        }
    }
    if !case.inlet.is_empty() && case.fluids.is_none() {
        return Err(CaseError::invalid(
            "inlet",
            format!("{} patches", case.inlet.len()),
            "inlets need a [fluids] section",
        ));
    }

    let w = &case.wetting;
    angle("wetting.walls", w.walls)?;
    angle("wetting.grains", w.grains)?;
    for (n, v) in names.iter().zip([w.x_min, w.x_max, w.y_min, w.y_max, w.z_min, w.z_max]) {
        if let Some(v) = v {
            angle(&format!("wetting.{n}"), v)?;
        }
    }
    if let Some(v) = w.rim {
        angle("wetting.rim", v)?;
    }
    for (a, g) in case.physics.gravity.iter().enumerate() {
        if !g.is_finite() {
            return Err(CaseError::invalid(format!("physics.gravity[{a}]"), g, "must be finite"));
        }
    }

    let t = &case.time;
    positive("time.end", t.end)?;
    positive("time.dt_max", t.dt_max)?;
    if !(t.cfl > 0.0 && t.cfl <= 0.5) {
        return Err(CaseError::invalid("time.cfl", t.cfl, "must lie in (0, 0.5]"));
    }
    if !(t.dt_growth >= 1.0 && t.dt_growth.is_finite()) {
        return Err(CaseError::invalid("time.dt_growth", t.dt_growth, "must be >= 1"));
    }
    if let Some(v) = t.dem_dt {
        positive("time.dem_dt", v)?;
    }
    if let Some(v) = t.dt {
        positive("time.dt", v)?;
    }

    if let Some(g) = &case.grains {
        validate_grains(g, case, base_dir)?;
    } else if case.coupling.mode != CouplingMode::None {
        return Err(CaseError::invalid(
            "coupling.mode",
            format!("{:?}", case.coupling.mode).to_lowercase(),
            "fixed and mobile need a [grains] section",
        ));
    }
    if case.grains.is_none() && case.fluids.is_none() {
        return Err(CaseError::invalid("grains / fluids", "both absent", "a case needs [grains], [fluids] or both"));
    }

    let sv = &case.solver;
    for (k, v) in [("solver.pressure_tol", sv.pressure_tol), ("solver.viscous_tol", sv.viscous_tol)] {
        if !(v > 0.0 && v < 1.0) {
            return Err(CaseError::invalid(k, v, "must lie in (0, 1)"));
        }
    }
    if let Some(theta) = sv.viscous_theta.filter(|t| !(0.5..=1.0).contains(t)) {
        return Err(CaseError::invalid("solver.viscous_theta", theta, "must lie in [0.5, 1]"));
    }
    for (n, v) in names.iter().zip(b.wall_velocity.faces()) {
        if v.iter().any(|x| !x.is_finite()) {
            return Err(CaseError::invalid(format!("boundary.wall_velocity.{n}"), format!("{v:?}"), "must be finite"));
        }
    }
    if let (Some(_), Some(g)) = (&case.fluids, &case.grains) {
        let cp = &case.coupling;
        if cp.forcing_iterations == 0 {
            return Err(CaseError::invalid("coupling.forcing_iterations", 0, "must be >= 1"));
        }
        if !(cp.grain_cfl > 0.0 && cp.grain_cfl <= 1.0) {
            return Err(CaseError::invalid("coupling.grain_cfl", cp.grain_cfl, "must lie in (0, 1]"));
        }
        if !(cp.contact_slip >= 0.0 && cp.contact_slip.is_finite()) {
            return Err(CaseError::invalid(
                "coupling.contact_slip",
                cp.contact_slip,
                "must be finite and >= 0 (cells)",
            ));
        }
        if cp.dem_steps == Some(0) {
            return Err(CaseError::invalid("coupling.dem_steps", 0, "must be >= 1"));
        }
        let two_d = d.cells[2] == 1;
        if g.shape == GrainShape::Sphere && two_d && cp.mode != CouplingMode::None {
            return Err(CaseError::invalid(
                "grains.shape",
                "sphere",
                "spheres in a fluid need a 3D grid (domain.cells[2] > 1); use disks on a 2D grid",
            ));
        }
        if let (GrainShape::Disk, Some(l)) = (g.shape, g.length) {
            if cp.mode != CouplingMode::None && ((l - d.size[2]) / d.size[2]).abs() > 1e-9 {
                return Err(CaseError::invalid(
                    "grains.length",
                    l,
                    format!("disks in a fluid span the gap: leave it out or set it to domain.size[2] = {}", d.size[2]),
                ));
            }
        }
    }
    if case.fluids.is_some() {
        let has_outlet =
            b.faces().contains(&BoundaryName::Outlet) || (d.cylinder.is_some() && b.rim == BoundaryName::Outlet);
        if !case.inlet.is_empty() && !has_outlet {
            return Err(CaseError::invalid(
                "inlet",
                format!("{} patches", case.inlet.len()),
                "injection needs an outlet face or an outlet rim",
            ));
        }
    }
    let o = &case.output;
    positive("output.interval", o.interval)?;
    if let Some(t) = o.series_interval {
        positive("output.series_interval", t)?;
    }
    if let Some(t) = o.checkpoint_interval {
        positive("output.checkpoint_interval", t)?;
    }
    if let Some(t) = o.checkpoint_wall_interval {
        positive("output.checkpoint_wall_interval", t)?;
    }
    if o.view == View::Side && case.domain.cells[2] < 2 {
        return Err(CaseError::invalid(
            "output.view",
            "side",
            "the side view is the x-z slice at mid-y and needs more than one cell along z (use \"top\" on a 2D grid)",
        ));
    }
    for f in &o.fields {
        if matches!(f.as_str(), "colour" | "curvature") && !case.is_two_phase() {
            return Err(CaseError::invalid(
                "output.fields",
                f,
                "colour and curvature need two phases: [fluids] with initial_phase regions or a phase-1 inlet",
            ));
        }
        let fluid_field = matches!(f.as_str(), "velocity" | "pressure" | "divergence");
        if fluid_field && case.fluids.is_none() {
            return Err(CaseError::invalid(
                "output.fields",
                f,
                "velocity, pressure and divergence need a [fluids] section",
            ));
        }
        if !FIELD_NAMES.contains(&f.as_str()) {
            return Err(CaseError::invalid("output.fields", f, format!("one of {}", FIELD_NAMES.join(", "))));
        }
    }
    Ok(())
}

fn validate_material(key: &str, m: &MaterialSpec) -> Result<(), CaseError> {
    positive(&format!("{key}.young"), m.young)?;
    if !(m.poisson > -1.0 && m.poisson < 0.5) {
        return Err(CaseError::invalid(format!("{key}.poisson"), m.poisson, "must lie in (-1, 0.5)"));
    }
    if !(m.restitution > 0.0 && m.restitution <= 1.0) {
        return Err(CaseError::invalid(format!("{key}.restitution"), m.restitution, "must lie in (0, 1]"));
    }
    non_negative(&format!("{key}.friction"), m.friction)?;
    non_negative(&format!("{key}.rolling_friction"), m.rolling_friction)
}

fn validate_grains(g: &GrainsSpec, case: &Case, base_dir: &Path) -> Result<(), CaseError> {
    positive("grains.density", g.density)?;
    // The grain engine has no periodic images: a settling pack, which fills the box, would
    // leave through a periodic face (no wall holds it) and miss its contacts across it.
    let names = ["x_min", "x_max", "y_min", "y_max", "z_min", "z_max"];
    let disk = g.shape == GrainShape::Disk;
    let periodic = (0..3).find(|&a| case.boundary.faces()[2 * a] == BoundaryName::Periodic && !(disk && a == 2));
    if let (Some(a), Some(_)) = (periodic, &g.settle) {
        return Err(CaseError::invalid(
            format!("boundary.{}", names[2 * a]),
            "periodic",
            "grains.settle needs walls, not periodic faces, across the grains' plane: the grain engine has no periodic images (grains that do not reach a periodic face may move; a settling pack fills the box)",
        ));
    }
    if let Some(l) = g.length {
        positive("grains.length", l)?;
    }
    validate_material("grains.material", &g.material)?;
    if let Some(m) = &g.wall_material {
        validate_material("grains.wall_material", m)?;
    }
    if let Some(mu) = g.plate_friction {
        if !(mu.is_finite() && mu >= 0.0) {
            return Err(CaseError::invalid("grains.plate_friction", mu, "must be >= 0"));
        }
        if g.shape != GrainShape::Disk {
            return Err(CaseError::invalid(
                "grains.plate_friction",
                mu,
                "applies to disks between plates only (grains.shape = \"disk\")",
            ));
        }
        if case.physics.gravity[2] == 0.0 && mu > 0.0 {
            return Err(CaseError::invalid(
                "grains.plate_friction",
                mu,
                "needs gravity normal to the plates, which presses the disks on them (physics.gravity = [0, 0, -9.81])",
            ));
        }
    }
    if !(g.skin_fraction > 0.0 && g.skin_fraction <= 2.0) {
        return Err(CaseError::invalid("grains.skin_fraction", g.skin_fraction, "must lie in (0, 2]"));
    }
    let sources = [g.list.is_some(), g.file.is_some(), g.generator.is_some()].iter().filter(|&&s| s).count();
    if sources != 1 {
        return Err(CaseError::invalid(
            "grains",
            format!("{sources} sources"),
            "give exactly one of grains.list, grains.file, grains.generator",
        ));
    }
    if let Some(list) = &g.list {
        for (i, row) in list.iter().enumerate() {
            if row.iter().any(|v| !v.is_finite()) || row[3] <= 0.0 {
                return Err(CaseError::invalid(
                    format!("grains.list[{i}]"),
                    format!("{row:?}"),
                    "[x, y, z, radius] with radius > 0",
                ));
            }
        }
    }
    if let Some(file) = &g.file {
        crate::build::grain_csv::read_grain_csv(&base_dir.join(file))
            .map_err(|e| CaseError::invalid("grains.file", file, e))?;
        crate::build::grain_csv::read_grain_angles(&base_dir.join(file))
            .map_err(|e| CaseError::invalid("grains.file", file, e))?;
    }
    if let Some(gen) = &g.generator {
        positive("grains.generator.radius", gen.radius)?;
        if let Some(rm) = gen.radius_max {
            if rm < gen.radius {
                return Err(CaseError::invalid(
                    "grains.generator.radius_max",
                    rm,
                    "must be >= grains.generator.radius",
                ));
            }
        }
        let planar = matches!(gen.region, RegionKind::Annulus | RegionKind::Rectangle);
        if planar != (g.shape == GrainShape::Disk) {
            return Err(CaseError::invalid(
                "grains.generator.region",
                format!("{:?}", gen.region).to_lowercase(),
                "disks use annulus or rectangle regions; spheres use box or cylinder",
            ));
        }
        match gen.region {
            RegionKind::Annulus | RegionKind::Cylinder => {
                positive("grains.generator.outer_radius", gen.outer_radius)?;
                if !(gen.inner_radius >= 0.0 && gen.inner_radius < gen.outer_radius) {
                    return Err(CaseError::invalid(
                        "grains.generator.inner_radius",
                        gen.inner_radius,
                        "must lie in [0, outer_radius)",
                    ));
                }
            }
            RegionKind::Box | RegionKind::Rectangle => {
                let dims = if planar { 2 } else { 3 };
                for a in 0..dims {
                    if !(gen.hi[a] > gen.lo[a]) {
                        return Err(CaseError::invalid(
                            "grains.generator.hi",
                            format!("{:?}", gen.hi),
                            "must exceed lo on every axis",
                        ));
                    }
                }
            }
        }
        match gen.kind {
            GeneratorKind::Random => match (gen.count, gen.solid_fraction) {
                (Some(0), _) => return Err(CaseError::invalid("grains.generator.count", 0, "must be >= 1")),
                (Some(_), None) => {}
                (None, Some(f)) if f > 0.0 && f < 1.0 => {}
                (None, Some(f)) => {
                    return Err(CaseError::invalid("grains.generator.solid_fraction", f, "must lie in (0, 1)"))
                }
                _ => {
                    return Err(CaseError::invalid(
                        "grains.generator",
                        "count and solid_fraction",
                        "a random pack takes exactly one of count, solid_fraction",
                    ))
                }
            },
            GeneratorKind::Hex | GeneratorKind::Ring => {
                if !planar {
                    return Err(CaseError::invalid(
                        "grains.generator.kind",
                        format!("{:?}", gen.kind).to_lowercase(),
                        "lattices are for disks",
                    ));
                }
                if gen.kind == GeneratorKind::Ring && gen.region != RegionKind::Annulus {
                    return Err(CaseError::invalid(
                        "grains.generator.region",
                        format!("{:?}", gen.region).to_lowercase(),
                        "ring lattices need an annulus",
                    ));
                }
                if !(0.0..1.0).contains(&gen.jitter) {
                    return Err(CaseError::invalid(
                        "grains.generator.jitter",
                        gen.jitter,
                        "must lie in [0, 1): a fraction of half the gap between lattice neighbours",
                    ));
                }
                if let Some(s) = gen.spacing {
                    if !(s >= 2.0 * gen.radius) {
                        return Err(CaseError::invalid(
                            "grains.generator.spacing",
                            s,
                            "must be at least the grain diameter",
                        ));
                    }
                }
            }
        }
    }
    if let Some(s) = &g.settle {
        if s.max_steps == 0 {
            return Err(CaseError::invalid("grains.settle.max_steps", 0, "must be >= 1"));
        }
        positive("grains.settle.kinetic_energy", s.kinetic_energy)?;
    }
    let _ = case;
    Ok(())
}
