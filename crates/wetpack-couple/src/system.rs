//! Grains and fluid advanced together (paper section II.D; docs/method.md, "One coupled
//! step"). One step of `dt`:
//!
//! 1. DEM: mobile grains take `n_sub = ceil(dt / dt_dem)` steps (or the fixed coupling
//!    interval) with the fluid's force and torque of the last step held constant;
//! 2. grain tracking: the cells and faces each grain covers ([`crate::cover`]);
//! 3. the flow step up to and including its projection (interface, tension, predictor), with
//!    the implicit forcing in the predictor unless the explicit forcing alone is asked for;
//! 4. forcing to the rigid motion and a second projection, `div(dt/rho grad phi) = div u~`,
//!    `u = u~ - dt/rho grad phi`, `p += phi` (paper eq. 13-16), repeated `forcing_iterations`
//!    times (multi-direct forcing);
//!    then the faces wholly inside grains take their rigid velocity once more, so that the
//!    interior moves rigidly to round-off while the fluid keeps its projected field (the
//!    next step's colour is advected with the projected field, which is divergence free in
//!    the grains' cells too: [`crate::forcing::projected_interior`]);
//! 5. the fluid's force and torque on every grain ([`crate::force`]), held over the next
//!    step's DEM sub-steps;
//! 6. the pressure of the cells the forcing holds on every face, which moves no fluid, is set
//!    to the harmonic extension of the pressure around them ([`crate::held_pressure`]).
//!
//! The flow's clock is the clock of the coupled system; the grains' follows it.

use crate::cover::Cover;
use crate::force::{covered_momentum, grain_loads, GrainLoads};
use crate::forcing::{
    clear_forced, force_interior, force_velocity, forcing_momentum, keep_inertial, projected_interior, record_inertial,
    record_penalty, restore_rigid, rigid_interior, set_penalty, set_projection_inertia, set_targets, ContactSlip,
    ForcingKind,
};
use crate::held_pressure::HeldPressure;
use crate::wetting::grain_cells;
use std::time::Instant;
use wetpack_dem::vec3::norm;
use wetpack_dem::{DemSystem, Grains};
use wetpack_fluid::timestep::{capillary_dt, CapillaryDamping};
use wetpack_fluid::vof::solid::{GrainCell, GrainSurface};
use wetpack_fluid::{FlowDomain, FlowSolver, SolveStats, StepStats};

/// Default largest surface displacement of a mobile grain per fluid step, in cells. The
/// fluid's force on a moving grain carries an error of first order in this number
/// (docs/method.md, section 3).
pub const GRAIN_CFL: f64 = 0.05;

/// Default Navier slip length of grain surfaces near contact lines, in cells: the half cell of
/// slip the first row of a box wall gives a contact line (docs/method.md, "Slip at grain
/// contact lines").
pub const CONTACT_SLIP: f64 = 0.5;

/// The contact-line slip of `flow`'s grain surfaces under `params`: fixed grains only (on
/// moving grains it held a receding drop, docs/method.md, "Slip at grain contact lines"), and
/// none in one-phase flow or without the grains' contact angle.
fn contact_slip<'a>(flow: &'a FlowSolver, params: &CouplingParams) -> Option<ContactSlip<'a>> {
    let on = params.grain_wetting && params.contact_slip > 0.0 && params.mobility == Mobility::Fixed;
    let tp = flow.two_phase.as_ref().filter(|_| on)?;
    Some(ContactSlip { c: &tp.c, length: params.contact_slip * flow.dom.block.h })
}

/// What damps the grid's shortest capillary wave in a coupled run with `mobility`, given what
/// damps it in the fluid alone (`grid`, [`FlowSolver::capillary_damping`]): between plates,
/// averaged or resolved, the plates' friction as for the fluid alone, for fixed grains (their
/// faces hold against a pressure change through the implicit forcing,
/// [`set_projection_inertia`]) and for mobile grains that nothing but the fluid holds in the
/// plane (their faces answer a pressure change with the grain's own density, as the grain
/// does); nothing elsewhere, Brackbill's step (docs/method.md, "The capillary step"). Mobile
/// grains that something else holds in the plane (`held_in_plane`: the plates' Coulomb
/// friction, or contacts that carry more than [`HELD_SHARE`] of their pressure load) keep
/// Brackbill's step: the projection does not see those forces, and at the larger step disks
/// held by the plates let the oil through (their pack's pressure fell 14 % below the fixed
/// pack's).
pub fn coupled_capillary_damping(
    grid: CapillaryDamping,
    implicit: bool,
    mobility: Mobility,
    held_in_plane: bool,
) -> CapillaryDamping {
    let free = mobility == Mobility::Mobile && !held_in_plane;
    let held = implicit && (mobility == Mobility::Fixed || free);
    CapillaryDamping {
        plates: grid.plates.filter(|_| held),
        resolved_plates: grid.resolved_plates.filter(|_| held),
        ..CapillaryDamping::NONE
    }
}

