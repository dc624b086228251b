//! The mode switches a run reports.

/// What changed at an event.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EventKind {
    /// A sliding wheel's rim speed reached 0 and static friction holds it.
    Stick,
    /// A stuck wheel's required friction reached `F_s`: it slides.
    Breakaway,
    /// A sliding wheel's rim speed reached 0 and it slides back.
    Reverse,
    /// A wheel's command reached the force limit.
    Saturate,
    /// A saturated wheel's command came back inside the limit.
    Desaturate,
    /// A controller channel's integrator stopped (anti-windup).
    Hold,
    /// A held integrator resumed.
    Release,
    /// A saturated wheel's command began to slide along the limit: the
    /// integrators it holds integrate the part of their errors that keeps
    /// it there (`pi_loop.rs`).
    Slide,
    /// A wheel's command left its slide along the limit.
    EndSlide,
}

/// A mode switch at time `t` (s). `index` is the wheel for the wheel kinds,
/// the controller channel for `Hold` and `Release`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Event<F = f64> {
    pub t: F,
    pub kind: EventKind,
    pub index: usize,
}
