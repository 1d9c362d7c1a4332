//! The grain-grain contact law over a batch of contacts stored component by component, so
//! that the compiler evaluates several contacts at once in vector registers.
//!
//! Each lane is one contact between grains i and j. From the centre offset `d = x_i - x_j`,
//! the radii, the velocity difference `v_i - v_j` and both spins it forms
//!
//! ```text
//! n = d / |d|,  overlap = r_i + r_j - |d|,  r'_i = r_i - overlap/2,  r'_j = r_j - overlap/2
//! v_rel = (v_i - v_j) - (r'_i w_i + r'_j w_j) x n
//! ```
//! and applies [`hertz_mindlin`](super::hertz_mindlin) to it with the same operations in the
//! same order, so the results are bit for bit those of the scalar law. The vector loop is
//! branch-free and takes the common path (a sticking contact whose history turns little);
//! the few lanes off it are evaluated again one at a time. Outputs per lane: the force on i
//! (j receives its negative), the torques `-r'_i n x F_t` on i and `-r'_j n x F_t` on j, the
//! signed normal force and the advanced tangential history.

use super::hertz_mindlin::{rescale_series, RESCALE_SERIES_MAX};
use super::{hertz_mindlin, ContactGeometry};
use crate::material::PairProps;
use crate::vec3::{add, cross, scale, sub};

/// Contacts per batch.
pub const LANES: usize = 32;

/// One lane per contact: inputs, the history (updated in place) and outputs.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
#[repr(C, align(64))]
pub struct ContactBatch {
    /// Centre offset x_i - x_j, m.
    pub d: [[f64; LANES]; 3],
    /// Radii r_i and r_j, m.
    pub radius: [[f64; LANES]; 2],
    /// Velocity difference v_i - v_j, m/s.
    pub dv: [[f64; LANES]; 3],
    /// Spin of i, rad/s.
    pub wi: [[f64; LANES]; 3],
    /// Spin of j, rad/s.
    pub wj: [[f64; LANES]; 3],
    /// Effective radius R*, m.
    pub r_star: [f64; LANES],
    /// Effective mass m*, kg.
    pub m_star: [f64; LANES],
    /// Effective Young's modulus E*, Pa (the pair properties follow, see `PairProps`).
    pub e_star: [f64; LANES],
    /// Effective shear modulus G*, Pa.
    pub g_star: [f64; LANES],
    /// Normal damping factor.
    pub damp_n: [f64; LANES],
    /// Tangential damping factor.
    pub damp_t: [f64; LANES],
    /// Sliding friction mu.
    pub friction: [f64; LANES],
    /// Tangential history before the step, m.
    pub xi: [[f64; LANES]; 3],
    /// Tangential history after the step, m.
    pub xi_new: [[f64; LANES]; 3],
    /// Force on grain i, N.
    pub force: [[f64; LANES]; 3],
    /// Torque on grain i, N m.
    pub ti: [[f64; LANES]; 3],
    /// Torque on grain j, N m.
    pub tj: [[f64; LANES]; 3],
    /// Signed normal force, N.
    pub f_n: [f64; LANES],
    /// Lanes that left the common path (a sliding contact, or a history turned by more than
    /// about 2 degrees) and were evaluated again one by one.
    rare: [bool; LANES],
}

impl Default for ContactBatch {
    fn default() -> Self {
        let z = [0.0; LANES];
        ContactBatch {
            d: [z; 3],
            radius: [z; 2],
            dv: [z; 3],
            wi: [z; 3],
            wj: [z; 3],
            r_star: z,
            m_star: z,
            e_star: z,
            g_star: z,
            damp_n: z,
            damp_t: z,
            friction: z,
            xi: [z; 3],
            xi_new: [z; 3],
            force: [z; 3],
            ti: [z; 3],
            tj: [z; 3],
            f_n: z,
            rare: [false; LANES],
        }
    }
}

impl ContactBatch {
    /// Fill lanes `from..LANES` with copies of lane 0, so that a partly filled batch evaluates
    /// only valid contacts (their results are ignored).
    pub fn pad(&mut self, from: usize) {
        fn rep(a: &mut [f64; LANES], from: usize) {
            let v = a[0];
            a[from..].iter_mut().for_each(|x| *x = v);
        }
        for a in 0..3 {
            rep(&mut self.d[a], from);
            rep(&mut self.dv[a], from);
            rep(&mut self.wi[a], from);
            rep(&mut self.wj[a], from);
            rep(&mut self.xi[a], from);
        }
        for a in 0..2 {
            rep(&mut self.radius[a], from);
        }
        for a in [
            &mut self.r_star,
            &mut self.m_star,
            &mut self.e_star,
            &mut self.g_star,
            &mut self.damp_n,
            &mut self.damp_t,
            &mut self.friction,
        ] {
            rep(a, from);
        }
    }