/// Share of the mobile grains' pressure load above which their contacts count as holding them:
/// the step then falls back to Brackbill's ([`coupled_capillary_damping`]). In the mobile
/// quick reference cell, whose disks the oil carries and which collide now and then, the
/// share stayed between 0.07 and 0.39 over its first 7 s; a pack jammed against the rim
/// carries its whole pressure load on its contacts (share near 1).
pub const HELD_SHARE: f64 = 0.5;

/// Share of the mobile grains' pressure load that their contacts carry,
/// `sum_g |F_c,g| / sum_g |F_p,g|` over the grains that are not fixed (`F_c` grain-grain and
/// grain-wall contacts of the DEM's last evaluation, `F_p` the pressure's share of the last
/// coupled step's load, [`GrainLoads::pressure`]); 0 without load.
pub fn contact_held_share(g: &Grains, loads: &GrainLoads) -> f64 {
    let (mut contact, mut pressure) = (0.0, 0.0);
    for i in (0..g.len().min(loads.pressure.len())).filter(|&i| !g.fixed[i]) {
        contact += norm(g.contact_force[i]);
        pressure += norm(loads.pressure[i]);
    }
    if pressure > 0.0 {
        contact / pressure
    } else {
        0.0
    }
}

/// How grains and fluid interact.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Mobility {
    /// They ignore each other: the grains move under contacts and gravity alone.
    Uncoupled,
    /// Grains are held where they are; the fluid flows around them.
    Fixed,
    /// Grains move under contacts, gravity and the fluid's force and torque.
    Mobile,
}

/// Knobs of the coupling.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CouplingParams {
    /// Interaction mode.
    pub mobility: Mobility,
    /// Forcing-projection pairs per step (1: the paper's method).
    pub forcing_iterations: usize,
    /// DEM steps per fluid step (None: `ceil(dt / dt_dem)`).
    pub dem_steps: Option<usize>,
    /// How targets and weights are chosen ([`crate::forcing`]).
    pub forcing: ForcingKind,
    /// Draw the predictor towards the targets implicitly too ([`crate::forcing`]); false is
    /// the paper's explicit forcing after the projection alone.
    pub implicit: bool,
    /// Largest distance a mobile grain's surface may move in one fluid step, in cells.
    pub grain_cfl: f64,
    /// Put each grain's contact angle on its surface in two-phase flow ([`crate::wetting`]).
    /// Off, the colour inside grains is carried like the fluid's and counts as fluid (the
    /// grains then keep whatever angle the interface had when it reached them); the benchmark
    /// uses it to measure what the contact angle costs.
    pub grain_wetting: bool,
    /// Navier slip length of grain surfaces near contact lines, in cells
    /// ([`crate::forcing::ContactSlip`]; fixed grains and ghost forcing only; 0: no slip).
    pub contact_slip: f64,
}

impl Default for CouplingParams {
    fn default() -> Self {
        CouplingParams {
            mobility: Mobility::Mobile,
            forcing_iterations: 1,
            dem_steps: None,
            forcing: ForcingKind::Ghost,
            implicit: true,
            grain_cfl: GRAIN_CFL,
            grain_wetting: true,
            contact_slip: CONTACT_SLIP,
        }
    }
}

/// What one coupled step did.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct CoupledStats {
    /// The flow step (its pressure solve is the first projection).
    pub flow: StepStats,
    /// The last second projection.
    pub second_projection: SolveStats,
    /// DEM steps taken.
    pub dem_steps: usize,
    /// Largest velocity change of the last forcing pass, m/s.
    pub last_forcing: f64,
    /// Momentum the forcing gave the fluid in this step, kg m/s.
    pub forcing_momentum: [f64; 3],
    /// Sweeps of the held cells' pressure extension ([`crate::held_pressure`]).
    pub pressure_extension_sweeps: usize,
    /// Wall time of each stage of the step.
    pub seconds: StageSeconds,
}

