//! Adaptive time step (DESIGN step 11):
//! `dt = min(CFL h / max|u|, dt_max, growth dt_prev)`; further limits (the capillary one) are
//! passed in by the caller.

/// Next time step from the advective CFL limit, the user maximum, an extra limit and growth.
pub fn next_dt(h: f64, umax: f64, cfl: f64, dt_max: f64, extra: f64, growth: f64, dt_prev: Option<f64>) -> f64 {
    let mut dt = dt_max.min(extra);
    if umax > 0.0 {
        dt = dt.min(cfl * h / umax);
    }
    if let Some(p) = dt_prev {
        dt = dt.min(growth * p);
    }
    dt
}

/// What damps the grid's shortest capillary wave implicitly, besides its inertia.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CapillaryDamping {
    /// Weight of the fluids' viscosity, `2 theta - 1` for the viscous theta-scheme (1 under
    /// backward Euler, 0 under Crank-Nicolson, which gains nothing on the wave).
    pub viscous: f64,
    /// The plates `b` apart of the gap-averaged model, m.
    pub plates: Option<f64>,
    /// The slowest viscous mode `lambda` across plates the grid resolves, 1/m2
    /// ([`crate::gap::resolved_gap_mode`]).
    pub resolved_plates: Option<f64>,
}

impl CapillaryDamping {
    /// Nothing counted: Brackbill's step.
    pub const NONE: CapillaryDamping = CapillaryDamping { viscous: 0.0, plates: None, resolved_plates: None };

    /// What damps the wave on a grid (docs/method.md, "The capillary step"): the plates `gap`
    /// apart of a gap-averaged grid; on a resolved 2D grid the viscosity, with the weight
    /// `2 theta - 1` of the theta-scheme. 3D grids keep Brackbill's step: there the explicit
    /// cross-component viscous part grows a drop's spurious flow at the 3D analogue of the
    /// viscous bound. Between plates, averaged or resolved (`resolved`: the gap's slowest
    /// viscous mode), the plates' friction counts and the in-plane viscosity does not; the
    /// resolved plates' friction is implicit with the viscosity, weighted by `2 theta - 1`.
    pub fn of_grid(theta: f64, gap: Option<f64>, resolved: Option<f64>, is_2d: bool) -> Self {
        let weight = (2.0 * theta - 1.0).max(0.0);
        let viscous = if gap.is_none() && resolved.is_none() && is_2d { weight } else { 0.0 };
        let resolved_plates = resolved.map(|mode| weight * mode).filter(|&m| m > 0.0);
        CapillaryDamping { viscous, plates: gap, resolved_plates }
    }
}

