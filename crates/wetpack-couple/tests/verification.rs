//! Coupling verification: each scenario of `wetpack_couple::verification` within its
//! tolerance, and the momentum the forcing exchanges.

use wetpack_couple::forcing::ForcingKind;
use wetpack_couple::system::Mobility;
use wetpack_couple::verification::*;

#[test]
fn hydrostatic_sphere_and_disk() {
    wetpack_verify::on_pool(|| {
        wetpack_verify::assert_all(&hydrostatic::hydrostatic_checks());
    });
}

#[test]
fn zick_homsy_arrays_at_16_cells_per_diameter() {
    wetpack_verify::on_pool(|| {
        wetpack_verify::assert_all(&arrays::zick_homsy_16());
    });
}

#[test]
fn hele_shaw_disk_drag_converges() {
    wetpack_verify::on_pool(|| {
        wetpack_verify::assert_all(&hele_shaw::hele_shaw_disk());
    });
}

/// A free disk in gap-averaged Darcy flow moves at twice the Darcy speed (within 5 %).
#[test]
fn free_disk_in_a_gap_averaged_flow_moves_at_twice_the_darcy_speed() {
    wetpack_verify::on_pool(|| {
        wetpack_verify::assert_all(&hele_shaw::carried_disk_checks());
    });
}

#[test]
fn neutral_sphere_leaves_the_fluids_at_rest() {
    wetpack_verify::on_pool(|| {
        wetpack_verify::assert_all(&neutral::neutral_sphere_checks());
    });
}

/// The two extreme angles of `wetpack validate floating_disk` (which also runs 60 and 120):
/// a free disk at an interface comes to rest (it moves less than 0.002 R over 0.1 s within
/// 1.5 s) at -R cos(theta) within 0.05 R.
#[test]
fn floating_disk_rests_where_the_interface_meets_it_at_its_angle() {
    wetpack_verify::on_pool(|| {
        for theta in [30.0f64, 150.0] {
            let f = floating::floating_disk_at_rest(theta, 10.0, 0.0);
            let (t, end) = *f.track.last().expect("steps");
            assert!(t < floating::REST_LIMIT, "theta {theta}: still moving at {t:.2} s ({end:.4} R)");
            let exact = -theta.to_radians().cos();
            assert!(
                (end - exact).abs() < 0.05,
                "theta {theta}: rests at {end:.4} R by {t:.2} s, expected {exact:.4} R"
            );
        }
    });
}

/// The in-plane angle on a disk in the gap-averaged model (plates at 90 degrees, their
/// friction on the fluid only): the free disk rests at -R cos(theta) within 0.05 R. 30 degrees
/// here; `wetpack validate floating_disk_averaged` also runs 150.
#[test]
fn floating_disk_in_a_gap_averaged_cell_rests_at_its_angle() {
    wetpack_verify::on_pool(|| {
        wetpack_verify::assert_all(&floating::floating_disk_averaged_checks(&[30.0]));
    });
}

/// A disk released at its rest height stays there (no self-propulsion from the contact fill).
#[test]
fn floating_disk_at_rest_height_does_not_drift() {
    wetpack_verify::on_pool(|| {
        let theta: f64 = 120.0;
        let exact = -theta.to_radians().cos();
        let f = floating::floating_disk(theta, 10.0, 0.1, exact, false);
        let first = f.track.first().expect("steps").1;
        let drift = f.track.iter().map(|t| (t.1 - first).abs()).fold(0.0, f64::max);
        assert!(drift < 0.01, "drift {drift:.4} R");
    });
}

#[test]
fn ten_cate_coarse() {
    wetpack_verify::on_pool(|| {
        wetpack_verify::assert_all(&settling::ten_cate_coarse());
    });
}

