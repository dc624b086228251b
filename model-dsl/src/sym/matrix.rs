//! Small symbolic matrices: the linear algebra of the derivations (products,
//! transpose, generic rank, null spaces, inverses and pseudo-inverses).

use super::normal;
use super::poly::{rational_content, Poly, RatFunc};
use crate::expr::{EvalError, Expr};
use nalgebra::DMatrix;
use num_rational::BigRational;
use num_traits::Signed;
use std::collections::BTreeMap;
use std::fmt;

/// A dense matrix of symbolic expressions, row-major.
#[derive(Clone, PartialEq, Eq, Hash)]
pub struct SymMatrix {
    rows: usize,
    cols: usize,
    data: Vec<Expr>,
}

impl SymMatrix {
    /// A `rows x cols` matrix from row-major entries.
    pub fn new(rows: usize, cols: usize, data: Vec<Expr>) -> SymMatrix {
        assert_eq!(data.len(), rows * cols, "matrix data has the wrong length");
        SymMatrix { rows, cols, data }
    }

    /// A matrix from its rows; every row must have `cols` entries.
    pub fn from_rows(rows: Vec<Vec<Expr>>, cols: usize) -> SymMatrix {
        let n = rows.len();
        let data: Vec<Expr> = rows.into_iter().flatten().collect();
        SymMatrix::new(n, cols, data)
    }

    pub fn zeros(rows: usize, cols: usize) -> SymMatrix {
        SymMatrix::new(rows, cols, vec![Expr::zero(); rows * cols])
    }

    pub fn identity(n: usize) -> SymMatrix {
        let mut m = SymMatrix::zeros(n, n);
        for i in 0..n {
            m.set(i, i, Expr::one());
        }
        m
    }

    pub fn nrows(&self) -> usize {
        self.rows
    }

    pub fn ncols(&self) -> usize {
        self.cols
    }

    pub fn get(&self, i: usize, j: usize) -> &Expr {
        &self.data[i * self.cols + j]
    }

    pub fn set(&mut self, i: usize, j: usize, e: Expr) {
        self.data[i * self.cols + j] = e;
    }

    /// The entries, row-major.
    pub fn entries(&self) -> &[Expr] {
        &self.data
    }

    /// Row `i` as a `1 x cols` matrix.
    pub fn row(&self, i: usize) -> SymMatrix {
        SymMatrix::new(
            1,
            self.cols,
            self.data[i * self.cols..(i + 1) * self.cols].to_vec(),
        )
    }

    /// Column `j` as a `rows x 1` matrix.
    pub fn column(&self, j: usize) -> SymMatrix {
        SymMatrix::new(
            self.rows,
            1,
            (0..self.rows).map(|i| self.get(i, j).clone()).collect(),
        )
    }

    /// The rows whose indices are listed, in that order.
    pub fn select_rows(&self, idx: &[usize]) -> SymMatrix {
        let data = idx.iter().flat_map(|&i| self.row(i).data).collect();
        SymMatrix::new(idx.len(), self.cols, data)
    }

    /// The columns whose indices are listed, in that order.
    pub fn select_columns(&self, idx: &[usize]) -> SymMatrix {
        self.transpose().select_rows(idx).transpose()
    }

    /// `self` on top of `other` (same number of columns).
    pub fn vstack(&self, other: &SymMatrix) -> SymMatrix {
        assert_eq!(
            self.cols, other.cols,
            "vstack of matrices with different widths"
        );
        let mut data = self.data.clone();
        data.extend(other.data.iter().cloned());
        SymMatrix::new(self.rows + other.rows, self.cols, data)
    }

    /// `self` left of `other` (same number of rows).
    pub fn hstack(&self, other: &SymMatrix) -> SymMatrix {
        self.transpose().vstack(&other.transpose()).transpose()
    }

