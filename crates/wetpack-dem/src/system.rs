//! The grain system and its velocity-Verlet time step.
//!
//! ```text
//! v(t + dt/2) = v(t) + dt/2 F(t)/m,      x(t + dt) = x(t) + dt v(t + dt/2)
//! F(t + dt)   = F(x(t + dt), v(t + dt/2)),  v(t + dt) = v(t + dt/2) + dt/2 F(t + dt)/m
//! ```
//! and likewise for the spin with the torque and the moment of inertia. Velocity-dependent
//! contact forces (damping, friction) use the half-step velocities, as LIGGGHTS does. The
//! external force and torque (the fluid's, set by the coupling) are held constant over the step.

use crate::contact::{hertz_mindlin, ContactBatch, ContactGeometry, ContactOptions, LANES};
use crate::grains::Grains;
use crate::material::{Material, PairProps, PairTable};
use crate::neighbour::NeighbourList;
use crate::plate::{resist, PlateFriction};
use crate::vec3::{add, axpy, cross, dot, norm, scale, sub, V3};
use crate::walls::Wall;
use crate::DemError;
use rayon::prelude::*;

/// Knobs of the grain time step.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DemParams {
    /// Gravitational acceleration, m/s2.
    pub gravity: V3,
    /// Verlet skin as a fraction of the smallest grain diameter (default 0.2).
    pub skin_fraction: f64,
    /// Contact law switches.
    pub contact: ContactOptions,
    /// Reorder large systems in memory by position for cache locality (default true).
    pub reorder: bool,
    /// The plates' Coulomb friction on disks ([`crate::plate`]); None: the disks slide freely.
    #[serde(default)]
    pub plate_friction: Option<PlateFriction>,
}

impl Default for DemParams {
    fn default() -> Self {
        DemParams {
            gravity: [0.0; 3],
            skin_fraction: 0.2,
            contact: ContactOptions::default(),
            reorder: true,
            plate_friction: None,
        }
    }
}

/// Raw pointer to the pair histories, shared by the chunk tasks (each writes its own pairs).
#[derive(Clone, Copy)]
struct HistoryPtr(*mut V3);
unsafe impl Send for HistoryPtr {}
unsafe impl Sync for HistoryPtr {}

/// One grain's pair sums in a chunk buffer: force, torque, normal-force sum (and a pad), one
/// cache line.
#[derive(Debug, Clone, Copy, serde::Serialize, serde::Deserialize)]
#[repr(C, align(64))]
struct Acc([f64; 8]);

/// Grains, walls and materials, advanced together in time.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct DemSystem {
    /// The grains.
    pub grains: Grains,
    /// The walls (static; after editing them call [`DemSystem::invalidate_forces`]).
    pub walls: Vec<Wall>,
    /// Materials; grains and walls refer to them by index.
    pub materials: Vec<Material>,
    /// Time-step parameters.
    pub params: DemParams,
    /// Neighbour list with pair histories.
    pub neighbours: NeighbourList,
    /// Simulated time, s.
    pub time: f64,
    /// Steps taken.
    pub steps: u64,
    table: PairTable,
    wall_history: Vec<V3>,
    /// The wall count `wall_history` is laid out for (`walls.len().max(1)` slots per grain).
    history_walls: usize,
    /// Per-chunk accumulators: force, torque, normal-force sum of every grain.
    acc: Vec<Acc>,
    /// Owner ranges of the chunks.
    bounds: Vec<usize>,
    /// Per grain, a bit for every wall within one skin at the last list build.
    near_walls: Vec<u64>,
    /// Number of walls when `near_walls` was computed (None: must be recomputed).
    marked_walls: Option<usize>,
    forces_valid: bool,
    order: Vec<u32>,
    /// Per chunk, the pairs in contact this step (scratch, reused).
    touching: Vec<Vec<u32>>,
    /// Per chunk, the grains its pair sums cover (`lo..hi`).
    ranges: Vec<(usize, usize)>,
    /// Per chunk, the batch the contact law is evaluated on (scratch).
    batches: Vec<Box<ContactBatch>>,
    /// Per listed pair, the effective mass m* and radius R* (they change only with the list).
    pair_mr: Vec<[f64; 2]>,
    /// Per listed pair, the squared contact distance (r_i + r_j)^2.
    pair_reach2: Vec<f64>,
    /// The pair properties when every grain has the same material.
    uniform_props: Option<PairProps>,
    /// Whether `pair_mr`, `uniform_props` and the inverses below match the list and the grains.
    pair_consts_valid: bool,
    /// Per grain 1/m, 1/I and the plates' largest decelerations (m/s2, rad/s2; zero without
    /// plate friction); unused for fixed grains, which are held at rest.
    inv_mass: Vec<[f64; 4]>,
}

