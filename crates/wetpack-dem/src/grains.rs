//! The grains, stored as a struct of arrays.

use crate::vec3::V3;
use crate::DemError;
use std::f64::consts::PI;

/// Grain geometry, the same for every grain of a set.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Shape {
    /// Spheres, free in 3D.
    Sphere,
    /// Vertical cylinders of the given length (the Hele-Shaw gap) along z, moving in the x-y
    /// plane and spinning about z.
    Disk {
        /// Cylinder length along z, m.
        length: f64,
    },
}

impl Shape {
    /// Mass of a grain of radius `r` and density `rho`: 4/3 pi r^3 rho or pi r^2 L rho.
    pub fn mass(&self, r: f64, rho: f64) -> f64 {
        match *self {
            Shape::Sphere => 4.0 / 3.0 * PI * r * r * r * rho,
            Shape::Disk { length } => PI * r * r * length * rho,
        }
    }
    /// Moment of inertia about the spin axis: 2/5 m r^2 (sphere) or 1/2 m r^2 (disk about z).
    pub fn inertia(&self, r: f64, m: f64) -> f64 {
        match self {
            Shape::Sphere => 0.4 * m * r * r,
            Shape::Disk { .. } => 0.5 * m * r * r,
        }
    }
    /// True for planar (disk) grains.
    pub fn is_planar(&self) -> bool {
        matches!(self, Shape::Disk { .. })
    }
}

/// All grains of a run, one entry per grain in each array.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Grains {
    /// Geometry of every grain.
    pub shape: Shape,
    /// Centre, m.
    pub pos: Vec<V3>,
    /// Velocity, m/s.
    pub vel: Vec<V3>,
    /// Angular velocity, rad/s.
    pub omega: Vec<V3>,
    /// Radius, m.
    pub radius: Vec<f64>,
    /// Density, kg/m3.
    pub density: Vec<f64>,
    /// Mass, kg.
    pub mass: Vec<f64>,
    /// Moment of inertia, kg m2.
    pub inertia: Vec<f64>,
    /// Material index into the system's material list.
    pub material: Vec<usize>,
    /// Grains that never move.
    pub fixed: Vec<bool>,
    /// Total force of the last force evaluation (contacts + external + gravity), N.
    pub force: Vec<V3>,
    /// Total torque of the last force evaluation, N m.
    pub torque: Vec<V3>,
    /// External force held over DEM sub-steps (set by the fluid coupling), N.
    pub ext_force: Vec<V3>,
    /// External torque held over DEM sub-steps, N m.
    pub ext_torque: Vec<V3>,
    /// Momentum (linear, then angular about the centre) of the fluid that the grain covers at
    /// the last coupled step, kg m/s and kg m2/s; the fluid coupling differentiates it in time.
    pub fluid_momentum: Vec<[f64; 6]>,
    /// Contact angle of the fluids on each grain's surface, radians through phase 1 (pi/2 as
    /// pushed); the DEM itself never reads it.
    pub contact_angle: Vec<f64>,
    /// Contact force alone (grain-grain and grain-wall) of the last evaluation, N.
    pub contact_force: Vec<V3>,
    /// Sum of the normal contact force magnitudes on the grain, N.
    pub normal_force_sum: Vec<f64>,
    /// Position at the start of the run, for the dislocation diagnostic, m.
    pub start_pos: Vec<V3>,
    /// Index the grain had when it was added; grains are reordered in memory for locality.
    pub id: Vec<usize>,
}

impl Grains {
    /// An empty set of the given shape.
    pub fn new(shape: Shape) -> Self {
        Grains {
            shape,
            pos: vec![],
            vel: vec![],
            omega: vec![],
            radius: vec![],
            density: vec![],
            mass: vec![],
            inertia: vec![],
            material: vec![],
            fixed: vec![],
            force: vec![],
            torque: vec![],
            ext_force: vec![],
            ext_torque: vec![],
            fluid_momentum: vec![],
            contact_angle: vec![],
            contact_force: vec![],
            normal_force_sum: vec![],
            start_pos: vec![],
            id: vec![],
        }
    }

