//! Spherical wheel (ball caster): its rolling axis is free, so it puts no
//! constraint on the chassis and adds no state.

use super::Constraints;

/// No rows at all.
pub(super) fn constraints() -> Constraints {
    Constraints {
        rolling: None,
        sliding: None,
    }
}
