//! Projection onto divergence-free fields (paper eq. 4; DESIGN step 8).
//!
//! ```text
//! div( (1/rho_f) grad phi ) = div u* / dt,   u = u* - (dt/rho_f) grad phi,   p += phi
//! ```
//! on fluid cells, with zero flux through walls and inlets (their velocity is fixed), phi = 0
//! at outlets (the pressure there is prescribed), and wrap-around at periodic faces. The face
//! gradient stencil here is the one the momentum predictor uses for grad p, so the discrete
//! projection is exact.

use crate::diagnostics::max_speed;
use crate::domain::{FaceKind, FlowDomain};
use crate::loops::{face_counts, par_for_each, par_max, par_rows_sum};
use crate::poisson::{Poisson, SolveStats};

/// Face density: the mean of the two cells, or the fluid cell's at an outlet.
#[inline(always)]
pub fn face_density(dom: &FlowDomain, rho: &[f64], a: usize, f: usize) -> f64 {
    let l = f - dom.block.stride()[a];
    match (dom.fluid[l], dom.fluid[f]) {
        (true, true) => 0.5 * (rho[l] + rho[f]),
        (true, false) => rho[l],
        _ => rho[f],
    }
}

/// Density that the projection adds on every face: `dt k_f` with `k_f` the coefficient of a
/// friction that the predictor treats implicitly (the plates of a gap-averaged grid, Pa s /
/// m2), so that a pressure change moves the velocity through inertia and friction together,
/// `(rho_f / dt + k_f) du = -grad phi` (docs/method.md section 4, "Projection").
#[derive(Debug, Clone, Copy)]
pub struct FrictionDensity<'a> {
    /// The friction coefficient of the faces, per component (0 on faces that are not
    /// unknowns).
    pub coef: FaceCoefficients<'a>,
    /// The step, s.
    pub dt: f64,
}

/// A coefficient per face of each component.
#[derive(Debug, Clone, Copy)]
pub enum FaceCoefficients<'a> {
    /// Every face's, in the padded layout.
    Dense(&'a [Vec<f64>; 3]),
    /// The faces that have one, as (face, coefficient) sorted by face, each face once; 0 on
    /// the others (the grains' faces of a grid without plates: a few per cent of the faces).
    Sparse(&'a SparseFaces),
}

/// Per component, (face, coefficient) sorted by face.
pub type SparseFaces = [Vec<(usize, f64)>; 3];

impl FaceCoefficients<'_> {
    /// The coefficient of face `f` normal to `a`.
    #[inline(always)]
    pub fn get(&self, a: usize, f: usize) -> f64 {
        match self {
            FaceCoefficients::Dense(c) => c[a][f],
            FaceCoefficients::Sparse(c) => c[a].binary_search_by_key(&f, |&(g, _)| g).map_or(0.0, |i| c[a][i].1),
        }
    }
}

/// The projection's density of face `f` normal to `a`: [`face_density`] plus the implicit
/// friction's `dt k_f` when there is one.
#[inline(always)]
pub fn projection_density(dom: &FlowDomain, rho: &[f64], friction: Option<FrictionDensity>, a: usize, f: usize) -> f64 {
    let r = face_density(dom, rho, a, f);
    match friction {
        Some(fr) => with_friction(r, fr.dt, fr.coef.get(a, f)),
        None => r,
    }
}

/// The face density `r` with a friction `k` treated implicitly over `dt`: `r + dt k`.
#[inline(always)]
fn with_friction(r: f64, dt: f64, k: f64) -> f64 {
    r + dt * k
}

/// The friction of `friction` when it is given on every face; None when it is given on a few
/// faces only (the whole-grid loops then take none, and those faces are set after them).
fn dense_part(friction: Option<FrictionDensity>) -> Option<FrictionDensity> {
    friction.filter(|fr| matches!(fr.coef, FaceCoefficients::Dense(_)))
}

