//! The integrators against closed forms: RK4 keeps its fourth order across
//! a located stick/slip switch, and Dormand-Prince's step-size control
//! trades steps for accuracy as its tolerance asks.

use crate::plant::{advance, coulomb_viscous, only_event, open_loop, rk4};
use chassis_sim::{Config, EventKind, Inputs, Integrator, Ramp};
use std::cell::RefCell;

/// Pushed back by `F = -3 N` while moving forward at `v0 = 2 m/s`, with
/// `F_k = 1 N` and `mu_v = 2 N s/m` on `m = 1 kg` (`a = mu_v / m = 2 1/s`):
///
/// - forward, `m v_dot = F - F_k - mu_v v`, so `v = 4 exp(-2 t) - 2`, at rest
///   at `t* = ln 2 / 2`, having gone `x(t*) = 4 (1 - 1/2) / 2 - 2 t* =
///   1 - ln 2`;
/// - there holding it would take `|F| = 3 N > F_s = 1 N`, so it reverses:
///   `m v_dot = F + F_k - mu_v v`, `v = -(1 - exp(-2 tau))` with
///   `tau = t - t*`, and `x = x(t*) - (tau - (1 - exp(-2 tau)) / 2)`.
///
/// Returns `(x, v)` at `t`, for `t > t*`.
fn reversal(t: f64) -> (f64, f64) {
    let t_star = 2.0f64.ln() / 2.0;
    let tau = t - t_star;
    let decay = 1.0 - (-2.0 * tau).exp();
    (1.0 - 2.0f64.ln() - (tau - decay / 2.0), -decay)
}

/// The errors in `x` and `v` at `T = 1.5 s` of the reversal stepped by
/// `config`; its one event is the reversal.
fn reversal_errors(config: Config) -> (f64, f64) {
    let push = Ramp {
        start: [-3.0],
        end: [-3.0],
        duration: 1.0,
    };
    let mut run = open_loop(1.0, coulomb_viscous(0.1, 2.0, 10.0), push, 2.0, config);
    let mut events = Vec::new();
    advance(&mut run, 1.5, &mut events);
    only_event(&events, EventKind::Reverse);
    let (x, v) = reversal(1.5);
    let o = run.observe();
    ((o.pose[0] - x).abs(), (o.eta[0] - v).abs())
}

/// `log2` of the error ratios of successive halvings: the observed orders.
fn orders(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect()
}

/// Steps of 0.1, 0.05 and 0.025 s with the reversal at `t* = 0.3466 s` inside
/// a step: with the switch located, each halving divides the error at
/// `T = 1.5 s` by about 16 (order 4). Without location the switch happens at
/// the end of the step that detected it, up to a step late (0.053 s at the
/// longest step, 0.0034 s at the others, which end at 0.35 s), and the late
/// switch's error, proportional to that delay, is hundreds of times the
/// located one's.
#[test]
fn rk4_keeps_its_fourth_order_across_a_located_reversal() {
    let steps = [0.1, 0.05, 0.025];
    let located: Vec<_> = steps.iter().map(|&h| reversal_errors(rk4(h))).collect();
    let (x_errors, v_errors): (Vec<_>, Vec<_>) = located.iter().copied().unzip();
    for order in orders(&x_errors).into_iter().chain(orders(&v_errors)) {
        assert!(
            (3.5..=4.5).contains(&order),
            "order {order}: errors x {x_errors:?}, v {v_errors:?}"
        );
    }
    // The errors are well above rounding, so the ratios mean something.
    assert!(x_errors[2] > 1e-11 && v_errors[2] > 1e-11);

    let unlocated: Vec<_> = steps
        .iter()
        .map(|&h| {
            let config = Config {
                locate_events: false,
                ..rk4(h)
            };
            reversal_errors(config).1
        })
        .collect();
    for (&(_, located), unlocated) in located.iter().zip(&unlocated) {
        assert!(
            *unlocated > 500.0 * located,
            "unlocated {unlocated} against located {located}"
        );
    }
}

/// A constant force of 1 N that logs the stage times it is read at: a
/// Dormand-Prince attempt reads it at its seven stages, the first at the
/// attempt's start.
struct Logged {
    stages: RefCell<Vec<f64>>,
}

impl Inputs<f64, 1, 0> for Logged {
    fn forces(&self, t: f64) -> [f64; 1] {
        self.stages.borrow_mut().push(t);
        [1.0]
    }

    fn steering_holds(&self) -> bool {
        true
    }
}

/// Viscous friction alone (`mu_v = 0.5 N s/m`, `F_s = 0`) against the 1 N
/// push on `m = 1 kg` from `v0 = 0.2 m/s`: `v = v_inf + (v0 - v_inf)
/// exp(-a t)` with `v_inf = 2 m/s`, `a = 0.5 1/s`, and `x(T) = v_inf T +
/// (v0 - v_inf) (1 - exp(-a T)) / a`. Dormand-Prince with `rtol = atol =
/// tol` to `T = 4 s`, `tol` from 1e-4 to 1e-10: the relative error falls
/// with the tolerance and stays between a hundredth of it and it (0.08 to
/// 0.21 of it), and the accepted steps (distinct attempt starts: a rejected
/// attempt starts again where it started; 8 to 55) grow as it tightens.
#[test]
fn dormand_prince_takes_more_steps_for_less_error_as_the_tolerance_tightens() {
    let (v0, v_inf, a, end): (f64, f64, f64, f64) = (0.2, 2.0, 0.5, 4.0);
    let x = v_inf * end + (v0 - v_inf) * (1.0 - (-a * end).exp()) / a;
    let v = v_inf + (v0 - v_inf) * (-a * end).exp();
    let mut runs = Vec::new();
    for tol in [1e-4, 1e-6, 1e-8, 1e-10] {
        let config = Config {
            integrator: Integrator::DormandPrince {
                rtol: tol,
                atol: tol,
            },
            first_step: 1e-3,
            locate_events: true,
        };
        let logged = Logged {
            stages: RefCell::new(Vec::new()),
        };
        let law = coulomb_viscous(0.0, 0.5, 10.0);
        let mut run = open_loop(1.0, law, logged, v0, config);
        run.drive().inputs.stages.borrow_mut().clear();
        let mut events = Vec::new();
        advance(&mut run, end, &mut events);
        assert!(events.is_empty(), "{events:?}");
        let mut starts: Vec<f64> = {
            let stages = run.drive().inputs.stages.borrow();
            assert_eq!(stages.len() % 7, 0, "seven stages an attempt");
            stages.iter().step_by(7).copied().collect()
        };
        starts.dedup();
        // Observing reads the force too, so it comes after the count.
        let o = run.observe();
        let error = ((o.pose[0] - x) / x).abs().max(((o.eta[0] - v) / v).abs());
        runs.push((tol, error, starts.len()));
    }
    for &(tol, error, _) in &runs {
        assert!(
            error <= tol && error >= 1e-2 * tol,
            "tol {tol}: error {error} ({runs:?})"
        );
    }
    for pair in runs.windows(2) {
        let ((_, looser, few), (_, tighter, many)) = (pair[0], pair[1]);
        assert!(tighter < looser, "{runs:?}");
        assert!(many > few, "{runs:?}");
    }
}
