//! The contact angle on grains (docs/method.md, section 3, "Contact angle on grains and capillary forces"):
//! the cells whose centre lies inside a grain are handed to the colour's ghost fill with the
//! grain's outward surface normal and contact angle, so that the colour inside every grain is
//! the interface of the fluid around it turned to meet the surface at the grain's angle.

use crate::cover::Cover;
use wetpack_dem::Grains;
use wetpack_fluid::vof::solid::{GrainCell, GrainSurface};
use wetpack_fluid::FlowDomain;

/// The fluid cells whose centre lies inside a grain, with the grain that holds the centre
/// deepest (whose surface gives the cell its normal) and that grain's contact angle, into
/// `out`; every grain's surface into `surfaces`.
pub fn grain_cells(
    dom: &FlowDomain,
    cover: &Cover,
    grains: &Grains,
    out: &mut Vec<GrainCell>,
    surfaces: &mut Vec<GrainSurface>,
) {
    out.clear();
    surfaces.clear();
    let planar = grains.shape.is_planar();
    surfaces.extend((0..grains.len()).map(|g| GrainSurface {
        centre: grains.pos[g],
        radius: grains.radius[g],
        planar,
    }));
    for r in cover.cells.iter().filter(|r| r.depth < 0.0 && dom.fluid[r.idx as usize]) {
        let g = r.grain as usize;
        out.push(GrainCell { id: r.idx as usize, theta: grains.contact_angle[g], group: g as u32 });
    }
}
