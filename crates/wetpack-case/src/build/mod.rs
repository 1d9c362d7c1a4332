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
    let mask = mask_of(case, &block);
    let grains = grains::build_grains(case, &loaded.base_dir)?;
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