    pub fn transpose(&self) -> SymMatrix {
        let mut data = Vec::with_capacity(self.data.len());
        for j in 0..self.cols {
            for i in 0..self.rows {
                data.push(self.get(i, j).clone());
            }
        }
        SymMatrix::new(self.cols, self.rows, data)
    }

    /// Applies `f` to every entry.
    pub fn map(&self, f: impl Fn(&Expr) -> Expr) -> SymMatrix {
        SymMatrix::new(self.rows, self.cols, self.data.iter().map(f).collect())
    }

    /// The product, with literal zeros and ones skipped so trees stay small.
    pub fn mul(&self, other: &SymMatrix) -> SymMatrix {
        assert_eq!(
            self.cols, other.rows,
            "matrix product of incompatible shapes"
        );
        let mut out = SymMatrix::zeros(self.rows, other.cols);
        for i in 0..self.rows {
            for j in 0..other.cols {
                let mut acc: Option<Expr> = None;
                for k in 0..self.cols {
                    let (a, b) = (self.get(i, k), other.get(k, j));
                    if a.is_zero_literal() || b.is_zero_literal() {
                        continue;
                    }
                    let term = if a.is_one_literal() {
                        b.clone()
                    } else if b.is_one_literal() {
                        a.clone()
                    } else {
                        a * b
                    };
                    acc = Some(match acc {
                        None => term,
                        Some(s) => s + term,
                    });
                }
                out.set(i, j, acc.unwrap_or_else(Expr::zero));
            }
        }
        out
    }

    /// Entry-wise sum.
    pub fn add(&self, other: &SymMatrix) -> SymMatrix {
        assert_eq!((self.rows, self.cols), (other.rows, other.cols));
        let data = self
            .data
            .iter()
            .zip(&other.data)
            .map(|(a, b)| a + b)
            .collect();
        SymMatrix::new(self.rows, self.cols, data)
    }

    /// Every entry times `k`.
    pub fn scale(&self, k: &Expr) -> SymMatrix {
        self.map(|e| k * e)
    }

    /// The matrix evaluated to floats, symbols looked up in `env`.
    pub fn eval(&self, env: &dyn Fn(&str) -> Option<f64>) -> Result<DMatrix<f64>, EvalError> {
        let mut m = DMatrix::zeros(self.rows, self.cols);
        for i in 0..self.rows {
            for j in 0..self.cols {
                m[(i, j)] = self.get(i, j).eval(env)?;
            }
        }
        Ok(m)
    }

    /// The symbols any entry mentions.
    pub fn symbols(&self) -> std::collections::BTreeSet<String> {
        self.data.iter().flat_map(|e| e.symbols()).collect()
    }
}

/// A basis of a null space (see [`SymMatrix::nullspace`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NullSpace {
    /// `cols x k`, one basis vector per column.
    pub basis: SymMatrix,
    /// The free (non-pivot) column indices, one per basis vector: basis vector
    /// `j` has 1 at `free[j]` and 0 at the other free coordinates.
    pub free: Vec<usize>,
}

/// Singular values below this fraction of the largest count as zero.
const RANK_TOLERANCE: f64 = 1e-9;
/// How many random points the generic rank and the pivot tests use.
const SAMPLE_POINTS: usize = 3;

/// Deterministic pseudo-random values for every symbol: the first point
/// positive (square roots of parameters stay real), the others with random
/// signs, magnitudes uniform in [0.3, 1.7].
fn sample_points(symbols: &std::collections::BTreeSet<String>) -> Vec<BTreeMap<String, f64>> {
    let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..SAMPLE_POINTS)
        .map(|k| {
            symbols
                .iter()
                .map(|name| {
                    let magnitude = 0.3 + 1.4 * next();
                    let negative = k > 0 && next() < 0.5;
                    (name.clone(), if negative { -magnitude } else { magnitude })
                })
                .collect()
        })
        .collect()
}

