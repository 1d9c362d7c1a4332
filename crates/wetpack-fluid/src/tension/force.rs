//! Balanced-force continuum surface force (paper eq. 8-10): on every unknown face,
//!
//! ```text
//! a_f = sigma kappa_f (c_R - c_L) / (h rho_f),
//! ```
//! the same two-point face stencil as the pressure gradient, so that a pressure jump
//! sigma kappa balances it exactly. kappa_f is the mean curvature of the face's two cells where
//! they have one (interfacial cells; NaN marks none), 0 where neither has, plus a curvature
//! `extra` common to every interfacial face (the meniscus across the gap of a gap-averaged
//! grid, [`crate::gap::plate_curvature`]), whose jump sigma extra the same stencil balances.

use crate::domain::FlowDomain;
use crate::loops::{face_counts, par_for_each};
use crate::projection::face_density;

/// Surface-tension acceleration of every face into `out` (m/s2).
pub fn surface_tension_acceleration(
    dom: &FlowDomain,
    c: &[f64],
    kappa: &[f64],
    extra: f64,
    sigma: f64,
    rho: &[f64],
    out: &mut [Vec<f64>; 3],
) {
    let b = &dom.block;
    let s = b.stride();
    let h = b.h;
    for a in 0..dom.dims {
        par_for_each(b, face_counts(b, a), &mut out[a], |_, _, _, f, o| {
            let l = f - s[a];
            let dc = c[f] - c[l];
            if !dom.is_unknown(a, f) || dc == 0.0 {
                *o = 0.0;
                return;
            }
            let k = match (kappa[l].is_finite(), kappa[f].is_finite()) {
                (true, true) => 0.5 * (kappa[l] + kappa[f]),
                (true, false) => kappa[l],
                (false, true) => kappa[f],
                (false, false) => 0.0,
            };
            *o = sigma * (k + extra) * dc / (h * face_density(dom, rho, a, f));
        });
    }
}
