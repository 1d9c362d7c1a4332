//! Implicit viscosity (DESIGN step 7): for each velocity component, the theta scheme
//!
//! ```text
//! (rho_f / dt) u* - theta V(u*) = rhs,   V(u)_f = (1/h^2) sum_b [ mu_b+ (u_(f+e_b) - u_f) - mu_b- (u_f - u_(f-e_b)) ]
//! ```
//! (the part of div(mu (grad u + grad u^T)) that acts on the component itself: the grad-u
//! part, and, with variable viscosity, the transpose term's own-component part
//! `d_c(mu d_c u_c)`, so that the control-volume faces normal to the component carry `2 mu`;
//! the transpose term's cross-component part is explicit, see [`crate::solver`]). With
//! variable viscosity the own-component part takes weight 1 instead of theta in the implicit
//! operator ([`cv_viscosity`]).
//! It is solved for the correction delta = u* - u^n with homogeneous boundary ghosts by
//! Jacobi-preconditioned conjugate gradients. Each row is multiplied by the row scale of
//! [`crate::boundary::viscous_row_scale`], which makes the second-order wall closure symmetric.
//! `mu_b` is twice the cell viscosity on the control-volume faces normal to the component
//! ([`cv_viscosity`]) and the mean of the four surrounding cells on the others. With the same
//! viscosity everywhere the fast kernels use `mu` on every face instead: for a divergence-free
//! field the two differ by `mu d_c(div u) = 0`.

use crate::boundary::{fill_component_ghosts, viscous_row_scale};
use crate::domain::FlowDomain;
use crate::loops::{dot, face_counts, max_abs, par_for_each, par_max, par_rows3, par_rows_sum, stencil_rows};
use crate::poisson::SolveStats;
use crate::projection::face_density;

/// Viscosity on the two control-volume faces of velocity face `f` (component `c`) along `b`:
/// `2 mu` of the cell on the faces normal to the component (the grad-u part and the
/// transpose term's own-component part `d_c(mu d_c u_c)` together), the four-cell mean on
/// the others. Leaving the own-component part explicit made a water-oil interface (viscosity
/// ratio 340) unstable at 1/16 mm cells: a 1e-20 m/s seed grew to 4 m/s in 100 steps of the
/// capillary time step, and it still grew at a seventh of it. The implicit operator weighs
/// the grad-u part by theta and the own-component part by 1 (backward Euler): with both at
/// theta = 1/2, the explicit half of the own-component part is cancelled by the explicit
/// cross-component part only where the field is divergence-free across the stencil, which
/// fails at an outlet, and a strip with a no-slip wall beside its outlet grew 1.5 m/s there.
#[inline(always)]
pub fn cv_viscosity(s: [usize; 3], mu: &[f64], c: usize, b: usize, f: usize) -> (f64, f64) {
    let ec = s[c];
    if b == c {
        (2.0 * mu[f], 2.0 * mu[f - ec])
    } else {
        let eb = s[b];
        let plus = 0.25 * (mu[f] + mu[f - ec] + mu[f + eb] + mu[f - ec + eb]);
        let minus = 0.25 * (mu[f] + mu[f - ec] + mu[f - eb] + mu[f - ec - eb]);
        (plus, minus)
    }
}

/// V(x) at face `f` of component `c` (ghosts of `x` filled).
#[inline(always)]
pub fn laplacian(dom: &FlowDomain, mu: &[f64], x: &[f64], c: usize, f: usize) -> f64 {
    let s = dom.block.stride();
    let mut v = 0.0;
    for b in 0..dom.dims {
        let (mp, mm) = cv_viscosity(s, mu, c, b, f);
        v += mp * (x[f + s[b]] - x[f]) - mm * (x[f] - x[f - s[b]]);
    }
    v / (dom.block.h * dom.block.h)
}

/// Density and viscosity as the viscous kernels see them: uniform values (the fast path of
/// single-phase flow) or cell fields.
#[derive(Debug, Clone, Copy)]
pub enum Props<'a> {
    /// The same density and viscosity everywhere.
    Uniform {
        /// Density, kg/m3.
        rho: f64,
        /// Dynamic viscosity, Pa s.
        mu: f64,
    },
    /// Cell fields (ghosts filled).
    Field {
        /// Density per cell.
        rho: &'a [f64],
        /// Viscosity per cell.
        mu: &'a [f64],
    },
}

