//! Many runs of one model in parallel (python.md, `Model.rollout`): each
//! run's values, initial state, setpoint and knots from arrays, the runs
//! spread over a rayon pool with the interpreter lock released, each run a
//! [`Run`] as `simulate` makes it, so each equals `chassis simulate` to the
//! last bit. The samples go straight into one buffer per run, and each
//! column comes back as one `[n, samples]` array that owns its buffer.

use crate::errors::{self, input_error};
use crate::run::{Args, Drive, Steering};
use crate::Model;
use chassis_runtime::{Error, Knots, Named, Prepared, Run, Runtime};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::rc::Rc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Duration;

/// How often the waiting interpreter thread looks for a signal: a
/// `KeyboardInterrupt` stops the batch after the runs under way.
const SIGNAL_POLL: Duration = Duration::from_millis(5);

/// One value per run, by name.
type PerRun = Vec<(String, Vec<f64>)>;

/// Knots of named wheels: the times `[K]`, shared, and the values `[n, K]`
/// row by row.
type WheelKnots = Vec<(String, Vec<f64>, Vec<f64>)>;

/// Knots as the caller gives them: per wheel `(knot_t [K], values [n, K])`.
type GivenKnots<'py> = Vec<(
    String,
    PyReadonlyArray1<'py, f64>,
    PyReadonlyArray2<'py, f64>,
)>;

/// A batch's columns: names, units, an `[n, samples]` array each, and
/// each run's status.
type Columns<'py> = (
    Vec<String>,
    Vec<String>,
    Vec<Bound<'py, PyArray2<f64>>>,
    Vec<String>,
);

/// Every run's inputs, copied out of the caller's arrays.
struct Batch {
    n: usize,
    values: PerRun,
    initial: PerRun,
    setpoint: Option<PerRun>,
    forces: Option<WheelKnots>,
    steer: WheelKnots,
    delta: WheelKnots,
}

impl Batch {
    fn named(list: &PerRun, i: usize) -> Named {
        list.iter().map(|(k, v)| (k.clone(), v[i])).collect()
    }

    fn knots(list: &WheelKnots, i: usize) -> Vec<(String, Knots)> {
        list.iter()
            .map(|(wheel, t, f)| {
                let row = &f[i * t.len()..(i + 1) * t.len()];
                (
                    wheel.clone(),
                    t.iter().copied().zip(row.iter().copied()).collect(),
                )
            })
            .collect()
    }

    /// Whether every run has the same values, so a thread evaluates the
    /// model once for all its runs.
    fn uniform_values(&self) -> bool {
        self.values
            .iter()
            .all(|(_, v)| v.iter().all(|x| x.to_bits() == v[0].to_bits()))
    }

    /// Run `i` and its values.
    fn run(
        &self,
        args: &Args,
        friction: bool,
        kinematic: bool,
        i: usize,
    ) -> Result<(Run, Named), crate::run::Bad> {
        let drive = Drive {
            forces: self.forces.as_ref().map(|f| Batch::knots(f, i)),
            setpoint: self.setpoint.as_ref().map(|s| Batch::named(s, i)),
            schedule: None,
        };
        let initial = Batch::named(&self.initial, i);
        let run = args.run(
            drive,
            initial,
            friction,
            kinematic,
            Steering {
                steer: Batch::knots(&self.steer, i),
                delta: Batch::knots(&self.delta, i),
            },
        )?;
        Ok((run, Batch::named(&self.values, i)))
    }
}

/// One value per run from `array`, which must have `n` entries.
fn per_run(
    py: Python<'_>,
    argument: &str,
    given: BTreeMap<String, PyReadonlyArray1<'_, f64>>,
    n: usize,
) -> PyResult<PerRun> {
    given
        .into_iter()
        .map(|(name, array)| {
            let values = array.as_array().to_vec();
            if values.len() != n {
                return Err(input_error(
                    py,
                    argument,
                    &format!(
                        "`{name}` has {} entries, expected one per run ({n})",
                        values.len()
                    ),
                ));
            }
            Ok((name, values))
        })
        .collect()
}

/// Knots `(knot_t [K], values [n, K])` per wheel, their shapes checked.
fn wheel_knots(
    py: Python<'_>,
    argument: &str,
    given: GivenKnots<'_>,
    n: usize,
) -> PyResult<WheelKnots> {
    given
        .into_iter()
        .map(|(wheel, t, f)| {
            let t = t.as_array().to_vec();
            let f = f.as_array();
            if f.shape() != [n, t.len()] {
                return Err(input_error(
                    py,
                    argument,
                    &format!(
                        "`{wheel}`: the values have shape ({}, {}), expected (n, K) = ({n}, {}): a row per run, a column per knot time",
                        f.shape()[0],
                        f.shape()[1],
                        t.len()
                    ),
                ));
            }
            Ok((wheel, t, f.iter().copied().collect()))
        })
        .collect()
}

/// What one run made: its samples column by column, and `"ok"` or its
/// error.
struct Outcome {
    columns: Vec<Vec<f64>>,
    status: String,
}