/// Capillary limit of explicit surface tension on cells of size `h` (docs/method.md, "The
/// capillary step"). Brackbill's `dt_c = sqrt((rho1 + rho2) h^3 / (2 pi sigma))` is the bound
/// `2 / omega` of the grid's shortest capillary wave. Implicit damping `C` of a wave of
/// stiffness `S = sigma k^2` raises it to `dt_f + sqrt(dt_f^2 + dt_c^2)` with `dt_f = C / S`:
///
/// * viscosity, on a 2D grid: on its shortest interface wave `k = pi / h`,
///   `C = 2 (mu1 + mu2) lambda_h / k` with the grid Laplacian's eigenvalue `lambda_h = 4 / h^2`
///   on that wave, weighted by `2 theta - 1` under the theta-scheme:
///   `dt_f = (2 theta - 1) 8 (mu1 + mu2) h / (pi^3 sigma)`, `0.258 (mu1 + mu2) h / sigma` under
///   backward Euler, the form of Galusinski & Vigneaux's viscous-capillary bound (2008). 3D
///   grids do not count it ([`crate::FlowSolver::capillary_damping`]);
/// * the plates' friction of the gap-averaged model, `C = 12 (mu1 + mu2) / (b^2 k)` on
///   Brackbill's wave `k^3 = 8 pi / h^3`: `dt_f = 3 (mu1 + mu2) h^3 / (2 pi b^2 sigma)`;
/// * the friction of plates the grid resolves, `C = lambda (mu1 + mu2) / k` with the gap's
///   slowest viscous mode `lambda` (`32 / (3 b^2)` for two cells across the gap) on the same
///   wave: `dt_f = lambda (mu1 + mu2) h^3 / (8 pi sigma)`.
pub fn capillary_dt(h: f64, density: [f64; 2], viscosity: [f64; 2], sigma: f64, damping: CapillaryDamping) -> f64 {
    use std::f64::consts::{PI, TAU};
    let inertial = ((density[0] + density[1]) * h * h * h / (TAU * sigma)).sqrt();
    let mu = viscosity[0] + viscosity[1];
    let mut friction = 0.0;
    if damping.viscous > 0.0 {
        friction += damping.viscous * 8.0 * mu * h / (PI.powi(3) * sigma);
    }
    if let Some(b) = damping.plates {
        friction += 3.0 * mu * h * h * h / (TAU * b * b * sigma);
    }
    if let Some(mode) = damping.resolved_plates {
        friction += mode * mu * h * h * h / (4.0 * TAU * sigma);
    }
    if friction > 0.0 {
        friction + friction.hypot(inertial)
    } else {
        inertial
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Without plates the step is Brackbill's; between plates it grows with the friction and
    /// tends to the relaxation time `2 dt_f` when the friction dominates.
    #[test]
    fn capillary_step_between_plates() {
        let (h, rho, mu, sigma) = (5.0e-4, [1000.0, 960.0], [1.0e-3, 0.34], 0.013);
        let brackbill = (1960.0 * h * h * h / (std::f64::consts::TAU * sigma)).sqrt();
        let between = CapillaryDamping { plates: Some(1.0e-3), ..CapillaryDamping::NONE };
        assert_eq!(capillary_dt(h, rho, mu, sigma, CapillaryDamping::NONE), brackbill);
        let plates = capillary_dt(h, rho, mu, sigma, between);
        let friction = 3.0 * 0.341 * h * h * h / (std::f64::consts::TAU * 1.0e-6 * sigma);
        assert!((plates - (friction + (friction * friction + brackbill * brackbill).sqrt())).abs() < 1e-15);
        assert!(plates > brackbill && plates > 2.0 * friction);
        let viscous = capillary_dt(h, rho, [1.0, 100.0], sigma, between);
        let relaxation = 2.0 * 3.0 * 101.0 * h * h * h / (std::f64::consts::TAU * 1.0e-6 * sigma);
        assert!((viscous / relaxation - 1.0).abs() < 1e-3, "{viscous} against {relaxation}");
    }

    /// Resolved plates rub the wave with `lambda (mu1 + mu2) / k`: with `lambda = 12 / b^2` the
    /// step is the averaged plates' one; two cells across the gap give `32 / (3 b^2)`, and the
    /// damping counts with the viscosity's weight `2 theta - 1`.
    #[test]
    fn capillary_step_between_resolved_plates() {
        let (h, rho, mu, sigma, b) = (5.0e-4, [1000.0, 960.0], [1.0e-3, 0.34], 0.013, 1.0e-3);
        let averaged = CapillaryDamping { plates: Some(b), ..CapillaryDamping::NONE };
        let as_averaged = CapillaryDamping { resolved_plates: Some(12.0 / (b * b)), ..CapillaryDamping::NONE };
        let (a, r) = (capillary_dt(h, rho, mu, sigma, averaged), capillary_dt(h, rho, mu, sigma, as_averaged));
        assert!((a / r - 1.0).abs() < 1e-12, "{a} against {r}");
        let mode = crate::gap::resolved_gap_mode(2, h);
        let grid = CapillaryDamping::of_grid(1.0, None, Some(mode), false);
        assert_eq!(grid, CapillaryDamping { resolved_plates: Some(mode), ..CapillaryDamping::NONE });
        let two_cells = capillary_dt(h, rho, mu, sigma, grid);
        let brackbill = capillary_dt(h, rho, mu, sigma, CapillaryDamping::NONE);
        assert!(two_cells > 2.0 * brackbill && two_cells < a, "{two_cells} against {brackbill} and {a}");
        let crank_nicolson = CapillaryDamping::of_grid(0.5, None, Some(mode), false);
        assert_eq!(capillary_dt(h, rho, mu, sigma, crank_nicolson), brackbill);
    }

    /// Under backward-Euler viscosity the step is `dt_f + sqrt(dt_f^2 + dt_c^2)` with
    /// `dt_f = 8 (mu1 + mu2) h / (pi^3 sigma)`, `8 / pi^3 = 0.258012`; it tends to Brackbill's
    /// as the viscosity vanishes, and Crank-Nicolson keeps Brackbill's.
    #[test]
    fn capillary_step_with_viscosity() {
        let (h, rho, mu, sigma) = (6.25e-5, [1000.0, 960.0], [1.0e-3, 0.34], 0.013);
        let brackbill = capillary_dt(h, rho, mu, sigma, CapillaryDamping::NONE);
        let viscous = CapillaryDamping { viscous: 1.0, ..CapillaryDamping::NONE };
        let dt_f = 0.258012 * 0.341 * h / sigma;
        let expected = dt_f + (dt_f * dt_f + brackbill * brackbill).sqrt();
        let dt = capillary_dt(h, rho, mu, sigma, viscous);
        assert!((dt / expected - 1.0).abs() < 1e-5, "{dt} against {expected}");
        assert!(dt > 11.0 * brackbill, "{dt} against {brackbill}");
        let thin = capillary_dt(h, rho, [1e-12, 1e-12], sigma, viscous);
        assert!((thin / brackbill - 1.0).abs() < 1e-6);
        let crank_nicolson = CapillaryDamping { viscous: 0.0, ..viscous };
        assert_eq!(capillary_dt(h, rho, mu, sigma, crank_nicolson), brackbill);
    }

    #[test]
    fn limits_apply() {
        assert_eq!(next_dt(0.1, 1.0, 0.5, 1.0, f64::MAX, 1.2, None), 0.05);
        assert_eq!(next_dt(0.1, 0.0, 0.5, 1.0, f64::MAX, 1.2, None), 1.0);
        assert_eq!(next_dt(0.1, 0.0, 0.5, 1.0, f64::MAX, 1.2, Some(0.01)), 0.012);
        assert_eq!(next_dt(0.1, 0.0, 0.5, 1.0, 0.003, 1.2, Some(0.01)), 0.003);
    }
}
