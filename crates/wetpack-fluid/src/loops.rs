//! Parallel loops over the owned cells and faces of a block, row by row.
//!
//! Storage is padded (ghost layers); a row is the run of `stride[1]` values with fixed `(j, k)`.
//! The helpers hand each parallel task one whole row of the output, so writes never conflict.

use rayon::prelude::*;
use wetpack_grid::Block;

/// Below this many owned values (cells or faces, not counting ghost padding) a loop runs on
/// the calling thread: waking the pool costs more than the work.
pub const SERIAL_BELOW: usize = 32_768;

/// True when a loop over `counts` is too small to be worth splitting between threads.
#[inline(always)]
pub fn serial(counts: [usize; 3]) -> bool {
    counts[0] * counts[1] * counts[2] < SERIAL_BELOW
}

/// Rows per parallel task so that each thread gets a few tasks.
fn min_rows(rows: usize) -> usize {
    (rows / (4 * rayon::current_num_threads())).max(1)
}

/// Owned index ranges of the faces normal to `axis` (one more than the cells along it).
pub fn face_counts(b: &Block, axis: usize) -> [usize; 3] {
    let mut n = b.n;
    if !(axis == 2 && b.is_2d()) {
        n[axis] += 1;
    }
    n
}

/// Call `f(i, j, k, idx, &mut out[idx])` for every `(i, j, k)` with `0 <= (i, j, k) < counts`,
/// in parallel over rows. `out` is a field of any element type in the padded layout (values, or
/// packed per-face records).
pub fn par_for_each<T, F>(b: &Block, counts: [usize; 3], out: &mut [T], f: F)
where
    T: Send,
    F: Fn(isize, isize, isize, usize, &mut T) + Sync + Send,
{
    let s = b.stride();
    let g = b.ghost;
    let py = s[2] / s[1];
    let body = |(row, chunk): (usize, &mut [T])| {
        let j = (row % py) as isize - g[1] as isize;
        let k = (row / py) as isize - g[2] as isize;
        if j < 0 || k < 0 || j >= counts[1] as isize || k >= counts[2] as isize {
            return;
        }
        let base = row * s[1];
        for i in 0..counts[0] as isize {
            let local = (i + g[0] as isize) as usize;
            f(i, j, k, base + local, &mut chunk[local]);
        }
    };
    if serial(counts) {
        out.chunks_mut(s[1]).enumerate().for_each(body);
    } else {
        let rows = out.len() / s[1];
        out.par_chunks_mut(s[1]).with_min_len(min_rows(rows)).enumerate().for_each(body);
    }
}

/// Parallel reduction of `f(i, j, k, idx)` over `0 <= (i, j, k) < counts`, rows folded with
/// `combine` from `identity`.
fn par_reduce<F, C>(b: &Block, counts: [usize; 3], identity: f64, f: F, combine: C) -> f64
where
    F: Fn(isize, isize, isize, usize) -> f64 + Sync + Send,
    C: Fn(f64, f64) -> f64 + Sync + Send + Copy,
{
    let rows = counts[1] * counts[2];
    let row = |r: usize| {
        let j = (r % counts[1]) as isize;
        let k = (r / counts[1]) as isize;
        (0..counts[0] as isize).fold(identity, |acc, i| combine(acc, f(i, j, k, b.idx(i, j, k))))
    };
    if serial(counts) {
        (0..rows).map(row).fold(identity, combine)
    } else {
        tree_fold(rows, identity, &row, &combine)
    }
}

/// Blocks a deterministic reduction cuts its rows into (fewer when there are fewer rows).
const LEAVES: usize = 64;

/// First row of leaf `k` of `leaves` over `rows` rows.
#[inline(always)]
fn leaf_start(rows: usize, leaves: usize, k: usize) -> usize {
    rows * k / leaves
}

/// Parallel fold of `row(r)` over `0..rows` whose result does not depend on the thread count
/// or on scheduling: the rows are cut into at most [`LEAVES`] contiguous blocks fixed by the
/// row count alone, each block folds its rows in order, and the blocks combine in a fixed
/// binary tree (`rayon::join` at each node). Floating-point sums are thereby reproducible bit
/// for bit on any number of threads (docs/reliability.md, "Reproducibility").
fn tree_fold<T, F, C>(rows: usize, zero: T, row: &F, combine: &C) -> T
where
    T: Copy + Send + Sync,
    F: Fn(usize) -> T + Sync,
    C: Fn(T, T) -> T + Sync,
{
    fn go<T: Copy + Send + Sync, F: Fn(usize) -> T + Sync, C: Fn(T, T) -> T + Sync>(
        rows: usize,
        leaves: usize,
        (a, b): (usize, usize),
        zero: T,
        row: &F,
        combine: &C,
    ) -> T {
        if b - a == 1 {
            return (leaf_start(rows, leaves, a)..leaf_start(rows, leaves, b)).map(row).fold(zero, combine);
        }
        let m = (a + b) / 2;
        let (x, y) = rayon::join(
            || go(rows, leaves, (a, m), zero, row, combine),
            || go(rows, leaves, (m, b), zero, row, combine),
        );
        combine(x, y)
    }
    let leaves = rows.clamp(1, LEAVES);
    go(rows, leaves, (0, leaves), zero, row, combine)
}

