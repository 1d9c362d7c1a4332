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

/// What the surface-tension acceleration of a face is formed from: the colour, the curvature
/// of the interfacial cells (NaN where none), the gap's `extra` curvature and sigma. The
/// acceleration is formed where it is used ([`Tension::at`]), never stored.
#[derive(Debug, Clone, Copy)]
pub struct Tension<'a> {
    /// Colour per cell.
    pub c: &'a [f64],
    /// Curvature per cell, 1/m (NaN in cells without one).
    pub kappa: &'a [f64],
    /// Curvature common to every interfacial face, 1/m.
    pub extra: f64,
    /// Interfacial tension, N/m.
    pub sigma: f64,
}

impl Tension<'_> {
    /// `a_f = sigma (kappa_f + extra) (c_f - c_(f - e_a)) / (h rho_f)` on face `f` normal to
    /// axis `a` (m/s2; 0 on faces that are not unknowns and where the colour does not change).
    #[inline]
    pub fn at(&self, dom: &FlowDomain, rho: &[f64], a: usize, f: usize) -> f64 {
        let (c, kappa) = (self.c, self.kappa);
        let l = f - dom.block.stride()[a];
        let dc = c[f] - c[l];
        if !dom.is_unknown(a, f) || dc == 0.0 {
            return 0.0;
        }
        let k = match (kappa[l].is_finite(), kappa[f].is_finite()) {
            (true, true) => 0.5 * (kappa[l] + kappa[f]),
            (true, false) => kappa[l],
            (false, true) => kappa[f],
            (false, false) => 0.0,
        };
        self.sigma * (k + self.extra) * dc / (dom.block.h * face_density(dom, rho, a, f))
    }
}

/// Surface-tension acceleration of every face into `out` (m/s2), [`Tension::at`].
pub fn surface_tension_acceleration(
    dom: &FlowDomain,
    c: &[f64],
    kappa: &[f64],
    extra: f64,
    sigma: f64,
    rho: &[f64],
    out: &mut [Vec<f64>; 3],
) {
    let t = Tension { c, kappa, extra, sigma };
    for a in 0..dom.dims {
        par_for_each(&dom.block, face_counts(&dom.block, a), &mut out[a], |_, _, _, f, o| *o = t.at(dom, rho, a, f));
    }
}
