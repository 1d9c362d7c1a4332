//! Every fault the driver checks after a step, provoked on a real model built from a shipped
//! case: the detector names the quantity, the place and the value.

use std::path::{Path, PathBuf};
use wetpack_case::build::build_model;
use wetpack_case::faults::{detect, Fault, Place};
use wetpack_case::model::Model;
use wetpack_case::run::{block_of, Silent};
use wetpack_case::{load_case, LoadedCase};
use wetpack_fluid::StepStats;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn model_of(case: &str) -> (LoadedCase, Model) {
    let loaded = load_case(&repo().join(case), &[]).unwrap();
    let model = build_model(&loaded, &mut Silent).unwrap();
    (loaded, model)
}

fn check(loaded: &LoadedCase, model: &Model, cfl: f64, stats: Option<&StepStats>) -> Option<Fault> {
    detect(&loaded.case, &block_of(&loaded.case).unwrap(), model, cfl, stats)
}

fn flow_mut(model: &mut Model) -> &mut wetpack_fluid::FlowSolver {
    match model {
        Model::Flow(f) => f,
        Model::Coupled(c) => &mut c.flow,
        Model::Grains(_) => panic!("no fluid"),
    }
}

#[test]
fn a_healthy_model_has_no_fault() {
    for case in ["cases/cavity.toml", "cases/injection.toml", "cases/collapse.toml", "cases/pack-injection.toml"] {
        let (loaded, model) = model_of(case);
        assert_eq!(check(&loaded, &model, 0.4, Some(&StepStats::default())), None, "{case}");
    }
}

#[test]
fn non_finite_fields_are_found_in_their_cell() {
    let (loaded, mut model) = model_of("cases/cavity.toml");
    let f = flow_mut(&mut model);
    let b = f.dom.block.clone();
    let id = b.idx(3, 4, 0);
    f.u[1][id] = f64::NAN;
    let fault = check(&loaded, &model, 0.1, None).expect("NaN velocity");
    assert_eq!(fault.quantity, "velocity_y");
    assert!(fault.value.is_nan());
    assert_eq!(fault.place, Place::Cell { index: [3, 4, 0], position: b.centre(3, 4, 0) });

    let f = flow_mut(&mut model);
    f.u[1][id] = 0.0;
    f.p[b.idx(10, 2, 0)] = f64::INFINITY;
    let fault = check(&loaded, &model, 0.1, None).expect("infinite pressure");
    assert_eq!((fault.quantity.as_str(), fault.value), ("pressure", f64::INFINITY));
    assert!(matches!(fault.place, Place::Cell { index: [10, 2, 0], .. }));
    assert!(fault.to_string().contains("cell (10, 2, 0)"), "{fault}");
}

#[test]
fn colour_outside_its_bounds_is_a_fault() {
    let (loaded, mut model) = model_of("cases/injection.toml");
    let f = flow_mut(&mut model);
    let id = f.dom.block.idx(50, 20, 0);
    let tp = f.two_phase.as_mut().unwrap();
    tp.c[id] = 1.0 + 2e-9;
    let fault = check(&loaded, &model, 0.1, None).expect("overshoot");
    assert_eq!(fault.quantity, "colour");
    assert!(matches!(fault.place, Place::Cell { index: [50, 20, 0], .. }));
    flow_mut(&mut model).two_phase.as_mut().unwrap().c[id] = -0.5e-9;
    assert_eq!(check(&loaded, &model, 0.1, None), None, "within the slack of 1e-9");
    flow_mut(&mut model).two_phase.as_mut().unwrap().c[id] = -0.01;
    assert_eq!(check(&loaded, &model, 0.1, None).unwrap().value, -0.01);
}