/// Wall time of the stages of one coupled step, s.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct StageSeconds {
    /// DEM sub-steps.
    pub dem: f64,
    /// Grain tracking: the cover, its solid fractions and the grain cells of the colour.
    pub tracking: f64,
    /// The colour's advection (with the ghost fills that carry the contact angles) and the
    /// phase properties.
    pub advection: f64,
    /// Curvature and the surface-tension acceleration.
    pub curvature: f64,
    /// The momentum predictor (advection of momentum and the implicit viscous solve).
    pub predictor: f64,
    /// The first projection.
    pub pressure: f64,
    /// Targets, forcing and the second projections.
    pub forcing: f64,
    /// Forces on the grains.
    pub forces: f64,
}

impl StageSeconds {
    /// The stages the coupling adds to a flow step (all but DEM and the flow step).
    pub fn coupling(&self) -> f64 {
        self.tracking + self.forcing + self.forces
    }
    /// The flow step: interface, curvature, predictor and the first projection.
    pub fn flow(&self) -> f64 {
        self.advection + self.curvature + self.predictor + self.pressure
    }
    /// The whole step.
    pub fn total(&self) -> f64 {
        self.dem + self.coupling() + self.flow()
    }
    /// Add `other`, stage by stage.
    pub fn add(&mut self, other: &StageSeconds) {
        self.dem += other.dem;
        self.tracking += other.tracking;
        self.advection += other.advection;
        self.curvature += other.curvature;
        self.predictor += other.predictor;
        self.pressure += other.pressure;
        self.forcing += other.forcing;
        self.forces += other.forces;
    }
    /// Each stage's name and seconds, in the order of the step.
    pub fn named(&self) -> [(&'static str, f64); 8] {
        [
            ("DEM", self.dem),
            ("tracking", self.tracking),
            ("VOF", self.advection),
            ("curvature", self.curvature),
            ("predictor", self.predictor),
            ("pressure", self.pressure),
            ("forcing", self.forcing),
            ("forces", self.forces),
        ]
    }
}

/// Grains and fluid in one box.
#[derive(serde::Serialize, serde::Deserialize)]
pub struct CoupledSystem {
    /// The fluid.
    pub flow: FlowSolver,
    /// The grains.
    pub dem: DemSystem,
    /// Largest DEM step, s.
    pub dem_dt: f64,
    /// Coupling knobs.
    pub params: CouplingParams,
    /// Where the grains are on the grid.
    pub cover: Cover,
    /// The fluid's loads on the grains of the last step.
    pub loads: GrainLoads,
    /// The last step's statistics.
    pub last: CoupledStats,
    /// Wall time of each stage summed over the steps of this process, s (not checkpointed).
    #[serde(skip)]
    pub seconds: StageSeconds,
    tracked: bool,
    /// Scratch: the cells inside grains handed to the colour's ghost fill.
    wet: Vec<GrainCell>,
    surfaces: Vec<GrainSurface>,
    /// Scratch: the deep faces of the moving grains' last cover and their rigid velocity.
    #[serde(skip)]
    rigid: Vec<(usize, usize, f64)>,
    /// Scratch: the velocity of the faces with projection inertia before a projection.
    #[serde(skip)]
    kept: Vec<f64>,
    /// Scratch: the held cells whose pressure is extended after each step.
    #[serde(skip)]
    held_pressure: HeldPressure,
}

impl CoupledSystem {
    /// Couple `flow` and `dem`; grains larger than the grid or outside it are the caller's to
    /// refuse. The fluid the grains cover starts with their momentum bookkeeping set.
    pub fn new(flow: FlowSolver, dem: DemSystem, dem_dt: f64, params: CouplingParams) -> Self {
        let cover = Cover::new(&flow.dom.block);
        let mut s = CoupledSystem {
            flow,
            dem,
            dem_dt,
            params,
            cover,
            loads: GrainLoads::default(),
            last: Default::default(),
            seconds: StageSeconds::default(),
            tracked: false,
            wet: Vec::new(),
            surfaces: Vec::new(),
            rigid: Vec::new(),
            kept: Vec::new(),
            held_pressure: HeldPressure::default(),
        };
        if s.params.mobility != Mobility::Uncoupled {
            s.track();
            let f = &s.flow;
            let g = &mut s.dem.grains;
            let mut m = std::mem::take(&mut g.fluid_momentum);
            m.resize(g.len(), [0.0; 6]);
            covered_momentum(&f.dom, &f.rho, &f.u, &s.cover, g, &mut m);
            g.fluid_momentum = m;
            // Until the first step has measured it, the fluid's load is the weight of the
            // fluid each grain displaces, upwards (the fluid starts at rest).
            let mut gravity = f.params.gravity;
            if g.shape.is_planar() {
                gravity[2] = 0.0;
            }
            let (force, torque) = displaced_weight(&f.dom, &f.rho, gravity, &s.cover, g.len());
            s.dem.set_external_loads(&force, &torque);
        }
        s
    }

