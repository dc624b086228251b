//! Small dense linear algebra on fixed-size arrays, for the modes' reduced
//! dynamics: leading blocks of size known at run time, no allocation, no
//! index that depends on the data.

use crate::real::Real;

/// `a . b` over the first `k` entries.
#[inline(always)]
pub(crate) fn dot<F: Real, const K: usize>(a: &[F; K], b: &[F; K], k: usize) -> F {
    let mut s = F::ZERO;
    for i in 0..k {
        s += a[i] * b[i];
    }
    s
}

/// `v` minus its components along the orthonormal `q[..count]`, twice
/// (classical Gram-Schmidt with reorthogonalisation).
fn project_out<F: Real, const K: usize>(v: &mut [F; K], q: &[[F; K]; K], count: usize, k: usize) {
    for _pass in 0..2 {
        for qj in q.iter().take(count) {
            let d = dot(v, qj, k);
            for i in 0..k {
                v[i] -= d * qj[i];
            }
        }
    }
}

/// An orthonormal basis of the span of `rows[..count]` in `R^k` (its rank
/// first), completed to one of the whole space: the rows that are
/// independent to a relative tolerance, then the unit vectors that stay
/// largest once projected off the basis so far; the tolerance grows with
/// `size`, the larger dimension of the problem. Returns the basis (rows of
/// the result) and the rank.
pub(crate) fn orthonormal_basis<F: Real, const K: usize, const NA: usize>(
    rows: &[[F; K]; NA],
    count: usize,
    k: usize,
    size: usize,
) -> ([[F; K]; K], usize) {
    let mut q = [[F::ZERO; K]; K];
    let mut largest = F::ZERO;
    for row in rows.iter().take(count) {
        largest = largest.max(dot(row, row, k).sqrt());
    }
    let tol = F::of(16.0 * size as f64) * F::EPSILON * largest;
    let mut rank = 0;
    for row in rows.iter().take(count) {
        if rank == k {
            break;
        }
        let mut v = *row;
        project_out(&mut v, &q, rank, k);
        let norm = dot(&v, &v, k).sqrt();
        if norm > tol {
            for i in 0..k {
                q[rank][i] = v[i] / norm;
            }
            rank += 1;
        }
    }
    for n in rank..k {
        let mut best = [F::ZERO; K];
        let mut best_norm = -F::ONE;
        for e in 0..k {
            let mut v = [F::ZERO; K];
            v[e] = F::ONE;
            project_out(&mut v, &q, n, k);
            let norm = dot(&v, &v, k).sqrt();
            if norm > best_norm {
                best = v;
                best_norm = norm;
            }
        }
        for i in 0..k {
            q[n][i] = best[i] / best_norm;
        }
    }
    (q, rank)
}

/// The inverse of the leading `n x n` block of the symmetric positive
/// definite `a` (Gauss-Jordan with partial pivoting).
pub(crate) fn invert<F: Real, const K: usize>(a: &[[F; K]; K], n: usize) -> [[F; K]; K] {
    let mut w = *a;
    let mut inv = [[F::ZERO; K]; K];
    for (i, row) in inv.iter_mut().enumerate().take(n) {
        row[i] = F::ONE;
    }
    for col in 0..n {
        let mut pivot = col;
        for r in col + 1..n {
            if w[r][col].abs() > w[pivot][col].abs() {
                pivot = r;
            }
        }
        w.swap(col, pivot);
        inv.swap(col, pivot);
        let d = w[col][col];
        for c in 0..n {
            w[col][c] /= d;
            inv[col][c] /= d;
        }
        for r in 0..n {
            if r != col {
                let factor = w[r][col];
                for c in 0..n {
                    w[r][c] -= factor * w[col][c];
                    inv[r][c] -= factor * inv[col][c];
                }
            }
        }
    }
    inv
}