    /// Number of grains.
    pub fn len(&self) -> usize {
        self.pos.len()
    }

    /// True when there are no grains.
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }

    /// Add one grain at rest; mass and inertia follow from shape, radius and density.
    pub fn push(&mut self, pos: V3, radius: f64, density: f64, material: usize) -> Result<usize, DemError> {
        let index = self.len();
        if !(radius.is_finite() && radius > 0.0) {
            return Err(DemError::BadGrain { index, what: format!("radius {radius} must be > 0") });
        }
        if !(density.is_finite() && density > 0.0) {
            return Err(DemError::BadGrain { index, what: format!("density {density} must be > 0") });
        }
        if pos.iter().any(|x| !x.is_finite()) {
            return Err(DemError::BadGrain { index, what: format!("position {pos:?} is not finite") });
        }
        let m = self.shape.mass(radius, density);
        self.pos.push(pos);
        self.vel.push([0.0; 3]);
        self.omega.push([0.0; 3]);
        self.radius.push(radius);
        self.density.push(density);
        self.mass.push(m);
        self.inertia.push(self.shape.inertia(radius, m));
        self.material.push(material);
        self.fixed.push(false);
        self.force.push([0.0; 3]);
        self.torque.push([0.0; 3]);
        self.ext_force.push([0.0; 3]);
        self.ext_torque.push([0.0; 3]);
        self.fluid_momentum.push([0.0; 6]);
        self.contact_angle.push(std::f64::consts::FRAC_PI_2);
        self.contact_force.push([0.0; 3]);
        self.normal_force_sum.push(0.0);
        self.start_pos.push(pos);
        self.id.push(index);
        Ok(index)
    }

    /// Reorder the grains: the grain now at `k` is the one that was at `order[k]`.
    pub fn permute(&mut self, order: &[u32]) {
        fn apply<T: Copy>(v: &mut Vec<T>, order: &[u32]) {
            let old = std::mem::take(v);
            v.extend(order.iter().map(|&o| old[o as usize]));
        }
        assert_eq!(order.len(), self.len());
        apply(&mut self.pos, order);
        apply(&mut self.vel, order);
        apply(&mut self.omega, order);
        apply(&mut self.radius, order);
        apply(&mut self.density, order);
        apply(&mut self.mass, order);
        apply(&mut self.inertia, order);
        apply(&mut self.material, order);
        apply(&mut self.fixed, order);
        apply(&mut self.force, order);
        apply(&mut self.torque, order);
        apply(&mut self.ext_force, order);
        apply(&mut self.ext_torque, order);
        apply(&mut self.fluid_momentum, order);
        apply(&mut self.contact_angle, order);
        apply(&mut self.contact_force, order);
        apply(&mut self.normal_force_sum, order);
        apply(&mut self.start_pos, order);
        apply(&mut self.id, order);
    }

    /// Largest radius (0 when empty).
    pub fn max_radius(&self) -> f64 {
        self.radius.iter().cloned().fold(0.0, f64::max)
    }

    /// Total kinetic energy, translational plus rotational, J.
    pub fn kinetic_energy(&self) -> f64 {
        (0..self.len())
            .map(|i| {
                let v = self.vel[i];
                let w = self.omega[i];
                0.5 * self.mass[i] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
                    + 0.5 * self.inertia[i] * (w[0] * w[0] + w[1] * w[1] + w[2] * w[2])
            })
            .sum()
    }

    /// Total linear momentum, kg m/s.
    pub fn momentum(&self) -> V3 {
        let mut p = [0.0; 3];
        for i in 0..self.len() {
            for a in 0..3 {
                p[a] += self.mass[i] * self.vel[i][a];
            }
        }
        p
    }
}
