//! The Faddeeva function `w(z) = exp(-z^2) erfc(-i z)` for complex `z`, and from it the
//! complex complementary error function `erfc(z) = exp(-z^2) w(i z)`.
//!
//! Upper half-plane: Weideman's (1994) rational series with N = 36 terms,
//!
//! ```text
//! w(z) = 2 sum_{n=1}^{N} a_n Z^(n-1) / (L - i z)^2 + 1 / (sqrt(pi) (L - i z)),   Z = (L + i z) / (L - i z),
//! ```
//! `L = sqrt(N / sqrt 2)`, with `a_n` the cosine coefficients of
//! `f(theta) = exp(-t^2) (L^2 + t^2)`, `t = L tan(theta / 2)`, sampled at `theta_k = k pi / M`,
//! `M = 2N` (relative accuracy about 1e-13). Lower half-plane: `w(z) = 2 exp(-z^2) - w(-z)`.

use super::complex::{c64, C64};
use std::f64::consts::PI;

/// Terms of the series.
const N: usize = 36;

/// Weideman's coefficients `a_1..a_N`.
fn coefficients() -> (f64, [f64; N]) {
    let m = 2 * N;
    let l = (N as f64 / 2f64.sqrt()).sqrt();
    let mut a = [0.0; N];
    for (n, an) in a.iter_mut().enumerate() {
        let n = (n + 1) as f64;
        // Sum over k = -M+1..M-1 of f(theta_k) cos(n theta_k) / (2M); f vanishes at k = -M.
        let mut s = 0.0;
        for k in -(m as isize) + 1..m as isize {
            let theta = k as f64 * PI / m as f64;
            let t = l * (0.5 * theta).tan();
            s += (-t * t).exp() * (l * l + t * t) * (n * theta).cos();
        }
        *an = s / (2 * m) as f64;
    }
    (l, a)
}

/// w(z) for any complex z.
pub fn faddeeva(z: C64) -> C64 {
    if z.im < 0.0 {
        let e = (-(z * z)).exp();
        return e.scale(2.0) - faddeeva(-z);
    }
    static COEFFS: std::sync::OnceLock<(f64, [f64; N])> = std::sync::OnceLock::new();
    let (l, a) = *COEFFS.get_or_init(coefficients);
    let iz = C64::I * z;
    let den = c64(l, 0.0) - iz;
    let zz = (c64(l, 0.0) + iz) / den;
    // Horner from a_N down to a_1.
    let mut p = C64::default();
    for &an in a.iter().rev() {
        p = p * zz + c64(an, 0.0);
    }
    p.scale(2.0) / (den * den) + c64(1.0 / PI.sqrt(), 0.0) / den
}

/// erfc(z) = exp(-z^2) w(i z).
pub fn erfc(z: C64) -> C64 {
    (-(z * z)).exp() * faddeeva(C64::I * z)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_tabulated_values() {
        // erfc of real arguments (Abramowitz & Stegun).
        for (x, want) in
            [(0.0, 1.0), (0.5, 0.4795001221869535), (1.0, 0.15729920705028513), (2.0, 0.004677734981047266)]
        {
            let got = erfc(c64(x, 0.0));
            assert!((got.re - want).abs() < 1e-12 * want.max(1e-3), "erfc({x}) = {got:?}, want {want}");
            assert!(got.im.abs() < 1e-13);
        }
        // w(1 + i) and w(-1 + 0.5 i) from the defining integral (Faddeeva package values).
        let w = faddeeva(c64(1.0, 1.0));
        assert!((w.re - 0.3047442052569126).abs() < 1e-12 && (w.im - 0.2082189382028316).abs() < 1e-12, "{w:?}");
        // Reflection: w(-conj z) = conj w(z).
        let (z, wz) = (c64(0.7, 0.3), faddeeva(c64(0.7, 0.3)));
        let wr = faddeeva(c64(-z.re, z.im));
        assert!((wr.re - wz.re).abs() < 1e-13 && (wr.im + wz.im).abs() < 1e-13);
        // Lower half-plane through the identity: erfc(z) + erfc(-z) = 2.
        let s = erfc(c64(0.4, -1.3)) + erfc(c64(-0.4, 1.3));
        assert!((s.re - 2.0).abs() < 1e-11 && s.im.abs() < 1e-11, "{s:?}");
    }
}
