//! One time step of the incompressible solver (DESIGN steps 7, 8, 11):
//!
//! 1. predictor, for each component, solved implicitly in the viscous term:
//!    `(rho_f/dt)(u* - u^n) - theta V(u* - u^n) = V(u^n) + T(u^n) + rho_f (-A_AB2 + g + f) - grad p^n`,
//!    with `A_AB2 = (1 + w/2) A^n - (w/2) A^(n-1)`, `w = dt_n / dt_(n-1)` (Adams-Bashforth 2;
//!    Euler on the first step) and `T` the explicit cross-component part of the transpose
//!    stress `sum_(b != c) d_b(mu d_c u_b)` (variable mu; its own-component part is in `V`,
//!    implicit with weight 1 rather than theta, [`crate::viscous::cv_viscosity`]);
//! 2. projection: `div(dt/rho grad phi) = div u*`, `u = u* - dt/rho grad phi`, `p += phi`.
//!
//! Pressure is incremental (`p^n` in the predictor), which keeps the splitting error second
//! order. `f` is the sum of a body acceleration set by the caller ([`FlowSolver::body`], e.g.
//! a mean pressure gradient that drives a periodic flow) and, in two-phase flow, the surface
//! tension ([`TwoPhase::tension`]); the two are kept apart so that neither overwrites the other.
//!
//! A step is three stages, so that a caller can act between them (the grain coupling forces
//! the velocity after the projection and projects once more):
//! [`FlowSolver::begin_step`] (interface transport, properties, curvature),
//! [`FlowSolver::predict_and_project`] (items 1 and 2), [`FlowSolver::end_step`] (the clock and
//! the advection history). [`FlowSolver::step`] runs all three.

use crate::advect::advection;
use crate::boundary::{fill_flow_ghosts, fill_velocity_ghosts};
use crate::diagnostics::max_speed;
use crate::domain::{FaceKind, FlowDomain};
use crate::loops::{face_counts, par_for_each, par_rows_sum, stencil_rows};
use crate::poisson::SolveStats;
use crate::projection::{face_gradient, FaceCoefficients, FrictionDensity, Projection};
use crate::tension::curvature::curvature;
use crate::tension::force::Tension;
use crate::timestep::{capillary_dt, next_dt, CapillaryDamping};
use crate::viscous::{cv_viscosity, PenaltyFace, Props, Viscous};
use crate::vof::advect::VofAdvection;
use crate::vof::contact::ColourGhosts;
use crate::vof::solid::{GrainCell, GrainSurface};

/// Knobs of the flow step.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FlowParams {
    /// Gravitational acceleration, m/s2.
    pub gravity: [f64; 3],
    /// Advective CFL number.
    pub cfl: f64,
    /// Largest time step, s.
    pub dt_max: f64,
    /// Largest growth of dt per step.
    pub dt_growth: f64,
    /// Implicitness of viscosity: 0.5 Crank-Nicolson (second order), 1 backward Euler.
    pub theta: f64,
    /// Relative tolerance of the pressure solve.
    pub poisson_tol: f64,
    /// Relative tolerance of the viscous solves.
    pub viscous_tol: f64,
}

impl Default for FlowParams {
    fn default() -> Self {
        FlowParams {
            gravity: [0.0; 3],
            cfl: 0.5,
            dt_max: 1e-3,
            dt_growth: 1.2,
            theta: 0.5,
            poisson_tol: 1e-8,
            viscous_tol: 1e-8,
        }
    }
}

/// What one step did.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct StepStats {
    /// Time step, s.
    pub dt: f64,
    /// Pressure solve.
    pub pressure: SolveStats,
    /// Viscous solves per component.
    pub viscous: [SolveStats; 3],
}

/// Two immiscible fluids: the colour and the phase properties (paper eq. 5-10).
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct TwoPhase {
    /// Colour c in [0, 1] per cell (1 = phase 1, the invading fluid).
    pub c: Vec<f64>,
    /// Densities of phase 1 and phase 2, kg/m3.
    pub density: [f64; 2],
    /// Viscosities of phase 1 and phase 2, Pa s.
    pub viscosity: [f64; 2],
    /// Interfacial tension, N/m.
    pub sigma: f64,
    /// Curvature of interfacial cells, 1/m (NaN in cells without one).
    pub kappa: Vec<f64>,
    advection: VofAdvection,
    /// Ghost colour fill with the walls' contact angles.
    pub ghosts: ColourGhosts,
    /// Scratch: the cells the grains covered before the last [`FlowSolver::set_grain_cells`].
    #[serde(skip)]
    covered: Vec<(usize, u32)>,
    /// Curvature of the meniscus across the gap of a gap-averaged grid, 1/m, added to the
    /// in-plane curvature ([`crate::gap::plate_curvature`]; 0 otherwise).
    pub plate_curvature: f64,
    /// Colour each source injects, per source cell in the order of [`FlowDomain::sources`].
    source_colour: Vec<f64>,
    /// Scratch: whether each source cell held more than half phase 1 at the step's start.
    source_full: Vec<f64>,
}

