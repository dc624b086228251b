//! One trajectory's random values, and the run they make.
//!
//! Trajectory `k` draws from ChaCha12 keyed by the spec's seed, on stream
//! `k`: its numbers depend on `(seed, k)` alone, so a trajectory is the same
//! whichever shard, part, thread or machine draws it. Within a trajectory the
//! order is fixed: the `[params]` in spec order (again, from where the last
//! draw stopped, while a draw breaks the model's checks), then `[initial]`
//! in spec order, then the input: for forces every actuated wheel's knots in
//! time order, wheel after wheel; for setpoints every knot's components in
//! spec order, knot after knot; then the steering angles, every knot's in
//! `steer`'s order, then `delta`'s, knot after knot. A fixed number draws
//! nothing.

use crate::dataset::Dataset;
use crate::spec::{Entry, InputSpec, IntegratorSpec};
use crate::Error;
use chassis_runtime::{Input, Knots, Run};
use model_dsl::runtime::{Prepared, Runtime};
use model_dsl::sim::Integrator;
use rand_chacha::ChaCha12Rng;
use rand_core::SeedableRng;
use std::collections::BTreeMap;

/// Draws of `[params]` one trajectory may take before the run stops.
pub const MAX_DRAWS: usize = 100;

/// What trajectory `k` drew.
#[derive(Clone, Debug, PartialEq)]
pub struct Draw {
    pub trajectory: u64,
    /// The `[params]` values, in spec order.
    pub params: Vec<f64>,
    /// The `[initial]` values, in spec order.
    pub initial: Vec<f64>,
    /// The input's knot times (empty without `[input]`).
    pub knot_t: Vec<f64>,
    /// Per knot column ([`Dataset::knot_columns`]) its value at each knot.
    pub knots: Vec<Vec<f64>>,
}

/// The generator of trajectory `k`.
pub fn generator(seed: u64, k: u64) -> ChaCha12Rng {
    let mut rng = ChaCha12Rng::seed_from_u64(seed);
    rng.set_stream(k);
    rng
}

/// Named values of `entries` from `values`.
fn named(entries: &[Entry], values: &[f64]) -> BTreeMap<String, f64> {
    entries
        .iter()
        .zip(values)
        .map(|(e, v)| (e.name.clone(), *v))
        .collect()
}

impl Dataset {
    /// Draws trajectory `k` and makes the model runnable at its values,
    /// drawing `[params]` again while they break the model's checks; after
    /// [`MAX_DRAWS`] draws, an error naming the parameters at fault.
    pub fn draw(&self, prepared: &Prepared, k: u64) -> Result<(Draw, Runtime), Error> {
        let spec = &self.spec;
        let mut rng = generator(spec.seed, k);
        let mut last = None;
        for _ in 0..MAX_DRAWS {
            let params: Vec<f64> = spec
                .params
                .iter()
                .map(|e| e.distribution.draw(&mut rng))
                .collect();
            match prepared.runtime(&named(&spec.params, &params)) {
                Ok(runtime) => {
                    let initial = spec
                        .initial
                        .iter()
                        .map(|e| e.distribution.draw(&mut rng))
                        .collect();
                    let (knot_t, knots) = self.draw_input(&mut rng);
                    let draw = Draw {
                        trajectory: k,
                        params,
                        initial,
                        knot_t,
                        knots,
                    };
                    return Ok((draw, runtime));
                }
                Err(e) => last = Some((params, e)),
            }
        }
        let (params, error) = last.expect("at least one draw");
        Err(self.unsampleable(prepared, k, &params, error.message()))
    }

