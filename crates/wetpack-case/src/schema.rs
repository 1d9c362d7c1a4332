//! Case schema v1: the TOML case file as Rust types. Every key is documented in
//! `docs/case-reference.md`; all quantities are SI. Unknown keys are errors.

use serde::{Deserialize, Serialize};

/// A whole case.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// Name used in messages and summaries.
    #[serde(default = "default_name")]
    pub name: String,
    /// The box, its cells and an optional cylindrical mask.
    pub domain: Domain,
    /// Boundary kind of each box face and of the cylinder rim.
    #[serde(default)]
    pub boundary: Boundaries,
    /// Inlet patches on box faces.
    #[serde(default)]
    pub inlet: Vec<Inlet>,
    /// The two fluids; absent for a grains-only run.
    pub fluids: Option<Fluids>,
    /// Regions that start filled with phase 1 (their union); the rest is phase 2.
    #[serde(default)]
    pub initial_phase: Vec<PhaseRegion>,
    /// Contact angles, degrees, measured through phase 1.
    #[serde(default)]
    pub wetting: Wetting,
    /// Body forces.
    #[serde(default)]
    pub physics: Physics,
    /// End time and time-step controls.
    pub time: Time,
    /// Linear solver and time-scheme knobs of the flow.
    #[serde(default)]
    pub solver: Solver,
    /// The grains; absent for a fluid-only run.
    pub grains: Option<GrainsSpec>,
    /// How grains and fluid are coupled.
    #[serde(default)]
    pub coupling: Coupling,
    /// What is written and how often.
    #[serde(default)]
    pub output: Output,
}

fn default_name() -> String {
    "case".into()
}

/// The computational box.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Domain {
    /// Box edge lengths (x, y, z), m.
    pub size: [f64; 3],
    /// Cells along x, y, z; cells must be cubic; nz = 1 is 2D.
    pub cells: [usize; 3],
    /// Position of the box's low corner, m.
    #[serde(default)]
    pub origin: [f64; 3],
    /// Optional vertical cylinder (axis z): fluid inside, solid outside.
    pub cylinder: Option<CylinderMask>,
    /// How the gap between the z plates is modelled (default: resolved by the grid).
    pub gap: Option<GapSpec>,
}

impl Domain {
    /// The plate spacing of a gap-averaged case, m (None when the grid resolves the gap).
    pub fn averaged_gap(&self) -> Option<f64> {
        match &self.gap {
            Some(GapSpec { model: GapModel::Averaged, thickness }) => Some(thickness.unwrap_or(self.size[2])),
            _ => None,
        }
    }

    /// Whether the case declares plates at z_min and z_max whose gap the grid resolves
    /// (`domain.gap.model = "resolved"`).
    pub fn resolved_gap(&self) -> bool {
        matches!(self.gap, Some(GapSpec { model: GapModel::Resolved, .. }))
    }

    /// Edge lengths of the grid: `size`, except that a gap-averaged grid is one in-plane cell
    /// thick (its single layer of cells stands for the whole gap).
    pub fn grid_size(&self) -> [f64; 3] {
        match self.averaged_gap() {
            Some(_) => [self.size[0], self.size[1], self.size[0] / self.cells[0].max(1) as f64],
            None => self.size,
        }
    }
}

/// The model of the gap between the plates z = z_min and z = z_max.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct GapSpec {
    /// `resolved` (cubic cells across the gap) or `averaged` (one layer of cells, the
    /// gap-averaged Hele-Shaw equations).
    pub model: GapModel,
    /// Plate spacing b, m (default `domain.size[2]`).
    pub thickness: Option<f64>,
}

/// Gap models.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum GapModel {
    /// The grid resolves the gap.
    Resolved,
    /// Gap-averaged momentum with the plates' friction and meniscus (docs/method.md section 4).
    Averaged,
}

/// A vertical cylinder mask.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CylinderMask {
    /// Axis position (x, y), m.
    pub centre: [f64; 2],
    /// Radius, m.
    pub radius: f64,
}

/// Boundary kinds as written in case files.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum BoundaryName {
    /// No-slip wall.
    #[default]
    Wall,
    /// Free-slip wall.
    Slip,
    /// Pressure outlet.
    Outlet,
    /// Periodic with the opposite face.
    Periodic,
}

