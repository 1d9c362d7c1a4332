//! The steady Saffman-Taylor finger with surface tension (McLean & Saffman 1981): an inviscid
//! finger advancing at speed U along a Hele-Shaw channel of half width a, displacing a viscous
//! fluid that obeys Darcy's law. Surface tension selects the finger's relative width lambda
//! from the family that exists without it. docs/method.md, "The Saffman-Taylor finger", gives
//! the derivation; in short, lengths in units of a, speeds in units of U, in the frame of the
//! finger:
//!
//! - the complex potential w = phi + i psi fills the strip -(1 - lambda) < psi < 0, which
//!   `zeta = exp(-pi w / (1 - lambda))` maps onto the upper half plane and
//!   `xi = sqrt(1 - 1/zeta)` onto the right half plane; the interface is the imaginary axis
//!   `xi = i cot(beta/2)`, beta from pi (the tip) to 0 (the tail);
//! - `g = ln(-dw/dz) = ln q + i alpha`, with q the speed and alpha = pi - theta the angle of the
//!   interface against the tail, is analytic there and real on the walls and on the centre
//!   line;
//! - on the interface the pressure jump `sigma kappa` gives
//!   `q = cos(alpha) - d0 q d/dphi(q d alpha/dphi)`, with `d0 = b^2 sigma / (12 mu U a^2) = 4 B`.
//!
//! Without surface tension `g = ln(xi / (xi + k))`, `k = lambda / (1 - lambda)`, is Saffman and
//! Taylor's finger for every lambda. With it we write
//! `g = ln(xi/(xi + k)) + c [(1 + xi)^(-2p) - (1 + xi)^(-1)] + sum_{n>=0} a_n omega^n`,
//! `omega = (xi - 1)/(xi + 1)`, where `2p` is the tail's decay exponent from the linearised
//! interface condition, `tan(pi p) = (1 - lambda)^2 / (d0 (pi p)^2)`. The a_n are real; `a_0`
//! keeps the speed ahead at `1 - lambda` and `sum a_n = 0` the speed behind at 1. Collocating
//! the interface condition at `N + 1` points leaves lambda as the one further unknown: the
//! power series cannot represent the singular tip of an unselected width, so Newton's method
//! finds the selected one.

use super::complex::{c64, C64};
use crate::dense;
use std::f64::consts::PI;

/// Which speed the parameter `1/B = 12 mu U W^2 / (sigma b^2)` is built with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FingerSpeed {
    /// The finger's own speed U (McLean & Saffman's and Tabeling et al.'s definition).
    Tip,
    /// The mean speed far ahead, `lambda U` (the injection rate over the cross-section).
    Mean,
}

/// A steady finger of the first (narrowest) branch.
#[derive(Debug, Clone)]
pub struct Finger {
    /// Relative width: the finger's share of the channel's width far behind the tip.
    pub lambda: f64,
    /// Surface-tension parameter `d0 = 4 B` (in units of the half width).
    pub d0: f64,
    /// The tail's decay exponent p (`g ~ xi^(-2p)` far behind the tip).
    pub tail_exponent: f64,
    tail: f64,
    series: Vec<f64>,
}

/// The finger of the first branch at `1/B = inverse_b` built with `speed`, from `terms`
/// coefficients of the power series, or None where Newton's method does not converge.
/// The branch is followed from `1/B = 10` in steps of at most 30 %.
pub fn mclean_saffman(inverse_b: f64, speed: FingerSpeed, terms: usize) -> Option<Finger> {
    let d0_of = |lambda: f64, ib: f64| match speed {
        FingerSpeed::Tip => 4.0 / ib,
        FingerSpeed::Mean => 4.0 * lambda / ib,
    };
    let mut x = vec![0.0; terms + 2];
    x[terms + 1] = 0.85;
    let mut ib = inverse_b.min(10.0);
    loop {
        newton(&mut x, |lambda| d0_of(lambda, ib))?;
        if ib >= inverse_b {
            break;
        }
        ib = (ib * 1.3).min(inverse_b);
    }
    let lambda = x[terms + 1];
    let d0 = d0_of(lambda, inverse_b);
    Some(Finger { lambda, d0, tail_exponent: tail_exponent(lambda, d0), tail: x[terms], series: x[..terms].to_vec() })
}

