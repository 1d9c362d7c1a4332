//! The gap-averaged Hele-Shaw model (docs/method.md section 4): on a 2D grid that stands for
//! the mid-plane of two plates `b` apart, the velocity is the mean over the gap of a
//! Poiseuille profile, and the momentum equation averaged across the gap reads
//!
//! ```text
//! rho (du/dt + (6/5) u . grad u) = -grad p + div(mu grad u) - 12 mu u / b^2 + rho g + f
//! ```
//!
//! (Gondret & Rabaud 1997, Phys. Fluids 9: the factor 6/5 is the mean of the squared
//! parabolic profile over the square of its mean; the friction is the plates' wall shear of
//! that profile, 6 mu u / (b/2) over the gap b; the in-plane viscous term is Brinkman's). Two
//! fluids add the out-of-plane meniscus: across the gap the interface is an arc that meets
//! the plates at their contact angles, of curvature `-(cos theta_lo + cos theta_hi) / b`
//! (Horgue et al. 2013; Ferrari et al. 2015, Water Resour. Res. 51), added to the in-plane
//! curvature in the pressure jump `p1 - p2 = sigma kappa`.

use crate::domain::FlowDomain;
use crate::loops::{face_counts, par_for_each};
use crate::projection::face_density;
use crate::viscous::{PenaltyFace, Props};

/// Inertial factor of the Poiseuille profile: mean of u^2 over the square of the mean, 6/5.
pub const POISEUILLE_INERTIA: f64 = 1.2;

/// Friction coefficient of the plates: the wall shear of a Poiseuille profile of mean u,
/// `12 mu u / b^2` per unit volume.
pub const PLATE_FRICTION: f64 = 12.0;

/// Curvature the meniscus across the gap adds, 1/m: `-(cos theta_lo + cos theta_hi) / b`
/// with the angles (radians) measured through phase 1, so that phase 1 wetting the plates
/// (theta < 90) lowers its own pressure and is drawn in.
pub fn plate_curvature(theta_lo: f64, theta_hi: f64, thickness: f64) -> f64 {
    -(theta_lo.cos() + theta_hi.cos()) / thickness
}

/// The plates' friction coefficient `12 mu_f / b^2` (Pa s / m2) of every unknown face of
/// component `c` into `out` (0 elsewhere), with the face viscosity the mean of its two
/// cells' (the stencil of the face density). On the faces the grain forcing draws to a
/// grain's motion with weight `w`, only the fluid's share `1 / (1 + w)` (`1 - lambda` of a
/// face the solid covers by `lambda`) rubs on the plates: the grain itself meets them through
/// its contacts, not through the fluid.
pub fn plate_friction(dom: &FlowDomain, props: Props, c: usize, penalty: &[PenaltyFace], out: &mut [f64]) {
    let Some(b) = dom.gap else { return };
    let k = PLATE_FRICTION / (b * b);
    par_for_each(&dom.block, face_counts(&dom.block, c), out, |_, _, _, f, o| {
        *o = if !dom.is_unknown(c, f) {
            0.0
        } else {
            match props {
                Props::Uniform { mu, .. } => k * mu,
                Props::Field { mu, .. } => k * face_density(dom, mu, c, f),
            }
        };
    });
    for pf in penalty {
        out[pf.idx] /= 1.0 + pf.weight;
    }
}