/// The numeric rank by SVD, `None` if an entry is not finite.
fn numeric_rank(m: &DMatrix<f64>) -> Option<usize> {
    if m.iter().any(|v| !v.is_finite()) {
        return None;
    }
    if m.is_empty() {
        return Some(0);
    }
    let sv = m.clone().svd(false, false).singular_values;
    let max = sv.iter().copied().fold(0.0, f64::max);
    Some(sv.iter().filter(|&&s| s > RANK_TOLERANCE * max).count())
}

/// A matrix of normal forms, the domain of exact elimination.
type Grid = Vec<Vec<RatFunc>>;

/// Up to this many rows determinants, inverses and null spaces are built
/// from minors (cofactor expansion) instead of elimination: the derivations'
/// matrices have at most three columns, and their minors are polynomials
/// when the entries are.
const COFACTOR_MAX: usize = 4;

/// The determinant of the submatrix of `grid` on `rows` and `cols` (equal
/// lengths), by cofactor expansion along the first row.
fn minor(grid: &Grid, rows: &[usize], cols: &[usize]) -> RatFunc {
    match rows {
        [] => RatFunc::one(),
        [r] => grid[*r][cols[0]].clone(),
        [first, rest @ ..] => {
            let mut acc = RatFunc::zero();
            for (k, &c) in cols.iter().enumerate() {
                let entry = &grid[*first][c];
                if entry.is_zero() {
                    continue;
                }
                let others: Vec<usize> = cols.iter().copied().filter(|&j| j != c).collect();
                let term = entry.mul(&minor(grid, rest, &others));
                acc = if k % 2 == 0 {
                    acc.add(&term)
                } else {
                    acc.sub(&term)
                };
            }
            acc
        }
    }
}

/// The outcome of Gauss-Jordan elimination.
struct Rref {
    /// The reduced matrix: pivots 1, zeros above and below them.
    rows: Grid,
    /// The pivot column of each pivot row, in order.
    pivots: Vec<usize>,
    /// The product of the pivots times the sign of the row swaps: the
    /// determinant when the matrix is square and of full rank.
    det: RatFunc,
}

fn grid_mul(a: &Grid, b: &Grid, inner: usize) -> Grid {
    let cols = b.first().map_or(0, Vec::len);
    a.iter()
        .map(|row| {
            (0..cols)
                .map(|j| {
                    (0..inner).fold(RatFunc::zero(), |acc, k| {
                        if row[k].is_zero() || b[k][j].is_zero() {
                            acc
                        } else {
                            acc.add(&row[k].mul(&b[k][j]))
                        }
                    })
                })
                .collect()
        })
        .collect()
}

fn grid_transpose(a: &Grid, cols: usize) -> Grid {
    (0..cols)
        .map(|j| a.iter().map(|row| row[j].clone()).collect())
        .collect()
}

impl SymMatrix {
    /// Every entry in the exact normal form ([`normal::canonical`]).
    pub fn canonical(&self) -> SymMatrix {
        self.map(normal::canonical)
    }

    /// The product computed in the normal form, entries in the normal form:
    /// what `self.mul(other).canonical()` gives, without building and then
    /// re-normalising the expression trees of the sums of products.
    pub fn mul_canonical(&self, other: &SymMatrix) -> SymMatrix {
        assert_eq!(
            self.cols, other.rows,
            "matrix product of incompatible shapes"
        );
        let product = grid_mul(&self.grid(), &other.grid(), self.cols);
        SymMatrix::from_grid(self.rows, other.cols, &product)
    }

    /// Whether every entry is exactly zero.
    pub fn is_zero(&self) -> bool {
        self.data.iter().all(normal::is_zero)
    }

    /// The rank for generic values of the symbols: the largest numeric rank
    /// at a few deterministic pseudo-random points. A value that makes the
    /// matrix singular only at isolated points does not lower it, which is
    /// how the degrees of mobility and steerability are defined.
    pub fn generic_rank(&self) -> usize {
        sample_points(&self.symbols())
            .iter()
            .filter_map(|point| numeric_rank(&self.eval(&|s| point.get(s).copied()).ok()?))
            .max()
            .unwrap_or(0)
    }