    fn track(&mut self) {
        let dom = &self.flow.dom;
        self.cover.update(&dom.block, dom.dims, &self.dem.grains);
        self.tracked = true;
        if self.flow.two_phase.is_some() && self.params.grain_wetting {
            grain_cells(dom, &self.cover, &self.dem.grains, &mut self.wet, &mut self.surfaces);
            let held = self.params.mobility == Mobility::Fixed;
            self.flow.set_grain_cells(&self.wet, &self.surfaces, held);
        }
    }

    /// The deep faces take back the velocity the last projection gave them, for the colour's
    /// sweep; their rigid velocity is kept in `rigid` to be put back after it.
    fn unshift_interior(&mut self) {
        rigid_interior(&self.flow.dom, &self.cover, &mut self.rigid);
        projected_interior(&self.flow.dom, &mut self.flow.u, &self.cover);
    }

    /// The time step the flow allows now, capped for mobile grains so that no grain surface
    /// moves more than `grain_cfl` cells, `dt <= grain_cfl h / max |v|`, s. The capillary step is
    /// [`coupled_capillary_damping`]'s: between plates fixed grains, and mobile grains nothing
    /// else holds, count the plates' damping as the fluid alone does. On a resolved grid
    /// coupled grains keep Brackbill's step rather than the larger one the viscosity allows
    /// the fluid alone: there the floating disk's rest height moved by 5 % at the viscous step.
    pub fn stable_dt(&self) -> f64 {
        let mut cap = f64::MAX;
        if let (Some(tp), false) = (&self.flow.two_phase, self.params.mobility == Mobility::Uncoupled) {
            if tp.sigma > 0.0 {
                let plates = self.dem.params.plate_friction.is_some_and(|p| p.coefficient > 0.0);
                let held = plates || contact_held_share(&self.dem.grains, &self.loads) > HELD_SHARE;
                let damping = coupled_capillary_damping(
                    self.flow.capillary_damping(),
                    self.params.implicit,
                    self.params.mobility,
                    held,
                );
                cap = capillary_dt(self.flow.dom.block.h, tp.density, tp.viscosity, tp.sigma, damping);
            }
        }
        if self.params.mobility == Mobility::Mobile {
            let g = &self.dem.grains;
            // Grains are round: their spin moves no surface across the grid, and the fluid's
            // CFL limit already counts the rigid velocity the forcing gives the faces.
            let speed = g.vel.iter().map(|v| norm(*v)).fold(0.0, f64::max);
            if speed > 0.0 {
                cap = cap.min(self.params.grain_cfl * self.flow.dom.block.h / speed);
            }
        }
        self.flow.stable_dt(cap)
    }

    /// DEM steps in a fluid step of `dt`.
    pub fn dem_steps(&self, dt: f64) -> usize {
        self.params.dem_steps.unwrap_or_else(|| (dt / self.dem_dt * (1.0 - 1e-12)).ceil().max(1.0) as usize)
    }

