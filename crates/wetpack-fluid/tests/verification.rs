//! Flow verification: each scenario of `wetpack_fluid::verification` within its tolerance.

use wetpack_fluid::verification::{self, Check};

fn assert_all(checks: Vec<Check>) {
    let mut failed = Vec::new();
    for c in &checks {
        println!(
            "{:18} {:58} value {:.6e} reference {:.6e} error {:.2e} tolerance {:.1e}",
            c.case,
            c.quantity,
            c.value,
            c.reference,
            c.rel_error(),
            c.tolerance
        );
        if !c.passed() {
            failed.push(format!("{} {}", c.case, c.quantity));
        }
    }
    assert!(failed.is_empty(), "failed: {failed:?}");
}

#[test]
fn plane_poiseuille() {
    assert_all(verification::plane_poiseuille());
}

#[test]
fn square_duct() {
    assert_all(verification::square_duct());
}

#[test]
fn taylor_green_second_order() {
    assert_all(verification::taylor_green());
}

#[test]
fn cavity_re100() {
    assert_all(verification::cavity(100, 128));
}

#[test]
fn hele_shaw_radial() {
    assert_all(verification::hele_shaw_radial());
}
