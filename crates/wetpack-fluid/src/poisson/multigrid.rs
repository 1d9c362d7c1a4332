//! Geometric multigrid V-cycle used as the CG preconditioner.
//!
//! Coarse levels halve every axis that has more than one cell (odd counts round up, the last
//! coarse cell then has one child). A coarse face coefficient is the mean of the fine face
//! coefficients it covers, scaled by (h_f / h_c)^2 along the face normal, so a face partly
//! closed by a wall or mask is partly closed on the coarse level too; Dirichlet coefficients
//! coarsen the same way. Restriction sums the children's residuals with the weight 2^-k (k the
//! coarsened axes; a plain mean would weigh a lone edge child double), prolongation injects the
//! coarse correction into every child (the two are transposes up to that constant), and the
//! smoother is red-black Gauss-Seidel with the colours reversed after the coarse correction,
//! so the cycle is a symmetric operator, as conjugate gradients needs.

use super::level::Level;
use crate::loops::{par_for_each, par_rows_sum};
use wetpack_grid::Block;

/// Smoothing sweeps before and after the coarse correction.
pub const PRE_SWEEPS: usize = 3;
/// Symmetric sweep pairs on the coarsest level.
pub const COARSE_SWEEPS: usize = 30;

/// Coarse geometry below `fine`, or None when it is small enough to be the coarsest.
pub fn coarsen(fine: &Level) -> Option<Level> {
    let fb = &fine.block;
    if fb.cells() <= 16 || fb.n.iter().all(|&n| n <= 2) {
        return None;
    }
    let mut n = fb.n;
    for a in 0..3 {
        if fb.n[a] > 1 {
            n[a] = fb.n[a].div_ceil(2);
        }
    }
    let block = Block::new(n, n, [0; 3], 2.0 * fb.h, fb.origin, 1);
    let mut coarse = Level::new(block, fine.periodic);
    for (i, j, k) in coarse.block.owned().collect::<Vec<_>>() {
        let id = coarse.block.idx(i, j, k);
        coarse.active[id] = children(fb, [i, j, k]).any(|c| fine.active[fb.idx(c[0], c[1], c[2])]);
    }
    Some(coarse)
}

/// Fine indices along `a` of the children of coarse index `c`.
fn child_range(fb: &Block, a: usize, c: isize) -> std::ops::Range<isize> {
    if fb.n[a] > 1 {
        let lo = 2 * c;
        lo..(lo + 2).min(fb.n[a] as isize)
    } else {
        c..c + 1
    }
}

/// Fine children of coarse cell `ijk`.
fn children(fb: &Block, ijk: [isize; 3]) -> impl Iterator<Item = [isize; 3]> + '_ {
    let (rx, ry, rz) = (child_range(fb, 0, ijk[0]), child_range(fb, 1, ijk[1]), child_range(fb, 2, ijk[2]));
    rz.flat_map(move |k| {
        let rx = rx.clone();
        ry.clone().flat_map(move |j| rx.clone().map(move |i| [i, j, k]))
    })
}

/// Coarse coefficients from the fine level's.
pub fn restrict_operator(fine: &Level, coarse: &mut Level) {
    let fb = fine.block.clone();
    let cb = coarse.block.clone();
    let coarsened: [bool; 3] = [fb.n[0] > 1, fb.n[1] > 1, fb.n[2] > 1];
    for a in 0..3 {
        let scale = if coarsened[a] { 0.25 } else { 1.0 };
        let mut counts = cb.n;
        counts[a] += 1;
        let fine_c = &fine.c[a];
        let fine_d = &fine.d[a];
        par_for_each(&cb, counts, &mut coarse.c[a], |i, j, k, _, out| {
            let ijk = [i, j, k];
            // Fine face index along a for coarse face ijk[a]; the transverse children span it.
            let fa = if coarsened[a] { (2 * ijk[a]).min(fb.n[a] as isize) } else { ijk[a] };
            let mut r = [0..0, 0..0, 0..0];
            for b in 0..3 {
                r[b] = if b == a { fa..fa + 1 } else { child_range(&fb, b, ijk[b]) };
            }
            let mut sum = 0.0;
            let mut cnt = 0.0;
            for fk in r[2].clone() {
                for fj in r[1].clone() {
                    for fi in r[0].clone() {
                        sum += fine_c[fb.idx(fi, fj, fk)];
                        cnt += 1.0;
                    }
                }
            }
            *out = if cnt > 0.0 { scale * sum / cnt } else { 0.0 };
        });
        let active = &coarse.active;
        par_for_each(&cb, cb.n, &mut coarse.d[a], |i, j, k, id, out| {
            if !active[id] {
                *out = 0.0;
                return;
            }
            let ijk = [i, j, k];
            let mut sum = 0.0;
            let mut transverse = 1.0;
            for b in 0..3 {
                if b != a {
                    transverse *= child_range(&fb, b, ijk[b]).len() as f64;
                }
            }
            for ch in children(&fb, ijk) {
                sum += fine_d[fb.idx(ch[0], ch[1], ch[2])];
            }
            *out = scale * sum / transverse;
        });
    }
    coarse.update_diag();
}