/// What a half kick of `h` does to one free grain: `h/m`, `h/I` and the plates' friction
/// capacities `h mu_p N / m`, `h 2/3 mu_p N R / I` ([`crate::plate`]).
#[derive(Clone, Copy)]
struct Kick([f64; 4]);

impl Kick {
    /// The kick of `h` for the grain constants `c` (1/m, 1/I, plate decelerations).
    #[inline(always)]
    fn of(h: f64, c: [f64; 4]) -> Self {
        Kick(c.map(|x| h * x))
    }
    /// `v += (h/m) F`, `w += (h/I) T` (in the plane for disks), then the plates' friction.
    #[inline(always)]
    fn apply(self, v: &mut V3, w: &mut V3, (f, t): (V3, V3), planar: bool) {
        let [h_m, h_i, dv, dw] = self.0;
        *v = axpy(*v, h_m, f);
        *w = axpy(*w, h_i, t);
        if planar {
            v[2] = 0.0;
            w[0] = 0.0;
            w[1] = 0.0;
            if dv > 0.0 || dw > 0.0 {
                resist(v, w, dv, dw);
            }
        }
    }
}

/// Half kick ([`Kick::apply`]) and drift `x += dt v` of one grain; `free` is None for a fixed
/// grain, which is held at rest.
#[inline(always)]
fn kick_drift_one((x, v, w): (&mut V3, &mut V3, &mut V3), load: (V3, V3), free: Option<Kick>, dt: f64, planar: bool) {
    let Some(kick) = free else {
        *v = [0.0; 3];
        *w = [0.0; 3];
        return;
    };
    kick.apply(v, w, load, planar);
    *x = axpy(*x, dt, *v);
}

/// `v[i]` without a bounds check.
///
/// # Safety
/// `i < v.len()`. The neighbour list holds only indices of the grains it was built for, and it
/// is rebuilt whenever the grain count changes (`NeighbourList::needs_rebuild`), so every
/// listed owner and partner is a valid grain index when forces are evaluated.
#[inline(always)]
unsafe fn grain<T: Copy>(v: &[T], i: usize) -> T {
    debug_assert!(i < v.len());
    unsafe { *v.get_unchecked(i) }
}

/// Grains are reordered in memory only in systems at least this large.
const SORT_MIN_GRAINS: usize = 1024;
/// Chunks the pair loop of a large system is split into (one task each).
const PAIR_CHUNKS: usize = 8;
/// Reorder the grains at every this many neighbour-list builds.
const SORT_EVERY_BUILDS: usize = 20;

impl DemSystem {
    /// Assemble a system; checks the materials and that every index refers to one.
    pub fn new(
        grains: Grains,
        walls: Vec<Wall>,
        materials: Vec<Material>,
        params: DemParams,
    ) -> Result<Self, DemError> {
        for m in &materials {
            m.validate()?;
        }
        let nm = materials.len();
        if let Some(i) = grains.material.iter().position(|&m| m >= nm) {
            return Err(DemError::BadGrain {
                index: i,
                what: format!("material index {} but only {nm} materials", grains.material[i]),
            });
        }
        if let Some(w) = walls.iter().find(|w| w.material() >= nm) {
            return Err(DemError::Pack(format!("wall {w:?} refers to a missing material")));
        }
        let d_min = grains.radius.iter().cloned().fold(f64::MAX, f64::min) * 2.0;
        let skin = if grains.is_empty() { 0.0 } else { params.skin_fraction * d_min };
        let table = PairTable::new(&materials);
        let nw = walls.len();
        let n = grains.len();
        Ok(DemSystem {
            grains,
            walls,
            materials,
            params,
            neighbours: NeighbourList::new(skin),
            time: 0.0,
            steps: 0,
            table,
            wall_history: vec![[0.0; 3]; n * nw.max(1)],
            history_walls: nw.max(1),
            acc: Vec::new(),
            bounds: Vec::new(),
            near_walls: Vec::new(),
            marked_walls: None,
            forces_valid: false,
            order: Vec::new(),
            touching: Vec::new(),
            batches: Vec::new(),
            ranges: Vec::new(),
            pair_mr: Vec::new(),
            pair_reach2: Vec::new(),
            uniform_props: None,
            pair_consts_valid: false,
            inv_mass: Vec::new(),
        })
    }