/// Boundary of each face.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Boundaries {
    /// Face x = x0.
    #[serde(default)]
    pub x_min: BoundaryName,
    /// Face x = x0 + Lx.
    #[serde(default)]
    pub x_max: BoundaryName,
    /// Face y = y0.
    #[serde(default)]
    pub y_min: BoundaryName,
    /// Face y = y0 + Ly.
    #[serde(default)]
    pub y_max: BoundaryName,
    /// Face z = z0.
    #[serde(default)]
    pub z_min: BoundaryName,
    /// Face z = z0 + Lz.
    #[serde(default)]
    pub z_max: BoundaryName,
    /// The cylinder rim (only with `domain.cylinder`): wall or outlet.
    #[serde(default)]
    pub rim: BoundaryName,
    /// Gauge pressure of every outlet, Pa.
    #[serde(default)]
    pub outlet_pressure: f64,
    /// Tangential velocity of moving walls (a lid), m/s.
    #[serde(default)]
    pub wall_velocity: WallVelocity,
}

/// Velocity of each box wall, m/s; only the components tangential to the wall are used.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct WallVelocity {
    /// Wall x = x0.
    #[serde(default)]
    pub x_min: [f64; 3],
    /// Wall x = x0 + Lx.
    #[serde(default)]
    pub x_max: [f64; 3],
    /// Wall y = y0.
    #[serde(default)]
    pub y_min: [f64; 3],
    /// Wall y = y0 + Ly.
    #[serde(default)]
    pub y_max: [f64; 3],
    /// Wall z = z0.
    #[serde(default)]
    pub z_min: [f64; 3],
    /// Wall z = z0 + Lz.
    #[serde(default)]
    pub z_max: [f64; 3],
}

impl WallVelocity {
    /// The six velocities in face order.
    pub fn faces(&self) -> [[f64; 3]; 6] {
        [self.x_min, self.x_max, self.y_min, self.y_max, self.z_min, self.z_max]
    }
}

impl Default for Boundaries {
    fn default() -> Self {
        Boundaries {
            x_min: BoundaryName::Wall,
            x_max: BoundaryName::Wall,
            y_min: BoundaryName::Wall,
            y_max: BoundaryName::Wall,
            z_min: BoundaryName::Wall,
            z_max: BoundaryName::Wall,
            rim: BoundaryName::Wall,
            outlet_pressure: 0.0,
            wall_velocity: WallVelocity::default(),
        }
    }
}

impl Boundaries {
    /// The six faces in the order x_min, x_max, y_min, y_max, z_min, z_max.
    pub fn faces(&self) -> [BoundaryName; 6] {
        [self.x_min, self.x_max, self.y_min, self.y_max, self.z_min, self.z_max]
    }
}

/// Shape of an inlet patch.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum InletShape {
    /// A disk of `radius` about `centre`.
    Disk,
    /// A rectangle of `size` about `centre`.
    Rectangle,
}

/// An inlet patch on a box face with a prescribed volumetric flow rate.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Inlet {
    /// Face name: x_min, x_max, y_min, y_max, z_min, z_max.
    pub face: String,
    /// Patch shape.
    pub shape: InletShape,
    /// Patch centre in the face's two in-plane coordinates (e.g. (x, y) on z_min), m.
    pub centre: [f64; 2],
    /// Radius of a disk patch, m.
    #[serde(default)]
    pub radius: f64,
    /// Edge lengths of a rectangular patch, m.
    #[serde(default)]
    pub size: [f64; 2],
    /// Volumetric flow rate into the domain, m3/s.
    pub flow_rate: f64,
    /// Phase injected (1 = invading, 2 = defending).
    #[serde(default = "one")]
    pub phase: u8,
}

fn one() -> u8 {
    1
}

/// One fluid.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Fluid {
    /// Density, kg/m3.
    pub density: f64,
    /// Dynamic viscosity, Pa s.
    pub viscosity: f64,
}

/// The two fluids and their interface.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Fluids {
    /// Phase 1, the invading fluid (colour c = 1).
    pub invading: Fluid,
    /// Phase 2, the defending fluid (c = 0).
    pub defending: Fluid,
    /// Interfacial tension, N/m.
    #[serde(default)]
    pub surface_tension: f64,
}

/// A region of phase 1 at the start.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(tag = "shape", rename_all = "snake_case", deny_unknown_fields)]
pub enum PhaseRegion {
    /// Ball |x - centre| <= radius (a disk in the x-y plane on a 2D grid).
    Sphere {
        /// Centre, m.
        centre: [f64; 3],
        /// Radius, m.
        radius: f64,
    },
    /// Axis-aligned box min <= x <= max.
    Box {
        /// Lower corner, m.
        min: [f64; 3],
        /// Upper corner, m.
        max: [f64; 3],
    },
    /// Cylinder along z: (x - cx)^2 + (y - cy)^2 <= radius^2, z_range[0] <= z <= z_range[1]
    /// (the whole box height when absent).
    Cylinder {
        /// Axis position (x, y), m.
        centre: [f64; 2],
        /// Radius, m.
        radius: f64,
        /// Extent along z, m.
        #[serde(default)]
        z_range: Option<[f64; 2]>,
    },
    /// Half-space (x - point) . normal <= 0: phase 1 lies behind the normal.
    HalfSpace {
        /// A point on the plane, m.
        point: [f64; 3],
        /// Normal pointing out of phase 1 (any length).
        normal: [f64; 3],
    },
}