impl Finger {
    /// Saffman and Taylor's finger of width `lambda` without surface tension.
    pub fn zero_tension(lambda: f64) -> Finger {
        Finger { lambda, d0: 0.0, tail_exponent: 0.5, tail: 0.0, series: Vec::new() }
    }

    /// The interface `(x, y)` in units of the half width, tip at the origin, from the tip
    /// back to `x = -x_end`: `dz/dbeta = (1 - lambda)/pi cot(beta/2) e^(-i alpha) / q`.
    pub fn interface(&self, x_end: f64) -> Vec<[f64; 2]> {
        let (dv, mut v) = (2.0e-4f64, 0.0f64);
        let mut z = c64(0.0, 0.0);
        let mut points = vec![[0.0, 0.0]];
        while z.re > -x_end && v < 60.0 {
            let beta = PI * (-(v + 0.5 * dv)).exp();
            let f = local(beta, &self.series, self.tail, self.lambda, self.tail_exponent);
            let dz_dbeta = (c64(0.0, -f.alpha).exp()).scale((1.0 - self.lambda) / PI / (0.5 * beta).tan() / f.q);
            z = z + dz_dbeta.scale(-beta * dv);
            points.push([z.re, z.im]);
            v += dv;
        }
        points
    }

    /// Mean of the finger's half width (its share of the channel's width) over the stretch
    /// from `near` to `far` channel widths behind the tip.
    pub fn mean_width(&self, near: f64, far: f64) -> f64 {
        let (x0, x1) = (-2.0 * far, -2.0 * near);
        let points = self.interface(2.0 * far + 0.1);
        let mut area = 0.0;
        for s in points.windows(2) {
            let (a, b) = (s[0], s[1]);
            let (lo, hi) = (b[0].max(x0), a[0].min(x1));
            if hi > lo && a[0] > b[0] {
                let y = |x: f64| a[1] + (b[1] - a[1]) * (x - a[0]) / (b[0] - a[0]);
                area += 0.5 * (y(lo) + y(hi)) * (hi - lo);
            }
        }
        area / (x1 - x0)
    }
}

/// Speed q, interface angle alpha and their derivatives in beta at one interface point.
struct Local {
    q: f64,
    dq: f64,
    alpha: f64,
    dalpha: f64,
    ddalpha: f64,
}

/// The tail exponent p from `tan(pi p) = (1 - lambda)^2 / (d0 (pi p)^2)`, by bisection.
fn tail_exponent(lambda: f64, d0: f64) -> f64 {
    if d0 == 0.0 {
        return 0.5;
    }
    let (mut lo, mut hi) = (1e-12, 0.5 * PI - 1e-15);
    for _ in 0..200 {
        let m = 0.5 * (lo + hi);
        if m.tan() > (1.0 - lambda).powi(2) / (d0 * m * m) {
            hi = m;
        } else {
            lo = m;
        }
    }
    0.5 * (lo + hi) / PI
}