    /// Advance all free grains by `dt` with one velocity-Verlet step.
    pub fn step(&mut self, dt: f64) {
        self.advance(dt, 1);
    }

    /// Take `steps` velocity-Verlet steps of `dt`. Within the run, each step's closing half
    /// kick, the next step's opening half kick and its drift share one pass over the grains
    /// (the same operations in the same order as separate steps, so the same numbers).
    pub fn advance(&mut self, dt: f64, steps: usize) {
        if steps == 0 {
            return;
        }
        let g = &self.grains;
        let loads = g.ext_force.iter().chain(&g.ext_torque).any(|f| f.iter().any(|&v| v != 0.0));
        if !self.forces_valid {
            self.update_neighbours();
            self.compute_forces(0.0, 0.0, None, loads);
        }
        let mut moved2 = self.kick_drift(0.5 * dt, dt);
        for s in 1..=steps {
            self.update_neighbours_after(moved2);
            let next = (s < steps).then_some(dt);
            moved2 = self.compute_forces(dt, 0.5 * dt, next, loads);
            self.time += dt;
            self.steps += 1;
        }
    }

    /// Mark forces stale (after positions, velocities, external forces or walls were changed
    /// by hand), and the cached per-pair and per-grain constants too (after masses, radii,
    /// materials or fixed flags were changed, or grains added).
    pub fn invalidate_forces(&mut self) {
        self.forces_valid = false;
        self.marked_walls = None;
        self.pair_consts_valid = false;
    }

    /// Hold new external loads over the next steps (the fluid's force and torque on each grain,
    /// current order): `ext_force` and `ext_torque` become `force` and `torque`. A valid last
    /// force evaluation keeps its contact part and takes the new loads, so the next step opens
    /// with them, as a fresh evaluation would, without another pass over the pairs.
    pub fn set_external_loads(&mut self, force: &[V3], torque: &[V3]) {
        let g = &mut self.grains;
        assert_eq!(force.len(), g.len());
        assert_eq!(torque.len(), g.len());
        let planar = g.shape.is_planar();
        for i in 0..g.len() {
            let (mut df, mut dt) = (sub(force[i], g.ext_force[i]), sub(torque[i], g.ext_torque[i]));
            if planar {
                df[2] = 0.0;
                dt[0] = 0.0;
                dt[1] = 0.0;
            }
            g.force[i] = add(g.force[i], df);
            g.torque[i] = add(g.torque[i], dt);
            g.ext_force[i] = force[i];
            g.ext_torque[i] = torque[i];
        }
    }

    /// Evaluate forces at the current state without advancing histories (for diagnostics).
    pub fn refresh_forces(&mut self) {
        self.update_neighbours();
        self.compute_forces(0.0, 0.0, None, true);
    }

    fn update_neighbours(&mut self) {
        let rebuild = self.neighbours.needs_rebuild(&self.grains.pos);
        self.rebuild_if(rebuild);
    }

    /// As [`Self::update_neighbours`], with the largest squared displacement since the last
    /// build already known from the drift.
    fn update_neighbours_after(&mut self, moved2: f64) {
        let rebuild = self.neighbours.needs_rebuild_after(self.grains.len(), moved2);
        self.rebuild_if(rebuild);
    }

    fn rebuild_if(&mut self, rebuild: bool) {
        if rebuild {
            if self.params.reorder
                && self.grains.len() >= SORT_MIN_GRAINS
                && self.neighbours.builds().is_multiple_of(SORT_EVERY_BUILDS)
            {
                self.sort_grains();
            }
            self.neighbours.build(&self.grains.pos, &self.grains.radius);
            self.mark_near_walls();
            self.pair_consts();
        } else if !self.pair_consts_valid {
            self.pair_consts();
        }
        if self.marked_walls != Some(self.walls.len()) || self.near_walls.len() != self.grains.len() {
            self.mark_near_walls();
        }
    }

    /// Size the grain-wall histories for the current grains and walls: grains added after
    /// construction start without history; a changed wall count clears every history (the
    /// slots no longer name the same walls).
    fn fit_wall_history(&mut self) {
        let (n, nw) = (self.grains.len(), self.walls.len().max(1));
        if nw != self.history_walls {
            self.wall_history.clear();
            self.history_walls = nw;
        }
        self.wall_history.resize(n * nw, [0.0; 3]);
    }

