//! A robot as the algorithm steps it.

use crate::friction::FrictionLaw;
use crate::pi_loop::Controller;

/// A robot: its plant, its actuated wheels' friction laws (none: no
/// friction) and its internal PI loop (none: open loop only).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Robot<P, F, const NA: usize, const NC: usize> {
    pub plant: P,
    pub friction: Option<[FrictionLaw<F>; NA]>,
    pub controller: Option<Controller<F, NA, NC>>,
}
