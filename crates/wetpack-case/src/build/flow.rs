//! Flow solver from a case: domain, boundaries, mask, inlets, fluid properties.

use crate::build::phase::initial_colour;
use crate::error::CaseError;
use crate::schema::*;
use wetpack_fluid::{FlowDomain, FlowParams, FlowSolver, InletShape, InletSpec};
use wetpack_grid::{Block, BoundaryKind, CellMask, Face, FaceBoundaries};

/// The flow solver of a case with a `[fluids]` section (None without one). A two-phase case
/// ([`Case::is_two_phase`]) starts with phase 1 in its `initial_phase` regions, injects each
/// inlet's phase and carries the walls' contact angles; otherwise the defending fluid fills
/// the domain.
pub fn build_flow(case: &Case, block: &Block, mask: &CellMask) -> Result<Option<FlowSolver>, CaseError> {
    let Some(fl) = &case.fluids else { return Ok(None) };
    let b = &case.boundary;
    let p_out = b.outlet_pressure;
    let kind = |n: BoundaryName| match n {
        BoundaryName::Wall => BoundaryKind::Wall,
        BoundaryName::Slip => BoundaryKind::Slip,
        BoundaryName::Outlet => BoundaryKind::Outlet { pressure: p_out },
        BoundaryName::Periodic => BoundaryKind::Periodic,
    };
    let faces = b.faces().map(kind);
    let mut inlets = Vec::new();
    for (k, inlet) in case.inlet.iter().enumerate() {
        let face = Face::ALL
            .into_iter()
            .find(|f| f.name() == inlet.face)
            .ok_or_else(|| CaseError::invalid(format!("inlet[{k}].face"), &inlet.face, "a face name"))?;
        let shape = match inlet.shape {
            crate::schema::InletShape::Disk => InletShape::Disk { centre: inlet.centre, radius: inlet.radius },
            crate::schema::InletShape::Rectangle => InletShape::Rectangle { centre: inlet.centre, size: inlet.size },
        };
        inlets.push(InletSpec { face, shape, flow_rate: inlet.flow_rate });
    }
    let rim_outlet = case.domain.cylinder.is_some() && b.rim == BoundaryName::Outlet;
    let dom = FlowDomain::new(
        block.clone(),
        FaceBoundaries(faces),
        b.wall_velocity.faces(),
        mask,
        rim_outlet,
        &inlets,
        p_out,
    )
    .and_then(|d| match case.domain.averaged_gap() {
        Some(gap) => d.with_gap(gap),
        None => Ok(d),
    })
    .map_err(|e| CaseError::invalid("inlet / boundary", "as given", e.to_string()))?;
    let dom = if case.domain.resolved_gap() {
        dom.with_resolved_gap().map_err(|e| CaseError::invalid("domain.gap.model", "\"resolved\"", e.to_string()))?
    } else {
        dom
    };
    let t = &case.time;
    let params = FlowParams {
        gravity: case.physics.gravity,
        cfl: t.cfl,
        dt_max: t.dt_max,
        dt_growth: t.dt_growth,
        theta: case.solver.theta(case.is_two_phase()),
        poisson_tol: case.solver.pressure_tol,
        viscous_tol: case.solver.viscous_tol,
    };
    let mut solver = FlowSolver::new(dom, fl.defending.density, fl.defending.viscosity, params);
    if case.is_two_phase() {
        let mut c = initial_colour(block, &case.initial_phase);
        for (v, fluid) in c.iter_mut().zip(&solver.dom.fluid) {
            if !fluid {
                *v = 0.0;
            }
        }
        solver.set_two_phase(
            c,
            [fl.invading.density, fl.defending.density],
            [fl.invading.viscosity, fl.defending.viscosity],
            fl.surface_tension,
        );
        solver.set_wall_angles(wall_angles(case));
        let [lo, hi] = plate_angles(case);
        solver.set_plate_angles(lo, hi);
        // The rim of a cylindrical cell, when it is a wall: normal towards the axis.
        if let (Some(cyl), BoundaryName::Wall) = (&case.domain.cylinder, case.boundary.rim) {
            let deg = case.wetting.rim.unwrap_or(case.wetting.walls);
            if deg != 90.0 {
                let centre = cyl.centre;
                solver.set_solid_angle(deg.to_radians(), &|x| {
                    let (dx, dy) = (centre[0] - x[0], centre[1] - x[1]);
                    let l = (dx * dx + dy * dy).sqrt().max(f64::MIN_POSITIVE);
                    [dx / l, dy / l, 0.0]
                });
            }
        }
        let colours: Vec<f64> = case.inlet.iter().map(|i| if i.phase == 1 { 1.0 } else { 0.0 }).collect();
        solver.set_inlet_colours(&colours);
    }
    Ok(Some(solver))
}

/// Contact angles of the plates z_min and z_max in radians (their overrides or
/// `wetting.walls`), which a gap-averaged case turns into the meniscus across the gap.
pub fn plate_angles(case: &Case) -> [f64; 2] {
    let w = &case.wetting;
    [w.z_min.unwrap_or(w.walls).to_radians(), w.z_max.unwrap_or(w.walls).to_radians()]
}

/// Contact angle of each box face in radians (`Face::ALL` order): the face's override or
/// `wetting.walls` on wall faces, None where it is 90 degrees or the face is not a wall.
pub fn wall_angles(case: &Case) -> [Option<f64>; 6] {
    let w = &case.wetting;
    let over = [w.x_min, w.x_max, w.y_min, w.y_max, w.z_min, w.z_max];
    let faces = case.boundary.faces();
    std::array::from_fn(|f| {
        let deg = over[f].unwrap_or(w.walls);
        (faces[f] == BoundaryName::Wall && deg != 90.0).then(|| deg.to_radians())
    })
}