    /// The per-pair effective mass, radius and squared contact distance, the uniform pair
    /// properties and the per-grain inverses, for the current
    /// list. A fixed grain counts as infinitely heavy: m* is then the free grain's mass (the
    /// first grain's when both are fixed).
    fn pair_consts(&mut self) {
        let g = &self.grains;
        let nl = &self.neighbours;
        self.pair_mr.clear();
        self.pair_reach2.clear();
        for (&i, &j) in nl.owner().iter().zip(nl.partner()) {
            let (i, j) = (i as usize, j as usize);
            let (ri, rj) = (g.radius[i], g.radius[j]);
            let sum_r = ri + rj;
            let (mi, mj) = (g.mass[i], g.mass[j]);
            // One division for both effective quantities.
            self.pair_mr.push(match (g.fixed[i], g.fixed[j]) {
                (false, false) => {
                    let inv = 1.0 / ((mi + mj) * sum_r);
                    [mi * mj * sum_r * inv, ri * rj * (mi + mj) * inv]
                }
                (true, false) => [mj, ri * rj / sum_r],
                (false, true) | (true, true) => [mi, ri * rj / sum_r],
            });
            self.pair_reach2.push(sum_r * sum_r);
        }
        let first = g.material.first().copied();
        self.uniform_props = first.filter(|&m| g.material.iter().all(|&x| x == m)).map(|m| *self.table.get(m, m));
        self.grain_consts();
        self.pair_consts_valid = true;
    }

    /// Per grain 1/m, 1/I (so the kicks multiply instead of divide) and the plates' friction
    /// decelerations of disks.
    fn grain_consts(&mut self) {
        let g = &self.grains;
        let plate = self.params.plate_friction.filter(|_| g.shape.is_planar());
        let g_z = self.params.gravity[2];
        self.inv_mass.clear();
        self.inv_mass.extend((0..g.len()).map(|i| {
            let [a_v, a_w] = plate.map_or([0.0; 2], |p| p.capacity(g.density[i], g.radius[i], g_z));
            [1.0 / g.mass[i], 1.0 / g.inertia[i], a_v, a_w]
        }));
    }

    /// Flag, per grain, the walls within one skin of it. Until the next list build no grain
    /// moves more than half a skin, so an unflagged wall cannot be touched and is skipped.
    fn mark_near_walls(&mut self) {
        self.marked_walls = Some(self.walls.len());
        let skin = self.neighbours.skin();
        let walls = &self.walls;
        let g = &self.grains;
        if walls.len() > 64 {
            self.near_walls.clear();
            self.near_walls.resize(g.len(), u64::MAX);
            return;
        }
        self.near_walls.resize(g.len(), 0);
        self.near_walls.par_iter_mut().enumerate().for_each(|(i, m)| {
            *m = 0;
            for (k, w) in walls.iter().enumerate() {
                if w.contact(g.pos[i], g.radius[i] + skin).is_some() {
                    *m |= 1 << k;
                }
            }
        });
    }

    /// Reorder the grains in memory by neighbour-search cell, so that contact partners sit close
    /// together (fewer cache misses); histories follow their pairs and grains keep their `id`.
    fn sort_grains(&mut self) {
        let mut order = std::mem::take(&mut self.order);
        self.neighbours.spatial_order(&self.grains.pos, &self.grains.radius, &mut order);
        self.grains.permute(&order);
        let mut inv = vec![0u32; order.len()];
        for (k, &o) in order.iter().enumerate() {
            inv[o as usize] = k as u32;
        }
        self.neighbours.renumber(&inv);
        self.fit_wall_history();
        let nw = self.walls.len().max(1);
        let old = std::mem::take(&mut self.wall_history);
        self.wall_history
            .extend(order.iter().flat_map(|&o| old[o as usize * nw..(o as usize + 1) * nw].iter().copied()));
        self.order = order;
    }

