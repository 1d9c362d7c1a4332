//! Parallel loops over the owned cells and faces of a block, row by row.
//!
//! Storage is padded (ghost layers); a row is the run of `stride[1]` values with fixed `(j, k)`.
//! The helpers hand each parallel task one whole row of the output, so writes never conflict.

use rayon::prelude::*;
use wetpack_grid::Block;

/// Below this many values a loop runs on the calling thread: waking the pool costs more
/// than the work.
pub const SERIAL_BELOW: usize = 32_768;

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
/// in parallel over rows.
pub fn par_for_each<F>(b: &Block, counts: [usize; 3], out: &mut [f64], f: F)
where
    F: Fn(isize, isize, isize, usize, &mut f64) + Sync + Send,
{
    let s = b.stride();
    let g = b.ghost;
    let py = s[2] / s[1];
    let body = |(row, chunk): (usize, &mut [f64])| {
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
    if out.len() < SERIAL_BELOW {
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
    if rows * counts[0] < SERIAL_BELOW {
        (0..rows).map(row).fold(identity, combine)
    } else {
        (0..rows).into_par_iter().with_min_len(min_rows(rows)).map(row).reduce(|| identity, combine)
    }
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
    let s = b.stride();
    let g = b.ghost;
    let py = s[2] / s[1];
    let body = |(row, (c1, c2)): (usize, (&mut [f64], &mut [f64]))| -> (f64, f64) {
        let j = (row % py) as isize - g[1] as isize;
        let k = (row / py) as isize - g[2] as isize;
        if j < 0 || k < 0 || j >= counts[1] as isize || k >= counts[2] as isize {
            return (0.0, 0.0);
        }
        let base = row * s[1];
        let (mut m, mut sum) = (0.0f64, 0.0);
        for i in 0..counts[0] {
            let local = i + g[0];
            let (a, b) = f(base + local, &mut c1[local], &mut c2[local]);
            m = m.max(a);
            sum += b;
        }
        (m, sum)
    };
    let join = |x: (f64, f64), y: (f64, f64)| (x.0.max(y.0), x.1 + y.1);
    if o1.len() < SERIAL_BELOW {
        o1.chunks_mut(s[1]).zip(o2.chunks_mut(s[1])).enumerate().map(body).fold((0.0, 0.0), join)
    } else {
        let rows = o1.len() / s[1];
        o1.par_chunks_mut(s[1])
            .zip(o2.par_chunks_mut(s[1]))
            .with_min_len(min_rows(rows))
            .enumerate()
            .map(body)
            .reduce(|| (0.0, 0.0), join)
    }
}

/// Like [`par_for_each`], with `f` also returning a contribution to a sum that is returned.
pub fn par_for_each_sum<F>(b: &Block, counts: [usize; 3], out: &mut [f64], f: F) -> f64
where
    F: Fn(usize, &mut f64) -> f64 + Sync + Send,
{
    let s = b.stride();
    let g = b.ghost;
    let py = s[2] / s[1];
    let body = |(row, chunk): (usize, &mut [f64])| -> f64 {
        let j = (row % py) as isize - g[1] as isize;
        let k = (row / py) as isize - g[2] as isize;
        if j < 0 || k < 0 || j >= counts[1] as isize || k >= counts[2] as isize {
            return 0.0;
        }
        let base = row * s[1];
        let mut sum = 0.0;
        for i in 0..counts[0] {
            let local = i + g[0];
            sum += f(base + local, &mut chunk[local]);
        }
        sum
    };
    if out.len() < SERIAL_BELOW {
        out.chunks_mut(s[1]).enumerate().map(body).sum()
    } else {
        let rows = out.len() / s[1];
        out.par_chunks_mut(s[1]).with_min_len(min_rows(rows)).enumerate().map(body).sum()
    }
}