/// x += V-cycle approximation of M^-1 r on level `l` (x starts at zero on coarse levels).
pub fn v_cycle(levels: &mut [Level], l: usize, x: &mut [f64], rhs: &[f64], r: &mut [f64]) {
    if l + 1 == levels.len() {
        for _ in 0..COARSE_SWEEPS {
            levels[l].sweep(x, rhs, [0, 1]);
            levels[l].sweep(x, rhs, [1, 0]);
        }
        return;
    }
    for _ in 0..PRE_SWEEPS {
        levels[l].sweep(x, rhs, [0, 1]);
    }
    levels[l].residual(x, rhs, r);
    let (fine_part, coarse_part) = levels.split_at_mut(l + 1);
    let fine = &fine_part[l];
    let coarse = &mut coarse_part[0];
    restrict_residual(fine, r, coarse);
    let mut cx = std::mem::take(&mut coarse.x);
    let cb = std::mem::take(&mut coarse.b);
    let mut cr = std::mem::take(&mut coarse.r);
    cx.iter_mut().for_each(|v| *v = 0.0);
    v_cycle(levels, l + 1, &mut cx, &cb, &mut cr);
    prolong_add(&levels[l], &levels[l + 1], &cx, x);
    let coarse = &mut levels[l + 1];
    coarse.x = cx;
    coarse.b = cb;
    coarse.r = cr;
    for _ in 0..PRE_SWEEPS {
        levels[l].sweep(x, rhs, [1, 0]);
    }
}

fn restrict_residual(fine: &Level, r: &[f64], coarse: &mut Level) {
    let fb = &fine.block;
    let cb = coarse.block.clone();
    let active = &coarse.active;
    // A fixed weight 2^-k (k coarsened axes) keeps restriction the transpose of injection up to
    // that constant also for the single-child cells at odd edges, so the V-cycle stays a
    // symmetric preconditioner.
    let coarsened = (0..3).filter(|&a| fb.n[a] > 1).count() as i32;
    let w = 0.5f64.powi(coarsened);
    let pair_x = fb.n[0] > 1;
    par_rows_sum(&cb, cb.n, &mut coarse.b, |st, out| {
        let (j, k) = cb.row_of(st);
        out.iter_mut().for_each(|v| *v = 0.0);
        // Fine rows (j', k') that are children of the coarse row, each added in one pass.
        for fk in child_range(fb, 2, k) {
            for fj in child_range(fb, 1, j) {
                let fst = fb.idx(0, fj, fk);
                let row = &r[fst..fst + fb.n[0]];
                if pair_x {
                    for (i, o) in out.iter_mut().enumerate() {
                        *o += row[2 * i] + row.get(2 * i + 1).copied().unwrap_or(0.0);
                    }
                } else {
                    for (o, v) in out.iter_mut().zip(row) {
                        *o += v;
                    }
                }
            }
        }
        for (o, &a) in out.iter_mut().zip(&active[st..st + cb.n[0]]) {
            *o = if a { w * *o } else { 0.0 };
        }
        0.0
    });
}

fn prolong_add(fine: &Level, coarse: &Level, cx: &[f64], x: &mut [f64]) {
    let fb = &fine.block;
    let cb = &coarse.block;
    let active = &fine.active;
    let coarsened: [bool; 3] = [fb.n[0] > 1, fb.n[1] > 1, fb.n[2] > 1];
    par_rows_sum(fb, fb.n, x, |st, out| {
        let (j, k) = fb.row_of(st);
        let cj = if coarsened[1] { j / 2 } else { j };
        let ck = if coarsened[2] { k / 2 } else { k };
        let cst = cb.idx(0, cj, ck);
        let n = out.len();
        let act = &active[st..st + n];
        if coarsened[0] {
            let crow = &cx[cst..cst + cb.n[0]];
            for (i, (o, &a)) in out.iter_mut().zip(act).enumerate() {
                if a {
                    *o += crow[i / 2];
                }
            }
        } else {
            for ((o, &a), &v) in out.iter_mut().zip(act).zip(&cx[cst..cst + n]) {
                if a {
                    *o += v;
                }
            }
        }
        0.0
    });
}
