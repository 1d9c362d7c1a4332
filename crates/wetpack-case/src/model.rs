//! What a run advances: grains alone, fluid alone, or both, behind one stepping interface.
//!
//! The model owns the one clock of the run: the driver reads [`Model::time`] and
//! [`Model::steps`] and never counts on its own.

use crate::build::grains::BuiltGrains;
use wetpack_dem::DemSystem;
use wetpack_fluid::{FlowSolver, StepStats};

/// The physics of one run.
pub enum Model {
    /// Grains alone (no `[fluids]`).
    Grains(BuiltGrains),
    /// Fluid alone (no `[grains]`).
    Flow(FlowSolver),
    /// Grains and fluid in one box that ignore each other (`coupling.mode = "none"`).
    Both {
        /// The grains.
        grains: BuiltGrains,
        /// The fluid.
        flow: FlowSolver,
    },
}

impl Model {
    /// The time step the model would take now, s.
    pub fn next_dt(&self) -> f64 {
        match self {
            Model::Grains(g) => g.dt,
            Model::Flow(f) | Model::Both { flow: f, .. } => f.stable_dt(f64::MAX),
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
            Model::Both { grains, flow } => {
                grains.system.advance(dt, 1);
                Some(flow.step(dt))
            }
        }
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        match self {
            Model::Grains(g) => g.system.time,
            Model::Flow(f) | Model::Both { flow: f, .. } => f.time,
        }
    }

    /// Steps taken (grain steps without a fluid, fluid steps with one).
    pub fn steps(&self) -> u64 {
        match self {
            Model::Grains(g) => g.system.steps,
            Model::Flow(f) | Model::Both { flow: f, .. } => f.steps,
        }
    }

    /// The grains, if any.
    pub fn grains(&self) -> Option<&DemSystem> {
        match self {
            Model::Grains(g) | Model::Both { grains: g, .. } => Some(&g.system),
            Model::Flow(_) => None,
        }
    }

    /// The grains, mutably, if any.
    pub fn grains_mut(&mut self) -> Option<&mut DemSystem> {
        match self {
            Model::Grains(g) | Model::Both { grains: g, .. } => Some(&mut g.system),
            Model::Flow(_) => None,
        }
    }

    /// The fluid, if any.
    pub fn flow(&self) -> Option<&FlowSolver> {
        match self {
            Model::Flow(f) | Model::Both { flow: f, .. } => Some(f),
            Model::Grains(_) => None,
        }
    }
}