/// [`tree_fold`] over the rows of `out` (each `len` values long), every row handed to
/// `row(r, &mut out[r * len..(r + 1) * len])`.
fn tree_fold_rows<T, F, C>(out: &mut [f64], len: usize, zero: T, row: &F, combine: &C) -> T
where
    T: Copy + Send + Sync,
    F: Fn(usize, &mut [f64]) -> T + Sync,
    C: Fn(T, T) -> T + Sync,
{
    fn go<T: Copy + Send + Sync, F: Fn(usize, &mut [f64]) -> T + Sync, C: Fn(T, T) -> T + Sync>(
        out: &mut [f64],
        len: usize,
        (rows, leaves): (usize, usize),
        (a, b): (usize, usize),
        zero: T,
        row: &F,
        combine: &C,
    ) -> T {
        let first = leaf_start(rows, leaves, a);
        if b - a == 1 {
            return out.chunks_mut(len).enumerate().fold(zero, |acc, (r, chunk)| combine(acc, row(first + r, chunk)));
        }
        let m = (a + b) / 2;
        let (lo, hi) = out.split_at_mut((leaf_start(rows, leaves, m) - first) * len);
        let (x, y) = rayon::join(
            || go(lo, len, (rows, leaves), (a, m), zero, row, combine),
            || go(hi, len, (rows, leaves), (m, b), zero, row, combine),
        );
        combine(x, y)
    }
    let rows = out.len() / len;
    let leaves = rows.clamp(1, LEAVES);
    go(&mut out[..rows * len], len, (rows, leaves), (0, leaves), zero, row, combine)
}

/// Parallel sum of `f(i, j, k, idx)` over `0 <= (i, j, k) < counts`.
pub fn par_sum<F>(b: &Block, counts: [usize; 3], f: F) -> f64
where
    F: Fn(isize, isize, isize, usize) -> f64 + Sync + Send,
{
    par_reduce(b, counts, 0.0, f, |x, y| x + y)
}

/// Parallel maximum of `f(i, j, k, idx)` over `0 <= (i, j, k) < counts` (0 when empty).
pub fn par_max<F>(b: &Block, counts: [usize; 3], f: F) -> f64
where
    F: Fn(isize, isize, isize, usize) -> f64 + Sync + Send,
{
    par_reduce(b, counts, 0.0, f, f64::max)
}

/// Like [`par_for_each`] over two outputs at once; `f` returns `(m, s)` and the loop returns
/// `(max of m, sum of s)`, so an update and its norms take one pass over memory.
pub fn par_for_each2<F>(b: &Block, counts: [usize; 3], o1: &mut [f64], o2: &mut [f64], f: F) -> (f64, f64)
where
    F: Fn(usize, &mut f64, &mut f64) -> (f64, f64) + Sync + Send,
{
    par_rows2(b, counts, o1, o2, |start, r1, r2| {
        let (mut m, mut sum) = (0.0f64, 0.0);
        for (i, (x1, x2)) in r1.iter_mut().zip(r2.iter_mut()).enumerate() {
            let (a, b) = f(start + i, x1, x2);
            m = m.max(a);
            sum += b;
        }
        (m, sum)
    })
}

/// Visit the owned rows of `counts` in `out` (rows of `stride[1]` values): `body(start, row)`
/// gets the flat index of `i = 0` and the slice `out[start..start + counts[0]]`; the row
/// results are folded with `join` from `zero`.
fn rows<T, F, J>(b: &Block, counts: [usize; 3], out: &mut [f64], zero: T, body: F, join: J) -> T
where
    T: Copy + Send + Sync,
    F: Fn(usize, &mut [f64]) -> T + Sync + Send,
    J: Fn(T, T) -> T + Sync + Send,
{
    let s = b.stride();
    let g = b.ghost;
    let py = s[2] / s[1];
    let row = |(r, chunk): (usize, &mut [f64])| -> T {
        let j = (r % py) as isize - g[1] as isize;
        let k = (r / py) as isize - g[2] as isize;
        if j < 0 || k < 0 || j >= counts[1] as isize || k >= counts[2] as isize {
            return zero;
        }
        body(r * s[1] + g[0], &mut chunk[g[0]..g[0] + counts[0]])
    };
    if serial(counts) {
        out.chunks_mut(s[1]).enumerate().map(row).fold(zero, join)
    } else {
        tree_fold_rows(out, s[1], zero, &|r, chunk| row((r, chunk)), &join)
    }
}

/// Row loop with a sum: `f(start, row)` fills `row = out[start..start + counts[0]]`
/// (an owned row) and returns its contribution to the sum. Row kernels index plain slices, so
/// they vectorise.
pub fn par_rows_sum<F>(b: &Block, counts: [usize; 3], out: &mut [f64], f: F) -> f64
where
    F: Fn(usize, &mut [f64]) -> f64 + Sync + Send,
{
    rows(b, counts, out, 0.0, f, |x, y| x + y)
}

