use wetpack_couple::verification::*;
use wetpack_fluid::diagnostics::max_speed;
#[test]
#[ignore]
fn probe() {
    use wetpack_grid::BoundaryKind::Wall;
    let n = 32;
    let l = 0.02;
    let dom = wetpack_couple::verification::hydrostatic::test_domain([l; 3], [n; 3], [Wall; 6]);
    let mut f = wetpack_fluid::FlowSolver::new(
        dom,
        1000.0,
        1e-3,
        wetpack_fluid::FlowParams { gravity: [0.0, 0.0, -9.81], dt_max: 1e-3, theta: 1.0, ..Default::default() },
    );
    for s in 0..100 {
        let st = f.step(1e-3);
        if s < 3 || s % 20 == 0 {
            println!(
                "step {s} umax {} p-iters {} res {}",
                max_speed(&f.dom, &f.u),
                st.pressure.iterations,
                st.pressure.final_residual
            );
        }
    }
    for c in hydrostatic::hydrostatic_checks() {
        println!("{}", wetpack_verify::row(&c));
    }
}