    fn draw_input(&self, rng: &mut ChaCha12Rng) -> (Vec<f64>, Vec<Vec<f64>>) {
        let Some(input) = &self.spec.input else {
            return (Vec::new(), Vec::new());
        };
        let knot_t = input.knot_times(self.spec.duration);
        let mut knots: Vec<Vec<f64>> = match input {
            InputSpec::Forces { range, .. } => {
                let force = crate::distribution::Distribution::Uniform(range.0, range.1);
                self.wheels
                    .iter()
                    .map(|_| knot_t.iter().map(|_| force.draw(rng)).collect())
                    .collect()
            }
            InputSpec::Setpoints { setpoint, .. } => {
                let mut columns = vec![Vec::with_capacity(knot_t.len()); setpoint.len()];
                for _ in &knot_t {
                    for (column, e) in columns.iter_mut().zip(setpoint) {
                        column.push(e.distribution.draw(rng));
                    }
                }
                columns
            }
        };
        let steering: Vec<&Entry> = self.spec.steer.iter().chain(&self.spec.delta).collect();
        let mut angles = vec![Vec::with_capacity(knot_t.len()); steering.len()];
        for _ in &knot_t {
            for (column, e) in angles.iter_mut().zip(&steering) {
                column.push(e.distribution.draw(rng));
            }
        }
        knots.extend(angles);
        (knot_t, knots)
    }

    /// The error for a trajectory none of whose draws passed the checks: it
    /// names the sampled parameters that, put back to the model's value
    /// one at a time, make the last draw pass.
    fn unsampleable(&self, prepared: &Prepared, k: u64, params: &[f64], why: &str) -> Error {
        let spec = &self.spec;
        let sampled: Vec<usize> = (0..spec.params.len()).collect();
        let culprits: Vec<&Entry> = sampled
            .iter()
            .filter(|&&i| {
                let mut values = named(&spec.params, params);
                values.remove(&spec.params[i].name);
                prepared.runtime(&values).is_ok()
            })
            .map(|&i| &spec.params[i])
            .collect();
        let origin = self.spec_path.display();
        let blamed = if culprits.is_empty() {
            spec.params.iter().collect()
        } else {
            culprits
        };
        let names: Vec<String> = blamed.iter().map(|e| format!("`{}`", e.name)).collect();
        let at = blamed.first().map(|e| e.at);
        let (line, column) = at.map_or((1, 1), |p| (p.line, p.column));
        Error::new(format!(
            "{origin}:{line}:{column}: error: {} broke the model's checks in {MAX_DRAWS} draws in a row for trajectory {k} ({why}); narrow the distribution of {}",
            names.join(", "),
            names.join(", ")
        ))
    }

    /// The run of trajectory `draw`, as `chassis simulate` would take it.
    pub fn run(&self, draw: &Draw) -> Run {
        let spec = &self.spec;
        let input = match &spec.input {
            None => Input::Forces(Vec::new()),
            Some(InputSpec::Forces { .. }) => Input::Forces(
                self.wheels
                    .iter()
                    .zip(&draw.knots)
                    .map(|(w, f)| {
                        (
                            w.clone(),
                            draw.knot_t.iter().copied().zip(f.iter().copied()).collect(),
                        )
                    })
                    .collect(),
            ),
            Some(InputSpec::Setpoints { setpoint, .. }) => Input::Schedule(
                draw.knot_t
                    .iter()
                    .enumerate()
                    .map(|(i, t)| {
                        let values: Vec<f64> =
                            draw.knots[..setpoint.len()].iter().map(|c| c[i]).collect();
                        (*t, named(setpoint, &values))
                    })
                    .collect(),
            ),
        };
        let steering = draw.knots.len() - spec.steer.len() - spec.delta.len();
        Run {
            duration: spec.duration,
            dt: spec.dt,
            integrator: match spec.integrator {
                IntegratorSpec::Dopri { rtol, atol } => Integrator::DormandPrince { rtol, atol },
                IntegratorSpec::Rk4 { step } => Integrator::Rk4 { step },
            },
            input,
            initial: named(&spec.initial, &draw.initial),
            friction: true,
            steer: steering_knots(&spec.steer, &draw.knots[steering..], &draw.knot_t),
            delta: steering_knots(
                &spec.delta,
                &draw.knots[steering + spec.steer.len()..],
                &draw.knot_t,
            ),
        }
    }
}

/// Each of `entries`' wheels with its knots: its angles, the first of
/// `angles`, at the times `knot_t`.
fn steering_knots(entries: &[Entry], angles: &[Vec<f64>], knot_t: &[f64]) -> Vec<(String, Knots)> {
    entries
        .iter()
        .zip(angles)
        .map(|(e, angles)| {
            let knots = knot_t.iter().copied().zip(angles.iter().copied());
            (e.name.clone(), knots.collect())
        })
        .collect()
}
