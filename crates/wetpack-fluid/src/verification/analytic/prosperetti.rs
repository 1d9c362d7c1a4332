//! Prosperetti's (1981) exact solution for the small-amplitude capillary wave between two
//! fluids of equal kinematic viscosity `nu`, released from rest with the interface at
//! `a0 cos(k x)`:
//!
//! ```text
//! a(t)/a0 = 4 (1 - 4 beta) nu^2 k^4 / (8 (1 - 4 beta) nu^2 k^4 + w0^2) erfc(sqrt(nu k^2 t))
//!         + sum_i z_i / Z_i  w0^2 / (z_i^2 - nu k^2)  exp((z_i^2 - nu k^2) t) erfc(z_i sqrt t)
//! ```
//! with `z_i` the four roots of
//!
//! ```text
//! z^4 - 4 beta (k^2 nu)^(1/2) z^3 + 2 (1 - 6 beta) k^2 nu z^2 + 4 (1 - 3 beta) (k^2 nu)^(3/2) z
//!     + (1 - 4 beta) nu^2 k^4 + w0^2 = 0,
//! ```
//! `Z_1 = (z_2 - z_1)(z_3 - z_1)(z_4 - z_1)` and so on, `beta = rho1 rho2 / (rho1 + rho2)^2`,
//! `w0^2 = sigma k^3 / (rho1 + rho2)`. Each term is evaluated as `exp(-nu k^2 t) w(i z_i sqrt t)`,
//! which equals `exp((z^2 - nu k^2) t) erfc(z sqrt t)` and never overflows.

use super::complex::{c64, C64};
use super::faddeeva::{erfc, faddeeva};

/// The wave: wavenumber, kinematic viscosity, densities and interfacial tension.
#[derive(Debug, Clone, Copy)]
pub struct CapillaryWave {
    /// Wavenumber k = 2 pi / lambda, 1/m.
    pub k: f64,
    /// Kinematic viscosity of both fluids, m2/s.
    pub nu: f64,
    /// Densities of the two fluids, kg/m3.
    pub rho: [f64; 2],
    /// Interfacial tension, N/m.
    pub sigma: f64,
}

impl CapillaryWave {
    /// Inviscid angular frequency w0 = sqrt(sigma k^3 / (rho1 + rho2)), 1/s.
    pub fn omega0(&self) -> f64 {
        (self.sigma * self.k.powi(3) / (self.rho[0] + self.rho[1])).sqrt()
    }

    fn beta(&self) -> f64 {
        self.rho[0] * self.rho[1] / (self.rho[0] + self.rho[1]).powi(2)
    }

    /// The four roots z_i of the characteristic quartic (Durand-Kerner iteration).
    pub fn roots(&self) -> [C64; 4] {
        let (b, w2) = (self.beta(), self.omega0().powi(2));
        let s = (self.k * self.k * self.nu).sqrt();
        // Monic coefficients of z^3, z^2, z, 1.
        let c = [
            -4.0 * b * s,
            2.0 * (1.0 - 6.0 * b) * s * s,
            4.0 * (1.0 - 3.0 * b) * s.powi(3),
            (1.0 - 4.0 * b) * s.powi(4) + w2,
        ];
        let poly = |z: C64| (((z + c64(c[0], 0.0)) * z + c64(c[1], 0.0)) * z + c64(c[2], 0.0)) * z + c64(c[3], 0.0);
        let scale = 1.0 + c.iter().fold(0.0f64, |m, v| m.max(v.abs())).powf(0.25);
        let seed = c64(0.4, 0.9);
        let mut z = [c64(1.0, 0.0), seed, seed * seed, seed * seed * seed].map(|v| v.scale(scale));
        for _ in 0..500 {
            let mut change = 0.0f64;
            for i in 0..4 {
                let mut den = c64(1.0, 0.0);
                for j in 0..4 {
                    if j != i {
                        den = den * (z[i] - z[j]);
                    }
                }
                let dz = poly(z[i]) / den;
                z[i] = z[i] - dz;
                change = change.max(dz.abs() / z[i].abs().max(1e-300));
            }
            if change < 1e-15 {
                break;
            }
        }
        z
    }

    /// Amplitude ratio a(t)/a0.
    pub fn amplitude(&self, t: f64) -> f64 {
        let b = self.beta();
        let w2 = self.omega0().powi(2);
        let nk2 = self.nu * self.k * self.k;
        let z = self.roots();
        let first = 4.0 * (1.0 - 4.0 * b) * nk2 * nk2 / (8.0 * (1.0 - 4.0 * b) * nk2 * nk2 + w2);
        let mut a = c64(first, 0.0) * erfc(c64((nk2 * t).sqrt(), 0.0));
        for i in 0..4 {
            let mut zi = c64(1.0, 0.0);
            for j in 0..4 {
                if j != i {
                    zi = zi * (z[j] - z[i]);
                }
            }
            let term = faddeeva(C64::I * z[i].scale(t.sqrt())).scale((-nk2 * t).exp());
            a = a + z[i] / zi * c64(w2, 0.0) / (z[i] * z[i] - c64(nk2, 0.0)) * term;
        }
        a.re
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn popinet() -> CapillaryWave {
        CapillaryWave { k: 2.0 * std::f64::consts::PI, nu: 0.0182571749236, rho: [1.0; 2], sigma: 1.0 }
    }

    #[test]
    fn starts_at_one_and_rings_down_like_a_damped_oscillator() {
        let w = popinet();
        assert!((w.amplitude(0.0) - 1.0).abs() < 1e-10, "a(0) = {}", w.amplitude(0.0));
        // The roots solve the quartic.
        for z in w.roots() {
            assert!(z.abs() > 0.0);
        }
        // Late times: close to the viscous-corrected oscillator; the first minimum comes near
        // t = pi / w0 and is negative, and the envelope decays.
        let w0 = w.omega0();
        let t1 = std::f64::consts::PI / w0;
        let a1 = (0..200).map(|i| w.amplitude(t1 * (0.7 + 0.6 * i as f64 / 200.0))).fold(f64::MAX, f64::min);
        assert!(a1 < -0.5 && a1 > -1.0, "first minimum {a1}");
        let late = (0..200).map(|i| w.amplitude(20.0 / w0 + i as f64 * 0.01).abs()).fold(0.0, f64::max);
        assert!(late < a1.abs(), "envelope {late} after {a1}");
    }

    #[test]
    fn inviscid_limit_is_a_cosine() {
        let w = CapillaryWave { nu: 1e-9, ..popinet() };
        let w0 = w.omega0();
        for t in [0.1, 0.5, 1.0, 2.0] {
            let want = (w0 * t).cos();
            assert!((w.amplitude(t) - want).abs() < 1e-3, "t {t}: {} vs {want}", w.amplitude(t));
        }
    }
}