    /// Advance grains and fluid by `dt` (the steps of the module doc).
    pub fn step(&mut self, dt: f64) -> CoupledStats {
        let mut stats = CoupledStats::default();
        let mobility = self.params.mobility;
        let mut clock = Instant::now();
        let mut lap = |slot: &mut f64| {
            let now = Instant::now();
            *slot += (now - clock).as_secs_f64();
            clock = now;
        };
        let mut sec = StageSeconds::default();
        if mobility != Mobility::Fixed && !self.dem.grains.is_empty() {
            let n = self.dem_steps(dt);
            self.dem.advance(dt / n as f64, n);
            stats.dem_steps = n;
        }
        lap(&mut sec.dem);
        let coupled = mobility != Mobility::Uncoupled;
        // The colour is carried with the last projection's field, divergence free in every cell,
        // the grains' included, while the momentum keeps the rigid interior (docs/method.md
        // section 3, "The colour at grain surfaces"): the interior shift is undone with the cover
        // that made it, whose rigid faces are kept and put back after the colour's sweep. Moving
        // grains do so before their cover is rebuilt; fixed grains keep their cover.
        let moving = mobility == Mobility::Mobile && self.tracked && self.flow.steps > 0;
        if moving {
            self.unshift_interior();
        }
        if coupled && (mobility == Mobility::Mobile || !self.tracked) {
            self.track();
        }
        let kind = self.params.forcing;
        if coupled {
            clear_forced(&mut self.cover);
            set_targets(
                &self.flow.dom,
                &self.flow.u,
                &mut self.cover,
                &self.dem.grains,
                kind,
                contact_slip(&self.flow, &self.params),
            );
        }
        let implicit = coupled && self.params.implicit;
        if implicit {
            set_penalty(&self.flow.dom, &self.cover, &mut self.flow.penalty);
        } else {
            self.flow.penalty.iter_mut().for_each(Vec::clear);
        }
        lap(&mut sec.tracking);
        let fixed = mobility == Mobility::Fixed && self.flow.steps > 0;
        if fixed {
            self.unshift_interior();
        }
        let before = self.flow.curvature_seconds;
        self.flow.begin_step(dt);
        if moving || fixed {
            // The momentum starts from the field the last step left: the last cover's faces
            // rigid, those moving grains have since left included; the faces they newly cover
            // are forced by this step's forcing, not set beforehand.
            restore_rigid(&mut self.flow.u, &self.rigid);
        }
        // Between plates, averaged or resolved, the grains' faces take their inertia in the
        // projection. On other resolved grids they keep the fictitious fluid's: held there, a
        // fixed disk's surface held a receding contact line (docs/method.md, "Grains in the
        // projection").
        let inertial = implicit && self.flow.dom.has_plates();
        if inertial {
            let f = &mut self.flow;
            let held = mobility == Mobility::Fixed;
            set_projection_inertia(&f.dom, &f.rho, &self.cover, &self.dem.grains, held, &mut f.penalty);
        }
        lap(&mut sec.advection);
        sec.curvature = self.flow.curvature_seconds - before;
        sec.advection -= sec.curvature;
        stats.flow = self.flow.predict(dt);
        lap(&mut sec.predictor);
        if implicit {
            record_penalty(&self.flow.dom, &self.flow.u, &mut self.cover, &self.flow.penalty);
        }
        lap(&mut sec.forcing);
        stats.flow.pressure = self.project(dt, inertial);
        lap(&mut sec.pressure);
        if coupled {
            for _ in 0..self.params.forcing_iterations.max(1) {
                if kind == ForcingKind::Ghost {
                    let slip = contact_slip(&self.flow, &self.params);
                    set_targets(&self.flow.dom, &self.flow.u, &mut self.cover, &self.dem.grains, kind, slip);
                }
                stats.last_forcing = force_velocity(&self.flow.dom, &mut self.flow.u, &mut self.cover);
                stats.second_projection = self.project(dt, inertial);
            }
            force_interior(&self.flow.dom, &mut self.flow.u, &mut self.cover);
            lap(&mut sec.forcing);
            let f = &self.flow;
            stats.forcing_momentum = forcing_momentum(&f.dom, &f.rho, &self.cover);
            let g = &mut self.dem.grains;
            grain_loads(&f.dom, &f.rho, &f.u, &f.p, f.params.gravity, &self.cover, g, dt, &mut self.loads);
            if mobility == Mobility::Mobile {
                self.dem.set_external_loads(&self.loads.force, &self.loads.torque);
            } else {
                // Held grains report the load without moving.
                g.ext_force.clone_from(&self.loads.force);
                g.ext_torque.clone_from(&self.loads.torque);
            }
        }
        if implicit {
            // The held cells' pressure moves no fluid but enters the loads of grains that
            // share faces: keep it the fluid's (docs/method.md, "The pressure inside grains").
            let f = &mut self.flow;
            let n = self.dem.grains.len();
            stats.pressure_extension_sweeps =
                self.held_pressure.extend_shared(&f.dom, &self.cover, n, &f.penalty, &mut f.p);
        }
        lap(&mut sec.forces);
        self.flow.end_step(dt);
        self.dem.time = self.flow.time;
        stats.seconds = sec;
        self.seconds.add(&sec);
        self.last = stats;
        stats
    }

