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
    let n = b.n[a] as isize;
    let g = b.ghost.map(|v| v as isize);
    let lo = [-g[0], -g[1], -g[2]];
    let hi = [b.n[0] as isize + g[0], b.n[1] as isize + g[1], b.n[2] as isize + g[2]];
    let targets = (-g[a]..0).chain(n..hi[a]);
    let (t1, t2) = match a {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    };
    for q in lo[t2]..hi[t2] {
        for p in lo[t1]..hi[t1] {
            for t in targets.clone() {
                let src = t.rem_euclid(n);
                let mut ijk_t = [0isize; 3];
                let mut ijk_s = [0isize; 3];
                ijk_t[a] = t;
                ijk_s[a] = src;
                ijk_t[t1] = p;
                ijk_s[t1] = p;
                ijk_t[t2] = q;
                ijk_s[t2] = q;
                let v = f[b.idx(ijk_s[0], ijk_s[1], ijk_s[2])];
                f[b.idx(ijk_t[0], ijk_t[1], ijk_t[2])] = v;
            }
        }
    }
}