/// Contact angles in degrees, measured through phase 1.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Wetting {
    /// Angle on every wall not overridden below.
    #[serde(default = "ninety")]
    pub walls: f64,
    /// Angle on every grain surface.
    #[serde(default = "ninety")]
    pub grains: f64,
    /// Per-face overrides.
    pub x_min: Option<f64>,
    /// Per-face override.
    pub x_max: Option<f64>,
    /// Per-face override.
    pub y_min: Option<f64>,
    /// Per-face override.
    pub y_max: Option<f64>,
    /// Per-face override.
    pub z_min: Option<f64>,
    /// Per-face override.
    pub z_max: Option<f64>,
    /// Override on the cylinder rim.
    pub rim: Option<f64>,
}

fn ninety() -> f64 {
    90.0
}

impl Default for Wetting {
    fn default() -> Self {
        Wetting {
            walls: 90.0,
            grains: 90.0,
            x_min: None,
            x_max: None,
            y_min: None,
            y_max: None,
            z_min: None,
            z_max: None,
            rim: None,
        }
    }
}

/// Body forces.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct Physics {
    /// Gravitational acceleration, m/s2.
    #[serde(default)]
    pub gravity: [f64; 3],
}

/// Time controls.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Time {
    /// Simulated end time, s.
    pub end: f64,
    /// Largest flow time step, s.
    #[serde(default = "default_dt_max")]
    pub dt_max: f64,
    /// Advective CFL number, (0, 0.5].
    #[serde(default = "default_cfl")]
    pub cfl: f64,
    /// Largest growth factor of dt from one step to the next, >= 1.
    #[serde(default = "default_growth")]
    pub dt_growth: f64,
    /// Grain time step, s; default 20 % of the Rayleigh time.
    pub dem_dt: Option<f64>,
    /// A fixed flow time step, s (the adaptive one when absent).
    pub dt: Option<f64>,
    /// End the run when phase 1 first reaches an outlet (breakthrough) instead of at `end`.
    #[serde(default)]
    pub stop_at_breakthrough: bool,
}

fn default_dt_max() -> f64 {
    1e-3
}
fn default_cfl() -> f64 {
    0.5
}
fn default_growth() -> f64 {
    1.2
}

/// Flow solver knobs.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Solver {
    /// Relative tolerance of the pressure solve (max|div u| h / max|u|).
    #[serde(default = "default_pressure_tol")]
    pub pressure_tol: f64,
    /// Relative tolerance of the implicit viscous solves.
    #[serde(default = "default_viscous_tol")]
    pub viscous_tol: f64,
    /// Implicitness of viscosity: 0.5 Crank-Nicolson (second order) to 1 backward Euler.
    /// Unset: 0.5 for one fluid, 1 for two (Crank-Nicolson rings on the stiff viscous modes of
    /// a light phase next to a viscous one, once dt nu / h^2 >> 1).
    #[serde(default)]
    pub viscous_theta: Option<f64>,
}

impl Solver {
    /// The viscous theta in effect: the one set, else 0.5 for one fluid and 1 for two.
    pub fn theta(&self, two_phase: bool) -> f64 {
        self.viscous_theta.unwrap_or(if two_phase { 1.0 } else { 0.5 })
    }
}

fn default_pressure_tol() -> f64 {
    1e-8
}
fn default_viscous_tol() -> f64 {
    1e-8
}

impl Default for Solver {
    fn default() -> Self {
        Solver { pressure_tol: default_pressure_tol(), viscous_tol: default_viscous_tol(), viscous_theta: None }
    }
}

/// Grain geometry names.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum GrainShape {
    /// Spheres.
    Sphere,
    /// Vertical cylinders spanning the domain's z extent (Hele-Shaw disks).
    Disk,
}

/// A material.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    /// Young's modulus, Pa.
    pub young: f64,
    /// Poisson ratio.
    pub poisson: f64,
    /// Normal restitution coefficient.
    pub restitution: f64,
    /// Sliding friction coefficient.
    pub friction: f64,
    /// Rolling friction coefficient.
    #[serde(default)]
    pub rolling_friction: f64,
}