impl<'a> Props<'a> {
    /// The uniform values when there are some, else the cell fields `rho` and `mu`.
    pub fn of(uniform: Option<(f64, f64)>, rho: &'a [f64], mu: &'a [f64]) -> Self {
        match uniform {
            Some((rho, mu)) => Props::Uniform { rho, mu },
            None => Props::Field { rho, mu },
        }
    }
}

impl Props<'_> {
    /// Face density.
    #[inline(always)]
    pub fn rho_face(&self, dom: &FlowDomain, c: usize, f: usize) -> f64 {
        match *self {
            Props::Uniform { rho, .. } => rho,
            Props::Field { rho, .. } => face_density(dom, rho, c, f),
        }
    }

    /// V(x) at face `f` of component `c`.
    #[inline(always)]
    pub fn laplacian(&self, dom: &FlowDomain, x: &[f64], c: usize, f: usize) -> f64 {
        match *self {
            Props::Uniform { mu, .. } => {
                let s = dom.block.stride();
                let mut v = 0.0;
                for b in 0..dom.dims {
                    v += x[f + s[b]] + x[f - s[b]] - 2.0 * x[f];
                }
                mu * v / (dom.block.h * dom.block.h)
            }
            Props::Field { mu, .. } => laplacian(dom, mu, x, c, f),
        }
    }

    /// Sum of the viscous neighbour coefficients (Jacobi diagonal part) at face `f`.
    #[inline(always)]
    fn diag_sum(&self, dom: &FlowDomain, c: usize, f: usize) -> f64 {
        let h2 = dom.block.h * dom.block.h;
        match *self {
            Props::Uniform { mu, .. } => 2.0 * dom.dims as f64 * mu / h2,
            Props::Field { mu, .. } => {
                let s = dom.block.stride();
                (0..dom.dims)
                    .map(|b| {
                        let (mp, mm) = cv_viscosity(s, mu, c, b, f);
                        mp + mm
                    })
                    .sum::<f64>()
                    / h2
            }
        }
    }
}

/// A face where the predictor is drawn implicitly towards a target velocity: the momentum
/// equation gains `(rho_f/dt) w (target - u*)` (docs/method.md, "Implicit forcing").
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PenaltyFace {
    /// Flat index of the face.
    pub idx: usize,
    /// Dimensionless weight w >= 0.
    pub weight: f64,
    /// Target velocity, m/s.
    pub target: f64,
    /// Density the projection adds to the face's, kg/m3: the grain's inertia in place of the
    /// fictitious fluid's, so that the pressure moves a grain's faces as it moves the grain
    /// (docs/method.md section 4, "Grains in the projection"); 0: none.
    pub inertia: f64,
}

/// Row-scale code of a fixed face (not an unknown of the viscous solve); its scale is 0.
const FIXED: u8 = 5;
/// Row scale for `k` adjacent no-slip walls: (3/4)^k, then 0 for [`FIXED`] (and padding, so
/// that `code & 7` indexes it).
const SCALE: [f64; 8] = [1.0, 0.75, 0.5625, 0.421875, 0.31640625, 0.0, 0.0, 0.0];

/// One row of the viscous operator's input: the seven stencil rows of `x`
/// (`[centre, -x, +x, -y, +y, -z, +z]`), the stored diagonal and the row-scale codes.
#[derive(Clone, Copy)]
struct Stencil<'a> {
    x: [&'a [f64]; 7],
    diag: &'a [f64],
    code: &'a [u8],
}