    /// The numeric rank with the symbols given by `env` (0 if an entry is
    /// not finite there).
    pub fn rank_at(&self, env: &dyn Fn(&str) -> Option<f64>) -> Result<usize, EvalError> {
        Ok(numeric_rank(&self.eval(env)?).unwrap_or(0))
    }

    fn grid(&self) -> Grid {
        (0..self.rows)
            .map(|i| {
                (0..self.cols)
                    .map(|j| normal::rational(self.get(i, j)))
                    .collect()
            })
            .collect()
    }

    fn from_grid(rows: usize, cols: usize, grid: &Grid) -> SymMatrix {
        let data = grid.iter().flatten().map(normal::to_expr).collect();
        SymMatrix::new(rows, cols, data)
    }

    /// Gauss-Jordan elimination over rational functions, pivots taken in the
    /// first `pivot_cols` columns among generically non-zero entries
    /// (exactly non-zero and non-zero at some sample point), the simplest
    /// first, so that the reduced form holds for generic values.
    fn rref(&self, mut rows: Grid, pivot_cols: usize) -> Rref {
        let points = sample_points(&self.symbols());
        let generic = |r: &RatFunc| {
            if r.is_zero() {
                return false;
            }
            let e = normal::to_expr(r);
            let values: Vec<f64> = points
                .iter()
                .filter_map(|p| e.eval(&|s| p.get(s).copied()).ok())
                .filter(|v| v.is_finite())
                .collect();
            values.is_empty() || values.iter().any(|v| v.abs() > 1e-12)
        };
        let mut pivots = Vec::new();
        let mut det = RatFunc::one();
        for c in 0..pivot_cols {
            let r = pivots.len();
            if r == rows.len() {
                break;
            }
            let Some(best) = (r..rows.len())
                .filter(|&i| generic(&rows[i][c]))
                .min_by_key(|&i| rows[i][c].size())
            else {
                continue;
            };
            if best != r {
                rows.swap(best, r);
                det = det.neg();
            }
            let pivot = rows[r][c].clone();
            det = det.mul(&pivot);
            if let Some(inv) = pivot.recip() {
                rows[r] = rows[r].iter().map(|x| x.mul(&inv)).collect();
            }
            let pivot_row = rows[r].clone();
            for (i, row) in rows.iter_mut().enumerate() {
                let f = row[c].clone();
                if i == r || f.is_zero() {
                    continue;
                }
                for (x, p) in row.iter_mut().zip(&pivot_row) {
                    if !p.is_zero() {
                        *x = x.sub(&f.mul(p));
                    }
                }
            }
            pivots.push(c);
        }
        Rref { rows, pivots, det }
    }

    /// The determinant (square matrices), in the normal form: by cofactor
    /// expansion up to [`COFACTOR_MAX`] rows, which stays in the polynomial
    /// ring when the entries are polynomials (no quotient, no gcd), and from
    /// the pivots of the elimination above that.
    pub fn determinant(&self) -> Expr {
        assert_eq!(self.rows, self.cols, "determinant of a non-square matrix");
        normal::to_expr(&self.determinant_rational())
    }

    fn determinant_rational(&self) -> RatFunc {
        let grid = self.grid();
        if self.rows <= COFACTOR_MAX {
            let all: Vec<usize> = (0..self.rows).collect();
            return minor(&grid, &all, &all);
        }
        let rref = self.rref(grid, self.cols);
        if rref.pivots.len() < self.rows {
            RatFunc::zero()
        } else {
            rref.det
        }
    }

