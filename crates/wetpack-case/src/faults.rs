//! Faults caught after every step: a run that has gone wrong stops with a diagnostic (step,
//! time, where, which quantity, its value, what is allowed) instead of writing garbage.
//!
//! Checked, in this order: non-finite velocity, pressure or colour in any cell; colour outside
//! `[-COLOUR_SLACK, 1 + COLOUR_SLACK]` in a fluid cell; the step's CFL number above
//! [`CFL_LIMIT`] (two-phase) or [`CFL_LIMIT_SINGLE`]; a pressure or viscous solve that stopped at
//! its iteration limit (a solve that took no iteration was not run: explicit or absent); a non-finite grain position, velocity or spin; a grain centre outside the
//! domain (or the cylinder); a contact deeper than [`OVERLAP_LIMIT`] of the smaller radius.

use crate::model::Model;
use crate::schema::Case;
use serde::Serialize;
use wetpack_fluid::StepStats;
use wetpack_grid::Block;

/// Colour overshoot tolerated beyond [0, 1]: the geometric advection is bounded to round-off.
pub const COLOUR_SLACK: f64 = 1e-9;
/// Largest CFL number `max|u| dt / h` of a two-phase step: the split advection of the colour
/// is bounded only up to 1/2.
pub const CFL_LIMIT: f64 = 0.5;
/// Largest CFL number of a single-phase step (explicit advection of momentum).
pub const CFL_LIMIT_SINGLE: f64 = 1.0;
/// Relative round-off allowed above a CFL limit: a step chosen at the limit,
/// `dt = cfl h / max|u|`, reads back `max|u| dt / h` a few units in the last place above it.
pub const CFL_ROUNDOFF: f64 = 1e-12;
/// Deepest contact, as a fraction of the smaller radius, before the Hertz law is meaningless.
pub const OVERLAP_LIMIT: f64 = 0.2;

/// Where a fault sits.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Place {
    /// A grid cell (or the face on its low side): indices and centre.
    Cell {
        /// Cell indices (i, j, k).
        index: [isize; 3],
        /// Cell centre, m.
        position: [f64; 3],
    },
    /// A grain, by the index it was given in the case, with its centre.
    Grain {
        /// Grain id.
        id: usize,
        /// Grain centre, m.
        position: [f64; 3],
    },
    /// A solver as a whole.
    Solver,
}

impl std::fmt::Display for Place {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Place::Cell { index, position } => write!(
                f,
                "cell ({}, {}, {}) at ({:.4e}, {:.4e}, {:.4e}) m",
                index[0], index[1], index[2], position[0], position[1], position[2]
            ),
            Place::Grain { id, position } => {
                write!(f, "grain {id} at ({:.4e}, {:.4e}, {:.4e}) m", position[0], position[1], position[2])
            }
            Place::Solver => write!(f, "the whole grid"),
        }
    }
}

/// A fault: what went wrong, where, and what was allowed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Fault {
    /// Step after which it was found.
    pub step: u64,
    /// Simulated time, s.
    pub time: f64,
    /// The quantity (`velocity_x`, `colour`, `cfl`, `pressure_solve`, `grain_overlap`...).
    pub quantity: String,
    /// Its value.
    pub value: f64,
    /// Where.
    pub place: Place,
    /// What is allowed.
    pub allowed: String,
}

impl std::fmt::Display for Fault {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "step {}, t = {:e} s: {} = {:e} in {} (allowed: {})",
            self.step, self.time, self.quantity, self.value, self.place, self.allowed
        )
    }
}

fn cell_place(b: &Block, id: usize) -> Place {
    let [i, j, k] = b.ijk_of(id);
    Place::Cell { index: [i, j, k], position: b.centre(i, j, k) }
}

/// First owned cell of `b` whose value breaks `bad`, with the value. The every-step test runs in
/// parallel; only a run that has a fault walks the cells in order to name the first.
fn first_cell(b: &Block, values: &[f64], bad: impl Fn(usize, f64) -> bool + Sync + Send) -> Option<(usize, f64)> {
    let any = wetpack_fluid::loops::par_max(b, b.n, |_, _, _, id| if bad(id, values[id]) { 1.0 } else { 0.0 });
    if any == 0.0 {
        return None;
    }
    b.owned().map(|(i, j, k)| b.idx(i, j, k)).find(|&id| bad(id, values[id])).map(|id| (id, values[id]))
}

/// The step's CFL number `max|u| dt / h` from the speed the step advected with.
pub fn step_cfl(speed: f64, dt: f64, h: f64) -> f64 {
    speed * dt / h
}

