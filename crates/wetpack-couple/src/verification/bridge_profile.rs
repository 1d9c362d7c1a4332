//! The exact static liquid bridge between two equal spheres (the reference of
//! [`super::bridge`]): the axisymmetric Young-Laplace surface, no gravity, symmetric about the
//! mid-plane between the spheres, found by shooting (docs/method.md, section 3, "A liquid
//! bridge between two spheres").
//!
//! The meridian of the bridge, its arc length s, tangent angle phi to the axis x and distance y
//! from the axis, has the constant mean curvature kappa = dp / sigma (dp the bridge's pressure
//! over the outer fluid's):
//!
//! ```text
//! dx/ds = cos phi,   dy/ds = sin phi,   dphi/ds = cos(phi) / y - kappa.
//! ```
//!
//! It leaves a sphere (radius R, centre x_c = R + D/2, D the gap between the spheres) at the
//! filling angle beta, where the interface's normal out of the liquid makes the contact angle
//! theta with the sphere's outward normal, and reaches the mid-plane x = 0 at the neck, y0, with
//! phi = 0. For each beta, kappa is the root of phi(x = 0) = 0; the liquid volume
//!
//! ```text
//! V = 2 (integral_0^x1 pi y^2 dx - pi hc^2 (3R - hc) / 3),   hc = R (1 - cos beta),
//! ```
//!
//! (x1 the contact's x) grows with beta, which a bisection matches to a given V. The force
//! that pulls the spheres together is the tension around the neck less the bridge's pressure
//! on the neck's disk:
//!
//! ```text
//! F = 2 pi sigma y0 - pi y0^2 sigma kappa.
//! ```
//!
//! In the limit of a small bridge between touching spheres F -> 2 pi R sigma cos(theta), the
//! Derjaguin limit.

use std::f64::consts::PI;

/// One static bridge.
#[derive(Debug, Clone, Copy)]
pub struct Bridge {
    /// Filling angle at the spheres, radians.
    pub beta: f64,
    /// Mean curvature dp / sigma, 1/m (negative: the bridge below the outer pressure).
    pub kappa: f64,
    /// Neck radius, m.
    pub neck: f64,
    /// Liquid volume, m3.
    pub volume: f64,
    /// Attractive force over sigma, m (multiply by sigma for newtons).
    pub force_per_sigma: f64,
}

/// Arc-length steps from the contact to the mid-plane.
const STEPS: usize = 4000;

/// Integrate the meridian from the contact at filling angle `beta` towards the mid-plane at
/// curvature `kappa`: (phi at x = 0, neck y0, integral of pi y^2 dx from 0 to x1), or None
/// when the meridian closes on the axis or turns back before it reaches the mid-plane.
fn shoot(r: f64, gap: f64, theta: f64, beta: f64, kappa: f64) -> Option<(f64, f64, f64)> {
    let xc = r + 0.5 * gap;
    let (x1, y1) = (xc - r * beta.cos(), r * beta.sin());
    // The sphere's outward normal at the contact, turned clockwise by theta: the interface's
    // normal out of the liquid, (-sin phi, cos phi).
    let ns = [-beta.cos(), beta.sin()];
    let (st, ct) = theta.sin_cos();
    let ni = [ct * ns[0] + st * ns[1], -st * ns[0] + ct * ns[1]];
    let phi1 = (-ni[0]).atan2(ni[1]);
    let rhs = |s: [f64; 3]| [s[2].cos(), s[2].sin(), s[2].cos() / s[1] - kappa];
    // March with s decreasing (towards the mid-plane), the step a fraction of the path.
    let ds = -(x1 + y1) / STEPS as f64;
    let mut s = [x1, y1, phi1];
    let mut area = 0.0;
    for _ in 0..40 * STEPS {
        let k1 = rhs(s);
        let at = |k: [f64; 3], f: f64| [s[0] + f * k[0], s[1] + f * k[1], s[2] + f * k[2]];
        let k2 = rhs(at(k1, 0.5 * ds));
        let k3 = rhs(at(k2, 0.5 * ds));
        let k4 = rhs(at(k3, ds));
        let mut n = [0.0; 3];
        for q in 0..3 {
            n[q] = s[q] + ds / 6.0 * (k1[q] + 2.0 * k2[q] + 2.0 * k3[q] + k4[q]);
        }
        if n[1] <= 0.0 || !n[1].is_finite() || n[0] > x1 + y1 {
            return None;
        }
        if n[0] <= 0.0 {
            // The mid-plane within this step: interpolate linearly in x.
            let f = s[0] / (s[0] - n[0]);
            let y0 = s[1] + f * (n[1] - s[1]);
            area += PI * 0.5 * (s[1] * s[1] + y0 * y0) * s[0];
            return Some((s[2] + f * (n[2] - s[2]), y0, area));
        }
        area += PI * 0.5 * (s[1] * s[1] + n[1] * n[1]) * (s[0] - n[0]);
        s = n;
    }
    None
}