impl Outcome {
    fn samples(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }
}

/// Runs `run` of `runtime`, each column into its own buffer: a column of
/// `simulate` is its buffer, a batch gathers it with one copy. On an error
/// the columns hold the samples before it.
pub fn simulate(run: &Run, runtime: &Runtime) -> (Vec<Vec<f64>>, Result<(), Error>) {
    let quantities: Vec<_> = run.columns(runtime).iter().map(|c| c.quantity).collect();
    let mut columns = vec![Vec::with_capacity(expected_samples(run)); quantities.len()];
    let streamed = run.stream(runtime, &mut |sample, body| {
        for (column, q) in columns.iter_mut().zip(&quantities) {
            column.push(q.number(sample, body));
        }
    });
    (columns, streamed.map(|_| ()))
}

/// About how many samples `run` makes, to size its buffer once.
fn expected_samples(run: &Run) -> usize {
    // A bad duration or dt is refused by the run itself; the hint is then 1.
    let count = run.duration / run.dt;
    if count.is_finite() && count >= 0.0 {
        count as usize + 2
    } else {
        1
    }
}

/// `n` runs of `model` in parallel on `threads` threads (0: one per core).
#[allow(clippy::too_many_arguments)]
#[pyfunction]
#[pyo3(signature = (model, *, n, threads, duration, dt, integrator, step, rtol, atol, friction, kinematic, values, initial, forces, setpoint, steer, delta))]
pub fn rollout<'py>(
    py: Python<'py>,
    model: &Bound<'py, Model>,
    n: usize,
    threads: usize,
    duration: f64,
    dt: f64,
    integrator: String,
    step: Option<f64>,
    rtol: f64,
    atol: f64,
    friction: bool,
    kinematic: bool,
    values: BTreeMap<String, PyReadonlyArray1<'py, f64>>,
    initial: BTreeMap<String, PyReadonlyArray1<'py, f64>>,
    forces: Option<GivenKnots<'py>>,
    setpoint: Option<BTreeMap<String, PyReadonlyArray1<'py, f64>>>,
    steer: GivenKnots<'py>,
    delta: GivenKnots<'py>,
) -> PyResult<Columns<'py>> {
    let model = model.get();
    let args = Args::new(py, duration, dt, &integrator, step, rtol, atol)?;
    if n == 0 {
        return Err(input_error(py, "n", "give at least one run"));
    }
    let batch = Batch {
        n,
        values: per_run(py, "values", values, n)?,
        initial: per_run(py, "initial", initial, n)?,
        setpoint: setpoint
            .map(|s| per_run(py, "setpoint", s, n))
            .transpose()?,
        forces: forces
            .map(|f| wheel_knots(py, "forces", f, n))
            .transpose()?,
        steer: wheel_knots(py, "steer", steer, n)?,
        delta: wheel_knots(py, "delta", delta, n)?,
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| errors::SimulationError::new_err(format!("cannot start the threads: {e}")))?;

    let next = AtomicUsize::new(0);
    let cancel = AtomicBool::new(false);
    let checked = Mutex::new(None);
    let uniform = batch.uniform_values();
    // Each thread of the pool derives the model once and takes runs until
    // none is left, the first run's check fails, or a signal stops the
    // batch. The thread that takes run 0 checks it first, with its own
    // derivation: the calling thread derives nothing.
    let work = || {
        let prepared = model.prepared();
        let shared = match (&prepared, uniform) {
            (Ok(p), true) => Some(chassis_runtime::at(
                p,
                &model.origin,
                &Batch::named(&batch.values, 0),
            )),
            _ => None,
        };
        let mut done = Vec::new();
        while !cancel.load(Ordering::Relaxed) {
            let i = next.fetch_add(1, Ordering::Relaxed);
            if i >= batch.n {
                break;
            }
            if i == 0 {
                let check = check_first(model, &prepared, &batch, &args, friction, kinematic);
                let failed = check.is_err();
                *checked.lock().expect("no thread panics holding the check") = Some(check);
                if failed {
                    cancel.store(true, Ordering::Relaxed);
                    break;
                }
            }
            let outcome = one(
                model,
                &prepared,
                shared.as_ref(),
                &batch,
                &args,
                friction,
                kinematic,
                i,
            );
            done.push((i, outcome));
        }
        done
    };
    let mut interrupted = None;
    let finished = std::thread::scope(|scope| {
        let batch_thread = scope.spawn(|| pool.broadcast(|_| work()));
        while !batch_thread.is_finished() {
            py.detach(|| std::thread::sleep(SIGNAL_POLL));
            if interrupted.is_none() {
                if let Err(e) = py.check_signals() {
                    cancel.store(true, Ordering::Relaxed);
                    interrupted = Some(e);
                }
            }
        }
        batch_thread.join()
    });
    if let Some(e) = interrupted {
        return Err(e);
    }
    let per_thread = finished.map_err(|_| {
        errors::SimulationError::new_err("a thread of the rollout stopped unexpectedly")
    })?;
    let columns = match checked.into_inner() {
        Ok(Some(Ok(columns))) => columns,
        Ok(Some(Err(Refused::Argument(bad)))) => return Err(bad.to_py(py)),
        Ok(Some(Err(Refused::Runtime(e)))) => return Err(errors::to_py(py, &e)),
        _ => {
            return Err(errors::SimulationError::new_err(
                "the rollout's first run was never checked",
            ))
        }
    };
    let width = columns.len();
    let mut outcomes: Vec<Option<Outcome>> = (0..n).map(|_| None).collect();
    for (i, outcome) in per_thread.into_iter().flatten() {
        outcomes[i] = Some(outcome);
    }
    let outcomes: Vec<Outcome> = outcomes
        .into_iter()
        .map(|o| o.expect("every run index is taken by one thread"))
        .collect();
    let samples = outcomes.iter().map(Outcome::samples).max().unwrap_or(0);
    // Each column's `[n, samples]` buffer, gathered on the pool.
    let gathered: Vec<Vec<f64>> = py.detach(|| {
        pool.install(|| {
            (0..width)
                .into_par_iter()
                .map(|c| {
                    // A run that stopped early keeps its samples, NaN after them.
                    let mut column = vec![f64::NAN; n * samples];
                    for (i, o) in outcomes.iter().enumerate() {
                        if let Some(values) = o.columns.get(c) {
                            column[i * samples..i * samples + values.len()].copy_from_slice(values);
                        }
                    }
                    column
                })
                .collect()
        })
    });
    let arrays = gathered
        .into_iter()
        .map(|column| {
            Array2::from_shape_vec((n, samples), column)
                .expect("n runs of `samples` each")
                .into_pyarray(py)
        })
        .collect();
    Ok((
        columns.iter().map(|c| c.name.clone()).collect(),
        columns.iter().map(|c| c.unit.to_string()).collect(),
        arrays,
        outcomes.into_iter().map(|o| o.status).collect(),
    ))
}