/// `g`, `dg/dbeta` and `d2g/dbeta2` at `xi = i cot(beta/2)` (module doc), as q and alpha.
fn local(beta: f64, series: &[f64], tail: f64, lambda: f64, p: f64) -> Local {
    let k = lambda / (1.0 - lambda);
    let (s, co) = (0.5 * beta).sin_cos();
    let xi = c64(0.0, co / s);
    let dxi = c64(0.0, -0.5 / (s * s));
    let ddxi = c64(0.0, 0.5 * co / (s * s * s));
    let one = c64(1.0, 0.0);
    let (xk, x1) = (xi + c64(k, 0.0), xi + one);
    let inv = |z: C64| one / z;
    let g0 = (xi / xk).ln() + (x1.powf(-2.0 * p) - inv(x1)).scale(tail);
    let g0_1 = inv(xi) - inv(xk) + (x1.powf(-2.0 * p - 1.0).scale(-2.0 * p) + inv(x1 * x1)).scale(tail);
    let g0_2 = -inv(xi * xi)
        + inv(xk * xk)
        + (x1.powf(-2.0 * p - 2.0).scale(2.0 * p * (2.0 * p + 1.0)) - inv(x1 * x1 * x1).scale(2.0)).scale(tail);
    let a0 = -tail * (2f64.powf(-2.0 * p) - 0.5);
    let (mut h, mut h1, mut h2) = (c64(a0, 0.0), c64(0.0, 0.0), c64(0.0, 0.0));
    for (i, &a) in series.iter().enumerate() {
        let n = (i + 1) as f64;
        let (sn, cn) = (n * beta).sin_cos();
        h = h + c64(a * cn, a * sn);
        h1 = h1 + c64(-a * n * sn, a * n * cn);
        h2 = h2 + c64(-a * n * n * cn, -a * n * n * sn);
    }
    let g = g0 + h;
    let g1 = g0_1 * dxi + h1;
    let g2 = g0_2 * dxi * dxi + g0_1 * ddxi + h2;
    let q = g.re.exp();
    Local { q, dq: q * g1.re, alpha: g.im, dalpha: g1.im, ddalpha: g2.im }
}

/// Residuals of the unknowns `x = [a_1 .. a_N, c, lambda]`: the interface condition at
/// `beta_j = pi (j - 1/2) / (N + 1)` and the speed behind the tip.
fn residual(x: &[f64], d0_of: &impl Fn(f64) -> f64, r: &mut [f64]) {
    let n = x.len() - 2;
    let (series, tail, lambda) = (&x[..n], x[n], x[n + 1]);
    let d0 = d0_of(lambda);
    let p = tail_exponent(lambda, d0);
    let c = PI / (1.0 - lambda);
    let m = n + 1;
    for (j, rj) in r.iter_mut().take(m).enumerate() {
        let beta = PI * (j as f64 + 0.5) / m as f64;
        let f = local(beta, series, tail, lambda, p);
        let co = (0.5 * beta).cos();
        let t = (0.5 * beta).tan();
        let dt = 0.5 / (co * co);
        // q d/dphi (q d alpha/dphi), with d/dphi = -c tan(beta/2) d/dbeta.
        let tension = c * c * f.q * t * (f.dq * t * f.dalpha + f.q * dt * f.dalpha + f.q * t * f.ddalpha);
        *rj = f.q - f.alpha.cos() + d0 * tension;
    }
    r[m] = -tail * (2f64.powf(-2.0 * p) - 0.5) + series.iter().sum::<f64>();
}

