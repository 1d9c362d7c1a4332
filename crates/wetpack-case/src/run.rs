//! Running a case: build, advance, write the run folder (DESIGN section 3).
//!
//! Results are written as the run goes: series.csv is flushed after every row, and the .pvd
//! collection is rewritten after every output, so an interrupted run keeps what it computed.

use crate::build::build_model;
use crate::checkpoint::{self, DriverState, Monitors};
use crate::error::CaseError;
use crate::faults::{self, Fault};
use crate::fracture::{displaced_percent, fracture_percent};
use crate::load::{case_to_toml, parse_case, LoadedCase};
use crate::model::Model;
use crate::output::image::write_view;
use crate::output::paraview::{paraview_state, StateSpec};
use crate::output::plot::{plain_number, write_series_plot};
use crate::output::pvd::{write_pvd, PvdEntry};
use crate::output::series::{SeriesRow, SeriesWriter, COLUMNS};
use crate::output::vti::{write_vti, CellArray};
use crate::output::vtp::write_grains_vtp;
use crate::output::{write_atomic, FloatWidth};
use crate::pattern::invasion;
use crate::schema::{Case, Precision};
use crate::summary::RunSummary;
use crate::validate::validate;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;
use wetpack_couple::SolidFractionScratch;
use wetpack_dem::diagnostics::pack_means;
use wetpack_fluid::diagnostics::{
    centred_velocity, injection_pressure, max_speed, phase1_left, phase1_path_to_outlet, PathScratch,
};
use wetpack_fluid::StepStats;
use wetpack_grid::{Block, CellMask};

/// Most grain steps taken in one fused run between progress reports in a grains-only case.
const GRAIN_BATCH: usize = 1000;

/// Receives progress and warnings of a run (the binary draws a progress bar).
pub trait RunObserver {
    /// The run starts; it will end at simulated time `end`.
    fn start(&mut self, _end: f64) {}
    /// Progress: simulated time, time step, steps so far.
    fn progress(&mut self, _time: f64, _dt: f64, _steps: u64) {}
    /// Something the user should know.
    fn warn(&mut self, _message: &str) {}
    /// The run is over.
    fn finish(&mut self) {}
}

/// An observer that ignores everything.
pub struct Silent;
impl RunObserver for Silent {}

/// Grid geometry of a case.
pub fn block_of(case: &Case) -> Result<Block, CaseError> {
    let d = &case.domain;
    Block::single(d.grid_size(), d.cells, d.origin)
        .map_err(|e| CaseError::invalid("domain", format!("{:?}", d.cells), e.to_string()))
}

/// Open-fraction mask of a case (1 everywhere without a cylinder).
pub fn mask_of(case: &Case, block: &Block) -> CellMask {
    match &case.domain.cylinder {
        Some(c) => CellMask::cylinder_z(block, c.centre, c.radius, 8),
        None => CellMask::all_open(block),
    }
}

struct Writer {
    out: PathBuf,
    block: Block,
    mask: CellMask,
    lambda: Vec<f64>,
    scratch: SolidFractionScratch,
    pvd: Vec<PvdEntry>,
    series: SeriesWriter,
    count: usize,
    width: FloatWidth,
}

fn io(path: &Path) -> impl Fn(std::io::Error) -> CaseError + '_ {
    move |source| CaseError::Write { path: path.into(), cause: source }
}

impl Writer {
    /// A writer for `case` into `out`, continuing after `count` outputs listed in `pvd`.
    fn new(case: &Case, out: &Path, series: SeriesWriter, pvd: Vec<PvdEntry>, count: usize) -> Self {
        // The case was validated, so its grid is valid.
        let block = block_of(case).expect("validated grid");
        let mask = mask_of(case, &block);
        let width = if case.output.precision == Precision::F64 { FloatWidth::F64 } else { FloatWidth::F32 };
        let lambda = vec![0.0; block.len()];
        Writer {
            out: out.into(),
            block,
            mask,
            lambda,
            scratch: SolidFractionScratch::default(),
            pvd,
            series,
            count,
            width,
        }
    }

    /// Append a row to series.csv.
    fn row(&mut self, row: SeriesRow) -> Result<(), CaseError> {
        self.series.push(row).map_err(io(&self.out.join("series.csv")))
    }