/// The faces of a sparse `friction` with their coefficients, per component (none for a dense
/// one or none).
fn sparse_faces<'a>(friction: &Option<FrictionDensity<'a>>) -> Option<(&'a SparseFaces, f64)> {
    match friction {
        Some(FrictionDensity { coef: FaceCoefficients::Sparse(c), dt }) => Some((c, *dt)),
        _ => None,
    }
}

/// Gradient of a cell field across face `f` normal to `a`, with `outside` the value beyond an
/// outlet face (prescribed pressure). Zero on fixed faces.
#[inline(always)]
pub fn face_gradient(dom: &FlowDomain, field: &[f64], outside: f64, a: usize, f: usize) -> f64 {
    let h = dom.block.h;
    let l = f - dom.block.stride()[a];
    match dom.kind[a][f] {
        FaceKind::Interior => (field[f] - field[l]) / h,
        FaceKind::Outlet => {
            let k = dom.outlet_factor(a, f);
            if dom.fluid[l] && !dom.fluid[f] {
                k * (outside - field[l]) / h
            } else {
                k * (field[f] - outside) / h
            }
        }
        _ => 0.0,
    }
}

/// The projection step and its Poisson solver. The operator depends on the density only (not
/// on dt), so it is rebuilt only when the density changes.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Projection {
    /// The pressure solver.
    pub poisson: Poisson,
    rhs: Vec<f64>,
    phi: Vec<f64>,
    /// Step of the increment held in `phi` (0 before the first projection).
    phi_dt: f64,
    /// True when the coefficients must be rebuilt before the next projection.
    pub stale: bool,
    /// Scratch: the velocities of a sparse friction's faces before the bulk update.
    #[serde(skip)]
    held: Vec<f64>,
}

impl Projection {
    /// A projection on `dom`, solving to relative tolerance `tol`.
    pub fn new(dom: &FlowDomain, tol: f64) -> Self {
        let b = &dom.block;
        let mut active = vec![false; b.len()];
        for (i, j, k) in b.owned() {
            let id = b.idx(i, j, k);
            active[id] = dom.fluid[id];
        }
        Projection {
            poisson: Poisson::new(b.clone(), dom.periodic, &active, tol),
            rhs: vec![0.0; b.len()],
            phi: vec![0.0; b.len()],
            phi_dt: 0.0,
            stale: true,
            held: Vec::new(),
        }
    }

    /// Lend the solve's work vectors between projections: the conjugate gradients' three and
    /// the right-hand side, each written by a projection before it is read.
    pub fn lend_work(&mut self) -> [Vec<f64>; 4] {
        let [r, p, w] = self.poisson.lend_work();
        [r, p, w, std::mem::take(&mut self.rhs)]
    }

    /// Take back what [`Projection::lend_work`] lent.
    pub fn take_back_work(&mut self, work: [Vec<f64>; 4]) {
        let [r, p, w, rhs] = work;
        self.poisson.take_back_work([r, p, w]);
        self.rhs = rhs;
        let len = self.phi.len();
        if self.rhs.len() != len {
            self.rhs.resize(len, 0.0);
        }
    }

