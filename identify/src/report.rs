//! How sure a fit is: standard errors from the Gauss-Newton covariance
//! `s^2 (J^T J)^-1` with the residual variance `s^2 = |r|^2 / (N - p)`, the
//! correlation matrix, and warnings where the data cannot tell values apart.
//!
//! The information matrix `J^T J` is judged in correlation form, each
//! column of `J` scaled to unit length, so that units do not enter: a value
//! the outputs do not depend on has a zero column; two values that act
//! alike have a correlation near +-1; and an eigenvalue below [`SINGULAR`]
//! of the largest marks a combination the data leave undetermined, whose
//! eigenvector names the values in it.

use nalgebra::{DMatrix, SymmetricEigen};
use std::fmt;

/// A correlation above this (in magnitude) is a warning.
pub const CORRELATED: f64 = 0.99;

/// An eigenvalue of the scaled information below this fraction of the
/// largest makes it near-singular.
pub const SINGULAR: f64 = 1e-8;

/// Why the data may not determine some values.
#[derive(Clone, Debug, PartialEq)]
pub enum Warning {
    /// The outputs do not depend on the value at all.
    NoEffect { name: String },
    /// Two values whose estimates are correlated above [`CORRELATED`].
    Correlated {
        a: String,
        b: String,
        correlation: f64,
    },
    /// A combination of values the data leave undetermined (the scaled
    /// information's eigenvalue `ratio` of its largest).
    Singular { names: Vec<String>, ratio: f64 },
    /// A value whose standard error exceeds its estimate: the data hardly
    /// depend on it (a parameter alone cannot be correlated with another).
    Undetermined {
        name: String,
        estimate: f64,
        std_error: f64,
    },
    /// An estimate on its bound: its standard error assumes the bound is
    /// not active.
    AtBound { name: String, bound: f64 },
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Warning::NoEffect { name } => write!(
                f,
                "`{name}` is not identifiable: the matched outputs do not depend on it"
            ),
            Warning::Correlated { a, b, correlation } => write!(
                f,
                "`{a}` and `{b}` cannot be told apart from these data (correlation {correlation:.4})"
            ),
            Warning::Singular { names, ratio } => match names.as_slice() {
                [one] => write!(
                    f,
                    "`{one}` is not identifiable from these data (information {ratio:.1e} of the best determined direction)"
                ),
                _ => write!(
                    f,
                    "{} cannot be told apart from these data (information {ratio:.1e} of the best determined direction)",
                    chassis_runtime::quoted(names)
                ),
            },
            Warning::Undetermined {
                name,
                estimate,
                std_error,
            } => write!(
                f,
                "`{name}` is not identifiable from these data: its standard error {std_error:.3e} exceeds its estimate {estimate:.3e}"
            ),
            Warning::AtBound { name, bound } => write!(
                f,
                "`{name}` ended on its bound {bound}; its standard error assumes the bound is not active"
            ),
        }
    }
}

/// The uncertainty of estimates whose weighted residual is `r` with the
/// Jacobian columns `columns`.
#[derive(Clone, Debug, PartialEq)]
pub struct Uncertainty {
    /// `None` where the data do not determine the value.
    pub std_errors: Vec<Option<f64>>,
    /// The estimates' correlation matrix (NaN where a value is
    /// undetermined).
    pub correlation: DMatrix<f64>,
    /// The residual variance `s^2`.
    pub variance: f64,
    pub warnings: Vec<Warning>,
}