impl TwoPhase {
    /// The surface-tension acceleration of the faces (paper eq. 8-10), formed where it is used
    /// from the colour and curvature [`FlowSolver::begin_step`] left.
    pub fn tension(&self) -> Tension<'_> {
        Tension { c: &self.c, kappa: &self.kappa, extra: self.plate_curvature, sigma: self.sigma }
    }
}

/// The body acceleration `body[f]`, or `uniform` where no field was set (`body` empty).
#[inline(always)]
fn body_at(body: &[f64], uniform: f64, f: usize) -> f64 {
    body.get(f).copied().unwrap_or(uniform)
}

/// State and work arrays of the flow.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct FlowSolver {
    /// Geometry and boundaries.
    pub dom: FlowDomain,
    /// Face velocities, m/s.
    pub u: [Vec<f64>; 3],
    /// Cell pressure, Pa.
    pub p: Vec<f64>,
    /// Cell density, kg/m3.
    pub rho: Vec<f64>,
    /// Cell dynamic viscosity, Pa s.
    pub mu: Vec<f64>,
    /// Body acceleration on the faces added in the predictor, m/s2 ([`FlowSolver::body_mut`];
    /// empty until set, meaning [`FlowSolver::body_uniform`]: gravity is
    /// [`FlowParams::gravity`], surface tension [`TwoPhase::tension`]).
    body: [Vec<f64>; 3],
    /// The body acceleration of every face of each component whose `body` field is empty,
    /// m/s2 ([`FlowSolver::set_uniform_body`]; zero until set).
    #[serde(default)]
    body_uniform: [f64; 3],
    /// Parameters.
    pub params: FlowParams,
    /// Simulated time, s.
    pub time: f64,
    /// Steps taken.
    pub steps: u64,
    /// Last time step, s.
    pub last_dt: Option<f64>,
    /// Density and viscosity when they are the same everywhere (fast kernels; the transpose
    /// stress term vanishes); None once the fields vary.
    pub uniform: Option<(f64, f64)>,
    /// The previous step's advection term per face, for Adams-Bashforth (this step's is
    /// formed in `delta` and swapped in once the right-hand side of its component is built).
    adv_prev: [Vec<f64>; 3],
    have_prev: bool,
    /// Per component: this step's advection term until the right-hand side is built, then the
    /// viscous solve's increment.
    delta: [Vec<f64>; 3],
    viscous: Viscous,
    projection: Projection,
    /// The two fluids, when the flow is two-phase.
    pub two_phase: Option<TwoPhase>,
    /// Faces of each component drawn implicitly towards a target velocity in the predictor
    /// (immersed grains; empty otherwise).
    pub penalty: [Vec<PenaltyFace>; 3],
    /// The plates' friction coefficient of each face of a gap-averaged grid, Pa s / m2
    /// ([`crate::gap::plate_friction`]; empty otherwise).
    friction: [Vec<f64>; 3],
    /// On a grid without plates: the grains' faces that carry an inertia in the projection,
    /// with `inertia / dt`, per component, sorted by face ([`FaceCoefficients::Sparse`]).
    inertia_coef: [Vec<(usize, f64)>; 3],
    /// Scratch of [`FlowSolver::project`]: (face, index in the penalty list), sorted.
    #[serde(skip)]
    inertia_faces: [Vec<(usize, usize)>; 3],
    /// The step the projection's operator was built for on a gap-averaged grid (its density
    /// carries the plates' friction, `rho_f + dt k_f`; see [`FlowSolver::project`]).
    projection_dt: f64,
    /// Wall time spent so far on the curvature of [`FlowSolver::begin_step`], s (not
    /// checkpointed).
    #[serde(skip)]
    pub curvature_seconds: f64,
}