/// `out = S [d x_C - sum of k+-_b x_+-b]` on one row of component `C`'s faces starting at
/// `st`, the off-diagonal entries formed from the viscosity rows as [`off_diagonal`] forms
/// them (the same products in the same order, so the same values), in one pass without
/// bounds checks or branches.
#[inline(always)]
fn field_row<const C: usize, const THREE: bool>(
    sten: Stencil,
    mu: &[f64],
    st: usize,
    s: [usize; 3],
    k: OperatorScales,
    out: &mut [f64],
) {
    let n = out.len();
    let row = |o: isize| {
        let a = (st as isize + o) as usize;
        &mu[a..a + n]
    };
    let ec = s[C] as isize;
    let (m0, m1) = (row(0), row(-ec));
    // The viscosity rows of the edges above (f + e_b, f - e_c + e_b) and below (f - e_b,
    // f - e_c - e_b) along axis `b`; unused along the component's own axis and along z in 2D.
    let edges = |b: usize| {
        if b == C || (b == 2 && !THREE) {
            [m0; 4]
        } else {
            let eb = s[b] as isize;
            [row(eb), row(eb - ec), row(-eb), row(-ec - eb)]
        }
    };
    let e = [edges(0), edges(1), edges(2)];
    let [xc, xw, xe, xs, xn, xb, xt] = sten.x.map(|v| &v[..n]);
    let (dg, cd) = (&sten.diag[..n], &sten.code[..n]);
    for i in 0..n {
        let sc = SCALE[(cd[i] & 7) as usize];
        let mut q = [0.0; 6];
        for b in 0..3 {
            if b == 2 && !THREE {
                continue;
            }
            let (kb, mp, mm) = if b == C {
                (sc * k.k_own, 2.0 * m0[i], 2.0 * m1[i])
            } else {
                let [pa, pb, ma, mb] = e[b];
                (sc * k.k_mu, 0.25 * (m0[i] + m1[i] + pa[i] + pb[i]), 0.25 * (m0[i] + m1[i] + ma[i] + mb[i]))
            };
            q[2 * b] = kb * mp;
            q[2 * b + 1] = kb * mm;
        }
        out[i] = dg[i] * xc[i]
            - (q[0] * xe[i] + q[1] * xw[i])
            - (q[2] * xn[i] + q[3] * xs[i])
            - (q[4] * xt[i] + q[5] * xb[i]);
    }
}

/// The factors of the viscous operator's off-diagonal entries: `theta / h^2`, and for the
/// transpose part of a component's own direction `(1 + theta) / (2 h^2)`, implicit with weight
/// 1 whatever theta (see [`cv_viscosity`]).
#[derive(Debug, Clone, Copy)]
struct OperatorScales {
    k_mu: f64,
    k_own: f64,
}

impl OperatorScales {
    fn new(theta: f64, h: f64) -> Self {
        OperatorScales { k_mu: theta / (h * h), k_own: 0.5 * (1.0 + theta) / (h * h) }
    }

    /// `(mu_b+, mu_b-, k)` of face `f` of component `c` along axis `bb`: the entries are
    /// `k mu_b+-`.
    #[inline(always)]
    fn viscosities(self, props: Props, s: [usize; 3], c: usize, bb: usize, f: usize) -> (f64, f64, f64) {
        match props {
            Props::Uniform { mu, .. } => (mu, mu, self.k_mu),
            Props::Field { mu, .. } => {
                let (mp, mm) = cv_viscosity(s, mu, c, bb, f);
                (mp, mm, if bb == c { self.k_own } else { self.k_mu })
            }
        }
    }
}

/// The row-scaled off-diagonal entries `S k+-_b` of face `f` of component `c`, in the order
/// `[+x, -x, +y, -y, +z, -z]` (zero along z in 2D, and all zero on a face of scale `S = 0`,
/// whose viscosities are not read).
#[inline(always)]
fn off_diagonal(props: Props, s: [usize; 3], dims: usize, c: usize, f: usize, sc: f64, k: OperatorScales) -> [f64; 6] {
    let mut q = [0.0; 6];
    if sc == 0.0 {
        return q;
    }
    for bb in 0..dims {
        let (mp, mm, kb) = k.viscosities(props, s, c, bb, f);
        q[2 * bb] = sc * kb * mp;
        q[2 * bb + 1] = sc * kb * mm;
    }
    q
}