    /// Evaluate all lanes and advance their histories by `dt` (see the module docs), with the
    /// widest vector instructions this processor has.
    pub fn evaluate(&mut self, dt: f64, limit_attraction: bool) {
        #[cfg(target_arch = "x86_64")]
        {
            if std::is_x86_feature_detected!("avx512f") {
                // SAFETY: the processor supports AVX-512F.
                return unsafe { self.evaluate_avx512(dt, limit_attraction) };
            }
            if std::is_x86_feature_detected!("avx2") {
                // SAFETY: the processor supports AVX2.
                return unsafe { self.evaluate_avx2(dt, limit_attraction) };
            }
        }
        self.evaluate_lanes(dt, limit_attraction)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    unsafe fn evaluate_avx512(&mut self, dt: f64, limit_attraction: bool) {
        self.evaluate_lanes(dt, limit_attraction)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn evaluate_avx2(&mut self, dt: f64, limit_attraction: bool) {
        self.evaluate_lanes(dt, limit_attraction)
    }

    /// The law on every lane; inlined into each instruction-set variant above. The vector
    /// loop takes the common path of every contact: a sticking contact (or one without
    /// friction) whose history turns little, `eps < 1e-3` (see `rescale_factor`). Lanes off that
    /// path are marked and evaluated again by [`Self::evaluate_lane`]; this keeps three
    /// divisions and two square roots out of the vector loop. Written without closures
    /// (`array::map` would not inline into the vector variants).
    #[inline(always)]
    fn evaluate_lanes(&mut self, dt: f64, limit_attraction: bool) {
        for e in 0..LANES {
            let (dx, dy, dz) = (self.d[0][e], self.d[1][e], self.d[2][e]);
            let dist = (dx * dx + dy * dy + dz * dz).sqrt();
            let overlap = (self.radius[0][e] + self.radius[1][e]) - dist;
            let inv = 1.0 / dist;
            let (n0, n1, n2) = (dx * inv, dy * inv, dz * inv);
            let ri = self.radius[0][e] - 0.5 * overlap;
            let rj = self.radius[1][e] - 0.5 * overlap;
            let a0 = self.wi[0][e] * ri + self.wj[0][e] * rj;
            let a1 = self.wi[1][e] * ri + self.wj[1][e] * rj;
            let a2 = self.wi[2][e] * ri + self.wj[2][e] * rj;
            let rv0 = self.dv[0][e] - (a1 * n2 - a2 * n1);
            let rv1 = self.dv[1][e] - (a2 * n0 - a0 * n2);
            let rv2 = self.dv[2][e] - (a0 * n1 - a1 * n0);

            // Hertz normal force.
            let sqrt_rd = (self.r_star[e] * overlap).sqrt();
            let damp = (sqrt_rd * self.m_star[e]).sqrt();
            let k_n = 4.0 / 3.0 * self.e_star[e] * sqrt_rd;
            let g_n = self.damp_n[e] * damp;
            let v_n = rv0 * n0 + rv1 * n1 + rv2 * n2;
            let mut f_n = k_n * overlap - g_n * v_n;
            if limit_attraction {
                f_n = if f_n < 0.0 { 0.0 } else { f_n };
            }
            let (vt0, vt1, vt2) = (rv0 + -v_n * n0, rv1 + -v_n * n1, rv2 + -v_n * n2);

            // History rotated onto the tangent plane with its length kept, then advanced.
            let (x0, x1, x2) = (self.xi[0][e], self.xi[1][e], self.xi[2][e]);
            let old2 = x0 * x0 + x1 * x1 + x2 * x2;
            let inv_old2 = 1.0 / old2;
            let xn = x0 * n0 + x1 * n1 + x2 * n2;
            let eps = xn * xn * inv_old2;
            let factor = rescale_series(eps);
            let rotate = old2 > 0.0 && xn != 0.0;
            let (x0, x1, x2) = if rotate {
                ((x0 + -xn * n0) * factor, (x1 + -xn * n1) * factor, (x2 + -xn * n2) * factor)
            } else {
                (x0, x1, x2)
            };
            let (x0, x1, x2) = (x0 + dt * vt0, x1 + dt * vt1, x2 + dt * vt2);

            // Mindlin spring and damper; a contact over the Coulomb cap is a rare lane.
            let k_t = 8.0 * self.g_star[e] * sqrt_rd;
            let g_t = self.damp_t[e] * damp;
            let (f0, f1, f2) = (x0 * -k_t - vt0 * g_t, x1 * -k_t - vt1 * g_t, x2 * -k_t - vt2 * g_t);
            let ft2 = f0 * f0 + f1 * f1 + f2 * f2;
            let cap = self.friction[e] * f_n.abs();
            let stick = self.friction[e] > 0.0;
            self.rare[e] = (rotate && eps >= RESCALE_SERIES_MAX) | (stick & (ft2 > cap * cap));
            let (f0, f1, f2, x0, x1, x2) =
                if stick { (f0, f1, f2, x0, x1, x2) } else { (0.0, 0.0, 0.0, 0.0, 0.0, 0.0) };

            let (m0, m1, m2) = (f2 * n1 - f1 * n2, f0 * n2 - f2 * n0, f1 * n0 - f0 * n1);
            self.xi_new[0][e] = x0;
            self.xi_new[1][e] = x1;
            self.xi_new[2][e] = x2;
            self.force[0][e] = f0 + f_n * n0;
            self.force[1][e] = f1 + f_n * n1;
            self.force[2][e] = f2 + f_n * n2;
            self.ti[0][e] = m0 * -ri;
            self.ti[1][e] = m1 * -ri;
            self.ti[2][e] = m2 * -ri;
            self.tj[0][e] = m0 * -rj;
            self.tj[1][e] = m1 * -rj;
            self.tj[2][e] = m2 * -rj;
            self.f_n[e] = f_n;
        }
        for e in 0..LANES {
            if self.rare[e] {
                self.evaluate_lane(e, dt, limit_attraction);
            }
        }
    }

    /// One lane through the scalar law ([`hertz_mindlin`](super::hertz_mindlin)), every branch
    /// taken as it falls.
    #[inline(never)]
    fn evaluate_lane(&mut self, e: usize, dt: f64, limit_attraction: bool) {
        let d = [self.d[0][e], self.d[1][e], self.d[2][e]];
        let dist = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        let overlap = (self.radius[0][e] + self.radius[1][e]) - dist;
        let normal = scale(d, 1.0 / dist);
        let ri = self.radius[0][e] - 0.5 * overlap;
        let rj = self.radius[1][e] - 0.5 * overlap;
        let wi = [self.wi[0][e], self.wi[1][e], self.wi[2][e]];
        let wj = [self.wj[0][e], self.wj[1][e], self.wj[2][e]];
        let dv = [self.dv[0][e], self.dv[1][e], self.dv[2][e]];
        let rel_vel = sub(dv, cross(add(scale(wi, ri), scale(wj, rj)), normal));
        let props = PairProps {
            e_star: self.e_star[e],
            g_star: self.g_star[e],
            friction: self.friction[e],
            damp_n: self.damp_n[e],
            damp_t: self.damp_t[e],
            beta: 0.0,
            rolling_friction: 0.0,
        };
        let geom = ContactGeometry { overlap, normal, rel_vel, r_star: self.r_star[e], m_star: self.m_star[e] };
        let mut xi = [self.xi[0][e], self.xi[1][e], self.xi[2][e]];
        let c = hertz_mindlin(&geom, &props, &mut xi, dt, limit_attraction);
        let nxt = cross(normal, c.tangential);
        for a in 0..3 {
            self.xi_new[a][e] = xi[a];
            self.force[a][e] = c.force[a];
            self.ti[a][e] = nxt[a] * -ri;
            self.tj[a][e] = nxt[a] * -rj;
        }
        self.f_n[e] = c.normal_magnitude;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::Material;
    use crate::vec3::V3;

    /// Every lane gives exactly the scalar law's force, torques and history: sticking and
    /// sliding contacts, fresh and rotated histories, with and without friction.
    #[test]
    fn batch_equals_the_scalar_law_bit_for_bit() {
        let mut rng = crate::rng::SplitMix64::new(7);
        let mut u = |lo: f64, hi: f64| rng.range(lo, hi);
        let mat = |mu: f64| Material {
            name: "m".into(),
            young: 5e6,
            poisson: 0.45,
            restitution: 0.5,
            friction: mu,
            rolling_friction: 0.0,
        };
        let props = [PairProps::combine(&mat(0.5), &mat(0.5)), PairProps::combine(&mat(0.0), &mat(0.0))];
        for limit in [false, true] {
            let mut b = ContactBatch::default();
            let mut cases = Vec::new();
            for e in 0..LANES {
                let (ri, rj) = (u(0.5e-3, 1.5e-3), u(0.5e-3, 1.5e-3));
                let dir = [u(-1.0, 1.0), u(-1.0, 1.0), u(-1.0, 1.0)];
                let len = (dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]).sqrt();
                let dist = (ri + rj) * u(0.97, 0.9999);
                let d = scale(dir, dist / len);
                let dv = [u(-0.5, 0.5), u(-0.5, 0.5), u(-0.5, 0.5)];
                let (wi, wj) = ([u(-50.0, 50.0), 0.0, u(-50.0, 50.0)], [0.0, u(-50.0, 50.0), u(-50.0, 50.0)]);
                // Fresh histories, small and large ones nearly in the tangent plane (the common
                // path, sticking or sliding) and ones at any angle to it (turned exactly).
                let any: V3 = [u(-1.0, 1.0), u(-1.0, 1.0), u(-1.0, 1.0)];
                let nrm = scale(d, 1.0 / dist);
                let along = any[0] * nrm[0] + any[1] * nrm[1] + any[2] * nrm[2];
                let tangent = [0, 1, 2].map(|a| any[a] - (along - 1e-3) * nrm[a]);
                let xi: V3 = match e % 5 {
                    0 => [0.0; 3],
                    1 => scale(tangent, 1e-8),
                    2 => scale(tangent, 1e-4),
                    3 => scale(any, 1e-8),
                    _ => scale(any, 1e-4),
                };
                let (m_star, r_star) = (u(1e-6, 1e-5), ri * rj / (ri + rj));
                let p = props[e % 7 / 6];
                for a in 0..3 {
                    b.d[a][e] = d[a];
                    b.dv[a][e] = dv[a];
                    b.wi[a][e] = wi[a];
                    b.wj[a][e] = wj[a];
                    b.xi[a][e] = xi[a];
                }
                b.radius[0][e] = ri;
                b.radius[1][e] = rj;
                b.r_star[e] = r_star;
                b.m_star[e] = m_star;
                b.e_star[e] = p.e_star;
                b.g_star[e] = p.g_star;
                b.damp_n[e] = p.damp_n;
                b.damp_t[e] = p.damp_t;
                b.friction[e] = p.friction;
                cases.push((d, ri, rj, dv, wi, wj, xi, m_star, r_star, p));
            }
            let dt = 1e-5;
            b.evaluate(dt, limit);
            let rare = b.rare.iter().filter(|&&r| r).count();
            assert!(rare > 0 && rare < LANES, "both paths: {rare} of {LANES} lanes off the common one");
            let mut slid = 0;
            for (e, &(d, ri0, rj0, dv, wi, wj, mut xi, m_star, r_star, p)) in cases.iter().enumerate() {
                let dist = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                let overlap = (ri0 + rj0) - dist;
                let nrm = scale(d, 1.0 / dist);
                let (ri, rj) = (ri0 - 0.5 * overlap, rj0 - 0.5 * overlap);
                let rel_vel = sub(dv, cross(add(scale(wi, ri), scale(wj, rj)), nrm));
                let geom = ContactGeometry { overlap, normal: nrm, rel_vel, r_star, m_star };
                let c = hertz_mindlin(&geom, &p, &mut xi, dt, limit);
                let nxt = cross(nrm, c.tangential);
                let ft2: f64 = c.tangential.iter().map(|v| v * v).sum();
                slid += (ft2.sqrt() >= 0.999999 * p.friction * c.normal_magnitude.abs() && p.friction > 0.0) as usize;
                for a in 0..3 {
                    assert_eq!(b.force[a][e].to_bits(), c.force[a].to_bits(), "lane {e} force {a}");
                    assert_eq!(b.xi_new[a][e].to_bits(), xi[a].to_bits(), "lane {e} history {a}");
                    assert_eq!(b.ti[a][e].to_bits(), (nxt[a] * -ri).to_bits(), "lane {e} torque i {a}");
                    assert_eq!(b.tj[a][e].to_bits(), (nxt[a] * -rj).to_bits(), "lane {e} torque j {a}");
                }
                assert_eq!(b.f_n[e].to_bits(), c.normal_magnitude.to_bits(), "lane {e} normal force");
            }
            assert!(slid > 0 && slid < LANES, "both regimes: {slid} of {LANES} lanes slide");
        }
    }
}
