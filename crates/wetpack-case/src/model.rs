//! What a run advances: grains alone, fluid alone, or both, behind one stepping interface.
//!
//! The model owns the one clock of the run: the driver reads [`Model::time`] and
//! [`Model::steps`] and never counts on its own.

use crate::build::grains::BuiltGrains;
use wetpack_couple::{solid_fraction, CoupledSystem, SolidFractionScratch};
use wetpack_dem::DemSystem;
use wetpack_fluid::{FlowSolver, StepStats};
use wetpack_grid::Block;

/// The physics of one run.
#[derive(serde::Serialize, serde::Deserialize)]
pub enum Model {
    /// Grains alone (no `[fluids]`).
    Grains(Box<BuiltGrains>),
    /// Fluid alone (no `[grains]`).
    Flow(Box<FlowSolver>),
    /// Grains and fluid in one box (`coupling.mode` none, fixed or mobile).
    Coupled(Box<CoupledSystem>),
}

impl Model {
    /// The time step the model would take now, s (`fixed`: the case's fixed flow step).
    pub fn next_dt(&self, fixed: Option<f64>) -> f64 {
        match self {
            Model::Grains(g) => g.dt,
            Model::Flow(f) => fixed.unwrap_or_else(|| f.stable_dt(f64::MAX)),
            Model::Coupled(c) => fixed.unwrap_or_else(|| c.stable_dt()),
        }
    }

    /// True when several steps may go in one fused call of [`Model::advance`].
    pub fn batches(&self) -> bool {
        matches!(self, Model::Grains(_))
    }

    /// Take `count` steps of `dt` (more than one only where [`Model::batches`]); the flow's
    /// solver statistics of the last step, if there is a flow.
    pub fn advance(&mut self, dt: f64, count: usize) -> Option<StepStats> {
        match self {
            Model::Grains(g) => {
                g.system.advance(dt, count);
                None
            }
            Model::Flow(f) => Some(f.step(dt)),
            Model::Coupled(c) => Some(c.step(dt).flow),
        }
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        match self {
            Model::Grains(g) => g.system.time,
            Model::Flow(f) => f.time,
            Model::Coupled(c) => c.flow.time,
        }
    }

    /// Steps taken (grain steps without a fluid, fluid steps with one).
    pub fn steps(&self) -> u64 {
        match self {
            Model::Grains(g) => g.system.steps,
            Model::Flow(f) => f.steps,
            Model::Coupled(c) => c.flow.steps,
        }
    }

    /// The grains, if any.
    pub fn grains(&self) -> Option<&DemSystem> {
        match self {
            Model::Grains(g) => Some(&g.system),
            Model::Coupled(c) => Some(&c.dem),
            Model::Flow(_) => None,
        }
    }

    /// The grains, mutably, if any.
    pub fn grains_mut(&mut self) -> Option<&mut DemSystem> {
        match self {
            Model::Grains(g) => Some(&mut g.system),
            Model::Coupled(c) => Some(&mut c.dem),
            Model::Flow(_) => None,
        }
    }

    /// The fluid, if any.
    pub fn flow(&self) -> Option<&FlowSolver> {
        match self {
            Model::Flow(f) => Some(f),
            Model::Coupled(c) => Some(&c.flow),
            Model::Grains(_) => None,
        }
    }

    /// max |div u| over the fluid (outside the grains in a coupled run), 1/s; None without one.
    pub fn max_divergence(&self) -> Option<f64> {
        match self {
            Model::Coupled(c) if self.is_coupled() => Some(c.max_fluid_divergence()),
            _ => self.flow().map(|f| f.max_divergence()),
        }
    }

    /// True when grains and fluid act on each other.
    pub fn is_coupled(&self) -> bool {
        matches!(self, Model::Coupled(c) if c.params.mobility != wetpack_couple::Mobility::Uncoupled)
    }

    /// The grains' solid fraction of every cell into `lambda` (padded layout): the coupling's
    /// own where it tracks the grains, else computed afresh. False without grains.
    pub fn solid_fraction(&self, block: &Block, lambda: &mut [f64], scratch: &mut SolidFractionScratch) -> bool {
        match self {
            Model::Coupled(c) if self.is_coupled() => {
                c.cover.cell_fraction(lambda);
                true
            }
            _ => match self.grains() {
                Some(g) => {
                    solid_fraction(block, &g.grains, lambda, scratch);
                    true
                }
                None => false,
            },
        }
    }
}
