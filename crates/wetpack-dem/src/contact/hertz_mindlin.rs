//! Hertz normal force with restitution-based damping, Mindlin tangential spring with an
//! incremental history and a Coulomb cap (LIGGGHTS `hertz` / `tangential history` equivalent).
//!
//! With overlap `d`, unit normal `n` (from grain j to grain i, or from the wall to the grain),
//! relative velocity of the contact point `v = v_n n + v_t`:
//!
//! ```text
//! S_n = 2 E* sqrt(R* d),  k_n = 4/3 E* sqrt(R* d),  g_n = -2 sqrt(5/6) beta sqrt(S_n m*)
//! S_t = 8 G* sqrt(R* d),  k_t = S_t,                 g_t = -2 sqrt(5/6) beta sqrt(S_t m*)
//! F_n = (k_n d - g_n v_n) n
//! xi  <- rotate(xi) + v_t dt,  F_t = -k_t xi - g_t v_t,  |F_t| <= mu |F_n|
//! ```
//! When the Coulomb cap acts, the history is reset to the value that reproduces the capped
//! force, `xi = -(F_t + g_t v_t) / k_t`, as LIGGGHTS does.

use crate::material::PairProps;
use crate::vec3::{axpy, dot, scale, sub, V3};

/// Geometry of one contact.
#[derive(Debug, Clone, Copy)]
pub struct ContactGeometry {
    /// Overlap d > 0, m.
    pub overlap: f64,
    /// Unit normal pointing towards the grain that receives `ContactForce::force`.
    pub normal: V3,
    /// Velocity of that grain's contact point relative to the other body's, m/s.
    pub rel_vel: V3,
    /// Effective radius R*, m.
    pub r_star: f64,
    /// Effective mass m*, kg.
    pub m_star: f64,
}

/// Result of one contact evaluation.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ContactForce {
    /// Total force on the receiving grain (normal + tangential), N.
    pub force: V3,
    /// Tangential part of `force`, N (its torque lever arm is the contact radius).
    pub tangential: V3,
    /// Signed magnitude of the normal force, N (>= 0 when attraction is limited).
    pub normal_magnitude: f64,
}

/// Evaluate the Hertz-Mindlin force and advance the tangential history `xi` by `dt`.
///
/// Written for speed: `sqrt(S_n m*) = sqrt(2 E*) sqrt(sqrt(R* d) m*)` shares one root between the
/// normal and tangential damping, and the Coulomb test compares squares, so a sticking
/// contact costs four square roots.
#[inline(always)]
pub fn hertz_mindlin(g: &ContactGeometry, p: &PairProps, xi: &mut V3, dt: f64, limit_attraction: bool) -> ContactForce {
    let n = g.normal;
    let sqrt_rd = (g.r_star * g.overlap).sqrt();
    // sqrt(sqrt(R* d) m*): the common factor of both damping coefficients.
    let damp = (sqrt_rd * g.m_star).sqrt();
    let k_n = 4.0 / 3.0 * p.e_star * sqrt_rd;
    let g_n = p.damp_n * damp;
    let v_n = dot(g.rel_vel, n);
    let mut f_n = k_n * g.overlap - g_n * v_n;
    if limit_attraction && f_n < 0.0 {
        f_n = 0.0;
    }
    let v_t = axpy(g.rel_vel, -v_n, n);

    // Rotate the stored history onto the current tangent plane, keeping its magnitude:
    // xi <- (xi - (xi.n) n) / sqrt(1 - eps), eps = (xi.n)^2 / |xi|^2.
    let old2 = dot(*xi, *xi);
    if old2 > 0.0 {
        // 1/|xi|^2 needs only the stored history, so it is computed off the critical path.
        let inv_old2 = 1.0 / old2;
        let xn = dot(*xi, n);
        if xn != 0.0 {
            let proj = axpy(*xi, -xn, n);
            *xi = scale(proj, rescale_factor(xn * xn * inv_old2));
        }
    }
    *xi = axpy(*xi, dt, v_t);

    let mut f_t = [0.0; 3];
    if p.friction > 0.0 {
        let k_t = 8.0 * p.g_star * sqrt_rd;
        let g_t = p.damp_t * damp;
        f_t = sub(scale(*xi, -k_t), scale(v_t, g_t));
        let ft2 = dot(f_t, f_t);
        let cap = p.friction * f_n.abs();
        if ft2 > cap * cap {
            f_t = scale(f_t, cap / ft2.sqrt());
            // xi = -(F_t + g_t v_t) / k_t
            *xi = scale(axpy(f_t, g_t, v_t), -1.0 / k_t);
        }
    } else {
        *xi = [0.0; 3];
    }
    ContactForce { force: axpy(f_t, f_n, n), tangential: f_t, normal_magnitude: f_n }
}

/// `1 / sqrt(1 - eps)`, the factor that restores the history's length after its normal part is
/// removed (`eps` = that part's share of the squared length; 0 when nothing is left). The normal
/// turns little in one step, so eps is tiny, and the series `1 + eps/2 + 3 eps^2/8 + 5 eps^3/16`
/// (error below `0.28 eps^4`, under 3e-13 for eps < 1e-3) replaces a division and a square root
/// on the critical path of the contact.
#[inline(always)]
fn rescale_factor(eps: f64) -> f64 {
    if eps < RESCALE_SERIES_MAX {
        rescale_series(eps)
    } else if eps < 1.0 {
        (1.0 / (1.0 - eps)).sqrt()
    } else {
        0.0
    }
}

/// Largest `eps` for which [`rescale_series`] replaces the exact factor.
pub(crate) const RESCALE_SERIES_MAX: f64 = 1e-3;

/// The series `1 + eps/2 + 3 eps^2/8 + 5 eps^3/16` for `1 / sqrt(1 - eps)` (see `rescale_factor`).
#[inline(always)]
pub(crate) fn rescale_series(eps: f64) -> f64 {
    1.0 + eps * (0.5 + eps * (0.375 + eps * 0.3125))
}

#[cfg(test)]
mod tests {
    use super::rescale_factor;

    #[test]
    fn rescale_factor_is_inverse_root_of_one_minus_eps() {
        for eps in [0.0f64, 1e-12, 1e-6, 1e-4, 9.99e-4, 1e-3, 0.1, 0.5, 0.99] {
            let exact = 1.0 / (1.0 - eps).sqrt();
            assert!((rescale_factor(eps) - exact).abs() <= 3e-13 * exact, "eps {eps}");
        }
        assert_eq!(rescale_factor(1.0), 0.0);
    }
}