/// The static bridge at filling angle `beta` (radians) between spheres of radius `r` (m)
/// `gap` (m) apart at contact angle `theta` (radians, through the liquid), or None where no
/// meridian from that contact reaches the mid-plane symmetrically.
pub fn bridge_at(r: f64, gap: f64, theta: f64, beta: f64) -> Option<Bridge> {
    // The circular (toroidal) meridian's curvature as the first guess: the meridian circle of
    // radius r1 spans half the gap at the contact and meets the sphere at theta.
    let x1 = 0.5 * gap + r * (1.0 - beta.cos());
    let c = (beta + theta).cos();
    let r1 = x1 / c.abs().max(1e-3);
    let neck = r * beta.sin() - r1 * (1.0 - (beta + theta).sin());
    let guess = if c > 0.0 { 1.0 / neck.max(1e-3 * r) - 1.0 / r1 } else { 1.0 / (r * beta.sin()) + 1.0 / r1 };
    let width = guess.abs() + 10.0 / r;
    let phi0 = |k: f64| shoot(r, gap, theta, beta, k).map(|s| s.0);
    // Scan outwards from the guess, both ways, for a sign change of phi at the mid-plane;
    // each side keeps its last sample, so every curvature is shot once.
    let samples = 400;
    let mut last = [(guess, phi0(guess)); 2];
    let mut bracket = None;
    'scan: for m in 1..=samples {
        for (side, prev) in [-1.0, 1.0].into_iter().zip(last.iter_mut()) {
            let b = guess + side * width * m as f64 / samples as f64;
            let fb = phi0(b);
            if let (Some(fa), Some(fb)) = (prev.1, fb) {
                if fa * fb <= 0.0 {
                    bracket = Some((prev.0, b, fa));
                    break 'scan;
                }
            }
            *prev = (b, fb);
        }
    }
    let (mut a, mut b, mut fa) = bracket?;
    for _ in 0..80 {
        let m = 0.5 * (a + b);
        let fm = phi0(m)?;
        if fm * fa <= 0.0 {
            b = m;
        } else {
            (a, fa) = (m, fm);
        }
    }
    let kappa = 0.5 * (a + b);
    let (_, y0, area) = shoot(r, gap, theta, beta, kappa)?;
    let hc = r * (1.0 - beta.cos());
    let cap = PI * hc * hc * (3.0 * r - hc) / 3.0;
    let force_per_sigma = 2.0 * PI * y0 - PI * y0 * y0 * kappa;
    Some(Bridge { beta, kappa, neck: y0, volume: 2.0 * (area - cap), force_per_sigma })
}

/// The static bridge holding `volume` (m3) between spheres of radius `r` `gap` apart at
/// `theta` (radians): bisection on the filling angle between 0.5 and 70 degrees.
pub fn bridge_of_volume(r: f64, gap: f64, theta: f64, volume: f64) -> Option<Bridge> {
    let (mut lo, mut hi) = (0.5f64.to_radians(), 70f64.to_radians());
    let v = |beta: f64| bridge_at(r, gap, theta, beta).map(|b| b.volume);
    if !(v(lo)? < volume && volume < v(hi)?) {
        return None;
    }
    for _ in 0..60 {
        let m = 0.5 * (lo + hi);
        if v(m)? < volume {
            lo = m;
        } else {
            hi = m;
        }
    }
    bridge_at(r, gap, theta, 0.5 * (lo + hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Where theta + beta = 90 degrees the bridge between touching spheres is a cylinder of the
    /// contact's radius: kappa = 1 / y, F = pi sigma y, V = 2 (pi y^2 x1 - cap).
    #[test]
    fn a_cylindrical_bridge_is_exact() {
        let r = 1e-3;
        for beta_deg in [15.0f64, 30.0, 45.0] {
            let beta = beta_deg.to_radians();
            let b = bridge_at(r, 0.0, PI / 2.0 - beta, beta).expect("bridge");
            let y = r * beta.sin();
            let x1 = r * (1.0 - beta.cos());
            let cap = PI * x1 * x1 * (3.0 * r - x1) / 3.0;
            assert!((b.neck / y - 1.0).abs() < 1e-8, "{beta_deg}: neck {}", b.neck / y);
            assert!((b.kappa * y - 1.0).abs() < 1e-6, "{beta_deg}: kappa {}", b.kappa * y);
            assert!((b.force_per_sigma / (PI * y) - 1.0).abs() < 1e-6, "{beta_deg}");
            assert!((b.volume / (2.0 * (PI * y * y * x1 - cap)) - 1.0).abs() < 1e-6, "{beta_deg}");
        }
    }

    /// A small bridge between touching spheres pulls with 2 pi R sigma cos(theta), the closer
    /// the smaller the bridge; and its volume matches back to its filling angle.
    #[test]
    fn a_small_bridge_tends_to_the_derjaguin_force() {
        let r = 1e-3;
        for theta_deg in [0.0f64, 30.0, 60.0] {
            let theta = theta_deg.to_radians();
            let derjaguin = 2.0 * PI * r * theta.cos();
            let errors: Vec<f64> = [8.0f64, 4.0, 2.0]
                .iter()
                .map(|&beta_deg| {
                    let b = bridge_at(r, 0.0, theta, beta_deg.to_radians()).expect("bridge");
                    (b.force_per_sigma / derjaguin - 1.0).abs()
                })
                .collect();
            assert!(errors[2] < 0.05 && errors[2] < errors[1] && errors[1] < errors[0], "{theta_deg}: {errors:?}");
            let b = bridge_at(r, 0.0, theta, 20f64.to_radians()).expect("bridge");
            let back = bridge_of_volume(r, 0.0, theta, b.volume).expect("volume");
            assert!((back.beta / b.beta - 1.0).abs() < 1e-6, "{theta_deg}");
        }
    }
}
