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
use crate::loops::par_rows_sum;
use std::cell::RefCell;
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

/// Fine x children of coarse x index `i`: the first, and the second where there is one.
#[inline(always)]
fn x_children(fb: &Block, i: usize) -> (usize, Option<usize>) {
    if fb.n[0] > 1 {
        (2 * i, (2 * i + 1 < fb.n[0]).then_some(2 * i + 1))
    } else {
        (i, None)
    }
}

/// `out[i]` = sum of `fine` over the fine children of coarse cell `(i, j, k)`, added child by
/// child (z, then y, then x children).
fn sum_children(fb: &Block, fine: &[f64], j: isize, k: isize, out: &mut [f64]) {
    out.iter_mut().for_each(|v| *v = 0.0);
    for fk in child_range(fb, 2, k) {
        for fj in child_range(fb, 1, j) {
            add_x_children(fb, &fine[fb.idx(0, fj, fk)..], out);
        }
    }
}

/// `out[i] += row[f0] (+ row[f1])` over the x children `f0, f1` of coarse index `i`, `row` one
/// fine row from its first owned cell.
#[inline(always)]
fn add_x_children(fb: &Block, row: &[f64], out: &mut [f64]) {
    for (i, o) in out.iter_mut().enumerate() {
        let (f0, f1) = x_children(fb, i);
        *o += row[f0];
        if let Some(f1) = f1 {
            *o += row[f1];
        }
    }
}

/// Coarse coefficients from the fine level's, one coarse row at a time: the fine rows below it
/// are added in order, each over its x children.
pub fn restrict_operator(fine: &Level, coarse: &mut Level) {
    let fb = fine.block.clone();
    let cb = coarse.block.clone();
    let coarsened: [bool; 3] = [fb.n[0] > 1, fb.n[1] > 1, fb.n[2] > 1];
    let fnx = fb.n[0];
    for a in 0..3 {
        let scale = if coarsened[a] { 0.25 } else { 1.0 };
        let mut counts = cb.n;
        counts[a] += 1;
        let (fine_c, fine_d) = (&fine.c[a], &fine.d[a]);
        // Fine rows under the coarse face row (j, k) normal to `a`: along `a` the one fine face
        // at the coarse face, across it the children.
        let face_rows = |b: usize, c: isize| {
            if b == a {
                let f = if coarsened[b] { (2 * c).min(fb.n[b] as isize) } else { c };
                f..f + 1
            } else {
                child_range(&fb, b, c)
            }
        };
        par_rows_sum(&cb, counts, &mut coarse.c[a], |st, out| {
            let (j, k) = cb.row_of(st);
            let (rj, rk) = (face_rows(1, j), face_rows(2, k));
            let rows = (rj.len() * rk.len()) as f64;
            out.iter_mut().for_each(|v| *v = 0.0);
            for fk in rk {
                for fj in rj.clone() {
                    let fst = fb.idx(0, fj, fk);
                    for (i, o) in out.iter_mut().enumerate() {
                        if a == 0 {
                            *o += fine_c[fst + if coarsened[0] { (2 * i).min(fnx) } else { i }];
                        } else {
                            let (f0, f1) = x_children(&fb, i);
                            *o += fine_c[fst + f0];
                            if let Some(f1) = f1 {
                                *o += fine_c[fst + f1];
                            }
                        }
                    }
                }
            }
            for (i, o) in out.iter_mut().enumerate() {
                let xc = if a == 0 || x_children(&fb, i).1.is_none() { 1.0 } else { 2.0 };
                *o = scale * *o / (rows * xc);
            }
            0.0
        });
        // An axis without a Dirichlet part on the fine level has none on the coarse one.
        if fine_d.is_empty() {
            coarse.d[a].clear();
            continue;
        }
        coarse.dirichlet_mut(a);
        let active = &coarse.active;
        par_rows_sum(&cb, cb.n, &mut coarse.d[a], |st, out| {
            let (j, k) = cb.row_of(st);
            let (rj, rk) = (child_range(&fb, 1, j), child_range(&fb, 2, k));
            sum_children(&fb, fine_d, j, k, out);
            // The children across `a` share the face; the mean over them, scaled.
            let across = |b: usize, len: usize| if b == a { 1.0 } else { len as f64 };
            let transverse_yz = across(1, rj.len()) * across(2, rk.len());
            for (i, o) in out.iter_mut().enumerate() {
                let xc = if x_children(&fb, i).1.is_some() { 2 } else { 1 };
                let transverse = across(0, xc) * transverse_yz;
                *o = if active[st + i] { scale * *o / transverse } else { 0.0 };
            }
            0.0
        });
    }
    coarse.update_diag();
}

/// x += V-cycle approximation of M^-1 r on level `l` (x starts at zero on coarse levels).
pub fn v_cycle(levels: &mut [Level], l: usize, x: &mut [f64], rhs: &[f64]) {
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
    // The residual reads across periodic faces: their ghosts must hold the last colour's new
    // values (without this the V-cycle was not the symmetric preconditioner conjugate gradients
    // assume; the periodic duct of `wetpack bench flow --quick` took 3.7 pressure iterations
    // per step instead of 2.5).
    levels[l].halo(x);
    let (fine_part, coarse_part) = levels.split_at_mut(l + 1);
    let fine = &fine_part[l];
    let coarse = &mut coarse_part[0];
    restrict_residual(fine, x, rhs, coarse);
    let mut cx = std::mem::take(&mut coarse.x);
    let cb = std::mem::take(&mut coarse.b);
    cx.iter_mut().for_each(|v| *v = 0.0);
    v_cycle(levels, l + 1, &mut cx, &cb);
    prolong_add(&levels[l], &levels[l + 1], &cx, x);
    let coarse = &mut levels[l + 1];
    coarse.x = cx;
    coarse.b = cb;
    for _ in 0..PRE_SWEEPS {
        levels[l].sweep(x, rhs, [1, 0]);
    }
}

thread_local! {
    /// Per worker: the fine residual rows under one coarse row ([`restrict_residual`]).
    static FINE_ROW: RefCell<Vec<f64>> = const { RefCell::new(Vec::new()) };
}

/// The coarse right-hand side: the fine residual `rhs - M x`, restricted. Each fine row's
/// residual is formed under its coarse row and summed at once ([`sum_children`]'s order), so
/// that the fine level needs no residual array.
fn restrict_residual(fine: &Level, x: &[f64], rhs: &[f64], coarse: &mut Level) {
    let fb = &fine.block;
    let cb = coarse.block.clone();
    let active = &coarse.active;
    // A fixed weight 2^-k (k coarsened axes) keeps restriction the transpose of injection up to
    // that constant also for the single-child cells at odd edges, so the V-cycle stays a
    // symmetric preconditioner.
    let coarsened = (0..3).filter(|&a| fb.n[a] > 1).count() as i32;
    let w = 0.5f64.powi(coarsened);
    let fnx = fb.n[0];
    par_rows_sum(&cb, cb.n, &mut coarse.b, |st, out| {
        let (j, k) = cb.row_of(st);
        out.iter_mut().for_each(|v| *v = 0.0);
        FINE_ROW.with_borrow_mut(|row| {
            row.resize(fnx, 0.0);
            for fk in child_range(fb, 2, k) {
                for fj in child_range(fb, 1, j) {
                    fine.residual_row(x, rhs, fb.idx(0, fj, fk), row);
                    add_x_children(fb, row, out);
                }
            }
        });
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
