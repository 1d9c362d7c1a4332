//! `wetpack validate`: the verification table.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::OnceLock;
use wetpack_case::output::plot::{write_curves, write_series_plot, Curve, Labels};
use wetpack_couple::verification as couple;
use wetpack_dem::verification as dem;
use wetpack_fluid::verification as flow;
use wetpack_verify::Check;

type Case = (&'static str, fn() -> Vec<Check>);

/// Cases of the default run (seconds to a minute or two each).
const FAST: &[Case] = &[
    ("chung_ooi_1", dem::chung_ooi_1),
    ("chung_ooi_2", dem::chung_ooi_2),
    ("chung_ooi_3", dem::chung_ooi_3),
    ("chung_ooi_4", dem::chung_ooi_4),
    ("incline", dem::incline),
    ("wall_and_disk_contacts", dem::wall_and_disk_contacts),
    ("poiseuille_plane", flow::plane_poiseuille),
    ("poiseuille_duct", flow::square_duct),
    ("taylor_green", flow::taylor_green),
    ("cavity_re100", cavity_re100),
    ("hele_shaw_radial", flow::hele_shaw_radial),
    ("hele_shaw_averaged_radial", flow::gap::radial_averaged_checks),
    ("hele_shaw_front", flow::gap::strip_front_checks),
    ("plate_capillary_wave", flow::gap::plate_capillary_wave_checks),
    ("saffman_taylor", saffman_taylor_fast),
    ("sessile_mask_averaged", flow::wetting::sessile_on_mask_averaged),
    ("reversed_vortex", flow::reversed_vortex),
    ("zalesak", flow::zalesak),
    ("laplace_2d", flow::laplace_pressure_2d),
    ("static_drop_water_air", flow::static_drop_water_air),
    ("static_drop_popinet", flow::static_drop_popinet),
    ("static_drop_3d", flow::drops::static_drop_3d_checks),
    ("sessile_2d", flow::wetting::sessile_2d),
    ("sessile_mask_2d", flow::wetting::sessile_on_mask),
    ("sessile_thin_3d", flow::wetting::sessile_3d_30),
    ("capillary_rise", flow::wetting::capillary_rise_checks),
    ("wetting_window", flow::apparent::pinning_window),
    ("capillary_wave", flow::capillary_wave::capillary_wave_checks),
    ("hysing_case2", flow::bubble::hysing_case2_checks),
    ("capillary_step", flow::capillary_step::capillary_step_checks),
    ("hydrostatic", couple::hydrostatic::hydrostatic_checks),
    ("zick_homsy", couple::arrays::zick_homsy_16),
    ("hele_shaw_disk", couple::hele_shaw::hele_shaw_disk),
    ("carried_disk_averaged", couple::hele_shaw::carried_disk_checks),
    ("neutral_sphere", couple::neutral::neutral_sphere_checks),
    ("ten_cate", couple::settling::ten_cate_coarse),
    ("floating_disk", couple::floating::floating_disk_checks),
    ("floating_disk_averaged", floating_disk_averaged),
    ("floating_disk_drift", couple::floating::equilibrium_drift_checks),
    ("floating_disk_held", couple::floating::held_equilibrium_checks),
    ("floating_disk_placed", floating_disk_placed),
    ("floating_sphere", couple::floating::floating_sphere_checks),
];

/// Fine or long cases, run with `--full`.
const FULL: &[Case] = &[
    ("cavity_re1000", cavity_re1000),
    ("sessile_3d", flow::wetting::sessile_3d),
    ("zick_homsy_fine", couple::arrays::zick_homsy_32),
    ("rotating_sphere", couple::rotating::rotating_sphere_checks),
    ("ten_cate_fine", ten_cate_fine),
    ("ten_cate_e1_convergence", couple::settling::ten_cate_e1_convergence),
    ("drop_on_disk", couple::grain_drop::drop_on_disk_checks),
    ("drop_on_sphere", couple::grain_drop::drop_on_sphere_checks),
    ("wetting_sweep_2d_water_oil", wetting_sweep_water_oil),
    ("wetting_sweep_2d_equal", wetting_sweep_equal),
    ("saffman_taylor_curve", saffman_taylor_curve),
    ("floating_disk_placed_extreme", floating_disk_placed_extreme),
    ("capillary_bridge", couple::bridge::bridge_checks),
];

/// The Saffman-Taylor finger at one 1/B (a minute).
fn saffman_taylor_fast() -> Vec<Check> {
    flow::gap::saffman_taylor_checks(&[70.0])
}

/// The Saffman-Taylor finger at three 1/B, run side by side (two to three minutes on 2 cores);
/// with `--plots`, the measured widths on McLean & Saffman's curve as `saffman_taylor.png`.
fn saffman_taylor_curve() -> Vec<Check> {
    use flow::analytic::finger::{mclean_saffman, FingerSpeed};
    let inverse_b = [50.0, 70.0, 100.0];
    let mut rows = flow::gap::saffman_taylor_checks(&inverse_b);
    if let Some(dir) = PLOTS.get() {
        let curve = (0..=24)
            .map(|k| 40.0 * 3f64.powf(k as f64 / 24.0))
            .filter_map(|ib| mclean_saffman(ib, FingerSpeed::Mean, 40).map(|f| (ib, f.mean_width(0.5, 1.5))))
            .collect();
        let measured = inverse_b.iter().zip(&rows).map(|(&ib, c)| (ib, c.value)).collect();
        let labels = Labels {
            title: "Saffman-Taylor finger: width 0.5-1.5 W behind the tip",
            x: "1/B = 12 mu V W^2 / (sigma b^2), V the mean speed",
            y: "lambda",
        };
        let curves = [
            Curve { label: "McLean & Saffman (1981), computed", points: curve },
            Curve { label: "gap-averaged model, 32 cells across W", points: measured },
        ];
        if let Err(e) = write_curves(&dir.join("saffman_taylor.png"), &labels, &curves) {
            rows.push(Check::at_most("saffman_taylor_plot", &e, 1.0, 0.0));
        }
    }
    rows
}

/// The free disk from two more placements on the cells, at 60 and 120 degrees.
fn floating_disk_placed() -> Vec<Check> {
    couple::floating::placement_checks(&[60.0, 120.0])
}

/// The same at 30 and 150 degrees, where the disk does not come to rest (docs/method.md,
/// section 3, "Contact angle on grains and capillary forces").
fn floating_disk_placed_extreme() -> Vec<Check> {
    couple::floating::placement_checks(&[30.0, 150.0])
}

/// The floating disk in the gap-averaged model at the two extreme angles.
fn floating_disk_averaged() -> Vec<Check> {
    couple::floating::floating_disk_averaged_checks(&[30.0, 150.0])
}

/// Angles of the wetting sweeps: 10 to 170 degrees in steps of 5.
fn sweep_angles() -> Vec<f64> {
    (2..=34).map(|k| 5.0 * k as f64).collect()
}

/// The 2D sweep of apparent angles with the reference fluids; with `--plots`, the error
/// against the imposed angle from below and from above.
fn wetting_sweep_water_oil() -> Vec<Check> {
    wetting_sweep(flow::apparent::DropFluids::WaterInOil)
}

/// The same sweep with equal fluids.
fn wetting_sweep_equal() -> Vec<Check> {
    wetting_sweep(flow::apparent::DropFluids::Equal)
}

fn wetting_sweep(fluids: flow::apparent::DropFluids) -> Vec<Check> {
    let (mut rows, runs) = flow::apparent::sweep(2, &sweep_angles(), 16.0, fluids);
    if let Some(dir) = PLOTS.get() {
        let tag = rows.first().map_or_else(String::new, |c| c.case.clone());
        let side = |k: usize| runs.iter().skip(k).step_by(2).map(|&(t, _, a)| (t, a - t)).collect::<Vec<_>>();
        let band = |sign: f64| {
            sweep_angles().into_iter().map(|t| (t, sign * flow::apparent::angle_tolerance(t))).collect::<Vec<_>>()
        };
        let labels = Labels {
            title: "Sessile drops at rest, 16 cells per radius: apparent - imposed angle",
            x: "imposed contact angle (deg)",
            y: "apparent - imposed angle (deg)",
        };
        let curves = [
            Curve { label: "approached from below (started flatter)", points: side(0) },
            Curve { label: "approached from above (started steeper)", points: side(1) },
            Curve { label: "tolerance: 1 % or 0.5 degree", points: band(1.0) },
            Curve { label: "minus the tolerance", points: band(-1.0) },
        ];
        if let Err(e) = write_curves(&dir.join(format!("{tag}.png")), &labels, &curves) {
            rows.push(Check::at_most("wetting_sweep_plots", &e, 1.0, 0.0));
        }
    }
    rows
}

/// Where `--plots` writes the figures of the cases that draw them.
static PLOTS: OnceLock<PathBuf> = OnceLock::new();

/// ten Cate's sphere at 7.5 cells per diameter; with `--plots`, its height against time and
/// its settling speed against time with the largest speed measured in the box and the
/// unbounded terminal speed (like ten Cate's Fig. 6), as `ten_cate_E1_height.png`,
/// `ten_cate_E1_speed.png` and so on.
fn ten_cate_fine() -> Vec<Check> {
    let (h, tol) = couple::settling::TEN_CATE_FINE;
    let (mut rows, tracks) = couple::settling::ten_cate_runs(h, tol);
    if let Some(dir) = PLOTS.get() {
        for ((name, track), &(_, rho, mu, measured)) in tracks.into_iter().zip(&couple::settling::TEN_CATE) {
            let series: Vec<Vec<Option<f64>>> = track.iter().map(|&(t, z, _)| vec![Some(t), Some(z)]).collect();
            let path = dir.join(format!("ten_cate_{name}_height.png"));
            let height = write_series_plot(&path, &format!("ten Cate {name}: centre height (m)"), &series, 1);
            let span = [0.0, track.last().map_or(0.0, |t| t.0)];
            let level = |u: f64| span.iter().map(|&t| (t, u)).collect();
            let title = format!("ten Cate {name}: settling speed");
            let labels = Labels { title: &title, x: "time (s)", y: "settling speed (m/s)" };
            let curves = [
                Curve { label: "this run, 7.5 cells per diameter", points: track.iter().map(|t| (t.0, t.2)).collect() },
                Curve { label: "largest speed measured in the box", points: level(measured) },
                Curve {
                    label: "unbounded terminal speed (Abraham)",
                    points: level(couple::settling::unbounded_speed(rho, mu)),
                },
            ];
            let speed = write_curves(&dir.join(format!("ten_cate_{name}_speed.png")), &labels, &curves);
            for e in [height, speed].into_iter().filter_map(Result::err) {
                rows.push(Check::at_most("ten_cate_plots", &e, 1.0, 0.0));
            }
        }
    }
    rows
}

fn cavity_re100() -> Vec<Check> {
    flow::cavity(100, 128)
}

fn cavity_re1000() -> Vec<Check> {
    flow::cavity(1000, 128)
}

/// Run the cases and print one row per check; exit 1 when any fails. `plots`: a folder for
/// the figures of the cases that draw them.
pub fn validate(full: bool, name: Option<&str>, plots: Option<&Path>) -> anyhow::Result<ExitCode> {
    if let Some(dir) = plots {
        std::fs::create_dir_all(dir)
            .map_err(|e| anyhow::anyhow!("cannot create the plot folder {}: {e}", dir.display()))?;
        let _ = PLOTS.set(dir.to_path_buf());
    }
    let pool: Vec<&Case> = FAST.iter().chain(if full { FULL } else { &[] }).collect();
    let cases: Vec<&Case> = pool.into_iter().filter(|(n, _)| name.is_none_or(|f| n.contains(f))).collect();
    if cases.is_empty() {
        let names: Vec<&str> = FAST.iter().chain(FULL).map(|c| c.0).collect();
        anyhow::bail!(
            "no verification case matches `{}`; cases: {} (the last ones need --full)",
            name.unwrap_or(""),
            names.join(", ")
        );
    }
    println!("{}", wetpack_verify::header());
    let mut failed = 0;
    for (_, f) in cases {
        let checks = wetpack_verify::on_pool(f);
        for c in &checks {
            println!("{}", wetpack_verify::row(c));
        }
        failed += wetpack_verify::failures(&checks).len();
    }
    Ok(if failed == 0 { ExitCode::SUCCESS } else { ExitCode::from(1) })
}
