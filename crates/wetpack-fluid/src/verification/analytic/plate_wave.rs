//! Decay rate of a small capillary wave `eta = A cos(k x) e^(-s t)` on the interface between
//! two fluids between plates `b` apart, in the gap-averaged (Darcy-Brinkman) equations of
//! docs/method.md section 4 with inertia neglected:
//! `0 = -grad p + mu lap u - 12 mu u / b^2`, `div u = 0` in each fluid, both unbounded.
//!
//! Each fluid's velocity is a potential part `grad phi` (`lap phi = 0`, `p = -12 mu phi / b^2`,
//! decaying as `e^(-k |y|)`) plus a rotational part with no pressure (stream function decaying
//! as `e^(-m |y|)`, `m^2 = k^2 + 12 / b^2`). Velocity and tangential stress are continuous at
//! the interface, the normal stress jumps by `sigma k^2 A`, and the interface moves with the
//! normal velocity: four linear equations for the four amplitudes, and `s` from the last.
//! Without the in-plane viscous term this is Darcy's `s = b^2 sigma k^3 / (12 (mu1 + mu2))`;
//! the Brinkman term slows the wave by about `b^2 k^2 / 6` (the oil's viscous normal stress)
//! and a little more (the boundary layers that make the tangential velocity continuous).

use crate::dense;

/// The decay rate s (1/s) for wavenumber `k` (1/m), plates `gap` apart (m), tension `sigma`
/// (N/m) and viscosities `mu` = [below, above] (Pa s).
pub fn brinkman_decay_rate(k: f64, gap: f64, sigma: f64, mu: [f64; 2]) -> f64 {
    let [m1, m2] = mu;
    let f = 12.0 / (gap * gap);
    let m = (k * k + f).sqrt();
    // Unknowns (a1, b1, a2, b2): potential and rotational amplitudes below and above.
    #[rustfmt::skip]
    let mut matrix = vec![
        // tangential velocity
        -k, m, k, m,
        // normal velocity
        1.0, -1.0, 1.0, 1.0,
        // tangential stress
        -2.0 * m1 * k * k, m1 * (m * m + k * k), -2.0 * m2 * k * k, -m2 * (m * m + k * k),
        // normal stress: p1 - p2 - 2 mu1 dv1/dy + 2 mu2 dv2/dy = sigma k^2 A
        -f * m1 - 2.0 * m1 * k * k, 2.0 * m1 * k * m, f * m2 + 2.0 * m2 * k * k, 2.0 * m2 * k * m,
    ];
    let mut amplitudes = vec![0.0, 0.0, 0.0, sigma * k * k];
    dense::solve(&mut matrix, &mut amplitudes, 0.0).expect("the interface conditions are independent");
    -k * (amplitudes[0] - amplitudes[1])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Far wider than the gap the Brinkman term fades and the rate tends to Darcy's, within
    /// `k b / sqrt(12)` (the boundary layers' thickness over the wavelength; equal fluids sit at
    /// that bound, very unequal ones far inside it).
    #[test]
    fn long_waves_relax_at_the_darcy_rate() {
        let (gap, sigma) = (1.0e-3, 0.013);
        for mu in [[1.0e-3, 0.34], [0.34, 0.34]] {
            for wavelength in [0.1, 1.0] {
                let k = std::f64::consts::TAU / wavelength;
                let darcy = gap * gap * sigma * k.powi(3) / (12.0 * (mu[0] + mu[1]));
                let s = brinkman_decay_rate(k, gap, sigma, mu);
                assert!(s < darcy && 1.0 - s / darcy < k * gap / 12f64.sqrt(), "{mu:?}: {s} against {darcy}");
            }
        }
    }

    /// The fluids' order does not matter: the rate is the same with the viscous fluid below.
    #[test]
    fn rate_is_symmetric_in_the_fluids() {
        let k = std::f64::consts::TAU / 0.01;
        let a = brinkman_decay_rate(k, 1.0e-3, 0.013, [1.0e-3, 0.34]);
        let b = brinkman_decay_rate(k, 1.0e-3, 0.013, [0.34, 1.0e-3]);
        assert!((a / b - 1.0).abs() < 1e-12, "{a} against {b}");
    }
}