    /// Half kick `v += h F/m` then drift `x += dt v`, one pass over the grains; returns the
    /// largest squared displacement from the neighbour list's reference positions.
    fn kick_drift(&mut self, h: f64, dt: f64) -> f64 {
        if self.inv_mass.len() != self.grains.len() {
            self.grain_consts();
        }
        let inv_mass = &self.inv_mass;
        let g = &mut self.grains;
        let planar = g.shape.is_planar();
        let (force, torque, fixed) = (&g.force, &g.torque, &g.fixed);
        let refs = self.neighbours.reference_positions();
        let have_refs = refs.len() == fixed.len();
        g.pos
            .par_iter_mut()
            .zip(g.vel.par_iter_mut().zip(g.omega.par_iter_mut()))
            .enumerate()
            .map(|(i, (x, (v, w)))| {
                let free = (!fixed[i]).then_some(Kick::of(h, inv_mass[i]));
                kick_drift_one((x, v, w), (force[i], torque[i]), free, dt, planar);
                if have_refs {
                    let d = sub(*x, refs[i]);
                    dot(d, d)
                } else {
                    f64::INFINITY
                }
            })
            .reduce(|| 0.0, f64::max)
    }

    /// Contact, gravity and external forces at the current positions; histories advance by `dt`.
    /// With `kick > 0` each free grain's velocities then get the half kick `v += kick F/m`; with
    /// `drift = Some(dt')` the next step's half kick and drift `x += dt' v` follow, and the
    /// largest squared displacement from the list's reference positions is returned (else 0).
    /// The external force and torque are read only when `loads` (false: all of them are zero).
    ///
    /// The per-grain force, torque, contact-force and normal-force-sum arrays are written only
    /// when `drift` is None, the last evaluation of a run: within a run the merged kicks take the
    /// forces from registers and nothing else reads the arrays. Skipping those stores (and the
    /// external loads) cuts the simulated L2 misses of a run by 13 % (cachegrind, 20 000
    /// spheres).
    fn compute_forces(&mut self, dt: f64, kick: f64, drift: Option<f64>, loads: bool) -> f64 {
        if self.inv_mass.len() != self.grains.len() {
            self.grain_consts();
        }
        self.fit_wall_history();
        let g = &self.grains;
        let nl = &mut self.neighbours;
        let table = &self.table;
        let opts = self.params.contact;

        // Pair forces: the owners are split into contiguous chunks holding about equal numbers
        // of pairs, one chunk per thread. A chunk first tests all its pairs without branching
        // and lists those in contact, then evaluates only those (no mispredicted branch per
        // pair). Each chunk accumulates force, torque and normal-force sum of both grains of
        // its pairs into a buffer of its own, so no two tasks write the same value, and updates
        // the histories of its own pairs.
        let n = g.len();
        // A fixed number of chunks, whatever the thread count: each grain's sum then adds the
        // same terms in the same order on any number of threads (bitwise reproducible).
        let chunks = if n < SORT_MIN_GRAINS { 1 } else { PAIR_CHUNKS };
        let pairs = nl.pairs();
        // The unchecked reads below rely on these: a list built for these n grains (`checked`:
        // every owner and partner below n, one owner and history per pair, each pair in its
        // owner's row), the grain arrays read unchecked n long, and one pair constant per pair.
        let list = nl.checked(n);
        assert!(
            g.vel.len() == n && g.omega.len() == n && g.radius.len() == n,
            "grain arrays of unequal length: {n} positions, {} velocities, {} spins, {} radii",
            g.vel.len(),
            g.omega.len(),
            g.radius.len()
        );
        assert!(self.pair_mr.len() == pairs && self.pair_reach2.len() == pairs, "pair constants out of date");
        self.bounds.clear();
        self.bounds.extend((0..=chunks).map(|c| list.start.partition_point(|&s| s < c * pairs / chunks).min(n)));
        self.bounds[chunks] = n;
        self.acc.resize(chunks * n.max(1), Acc([0.0; 8]));
        let hist = HistoryPtr(list.history.as_mut_ptr());
        let (start, partner, owner, bounds) = (list.start, list.partner, list.owner, &self.bounds);
        let (pair_mr, reach2, uniform) = (&self.pair_mr, &self.pair_reach2, self.uniform_props);
        self.touching.resize_with(chunks, Vec::new);
        self.batches.resize_with(chunks, Default::default);
        self.ranges.resize(chunks, (0, 0));
        let scratch = self.touching.par_iter_mut().zip(self.batches.par_iter_mut().zip(self.ranges.par_iter_mut()));
        self.acc.par_chunks_mut(n.max(1)).zip(scratch).enumerate().for_each(
            |(chunk, (buf, (touching, (batch, range))))| {
                let h = hist;
                let (k0, k1) = (start[bounds[chunk]], start[bounds[chunk + 1]]);
                if let Some(p) = uniform {
                    batch.e_star = [p.e_star; LANES];
                    batch.g_star = [p.g_star; LANES];
                    batch.damp_n = [p.damp_n; LANES];
                    batch.damp_t = [p.damp_t; LANES];
                    batch.friction = [p.friction; LANES];
                }
                // Pass 1, branch-free: every pair's distance test; pairs apart lose their history,
                // pairs in contact are listed (the index is written always, kept when touching).
                touching.resize(k1 - k0 + 1, 0);
                let (mut count, mut last) = (0, 0);
                let pairs = owner[k0..k1].iter().zip(&partner[k0..k1]).zip(&reach2[k0..k1]);
                for (k, ((&i, &j), &r2)) in (k0..k1).zip(pairs) {
                    let (i, j) = (i as usize, j as usize);
                    // SAFETY: listed grain indices are below the grain count (see `grain`).
                    let d = unsafe { sub(grain(&g.pos, i), grain(&g.pos, j)) };
                    let d2 = dot(d, d);
                    let touch = d2 < r2 && d2 > 0.0;
                    // SAFETY: pair k belongs to owner i, which lies in this chunk only.
                    let xi = unsafe { &mut *h.0.add(k) };
                    let keep = touch as u8 as f64;
                    *xi = scale(*xi, keep);
                    // SAFETY: count <= k - k0 < touching.len().
                    unsafe { *touching.get_unchecked_mut(count) = k as u32 };
                    count += touch as usize;
                    last = last.max(j);
                }
                // The chunk's pairs involve grains lo..=last only (owners from lo, partners above
                // their owners): only those sums are cleared here and read in the gather.
                let lo = bounds[chunk];
                *range = if k1 > k0 { (lo, last + 1) } else { (lo, lo) };
                buf[range.0..range.1].iter_mut().for_each(|v| *v = Acc([0.0; 8]));
                // Pass 2: the contacts, LANES at a time: gather them into a batch, evaluate the
                // law on all lanes at once, scatter forces, torques and histories.
                for block in touching[..count].chunks(LANES) {
                    for (e, &k) in block.iter().enumerate() {
                        let k = k as usize;
                        // SAFETY: touching pairs are listed pairs, k < owner.len() = partner.len() = pair_mr.len().
                        let (i, j) = unsafe { (grain(owner, k) as usize, grain(partner, k) as usize) };
                        // SAFETY: listed grain indices are below the grain count (see `grain`).
                        let (d, dv, wi, wj, ri, rj) = unsafe {
                            (
                                sub(grain(&g.pos, i), grain(&g.pos, j)),
                                sub(grain(&g.vel, i), grain(&g.vel, j)),
                                grain(&g.omega, i),
                                grain(&g.omega, j),
                                grain(&g.radius, i),
                                grain(&g.radius, j),
                            )
                        };
                        // SAFETY: as above.
                        let [m_star, r_star] = unsafe { grain(pair_mr, k) };
                        if uniform.is_none() {
                            let p = table.get(g.material[i], g.material[j]);
                            batch.e_star[e] = p.e_star;
                            batch.g_star[e] = p.g_star;
                            batch.damp_n[e] = p.damp_n;
                            batch.damp_t[e] = p.damp_t;
                            batch.friction[e] = p.friction;
                        }
                        // SAFETY: pair k belongs to owner i, which lies in this chunk only.
                        let xi = unsafe { *h.0.add(k) };
                        for a in 0..3 {
                            batch.d[a][e] = d[a];
                            batch.dv[a][e] = dv[a];
                            batch.wi[a][e] = wi[a];
                            batch.wj[a][e] = wj[a];
                            batch.xi[a][e] = xi[a];
                        }
                        batch.radius[0][e] = ri;
                        batch.radius[1][e] = rj;
                        batch.r_star[e] = r_star;
                        batch.m_star[e] = m_star;
                    }
                    if block.len() < LANES {
                        batch.pad(block.len());
                    }
                    batch.evaluate(dt, opts.limit_attraction);
                    for (e, &k) in block.iter().enumerate() {
                        let k = k as usize;
                        // SAFETY: as above.
                        let (i, j) = unsafe { (grain(owner, k) as usize, grain(partner, k) as usize) };
                        // SAFETY: as above.
                        unsafe { *h.0.add(k) = [batch.xi_new[0][e], batch.xi_new[1][e], batch.xi_new[2][e]] };
                        let force = [batch.force[0][e], batch.force[1][e], batch.force[2][e]];
                        let mut ti = [batch.ti[0][e], batch.ti[1][e], batch.ti[2][e]];
                        let mut tj = [batch.tj[0][e], batch.tj[1][e], batch.tj[2][e]];
                        let fnm = batch.f_n[e].abs();
                        if opts.rolling_resistance {
                            let p = table.get(g.material[i], g.material[j]);
                            let wr = sub(g.omega[i], g.omega[j]);
                            let wm = norm(wr);
                            if p.rolling_friction > 0.0 && wm > 0.0 {
                                let m = scale(wr, -p.rolling_friction * batch.r_star[e] * fnm / wm);
                                ti = add(ti, m);
                                tj = sub(tj, m);
                            }
                        }
                        // SAFETY: grain indices are below n = buf.len() (see `grain`).
                        let bi = unsafe { &mut buf.get_unchecked_mut(i).0 };
                        for a in 0..3 {
                            bi[a] += force[a];
                            bi[3 + a] += ti[a];
                        }
                        bi[6] += fnm;
                        // SAFETY: as above.
                        let bj = unsafe { &mut buf.get_unchecked_mut(j).0 };
                        for a in 0..3 {
                            bj[a] -= force[a];
                            bj[3 + a] += tj[a];
                        }
                        bj[6] += fnm;
                    }
                }
            },
        );

        // Gather per grain: pair forces, wall contacts, gravity, external.
        let (acc, ranges) = (&self.acc, &self.ranges);
        let near_walls = &self.near_walls;
        let walls = &self.walls;
        let nw = walls.len();
        let gravity = self.params.gravity;
        let g = &mut self.grains;
        let planar = g.shape.is_planar();
        let (radius, mass, material, ext_f, ext_t, fixed) =
            (&g.radius, &g.mass, &g.material, &g.ext_force, &g.ext_torque, &g.fixed);
        let wall_hist = &mut self.wall_history;
        let inv_mass = &self.inv_mass;
        let refs = self.neighbours.reference_positions();
        let have_refs = refs.len() == n;
        let moved2 = g
            .force
            .par_iter_mut()
            .zip(g.torque.par_iter_mut())
            .zip(g.contact_force.par_iter_mut().zip(g.normal_force_sum.par_iter_mut()))
            .zip(wall_hist.par_chunks_mut(nw.max(1)).zip(g.vel.par_iter_mut().zip(g.omega.par_iter_mut())))
            .zip(g.pos.par_iter_mut())
            .enumerate()
            .map(|(i, ((((f, t), (fc, fnsum)), (wh, (vel_i, omega_i))), pos_i))| {
                let mut force = [0.0; 3];
                let mut torque = [0.0; 3];
                let mut nsum = 0.0;
                for (c, &(lo, hi)) in ranges.iter().enumerate() {
                    if i < lo || i >= hi {
                        continue;
                    }
                    let b = &acc[c * n + i].0;
                    force = add(force, [b[0], b[1], b[2]]);
                    torque = add(torque, [b[3], b[4], b[5]]);
                    nsum += b[6];
                }
                let near = near_walls[i];
                let walls_near = if near == 0 { &walls[..0] } else { &walls[..] };
                for (k, (w, xi)) in walls_near.iter().zip(wh.iter_mut()).enumerate() {
                    if near & (1 << k.min(63)) == 0 {
                        continue;
                    }
                    let Some(wc) = w.contact(*pos_i, radius[i]) else {
                        *xi = [0.0; 3];
                        continue;
                    };
                    let n = wc.normal;
                    let ri = radius[i] - 0.5 * wc.overlap;
                    let rel_vel = sub(*vel_i, cross(scale(*omega_i, ri), n));
                    let p = table.get(material[i], w.material());
                    let geom =
                        ContactGeometry { overlap: wc.overlap, normal: n, rel_vel, r_star: wc.r_star, m_star: mass[i] };
                    let c = hertz_mindlin(&geom, p, xi, dt, opts.limit_attraction);
                    force = add(force, c.force);
                    torque = add(torque, scale(cross(n, c.tangential), -ri));
                    if opts.rolling_resistance && p.rolling_friction > 0.0 {
                        let wm = norm(*omega_i);
                        if wm > 0.0 {
                            torque =
                                axpy(torque, -p.rolling_friction * wc.r_star * c.normal_magnitude.abs() / wm, *omega_i);
                        }
                    }
                    nsum += c.normal_magnitude.abs();
                }
                let contact = force;
                force = axpy(force, mass[i], gravity);
                if loads {
                    force = add(force, ext_f[i]);
                    torque = add(torque, ext_t[i]);
                }
                if planar {
                    force[2] = 0.0;
                    torque[0] = 0.0;
                    torque[1] = 0.0;
                }
                if drift.is_none() {
                    *fc = contact;
                    *fnsum = nsum;
                    *f = force;
                    *t = torque;
                }
                if kick > 0.0 {
                    if fixed[i] {
                        *vel_i = [0.0; 3];
                        *omega_i = [0.0; 3];
                    } else {
                        Kick::of(kick, inv_mass[i]).apply(vel_i, omega_i, (force, torque), planar);
                    }
                }
                let Some(dt_next) = drift else {
                    return 0.0;
                };
                // The next step's opening half kick and drift (as in `kick_drift`).
                let h = 0.5 * dt_next;
                let free = (!fixed[i]).then_some(Kick::of(h, inv_mass[i]));
                kick_drift_one((pos_i, vel_i, omega_i), (force, torque), free, dt_next, planar);
                if have_refs {
                    let d = sub(*pos_i, refs[i]);
                    dot(d, d)
                } else {
                    f64::INFINITY
                }
            })
            .reduce(|| 0.0, f64::max);
        self.forces_valid = true;
        moved2
    }