    /// Set the Poisson coefficients 1/(rho_f h^2) from the cell densities `rho` (plus the
    /// face density of an implicit `friction`, [`projection_density`]).
    pub fn set_coefficients(&mut self, dom: &FlowDomain, rho: &[f64], friction: Option<FrictionDensity>) {
        self.stale = false;
        let b = &dom.block;
        let h2 = b.h * b.h;
        let lv = &mut self.poisson.levels[0];
        for a in 0..3 {
            lv.c[a].iter_mut().for_each(|v| *v = 0.0);
            lv.d[a].clear();
        }
        // Interior faces take the friction here only when every face has one; the few faces
        // of a sparse one are set after the loop (outlets, few, take theirs in it).
        let bulk = dense_part(friction);
        for a in 0..dom.dims {
            let s = b.stride()[a];
            let counts = face_counts(b, a);
            let image = |ijk: [isize; 3]| {
                let mut low = ijk;
                low[a] = 0;
                b.idx(low[0], low[1], low[2])
            };
            for k in 0..counts[2] as isize {
                for j in 0..counts[1] as isize {
                    for i in 0..counts[0] as isize {
                        let f = b.idx(i, j, k);
                        match dom.kind[a][f] {
                            FaceKind::Interior => lv.c[a][f] = 1.0 / projection_density(dom, rho, bulk, a, f) / h2,
                            FaceKind::Outlet => {
                                let cell = if dom.fluid[f] { f } else { f - s };
                                let r = projection_density(dom, rho, friction, a, f);
                                lv.dirichlet_mut(a)[cell] += dom.outlet_factor(a, f) / r / h2;
                            }
                            FaceKind::Image => lv.c[a][f] = lv.c[a][image([i, j, k])],
                            _ => {}
                        }
                    }
                }
            }
            if let Some((faces, dt)) = sparse_faces(&friction) {
                for &(f, kf) in &faces[a] {
                    if dom.kind[a][f] == FaceKind::Interior {
                        lv.c[a][f] = 1.0 / with_friction(face_density(dom, rho, a, f), dt, kf) / h2;
                    }
                }
                // The periodic images copy their low faces again.
                if dom.periodic[a] {
                    for &(f, _) in &faces[a] {
                        let ijk = b.ijk_of(f);
                        if ijk[a] == 0 {
                            let mut high = ijk;
                            high[a] = b.n[a] as isize;
                            let g = b.idx(high[0], high[1], high[2]);
                            if dom.kind[a][g] == FaceKind::Image {
                                lv.c[a][g] = lv.c[a][f];
                            }
                        }
                    }
                }
            }
        }
        self.poisson.update();
    }

