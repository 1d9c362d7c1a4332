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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_apply() {
        assert_eq!(next_dt(0.1, 1.0, 0.5, 1.0, f64::MAX, 1.2, None), 0.05);
        assert_eq!(next_dt(0.1, 0.0, 0.5, 1.0, f64::MAX, 1.2, None), 1.0);
        assert_eq!(next_dt(0.1, 0.0, 0.5, 1.0, f64::MAX, 1.2, Some(0.01)), 0.012);
        assert_eq!(next_dt(0.1, 0.0, 0.5, 1.0, 0.003, 1.2, Some(0.01)), 0.003);
    }
}