    /// The inverse by the adjugate, `adj(M) / det(M)`, for at most
    /// [`COFACTOR_MAX`] rows: each entry one quotient of a cofactor by the
    /// determinant, so no rational function is built on the way.
    fn adjugate_inverse(&self, grid: &Grid) -> Option<Grid> {
        let n = self.rows;
        let all: Vec<usize> = (0..n).collect();
        let det = minor(grid, &all, &all);
        if det.is_zero() {
            return None;
        }
        let without =
            |k: usize| -> Vec<usize> { all.iter().copied().filter(|&i| i != k).collect() };
        (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| {
                        let cofactor = minor(grid, &without(j), &without(i));
                        let signed = if (i + j) % 2 == 0 {
                            cofactor
                        } else {
                            cofactor.neg()
                        };
                        signed.div(&det)
                    })
                    .collect()
            })
            .collect()
    }

    /// The inverse over rational functions: by the adjugate for small
    /// matrices, by elimination of `[M | I]` otherwise.
    fn inverse_grid(&self) -> Option<Grid> {
        let n = self.rows;
        if n != self.cols {
            return None;
        }
        if n <= COFACTOR_MAX {
            return self.adjugate_inverse(&self.grid());
        }
        let augmented: Grid = self
            .grid()
            .into_iter()
            .enumerate()
            .map(|(i, mut row)| {
                row.extend((0..n).map(|j| {
                    if i == j {
                        RatFunc::one()
                    } else {
                        RatFunc::zero()
                    }
                }));
                row
            })
            .collect();
        let rref = self.rref(augmented, n);
        (rref.pivots.len() == n)
            .then(|| rref.rows.into_iter().map(|row| row[n..].to_vec()).collect())
    }

    /// The exact inverse, entries in the normal form; `None` when the matrix
    /// is not square or generically singular.
    pub fn inverse(&self) -> Option<SymMatrix> {
        let inv = self.inverse_grid()?;
        Some(SymMatrix::from_grid(self.rows, self.cols, &inv))
    }

    /// The Moore-Penrose pseudo-inverse of a matrix of full (generic) column
    /// rank, `(M^T M)^-1 M^T`, or of full row rank, `M^T (M M^T)^-1`; `None`
    /// otherwise. Entries in the normal form.
    pub fn pinv(&self) -> Option<SymMatrix> {
        let rank = self.generic_rank();
        let m = self.grid();
        let mt = grid_transpose(&m, self.cols);
        let result = if rank == self.cols {
            let gram = grid_mul(&mt, &m, self.rows);
            let inv = SymMatrix::from_grid(self.cols, self.cols, &gram).inverse_grid()?;
            grid_mul(&inv, &mt, self.cols)
        } else if rank == self.rows {
            let gram = grid_mul(&m, &mt, self.cols);
            let inv = SymMatrix::from_grid(self.rows, self.rows, &gram).inverse_grid()?;
            grid_mul(&mt, &inv, self.rows)
        } else {
            return None;
        };
        Some(SymMatrix::from_grid(self.cols, self.rows, &result))
    }

    /// The null-space vectors of the reduced row echelon form, over rational
    /// functions: vector `j` has 1 at free column `free[j]`, 0 at the other
    /// free columns and minus the reduced entries at the pivot columns.
    fn nullspace_vectors(&self) -> (Vec<Vec<RatFunc>>, Vec<usize>) {
        let rref = self.rref(self.grid(), self.cols);
        let free: Vec<usize> = (0..self.cols)
            .filter(|c| !rref.pivots.contains(c))
            .collect();
        let vectors = free
            .iter()
            .map(|&f| {
                let mut v = vec![RatFunc::zero(); self.cols];
                v[f] = RatFunc::one();
                for (row, &p) in rref.rows.iter().zip(&rref.pivots) {
                    v[p] = row[f].neg();
                }
                v
            })
            .collect();
        (vectors, free)
    }

    /// A basis of the null space from the reduced row echelon form over
    /// rational functions (generic in the symbols), one vector per free column.
    pub fn nullspace(&self) -> NullSpace {
        let (vectors, free) = self.nullspace_vectors();
        let basis = SymMatrix::from_grid(free.len(), self.cols, &vectors).transpose();
        NullSpace { basis, free }
    }

    /// A null-space basis built from minors, without elimination: with `R`
    /// a generically independent set of rows and `P` the pivot columns the
    /// reduced row echelon form would choose (each raising the generic rank
    /// of the columns before it), the vector of free column `f` has
    /// `det(M[R, P])` at `f` and, by Cramer's rule, minus the determinant
    /// with pivot column `P_i` replaced by column `f` at `P_i`. Its entries
    /// are polynomials when the matrix's are; each vector is then divided by
    /// the gcd of its entries (numeric content included) and signed so its
    /// free coordinate's first printed coefficient is positive, which is the
    /// primitive multiple of the reduced echelon vector. It stays finite
    /// where a rational basis has a pole (a tricycle's `[l*sin(beta), 0,
    /// -cos(beta)]` direction at `beta = pi/2`).
    pub fn nullspace_fraction_free(&self) -> NullSpace {
        let mut rows: Vec<usize> = Vec::new();
        for i in 0..self.rows {
            let mut trial = rows.clone();
            trial.push(i);
            if self.select_rows(&trial).generic_rank() == trial.len() {
                rows = trial;
            }
        }
        if rows.len() > COFACTOR_MAX {
            let (vectors, free) = self.nullspace_vectors();
            let scaled: Vec<Vec<RatFunc>> = vectors
                .into_iter()
                .zip(&free)
                .map(|(v, &f)| polynomial_vector(v, f))
                .collect();
            let basis = SymMatrix::from_grid(free.len(), self.cols, &scaled).transpose();
            return NullSpace { basis, free };
        }
        let independent = self.select_rows(&rows);
        let mut pivots: Vec<usize> = Vec::new();
        for c in 0..self.cols {
            if pivots.len() == rows.len() {
                break;
            }
            let mut trial = pivots.clone();
            trial.push(c);
            if independent.select_columns(&trial).generic_rank() == trial.len() {
                pivots = trial;
            }
        }
        let free: Vec<usize> = (0..self.cols).filter(|c| !pivots.contains(c)).collect();
        let grid = self.grid();
        let det = minor(&grid, &rows, &pivots);
        let vectors: Vec<Vec<RatFunc>> = free
            .iter()
            .map(|&f| {
                let mut v = vec![RatFunc::zero(); self.cols];
                v[f] = det.clone();
                for (i, &p) in pivots.iter().enumerate() {
                    let mut cols = pivots.clone();
                    cols[i] = f;
                    v[p] = minor(&grid, &rows, &cols).neg();
                }
                polynomial_vector(v, f)
            })
            .collect();
        let basis = SymMatrix::from_grid(free.len(), self.cols, &vectors).transpose();
        NullSpace { basis, free }
    }
}

