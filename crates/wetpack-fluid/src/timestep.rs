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

/// Capillary limit of explicit surface tension on cells of size `h`: Brackbill's
/// `dt_c = sqrt((rho1 + rho2) h^3 / (2 pi sigma))`. Between plates `b` apart (the gap-averaged
/// model) the plates' implicit friction damps the grid's shortest capillary wave, and the
/// limit becomes `dt_f + sqrt(dt_f^2 + dt_c^2)` with
/// `dt_f = 3 (mu1 + mu2) h^3 / (2 pi b^2 sigma)` (docs/method.md, "The capillary step between
/// plates"): the stability bound of that wave under backward-Euler friction, with the same
/// wavenumber as Brackbill's.
pub fn capillary_dt(h: f64, density: [f64; 2], viscosity: [f64; 2], sigma: f64, gap: Option<f64>) -> f64 {
    let inertial = ((density[0] + density[1]) * h * h * h / (std::f64::consts::TAU * sigma)).sqrt();
    match gap {
        Some(b) => {
            let friction = 3.0 * (viscosity[0] + viscosity[1]) * h * h * h / (std::f64::consts::TAU * b * b * sigma);
            friction + friction.hypot(inertial)
        }
        None => inertial,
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
        assert_eq!(capillary_dt(h, rho, mu, sigma, None), brackbill);
        let plates = capillary_dt(h, rho, mu, sigma, Some(1.0e-3));
        let friction = 3.0 * 0.341 * h * h * h / (std::f64::consts::TAU * 1.0e-6 * sigma);
        assert!((plates - (friction + (friction * friction + brackbill * brackbill).sqrt())).abs() < 1e-15);
        assert!(plates > brackbill && plates > 2.0 * friction);
        let viscous = capillary_dt(h, rho, [1.0, 100.0], sigma, Some(1.0e-3));
        let relaxation = 2.0 * 3.0 * 101.0 * h * h * h / (std::f64::consts::TAU * 1.0e-6 * sigma);
        assert!((viscous / relaxation - 1.0).abs() < 1e-3, "{viscous} against {relaxation}");
    }

    #[test]
    fn limits_apply() {
        assert_eq!(next_dt(0.1, 1.0, 0.5, 1.0, f64::MAX, 1.2, None), 0.05);
        assert_eq!(next_dt(0.1, 0.0, 0.5, 1.0, f64::MAX, 1.2, None), 1.0);
        assert_eq!(next_dt(0.1, 0.0, 0.5, 1.0, f64::MAX, 1.2, Some(0.01)), 0.012);
        assert_eq!(next_dt(0.1, 0.0, 0.5, 1.0, 0.003, 1.2, Some(0.01)), 0.003);
    }
}
