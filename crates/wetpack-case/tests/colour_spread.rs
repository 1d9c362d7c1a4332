//! Traces of the water of the mobile reference cell do not cross the pack: after 25 steps
//! (0.04 s; the water's edge starts at 4.3 mm from the centre, and the oil moves about 1 mm/s
//! there) no open cell more than 14 mm from the centre holds any. The plane a grain's ghost
//! continued across the grain from a contact on one side put traces into the surface cells on
//! its far side, and from grain to grain they crossed the pack: 16.6 mm after 25 steps (13.5 mm
//! above 1e-6). Bounded beyond three cells from the contact (docs/method.md, "The colour at
//! grain surfaces"), the farthest trace is at 11.3 mm (9.7 mm above 1e-6).

use std::path::Path;
use wetpack_case::build::build_model;
use wetpack_case::load_case;
use wetpack_case::run::Silent;

#[test]
fn the_ghost_colour_carries_no_water_across_the_pack() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let sets = ["coupling.mode=\"mobile\"".to_string()];
    let loaded = load_case(&repo.join("cases/reference/reference.toml"), &sets).unwrap();
    let mut model = build_model(&loaded, &mut Silent).unwrap();
    let mut farthest = [0.0f64; 3];
    for _ in 0..25 {
        let dt = model.next_dt(None);
        model.advance(dt, 1);
        let f = model.flow().expect("a flow");
        let tp = f.two_phase.as_ref().expect("two phases");
        let b = &f.dom.block;
        for (i, j, k) in b.owned() {
            let id = b.idx(i, j, k);
            for (q, t) in [0.0, 1e-12, 1e-6].iter().enumerate() {
                if f.colour_counts(id) && tp.c[id] > *t {
                    let x = b.centre(i, j, k);
                    farthest[q] = farthest[q].max(((x[0] - 0.05).powi(2) + (x[1] - 0.05).powi(2)).sqrt());
                }
            }
        }
    }
    // Above 0, 1e-12 and 1e-6 of a cell.
    assert!(farthest[0] < 0.014, "water {:?} mm from the centre", farthest.map(|v| v * 1e3));
}