    /// A projection of the flow; with `inertial`, the momentum its pressure gives the grains'
    /// faces through their projection inertia is booked to the grains
    /// ([`crate::forcing::record_inertial`]).
    fn project(&mut self, dt: f64, inertial: bool) -> SolveStats {
        if inertial {
            keep_inertial(&self.flow.u, &self.flow.penalty, &mut self.kept);
        }
        let stats = self.flow.project(dt);
        if inertial {
            let f = &self.flow;
            record_inertial(&f.dom, &f.rho, &f.u, &mut self.cover, &f.penalty, &self.kept);
        }
        stats
    }

    /// max |div u - s| over the fluid cells whose centre lies outside every grain, 1/s
    /// (inside, the rigid interior meets the projected field and the divergence is not the
    /// fluid's; `s` is the source of a plate inlet on a gap-averaged grid, 0 elsewhere).
    pub fn max_fluid_divergence(&self) -> f64 {
        let dom = &self.flow.dom;
        let b = &dom.block;
        let s = b.stride();
        let u = &self.flow.u;
        let mut worst: f64 = 0.0;
        for (i, j, k) in b.owned() {
            let c = b.idx(i, j, k);
            if !dom.fluid[c] || self.cover.cell_record(c).is_some_and(|r| r.depth < 0.0) {
                continue;
            }
            let d: f64 = (0..dom.dims).map(|a| u[a][c + s[a]] - u[a][c]).sum::<f64>() / b.h;
            let source = match dom.source_cells.binary_search(&c) {
                Ok(_) => dom.sources().find(|&(_, cell, _)| cell == c).map_or(0.0, |(_, _, rate)| rate),
                Err(_) => 0.0,
            };
            worst = worst.max((d - source).abs());
        }
        worst
    }

    /// Refresh the rigid velocities the forcing imposes after grain velocities or spins were
    /// set by hand on grains that do not move (a prescribed rotation).
    pub fn velocities_changed(&mut self) {
        if !self.tracked {
            self.track();
        }
        self.cover.update_velocities(&self.flow.dom.block, &self.dem.grains);
    }
}

/// The buoyancy `-sum_c f_ic rho_c V g` of every grain, with zero torques (`gravity` without its
/// z part for disks).
fn displaced_weight(
    dom: &FlowDomain,
    rho: &[f64],
    gravity: [f64; 3],
    cover: &Cover,
    n: usize,
) -> (Vec<[f64; 3]>, Vec<[f64; 3]>) {
    let v = dom.cell_volume();
    let force = (0..n)
        .map(|g| {
            let m: f64 = cover.per_grain[g]
                .iter()
                .filter(|e| e.slot as usize == crate::cover::CELL)
                .map(|e| e.frac as f64 * rho[e.idx as usize] * v)
                .sum();
            gravity.map(|a| -m * a)
        })
        .collect();
    (force, vec![[0.0; 3]; n])
}

#[cfg(test)]
mod tests {
    use super::*;
    use wetpack_dem::Shape;

    /// The contacts' share of the pressure load: the sum of the contact forces' sizes over the
    /// sum of the pressure loads' sizes, fixed grains left out, 0 without load.
    #[test]
    fn contact_share_sums_the_mobile_grains() {
        let mut g = Grains::new(Shape::Disk { length: 1e-3 });
        for x in 0..3 {
            g.push([x as f64 * 0.01, 0.0, 0.0], 2.5e-3, 25_000.0, 0).unwrap();
        }
        let mut loads = GrainLoads::default();
        assert_eq!(contact_held_share(&g, &loads), 0.0, "no load yet");
        loads.pressure = vec![[3e-4, -4e-4, 0.0]; 3];
        g.contact_force[0] = [0.0, 1e-4, 0.0];
        g.contact_force[1] = [-3e-4, 4e-4, 0.0];
        g.contact_force[2] = [1.0, 0.0, 0.0];
        g.fixed[2] = true;
        let share = contact_held_share(&g, &loads);
        assert!((share - 6e-4 / 1e-3).abs() < 1e-12, "{share}");
    }
}