/// In a closed box without gravity, a free sphere thrown through the fluid: every step, the
/// forcing's share of the grains' fluid force times dt returns exactly the momentum the
/// forcing gave the fluid, and two touching spheres split a shared face between them.
#[test]
fn forcing_momentum_returns_to_the_grains() {
    wetpack_verify::on_pool(|| {
        use wetpack_dem::{Grains, Shape};
        use wetpack_grid::BoundaryKind::Wall;
        let (n, l) = (20, 0.01);
        let h = l / n as f64;
        let flow = fluid(domain([l; 3], [n; 3], [Wall; 6]), 1000.0, 1e-3, 1e-3, [0.0; 3]);
        let mut grains = Grains::new(Shape::Sphere);
        grains.push([0.3 * l, 0.5 * l, 0.5 * l], 3.0 * h, 2500.0, 0).unwrap();
        grains.push([0.3 * l + 6.0 * h, 0.5 * l + 0.1 * h, 0.5 * l], 3.0 * h, 2500.0, 0).unwrap();
        grains.vel[0] = [0.05, 0.01, 0.0];
        grains.omega[1] = [0.0, 0.0, 20.0];
        let mut sys = couple(flow, grains, vec![], Mobility::Mobile, ForcingKind::Ghost, true);
        for _ in 0..20 {
            let dt = sys.stable_dt();
            let st = sys.step(dt);
            let fluid_side = st.forcing_momentum;
            let scale = fluid_side.iter().map(|v| v.abs()).fold(0.0, f64::max);
            assert!(scale > 0.0);
            for a in 0..3 {
                let grain_side: f64 = sys.loads.forcing.iter().map(|f| f[a] * dt).sum();
                assert!(
                    (grain_side + fluid_side[a]).abs() <= 1e-10 * scale,
                    "axis {a}: {grain_side} vs {}",
                    fluid_side[a]
                );
            }
        }
    });
}

/// Flow driven past a fixed sphere, both forcings: after the step, every face wholly inside
/// the sphere is at rest to round-off, while the fluid around it moves.
#[test]
fn fixed_grain_interior_stays_at_rest() {
    wetpack_verify::on_pool(|| {
        use wetpack_dem::{Grains, Shape};
        use wetpack_grid::BoundaryKind::Periodic;
        for kind in [ForcingKind::Ghost, ForcingKind::Fraction] {
            let (n, l) = (16, 1.0);
            let h = l / n as f64;
            let mut flow = fluid(domain([l; 3], [n; 3], [Periodic; 6]), 1.0, 1.0, h * h, [0.0; 3]);
            flow.set_uniform_body(0, 1.0);
            let mut g = Grains::new(Shape::Sphere);
            g.push([0.5, 0.52, 0.49], 0.3, 2.0, 0).unwrap();
            let mut sys = couple(flow, g, vec![], Mobility::Fixed, kind, true);
            for _ in 0..10 {
                sys.step(h * h);
            }
            let umax = wetpack_fluid::diagnostics::max_speed(&sys.flow.dom, &sys.flow.u);
            let inside = (0..3)
                .flat_map(|a| {
                    let cover = &sys.cover;
                    cover.records[a].iter().zip(&cover.deep[a]).filter(|(_, &d)| d).map(move |(r, _)| (a, r.face()))
                })
                .map(|(a, f)| sys.flow.u[a][f].abs())
                .fold(0.0, f64::max);
            let count = (0..3).map(|a| sys.cover.deep[a].iter().filter(|&&d| d).count()).sum::<usize>();
            assert!(count > 100 && umax > 1e-3, "{kind:?}: {count} interior faces, max|u| {umax}");
            assert!(inside <= 1e-14 * umax, "{kind:?}: interior speed {inside} against max|u| {umax}");
        }
    });
}

/// The forcing comparison of docs/method.md (section 3): Zick & Homsy's K at phi = 0.064, 11.9
/// cells per diameter, for the paper's fraction-weighted forcing (explicit, then with the
/// implicit forcing too) and the ghost faces, at two time steps. Prints the table; asserts that
/// the ghost faces are within 5 %, independent of dt to 1 %, and closer than the paper's
/// forcing. A few minutes:
/// `cargo test --release -p wetpack-couple --test verification -- --ignored --nocapture`.
#[test]
#[ignore]
fn forcing_comparison() {
    wetpack_verify::on_pool(|| {
        let k = arrays::ZICK_HOMSY[0].1;
        let mut rows = Vec::new();
        for (name, kind, implicit) in [
            ("fraction, explicit only (the paper)", ForcingKind::Fraction, false),
            ("fraction, implicit + explicit", ForcingKind::Fraction, true),
            ("ghost, implicit + explicit", ForcingKind::Ghost, true),
        ] {
            let runs: Vec<arrays::ArrayRun> =
                [4.0, 1.0].iter().map(|&v| arrays::cubic_array_dt(0.064, 24, kind, implicit, v)).collect();
            println!(
                "| {name} | {:.1} | {:.3} ({:+.1} %) | {:.3} ({:+.1} %) |",
                runs[0].cells_per_diameter,
                runs[0].k,
                100.0 * (runs[0].k / k - 1.0),
                runs[1].k,
                100.0 * (runs[1].k / k - 1.0)
            );
            rows.push((runs[0].k, runs[1].k));
        }
        let ghost = rows[2];
        assert!((ghost.0 / k - 1.0).abs() < 0.05 && (ghost.0 / ghost.1 - 1.0).abs() < 0.01);
        assert!((ghost.1 - k).abs() < (rows[0].1 - k).abs());
    });
}