/// Solver state for the implicit viscous step (its work vectors are lent to it for each
/// predictor, [`Viscous::lend`]).
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Viscous {
    /// Relative tolerance on the residual max-norm.
    pub tol: f64,
    /// Iteration cap.
    pub max_iter: usize,
    /// Per face: number of adjacent no-slip walls (the row scale is (3/4)^code), or FIXED.
    code: [Vec<u8>; 3],
    /// Work vectors (residual, search direction, product): lent by the pressure solve for
    /// the predictor ([`Viscous::lend`]), sized on first use otherwise.
    #[serde(skip)]
    r: Vec<f64>,
    #[serde(skip)]
    p: Vec<f64>,
    #[serde(skip)]
    q: Vec<f64>,
    /// Variable properties (or forced faces): per face, the row-scaled diagonal `S d` with
    /// `d = rho_f/dt + sum of the k` (plus the forcing's and the friction's parts), set once
    /// per solve (sized on the first such solve). The off-diagonal entries `S k+-_b`,
    /// `k+-_b = theta mu_b+- / h^2`, are formed from the viscosity where they are used
    /// ([`off_diagonal`]): storing them took 48 bytes per face more. Lent with the other work
    /// vectors ([`Viscous::lend`]).
    #[serde(skip)]
    diag: Vec<f64>,
    /// True while `diag` holds the diagonal of the current solve.
    use_coef: bool,
    /// Scratch: the residuals of the penalised faces while the tolerance scale is measured.
    held: Vec<f64>,
}

impl Viscous {
    /// Work vectors and row-scale codes for `dom`.
    pub fn new(dom: &FlowDomain, tol: f64) -> Self {
        let b = &dom.block;
        let len = b.len();
        let mut code = [vec![FIXED; len], vec![FIXED; len], vec![FIXED; len]];
        for c in 0..dom.dims {
            let counts = face_counts(b, c);
            for k in 0..counts[2] as isize {
                for j in 0..counts[1] as isize {
                    for i in 0..counts[0] as isize {
                        let f = b.idx(i, j, k);
                        if dom.is_unknown(c, f) {
                            let s = viscous_row_scale(dom, c, (i, j, k));
                            code[c][f] = SCALE.iter().position(|&v| (v - s).abs() < 1e-12).unwrap_or(0) as u8;
                        }
                    }
                }
            }
        }
        Viscous {
            tol,
            max_iter: 1000,
            code,
            r: Vec::new(),
            p: Vec::new(),
            q: Vec::new(),
            diag: Vec::new(),
            use_coef: false,
            held: Vec::new(),
        }
    }

    /// y = S [(rho_f/dt) x - theta V(x)] on the unknown faces of component `c`; returns x . y.
    fn apply(&self, dom: &FlowDomain, props: Props, c: usize, dt: f64, theta: f64, x: &[f64], y: &mut [f64]) -> f64 {
        let b = &dom.block;
        let code = &self.code[c];
        let inv_dt = 1.0 / dt;
        if let (Props::Uniform { rho, mu }, false) = (props, self.use_coef) {
            // Seven-point stencil on whole rows: y = S (d x_C - m sum of the six neighbours),
            // d = rho/dt + 6 m, m = theta mu / h^2. In 2D the two z neighbours are x_C itself,
            // which cancels the extra 2 m of d.
            let s = b.stride();
            let m = theta * mu / (b.h * b.h);
            let d = rho * inv_dt + 6.0 * m;
            let three = dom.dims == 3;
            return par_rows_sum(b, face_counts(b, c), y, |st, out| {
                let n = out.len();
                let [xc, xw, xe, xs, xn, xb, xt] = stencil_rows(x, st, n, s, three);
                let cd = &code[st..st + n];
                for i in 0..n {
                    let nb = (xw[i] + xe[i]) + (xs[i] + xn[i]) + (xb[i] + xt[i]);
                    out[i] = SCALE[(cd[i] & 7) as usize] * (d * xc[i] - m * nb);
                }
                dot(xc, out)
            });
        }
        // Variable properties: the stored diagonal and the six off-diagonal entries of each
        // face formed from the viscosity (on rows of the viscosity, so that the loop has no
        // bounds checks; the same products as [`off_diagonal`]).
        let (diag, s, three, dims) = (&self.diag, b.stride(), dom.dims == 3, dom.dims);
        let k = OperatorScales::new(theta, b.h);
        par_rows_sum(b, face_counts(b, c), y, |st, out| {
            let n = out.len();
            let [xc, xw, xe, xs, xn, xb, xt] = stencil_rows(x, st, n, s, three);
            let (dg, cd) = (&diag[st..st + n], &code[st..st + n]);
            let mu = match props {
                Props::Field { mu, .. } => mu,
                Props::Uniform { .. } => {
                    for i in 0..n {
                        let q = off_diagonal(props, s, dims, c, st + i, SCALE[(cd[i] & 7) as usize], k);
                        out[i] = dg[i] * xc[i]
                            - (q[0] * xe[i] + q[1] * xw[i])
                            - (q[2] * xn[i] + q[3] * xs[i])
                            - (q[4] * xt[i] + q[5] * xb[i]);
                    }
                    return dot(xc, out);
                }
            };
            let sten = Stencil { x: [xc, xw, xe, xs, xn, xb, xt], diag: dg, code: cd };
            match (c, three) {
                (0, true) => field_row::<0, true>(sten, mu, st, s, k, out),
                (1, true) => field_row::<1, true>(sten, mu, st, s, k, out),
                (2, true) => field_row::<2, true>(sten, mu, st, s, k, out),
                (0, false) => field_row::<0, false>(sten, mu, st, s, k, out),
                _ => field_row::<1, false>(sten, mu, st, s, k, out),
            }
            dot(xc, out)
        })
    }

