//! Grains and fluid of one case coupled by the fictitious-domain method.

use crate::build::grains::BuiltGrains;
use crate::schema::{Case, CouplingMode, ForcingName};
use wetpack_couple::forcing::ForcingKind;
use wetpack_couple::{CoupledSystem, CouplingParams, Mobility};
use wetpack_fluid::FlowSolver;

/// The coupling knobs of a case.
pub fn coupling_params(case: &Case) -> CouplingParams {
    let c = &case.coupling;
    CouplingParams {
        mobility: match c.mode {
            CouplingMode::None => Mobility::Uncoupled,
            CouplingMode::Fixed => Mobility::Fixed,
            CouplingMode::Mobile => Mobility::Mobile,
        },
        forcing_iterations: c.forcing_iterations,
        dem_steps: c.dem_steps,
        forcing: match c.forcing {
            ForcingName::Ghost => ForcingKind::Ghost,
            ForcingName::Fraction => ForcingKind::Fraction,
        },
        implicit: c.implicit,
        grain_cfl: c.grain_cfl,
        grain_wetting: true,
        contact_slip: c.contact_slip,
    }
}

/// Couple the built grains and flow of `case`.
pub fn build_coupled(case: &Case, grains: BuiltGrains, flow: FlowSolver) -> CoupledSystem {
    CoupledSystem::new(flow, grains.system, grains.dt, coupling_params(case))
}