/// The grains: shape, material and where they come from (exactly one of `list`, `file`,
/// `generator`).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct GrainsSpec {
    /// Sphere or disk.
    pub shape: GrainShape,
    /// Grain density, kg/m3.
    pub density: f64,
    /// Disk length along z, m (default: the domain's z size).
    pub length: Option<f64>,
    /// Grain material.
    pub material: MaterialSpec,
    /// Wall material (default: the grain material).
    pub wall_material: Option<MaterialSpec>,
    /// Inline grains: rows of [x, y, z, radius], m.
    pub list: Option<Vec<[f64; 4]>>,
    /// CSV file with columns x,y,z,radius (header line required), relative to the case file.
    pub file: Option<String>,
    /// A generated pack.
    pub generator: Option<Generator>,
    /// Settle the pack under gravity before the run.
    pub settle: Option<Settle>,
    /// Verlet skin as a fraction of the smallest grain diameter.
    #[serde(default = "default_skin")]
    pub skin_fraction: f64,
    /// Clamp the normal contact force at zero (no attraction).
    #[serde(default)]
    pub limit_attraction: bool,
    /// Apply rolling resistance torques.
    #[serde(default)]
    pub rolling_resistance: bool,
    /// Coulomb coefficient of the plates' friction on disks, which rest on a plate with their
    /// submerged weight (gravity along z); absent: the disks slide on the plates freely.
    pub plate_friction: Option<f64>,
}

fn default_skin() -> f64 {
    0.2
}

/// Pack generator kinds.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum GeneratorKind {
    /// Random sequential addition without overlap.
    Random,
    /// Hexagonal lattice (disks).
    Hex,
    /// Concentric rings (disks in an annulus).
    Ring,
}

/// Region names for generators.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum RegionKind {
    /// Annulus about `centre` (disks).
    Annulus,
    /// Rectangle `lo`..`hi` (disks).
    Rectangle,
    /// Box `lo`..`hi` (spheres).
    Box,
    /// Vertical cylinder (spheres).
    Cylinder,
}

/// A generated pack.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Generator {
    /// Random, hex or ring.
    pub kind: GeneratorKind,
    /// Where the grains go.
    pub region: RegionKind,
    /// Centre (x, y) of an annulus or cylinder, m.
    #[serde(default)]
    pub centre: [f64; 2],
    /// Inner radius of an annulus, m.
    #[serde(default)]
    pub inner_radius: f64,
    /// Outer radius of an annulus or radius of a cylinder, m.
    #[serde(default)]
    pub outer_radius: f64,
    /// Low corner of a box or rectangle, m (rectangles use x, y).
    #[serde(default)]
    pub lo: [f64; 3],
    /// High corner, m.
    #[serde(default)]
    pub hi: [f64; 3],
    /// Grain radius (or the smallest radius with `radius_max`), m.
    pub radius: f64,
    /// Largest radius for a polydisperse random pack, m (default `radius`).
    pub radius_max: Option<f64>,
    /// Number of grains (random packs: give this or `solid_fraction`).
    pub count: Option<usize>,
    /// Target solid fraction (random packs).
    pub solid_fraction: Option<f64>,
    /// Centre spacing of lattices, m (default 2.2 radius).
    pub spacing: Option<f64>,
    /// Lattices: each centre moves by a seeded random offset up to this fraction of half the
    /// gap between neighbours, `(spacing - 2 radius) / 2`, so that grains never overlap.
    #[serde(default)]
    pub jitter: f64,
    /// Random seed.
    #[serde(default = "default_seed")]
    pub seed: u64,
}

fn default_seed() -> u64 {
    1
}

/// Settling before the run.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Settle {
    /// Largest number of grain steps.
    pub max_steps: usize,
    /// Stop when the mean kinetic energy per grain is below this, J.
    #[serde(default = "default_settle_ke")]
    pub kinetic_energy: f64,
    /// Gravity during settling, m/s2 (default: physics.gravity).
    pub gravity: Option<[f64; 3]>,
}

fn default_settle_ke() -> f64 {
    1e-12
}

/// Coupling modes.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum CouplingMode {
    /// Grains and fluid do not interact.
    #[default]
    None,
    /// Grains are held fixed.
    Fixed,
    /// Grains move under contact, fluid and body forces.
    Mobile,
}

/// How the fluid is forced to the grains' motion.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum ForcingName {
    /// Faces whose centre lies in a grain follow it, with second-order ghost faces at the
    /// surface.
    #[default]
    Ghost,
    /// The paper's forcing weighted by each face's solid fraction.
    Fraction,
}

