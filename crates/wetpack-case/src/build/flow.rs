//! Flow solver from a case: domain, boundaries, mask, inlets, fluid properties.

use crate::error::CaseError;
use crate::schema::*;
use wetpack_fluid::{FlowDomain, FlowParams, FlowSolver, InletShape, InletSpec};
use wetpack_grid::{Block, BoundaryKind, CellMask, Face, FaceBoundaries};

/// The flow solver of a case with a `[fluids]` section (None without one).
///
/// Two-phase transport is not in this version: the domain is filled with the defending fluid,
/// and inlets inject that fluid.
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
    .map_err(|e| CaseError::invalid("inlet / boundary", "as given", e.to_string()))?;
    let t = &case.time;
    let params = FlowParams {
        gravity: case.physics.gravity,
        cfl: t.cfl,
        dt_max: t.dt_max,
        dt_growth: t.dt_growth,
        theta: case.solver.viscous_theta,
        poisson_tol: case.solver.pressure_tol,
        viscous_tol: case.solver.viscous_tol,
    };
    Ok(Some(FlowSolver::new(dom, fl.defending.density, fl.defending.viscosity, params)))
}
