//! Height functions (Popinet 2009): the first level of the curvature cascade.
//!
//! Along a column direction d through an interfacial cell, walking from the cell towards the
//! phase-1 side to the first full cell (index `k_f`) and towards the other side to the first
//! empty cell (`k_e`) gives the interface position, in cells from the centre of the start cell,
//! measured away from phase 1:
//!
//! ```text
//! H = (k_f + 1/2) + sum_{k_f < k < k_e} c_k.
//! ```
//! With centred differences of H over the 3 (2D) or 3 x 3 (3D) columns around the cell,
//!
//! ```text
//! 2D: kappa = -H'' / (1 + H'^2)^(3/2)
//! 3D: kappa = -[H_xx (1 + H_y^2) + H_yy (1 + H_x^2) - 2 H_xy H_x H_y] / (1 + H_x^2 + H_y^2)^(3/2)
//! ```
//! (divided by h), positive for a drop of phase 1. A column is valid when both walks end in
//! pure cells within `reach` cells (see [`REACHES`]) and inside the padded block.

use wetpack_grid::Block;

/// Walk lengths along a column, cells, tried in turn: a 7-cell column first, then 11 cells
/// for interfaces that a short column does not span (thin films, 3D stencils).
pub const REACHES: [isize; 2] = [3, 5];
/// Tolerance for a pure cell.
pub const PURE: f64 = 1e-6;

/// True for a cell holding both phases.
pub fn interfacial(v: f64) -> bool {
    v > PURE && v < 1.0 - PURE
}

/// Index arithmetic on the padded block: offsets from a cell and the block's bounds.
#[derive(Debug, Clone, Copy)]
pub struct Stencil {
    s: [isize; 3],
    lo: [isize; 3],
    hi: [isize; 3],
    n: [isize; 3],
    contact: [bool; 6],
}

impl Stencil {
    /// The stencil of `b`.
    pub fn new(b: &Block) -> Self {
        let g = b.ghost.map(|v| v as isize);
        Stencil {
            s: b.stride().map(|v| v as isize),
            lo: [-g[0], -g[1], -g[2]],
            hi: [b.n[0] as isize + g[0] - 1, b.n[1] as isize + g[1] - 1, b.n[2] as isize + g[2] - 1],
            n: b.n.map(|v| v as isize),
            contact: [false; 6],
        }
    }

    /// The same, with the box faces (`Face::ALL` order) that carry a contact angle.
    pub fn with_contact(mut self, contact: [bool; 6]) -> Self {
        self.contact = contact;
        self
    }

    /// Whether `ijk` lies within a long column's reach of a face with a contact angle.
    pub fn near_contact(&self, ijk: [isize; 3]) -> bool {
        (0..3).any(|a| {
            (self.contact[2 * a] && ijk[a] < REACHES[1])
                || (self.contact[2 * a + 1] && ijk[a] >= self.n[a] - REACHES[1])
        })
    }

    /// Whether `ijk` is in the cell layer next to a face with a contact angle.
    pub fn on_contact(&self, ijk: [isize; 3]) -> bool {
        (0..3).any(|a| (self.contact[2 * a] && ijk[a] == 0) || (self.contact[2 * a + 1] && ijk[a] == self.n[a] - 1))
    }

    /// Strides of the padded layout.
    pub fn strides(&self) -> [usize; 3] {
        self.s.map(|v| v as usize)
    }

    /// Index of `ijk + off`, None outside the padded block.
    pub fn at(&self, ijk: [isize; 3], off: [isize; 3]) -> Option<usize> {
        let mut id = 0;
        for a in 0..3 {
            let v = ijk[a] + off[a];
            if v < self.lo[a] || v > self.hi[a] {
                return None;
            }
            id += (v - self.lo[a]) * self.s[a];
        }
        Some(id as usize)
    }
}

/// Interface position H (cells, away from phase 1) of the column along `d` through `ijk + off`
/// (off[d] = 0), phase 1 lying towards `side` (+1 or -1 along d: k cells away from phase 1 is
/// offset `-k side`); None when the column does not
/// end in a full and an empty cell within `reach` cells.
pub fn column_height(
    c: &[f64],
    st: &Stencil,
    ijk: [isize; 3],
    off: [isize; 3],
    d: usize,
    side: isize,
    reach: isize,
) -> Option<f64> {
    let cell = |k: isize| {
        let mut o = off;
        o[d] = -k * side;
        st.at(ijk, o).map(|id| c[id])
    };
    let mut k_f = 0;
    loop {
        let v = cell(k_f)?;
        if v >= 1.0 - PURE {
            break;
        }
        k_f -= 1;
        if k_f < -reach {
            return None;
        }
    }
    let mut sum = 0.0;
    let mut k = k_f + 1;
    loop {
        let v = cell(k)?;
        if v <= PURE {
            break;
        }
        sum += v;
        k += 1;
        if k > reach {
            return None;
        }
    }
    Some(k_f as f64 + 0.5 + sum)
}

/// Height-function curvature (1/cells) of the interfacial cell `ijk` with columns of up to
/// `reach` cells each way along `d`, phase 1 towards `side`; None when a column is not valid.
pub fn height_curvature(
    c: &[f64],
    st: &Stencil,
    ijk: [isize; 3],
    dims: usize,
    d: usize,
    side: isize,
    reach: isize,
) -> Option<f64> {
    let (a1, a2) = match d {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    };
    // Long columns must describe the interface crossing this very cell, except near a wall
    // with a contact angle, where they run into the ghost extension of the contact line.
    let owns = |h: f64| reach <= REACHES[0] || h.abs() <= 0.5 || st.near_contact(ijk);
    let height = |p: isize, q: isize| {
        let mut off = [0isize; 3];
        off[a1] = p;
        off[a2] = q;
        column_height(c, st, ijk, off, d, side, reach)
    };
    if dims == 2 {
        let h0 = height(0, 0).filter(|h| owns(*h))?;
        let (hm, hp) = (height(-1, 0)?, height(1, 0)?);
        let hx = 0.5 * (hp - hm);
        let hxx = hp - 2.0 * h0 + hm;
        Some(-hxx / (1.0 + hx * hx).powf(1.5))
    } else {
        let mut hh = [[0.0; 3]; 3];
        hh[1][1] = height(0, 0).filter(|h| owns(*h))?;
        for (qi, q) in (-1..=1).enumerate() {
            for (pi, p) in (-1..=1).enumerate() {
                if p != 0 || q != 0 {
                    hh[pi][qi] = height(p, q)?;
                }
            }
        }
        let hx = 0.5 * (hh[2][1] - hh[0][1]);
        let hy = 0.5 * (hh[1][2] - hh[1][0]);
        let hxx = hh[2][1] - 2.0 * hh[1][1] + hh[0][1];
        let hyy = hh[1][2] - 2.0 * hh[1][1] + hh[1][0];
        let hxy = 0.25 * (hh[2][2] - hh[2][0] - hh[0][2] + hh[0][0]);
        Some(
            -(hxx * (1.0 + hy * hy) + hyy * (1.0 + hx * hx) - 2.0 * hxy * hx * hy)
                / (1.0 + hx * hx + hy * hy).powf(1.5),
        )
    }
}