/// Why the first run's check refuses the batch.
enum Refused {
    Argument(crate::run::Bad),
    Runtime(Error),
}

/// Plans the first run with this thread's derivation `prepared`: a name, a
/// setting or a knot that no run can take refuses the batch (every run has
/// the same names and settings). Errors that depend on a run's values
/// become that run's status. Returns the batch's columns.
fn check_first(
    model: &Model,
    prepared: &Result<Rc<Prepared>, Error>,
    batch: &Batch,
    args: &Args,
    friction: bool,
    kinematic: bool,
) -> Result<Vec<chassis_runtime::Column>, Refused> {
    let (run, values) = batch
        .run(args, friction, kinematic, 0)
        .map_err(Refused::Argument)?;
    let prepared = prepared.as_ref().map_err(|e| Refused::Runtime(e.clone()))?;
    let raise = |e: Error| match per_run_error(&e) {
        true => Ok(()),
        false => Err(Refused::Runtime(e)),
    };
    let runtime = match chassis_runtime::at(prepared, &model.origin, &values) {
        Ok(r) => r,
        Err(e) => {
            raise(e)?;
            // Run 0's values break the model: the columns are the model's.
            chassis_runtime::at(prepared, &model.origin, &BTreeMap::new())
                .map_err(Refused::Runtime)?
        }
    };
    if let Err(e) = run.plan(&runtime) {
        raise(e)?;
    }
    Ok(run.columns(&runtime))
}

/// Whether `error` comes from one run's values rather than from what every
/// run shares.
fn per_run_error(error: &Error) -> bool {
    matches!(
        error,
        Error::Model { .. }
            | Error::Unreachable { .. }
            | Error::SpeedUndetermined { .. }
            | Error::Simulation(_)
    )
}

/// Run `i` of the batch on this thread.
#[allow(clippy::too_many_arguments)]
fn one(
    model: &Model,
    prepared: &Result<Rc<Prepared>, Error>,
    shared: Option<&Result<Runtime, Error>>,
    batch: &Batch,
    args: &Args,
    friction: bool,
    kinematic: bool,
    i: usize,
) -> Outcome {
    let failed = |status: String| Outcome {
        columns: Vec::new(),
        status,
    };
    let (run, values) = match batch.run(args, friction, kinematic, i) {
        Ok(r) => r,
        Err(bad) => return failed(format!("{}: {}", bad.argument, bad.message)),
    };
    let simulated = |runtime: &Runtime| {
        let (columns, result) = simulate(&run, runtime);
        Outcome {
            columns,
            status: result.map_or_else(|e| e.to_string(), |()| "ok".to_string()),
        }
    };
    let prepared = match prepared {
        Ok(p) => p,
        Err(e) => return failed(e.to_string()),
    };
    match shared {
        Some(Ok(runtime)) => simulated(runtime),
        Some(Err(e)) => failed(e.to_string()),
        None => match chassis_runtime::at(prepared, &model.origin, &values) {
            Ok(runtime) => simulated(&runtime),
            Err(e) => failed(e.to_string()),
        },
    }
}