/// `v` times the lcm of its denominators, divided by the gcd of its entries
/// (numeric content included), with `v[f]`'s leading coefficient positive.
fn polynomial_vector(v: Vec<RatFunc>, f: usize) -> Vec<RatFunc> {
    let lcm = v.iter().fold(Poly::one(), |l, x| {
        let g = l.gcd(x.denom());
        l.div_exact(&g)
            .map_or_else(|| l.mul(x.denom()), |q| q.mul(x.denom()))
    });
    let lcm = RatFunc::from_poly(lcm);
    let v: Vec<RatFunc> = v.iter().map(|x| x.mul(&lcm)).collect();
    let nonzero: Vec<&RatFunc> = v.iter().filter(|x| !x.is_zero()).collect();
    let Some(first) = nonzero.first() else {
        return v;
    };
    let g = nonzero
        .iter()
        .fold(first.numer().clone(), |g, x| g.gcd(x.numer()));
    let g = RatFunc::from_poly(g);
    let v: Vec<RatFunc> = v
        .iter()
        .map(|x| x.div(&g).unwrap_or_else(|| x.clone()))
        .collect();
    let contents: Vec<BigRational> = v
        .iter()
        .filter(|x| !x.is_zero())
        .map(|x| x.numer().numeric_content())
        .collect();
    let mut k = rational_content(contents.iter());
    if v[f].numer().leading_coefficient().is_negative() {
        k = -k;
    }
    v.iter().map(|x| x.scale(&k.recip())).collect()
}