impl FlowSolver {
    /// A fluid at rest with uniform density and viscosity; inlet faces carry their velocity.
    pub fn new(dom: FlowDomain, density: f64, viscosity: f64, params: FlowParams) -> Self {
        let len = dom.block.len();
        let z = || [vec![0.0; len], vec![0.0; len], vec![0.0; len]];
        let mut u = z();
        for inlet in &dom.inlets {
            for &f in &inlet.faces {
                u[inlet.face.axis()][f] = inlet.velocity;
            }
        }
        let viscous = Viscous::new(&dom, params.viscous_tol);
        let projection = Projection::new(&dom, params.poisson_tol);
        let p = vec![dom.outlet_pressure; len];
        let mut s = FlowSolver {
            u,
            p,
            rho: vec![density; len],
            mu: vec![viscosity; len],
            body: Default::default(),
            body_uniform: [0.0; 3],
            params,
            time: 0.0,
            steps: 0,
            last_dt: None,
            uniform: Some((density, viscosity)),
            adv_prev: z(),
            have_prev: false,
            delta: z(),
            viscous,
            projection,
            two_phase: None,
            penalty: Default::default(),
            friction: if dom.has_plates() { z() } else { Default::default() },
            inertia_coef: Default::default(),
            inertia_faces: Default::default(),
            projection_dt: 0.0,
            curvature_seconds: 0.0,
            dom,
        };
        fill_velocity_ghosts(&s.dom, &mut s.u, false);
        s
    }

    /// The time step the limits allow now (`extra` is a further cap, e.g. capillary).
    pub fn stable_dt(&self, extra: f64) -> f64 {
        let h = self.dom.block.h;
        let capillary = match &self.two_phase {
            Some(tp) if tp.sigma > 0.0 => capillary_dt(h, tp.density, tp.viscosity, tp.sigma, self.capillary_damping()),
            _ => f64::MAX,
        };
        next_dt(
            h,
            max_speed(&self.dom, &self.u),
            self.params.cfl,
            self.params.dt_max,
            extra.min(capillary),
            self.params.dt_growth,
            self.last_dt,
        )
    }

    /// What damps the shortest capillary wave implicitly on this grid
    /// ([`CapillaryDamping::of_grid`]).
    pub fn capillary_damping(&self) -> CapillaryDamping {
        CapillaryDamping::of_grid(self.params.theta, self.dom.gap, self.dom.resolved_plates, self.dom.block.is_2d())
    }

    /// Advance by `dt`: the three stages in order.
    pub fn step(&mut self, dt: f64) -> StepStats {
        self.begin_step(dt);
        let stats = self.predict_and_project(dt);
        self.end_step(dt);
        stats
    }

    /// Stage 2: the momentum predictor and the projection (items 1 and 2 of the module doc).
    pub fn predict_and_project(&mut self, dt: f64) -> StepStats {
        let mut stats = self.predict(dt);
        stats.pressure = self.project(dt);
        stats
    }

    /// Stage 1: carry the interface over `dt` and update the properties and the surface
    /// tension (two-phase flow only); on the first step, start from the pressure that balances
    /// gravity, the body and the tension accelerations (a fluid at rest under gravity then
    /// stays at rest, instead of shedding the splitting error of a zero initial pressure).
    pub fn begin_step(&mut self, dt: f64) {
        if self.steps == 0 && (!self.dom.source_cells.is_empty() || !self.dom.inlets.is_empty()) {
            self.start_sources(dt);
        }
        if self.two_phase.is_some() {
            self.advance_interface(dt);
        }
        let forced = self.params.gravity.iter().any(|&g| g != 0.0)
            || self.body.iter().flatten().any(|&a| a != 0.0)
            || self.body_uniform.iter().any(|&a| a != 0.0);
        if self.steps == 0 && (self.two_phase.is_some() || forced) {
            self.balance_initial_pressure();
        }
    }