    /// The right-hand side of the next [`Viscous::solve`] (unscaled), to be filled on every
    /// face of the component's rows; the solve scales it in place into its residual.
    pub fn rhs_mut(&mut self) -> &mut [f64] {
        &mut self.r
    }

    /// Take four work vectors of the grid's length for the solves to come (the pressure
    /// solve's, free while the predictor runs: the two solves never overlap): residual,
    /// search direction, product and diagonal. Sized here when `work` is empty.
    pub fn lend(&mut self, work: [Vec<f64>; 4], len: usize) {
        [self.r, self.p, self.q, self.diag] = work;
        for v in [&mut self.r, &mut self.p, &mut self.q, &mut self.diag] {
            if v.len() != len {
                v.resize(len, 0.0);
            }
        }
    }

    /// Give the work vectors back (empty ones if none were lent).
    pub fn give_back(&mut self) -> [Vec<f64>; 4] {
        [
            std::mem::take(&mut self.r),
            std::mem::take(&mut self.p),
            std::mem::take(&mut self.q),
            std::mem::take(&mut self.diag),
        ]
    }

    /// Solve for `delta` (zero on entry) with the right-hand side set in
    /// [`Viscous::rhs_mut`] (unscaled), component `c`.
    /// Stops when the residual is below `tol` times the larger of the initial residual and
    /// `(rho/dt) u_ref`: the correction is then accurate to `tol` of the velocity scale `u_ref`
    /// (max|u|), however small this step's change is. `penalty` adds `(rho_f/dt) w` to the
    /// diagonal of the listed faces (the implicit forcing of immersed grains); `friction`
    /// (empty: none) adds a per-face coefficient `k_f` to the diagonal, the implicit part of
    /// a linear drag `-k_f u` (the plates of a gap-averaged grid).
    pub fn solve(
        &mut self,
        dom: &FlowDomain,
        props: Props,
        c: usize,
        dt: f64,
        theta: f64,
        delta: &mut [f64],
        u_ref: f64,
        penalty: &[PenaltyFace],
        friction: &[f64],
    ) -> SolveStats {
        let b = &dom.block;
        let counts = face_counts(b, c);
        let code = &self.code[c];
        // Scaled right-hand side; the inverse Jacobi diagonal is a five-entry table for uniform
        // properties and `1 / diag` otherwise, formed where it is used.
        par_for_each(b, counts, &mut self.r, |_, _, _, f, out| {
            let k = code[f];
            *out = if k == FIXED { 0.0 } else { SCALE[k as usize] * *out };
        });
        // Inverse Jacobi diagonal (0 on fixed faces).
        self.use_coef = matches!(props, Props::Field { .. }) || !penalty.is_empty() || !friction.is_empty();
        let mut table = [0.0; 8];
        match props {
            Props::Uniform { rho, .. } if !self.use_coef => {
                let d0 = rho / dt + theta * props.diag_sum(dom, c, 0);
                table = SCALE.map(|s| if s > 0.0 { 1.0 / (s * d0) } else { 0.0 });
            }
            _ => {
                if self.diag.len() != b.len() {
                    self.diag = vec![0.0; b.len()];
                }
                let k = OperatorScales::new(theta, b.h);
                let s = b.stride();
                par_for_each(b, counts, &mut self.diag, |_, _, _, f, q| {
                    let sc = SCALE[(code[f] & 7) as usize];
                    if sc == 0.0 {
                        *q = 0.0;
                        return;
                    }
                    let mut d = props.rho_face(dom, c, f) / dt + friction.get(f).copied().unwrap_or(0.0);
                    for bb in 0..dom.dims {
                        let (mp, mm, kb) = k.viscosities(props, s, c, bb, f);
                        d += kb * (mp + mm);
                    }
                    *q = sc * d;
                });
                for pf in penalty {
                    let sc = SCALE[(code[pf.idx] & 7) as usize];
                    self.diag[pf.idx] += sc * props.rho_face(dom, c, pf.idx) / dt * pf.weight;
                }
            }
        }
        let (use_diag, diag) = (self.use_coef, &self.diag);
        // The inverse diagonal of the row at `st` into `out`, in one pass that vectorises.
        let inverse_row = |st: usize, out: &mut [f64]| {
            let n = out.len();
            if use_diag {
                let dg = &diag[st..st + n];
                for i in 0..n {
                    out[i] = if dg[i] > 0.0 { 1.0 / dg[i] } else { 0.0 };
                }
            } else {
                let cd = &code[st..st + n];
                for i in 0..n {
                    out[i] = table[(cd[i] & 7) as usize];
                }
            }
        };
        let norm = |v: &[f64]| par_max(b, counts, |_, _, _, f| v[f].abs());
        let r0 = norm(&self.r);
        // The scale of the tolerance leaves out the penalised faces, whose right-hand sides are
        // w = 1e8 times larger: measured against them, the rest of the field would stop far
        // from converged.
        let r_scale = if penalty.is_empty() {
            r0
        } else {
            self.held.clear();
            self.held.extend(penalty.iter().map(|pf| std::mem::replace(&mut self.r[pf.idx], 0.0)));
            let free = norm(&self.r);
            for (pf, &v) in penalty.iter().zip(&self.held) {
                self.r[pf.idx] = v;
            }
            free
        };
        let rho_ref = match props {
            Props::Uniform { rho, .. } => rho,
            Props::Field { rho, .. } => par_max(b, b.n, |_, _, _, id| if dom.fluid[id] { rho[id] } else { 0.0 }),
        };
        let target = self.tol * r_scale.max(rho_ref / dt * u_ref);
        let mut st = SolveStats { iterations: 0, initial_residual: r0, final_residual: r0, converged: r0 == 0.0 };
        if st.converged {
            return st;
        }
        // z = D^-1 r is formed on the fly; each iteration is three passes over memory.
        let r = &self.r;
        let mut rz = par_rows_sum(b, counts, &mut self.p, |st, p| {
            let n = p.len();
            let r = &r[st..st + n];
            inverse_row(st, p);
            for i in 0..n {
                p[i] *= r[i];
            }
            dot(r, p)
        });
        for it in 1..=self.max_iter {
            fill_component_ghosts(dom, c, &mut self.p, true);
            let mut q = std::mem::take(&mut self.q);
            let pq = self.apply(dom, props, c, dt, theta, &self.p, &mut q);
            self.q = q;
            if pq <= 0.0 || !pq.is_finite() {
                break;
            }
            let alpha = rz / pq;
            let p = &self.p;
            // q is used up once r is updated: it takes z = D^-1 r, which the direction's update
            // reads (one inverse of the diagonal per face and iteration).
            let (rn, rz_new) = par_rows3(b, counts, delta, &mut self.r, &mut self.q, |st, d, r, q| {
                let n = d.len();
                let p = &p[st..st + n];
                let mut rz = 0.0;
                for i in 0..n {
                    d[i] += alpha * p[i];
                    r[i] -= alpha * q[i];
                }
                inverse_row(st, q);
                for i in 0..n {
                    let inv = q[i];
                    q[i] = r[i] * inv;
                    rz += r[i] * r[i] * inv;
                }
                (max_abs(r), rz)
            });
            st.iterations = it;
            st.final_residual = rn;
            if rn <= target {
                st.converged = true;
                break;
            }
            let beta = rz_new / rz;
            rz = rz_new;
            let z = &self.q;
            par_rows_sum(b, counts, &mut self.p, |st, p| {
                let n = p.len();
                let z = &z[st..st + n];
                for i in 0..n {
                    p[i] = z[i] + beta * p[i];
                }
                0.0
            });
        }
        st
    }
}