/// [`Uncertainty`] of the values `names` at `x` within `bounds`.
pub fn uncertainty(
    names: &[String],
    x: &[f64],
    bounds: (&[f64], &[f64]),
    r: &[f64],
    columns: &[Vec<f64>],
) -> Uncertainty {
    let p = names.len();
    let n = r.len();
    let variance = r.iter().map(|e| e * e).sum::<f64>() / (n.saturating_sub(p)).max(1) as f64;
    let scale: Vec<f64> = columns
        .iter()
        .map(|c| c.iter().map(|v| v * v).sum::<f64>().sqrt())
        .collect();
    let largest = scale.iter().copied().fold(0.0, f64::max);
    let mut warnings = Vec::new();
    // A column this small against the largest is rounding, not sensitivity.
    let effect: Vec<bool> = scale
        .iter()
        .map(|&s| s > 1e-12 * largest && s > 0.0)
        .collect();
    for (name, _) in names.iter().zip(&effect).filter(|(_, e)| !**e) {
        warnings.push(Warning::NoEffect { name: name.clone() });
    }
    let kept: Vec<usize> = (0..p).filter(|&k| effect[k]).collect();
    let m = kept.len();
    let info = DMatrix::from_fn(m, m, |u, w| {
        let (a, b) = (kept[u], kept[w]);
        let dot: f64 = columns[a].iter().zip(&columns[b]).map(|(x, y)| x * y).sum();
        dot / (scale[a] * scale[b])
    });
    let mut std_errors = vec![None; p];
    let mut correlation = DMatrix::from_element(p, p, f64::NAN);
    if m > 0 {
        let eigen = SymmetricEigen::new(info);
        let top = eigen.eigenvalues.iter().copied().fold(0.0, f64::max);
        let mut undetermined = vec![false; m];
        for (i, &value) in eigen.eigenvalues.iter().enumerate() {
            let ratio = value / top;
            if ratio >= SINGULAR {
                continue;
            }
            let vector = eigen.eigenvectors.column(i);
            // The values that make up the undetermined direction.
            let mut members: Vec<(usize, f64)> = (0..m)
                .map(|u| (u, vector[u].abs()))
                .filter(|(_, c)| *c > 0.2)
                .collect();
            members.sort_by(|a, b| b.1.total_cmp(&a.1));
            for &(u, _) in &members {
                undetermined[u] = true;
            }
            warnings.push(Warning::Singular {
                names: members
                    .iter()
                    .map(|&(u, _)| names[kept[u]].clone())
                    .collect(),
                ratio: ratio.max(0.0),
            });
        }
        // The inverse on the determined directions only.
        let inverse = {
            let mut d = DMatrix::zeros(m, m);
            for (i, &value) in eigen.eigenvalues.iter().enumerate() {
                if value / top >= SINGULAR {
                    let v = eigen.eigenvectors.column(i);
                    d += (v * v.transpose()) / value;
                }
            }
            d
        };
        for u in 0..m {
            for w in 0..m {
                let (a, b) = (kept[u], kept[w]);
                correlation[(a, b)] = inverse[(u, w)] / (inverse[(u, u)] * inverse[(w, w)]).sqrt();
            }
            if !undetermined[u] {
                let k = kept[u];
                std_errors[k] = Some((variance * inverse[(u, u)]).sqrt() / scale[k]);
            }
        }
        for u in 0..m {
            for w in u + 1..m {
                let (a, b) = (kept[u], kept[w]);
                let c = correlation[(a, b)];
                if c.abs() > CORRELATED {
                    warnings.push(Warning::Correlated {
                        a: names[a].clone(),
                        b: names[b].clone(),
                        correlation: c,
                    });
                }
            }
        }
    }
    for k in 0..p {
        if let Some(se) = std_errors[k].filter(|se| *se > x[k].abs()) {
            warnings.push(Warning::Undetermined {
                name: names[k].clone(),
                estimate: x[k],
                std_error: se,
            });
        }
        for bound in [bounds.0[k], bounds.1[k]] {
            if x[k] == bound {
                warnings.push(Warning::AtBound {
                    name: names[k].clone(),
                    bound,
                });
            }
        }
    }
    Uncertainty {
        std_errors,
        correlation,
        variance,
        warnings,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A straight line `y = a + b t` through ten points with known noise:
    /// the standard errors are the textbook ones, `s sqrt((X^T X)^-1)`.
    #[test]
    fn a_straight_line_has_the_textbook_standard_errors() {
        let t: Vec<f64> = (0..10).map(f64::from).collect();
        let r: Vec<f64> = [0.1, -0.2, 0.05, 0.3, -0.1, -0.15, 0.2, 0.0, -0.05, 0.1].to_vec();
        let columns = vec![vec![1.0; 10], t.clone()];
        let names = ["a".to_string(), "b".to_string()];
        let open = [f64::INFINITY; 2];
        let low = [f64::NEG_INFINITY; 2];
        let u = uncertainty(&names, &[1.0, 2.0], (&low, &open), &r, &columns);
        let s2 = r.iter().map(|e| e * e).sum::<f64>() / 8.0;
        // (X^T X) = [[10, 45], [45, 285]], its inverse [[285, -45], [-45, 10]] / 825.
        let se_a = (s2 * 285.0 / 825.0).sqrt();
        let se_b = (s2 * 10.0 / 825.0).sqrt();
        assert!((u.std_errors[0].unwrap() - se_a).abs() < 1e-12 * se_a);
        assert!((u.std_errors[1].unwrap() - se_b).abs() < 1e-12 * se_b);
        let c = -45.0 / (285.0f64 * 10.0).sqrt();
        assert!((u.correlation[(0, 1)] - c).abs() < 1e-12);
        assert!(u.warnings.is_empty(), "{:?}", u.warnings);
    }

    /// Two columns that are multiples of each other cannot be told apart;
    /// a zero column has no effect.
    #[test]
    fn equal_effects_and_no_effect_are_named() {
        let t: Vec<f64> = (0..10).map(f64::from).collect();
        let r = vec![0.1; 10];
        let columns = vec![
            t.clone(),
            t.iter().map(|v| 2.0 * v).collect(),
            vec![0.0; 10],
        ];
        let names = ["a", "b", "c"].map(String::from);
        let open = [f64::INFINITY; 3];
        let low = [f64::NEG_INFINITY; 3];
        let u = uncertainty(&names, &[0.0; 3], (&low, &open), &r, &columns);
        assert_eq!(u.warnings[0], Warning::NoEffect { name: "c".into() });
        assert!(
            matches!(&u.warnings[1], Warning::Singular { names, .. } if names.len() == 2),
            "{:?}",
            u.warnings
        );
        assert_eq!(u.std_errors, vec![None, None, None]);
    }
}