    /// The momentum predictor alone (item 1 of the module doc): `u` becomes u*.
    pub fn predict(&mut self, dt: f64) -> StepStats {
        let dom = &self.dom;
        let b = &dom.block;
        let s = b.stride();
        let dims = dom.dims;
        let theta = self.params.theta;
        if self.uniform.is_none() {
            fill_flow_ghosts(dom, &mut self.rho);
            fill_flow_ghosts(dom, &mut self.mu);
        }
        fill_flow_ghosts(dom, &mut self.p);
        fill_velocity_ghosts(dom, &mut self.u, false);
        // This step's advection is formed in `delta`, which each component needs only once its
        // right-hand side is built (one array of three per component less).
        advection(dom, &self.u, &mut self.delta);
        let (w1, w0) = match (self.have_prev, self.last_dt) {
            (true, Some(prev)) => {
                let w = dt / prev;
                (1.0 + 0.5 * w, -0.5 * w)
            }
            _ => (1.0, 0.0),
        };
        // The gap-averaged model carries momentum with the Poiseuille profile's factor 6/5.
        let inertia = if dom.gap.is_some() { crate::gap::POISEUILLE_INERTIA } else { 1.0 };
        let (w1, w0) = (inertia * w1, inertia * w0);
        let mut stats = StepStats { dt, ..Default::default() };
        let u_ref = max_speed(dom, &self.u);
        // The viscous solves work in the pressure solve's vectors (the two never overlap).
        self.viscous.lend(self.projection.lend_work(), b.len());
        for c in 0..dims {
            let (u, mu, p) = (&self.u, &self.mu, &self.p);
            let (adv, adv_prev, body, ub) = (&self.delta[c], &self.adv_prev[c], &self.body[c], self.body_uniform[c]);
            let tension = self.two_phase.as_ref().map(TwoPhase::tension);
            let g = self.params.gravity[c];
            let props = Props::of(self.uniform, &self.rho, &self.mu);
            let h2 = b.h * b.h;
            // Right-hand side of the viscous solve at one unknown face.
            let face_rhs = |f: usize| {
                let rf = props.rho_face(dom, c, f);
                let mut v = props.laplacian(dom, &u[c], c, f);
                if matches!(props, Props::Field { .. }) {
                    // T_c = (1/h^2) sum_(b != c) [mu_b+ (u_b(f+e_b) - u_b(f+e_b-e_c)) - mu_b- (u_b(f) - u_b(f-e_c))]
                    for bb in (0..dims).filter(|&bb| bb != c) {
                        let (mp, mm) = cv_viscosity(s, mu, c, bb, f);
                        let (eb, ec) = (s[bb], s[c]);
                        v += (mp * (u[bb][f + eb] - u[bb][f + eb - ec]) - mm * (u[bb][f] - u[bb][f - ec])) / h2;
                    }
                }
                let f_sigma = tension.map_or(0.0, |t| t.at(dom, &self.rho, c, f));
                v += rf * (-(w1 * adv[f] + w0 * adv_prev[f]) + g + body_at(body, ub, f) + f_sigma);
                v - face_gradient(dom, p, dom.outlet_pressure, c, f)
            };
            match props {
                Props::Uniform { rho, mu } => {
                    // Interior faces on whole rows, then the outlet faces one by one.
                    let (m, inv_h, sc, three) = (mu / h2, 1.0 / b.h, s[c], dims == 3);
                    let (uc, kind) = (&u[c], &dom.kind[c]);
                    par_rows_sum(b, face_counts(b, c), self.viscous.rhs_mut(), |st, out| {
                        let n = out.len();
                        let [x, xw, xe, xs, xn, xb, xt] = stencil_rows(uc, st, n, s, three);
                        let (a, ap) = (&adv[st..st + n], &adv_prev[st..st + n]);
                        let (pc, pl, kd) = (&p[st..st + n], &p[st - sc..st - sc + n], &kind[st..st + n]);
                        let lap = |i: usize| (xw[i] + xe[i]) + (xs[i] + xn[i]) + (xb[i] + xt[i]) - 6.0 * x[i];
                        if body.is_empty() {
                            // The same body acceleration on every face (`g + 0` is `g`).
                            let g = if ub == 0.0 { g } else { g + ub };
                            for i in 0..n {
                                let v = m * lap(i) + rho * (g - (w1 * a[i] + w0 * ap[i])) - (pc[i] - pl[i]) * inv_h;
                                out[i] = if kd[i] == FaceKind::Interior { v } else { 0.0 };
                            }
                        } else {
                            let ex = &body[st..st + n];
                            for i in 0..n {
                                let v =
                                    m * lap(i) + rho * (g + ex[i] - (w1 * a[i] + w0 * ap[i])) - (pc[i] - pl[i]) * inv_h;
                                out[i] = if kd[i] == FaceKind::Interior { v } else { 0.0 };
                            }
                        }
                        0.0
                    });
                    for &f in &dom.outlets[c] {
                        self.viscous.rhs_mut()[f] = face_rhs(f);
                    }
                }
                Props::Field { .. } => {
                    par_for_each(b, face_counts(b, c), self.viscous.rhs_mut(), |_, _, _, f, out| {
                        *out = if dom.is_unknown(c, f) { face_rhs(f) } else { 0.0 };
                    });
                }
            }
            for pf in &self.penalty[c] {
                let rf = props.rho_face(dom, c, pf.idx);
                self.viscous.rhs_mut()[pf.idx] += rf / dt * pf.weight * (pf.target - u[c][pf.idx]);
            }
            // The plates' friction, implicit (backward Euler): -k u* = -k u^n - k delta.
            if dom.gap.is_some() {
                let fr = &mut self.friction[c];
                crate::gap::plate_friction(dom, props, c, &self.penalty[c], fr);
                let (fr, uc) = (&*fr, &u[c]);
                par_for_each(b, face_counts(b, c), self.viscous.rhs_mut(), |_, _, _, f, out| *out -= fr[f] * uc[f]);
            }
            // This step's advection becomes the next step's history; `delta` starts at zero.
            std::mem::swap(&mut self.delta[c], &mut self.adv_prev[c]);
            self.delta[c].iter_mut().for_each(|x| *x = 0.0);
            let pen = &self.penalty[c];
            let fr = if dom.gap.is_some() { &self.friction[c][..] } else { &[] };
            stats.viscous[c] = self.viscous.solve(dom, props, c, dt, theta, &mut self.delta[c], u_ref, pen, fr);
            let d = &self.delta[c];
            par_for_each(b, face_counts(b, c), &mut self.u[c], |_, _, _, f, out| {
                if dom.is_unknown(c, f) {
                    *out += d[f];
                }
            });
        }
        // The grains' faces rub with their own friction (`plate_friction`), and the grains
        // may have moved: the projection's operator carries that friction, so it is rebuilt.
        self.projection.take_back_work(self.viscous.give_back());
        let plates = dom.has_plates();
        if (plates && self.penalty.iter().any(|p| !p.is_empty())) || self.has_inertial_faces() {
            self.projection.stale = true;
        }
        fill_velocity_ghosts(dom, &mut self.u, false);
        stats
    }

