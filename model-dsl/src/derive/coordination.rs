//! Which sliding rows of `C1*` are independent, and the steering
//! coordination the others need (Ackermann steering for a car).
//!
//! The fixed wheels' rows come first, then the steered wheels' in
//! declaration order. A steered wheel whose row raises the generic rank of
//! the rows so far without reaching 3 is an independent steering wheel. One
//! that would reach rank 3 leaves motion only where its row depends on the
//! others: the determinant of the basis rows and its row must vanish, which
//! places its axle through the instantaneous centre of rotation the others
//! fix. Ranks are generic ranks of the matrices, never counts of wheels.

use crate::expr::Expr;
use crate::sym::normal::canonical;
use crate::sym::SymMatrix;

/// One sliding row of `C1*`.
#[derive(Clone, Debug)]
pub(super) struct ChassisRow {
    /// Index of the wheel in the model's declaration order.
    pub wheel: usize,
    /// Whether the wheel is steered (its `beta` is a state).
    pub steered: bool,
    pub row: [Expr; 3],
}

/// A steered wheel whose angle follows from the independent ones.
#[derive(Clone, Debug)]
pub(super) struct Coordinated {
    /// Index into the rows of `C1*`.
    pub row: usize,
    /// Must equal 0: `det` of the independent rows with this wheel's row.
    pub condition: Expr,
}

/// The outcome of the selection, as indices into the rows of `C1*`.
#[derive(Clone, Debug, Default)]
pub(super) struct Selection {
    /// Linearly independent rows (generically), fixed wheels first; `Sigma`
    /// is their null space.
    pub basis: Vec<usize>,
    /// Steered wheels whose angles are inputs, in declaration order.
    pub independent: Vec<usize>,
    /// Steered wheels whose angles follow from the independent ones.
    pub coordinated: Vec<Coordinated>,
    /// Steered wheels whose rows add no constraint at any angle (free inputs
    /// that do not move the chassis).
    pub unconstraining: Vec<usize>,
}

/// Why no admissible motion exists: the rows of these wheels have rank 3.
#[derive(Clone, Debug)]
pub(super) struct Locked {
    /// Indices into the rows of `C1*`.
    pub rows: Vec<usize>,
}

/// The matrix of the listed rows.
pub(super) fn stack(rows: &[ChassisRow], idx: &[usize]) -> SymMatrix {
    SymMatrix::from_rows(idx.iter().map(|&i| rows[i].row.to_vec()).collect(), 3)
}

/// Generic rank of the listed rows (0 for none).
pub(super) fn rank_of(rows: &[ChassisRow], idx: &[usize]) -> usize {
    if idx.is_empty() {
        0
    } else {
        stack(rows, idx).generic_rank()
    }
}

/// Selects the independent rows and the coordination conditions.
pub(super) fn select(rows: &[ChassisRow]) -> Result<Selection, Locked> {
    let mut sel = Selection::default();
    for (i, _) in rows.iter().enumerate().filter(|(_, r)| !r.steered) {
        let mut trial = sel.basis.clone();
        trial.push(i);
        if rank_of(rows, &trial) > sel.basis.len() {
            sel.basis = trial;
        }
    }
    if sel.basis.len() >= 3 {
        return Err(Locked { rows: sel.basis });
    }
    for (i, _) in rows.iter().enumerate().filter(|(_, r)| r.steered) {
        let mut trial = sel.basis.clone();
        trial.push(i);
        let rank = rank_of(rows, &trial);
        if rank <= sel.basis.len() {
            sel.unconstraining.push(i);
        } else if rank < 3 {
            sel.basis = trial;
            sel.independent.push(i);
        } else {
            let condition = canonical(&stack(rows, &trial).determinant());
            sel.coordinated.push(Coordinated { row: i, condition });
        }
    }
    Ok(sel)
}
