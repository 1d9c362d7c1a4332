//! Prosperetti's capillary wave (Popinet 2009 setup): a wave of length lambda = 1 and amplitude
//! a0 = 0.01 between two fluids of density 1 and viscosity 0.0182571749 (La = 3000), sigma = 1,
//! in the periodic box [0, 1] x [0, 1] with slip walls top and bottom, released from rest and run
//! to w0 t = 25. The amplitude is the wave's Fourier mode from the column heights
//! `eta_i = h sum_j c_ij`:
//!
//! ```text
//! a = (2 / N) sum_i eta_i cos(k x_i) / S,   S = sin(k h / 2) / (k h / 2)
//! ```
//! (S undoes the cell average of the cosine), compared every step with
//! [`super::analytic::prosperetti::CapillaryWave::amplitude`]. The error is the time RMS of
//! `a - a_exact`, relative to a0.

use super::analytic::prosperetti::CapillaryWave;
use super::{domain, Check};
use crate::solver::{FlowParams, FlowSolver};
use std::f64::consts::PI;
use wetpack_grid::BoundaryKind;

/// Initial amplitude.
const A0: f64 = 0.01;

/// The reference wave.
pub fn popinet_wave() -> CapillaryWave {
    CapillaryWave { k: 2.0 * PI, nu: 0.0182571749236, rho: [1.0, 1.0], sigma: 1.0 }
}

/// Run at `per_lambda` cells per wavelength to w0 t = 25; returns the RMS error / a0.
pub fn capillary_wave(per_lambda: usize) -> f64 {
    use BoundaryKind::*;
    let n = per_lambda;
    let h = 1.0 / n as f64;
    let wave = popinet_wave();
    let k = wave.k;
    let dom = domain([1.0, 1.0, h], [n, n, 1], [Periodic, Periodic, Slip, Slip, Wall, Wall]);
    let b = dom.block.clone();
    // Phase 1 below y = 1/2 + a0 cos(k x): exact in y, 64 samples of x per cell.
    let mut c = vec![0.0; b.len()];
    for (i, j, kk) in b.owned() {
        let lo = b.centre(i, j, kk);
        let (x0, y0) = (lo[0] - 0.5 * h, lo[1] - 0.5 * h);
        let m = 64;
        let mut s = 0.0;
        for q in 0..m {
            let x = x0 + (q as f64 + 0.5) * h / m as f64;
            s += ((0.5 + A0 * (k * x).cos() - y0) / h).clamp(0.0, 1.0);
        }
        c[b.idx(i, j, kk)] = s / m as f64;
    }
    let mu = wave.nu * wave.rho[0];
    let params = FlowParams { dt_max: 1e-2, ..Default::default() };
    let mut s = FlowSolver::new(dom, wave.rho[1], mu, params);
    s.set_two_phase(c, wave.rho, [mu, mu], wave.sigma);
    let sinc = (0.5 * k * h).sin() / (0.5 * k * h);
    let amplitude = |s: &FlowSolver| {
        let tp = s.two_phase.as_ref().expect("two-phase");
        let mut sum = 0.0;
        for i in 0..n as isize {
            let x = (i as f64 + 0.5) * h;
            let eta: f64 = (0..n as isize).map(|j| tp.c[b.idx(i, j, 0)]).sum::<f64>() * h;
            sum += eta * (k * x).cos();
        }
        2.0 / n as f64 * sum / sinc
    };
    let t_end = 25.0 / wave.omega0();
    let (mut e2, mut time) = (0.0, 0.0);
    while s.time < t_end - 1e-12 {
        let dt = s.stable_dt(f64::MAX).min(t_end - s.time);
        s.step(dt);
        let err = amplitude(&s) / A0 - wave.amplitude(s.time);
        e2 += err * err * dt;
        time += dt;
    }
    (e2 / time).sqrt()
}

/// RMS error / a0 at 16 points per wavelength within 0.03 (good codes: 0.0242), and falling
/// with resolution: at 32 points at most 0.6 of that at 16.
pub fn capillary_wave_checks() -> Vec<Check> {
    let (e16, e32) = (capillary_wave(16), capillary_wave(32));
    vec![
        Check::at_most("capillary_wave", "RMS amplitude error / a0, 16 cells per wavelength", e16, 0.03),
        Check::at_most("capillary_wave", "RMS error at 32 cells / RMS error at 16 cells", e32 / e16, 0.6),
    ]
}