/// Newton's method with a finite-difference Jacobian and a backtracking line search on the
/// residual's norm; lambda stays in (0.3, 0.999).
fn newton(x: &mut [f64], d0_of: impl Fn(f64) -> f64) -> Option<()> {
    let n = x.len();
    let norm = |v: &[f64]| v.iter().map(|a| a * a).sum::<f64>().sqrt();
    let (mut r, mut rp, mut jac) = (vec![0.0; n], vec![0.0; n], vec![0.0; n * n]);
    for _ in 0..100 {
        residual(x, &d0_of, &mut r);
        let r0 = norm(&r);
        if r0 < 1e-13 {
            return Some(());
        }
        for col in 0..n {
            let e = 1e-7 * x[col].abs().max(1.0);
            let keep = x[col];
            x[col] += e;
            residual(x, &d0_of, &mut rp);
            x[col] = keep;
            for row in 0..n {
                jac[row * n + col] = (rp[row] - r[row]) / e;
            }
        }
        let mut dx: Vec<f64> = r.iter().map(|v| -v).collect();
        dense::solve(&mut jac, &mut dx, 0.0)?;
        let start = x.to_vec();
        let mut step = 1.0;
        loop {
            for i in 0..n {
                x[i] = start[i] + step * dx[i];
            }
            let lambda = x[n - 1];
            if lambda > 0.3 && lambda < 0.999 {
                residual(x, &d0_of, &mut rp);
                if norm(&rp) < r0 * (1.0 - 1e-4 * step) + 1e-15 {
                    break;
                }
            }
            step *= 0.5;
            if step < 1e-6 {
                x.copy_from_slice(&start);
                return None;
            }
        }
        if norm(&dx) * step < 1e-12 {
            return Some(());
        }
    }
    residual(x, &d0_of, &mut r);
    (norm(&r) < 1e-10).then_some(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Without surface tension the interface integrated from the complex velocity is Saffman
    /// and Taylor's `x = (1 - lambda)/pi ln((1 + cos(pi y / lambda))/2)`.
    #[test]
    fn zero_tension_interface_is_saffman_and_taylors() {
        for lambda in [0.5, 0.6, 0.8] {
            let f = Finger::zero_tension(lambda);
            let mut worst: f64 = 0.0;
            for [x, y] in f.interface(4.0) {
                let exact = lambda / PI * (2.0 * (PI * x / (1.0 - lambda)).exp() - 1.0).clamp(-1.0, 1.0).acos();
                worst = worst.max((y - exact).abs());
            }
            assert!(worst < 1e-6, "lambda {lambda}: largest error in y {worst}");
        }
    }

    /// The series converges: 40 and 80 terms give the same width to 1e-4 from 1/B = 30 to
    /// 3000; the widths decrease towards 1/2.
    #[test]
    fn selected_width_converges_with_the_series() {
        let mut last = 1.0;
        for ib in [30.0, 300.0, 3000.0] {
            let a = mclean_saffman(ib, FingerSpeed::Tip, 40).expect("40 terms").lambda;
            let b = mclean_saffman(ib, FingerSpeed::Tip, 80).expect("80 terms").lambda;
            assert!((a - b).abs() < 1e-4, "1/B {ib}: {a} with 40 terms, {b} with 80");
            assert!(b > 0.5 && b < last, "1/B {ib}: lambda {b}");
            last = b;
        }
    }

    /// At small surface tension the width approaches 1/2 as `B^(2/3)` (Combescot et al. 1986;
    /// Dorsey & Martin 1987): between 1/B = 1000 and 8000 lambda - 1/2 falls by `8^(2/3) = 4`
    /// within 5 %.
    #[test]
    fn width_approaches_one_half_as_b_to_the_two_thirds() {
        let excess = |ib: f64| mclean_saffman(ib, FingerSpeed::Tip, 40).expect("converges").lambda - 0.5;
        let ratio = excess(1000.0) / excess(8000.0);
        assert!((ratio / 4.0 - 1.0).abs() < 0.05, "ratio {ratio}");
    }

    /// The mean-speed parameter is the tip one times lambda, and the width far behind the tip
    /// is lambda.
    #[test]
    fn mean_and_tip_speeds_give_the_same_finger() {
        let mean = mclean_saffman(100.0, FingerSpeed::Mean, 40).expect("converges");
        let tip = mclean_saffman(100.0 / mean.lambda, FingerSpeed::Tip, 40).expect("converges");
        assert!((mean.lambda - tip.lambda).abs() < 1e-9, "{} against {}", mean.lambda, tip.lambda);
        let far = mean.mean_width(2.0, 3.0);
        assert!((far - mean.lambda).abs() < 1e-4, "width 2-3 W behind the tip {far}, lambda {}", mean.lambda);
    }
}
