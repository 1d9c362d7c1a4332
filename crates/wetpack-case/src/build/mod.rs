//! Builders: the physics objects a case describes.

pub mod coupled;
pub mod flow;
pub mod grain_csv;
pub mod grains;
pub mod phase;

use crate::error::CaseError;
use crate::load::LoadedCase;
use crate::model::Model;
use crate::run::{block_of, mask_of, RunObserver};

/// The model a case describes, at its start: grains, fluid or both (warnings go to `obs`).
pub fn build_model(loaded: &LoadedCase, obs: &mut dyn RunObserver) -> Result<Model, CaseError> {
    let case = &loaded.case;
    let block = block_of(case)?;
    let grains = grains::build_grains(case, &loaded.base_dir)?;
    // Refused before the grid is allocated.
    fits_this_machine(case, grains.as_ref().map_or(0, |g| g.system.grains.len()))?;
    let mask = mask_of(case, &block);
    let flow = flow::build_flow(case, &block, &mask)?;
    if let Some(g) = &grains {
        if let Some(est) = g.estimates {
            if est.too_large(g.dt) {
                obs.warn(&format!(
                    "time.dem_dt = {:e} s exceeds 20 % of the Rayleigh time ({:e} s); contacts may be unstable",
                    g.dt, est.rayleigh
                ));
            }
        }
        if g.settle_steps > 0 {
            obs.warn(&format!("settled the pack in {} grain steps", g.settle_steps));
        }
    }
    Ok(match (grains, flow) {
        (Some(g), Some(f)) => Model::Coupled(Box::new(coupled::build_coupled(case, g, f))),
        (Some(g), None) => Model::Grains(Box::new(g)),
        (None, Some(f)) => Model::Flow(Box::new(f)),
        (None, None) => {
            return Err(CaseError::invalid("grains / fluids", "both absent", "a case needs [grains], [fluids] or both"))
        }
    })
}

/// Refuse a case whose estimated memory ([`crate::memory::estimate`]) exceeds what this
/// machine has available.
pub fn fits_this_machine(case: &crate::schema::Case, grains: usize) -> Result<(), CaseError> {
    let need = crate::memory::estimate(case, grains);
    match crate::memory::available_bytes() {
        Some(have) if need.bytes > have as f64 => {
            let gib = |b: f64| b / (1024.0 * 1024.0 * 1024.0);
            let n = case.domain.cells;
            Err(CaseError::invalid(
                "domain.cells",
                format!("{n:?} ({} cells)", n.iter().product::<usize>()),
                format!(
                    "the run needs about {:.1} GiB of memory ({:.0} bytes per cell) and this machine has {:.1} GiB available; use fewer cells",
                    gib(need.bytes),
                    need.per_cell,
                    gib(have as f64)
                ),
            ))
        }
        _ => Ok(()),
    }
}