    /// Whether a forced face carries projection inertia ([`PenaltyFace::inertia`]).
    fn has_inertial_faces(&self) -> bool {
        self.penalty.iter().any(|p| p.iter().any(|pf| pf.inertia > 0.0))
    }

    /// Project the face velocity onto divergence-free fields with the step `dt` and add the
    /// increment to the pressure: `div(dt/rho grad phi) = div u`, `u -= dt/rho grad phi`,
    /// `p += phi` (the projection of stage 2, and the second projection after a forcing).
    ///
    /// On a gap-averaged grid the velocity answers a pressure change through the inertia and
    /// the implicit friction of the plates together, `(rho/dt + 12 mu / b^2) du = -grad phi`,
    /// so the projection's density is `rho + 12 mu dt / b^2`: with `rho` alone the pressure of
    /// a friction-dominated flow would reach its steady value only by a fraction
    /// `rho / (rho + 12 mu dt / b^2)` per step (1 % for the reference oil), and the surface
    /// tension, which the predictor balances against the same operator, would not be balanced.
    /// Each face takes the friction the predictor gave it ([`crate::gap::plate_friction`]): on
    /// the faces the forcing draws to a grain only the fluid's share, plus the grain's
    /// [`PenaltyFace::inertia`], so that a grain's faces answer a pressure change as the grain
    /// does (docs/method.md section 4, "Grains in the projection"). With the friction of the
    /// open fluid there instead, the pressure impulse reached the grains damped by
    /// `rho / (rho + 12 mu dt / b^2)` and mobile disks in the reference cell were unstable
    /// above dt of about 5e-4 s.
    ///
    /// Plates that the grid resolves ([`FlowDomain::with_resolved_gap`]) hold the fluid by its
    /// viscosity in the predictor; the projection's faces take `rho + mu lambda dt` with the
    /// slowest viscous mode `lambda` of their component across the gap, the least friction a
    /// change uniform across the gap meets (docs/method.md section 4, "A resolved gap").
    pub fn project(&mut self, dt: f64) -> SolveStats {
        fill_velocity_ghosts(&self.dom, &mut self.u, false);
        let inertial = self.has_inertial_faces();
        let plates = self.dom.has_plates();
        let (friction, uniform) = if !plates && !inertial {
            (None, self.uniform.map(|(r, _)| r))
        } else {
            // The density `rho_f + dt k_f + inertia_f`: the plates' friction of a gap-averaged
            // grid and the grains' inertia. Rebuilt only when the step, the properties or the
            // grains' faces may have changed (the predictor marks the operator stale when
            // grains are forced; the coupled step then projects two or more times with the
            // same faces).
            if dt != self.projection_dt || self.projection.stale {
                if plates && self.uniform.is_none() {
                    fill_flow_ghosts(&self.dom, &mut self.rho);
                    fill_flow_ghosts(&self.dom, &mut self.mu);
                }
                let props = Props::of(self.uniform, &self.rho, &self.mu);
                for c in 0..self.dom.dims {
                    if plates {
                        let coef = &mut self.friction[c];
                        crate::gap::plate_friction(&self.dom, props, c, &self.penalty[c], coef);
                        // (The predictor rebuilds the friction before its next use.)
                        for pf in &self.penalty[c] {
                            coef[pf.idx] += pf.inertia / dt;
                        }
                    } else {
                        // Without plates only the grains' faces carry a density of their own:
                        // (face, inertia / dt), sorted, a face met twice summed in order.
                        let (faces, penalty) = (&mut self.inertia_faces[c], &self.penalty[c]);
                        faces.clear();
                        faces.extend(penalty.iter().enumerate().map(|(k, pf)| (pf.idx, k)));
                        faces.sort_unstable();
                        let coef = &mut self.inertia_coef[c];
                        coef.clear();
                        for &(f, k) in faces.iter() {
                            let add = penalty[k].inertia / dt;
                            match coef.last_mut() {
                                Some((g, v)) if *g == f => *v += add,
                                _ => coef.push((f, 0.0 + add)),
                            }
                        }
                    }
                }
                self.projection.stale = true;
                self.projection_dt = dt;
            }
            // Grain faces rub less than the fluid's: no single density then.
            let grains = self.penalty.iter().any(|p| !p.is_empty());
            let uniform = match self.dom.gap {
                Some(gap) if !grains => {
                    let k = crate::gap::PLATE_FRICTION * dt / (gap * gap);
                    self.uniform.map(|(r, m)| r + k * m)
                }
                _ => None,
            };
            let coef = if plates {
                FaceCoefficients::Dense(&self.friction)
            } else {
                FaceCoefficients::Sparse(&self.inertia_coef)
            };
            (Some(FrictionDensity { coef, dt }), uniform)
        };
        let dom = &self.dom;
        let stats = self.projection.project(dom, &mut self.u, &mut self.p, &self.rho, friction, uniform, dt, true);
        fill_velocity_ghosts(dom, &mut self.u, false);
        stats
    }