    /// Elastic energy stored in the Hertz normal springs, sum of 8/15 E* sqrt(R*) d^(5/2), J.
    pub fn elastic_energy(&self) -> f64 {
        let g = &self.grains;
        let nl = &self.neighbours;
        let mut e = 0.0;
        for k in 0..nl.pairs() {
            let (i, j) = (nl.owner()[k] as usize, nl.partner()[k] as usize);
            let d = g.radius[i] + g.radius[j] - norm(sub(g.pos[i], g.pos[j]));
            if d > 0.0 {
                let rs = g.radius[i] * g.radius[j] / (g.radius[i] + g.radius[j]);
                e += 8.0 / 15.0 * self.table.get(g.material[i], g.material[j]).e_star * rs.sqrt() * d.powf(2.5);
            }
        }
        for i in 0..g.len() {
            for w in &self.walls {
                if let Some(wc) = w.contact(g.pos[i], g.radius[i]) {
                    e += 8.0 / 15.0
                        * self.table.get(g.material[i], w.material()).e_star
                        * wc.r_star.sqrt()
                        * wc.overlap.powf(2.5);
                }
            }
        }
        e
    }

    /// Gravitational potential energy relative to the origin, -sum m g . x, J.
    pub fn potential_energy(&self) -> f64 {
        let g = &self.grains;
        (0..g.len()).map(|i| -g.mass[i] * dot(self.params.gravity, g.pos[i])).sum()
    }

