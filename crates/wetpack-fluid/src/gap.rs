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

/// The plates' friction per unit viscosity on the faces of component `c`, 1/m2: `12 / b^2`
/// on a gap-averaged grid; on a grid that resolves its plates
/// ([`FlowDomain::with_resolved_gap`]) the slowest viscous mode across the gap of the in-plane
/// components ([`resolved_gap_mode`]) and of the component across it
/// ([`resolved_gap_normal_mode`]); None without plates.
pub fn friction_per_viscosity(dom: &FlowDomain, c: usize) -> Option<f64> {
    match (dom.gap, dom.resolved_plates) {
        (Some(b), _) => Some(PLATE_FRICTION / (b * b)),
        (None, Some(mode)) => {
            Some(if c < 2 { mode } else { resolved_gap_normal_mode(dom.block.global_n[2], dom.block.h) })
        }
        (None, None) => None,
    }
}

/// The plates' friction coefficient `k mu_f` (Pa s / m2, `k` of [`friction_per_viscosity`])
/// of every unknown face of component `c` into `out` (0 elsewhere), with the face viscosity
/// the mean of its two cells' (the stencil of the face density). On the faces the grain
/// forcing draws to a grain's motion with weight `w`, only the fluid's share `1 / (1 + w)`
/// (`1 - lambda` of a face the solid covers by `lambda`) rubs on the plates: the grain itself
/// meets them through its contacts, not through the fluid.
pub fn plate_friction(dom: &FlowDomain, props: Props, c: usize, penalty: &[PenaltyFace], out: &mut [f64]) {
    let Some(k) = friction_per_viscosity(dom, c) else { return };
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

/// The slowest viscous mode across plates resolved by `cells` cells of size `h`: the
/// smallest eigenvalue `lambda` of `-d2/dz2` on one column of the grid between no-slip walls,
/// with the wall closure of the velocity ghosts (`u_ghost = -2 u_0 + u_1 / 3`), 1/m2. It is
/// `32 / (3 b^2)` for two cells across the gap `b` and tends to `pi^2 / b^2` (from below for
/// three cells and more, by at most 1.6 %). A velocity change of the same size in every cell
/// of a column meets at least the friction `mu lambda` within a step; the projection counts
/// it, as it counts the averaged plates' `12 mu / b^2` (docs/method.md section 4, "A resolved
/// gap"). Found by inverse iteration on the tridiagonal column operator.
pub fn resolved_gap_mode(cells: usize, h: f64) -> f64 {
    assert!(cells >= 2, "a resolved gap has at least two cells across it");
    let n = cells;
    // -L h^2: diagonal 2 (4 at the walls, the ghost's -2 u_0), off-diagonals -1 (-4/3 from
    // the wall cell to its neighbour, the ghost's u_1 / 3).
    let mut diag = vec![2.0; n];
    let (mut lower, mut upper) = (vec![-1.0; n], vec![-1.0; n]);
    diag[0] = 4.0;
    diag[n - 1] = 4.0;
    upper[0] = -1.0 - 1.0 / 3.0;
    lower[n - 1] = -1.0 - 1.0 / 3.0;
    // Inverse iteration on a unit vector x: y = (-L h^2)^-1 x (Thomas), lambda = 1 / |y|.
    let mut x = vec![1.0 / (n as f64).sqrt(); n];
    let (mut c, mut d) = (vec![0.0; n], vec![0.0; n]);
    let mut lambda = 0.0;
    for _ in 0..200 {
        c[0] = upper[0] / diag[0];
        d[0] = x[0] / diag[0];
        for i in 1..n {
            let m = diag[i] - lower[i] * c[i - 1];
            c[i] = upper[i] / m;
            d[i] = (x[i] - lower[i] * d[i - 1]) / m;
        }
        x[n - 1] = d[n - 1];
        for i in (0..n - 1).rev() {
            x[i] = d[i] - c[i] * x[i + 1];
        }
        let norm = x.iter().map(|v| v * v).sum::<f64>().sqrt();
        x.iter_mut().for_each(|v| *v /= norm);
        let previous = std::mem::replace(&mut lambda, 1.0 / norm);
        if (lambda - previous).abs() <= 1e-14 * lambda {
            break;
        }
    }
    lambda / (h * h)
}

/// The slowest viscous mode across plates resolved by `cells` cells of size `h` of the
/// velocity component normal to them: its `cells - 1` faces inside the gap, zero on the
/// plates, `lambda = 4 sin^2(pi / (2 cells)) / h^2` (8 / b^2 for two cells, tending to
/// `pi^2 / b^2`), 1/m2. Counted in the projection like the in-plane components' mode, it
/// leaves the pressure the same and keeps the projection's operator nearly isotropic: the
/// fixed pack of the `paper` preset took 13-14 pressure iterations a projection with it and
/// 23-24 with `rho` alone on these faces (docs/method.md section 4, "A resolved gap").
pub fn resolved_gap_normal_mode(cells: usize, h: f64) -> f64 {
    4.0 * (std::f64::consts::PI / (2.0 * cells as f64)).sin().powi(2) / (h * h)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two cells: the symmetric mode of `[[4, -4/3], [-4/3, 4]]`, 8/3 per h^2 = 32 / (3 b^2);
    /// many cells: the continuous `pi^2 / b^2`.
    #[test]
    fn the_gap_mode_is_the_columns_slowest_eigenvalue() {
        let b = 1e-3;
        let two = resolved_gap_mode(2, b / 2.0);
        assert!((two * b * b / (32.0 / 3.0) - 1.0).abs() < 1e-12, "{}", two * b * b);
        for n in [3, 4, 8, 16] {
            let lambda = resolved_gap_mode(n, b / n as f64) * b * b;
            let pi2 = std::f64::consts::PI.powi(2);
            assert!(lambda < pi2 && lambda > 0.98 * pi2, "{n} cells: {lambda}");
        }
        let many = resolved_gap_mode(256, b / 256.0) * b * b;
        assert!((many / std::f64::consts::PI.powi(2) - 1.0).abs() < 1e-3, "{many}");
        // The normal component: the one face inside a two-cell gap, -(0 - 2 u + 0) / h^2.
        assert!((resolved_gap_normal_mode(2, b / 2.0) * b * b / 8.0 - 1.0).abs() < 1e-12);
        let normal = resolved_gap_normal_mode(256, b / 256.0) * b * b;
        assert!((normal / std::f64::consts::PI.powi(2) - 1.0).abs() < 1e-4, "{normal}");
    }
}
