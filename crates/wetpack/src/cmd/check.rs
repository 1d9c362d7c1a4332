//! `wetpack check`: validate a case and print what a run would need.

use std::path::Path;
use std::process::ExitCode;
use wetpack_case::build::coupled::coupling_params;
use wetpack_case::build::grains::build_grains;
use wetpack_case::run::block_of;
use wetpack_couple::system::coupled_capillary_damping;
use wetpack_couple::Mobility;
use wetpack_fluid::gap::resolved_gap_mode;
use wetpack_fluid::timestep::{capillary_dt, CapillaryDamping};

/// Cells per grain diameter below which `check` warns.
const RESOLUTION_WARNING: f64 = 8.0;

/// Print the case summary; exit 2 (through the error path) on a bad case.
pub fn check(case: &Path, set: &[String]) -> anyhow::Result<ExitCode> {
    let loaded = match wetpack_case::load_case(case, set) {
        Ok(l) => l,
        Err(e) => {
            eprintln!("error: {e}");
            return Ok(ExitCode::from(2));
        }
    };
    let c = &loaded.case;
    let block = block_of(c)?;
    let grains = match build_grains(c, &loaded.base_dir) {
        Ok(g) => g,
        Err(e) => {
            eprintln!("error: {e}");
            return Ok(ExitCode::from(2));
        }
    };
    println!("case            {} ({})", c.name, case.display());
    println!(
        "cells           {} x {} x {} = {} (h = {:e} m{})",
        block.n[0],
        block.n[1],
        block.n[2],
        block.cells(),
        block.h,
        if block.is_2d() { ", 2D" } else { "" }
    );
    if let Some(gap) = c.domain.averaged_gap() {
        println!("gap model       averaged, plates {gap:e} m apart (one layer of cells stands for the gap)");
    }
    let ng = grains.as_ref().map(|g| g.system.grains.len()).unwrap_or(0);
    println!("grains          {ng}");
    if let (Some(g), Some(_)) = (&grains, &c.fluids) {
        let r = &g.system.grains.radius;
        let d_min = 2.0 * r.iter().cloned().fold(f64::MAX, f64::min) / block.h;
        let d_max = 2.0 * r.iter().cloned().fold(0.0, f64::max) / block.h;
        if !r.is_empty() {
            println!(
                "grain cells     {d_min:.1} to {d_max:.1} cells per diameter (coupling.mode = {:?})",
                c.coupling.mode
            );
            if d_min < RESOLUTION_WARNING && c.coupling.mode != wetpack_case::schema::CouplingMode::None {
                println!(
                    "warning         the smallest grain spans {d_min:.1} cells; below {RESOLUTION_WARNING} the drag and the contact line on it are poorly resolved"
                );
            }
        }
    }
    let mem = wetpack_case::memory::estimate(c, ng);
    println!("memory estimate {:.1} MiB ({:.0} bytes per cell)", mem.bytes / (1024.0 * 1024.0), mem.per_cell);
    if let Err(e) = wetpack_case::build::fits_this_machine(c, ng) {
        eprintln!("error: {e}");
        return Ok(ExitCode::from(2));
    }
    if let Some(g) = &grains {
        if let Some(est) = g.estimates {
            println!(
                "grain dt        {:e} s (Rayleigh time {:e} s; 20 % is {:e} s)",
                g.dt, est.rayleigh, est.recommended
            );
            println!("hertz contact   {:e} s at 1 m/s impact", est.hertz);
            if est.too_large(g.dt) {
                println!("warning         time.dem_dt exceeds 20 % of the Rayleigh time");
            }
        }
        println!("grain steps     {:.0} to time.end", (c.time.end / g.dt).ceil());
    }
    if let Some(f) = &c.fluids {
        if f.surface_tension > 0.0 {
            let (density, viscosity) =
                ([f.invading.density, f.defending.density], [f.invading.viscosity, f.defending.viscosity]);
            // The coupled step (CoupledSystem::stable_dt).
            let params = coupling_params(c);
            let resolved = c.domain.resolved_gap().then(|| resolved_gap_mode(block.global_n[2], block.h));
            let grid =
                CapillaryDamping::of_grid(c.solver.theta(true), c.domain.averaged_gap(), resolved, block.is_2d());
            let damping = if c.grains.is_some() && params.mobility != Mobility::Uncoupled {
                let plates = c.grains.as_ref().and_then(|g| g.plate_friction).is_some_and(|m| m > 0.0);
                coupled_capillary_damping(grid, params.implicit, params.mobility, plates)
            } else {
                grid
            };
            let dt_cap = capillary_dt(block.h, density, viscosity, f.surface_tension, damping);
            let law = match damping {
                CapillaryDamping { plates: Some(_), .. } => {
                    "dt_f + sqrt(dt_f^2 + dt_c^2): the plates' friction, dt_f = 3 (mu1 + mu2) h^3 / (2 pi b^2 sigma)"
                }
                CapillaryDamping { resolved_plates: Some(_), .. } => {
                    "dt_f + sqrt(dt_f^2 + dt_c^2): the resolved plates' friction, dt_f = lambda (mu1 + mu2) h^3 / (8 pi sigma)"
                }
                CapillaryDamping { viscous, .. } if viscous > 0.0 => {
                    "dt_f + sqrt(dt_f^2 + dt_c^2): the viscosity, dt_f = (2 theta - 1) 8 (mu1 + mu2) h / (pi^3 sigma)"
                }
                _ => "sqrt((rho1 + rho2) h^3 / (2 pi sigma))",
            };
            println!("capillary dt    {dt_cap:e} s ({law})");
        }
        println!("dt max          {:e} s, CFL {}", c.time.dt_max, c.time.cfl);
    }
    println!("ok");
    Ok(ExitCode::SUCCESS)
}