/// Prints one row per line, entries separated by `, `.
impl fmt::Debug for SymMatrix {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "SymMatrix {}x{} [", self.rows, self.cols)?;
        for i in 0..self.rows {
            let row: Vec<String> = (0..self.cols).map(|j| self.get(i, j).to_string()).collect();
            writeln!(f, "  [{}]", row.join(", "))?;
        }
        write!(f, "]")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(name: &str) -> Expr {
        Expr::sym(name)
    }

    fn n(k: i64) -> Expr {
        Expr::int(k)
    }

    fn strings(m: &SymMatrix) -> Vec<Vec<String>> {
        (0..m.nrows())
            .map(|i| (0..m.ncols()).map(|j| m.get(i, j).to_string()).collect())
            .collect()
    }

    /// The sliding row of a standard wheel, `[cos(a+b), sin(a+b), l*sin(b)]`.
    fn sliding_row(alpha: Expr, beta: Expr, l: Expr) -> Vec<Expr> {
        let ab = &alpha + &beta;
        vec![ab.cos(), ab.sin(), l * beta.sin()]
    }

    #[test]
    fn paper_robot_sliding_rows_and_null_space() {
        let pi = Expr::pi();
        let c1 = SymMatrix::from_rows(
            vec![
                sliding_row(-(pi.clone() / n(2)), pi.clone(), s("b")),
                sliding_row(pi / n(2), n(0), s("b")),
            ],
            3,
        );
        assert_eq!(strings(&c1.canonical()), [["0", "1", "0"], ["0", "1", "0"]]);
        assert_eq!(c1.generic_rank(), 1);
        let ns = c1.canonical().nullspace();
        assert_eq!(strings(&ns.basis), [["1", "0"], ["0", "0"], ["0", "1"]]);
        assert_eq!(ns.free, [0, 2]);
        assert!(c1.mul(&ns.basis).is_zero());
    }

    #[test]
    fn tricycle_polynomial_null_space_is_finite_at_every_angle() {
        let beta = s("beta");
        let m = SymMatrix::from_rows(
            vec![
                vec![n(0), n(1), n(0)],
                vec![beta.cos(), beta.sin(), s("l") * beta.sin()],
            ],
            3,
        );
        let basis = m.nullspace_fraction_free().basis;
        assert_eq!(strings(&basis), [["-l*sin(beta)"], ["0"], ["cos(beta)"]]);
        assert!(m.mul(&basis).is_zero());
        let rational = m.nullspace();
        assert_eq!(rational.free, [2]);
        assert_eq!(
            rational.basis.get(0, 0).to_string(),
            "-l*sin(beta)/cos(beta)"
        );
    }

    #[test]
    fn generic_rank_ignores_isolated_singular_values() {
        let x = s("x");
        let m = SymMatrix::from_rows(vec![vec![&x - &n(1), n(0)], vec![n(0), x.clone()]], 2);
        assert_eq!(m.generic_rank(), 2);
        assert_eq!(m.rank_at(&|_| Some(1.0)), Ok(1));
        assert_eq!(m.rank_at(&|_| None), Err(EvalError::Unbound("x".into())));
        let dependent = SymMatrix::from_rows(
            vec![vec![x.clone(), s("y")], vec![n(2) * x, n(2) * s("y")]],
            2,
        );
        assert_eq!(dependent.generic_rank(), 1);
        assert_eq!(SymMatrix::zeros(2, 3).generic_rank(), 0);
    }

    #[test]
    fn determinants() {
        let m = SymMatrix::from_rows(vec![vec![s("a"), s("b")], vec![s("c"), s("d")]], 2);
        assert_eq!(m.determinant().to_string(), "a*d - b*c");
        let phi = s("phi");
        let rotation = SymMatrix::from_rows(
            vec![vec![phi.cos(), -phi.sin()], vec![phi.sin(), phi.cos()]],
            2,
        );
        assert_eq!(rotation.determinant().to_string(), "1");
        let singular = SymMatrix::from_rows(vec![vec![s("a"), s("b")], vec![s("a"), s("b")]], 2);
        assert_eq!(singular.determinant().to_string(), "0");
    }

    #[test]
    fn three_by_three_inverse_is_exact() {
        let m = SymMatrix::from_rows(
            vec![
                vec![n(1), s("x"), n(0)],
                vec![n(0), n(1), s("y")],
                vec![s("z"), n(0), n(1)],
            ],
            3,
        );
        assert_eq!(m.determinant().to_string(), "x*y*z + 1");
        let inv = m.inverse().unwrap();
        assert_eq!(inv.get(0, 0).to_string(), "1/(x*y*z + 1)");
        assert!(m
            .mul(&inv)
            .add(&SymMatrix::identity(3).scale(&n(-1)))
            .is_zero());
        assert!(inv
            .mul(&m)
            .add(&SymMatrix::identity(3).scale(&n(-1)))
            .is_zero());
        let singular = SymMatrix::from_rows(vec![vec![s("a"), s("b")], vec![s("a"), s("b")]], 2);
        assert_eq!(singular.inverse(), None);
        assert_eq!(SymMatrix::zeros(2, 3).inverse(), None);
    }

    #[test]
    fn rotation_inverse_is_its_transpose() {
        let phi = s("phi");
        let rotation = SymMatrix::from_rows(
            vec![
                vec![phi.cos(), -phi.sin(), n(0)],
                vec![phi.sin(), phi.cos(), n(0)],
                vec![n(0), n(0), n(1)],
            ],
            3,
        );
        assert_eq!(
            rotation.inverse().unwrap(),
            rotation.transpose().canonical()
        );
    }

    #[test]
    fn mecanum_pseudo_inverse_is_a_left_inverse() {
        let c = (Expr::pi() / n(4)).cos();
        let l = s("L");
        let row =
            |sy: i64, sw: i64| vec![c.clone(), n(sy) * c.clone(), n(sw) * c.clone() * l.clone()];
        let m = SymMatrix::from_rows(vec![row(1, 1), row(-1, -1), row(-1, 1), row(1, -1)], 3);
        let p = m.pinv().unwrap();
        assert_eq!((p.nrows(), p.ncols()), (3, 4));
        assert_eq!(p.get(0, 0).to_string(), "sqrt(2)/4");
        assert_eq!(p.get(2, 0).to_string(), "sqrt(2)/(4*L)");
        assert!(p
            .mul(&m)
            .add(&SymMatrix::identity(3).scale(&n(-1)))
            .is_zero());
    }

    #[test]
    fn row_rank_pseudo_inverse_is_a_right_inverse() {
        let m = SymMatrix::from_rows(vec![vec![n(1), s("x")]], 2);
        let p = m.pinv().unwrap();
        assert_eq!(strings(&p), [["1/(x^2 + 1)"], ["x/(x^2 + 1)"]]);
        assert!(m
            .mul(&p)
            .add(&SymMatrix::identity(1).scale(&n(-1)))
            .is_zero());
        let deficient = SymMatrix::from_rows(vec![vec![n(1), n(1)], vec![n(1), n(1)]], 2);
        assert_eq!(deficient.pinv(), None);
    }
}
