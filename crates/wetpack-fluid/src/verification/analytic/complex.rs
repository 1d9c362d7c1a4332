//! A minimal complex number for the analytic reference solutions.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// `re + i im`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct C64 {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

/// `re + i im`.
pub const fn c64(re: f64, im: f64) -> C64 {
    C64 { re, im }
}

impl C64 {
    /// The imaginary unit.
    pub const I: C64 = c64(0.0, 1.0);

    /// |z|.
    pub fn abs(self) -> f64 {
        self.re.hypot(self.im)
    }

    /// e^z.
    pub fn exp(self) -> C64 {
        let m = self.re.exp();
        c64(m * self.im.cos(), m * self.im.sin())
    }

    /// Principal square root.
    pub fn sqrt(self) -> C64 {
        let r = self.abs();
        let re = (0.5 * (r + self.re)).max(0.0).sqrt();
        let im = (0.5 * (r - self.re)).max(0.0).sqrt();
        c64(re, if self.im < 0.0 { -im } else { im })
    }

    /// Principal logarithm, `ln|z| + i arg z` with `arg z` in (-pi, pi].
    pub fn ln(self) -> C64 {
        c64(self.abs().ln(), self.im.atan2(self.re))
    }

    /// Principal power `z^p = e^(p ln z)`.
    pub fn powf(self, p: f64) -> C64 {
        self.ln().scale(p).exp()
    }

    /// z times a real number.
    pub fn scale(self, s: f64) -> C64 {
        c64(self.re * s, self.im * s)
    }
}

impl From<f64> for C64 {
    fn from(re: f64) -> Self {
        c64(re, 0.0)
    }
}

impl Add for C64 {
    type Output = C64;
    fn add(self, o: C64) -> C64 {
        c64(self.re + o.re, self.im + o.im)
    }
}

impl Sub for C64 {
    type Output = C64;
    fn sub(self, o: C64) -> C64 {
        c64(self.re - o.re, self.im - o.im)
    }
}

impl Neg for C64 {
    type Output = C64;
    fn neg(self) -> C64 {
        c64(-self.re, -self.im)
    }
}

impl Mul for C64 {
    type Output = C64;
    fn mul(self, o: C64) -> C64 {
        c64(self.re * o.re - self.im * o.im, self.re * o.im + self.im * o.re)
    }
}

impl Div for C64 {
    type Output = C64;
    fn div(self, o: C64) -> C64 {
        let d = o.re * o.re + o.im * o.im;
        c64((self.re * o.re + self.im * o.im) / d, (self.im * o.re - self.re * o.im) / d)
    }
}
