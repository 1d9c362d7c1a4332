//! `wetpack validate`: the verification table.

use std::process::ExitCode;
use wetpack_dem::verification::{self, Check};

type Case = (&'static str, fn() -> Vec<Check>);

/// Cases of the default run (seconds each).
const FAST: &[Case] = &[
    ("chung_ooi_1", verification::chung_ooi_1),
    ("chung_ooi_2", verification::chung_ooi_2),
    ("chung_ooi_3", verification::chung_ooi_3),
    ("chung_ooi_4", verification::chung_ooi_4),
    ("incline", verification::incline),
    ("wall_and_disk_contacts", verification::wall_and_disk_contacts),
];

/// Run the cases and print one row per check; exit 1 when any fails.
pub fn validate(full: bool, name: Option<&str>) -> anyhow::Result<ExitCode> {
    let cases: Vec<&Case> = FAST.iter().filter(|(n, _)| name.is_none_or(|f| n.contains(f))).collect();
    if cases.is_empty() {
        let names: Vec<&str> = FAST.iter().map(|c| c.0).collect();
        anyhow::bail!("no verification case matches `{}`; cases: {}", name.unwrap_or(""), names.join(", "));
    }
    if full {
        eprintln!(
            "validate --full: no fine-resolution cases beyond the default set exist yet; running the default set"
        );
    }
    println!(
        "{:22} | {:48} | {:>13} | {:>13} | {:>9} | {:>9} | result",
        "name", "quantity", "value", "reference", "rel_error", "tolerance"
    );
    let mut failed = 0;
    for (_, f) in cases {
        for c in f() {
            let ok = c.passed();
            failed += (!ok) as usize;
            println!(
                "{:22} | {:48} | {:13.6e} | {:13.6e} | {:9.2e} | {:9.1e} | {}",
                c.case,
                c.quantity,
                c.value,
                c.reference,
                c.rel_error(),
                c.tolerance,
                if ok { "PASS" } else { "FAIL" }
            );
        }
    }
    Ok(if failed == 0 { ExitCode::SUCCESS } else { ExitCode::from(1) })
}