/// Look for a fault after a step of `dt` whose CFL number was `cfl` and whose solver
/// statistics are `stats`; the first one found.
pub fn detect(case: &Case, block: &Block, model: &Model, cfl: f64, stats: Option<&StepStats>) -> Option<Fault> {
    let (step, time) = (model.steps(), model.time());
    let fault = |quantity: &str, value: f64, place: Place, allowed: &str| {
        Some(Fault { step, time, quantity: quantity.into(), value, place, allowed: allowed.into() })
    };
    if let Some(f) = model.flow() {
        let b = &f.dom.block;
        for (a, name) in ["velocity_x", "velocity_y", "velocity_z"].iter().enumerate().take(f.dom.dims) {
            if let Some((id, v)) = first_cell(b, &f.u[a], |_, v| !v.is_finite()) {
                return fault(name, v, cell_place(b, id), "a finite number");
            }
        }
        if let Some((id, v)) = first_cell(b, &f.p, |id, v| f.dom.fluid[id] && !v.is_finite()) {
            return fault("pressure", v, cell_place(b, id), "a finite number");
        }
        if let Some(tp) = &f.two_phase {
            let out = |id: usize, c: f64| {
                !c.is_finite() || (f.colour_counts(id) && !(-COLOUR_SLACK..=1.0 + COLOUR_SLACK).contains(&c))
            };
            if let Some((id, v)) = first_cell(b, &tp.c, out) {
                return fault("colour", v, cell_place(b, id), "[-1e-9, 1 + 1e-9] in a fluid cell");
            }
        }
        let limit = if f.two_phase.is_some() { CFL_LIMIT } else { CFL_LIMIT_SINGLE };
        if !(cfl <= limit * (1.0 + CFL_ROUNDOFF)) {
            let allowed = format!(
                "at most {limit} (max|u| dt / h{}); lower time.dt or time.dt_max",
                if f.two_phase.is_some() { ", the colour's bound" } else { "" }
            );
            return fault("cfl", cfl, Place::Solver, &allowed);
        }
        if let Some(st) = stats {
            if !st.pressure.converged && st.pressure.iterations > 0 {
                return fault(
                    "pressure_solve_residual",
                    st.pressure.final_residual,
                    Place::Solver,
                    &format!("convergence within {} iterations", st.pressure.iterations),
                );
            }
            if let Some(v) = st.viscous.iter().find(|v| !v.converged && v.iterations > 0) {
                return fault(
                    "viscous_solve_residual",
                    v.final_residual,
                    Place::Solver,
                    &format!("convergence within {} iterations", v.iterations),
                );
            }
        }
    }
    if let Some(dem) = model.grains() {
        let g = &dem.grains;
        for i in 0..g.len() {
            let place = || Place::Grain { id: g.id[i], position: g.pos[i] };
            for (name, v) in [("grain_position", g.pos[i]), ("grain_velocity", g.vel[i]), ("grain_spin", g.omega[i])] {
                if let Some(x) = v.iter().find(|x| !x.is_finite()) {
                    return fault(name, *x, place(), "a finite number");
                }
            }
        }
        if let Some((i, dist, allowed)) = escaped(case, block, g) {
            return fault("grain_outside_domain", dist, Place::Grain { id: g.id[i], position: g.pos[i] }, &allowed);
        }
        if let Some((i, other, ratio)) = dem.deepest_overlap() {
            if ratio > OVERLAP_LIMIT {
                let with = match other {
                    Some(j) => format!("with grain {}", g.id[j]),
                    None => "with a wall".into(),
                };
                return fault(
                    "grain_overlap",
                    ratio,
                    Place::Grain { id: g.id[i], position: g.pos[i] },
                    &format!(
                        "a contact ({with}) at most {OVERLAP_LIMIT} of the smaller radius deep; for a collision too fast for the step, lower time.dem_dt; for a steady load (the fluid's pressure on a pack jammed against a wall), raise grains.material.young"
                    ),
                );
            }
        }
    }
    None
}

/// Grains whose centre has left the domain (the `grains_lost` monitor).
pub fn grains_lost(case: &Case, block: &Block, g: &wetpack_dem::Grains) -> usize {
    (0..g.len()).filter(|&i| outside(case, block, g, i).is_some()).count()
}

/// The first grain whose centre has left the domain: index, how far outside (m), what is
/// allowed.
fn escaped(case: &Case, block: &Block, g: &wetpack_dem::Grains) -> Option<(usize, f64, String)> {
    (0..g.len()).find_map(|i| outside(case, block, g, i).map(|(d, allowed)| (i, d, allowed)))
}

/// How far grain `i`'s centre lies outside the domain (the cylinder included) and what is
/// allowed; None inside. Disks are checked in the plane only.
fn outside(case: &Case, block: &Block, g: &wetpack_dem::Grains, i: usize) -> Option<(f64, String)> {
    let lo = block.origin;
    let size = block.global_size();
    let axes = if g.shape.is_planar() { 2 } else { 3 };
    {
        let x = g.pos[i];
        for a in 0..axes {
            let out = (lo[a] - x[a]).max(x[a] - lo[a] - size[a]);
            if out > 0.0 {
                return Some((out, format!("a centre inside the domain along {}", ['x', 'y', 'z'][a])));
            }
        }
        if let Some(c) = &case.domain.cylinder {
            let r = ((x[0] - c.centre[0]).powi(2) + (x[1] - c.centre[1]).powi(2)).sqrt();
            if r > c.radius {
                return Some((r - c.radius, format!("a centre inside the cylinder of radius {:e} m", c.radius)));
            }
        }
    }
    None
}