    /// Stage 3: the predictor's advection is now the Adams-Bashforth history; move the clock on
    /// by `dt`.
    pub fn end_step(&mut self, dt: f64) {
        self.have_prev = true;
        self.last_dt = Some(dt);
        self.time += dt;
        self.steps += 1;
    }

    /// Make the flow two-phase with colour `c` (cells, padded layout): densities, viscosities
    /// (phase 1, phase 2) and interfacial tension. The curvature behind the surface-tension
    /// acceleration ([`TwoPhase::tension`]) is then updated at every step.
    pub fn set_two_phase(&mut self, c: Vec<f64>, density: [f64; 2], viscosity: [f64; 2], sigma: f64) {
        let len = self.dom.block.len();
        assert_eq!(c.len(), len);
        self.two_phase = Some(TwoPhase {
            c,
            density,
            viscosity,
            sigma,
            kappa: vec![0.0; len],
            advection: VofAdvection::new(&self.dom.block),
            ghosts: ColourGhosts::default(),
            covered: Vec::new(),
            plate_curvature: 0.0,
            source_colour: self.dom.sources().map(|_| 0.0).collect(),
            source_full: self.dom.sources().map(|_| 0.0).collect(),
        });
        self.update_properties();
    }

    /// rho and mu from the colour (paper eq. 6-7): rho = rho1 c + rho2 (1 - c), mu likewise.
    fn update_properties(&mut self) {
        let Some(tp) = &self.two_phase else { return };
        let b = &self.dom.block;
        let (c, [r1, r2], [m1, m2]) = (&tp.c, tp.density, tp.viscosity);
        par_for_each(b, b.n, &mut self.rho, |_, _, _, id, out| *out = r1 * c[id] + r2 * (1.0 - c[id]));
        par_for_each(b, b.n, &mut self.mu, |_, _, _, id, out| *out = m1 * c[id] + m2 * (1.0 - c[id]));
        self.properties_changed();
    }

    /// Carry the colour over dt with the current velocity, then update the properties and the
    /// curvature.
    fn advance_interface(&mut self, dt: f64) {
        let dom = &self.dom;
        fill_velocity_ghosts(dom, &mut self.u, false);
        if let Some(tp) = &mut self.two_phase {
            for ((_, cell, _), full) in dom.sources().zip(&mut tp.source_full) {
                *full = if tp.c[cell] > 0.5 { 1.0 } else { 0.0 };
            }
            let mut work = tp.ghosts.take_work();
            let (ghosts, kappa) = (&tp.ghosts, &tp.kappa);
            let mut fill = |f: &mut [f64]| ghosts.fill_with(dom, f, kappa, &mut work);
            tp.advection.set_outlets(&dom.block, &dom.outlets, &dom.fluid);
            // `delta` is free between predictors: its first array takes the face fluxes.
            let (flux, grains) = (&mut self.delta[0], ghosts.grain_colour(dom));
            tp.advection.advect(&dom.block, dom.dims, &mut tp.c, &self.u, dt, &mut fill, grains, flux);
            // A source cell gains its inlet's colour at the rate s; the sweeps credited it the
            // start-of-step indicator instead (the c_c div u terms), so the difference is
            // added (docs/method.md section 4, "Inlets on the plates").
            let sources = dom.sources().zip(tp.source_colour.iter().zip(&tp.source_full));
            for ((_, cell, rate), (&colour, &full)) in sources {
                tp.c[cell] = (tp.c[cell] + (colour - full) * rate * dt).clamp(0.0, 1.0);
            }
            fill(&mut tp.c);
            tp.ghosts.put_work(work);
        }
        self.update_properties();
        let dom = &self.dom;
        fill_flow_ghosts(dom, &mut self.rho);
        let advected = std::time::Instant::now();
        if let Some(tp) = &mut self.two_phase {
            let contact = tp.ghosts.angle.map(|a| a.is_some());
            // So is its scratch for the curvature.
            curvature(&dom.block, dom.dims, &tp.c, contact, &mut tp.kappa, &mut self.delta[0]);
        }
        self.curvature_seconds += advected.elapsed().as_secs_f64();
    }