/// Grain-fluid coupling.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Coupling {
    /// none, fixed or mobile.
    #[serde(default)]
    pub mode: CouplingMode,
    /// ghost or fraction.
    #[serde(default)]
    pub forcing: ForcingName,
    /// Also force implicitly inside the momentum predictor.
    #[serde(default = "yes")]
    pub implicit: bool,
    /// Forcing-projection pairs after the predictor's projection, >= 1.
    #[serde(default = "one_usize")]
    pub forcing_iterations: usize,
    /// DEM steps per fluid step (the paper's coupling interval); default ceil(dt / dem_dt).
    pub dem_steps: Option<usize>,
    /// Largest surface displacement of a mobile grain per fluid step, in cells.
    #[serde(default = "default_grain_cfl")]
    pub grain_cfl: f64,
    /// Navier slip length of grain surfaces near contact lines, in cells.
    #[serde(default = "default_contact_slip")]
    pub contact_slip: f64,
}

fn default_contact_slip() -> f64 {
    wetpack_couple::system::CONTACT_SLIP
}

fn default_grain_cfl() -> f64 {
    wetpack_couple::system::GRAIN_CFL
}

fn one_usize() -> usize {
    1
}

impl Default for Coupling {
    fn default() -> Self {
        Coupling {
            mode: CouplingMode::None,
            forcing: ForcingName::Ghost,
            implicit: true,
            forcing_iterations: 1,
            dem_steps: None,
            grain_cfl: default_grain_cfl(),
            contact_slip: default_contact_slip(),
        }
    }
}

/// Output precision of field files.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum Precision {
    /// 32-bit floats.
    #[default]
    F32,
    /// 64-bit floats.
    F64,
}

/// What is written.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Output {
    /// Simulated time between outputs, s.
    #[serde(default = "default_interval")]
    pub interval: f64,
    /// Cell fields in the .vti files (default: velocity, pressure and open with fluid;
    /// solid_fraction and open without).
    #[serde(default)]
    pub fields: Vec<String>,
    /// Float precision of .vti files.
    #[serde(default)]
    pub precision: Precision,
    /// Write grain .vtp files.
    #[serde(default = "yes")]
    pub particles: bool,
    /// Write PNG views.
    #[serde(default = "yes")]
    pub images: bool,
    /// The plane the images and the pattern and fracture metrics look at.
    #[serde(default)]
    pub view: View,
    /// Write PNG series plots at the end.
    #[serde(default = "yes")]
    pub plots: bool,
    /// Simulated time between the rows of series.csv, s (none: a row with every output);
    /// every output writes a row too.
    #[serde(default)]
    pub series_interval: Option<f64>,
    /// Simulated time between checkpoints, s (none: only on SIGINT / SIGTERM).
    #[serde(default)]
    pub checkpoint_interval: Option<f64>,
    /// Wall-clock time between checkpoints, s (none: by simulated time only).
    #[serde(default)]
    pub checkpoint_wall_interval: Option<f64>,
}

/// The plane of the images and the pattern metrics (`output/view.rs`).
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum View {
    /// From above: each pixel the mean over z of a column of cells.
    #[default]
    Top,
    /// From the side: the x-z slice through the middle row of cells along y.
    Side,
}

fn default_interval() -> f64 {
    0.01
}
fn yes() -> bool {
    true
}

impl Default for Output {
    fn default() -> Self {
        Output {
            interval: default_interval(),
            fields: Vec::new(),
            precision: Precision::F32,
            particles: true,
            images: true,
            view: View::Top,
            plots: true,
            series_interval: None,
            checkpoint_interval: None,
            checkpoint_wall_interval: None,
        }
    }
}

/// Cell fields a run can write today.
pub const FIELD_NAMES: &[&str] =
    &["solid_fraction", "open", "velocity", "pressure", "divergence", "colour", "curvature"];

impl Case {
    /// Two fluids are transported: a `[fluids]` section with initial phase-1 regions or an
    /// inlet injecting phase 1. Otherwise a fluid run carries the defending fluid alone.
    pub fn is_two_phase(&self) -> bool {
        self.fluids.is_some() && (!self.initial_phase.is_empty() || self.inlet.iter().any(|i| i.phase == 1))
    }

    /// Fill defaults that depend on other sections (the output fields).
    pub fn resolve_defaults(&mut self) {
        if self.output.fields.is_empty() {
            self.output.fields = if self.is_two_phase() {
                vec!["colour".into(), "velocity".into(), "pressure".into(), "curvature".into(), "open".into()]
            } else if self.fluids.is_some() {
                vec!["velocity".into(), "pressure".into(), "open".into()]
            } else {
                vec!["solid_fraction".into(), "open".into()]
            };
        }
    }
}
