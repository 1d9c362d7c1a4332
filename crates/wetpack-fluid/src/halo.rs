//! Ghost filling across periodic faces. With one block this copies the opposite side of the
//! block into the ghost layers; a domain-decomposed run replaces it with an exchange between
//! neighbouring blocks behind the same two functions.

use wetpack_grid::Block;

/// Fill the ghost layers of a cell field along every periodic axis.
pub fn periodic_cells(b: &Block, periodic: [bool; 3], f: &mut [f64]) {
    for a in 0..3 {
        if periodic[a] && b.ghost[a] > 0 {
            wrap(b, a, f);
        }
    }
}

/// Fill the ghost layers of the face component normal to `axis` along every periodic axis.
/// Along its own periodic axis, face `n` is the image of face 0.
pub fn periodic_faces(b: &Block, periodic: [bool; 3], axis: usize, f: &mut [f64]) {
    for a in 0..3 {
        if periodic[a] && b.ghost[a] > 0 {
            let _ = axis; // face n maps to face 0 like any other index past the end
            wrap(b, a, f);
        }
    }
}

/// Copy along axis `a` with period `n`: every index below 0 or from `n` on takes the value at
/// `i mod n` (for faces along `a`, index `n` is the image of face 0).
fn wrap(b: &Block, a: usize, f: &mut [f64]) {
    crate::layers::apply(b, a, f, &crate::layers::LayerOps::wrap(b.n[a] as isize, b.ghost[a] as isize));
}
