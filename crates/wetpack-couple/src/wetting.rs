//! The contact angle on grains (docs/method.md, section 3, "Contact angle on grains and capillary forces"):
//! the cells whose centre lies inside a grain are handed to the colour's ghost fill with the
//! grain's outward surface normal and contact angle, so that the colour inside every grain is
//! the interface of the fluid around it turned to meet the surface at the grain's angle.

use crate::cover::{surface_normal, Cover};
use wetpack_dem::Grains;
use wetpack_fluid::vof::solid::{GrainCell, GrainSurface};
use wetpack_fluid::FlowDomain;

/// The fluid cells whose centre lies inside a grain, with the surface normal of the grain
/// that holds the centre deepest and that grain's contact angle, into `out`; every grain's
/// surface into `surfaces`.
pub fn grain_cells(
    dom: &FlowDomain,
    cover: &Cover,
    grains: &Grains,
    out: &mut Vec<GrainCell>,
    surfaces: &mut Vec<GrainSurface>,
) {
    let b = &dom.block;
    out.clear();
    surfaces.clear();
    let planar = grains.shape.is_planar();
    surfaces.extend((0..grains.len()).map(|g| GrainSurface {
        centre: grains.pos[g],
        radius: grains.radius[g],
        planar,
    }));
    for r in cover.cells.iter().filter(|r| r.depth < 0.0 && dom.fluid[r.idx]) {
        let g = r.grain as usize;
        let ijk = b.ijk_of(r.idx);
        let normal = surface_normal(grains, g, b.centre(ijk[0], ijk[1], ijk[2]));
        out.push(GrainCell { id: r.idx, ijk, normal, theta: grains.contact_angle[g], group: g as u32 });
    }
}
