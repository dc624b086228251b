//! Small symbolic matrices: the linear algebra of the derivations (products,
//! transpose, generic rank, null spaces, inverses and pseudo-inverses).

use crate::expr::{EvalError, Expr};
use nalgebra::DMatrix;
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