    fn output(&mut self, case: &Case, sim: &Sim, row: SeriesRow, time: f64) -> Result<(), CaseError> {
        let grains = sim.model.grains();
        let flow = sim.model.flow();
        let k = self.count;
        self.count += 1;
        self.row(row)?;
        let b = &self.block;
        // Only the arrays the fields and images of this output use are gathered.
        let wants = |name: &str| case.output.fields.iter().any(|f| f == name);
        let images = case.output.images;
        // The void-fraction image reads the solid fraction and the mask.
        let void_image = images && grains.is_some();
        let (mut lam, mut open) = (Vec::new(), Vec::new());
        if wants("solid_fraction") || void_image {
            sim.model.solid_fraction(b, &mut self.lambda, &mut self.scratch);
            lam = b.owned().map(|(i, j, k)| self.lambda[b.idx(i, j, k)]).collect::<Vec<_>>();
        }
        if wants("open") || void_image {
            open = b.owned().map(|(i, j, k)| self.mask.open[b.idx(i, j, k)]).collect::<Vec<_>>();
        }
        let (mut vel, mut pres, mut div) = (Vec::new(), Vec::new(), Vec::new());
        let (mut colour, mut kappa, mut fluid_colour) = (Vec::new(), Vec::new(), Vec::new());
        let two_phase = flow.is_some_and(|f| f.two_phase.is_some());
        if let Some((f, tp)) = flow.and_then(|f| f.two_phase.as_ref().map(|tp| (f, tp))) {
            let (want_c, want_k) = (wants("colour"), wants("curvature"));
            for (i, j, k) in b.owned() {
                let c = b.idx(i, j, k);
                if want_c {
                    colour.push(tp.c[c]);
                }
                if want_k {
                    kappa.push(if tp.kappa[c].is_finite() { tp.kappa[c] } else { 0.0 });
                }
                // Images show the fluids only: inside grains the colour is a ghost.
                if images {
                    fluid_colour.push(if f.colour_counts(c) { tp.c[c] } else { f64::NAN });
                }
            }
        }
        if let Some(f) = flow {
            let s = b.stride();
            let (want_v, want_p, want_d) =
                (wants("velocity") || images, wants("pressure") || images, wants("divergence"));
            for (i, j, k) in b.owned() {
                let c = b.idx(i, j, k);
                let fluid = f.dom.fluid[c];
                if want_v {
                    let v = if fluid { centred_velocity(&f.dom, &f.u, c) } else { [0.0; 3] };
                    vel.extend_from_slice(&v);
                }
                if want_p {
                    pres.push(if fluid { f.p[c] } else { f64::NAN });
                }
                if want_d {
                    let d: f64 = if fluid {
                        (0..f.dom.dims).map(|a| f.u[a][c + s[a]] - f.u[a][c]).sum::<f64>() / b.h
                    } else {
                        0.0
                    };
                    div.push(d);
                }
            }
        }
        let mut arrays = Vec::new();
        for f in &case.output.fields {
            match f.as_str() {
                "solid_fraction" => arrays.push(CellArray { name: "solid_fraction", components: 1, values: &lam }),
                "open" => arrays.push(CellArray { name: "open", components: 1, values: &open }),
                "velocity" if flow.is_some() => {
                    arrays.push(CellArray { name: "velocity", components: 3, values: &vel })
                }
                "pressure" if flow.is_some() => {
                    arrays.push(CellArray { name: "pressure", components: 1, values: &pres })
                }
                "divergence" if flow.is_some() => {
                    arrays.push(CellArray { name: "divergence", components: 1, values: &div })
                }
                "colour" if two_phase => arrays.push(CellArray { name: "colour", components: 1, values: &colour }),
                "curvature" if two_phase => arrays.push(CellArray { name: "curvature", components: 1, values: &kappa }),
                _ => {}
            }
        }
        if !arrays.is_empty() {
            let name = format!("fields/fields_{k:05}.vti");
            let p = self.out.join(&name);
            write_vti(&p, b.n, b.origin, b.h, &arrays, self.width).map_err(io(&p))?;
            self.pvd.push(PvdEntry { time, part: 0, file: name });
        }
        if let (Some(g), true) = (grains, case.output.particles) {
            let name = format!("particles/particles_{k:05}.vtp");
            let p = self.out.join(&name);
            write_grains_vtp(&p, &g.grains).map_err(io(&p))?;
            self.pvd.push(PvdEntry { time, part: 1, file: name });
        }
        let view = case.output.view;
        let outlines: Vec<[f64; 3]> = grains
            .map(|g| {
                let gr = &g.grains;
                (0..gr.len())
                    .filter_map(|i| {
                        let centre = [0, 1, 2].map(|a| (gr.pos[i][a] - b.origin[a]) / b.h);
                        view.outline(b.n, centre, gr.radius[i] / b.h)
                    })
                    .collect()
            })
            .unwrap_or_default();
        if void_image {
            let void: Vec<f64> =
                lam.iter().zip(&open).map(|(l, o)| if *o < 0.5 { f64::NAN } else { 1.0 - l }).collect();
            let p = self.out.join(format!("images/void_fraction_{k:05}.png"));
            write_view(
                &p,
                &format!("void fraction, t = {} s", plain_number(time)),
                view,
                b.n,
                &void,
                Some((0.0, 1.0)),
                &[],
            )
            .map_err(|e| CaseError::Write { path: p.clone(), cause: std::io::Error::other(e) })?;
        }
        if images && two_phase {
            let p = self.out.join(format!("images/volume_fraction_{k:05}.png"));
            write_view(
                &p,
                &format!("volume fraction of phase 1, t = {} s", plain_number(time)),
                view,
                b.n,
                &fluid_colour,
                Some((0.0, 1.0)),
                &outlines,
            )
            .map_err(|e| CaseError::Write { path: p.clone(), cause: std::io::Error::other(e) })?;
        }
        if let (true, Some(f)) = (images, flow) {
            // The fluids only, and their range: inside grains the pressure is held (it moves
            // no fluid) and the velocity is the grain's, drawn as solid like the mask.
            let shown: Vec<bool> = b
                .owned()
                .enumerate()
                .map(|(n, (i, j, k))| f.colour_counts(b.idx(i, j, k)) && lam.get(n).is_none_or(|l| *l < 0.5))
                .collect();
            let hide = |v: f64, show: &bool| if *show { v } else { f64::NAN };
            let pres: Vec<f64> = pres.iter().zip(&shown).map(|(&p, s)| hide(p, s)).collect();
            let speed: Vec<f64> = vel
                .chunks(3)
                .zip(&shown)
                .map(|(v, s)| hide((v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt(), s))
                .collect();
            for (name, unit, values) in [("pressure", "Pa", &pres), ("speed", "m/s", &speed)] {
                let p = self.out.join(format!("images/{name}_{k:05}.png"));
                write_view(
                    &p,
                    &format!("{name} ({unit}), t = {} s", plain_number(time)),
                    view,
                    b.n,
                    values,
                    None,
                    &outlines,
                )
                .map_err(|e| CaseError::Write { path: p.clone(), cause: std::io::Error::other(e) })?;
            }
        }
        let p = self.out.join("run.pvd");
        write_pvd(&p, &self.pvd).map_err(io(&p))?;
        self.write_paraview(&arrays.iter().map(|a| a.name).collect::<Vec<_>>(), grains.is_some())
    }

    /// The fields and the grains as collections of their own (`fields.pvd`, `particles.pvd`)
    /// and, on a 3D grid, the ParaView state that reads them (`output/paraview.rs`), written
    /// with the first output.
    fn write_paraview(&self, fields: &[&str], grains: bool) -> Result<(), CaseError> {
        for (part, name) in [(0, "fields.pvd"), (1, "particles.pvd")] {
            let entries: Vec<PvdEntry> =
                self.pvd.iter().filter(|e| e.part == part).map(|e| PvdEntry { part: 0, ..e.clone() }).collect();
            if !entries.is_empty() {
                let p = self.out.join(name);
                write_pvd(&p, &entries).map_err(io(&p))?;
            }
        }
        let p = self.out.join("paraview_state.py");
        let b = &self.block;
        if fields.is_empty() || b.is_2d() || p.exists() {
            return Ok(());
        }
        let middle = |a: usize| b.origin[a] + (b.n[a] / 2) as f64 * b.h + 0.5 * b.h;
        let spec = StateSpec {
            centre: [middle(0), middle(1), b.origin[2] + 0.5 * b.n[2] as f64 * b.h],
            field: if fields.contains(&"colour") { "colour" } else { fields[0] }.to_string(),
            interface: fields.contains(&"colour"),
            grains: grains && self.pvd.iter().any(|e| e.part == 1),
        };
        write_atomic(&p, paraview_state(&spec).as_bytes()).map_err(io(&p))
    }
}

/// A run in progress: the model and what the series needs besides it.
struct Sim {
    model: Model,
    last: Option<StepStats>,
    /// Largest values of the monitors over the run.
    monitors: Monitors,
    /// Largest step CFL number since the last series row.
    row_cfl: f64,
    /// When phase 1 first reached an outlet, s.
    breakthrough: Option<f64>,
    /// Phase-1 volume at the start, m3, and the rate its inlets inject, m3/s.
    phase1: (f64, f64),
    /// Scratch of the breakthrough test.
    paths: PathScratch,
}

/// Series row of the current state.
fn row_of(case: &Case, block: &Block, dt: f64, sim: &Sim, wall: f64) -> SeriesRow {
    let (time, steps) = (sim.model.time(), sim.model.steps());
    let grains = sim.model.grains();
    let mut row: SeriesRow = vec![None; COLUMNS.len()];
    let set = |row: &mut SeriesRow, name: &str, v: f64| {
        let c = COLUMNS.iter().position(|c| *c == name).expect("known column");
        row[c] = Some(v);
    };
    set(&mut row, "time", time);
    set(&mut row, "step", steps as f64);
    set(&mut row, "dt", dt);
    set(&mut row, "wall_seconds", wall);
    if let Some(g) = grains {
        let m = pack_means(&g.grains);
        set(&mut row, "mean_particle_speed", m.speed);
        set(&mut row, "mean_normal_contact_force", m.normal_contact_force);
        set(&mut row, "mean_dislocation", m.dislocation);
        set(&mut row, "max_dislocation", m.max_dislocation);
        set(&mut row, "kinetic_energy", g.grains.kinetic_energy());
        set(&mut row, "contacts", g.contact_count() as f64);
        set(&mut row, "dem_steps", g.steps as f64);
        set(&mut row, "grains_lost", faults::grains_lost(case, block, &g.grains) as f64);
        if sim.model.is_coupled() {
            set(&mut row, "mean_drag", m.external_force);
        }
    }
    if let Some(f) = sim.model.flow() {
        if let Some(p) = injection_pressure(&f.dom, &f.p) {
            set(&mut row, "injection_pressure", p);
        }
        set(&mut row, "max_speed", max_speed(&f.dom, &f.u));
        if f.two_phase.is_some() {
            // Expected: the start volume plus what the inlets injected, less what left through
            // the outlets.
            let v = f.phase_volume();
            let out = f.phase1_outflow();
            let expected = sim.phase1.0 + sim.phase1.1 * time;
            set(&mut row, "invading_volume", v);
            set(&mut row, "volume_error", (v + out - expected) / expected.max(f64::MIN_POSITIVE));
            set(&mut row, "phase1_outflow", out);
            set(&mut row, "volume_relocated", f.relocated_volume() / expected.max(f64::MIN_POSITIVE));
        }
        if let Some(d) = sim.model.max_divergence() {
            set(&mut row, "max_divergence", d);
        }
        set(&mut row, "max_cfl", sim.row_cfl);
        if let Some(st) = &sim.last {
            set(&mut row, "pressure_iterations", st.pressure.iterations as f64);
            set(&mut row, "viscous_iterations", st.viscous.iter().map(|v| v.iterations as f64).sum());
        }
    }
    row
}

/// How a run ended.
#[derive(Debug, Clone)]
pub enum RunEnd {
    /// It reached `time.end`; what summary.json holds.
    Finished(Box<RunSummary>),
    /// A signal stopped it after a whole step; the state is in the checkpoint.
    Interrupted {
        /// The signal's number (2 SIGINT, 15 SIGTERM).
        signal: usize,
        /// Simulated time reached, s.
        time: f64,
        /// Steps taken.
        steps: u64,
        /// The checkpoint to restart from.
        checkpoint: PathBuf,
    },
}

/// Run a loaded case, writing the run folder `out`, to its end.
pub fn run_case(loaded: &LoadedCase, out: &Path, obs: &mut dyn RunObserver) -> Result<RunSummary, CaseError> {
    match run_case_until(loaded, out, obs, &AtomicUsize::new(0))? {
        RunEnd::Finished(s) => Ok(*s),
        RunEnd::Interrupted { .. } => unreachable!("nothing raises the stop flag"),
    }
}

/// Run a loaded case, writing the run folder `out`; a nonzero `stop` (a signal's number, set by
/// a handler) ends it after the current step with a checkpoint.
pub fn run_case_until(
    loaded: &LoadedCase,
    out: &Path,
    obs: &mut dyn RunObserver,
    stop: &AtomicUsize,
) -> Result<RunEnd, CaseError> {
    let case = &loaded.case;
    for sub in ["fields", "particles", "images", "plots"] {
        let p = out.join(sub);
        std::fs::create_dir_all(&p).map_err(io(&p))?;
    }
    let p = out.join("case.toml");
    write_atomic(&p, case_to_toml(case).as_bytes()).map_err(io(&p))?;

    let model = build_model(loaded, obs)?;
    // Phase 1 at the start, counted once the grains are in (their cells are not fluid).
    let phase1 = match model.flow() {
        Some(f) if f.two_phase.is_some() => {
            let injected: f64 = case.inlet.iter().filter(|i| i.phase == 1).map(|i| i.flow_rate).sum();
            (f.phase_volume(), injected)
        }
        _ => (0.0, 0.0),
    };
    let mut sim = Sim {
        model,
        last: None,
        monitors: Monitors::default(),
        row_cfl: 0.0,
        breakthrough: None,
        phase1,
        paths: PathScratch::default(),
    };
    if let Some(g) = sim.model.grains_mut() {
        g.refresh_forces();
    }
    let series = SeriesWriter::create(&out.join("series.csv")).map_err(io(&out.join("series.csv")))?;
    let mut w = Writer::new(case, out, series, Vec::new(), 0);
    let dt = sim.model.next_dt(case.time.dt);
    let row = row_of(case, &w.block, dt, &sim, 0.0);
    w.output(case, &sim, row, 0.0)?;
    let next_checkpoint = case.output.checkpoint_interval.unwrap_or(f64::INFINITY);
    let driver = Drive { next_output: case.output.interval, next_checkpoint, wall_before: 0.0 };
    drive(loaded, out, sim, w, driver, obs, stop)
}

/// Continue the run in `dir` from its checkpoint. `overrides` may change `time.end` and the
/// `output` keys only (the model is the checkpoint's).
pub fn restart_case(
    dir: &Path,
    overrides: &[String],
    obs: &mut dyn RunObserver,
    stop: &AtomicUsize,
) -> Result<RunEnd, CaseError> {
    let path = checkpoint::checkpoint_path(dir);
    let snap = checkpoint::read(&path)?;
    for arg in overrides {
        let key = arg.split_once('=').map(|(k, _)| k.trim()).unwrap_or(arg);
        if key != "time.end" && !key.starts_with("output.") {
            return Err(CaseError::Override {
                arg: arg.clone(),
                message: "a restart continues the checkpoint's model; only time.end and output.* may change".into(),
            });
        }
    }
    let mut case = parse_case(&snap.case_toml, &dir.join("case.toml"), overrides)?;
    case.resolve_defaults();
    validate(&case, &snap.base_dir)?;
    let loaded = LoadedCase { case, base_dir: snap.base_dir, path: dir.join("case.toml") };
    let case = &loaded.case;
    if case.time.end < snap.model.time() {
        return Err(CaseError::invalid(
            "time.end",
            case.time.end,
            format!("at least the checkpoint's time, {:e} s", snap.model.time()),
        ));
    }
    for sub in ["fields", "particles", "images", "plots"] {
        let p = dir.join(sub);
        std::fs::create_dir_all(&p).map_err(io(&p))?;
    }
    let p = dir.join("case.toml");
    write_atomic(&p, case_to_toml(case).as_bytes()).map_err(io(&p))?;
    // The run goes on from before the end these describe (a fault, or an earlier end time).
    for stale in ["fault.json", "summary.json"] {
        let p = dir.join(stale);
        if p.exists() {
            std::fs::remove_file(&p).map_err(io(&p))?;
        }
    }
    let d = snap.driver;
    let series = SeriesWriter::resume(&dir.join("series.csv"), d.rows).map_err(io(&dir.join("series.csv")))?;
    let w = Writer::new(case, dir, series, d.pvd, d.count);
    let sim = Sim {
        model: snap.model,
        last: d.last,
        monitors: d.monitors,
        row_cfl: d.row_cfl,
        breakthrough: d.breakthrough,
        phase1: d.phase1,
        paths: PathScratch::default(),
    };
    let driver = Drive { next_output: d.next_output, next_checkpoint: d.next_checkpoint, wall_before: d.wall };
    drive(&loaded, dir, sim, w, driver, obs, stop)
}

/// The driver's clocks that a checkpoint carries.
struct Drive {
    next_output: f64,
    next_checkpoint: f64,
    /// Wall seconds of earlier sessions of this run.
    wall_before: f64,
}

/// The driver's bookkeeping of the current state.
fn driver_state(sim: &Sim, w: &Writer, d: &Drive, wall: f64) -> DriverState {
    DriverState {
        last: sim.last,
        phase1: sim.phase1,
        rows: w.series.rows.clone(),
        pvd: w.pvd.clone(),
        count: w.count,
        next_output: d.next_output,
        next_checkpoint: d.next_checkpoint,
        wall,
        monitors: sim.monitors,
        row_cfl: sim.row_cfl,
        breakthrough: sim.breakthrough,
    }
}

/// Write the checkpoint of the current state; its size in bytes.
fn save(loaded: &LoadedCase, out: &Path, sim: &Sim, w: &Writer, d: &Drive, wall: f64) -> Result<u64, CaseError> {
    let state = driver_state(sim, w, d, wall);
    let path = checkpoint::checkpoint_path(out);
    checkpoint::write(&path, &case_to_toml(&loaded.case), &loaded.base_dir, &sim.model, &state)
}

/// True when phase 1 has reached an outlet of a two-phase flow: joined to an inlet by a path,
/// or a cell's volume of it gone out through the outlets.
fn reached_outlet(model: &Model, scratch: &mut PathScratch) -> bool {
    match model.flow() {
        Some(f) => f.two_phase.as_ref().is_some_and(|tp| {
            phase1_left(&f.dom, f.phase1_body_outflow())
                || phase1_path_to_outlet(&f.dom, &tp.c, |c| f.colour_counts(c), scratch)
        }),
        None => false,
    }
}

/// A fault: the diagnostic goes to fault.json, the last checkpoint (the last good state) stays
/// as it is, and the error says where both are.
fn stop_on_fault(out: &Path, fault: Fault, checkpoint: Option<PathBuf>) -> CaseError {
    let diag = out.join("fault.json");
    let written = serde_json::to_string_pretty(&fault)
        .map_err(std::io::Error::other)
        .and_then(|text| write_atomic(&diag, text.as_bytes()))
        .map(|_| diag);
    CaseError::Fault { fault: Box::new(fault), checkpoint, diagnostic: written.ok() }
}

/// The time loop, from wherever `sim` stands to `time.end` or a stop.
fn drive(
    loaded: &LoadedCase,
    out: &Path,
    mut sim: Sim,
    mut w: Writer,
    mut d: Drive,
    obs: &mut dyn RunObserver,
    stop: &AtomicUsize,
) -> Result<RunEnd, CaseError> {
    let case = &loaded.case;
    let start = Instant::now();
    let wall = |start: &Instant| d.wall_before + start.elapsed().as_secs_f64();
    let end = case.time.end;
    obs.start(end);
    let fixed_dt = case.time.dt;
    let mut dt = sim.model.next_dt(fixed_dt);
    let interval = case.output.interval;
    // Rows of series.csv between outputs: the next one a series interval after the last row,
    // written at the first step that reaches it (steps are not shortened for rows: a short
    // step would hold the next ones back by the step's growth limit).
    let row_interval = case.output.series_interval;
    let last_row = w.series.rows.last().and_then(|r| r[0]).unwrap_or(0.0);
    let mut next_row = row_interval.map_or(f64::MAX, |every| last_row + every);
    let mut last_report = Instant::now();
    let mut last_checkpoint = Instant::now();
    // Without an interval of their own, checkpoints come with every output; a fresh run
    // writes one at its start, so that a fault always leaves a good state behind.
    let o = &case.output;
    let with_outputs = o.checkpoint_interval.is_none() && o.checkpoint_wall_interval.is_none();
    let ckpt = checkpoint::checkpoint_path(out);
    let mut state_bytes = std::fs::metadata(&ckpt).map(|m| m.len()).unwrap_or(0);
    // Wall time spent writing outputs and checkpoints, s (summary.json's stage_seconds).
    let mut output_seconds = 0.0;
    if state_bytes == 0 {
        let clock = Instant::now();
        state_bytes = save(loaded, out, &sim, &w, &d, wall(&start))?;
        output_seconds += clock.elapsed().as_secs_f64();
    }
    while sim.model.time() < end * (1.0 - 1e-12) {
        let time = sim.model.time();
        dt = sim.model.next_dt(fixed_dt);
        // Land exactly on output times and on the end time.
        let h = dt.min(end - time).min((d.next_output - time).max(1e-3 * dt));
        // Grains alone: the whole steps that fit before the next output go in one fused run
        // (at most `GRAIN_BATCH`, so the progress report and the divergence check still come).
        let batch = if sim.model.batches() && h == dt {
            let room = (d.next_output.min(next_row).min(end) - time) / dt;
            (room.floor() as usize).clamp(1, GRAIN_BATCH)
        } else {
            1
        };
        let speed = sim.model.flow().map(|f| max_speed(&f.dom, &f.u)).unwrap_or(0.0);
        let cfl = faults::step_cfl(speed, h, w.block.h);
        sim.last = sim.model.advance(h, batch).or(sim.last);
        sim.row_cfl = sim.row_cfl.max(cfl);
        let m = &mut sim.monitors;
        m.max_cfl = m.max_cfl.max(cfl);
        if let Some(st) = &sim.last {
            m.max_pressure_iterations = m.max_pressure_iterations.max(st.pressure.iterations);
            m.max_viscous_iterations = m.max_viscous_iterations.max(st.viscous.iter().map(|v| v.iterations).sum());
        }
        let (time, steps) = (sim.model.time(), sim.model.steps());
        if sim.breakthrough.is_none() && reached_outlet(&sim.model, &mut sim.paths) {
            sim.breakthrough = Some(time);
        }
        let stop_here = case.time.stop_at_breakthrough && sim.breakthrough.is_some();
        if let Some(fault) = faults::detect(case, &w.block, &sim.model, cfl, sim.last.as_ref()) {
            obs.finish();
            // What the run reached is kept: summary.json with the fault in it, and the plots.
            let ended = Ended { wall: wall(&start), output_seconds, state_bytes };
            write_summary(loaded, out, &sim, &w, ended, Some(&fault))?;
            return Err(stop_on_fault(out, fault, ckpt.exists().then(|| ckpt.clone())));
        }
        let output_due = time >= d.next_output * (1.0 - 1e-9) || time >= end * (1.0 - 1e-12) || stop_here;
        let row_due = time >= next_row * (1.0 - 1e-9);
        if output_due || row_due {
            let row = row_of(case, &w.block, h, &sim, wall(&start));
            let col = |name: &str| COLUMNS.iter().position(|c| *c == name).and_then(|c| row[c]);
            let m = &mut sim.monitors;
            m.max_volume_error = m.max_volume_error.max(col("volume_error").map(f64::abs).unwrap_or(0.0));
            m.max_divergence = m.max_divergence.max(col("max_divergence").unwrap_or(0.0));
            m.grains_lost = m.grains_lost.max(col("grains_lost").unwrap_or(0.0) as usize);
            sim.row_cfl = 0.0;
            let clock = Instant::now();
            if output_due {
                w.output(case, &sim, row, time)?;
            } else {
                w.row(row)?;
            }
            output_seconds += clock.elapsed().as_secs_f64();
            while d.next_output <= time * (1.0 + 1e-9) {
                d.next_output += interval;
            }
            if let Some(every) = row_interval {
                while next_row <= time * (1.0 + 1e-9) {
                    next_row += every;
                }
            }
        }
        let signal = stop.load(Ordering::Relaxed);
        let by_time = time >= d.next_checkpoint * (1.0 - 1e-9);
        let by_wall =
            case.output.checkpoint_wall_interval.is_some_and(|s| last_checkpoint.elapsed().as_secs_f64() >= s);
        if signal != 0 || by_time || by_wall || (with_outputs && output_due) {
            if let Some(every) = case.output.checkpoint_interval {
                while d.next_checkpoint <= time * (1.0 + 1e-9) {
                    d.next_checkpoint += every;
                }
            }
            let clock = Instant::now();
            state_bytes = save(loaded, out, &sim, &w, &d, wall(&start))?;
            output_seconds += clock.elapsed().as_secs_f64();
            last_checkpoint = Instant::now();
            if signal != 0 {
                obs.finish();
                return Ok(RunEnd::Interrupted { signal, time, steps, checkpoint: ckpt });
            }
        }
        if last_report.elapsed().as_secs_f64() > 0.1 {
            obs.progress(time, h, steps);
            last_report = Instant::now();
        }
        if stop_here {
            break;
        }
    }
    let (time, steps) = (sim.model.time(), sim.model.steps());
    obs.progress(time, dt, steps);
    obs.finish();
    let summary =
        write_summary(loaded, out, &sim, &w, Ended { wall: wall(&start), output_seconds, state_bytes }, None)?;
    Ok(RunEnd::Finished(Box::new(summary)))
}

/// How the time loop ended, for summary.json.
struct Ended {
    /// Wall time of the run, restarts included, s.
    wall: f64,
    /// Wall time spent writing outputs and checkpoints, s.
    output_seconds: f64,
    /// Size of the last checkpoint, bytes.
    state_bytes: u64,
}

/// Write summary.json (and the plots) for the state `sim` has reached. After a `fault` the
/// summary holds it; the metrics of the end state (fracture, displacement, the invasion
/// pattern) are left out when the fault is a value that is not finite, whose fields they
/// would read.
fn write_summary(
    loaded: &LoadedCase,
    out: &Path,
    sim: &Sim,
    w: &Writer,
    ended: Ended,
    fault: Option<&Fault>,
) -> Result<RunSummary, CaseError> {
    let case = &loaded.case;
    let (time, steps) = (sim.model.time(), sim.model.steps());
    let state = fault.is_none_or(|f| f.value.is_finite());
    let grains = sim.model.grains().filter(|_| state);
    let invasion = sim
        .model
        .flow()
        .filter(|_| state)
        .and_then(|f| invasion(f, sim.model.grains().map(|g| &g.grains), case.output.view));
    let mut summary = RunSummary {
        name: case.name.clone(),
        steps,
        dem_steps: sim.model.grains().map(|g| g.steps).unwrap_or(0),
        wall_seconds: ended.wall,
        monitors: sim.monitors,
        peak_memory_bytes: crate::memory::peak_resident_bytes(),
        state_bytes: ended.state_bytes,
        cells: w.block.cells(),
        particles: sim.model.grains().map(|g| g.grains.len()).unwrap_or(0),
        end_time: time,
        breakthrough_time: sim.breakthrough,
        fracture_percent: grains.map(|g| fracture_percent(case, &w.block, &w.mask, &g.grains)),
        displaced_percent: grains.map(|g| displaced_percent(&g.grains)),
        displacement_efficiency: invasion.as_ref().map(|v| v.efficiency),
        fractal_dimension: invasion.as_ref().and_then(|v| v.fractal.as_ref().map(|f| f.0)),
        fractal_box_sizes: invasion.as_ref().and_then(|v| v.fractal.as_ref().map(|f| f.1.clone())),
        finger_width: invasion.as_ref().and_then(|v| v.finger_width),
        final_values: Default::default(),
        stage_seconds: match &sim.model {
            Model::Coupled(c) if sim.model.is_coupled() => {
                let mut stages: BTreeMap<String, f64> =
                    c.seconds.named().iter().map(|(name, s)| (name.to_string(), *s)).collect();
                stages.insert("output".into(), ended.output_seconds);
                Some(stages)
            }
            _ => None,
        },
        fault: fault.cloned(),
    };
    if let Some(last) = w.series.rows.last() {
        summary.set_final(last);
    }
    let p = out.join("summary.json");
    write_atomic(&p, serde_json::to_string_pretty(&summary).unwrap_or_default().as_bytes()).map_err(io(&p))?;
    if case.output.plots {
        write_plots(out, &w.series.rows)?;
    }
    Ok(summary)
}

/// One PNG per series column that holds values (time, step and wall_seconds excepted).
pub fn write_plots(out: &Path, rows: &[SeriesRow]) -> Result<Vec<PathBuf>, CaseError> {
    let dir = out.join("plots");
    std::fs::create_dir_all(&dir).map_err(io(&dir))?;
    let mut written = Vec::new();
    for (c, name) in COLUMNS.iter().enumerate().skip(1) {
        if matches!(*name, "step" | "wall_seconds" | "dem_steps") {
            continue;
        }
        let p = dir.join(format!("{name}.png"));
        if write_series_plot(&p, name, rows, c)
            .map_err(|e| CaseError::Write { path: p.clone(), cause: std::io::Error::other(e) })?
        {
            written.push(p);
        }
    }
    Ok(written)
}
