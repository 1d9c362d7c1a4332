//! Grain verification: every check of `wetpack_dem::verification` within its tolerance.

use wetpack_dem::verification::{self, Check};

fn assert_all(checks: Vec<Check>) {
    wetpack_verify::assert_all(&checks);
}

#[test]
fn chung_ooi_test_1_glass_spheres() {
    wetpack_verify::on_pool(|| {
        assert_all(verification::chung_ooi_1());
    });
}

#[test]
fn chung_ooi_test_2_sphere_on_rigid_plane() {
    wetpack_verify::on_pool(|| {
        assert_all(verification::chung_ooi_2());
    });
}

#[test]
fn chung_ooi_test_3_restitution_equals_input() {
    wetpack_verify::on_pool(|| {
        assert_all(verification::chung_ooi_3());
    });
}

#[test]
fn chung_ooi_test_4_oblique_gross_sliding() {
    wetpack_verify::on_pool(|| {
        assert_all(verification::chung_ooi_4());
    });
}

#[test]
fn sphere_on_incline_rolls_and_slides() {
    wetpack_verify::on_pool(|| {
        assert_all(verification::incline());
    });
}

#[test]
fn disk_and_cylinder_wall_contacts() {
    wetpack_verify::on_pool(|| {
        assert_all(verification::wall_and_disk_contacts());
    });
}
