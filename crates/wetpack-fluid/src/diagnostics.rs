//! Flow diagnostics: injection pressure, extreme speeds, centred velocities.

use crate::domain::FlowDomain;
use crate::loops::{face_counts, max_abs, par_rows_max};

/// Injection pressure: mean pressure of the cells behind every inlet patch minus the outlet
/// pressure, Pa (None without inlets).
pub fn injection_pressure(dom: &FlowDomain, p: &[f64]) -> Option<f64> {
    let cells: Vec<usize> = dom.inlets.iter().flat_map(|i| i.cells.iter().copied()).collect();
    if cells.is_empty() {
        return None;
    }
    Some(cells.iter().map(|&c| p[c]).sum::<f64>() / cells.len() as f64 - dom.outlet_pressure)
}

/// Largest |u| over all faces of all components, m/s.
pub fn max_speed(dom: &FlowDomain, u: &[Vec<f64>; 3]) -> f64 {
    let b = &dom.block;
    (0..dom.dims).map(|a| par_rows_max(b, face_counts(b, a), |st, n| max_abs(&u[a][st..st + n]))).fold(0.0, f64::max)
}

/// Cell-centred velocity of owned cell `c` (mean of the two faces per axis).
pub fn centred_velocity(dom: &FlowDomain, u: &[Vec<f64>; 3], c: usize) -> [f64; 3] {
    let s = dom.block.stride();
    let mut v = [0.0; 3];
    for a in 0..dom.dims {
        v[a] = 0.5 * (u[a][c] + u[a][c + s[a]]);
    }
    v
}

/// True when phase 1 has reached an outlet: some cell next to an outlet face (box face or
/// cylinder rim) whose colour is the fluid's (`counts`, false inside grains) holds `c > 1/2`
/// (breakthrough).
pub fn phase1_at_outlet(dom: &FlowDomain, c: &[f64], counts: impl Fn(usize) -> bool) -> bool {
    let s = dom.block.stride();
    (0..dom.dims).any(|a| {
        dom.outlets[a].iter().any(|&f| {
            // The face's fluid side: the cell above it (index f) or below it (f - s[a]).
            [f, f.wrapping_sub(s[a])]
                .iter()
                .any(|&cell| cell < c.len() && dom.fluid[cell] && counts(cell) && c[cell] > 0.5)
        })
    })
}
