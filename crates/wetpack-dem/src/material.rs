//! Grain and wall materials, and the rule that combines two of them into pair properties.
//!
//! ```text
//! E*  = 1 / [(1 - nu_i^2)/E_i + (1 - nu_j^2)/E_j]
//! G*  = 1 / [(2 - nu_i)/G_i + (2 - nu_j)/G_j],   G = E / (2 (1 + nu))
//! beta = ln e / sqrt(ln^2 e + pi^2)
//! ```
//! The pair restitution and friction are the smaller of the two materials' values (the
//! conservative choice when two unlike materials meet); equal materials give their own values.

use crate::DemError;

/// Elastic and frictional properties of a grain or wall material.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Material {
    /// Name, for messages.
    pub name: String,
    /// Young's modulus E, Pa.
    pub young: f64,
    /// Poisson ratio nu.
    pub poisson: f64,
    /// Normal restitution coefficient e, in (0, 1].
    pub restitution: f64,
    /// Coulomb sliding friction coefficient mu >= 0.
    pub friction: f64,
    /// Rolling resistance coefficient mu_r >= 0 (constant directional torque model).
    pub rolling_friction: f64,
}

impl Material {
    /// Check the ranges: E > 0, -1 < nu < 0.5, 0 < e <= 1, mu >= 0, mu_r >= 0.
    pub fn validate(&self) -> Result<(), DemError> {
        let bad = |key, value, allowed| Err(DemError::BadMaterial { name: self.name.clone(), key, value, allowed });
        if !(self.young.is_finite() && self.young > 0.0) {
            return bad("young", self.young, "it must be > 0 (Pa)");
        }
        if !(self.poisson > -1.0 && self.poisson < 0.5) {
            return bad("poisson", self.poisson, "it must lie in (-1, 0.5)");
        }
        if !(self.restitution > 0.0 && self.restitution <= 1.0) {
            return bad("restitution", self.restitution, "it must lie in (0, 1]");
        }
        if !(self.friction.is_finite() && self.friction >= 0.0) {
            return bad("friction", self.friction, "it must be >= 0");
        }
        if !(self.rolling_friction.is_finite() && self.rolling_friction >= 0.0) {
            return bad("rolling_friction", self.rolling_friction, "it must be >= 0");
        }
        Ok(())
    }

    /// Shear modulus G = E / (2 (1 + nu)).
    pub fn shear_modulus(&self) -> f64 {
        self.young / (2.0 * (1.0 + self.poisson))
    }
}

/// Properties of a contact between two materials that do not depend on the grains' sizes.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PairProps {
    /// Effective Young's modulus E*, Pa.
    pub e_star: f64,
    /// Effective shear modulus G*, Pa.
    pub g_star: f64,
    /// Damping ratio beta = ln e / sqrt(ln^2 e + pi^2) (<= 0).
    pub beta: f64,
    /// Sliding friction mu.
    pub friction: f64,
    /// Rolling friction mu_r.
    pub rolling_friction: f64,
    /// Normal damping factor -2 sqrt(5/6) beta sqrt(2 E*): g_n = damp_n sqrt(sqrt(R* d) m*).
    pub damp_n: f64,
    /// Tangential damping factor -2 sqrt(5/6) beta sqrt(8 G*): g_t = damp_t sqrt(sqrt(R* d) m*).
    pub damp_t: f64,
}

impl PairProps {
    /// Combine two materials.
    pub fn combine(a: &Material, b: &Material) -> Self {
        let e_star = 1.0 / ((1.0 - a.poisson * a.poisson) / a.young + (1.0 - b.poisson * b.poisson) / b.young);
        let g_star = 1.0 / ((2.0 - a.poisson) / a.shear_modulus() + (2.0 - b.poisson) / b.shear_modulus());
        let e = a.restitution.min(b.restitution);
        let ln_e = e.ln();
        let beta = ln_e / (ln_e * ln_e + std::f64::consts::PI * std::f64::consts::PI).sqrt();
        let c = -2.0 * (5.0f64 / 6.0).sqrt() * beta;
        PairProps {
            e_star,
            g_star,
            beta,
            damp_n: c * (2.0 * e_star).sqrt(),
            damp_t: c * (8.0 * g_star).sqrt(),
            friction: a.friction.min(b.friction),
            rolling_friction: a.rolling_friction.min(b.rolling_friction),
        }
    }
}

/// Table of pair properties for every pair of `n` materials, row-major.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct PairTable {
    n: usize,
    props: Vec<PairProps>,
}

impl PairTable {
    /// Build from a material list.
    pub fn new(materials: &[Material]) -> Self {
        let n = materials.len();
        let mut props = Vec::with_capacity(n * n);
        for a in materials {
            for b in materials {
                props.push(PairProps::combine(a, b));
            }
        }
        PairTable { n, props }
    }
    /// Properties of materials `a` and `b`.
    #[inline(always)]
    pub fn get(&self, a: usize, b: usize) -> &PairProps {
        &self.props[a * self.n + b]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn glass() -> Material {
        Material {
            name: "glass".into(),
            young: 4.8e10,
            poisson: 0.2,
            restitution: 0.5,
            friction: 0.3,
            rolling_friction: 0.0,
        }
    }

    #[test]
    fn equal_materials_mix_to_half_modulus() {
        let p = PairProps::combine(&glass(), &glass());
        assert!((p.e_star - 4.8e10 / (2.0 * 0.96)).abs() / p.e_star < 1e-14);
        let g = 4.8e10 / 2.4;
        assert!((p.g_star - g / (2.0 * 1.8)).abs() / p.g_star < 1e-14);
        assert!((p.beta - 0.5f64.ln() / (0.5f64.ln().powi(2) + std::f64::consts::PI.powi(2)).sqrt()).abs() < 1e-15);
    }

    #[test]
    fn bad_values_name_the_key() {
        let mut m = glass();
        m.poisson = 0.7;
        let err = m.validate().unwrap_err().to_string();
        assert!(err.contains("poisson") && err.contains("0.7"), "{err}");
    }
}