#[test]
fn a_step_above_the_cfl_limit_is_a_fault() {
    let (loaded, model) = model_of("cases/injection.toml");
    assert_eq!(check(&loaded, &model, 0.5, None), None);
    // A step the stepper chose at the default limit (time.cfl = 0.5) reads back within
    // round-off of it, sometimes above: never a fault.
    let h = 1e-4;
    let mut above = 0;
    for k in 0..2000 {
        let speed = 1e-3 * (1.0 + 0.37 * k as f64);
        let dt = wetpack_fluid::timestep::next_dt(h, speed, 0.5, 1.0, f64::MAX, 1.2, None);
        let cfl = wetpack_case::faults::step_cfl(speed, dt, h);
        above += usize::from(cfl > 0.5);
        assert_eq!(check(&loaded, &model, cfl, None), None, "speed {speed}: cfl {cfl}");
    }
    assert!(above > 0, "no speed read back above the limit: the round-off case is not exercised");
    let fault = check(&loaded, &model, 0.51, None).expect("two-phase limit 0.5");
    assert_eq!((fault.quantity.as_str(), fault.value), ("cfl", 0.51));
    let (loaded, model) = model_of("cases/cavity.toml");
    assert_eq!(check(&loaded, &model, 0.9, None), None, "single phase: limit 1");
    assert_eq!(check(&loaded, &model, 1.1, None).unwrap().quantity, "cfl");
    assert_eq!(check(&loaded, &model, f64::NAN, None).unwrap().quantity, "cfl");
}

#[test]
fn solves_that_stop_at_their_iteration_limit_are_faults() {
    let (loaded, model) = model_of("cases/injection.toml");
    let mut st = StepStats::default();
    st.pressure.iterations = 200;
    st.pressure.final_residual = 3e-4;
    let fault = check(&loaded, &model, 0.1, Some(&st)).expect("pressure");
    assert_eq!((fault.quantity.as_str(), fault.value), ("pressure_solve_residual", 3e-4));
    assert!(fault.allowed.contains("200 iterations"));
    st.pressure.converged = true;
    st.viscous[1].iterations = 1000;
    st.viscous[1].final_residual = 1e-3;
    assert_eq!(check(&loaded, &model, 0.1, Some(&st)).unwrap().quantity, "viscous_solve_residual");
    st.viscous[1].converged = true;
    assert_eq!(check(&loaded, &model, 0.1, Some(&st)), None);
}

fn grains_mut(model: &mut Model) -> &mut wetpack_dem::DemSystem {
    model.grains_mut().expect("grains")
}

#[test]
fn broken_grains_are_named_by_their_id() {
    let (loaded, mut model) = model_of("cases/collapse.toml");
    let g = &mut grains_mut(&mut model).grains;
    let i = 7;
    let id = g.id[i];
    g.vel[i][1] = f64::NAN;
    let fault = check(&loaded, &model, 0.0, None).expect("NaN grain velocity");
    assert_eq!(fault.quantity, "grain_velocity");
    assert!(matches!(fault.place, Place::Grain { id: gid, .. } if gid == id));

    // Outside the cylinder of radius 0.05 m centred at (0.05, 0.05): 1 mm beyond the rim.
    let g = &mut grains_mut(&mut model).grains;
    g.vel[i][1] = 0.0;
    g.pos[i] = [0.05, 0.101, g.pos[i][2]];
    let fault = check(&loaded, &model, 0.0, None).expect("escaped");
    assert_eq!(fault.quantity, "grain_outside_domain");
    assert!((fault.value - 1e-3).abs() < 1e-12, "{}", fault.value);
    assert!(fault.to_string().contains(&format!("grain {id}")), "{fault}");
}

#[test]
fn a_contact_deeper_than_a_fifth_of_the_radius_is_a_fault() {
    let (loaded, mut model) = model_of("cases/collapse.toml");
    let dem = grains_mut(&mut model);
    // Push grain b onto grain a along x by 30 % of the radius beyond touching; rebuild the
    // neighbour list as a step would.
    let (a, b) = (10, 11);
    let g = &mut dem.grains;
    let r = g.radius[a].min(g.radius[b]);
    let d = g.radius[a] + g.radius[b] - 0.3 * r;
    g.pos[b] = [g.pos[a][0] + d, g.pos[a][1], g.pos[a][2]];
    dem.refresh_forces();
    let fault = check(&loaded, &model, 0.0, None).expect("deep contact");
    assert_eq!(fault.quantity, "grain_overlap");
    assert!((fault.value - 0.3).abs() < 1e-9, "{}", fault.value);
    // The message names the keys that answer a fast collision and a steady load.
    let text = fault.to_string();
    assert!(text.contains("time.dem_dt") && text.contains("grains.material.young"), "{text}");
}
