//! Flow verification: each scenario of `wetpack_fluid::verification` within its tolerance.

use wetpack_fluid::verification::{self, Check};

fn assert_all(checks: Vec<Check>) {
    wetpack_verify::assert_all(&checks);
}

#[test]
fn plane_poiseuille() {
    wetpack_verify::on_pool(|| {
        assert_all(verification::plane_poiseuille());
    });
}

#[test]
fn square_duct() {
    wetpack_verify::on_pool(|| {
        assert_all(verification::square_duct());
    });
}

#[test]
fn taylor_green_second_order() {
    wetpack_verify::on_pool(|| {
        assert_all(verification::taylor_green());
    });
}

#[test]
fn cavity_re100() {
    wetpack_verify::on_pool(|| {
        assert_all(verification::cavity(100, 128));
    });
}

#[test]
fn hele_shaw_radial() {
    wetpack_verify::on_pool(|| {
        assert_all(verification::hele_shaw_radial());
    });
}

#[test]
fn hele_shaw_radial_gap_averaged_both_fluids() {
    wetpack_verify::on_pool(|| {
        assert_all(verification::gap::radial_averaged_checks());
    });
}

#[test]
fn reversed_vortex_vof() {
    wetpack_verify::on_pool(|| {
        assert_all(verification::reversed_vortex());
    });
}

#[test]
fn zalesak_disk_vof() {
    wetpack_verify::on_pool(|| {
        assert_all(verification::zalesak());
    });
}

#[test]
fn laplace_pressure_of_a_drop() {
    wetpack_verify::on_pool(|| {
        assert_all(verification::laplace_pressure_2d());
    });
}

#[test]
fn static_drop_water_air() {
    wetpack_verify::on_pool(|| {
        assert_all(verification::static_drop_water_air());
    });
}

#[test]
fn static_drop_popinet() {
    wetpack_verify::on_pool(|| {
        assert_all(verification::static_drop_popinet());
    });
}

#[test]
fn static_drop_3d() {
    wetpack_verify::on_pool(|| {
        assert_all(verification::drops::static_drop_3d_checks());
    });
}

#[test]
fn sessile_drops_2d() {
    wetpack_verify::on_pool(|| {
        assert_all(verification::wetting::sessile_2d());
    });
}

#[test]
fn sessile_drop_3d_at_30_degrees() {
    wetpack_verify::on_pool(|| {
        assert_all(verification::wetting::sessile_3d_30());
    });
}

#[test]
fn capillary_rise_between_plates() {
    wetpack_verify::on_pool(|| {
        assert_all(verification::wetting::capillary_rise_checks());
    });
}

#[test]
fn hysing_rising_bubble_case_2() {
    wetpack_verify::on_pool(|| {
        assert_all(verification::bubble::hysing_case2_checks());
    });
}

#[test]
fn prosperetti_capillary_wave() {
    wetpack_verify::on_pool(|| {
        assert_all(verification::capillary_wave::capillary_wave_checks());
    });
}

#[test]
fn sessile_drops_on_a_masked_solid() {
    wetpack_verify::on_pool(|| {
        assert_all(verification::wetting::sessile_on_mask());
    });
}

/// The rim's in-plane angle in the gap-averaged model, plates at 60 degrees: the drop's shape
/// gives the imposed angle back at the two angles farthest from 90 on either side that the
/// 2D grid meets least closely (all five in `wetpack validate sessile_mask_averaged`).
#[test]
fn sessile_drops_on_the_rim_of_a_gap_averaged_cell() {
    wetpack_verify::on_pool(|| {
        assert_all(verification::wetting::sessile_on_mask_averaged_at(&[30.0, 120.0]));
    });
}

/// Water pushing the oil along a strip at 0.1 mm/s: the gap-averaged pressure within 5 % of
/// the gap resolved by 16 cells, plates at 60 and 120 degrees.
#[test]
fn strip_front_gap_averaged_against_resolved() {
    wetpack_verify::on_pool(|| {
        assert_all(verification::gap::strip_front_checks());
    });
}

/// A capillary wave between plates relaxes at the Darcy-Brinkman rate at the capillary step
/// between plates, the same at a quarter of it, and a grid-scale zigzag decays at twice it.
#[test]
fn capillary_wave_between_plates_relaxes_at_the_brinkman_rate() {
    wetpack_verify::on_pool(|| {
        assert_all(verification::gap::plate_capillary_wave_checks());
    });
}

/// A Saffman-Taylor finger at 1/B = 70 (mean speed) takes McLean & Saffman's width within 3 %.
#[test]
fn saffman_taylor_finger_takes_mclean_and_saffmans_width() {
    wetpack_verify::on_pool(|| {
        assert_all(verification::gap::saffman_taylor_checks(&[70.0]));
    });
}

/// No pinning window: a water drop in oil relaxes to within 1 % or 0.5 degree of the imposed
/// angle whether it starts flatter or steeper, at 35, 50 and 155 degrees, by its area and axis
/// height.
#[test]
fn sessile_drops_have_no_pinning_window() {
    wetpack_verify::on_pool(|| {
        assert_all(verification::apparent::pinning_window());
    });
}
