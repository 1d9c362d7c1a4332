//! Momentum advection in conservative form, second order and bounded (DESIGN step 7):
//!
//! ```text
//! A_c(f) = (1/h) sum_b [ U_b q_b ]_(f - e_b/2)^(f + e_b/2)
//! ```
//! over the faces of the control volume around velocity face `f`, with `U_b` the advecting
//! velocity interpolated to that face and `q_b` the advected component reconstructed by a TVD
//! interpolation with the van Leer limiter, `q = u_C + 1/2 psi(r) (u_D - u_C)`,
//! `r = (u_C - u_U) / (u_D - u_C)`, `psi(r) = (r + |r|) / (1 + |r|)` (upwind U, centre C,
//! downwind D by the sign of `U_b`). The limiter keeps the reconstruction between its
//! neighbours; on smooth fields it is second order.

use crate::domain::FlowDomain;
use crate::loops::{face_counts, par_for_each};

/// van Leer-limited face value from upwind, centre and downwind values.
#[inline(always)]
pub fn tvd(uu: f64, uc: f64, ud: f64) -> f64 {
    let d = ud - uc;
    if d.abs() < 1e-300 {
        return uc;
    }
    let r = (uc - uu) / d;
    uc + 0.5 * (r + r.abs()) / (1.0 + r.abs()) * d
}

/// Flux `U q` through one control-volume face, upwinded by the sign of `vel`; the stencil
/// `m2, m1, p1, p2` are the advected values at -3/2, -1/2, +1/2, +3/2 spacings from that face.
#[inline(always)]
fn flux(vel: f64, m2: f64, m1: f64, p1: f64, p2: f64) -> f64 {
    if vel >= 0.0 {
        vel * tvd(m2, m1, p1)
    } else {
        vel * tvd(p2, p1, m1)
    }
}

/// Advection term of every unknown face of every component (ghosts of `u` must be filled).
pub fn advection(dom: &FlowDomain, u: &[Vec<f64>; 3], out: &mut [Vec<f64>; 3]) {
    let b = &dom.block;
    let s = b.stride();
    let inv_h = 1.0 / b.h;
    let dims = dom.dims;
    for c in 0..dims {
        let uc = &u[c];
        let nc = b.n[c] as isize;
        par_for_each(b, face_counts(b, c), &mut out[c], |i, j, k, f, o| {
            if !dom.is_unknown(c, f) {
                *o = 0.0;
                return;
            }
            let mut a = 0.0;
            for bb in 0..dims {
                let e = s[bb];
                let (up, um) = if bb == c {
                    (0.5 * (uc[f] + uc[f + e]), 0.5 * (uc[f - e] + uc[f]))
                } else {
                    let ub = &u[bb];
                    let ec = s[c];
                    (0.5 * (ub[f + e - ec] + ub[f + e]), 0.5 * (ub[f - ec] + ub[f]))
                };
                // The boundary face n of its own axis has one ghost face beyond it, not two.
                let far = if bb == c && [i, j, k][c] == nc { uc[f + e] } else { uc[f + 2 * e] };
                let fp = flux(up, uc[f - e], uc[f], uc[f + e], far);
                let fm = flux(um, uc[f - 2 * e], uc[f - e], uc[f], uc[f + e]);
                a += fp - fm;
            }
            *o = a * inv_h;
        });
    }
}