    /// Number of grain-grain contacts (listed pairs that overlap) at the current positions.
    pub fn contact_count(&self) -> usize {
        let g = &self.grains;
        let nl = &self.neighbours;
        (0..nl.pairs())
            .filter(|&k| {
                let (i, j) = (nl.owner()[k] as usize, nl.partner()[k] as usize);
                g.radius[i] + g.radius[j] > norm(sub(g.pos[i], g.pos[j]))
            })
            .count()
    }

    /// The deepest contact relative to the smaller radius, `delta / min(r_i, r_j)` (a wall
    /// counts the grain's radius): `(grain index, the other grain or None for a wall, ratio)`;
    /// None without contacts.
    pub fn deepest_overlap(&self) -> Option<(usize, Option<usize>, f64)> {
        let g = &self.grains;
        let nl = &self.neighbours;
        let mut worst: Option<(usize, Option<usize>, f64)> = None;
        let mut keep = |i: usize, j: Option<usize>, ratio: f64| {
            if ratio > 0.0 && worst.is_none_or(|w| ratio > w.2) {
                worst = Some((i, j, ratio));
            }
        };
        for k in 0..nl.pairs() {
            let (i, j) = (nl.owner()[k] as usize, nl.partner()[k] as usize);
            let d = g.radius[i] + g.radius[j] - norm(sub(g.pos[i], g.pos[j]));
            keep(i, Some(j), d / g.radius[i].min(g.radius[j]));
        }
        for i in 0..g.len() {
            for w in &self.walls {
                if let Some(wc) = w.contact(g.pos[i], g.radius[i]) {
                    keep(i, None, wc.overlap / g.radius[i]);
                }
            }
        }
        worst
    }

    /// Pair properties of materials `a` and `b`.
    pub fn pair_props(&self, a: usize, b: usize) -> &crate::PairProps {
        self.table.get(a, b)
    }
}
