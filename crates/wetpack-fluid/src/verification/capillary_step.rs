//! The viscous-capillary step at work (docs/method.md, "The capillary step"): a water drop at
//! rest in oil on a 2D grid, stepped with backward-Euler viscosity at the step
//! [`FlowSolver::stable_dt`] allows, many times Brackbill's, stays at rest and holds the
//! Laplace jump; the same drop held at twice that bound goes unstable.
//!
//! The drop: R = 1 mm at 16 cells per radius, at the centre of a 4 mm box (2D) or on one octant
//! of a 2 mm box with symmetry planes through its centre (3D, for the measurements of
//! docs/method.md), water (1000 kg/m3, 1e-3 Pa s)
//! in an oil of 960 kg/m3, sigma = 0.013 N/m, no gravity, run for 40 viscous-capillary times
//! `(mu1 + mu2) R / sigma`.

use super::{disk_colour, domain, laplace_jump, Check};
use crate::diagnostics::max_speed;
use crate::solver::{FlowParams, FlowSolver};
use crate::timestep::{capillary_dt, CapillaryDamping};
use wetpack_grid::BoundaryKind;

/// Drop radius, m.
const R: f64 = 1.0e-3;
/// Interfacial tension, N/m.
const SIGMA: f64 = 0.013;
/// Densities of water and the oil, kg/m3.
const RHO: [f64; 2] = [1000.0, 960.0];

/// What one run of the drop gave.
#[derive(Debug, Clone, Copy)]
pub struct DropAtRest {
    /// Mean step over Brackbill's.
    pub step_ratio: f64,
    /// Largest `max|u| (mu1 + mu2) / sigma` (capillary number of the spurious flow) over the
    /// last half of the run.
    pub capillary_number: f64,
    /// Laplace jump over `sigma / R` (2D) or `2 sigma / R` (3D), minus 1, at the end.
    pub jump_error: f64,
}

/// The drop in an oil of viscosity `mu_oil` in `dims` dimensions, stepped at the solver's
/// adaptive step (`None`) or at a fixed `step_factor` times its capillary limit.
pub fn drop_at_rest(dims: usize, mu_oil: f64, step_factor: Option<f64>) -> DropAtRest {
    use BoundaryKind::*;
    let mu = [1.0e-3, mu_oil];
    let h = R / 16.0;
    let (dom, centre) = if dims == 2 {
        (domain([4.0 * R, 4.0 * R, h], [64, 64, 1], [Wall; 6]), [2.0 * R, 2.0 * R, 0.0])
    } else {
        (domain([2.0 * R; 3], [32; 3], [Slip, Wall, Slip, Wall, Slip, Wall]), [0.0; 3])
    };
    let b = dom.block.clone();
    let c = disk_colour(&b, centre, R);
    let params = FlowParams { dt_max: 1.0, theta: 1.0, ..Default::default() };
    let mut s = FlowSolver::new(dom, RHO[1], mu_oil, params);
    s.set_two_phase(c, RHO, mu, SIGMA);
    let brackbill = capillary_dt(h, RHO, mu, SIGMA, CapillaryDamping::NONE);
    let t_end = 40.0 * (mu[0] + mu[1]) * R / SIGMA;
    let mut worst: f64 = 0.0;
    while s.time < t_end * (1.0 - 1e-12) {
        let dt = match step_factor {
            Some(f) => f * capillary_dt(h, RHO, mu, SIGMA, s.capillary_damping()),
            None => s.stable_dt(f64::MAX),
        };
        s.step(dt.min(t_end - s.time));
        let u = max_speed(&s.dom, &s.u);
        if !u.is_finite() {
            worst = f64::INFINITY;
            break;
        }
        if s.time > 0.5 * t_end {
            worst = worst.max(u);
        }
    }
    let jump = laplace_jump(&b, &s.p, centre, R);
    let laplace = if dims == 2 { SIGMA / R } else { 2.0 * SIGMA / R };
    DropAtRest {
        step_ratio: s.time / s.steps as f64 / brackbill,
        capillary_number: worst * (mu[0] + mu[1]) / SIGMA,
        jump_error: (jump / laplace - 1.0).abs(),
    }
}

/// Rows: in the reference oil (0.34 Pa s) and a ten times thinner one (0.034 Pa s), the 2D
/// drop at the viscous-capillary step keeps its Laplace jump within 1 % and its spurious flow
/// below capillary number 1e-5, at steps at least 10 and 1.5 times Brackbill's; held at twice
/// the bound in the reference oil its spurious flow grows past capillary number 1e-4, so the
/// bound is not a loose one.
pub fn capillary_step_checks() -> Vec<Check> {
    let case = "capillary_step";
    let mut rows = Vec::new();
    for (mu, least) in [(0.34, 10.0), (0.034, 1.5)] {
        let d = drop_at_rest(2, mu, None);
        let what = format!("2D, oil {mu} Pa s");
        rows.push(Check::at_least(case, &format!("mean step / Brackbill's, {what}"), d.step_ratio, least));
        rows.push(Check::at_most(case, &format!("Laplace jump relative error, {what}"), d.jump_error, 0.01));
        rows.push(Check::at_most(
            case,
            &format!("spurious max|u| (mu1 + mu2) / sigma, last half, {what}"),
            d.capillary_number,
            1e-5,
        ));
    }
    let over = drop_at_rest(2, 0.34, Some(2.0));
    rows.push(Check::at_least(
        case,
        "spurious max|u| (mu1 + mu2) / sigma at twice the bound, 2D, oil 0.34 Pa s",
        over.capillary_number,
        1e-4,
    ));
    rows
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The 2D drop in the reference oil at the viscous-capillary step stays at rest.
    #[test]
    fn drop_rests_at_the_viscous_capillary_step() {
        let d = drop_at_rest(2, 0.34, None);
        assert!(d.step_ratio > 10.0, "{d:?}");
        assert!(d.jump_error < 0.01 && d.capillary_number < 1e-5, "{d:?}");
    }
}
