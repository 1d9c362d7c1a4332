//! Force and torque of the fluid on each grain (docs/method.md, "Forces on grains").
//!
//! The grain region holds fictitious fluid that the solver advances like the rest. Its
//! momentum `P_i = sum_f f_i rho_f V u_f` changes by the traction of the fluid around it, its
//! weight and the forcing, so the traction, which is the force on the real grain, is
//!
//! ```text
//! F_i = -sum_f s_if rho_f V (u~_f - u_f) / dt + (P_i^(n+1) - P_i^n) / dt - sum_c f_ic rho_c V g,
//! T_i = -sum_f s_if r_f x e_f rho_f V (u~_f - u_f) / dt + (L_i^(n+1) - L_i^n) / dt,
//! ```
//! with `s_if = f_if / lambda_f` the grain's share of a face that several grains cover,
//! `r_f = x_f - X_i` and `L_i` the angular momentum of the covered fluid about the centre.
//! The first term returns to the grains exactly the momentum the forcing took from the fluid;
//! the second is the covered fluid's own inertia, evaluated from the Eulerian field as
//! Breugem (2012) does, which keeps grains as light as the fluid stable; the third is the
//! weight of the displaced fluid, so that buoyancy is counted once (DEM adds m g). Pressure,
//! viscous stress and surface tension all reach the grain through the forcing term. Disks
//! keep the in-plane force and the torque about z: across the gap the plates hold them.

use crate::cover::{entry_position, Cover, CELL};
use rayon::prelude::*;
use wetpack_dem::vec3::{cross, V3};
use wetpack_dem::Grains;
use wetpack_fluid::projection::face_density;
use wetpack_fluid::FlowDomain;

/// What the fluid does to every grain in one step.
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
pub struct GrainLoads {
    /// Force, N.
    pub force: Vec<V3>,
    /// Torque about the centre, N m.
    pub torque: Vec<V3>,
    /// The forcing term alone (first term of the module doc), N.
    pub forcing: Vec<V3>,
    /// The pressure's share of the load, `-sum_f s_if V (dp/dx_a)_f e_a` over the grain's
    /// faces, N: what contacts must carry to hold the grain against the flow.
    #[serde(default)]
    pub pressure: Vec<V3>,
    /// Scratch: the covered momentum of this step before it goes to the grains.
    momentum: Vec<[f64; 6]>,
}

/// Momentum (linear, angular) of the fluid covered by each grain, into `out`.
pub fn covered_momentum(
    dom: &FlowDomain,
    rho: &[f64],
    u: &[Vec<f64>; 3],
    cover: &Cover,
    grains: &Grains,
    out: &mut [[f64; 6]],
) {
    let b = &dom.block;
    let v = dom.cell_volume();
    out.par_iter_mut().enumerate().for_each(|(g, m)| {
        *m = [0.0; 6];
        let c = grains.pos[g];
        for e in cover.per_grain[g].iter().filter(|e| (e.slot as usize) < CELL) {
            let (a, idx) = (e.slot as usize, e.idx as usize);
            let x = entry_position(b, e);
            let mut p = [0.0; 3];
            p[a] = e.frac as f64 * face_density(dom, rho, a, idx) * v * u[a][idx];
            let l = cross([x[0] - c[0], x[1] - c[1], x[2] - c[2]], p);
            for k in 0..3 {
                m[k] += p[k];
                m[3 + k] += l[k];
            }
        }
    });
}

/// The loads of the module doc into `loads`, given the covered momentum of the last step in
/// `grains.fluid_momentum`, which is then replaced by this step's.
pub fn grain_loads(
    dom: &FlowDomain,
    rho: &[f64],
    u: &[Vec<f64>; 3],
    p: &[f64],
    gravity: [f64; 3],
    cover: &Cover,
    grains: &mut Grains,
    dt: f64,
    loads: &mut GrainLoads,
) {
    let n = grains.len();
    loads.force.resize(n, [0.0; 3]);
    loads.torque.resize(n, [0.0; 3]);
    loads.forcing.resize(n, [0.0; 3]);
    loads.pressure.resize(n, [0.0; 3]);
    let b = &dom.block;
    let (v, h, s) = (dom.cell_volume(), b.h, b.stride());
    let GrainLoads { force, torque, forcing, pressure, momentum } = loads;
    momentum.resize(n, [0.0; 6]);
    covered_momentum(dom, rho, u, cover, grains, momentum);
    grains.fluid_momentum.resize(n, [0.0; 6]);
    let (pos, before, after) = (&grains.pos, &grains.fluid_momentum, &*momentum);
    let planar = grains.shape.is_planar();
    let out = force.par_iter_mut().zip(torque.par_iter_mut()).zip(forcing.par_iter_mut()).zip(pressure.par_iter_mut());
    out.enumerate().for_each(|(g, (((f, t), fb), fp))| {
        let c = pos[g];
        let (mut force, mut torque, mut mass, mut push) = ([0.0; 3], [0.0; 3], 0.0, [0.0; 3]);
        for e in &cover.per_grain[g] {
            let (slot, idx) = (e.slot as usize, e.idx as usize);
            if slot == CELL {
                mass += e.frac as f64 * rho[idx] * v;
                continue;
            }
            let rec = cover.record(slot, idx).expect("a listed place has a record");
            push[slot] -= (e.frac as f64 / rec.lambda) * v * (p[idx] - p[idx - s[slot]]) / h;
            let mut dp = [0.0; 3];
            dp[slot] =
                -(e.frac as f64 / rec.lambda) * face_density(dom, rho, slot, idx) * v * (rec.forced + rec.inertial)
                    / dt;
            let x = entry_position(b, e);
            let l = cross([x[0] - c[0], x[1] - c[1], x[2] - c[2]], dp);
            for k in 0..3 {
                force[k] += dp[k];
                torque[k] += l[k];
            }
        }
        *fb = force;
        let (p0, p1) = (before[g], after[g]);
        for k in 0..3 {
            force[k] += (p1[k] - p0[k]) / dt - mass * gravity[k];
            torque[k] += (p1[3 + k] - p0[3 + k]) / dt;
        }
        if planar {
            // Disks move in the plane: the plates take the load across the gap.
            force[2] = 0.0;
            torque[0] = 0.0;
            torque[1] = 0.0;
            push[2] = 0.0;
        }
        *fp = push;
        *f = force;
        *t = torque;
    });
    std::mem::swap(&mut grains.fluid_momentum, momentum);
}