/// Row form over two outputs (`o1` and `o2` share the layout): `f(start, row1, row2)` returns
/// `(m, s)`; the loop returns `(max of m, sum of s)`.
pub fn par_rows2<F>(b: &Block, counts: [usize; 3], o1: &mut [f64], o2: &mut [f64], f: F) -> (f64, f64)
where
    F: Fn(usize, &mut [f64], &mut [f64]) -> (f64, f64) + Sync + Send,
{
    assert_eq!(o1.len(), o2.len());
    let p2 = SharedMut(o2.as_mut_ptr());
    let n0 = counts[0];
    rows(
        b,
        counts,
        o1,
        (0.0, 0.0),
        move |start, r1| {
            let p = p2;
            // SAFETY: rows are disjoint and `o2` has the layout of `o1`, so each task borrows
            // its own row of `o2` exactly once.
            let r2 = unsafe { std::slice::from_raw_parts_mut(p.0.add(start), n0) };
            f(start, r1, r2)
        },
        |x, y| (x.0.max(y.0), x.1 + y.1),
    )
}

/// Row form over three outputs of one layout: `f(start, row1, row2, row3)` returns `(m, s)`;
/// the loop returns `(max of m, sum of s)`.
pub fn par_rows3<F>(b: &Block, counts: [usize; 3], o1: &mut [f64], o2: &mut [f64], o3: &mut [f64], f: F) -> (f64, f64)
where
    F: Fn(usize, &mut [f64], &mut [f64], &mut [f64]) -> (f64, f64) + Sync + Send,
{
    assert_eq!(o1.len(), o3.len());
    let p3 = SharedMut(o3.as_mut_ptr());
    let n0 = counts[0];
    par_rows2(b, counts, o1, o2, move |start, r1, r2| {
        let p = p3;
        // SAFETY: rows are disjoint and `o3` has the layout of `o1` (asserted), so each task
        // borrows its own row of `o3` exactly once.
        let r3 = unsafe { std::slice::from_raw_parts_mut(p.0.add(start), n0) };
        f(start, r1, r2, r3)
    })
}

/// A raw pointer that row tasks share to reach their own disjoint rows.
#[derive(Clone, Copy)]
struct SharedMut(*mut f64);
unsafe impl Send for SharedMut {}
unsafe impl Sync for SharedMut {}

/// Sum of `a[i] * b[i]`, eight lanes at a time.
#[inline(always)]
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0.0f64; 8];
    let (ca, cb) = (a.chunks_exact(8), b.chunks_exact(8));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for l in 0..8 {
            acc[l] += x[l] * y[l];
        }
    }
    let mut s: f64 = acc.iter().sum();
    for (x, y) in ra.iter().zip(rb) {
        s += x * y;
    }
    s
}

/// Largest `|a[i]|`, eight lanes at a time (0 when empty).
#[inline(always)]
pub fn max_abs(a: &[f64]) -> f64 {
    let mut acc = [0.0f64; 8];
    let c = a.chunks_exact(8);
    let r = c.remainder();
    for x in c {
        for l in 0..8 {
            acc[l] = acc[l].max(x[l].abs());
        }
    }
    r.iter().fold(acc.iter().fold(0.0, |m, &v| m.max(v)), |m, &v| m.max(v.abs()))
}

/// Largest `f(start, n)` over the owned rows of `counts` (`start`: flat index of `i = 0`,
/// `n = counts[0]`); 0 when empty. For read-only row kernels.
pub fn par_rows_max<F>(b: &Block, counts: [usize; 3], f: F) -> f64
where
    F: Fn(usize, usize) -> f64 + Sync + Send,
{
    let rows = counts[1] * counts[2];
    let row = |r: usize| f(b.idx(0, (r % counts[1]) as isize, (r / counts[1]) as isize), counts[0]);
    if serial(counts) {
        (0..rows).map(row).fold(0.0, f64::max)
    } else {
        (0..rows).into_par_iter().with_min_len(min_rows(rows)).map(row).reduce(|| 0.0, f64::max)
    }
}

/// The row `x[st..st + n]` and its six face-neighbour rows `[centre, -x, +x, -y, +y, -z, +z]`
/// (strides `s`); in 2D (`three` false) the z pair is the row itself.
#[inline(always)]
pub fn stencil_rows(x: &[f64], st: usize, n: usize, s: [usize; 3], three: bool) -> [&[f64]; 7] {
    let row = |o: isize| {
        let a = (st as isize + o) as usize;
        &x[a..a + n]
    };
    let (sy, sz) = (s[1] as isize, s[2] as isize);
    let (zm, zp) = if three { (row(-sz), row(sz)) } else { (row(0), row(0)) };
    [row(0), row(-1), row(1), row(-sy), row(sy), zm, zp]
}