    /// Project `u` (in: u*, out: divergence-free, or `div u = s` in the source cells of a
    /// gap-averaged grid when `sources`) and add phi to `p`. Coefficients must be set.
    /// `uniform_rho` is the density when it is the same on every face, friction included
    /// (whole-row kernels); else each face's is [`projection_density`].
    #[allow(clippy::too_many_arguments)]
    pub fn project(
        &mut self,
        dom: &FlowDomain,
        u: &mut [Vec<f64>; 3],
        p: &mut [f64],
        rho: &[f64],
        friction: Option<FrictionDensity>,
        uniform_rho: Option<f64>,
        dt: f64,
        sources: bool,
    ) -> SolveStats {
        if self.stale {
            self.set_coefficients(dom, rho, friction);
        }
        let b = &dom.block;
        let h = b.h;
        let s = b.stride();
        let dims = dom.dims;
        {
            let fluid = &dom.fluid;
            let uu = &*u;
            let k = -1.0 / (h * dt);
            par_rows_sum(b, b.n, &mut self.rhs, |st, out| {
                let n = out.len();
                let (ux, uxe) = (&uu[0][st..st + n], &uu[0][st + 1..st + 1 + n]);
                let (uy, uyn) = (&uu[1][st..st + n], &uu[1][st + s[1]..st + s[1] + n]);
                let fl = &fluid[st..st + n];
                if dims == 3 {
                    let (uz, uzt) = (&uu[2][st..st + n], &uu[2][st + s[2]..st + s[2] + n]);
                    for i in 0..n {
                        let div = (uxe[i] - ux[i]) + (uyn[i] - uy[i]) + (uzt[i] - uz[i]);
                        out[i] = if fl[i] { k * div } else { 0.0 };
                    }
                } else {
                    for i in 0..n {
                        let div = (uxe[i] - ux[i]) + (uyn[i] - uy[i]);
                        out[i] = if fl[i] { k * div } else { 0.0 };
                    }
                }
                0.0
            });
        }
        if sources {
            // div u = s: the right-hand side -div u / dt gains s / dt.
            for (_, cell, rate) in dom.sources() {
                self.rhs[cell] += rate / dt;
            }
        }
        let umax = max_speed(dom, u);
        // The last increment, rescaled to this step (phi ~ dt dp/dt), is the initial guess: in
        // a slowly changing flow it leaves a smaller residual than zero does.
        let guess = if self.phi_dt > 0.0 { dt / self.phi_dt } else { 0.0 };
        self.phi.iter_mut().for_each(|v| *v *= guess);
        self.phi_dt = dt;
        // Residual r = -div(u_new) / dt: stop when max|div u| <= tol max|u*| / h.
        let stats = self.poisson.solve(&mut self.rhs, &mut self.phi, (umax / (h * dt)).max(1e-300));
        let phi = &self.phi;
        for a in 0..dims {
            match uniform_rho {
                Some(r) => {
                    // Interior faces on whole rows, then the outlets one by one.
                    let (kind, sa, coef) = (&dom.kind[a], s[a], dt / (r * h));
                    par_rows_sum(b, face_counts(b, a), &mut u[a], |st, out| {
                        let n = out.len();
                        let (pc, pl, kd) = (&phi[st..st + n], &phi[st - sa..st - sa + n], &kind[st..st + n]);
                        for i in 0..n {
                            let du = coef * (pc[i] - pl[i]);
                            out[i] -= if kd[i] == FaceKind::Interior { du } else { 0.0 };
                        }
                        0.0
                    });
                    for &f in &dom.outlets[a] {
                        u[a][f] -= dt / r * face_gradient(dom, phi, 0.0, a, f);
                    }
                }
                None => {
                    // A sparse friction's faces keep their velocity through the bulk loop and
                    // are updated with their own density after it.
                    let sparse = sparse_faces(&friction);
                    if let Some((faces, _)) = sparse {
                        self.held.clear();
                        self.held.extend(faces[a].iter().map(|&(f, _)| u[a][f]));
                    }
                    let bulk = dense_part(friction);
                    par_for_each(b, face_counts(b, a), &mut u[a], |_, _, _, f, out| {
                        if dom.is_unknown(a, f) {
                            *out -= dt / projection_density(dom, rho, bulk, a, f) * face_gradient(dom, phi, 0.0, a, f);
                        }
                    });
                    if let Some((faces, fdt)) = sparse {
                        for (&(f, kf), &before) in faces[a].iter().zip(&self.held) {
                            if dom.is_unknown(a, f) {
                                let r = with_friction(face_density(dom, rho, a, f), fdt, kf);
                                u[a][f] = before - dt / r * face_gradient(dom, phi, 0.0, a, f);
                            }
                        }
                    }
                }
            }
        }
        let fluid = &dom.fluid;
        par_rows_sum(b, b.n, p, |st, out| {
            let n = out.len();
            let (ph, fl) = (&phi[st..st + n], &fluid[st..st + n]);
            for i in 0..n {
                out[i] += if fl[i] { ph[i] } else { 0.0 };
            }
            0.0
        });
        stats
    }

    /// max |div u - s| over fluid cells, 1/s (`s` the sources of a gap-averaged grid).
    pub fn max_divergence(dom: &FlowDomain, u: &[Vec<f64>; 3]) -> f64 {
        let b = &dom.block;
        let s = b.stride();
        let div = |c: usize| (0..dom.dims).map(|a| u[a][c + s[a]] - u[a][c]).sum::<f64>() / b.h;
        let bulk = par_max(b, b.n, |_, _, _, c| {
            if !dom.fluid[c] {
                return 0.0;
            }
            if dom.source_cells.binary_search(&c).is_ok() {
                0.0
            } else {
                div(c).abs()
            }
        });
        dom.sources().map(|(_, c, rate)| (div(c) - rate).abs()).fold(bulk, f64::max)
    }
}