    /// Contact angles (radians, through phase 1) of the box walls, `Face::ALL` order; None
    /// keeps 90 degrees. Needs [`FlowSolver::set_two_phase`] first.
    pub fn set_wall_angles(&mut self, angle: [Option<f64>; 6]) {
        if let Some(tp) = &mut self.two_phase {
            tp.ghosts.angle = angle;
        }
    }

    /// Contact angle `theta` (radians, through phase 1) on the masked solid, whose surface
    /// normal into the fluid at a point `x` is `normal(x)`. Needs [`FlowSolver::set_two_phase`].
    pub fn set_solid_angle(&mut self, theta: f64, normal: &dyn Fn([f64; 3]) -> [f64; 3]) {
        if let Some(tp) = &mut self.two_phase {
            tp.ghosts.set_solid(&self.dom, theta, normal);
        }
    }

    /// The phase each inlet injects, as a colour (1 phase 1, 0 phase 2), in the order of
    /// `dom.inlets`. Needs [`FlowSolver::set_two_phase`] first.
    pub fn set_inlet_colours(&mut self, colour: &[f64]) {
        if let Some(tp) = &mut self.two_phase {
            tp.ghosts.set_inlets(&self.dom, colour);
            tp.source_colour = self.dom.sources().map(|(k, _, _)| colour.get(k).copied().unwrap_or(0.0)).collect();
        }
    }

    /// Contact angles of the two plates (radians, through phase 1) of a gap-averaged grid:
    /// the meniscus across the gap adds [`crate::gap::plate_curvature`] to the pressure jump.
    /// Needs [`FlowSolver::set_two_phase`]; does nothing on a grid that resolves the gap.
    pub fn set_plate_angles(&mut self, theta_lo: f64, theta_hi: f64) {
        if let (Some(tp), Some(b)) = (&mut self.two_phase, self.dom.gap) {
            tp.plate_curvature = crate::gap::plate_curvature(theta_lo, theta_hi, b);
        }
    }

    /// Volume of phase 1 in the fluid cells outside every grain, m3 (a 2D grid counts a depth
    /// of one cell, a gap-averaged one the gap).
    pub fn phase_volume(&self) -> f64 {
        let Some(tp) = &self.two_phase else { return 0.0 };
        let b = &self.dom.block;
        let dom = &self.dom;
        let open = crate::loops::par_sum(b, b.n, |_, _, _, id| if tp.ghosts.is_open(dom, id) { tp.c[id] } else { 0.0 });
        open * dom.cell_volume()
    }

    /// Phase-1 volume carried out through the outlets since the start, m3.
    pub fn phase1_outflow(&self) -> f64 {
        self.two_phase.as_ref().map_or(0.0, |tp| tp.advection.outflow * self.dom.cell_volume())
    }

    /// The part of [`FlowSolver::phase1_outflow`] that left from cells holding at least
    /// [`crate::diagnostics::BODY_COLOUR`] of phase 1 (the water's body, not its traces), m3.
    pub fn phase1_body_outflow(&self) -> f64 {
        self.two_phase.as_ref().map_or(0.0, |tp| tp.advection.body_outflow * self.dom.cell_volume())
    }

    /// Phase-1 volume that the surfaces of grains put into the fluid (negative: took out),
    /// found no room beside its grain and was taken back along the interface away from every
    /// grain, summed with its sign over the run, m3 ([`crate::vof::spill::GrainSpill`]).
    pub fn relocated_volume(&self) -> f64 {
        self.two_phase.as_ref().map_or(0.0, |tp| tp.advection.spill.settled * self.dom.cell_volume())
    }

    /// Whether the colour of cell `id` is the fluid's (a fluid cell outside every grain).
    pub fn colour_counts(&self, id: usize) -> bool {
        match &self.two_phase {
            Some(tp) => tp.ghosts.is_open(&self.dom, id),
            None => self.dom.fluid[id],
        }
    }

    /// The cells inside grains (normal, contact angle) and the grains' surfaces: their colour
    /// becomes a ghost that imposes each grain's angle, and what the grains uncover and cover
    /// since the last call is booked so that phase 1 is conserved (docs/method.md, section 3,
    /// "Contact angle on grains and capillary forces" and "The colour at grain surfaces").
    /// Needs [`FlowSolver::set_two_phase`] first.
    pub fn set_grain_cells(&mut self, cells: &[GrainCell], surfaces: &[GrainSurface], held: bool) {
        if let Some(tp) = &mut self.two_phase {
            let mut before = std::mem::take(&mut tp.covered);
            before.clear();
            before.extend_from_slice(tp.ghosts.grain_cell_ids());
            tp.ghosts.set_grain_cells(&self.dom, cells, surfaces);
            if let Some(g) = tp.ghosts.grain_colour(&self.dom) {
                tp.advection.exchange(&tp.c, &before, cells, g, held);
            }
            tp.covered = before;
        }
    }

    /// Start from the pressure that balances the gradient part of the body and surface-tension
    /// accelerations a = g + f: div((1/rho) grad p) = div a (a projection of a with dt = 1), so
    /// that the first predictor does not carry the whole Laplace jump through the viscous
    /// solve.
    /// Before the first step of a grid with sources or inlet faces: project the rest state so
    /// that the velocity the interface is first advected with carries them and is divergence
    /// free (`div u = s`). Otherwise the first step would inject nothing: an inlet face carries
    /// its velocity from the start, but with the fluid beyond it at rest the cells behind it
    /// are sources, and where they hold phase 1 the advection's `c_c div u` term takes back
    /// what the inlet brought in (a deficit of Q dt in `cases/pack-injection-wet.toml`). The
    /// pressure is left as it was.
    fn start_sources(&mut self, dt: f64) {
        // `delta` is free before the first predictor: it keeps the pressure.
        let mut kept = std::mem::take(&mut self.delta[0]);
        kept.copy_from_slice(&self.p);
        self.project(dt);
        self.p.copy_from_slice(&kept);
        self.delta[0] = kept;
    }

    fn balance_initial_pressure(&mut self) {
        let dom = &self.dom;
        let b = &dom.block;
        fill_flow_ghosts(dom, &mut self.rho);
        for a in 0..dom.dims {
            let (body, ub, g) = (&self.body[a], self.body_uniform[a], self.params.gravity[a]);
            let tension = self.two_phase.as_ref().map(TwoPhase::tension);
            par_for_each(b, face_counts(b, a), &mut self.delta[a], |_, _, _, f, out| {
                let f_sigma = tension.map_or(0.0, |t| t.at(dom, &self.rho, a, f));
                *out = if dom.is_unknown(a, f) { g + body_at(body, ub, f) + f_sigma } else { 0.0 };
            });
        }
        self.projection.project(dom, &mut self.delta, &mut self.p, &self.rho, None, None, 1.0, false);
        // The operator now holds the plain density; the step's projection must rebuild its own
        // (on a gap-averaged grid it carries the plates' friction).
        self.projection.stale = true;
    }

    /// max |div u - s| over fluid cells, 1/s (`s` the sources of a gap-averaged grid).
    pub fn max_divergence(&self) -> f64 {
        Projection::max_divergence(&self.dom, &self.u)
    }

    /// The same body acceleration `value` (m/s2) on every face normal to axis `a` (a mean
    /// pressure gradient that drives a periodic flow, over the density), held without a field.
    pub fn set_uniform_body(&mut self, a: usize, value: f64) {
        self.body[a] = Vec::new();
        self.body_uniform[a] = value;
    }

    /// The body acceleration on the faces normal to axis `a`, m/s2, to set by hand
    /// (allocated, zero, on the first call for that axis).
    pub fn body_mut(&mut self, a: usize) -> &mut [f64] {
        if self.body[a].is_empty() {
            self.body[a] = vec![0.0; self.dom.block.len()];
        }
        &mut self.body[a]
    }

    /// Tell the solver that `rho` or `mu` were changed by hand (general kernels from now on,
    /// and the pressure operator is rebuilt).
    pub fn properties_changed(&mut self) {
        self.uniform = None;
        self.projection.stale = true;
    }

    /// Set every face of kind Wall to zero (after editing `u` by hand).
    pub fn enforce_walls(&mut self) {
        for a in 0..self.dom.dims {
            for (v, k) in self.u[a].iter_mut().zip(&self.dom.kind[a]) {
                if *k == FaceKind::Wall {
                    *v = 0.0;
                }
            }
        }
        fill_velocity_ghosts(&self.dom, &mut self.u, false);
    }
}
