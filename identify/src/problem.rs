//! The fit as a weighted least-squares problem: each data file becomes a
//! [`Run`] driven by its inputs, simulated at candidate values and sampled
//! at the file's times, and the residual is the weighted difference between
//! simulated and measured outputs.
//!
//! A data file's inputs are the columns that drive `chassis simulate`:
//! `F_<wheel>` in open loop, `setpoint_<name>` (the names `--setpoint`
//! takes) in closed loop, and `beta_<wheel>` (or `delta_<wheel>`) of every independent steered
//! wheel. Forces and steering are linear between samples, as `--force`
//! knots are; a setpoint is held from each sample to the next, as
//! `--setpoint T:` knots are. Every other column is an output of the model
//! (any column `chassis simulate` writes). The initial state is the first
//! sample's (pose, velocities, steering angles), unless fitted as
//! `initial.<name>`.

use crate::data::{Data, TIME};
use crate::Error;
use chassis_runtime::names::{
    delta_name, initial_names, rim_names, setpoint_names, steered_wheels, straight_ahead, SPEED,
};
use chassis_runtime::run::stream;
use chassis_runtime::{columns, Input, Knots, Named, Prepared, Quantity, Run, Runtime};
use model_dsl::sim::Integrator;
use rayon::prelude::*;
use std::cell::RefCell;
use std::collections::BTreeMap;
use std::rc::Rc;
use std::sync::atomic::{AtomicU64, Ordering};

/// The prefix of a fitted initial state value (`initial.v`).
pub const INITIAL: &str = "initial.";

/// The prefix of a setpoint column (dataset.md's name).
pub const SETPOINT: &str = "setpoint_";

/// The outputs matched when none are named, in this order where present.
const DEFAULT_OUTPUTS: [&str; 6] = ["x", "y", "phi", "v", "v_y", "omega"];

/// One value to fit: a name [`Prepared::value_names`] lists (a parameter,
/// `body.*`, `friction.*`, `controller.*`) or `initial.<name>`, its bounds
/// (infinite where open) and its start (the model's value, or the first
/// sample's, when `None`).
#[derive(Clone, Debug, PartialEq)]
pub struct Parameter {
    pub name: String,
    pub lower: f64,
    pub upper: f64,
    pub guess: Option<f64>,
}

impl Parameter {
    /// A value fitted without bounds from the model's value.
    pub fn free(name: &str) -> Parameter {
        Parameter {
            name: name.to_string(),
            lower: f64::NEG_INFINITY,
            upper: f64::INFINITY,
            guess: None,
        }
    }
}

/// How to fit, besides the values.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// The outputs to match; `None` matches every output column present
    /// among `x, y, phi, v, v_y, omega` and the rim speeds `v_<wheel>`.
    pub outputs: Option<Vec<String>>,
    /// Each output's measurement standard deviation, in its unit; an output
    /// not named gets one estimated from its data ([`noise_level`]).
    pub weights: BTreeMap<String, f64>,
    /// The fit's RK4 step in s; the simulation is sampled at this interval
    /// and interpolated linearly at the data's times.
    pub step: f64,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            outputs: None,
            weights: BTreeMap::new(),
            step: 1e-3,
        }
    }
}

/// One measured output of one file.
#[derive(Clone, Debug)]
struct Output {
    name: String,
    quantity: Quantity,
    measured: Vec<f64>,
    /// The first sample is the initial state itself, so it carries no
    /// residual.
    skip_first: bool,
}

/// One data file made a run.
#[derive(Clone, Debug)]
struct FileRun {
    data: Data,
    run: Run,
    /// Sample times from the first sample.
    times: Vec<f64>,
    outputs: Vec<Output>,
}

/// A fit ready to evaluate from any thread: it holds the model's text, and
/// each thread derives the model from it once (a derived model stays on
/// its thread).
#[derive(Debug)]
pub struct Problem {
    source: String,
    origin: String,
    /// Tells this problem's derived models from every other's.
    id: u64,
    /// The fitted values with their starts resolved.
    pub parameters: Vec<Parameter>,
    files: Vec<FileRun>,
    /// Each output's standard deviation, as given or estimated.
    pub sigmas: BTreeMap<String, f64>,
    step: f64,
}

static PROBLEMS: AtomicU64 = AtomicU64::new(0);

thread_local! {
    /// This thread's derivation of the model of the problem with the id.
    static PREPARED: RefCell<Option<(u64, Rc<Prepared>)>> = const { RefCell::new(None) };
}

/// What one file's simulation gave at its sample times: per output, its
/// simulated values.
#[derive(Clone, Debug, PartialEq)]
pub struct Simulated {
    pub outputs: Vec<(String, Vec<f64>)>,
}

impl Problem {
    /// Checks `data` and `parameters` against the model in `source` (whose
    /// errors name `origin`) and makes the fit's problem. The model must
    /// run at the starts.
    pub fn new(
        source: &str,
        origin: &str,
        data: Vec<Data>,
        parameters: Vec<Parameter>,
        options: &Options,
    ) -> Result<Problem, Error> {
        if data.is_empty() {
            return Err(Error::NoData);
        }
        let model = chassis_runtime::parse(source, origin)?;
        let prepared = Prepared::new(&model).map_err(|error| chassis_runtime::Error::Model {
            origin: origin.to_string(),
            error,
        })?;
        let nominal = chassis_runtime::at(&prepared, origin, &BTreeMap::new())?;
        let step = options.step;
        let files = data
            .into_iter()
            .map(|d| file_run(d, &nominal, options, step))
            .collect::<Result<Vec<_>, _>>()?;
        let parameters = resolve(parameters, &prepared, &nominal, &files)?;
        let sigmas = sigmas(&files, &options.weights)?;
        let residuals: usize = files
            .iter()
            .flat_map(|f| &f.outputs)
            .map(|o| o.measured.len() - usize::from(o.skip_first))
            .sum();
        if parameters.is_empty() || residuals <= parameters.len() {
            return Err(Error::Unfittable {
                parameters: parameters.len(),
                residuals,
            });
        }
        let problem = Problem {
            source: source.to_string(),
            origin: origin.to_string(),
            id: PROBLEMS.fetch_add(1, Ordering::Relaxed),
            parameters,
            files,
            sigmas,
            step,
        };
        PREPARED.set(Some((problem.id, Rc::new(prepared))));
        let start = problem.start();
        problem.residual(&start).map_err(|e| Error::Start {
            reason: e.to_string(),
        })?;
        Ok(problem)
    }

    /// The fitted values' names.
    pub fn names(&self) -> Vec<String> {
        self.parameters.iter().map(|p| p.name.clone()).collect()
    }

    /// The starts.
    pub fn start(&self) -> Vec<f64> {
        self.parameters
            .iter()
            .map(|p| p.guess.expect("resolved"))
            .collect()
    }

    /// The data files, in the order given.
    pub fn data(&self) -> impl Iterator<Item = &Data> {
        self.files.iter().map(|f| &f.data)
    }

    /// Each file's matched outputs' names and measured values.
    pub fn measured(&self) -> Vec<Vec<(String, &[f64])>> {
        self.files
            .iter()
            .map(|f| {
                f.outputs
                    .iter()
                    .map(|o| (o.name.clone(), o.measured.as_slice()))
                    .collect()
            })
            .collect()
    }

    /// The model's values with the model values among `x` written in.
    pub fn values(&self, x: &[f64]) -> BTreeMap<String, f64> {
        self.parameters
            .iter()
            .zip(x)
            .filter(|(p, _)| !p.name.starts_with(INITIAL))
            .map(|(p, v)| (p.name.clone(), *v))
            .collect()
    }

    /// Every file simulated at `x`, sampled at its times.
    pub fn simulate(&self, x: &[f64]) -> Result<Vec<Simulated>, Error> {
        self.with_prepared(|prepared| {
            let runtime = chassis_runtime::at(prepared, &self.origin, &self.values(x))?;
            self.files
                .iter()
                .map(|f| self.simulate_file(&runtime, f, x))
                .collect()
        })
    }

    /// The weighted residual at `x`: per file, per output, per sample
    /// (`simulated - measured) / sigma`.
    pub fn residual(&self, x: &[f64]) -> Result<Vec<f64>, Error> {
        let simulated = self.simulate(x)?;
        let mut r = Vec::new();
        for (file, sim) in self.files.iter().zip(&simulated) {
            for (output, (_, values)) in file.outputs.iter().zip(&sim.outputs) {
                let sigma = self.sigmas[&output.name];
                let skip = usize::from(output.skip_first);
                r.extend(
                    values[skip..]
                        .iter()
                        .zip(&output.measured[skip..])
                        .map(|(s, m)| (s - m) / sigma),
                );
            }
        }
        Ok(r)
    }

    /// The residual's Jacobian at `x` (whose residual is `r`) by central
    /// differences, its columns simulated in parallel. A column whose
    /// forward or backward point lies outside the bounds, or where the
    /// model does not run (`mu_s < mu_k`), takes the one-sided difference
    /// on the other side, from `r`; a column with neither is 0.
    pub fn jacobian(&self, x: &[f64], r: &[f64]) -> Vec<Vec<f64>> {
        (0..x.len())
            .into_par_iter()
            .map(|j| {
                let p = &self.parameters[j];
                // The cube root of the machine epsilon balances truncation
                // against rounding in a central difference.
                let h = 6e-6 * x[j].abs().max(1e-3);
                let at = |v: f64| {
                    if v < p.lower || v > p.upper {
                        return None;
                    }
                    let mut y = x.to_vec();
                    y[j] = v;
                    self.residual(&y).ok()
                };
                match (at(x[j] + h), at(x[j] - h)) {
                    (Some(a), Some(b)) => {
                        a.iter().zip(&b).map(|(a, b)| (a - b) / (2.0 * h)).collect()
                    }
                    (Some(a), None) => a.iter().zip(r).map(|(a, r)| (a - r) / h).collect(),
                    (None, Some(b)) => r.iter().zip(&b).map(|(r, b)| (r - b) / h).collect(),
                    (None, None) => vec![0.0; r.len()],
                }
            })
            .collect()
    }

    /// Per file and output, the residual's RMS in the output's unit at the
    /// residual `r` ([`Problem::residual`]).
    pub fn rms(&self, r: &[f64]) -> Vec<Vec<(String, f64, usize)>> {
        let mut at = 0;
        self.files
            .iter()
            .map(|f| {
                f.outputs
                    .iter()
                    .map(|o| {
                        let n = o.measured.len() - usize::from(o.skip_first);
                        let sigma = self.sigmas[&o.name];
                        let sum: f64 = r[at..at + n].iter().map(|e| (e * sigma).powi(2)).sum();
                        at += n;
                        (o.name.clone(), (sum / n as f64).sqrt(), n)
                    })
                    .collect()
            })
            .collect()
    }

    fn simulate_file(
        &self,
        runtime: &Runtime,
        file: &FileRun,
        x: &[f64],
    ) -> Result<Simulated, Error> {
        let mut run = file.run.clone();
        for (p, v) in self.parameters.iter().zip(x) {
            if let Some(name) = p.name.strip_prefix(INITIAL) {
                set_initial(&mut run.initial, name, *v, runtime);
            }
        }
        let (scenario, config) = run.plan(runtime)?;
        let n = file.times.len();
        let mut out: Vec<Vec<f64>> = vec![Vec::with_capacity(n); file.outputs.len()];
        let mut before: Option<(f64, Vec<f64>)> = None;
        let mut now = vec![0.0; file.outputs.len()];
        let mut j = 0;
        stream(runtime, &scenario, &config, &mut |s, body| {
            for (v, o) in now.iter_mut().zip(&file.outputs) {
                *v = o.quantity.number(s, body);
            }
            while j < n && file.times[j] <= s.t {
                let tau = file.times[j];
                for (k, column) in out.iter_mut().enumerate() {
                    column.push(match &before {
                        Some((t0, b)) if s.t > *t0 => {
                            let w = (tau - t0) / (s.t - t0);
                            b[k] + w * (now[k] - b[k])
                        }
                        _ => now[k],
                    });
                }
                j += 1;
            }
            match &mut before {
                Some((t0, b)) => {
                    *t0 = s.t;
                    b.copy_from_slice(&now);
                }
                None => before = Some((s.t, now.clone())),
            }
        })?;
        // The last sample lies at the duration, which rounding may put a
        // hair before the file's last time: it stands for the rest.
        if let Some((_, last)) = &before {
            for (column, v) in out.iter_mut().zip(last) {
                column.resize(n, *v);
            }
        }
        Ok(Simulated {
            outputs: file
                .outputs
                .iter()
                .map(|o| o.name.clone())
                .zip(out)
                .collect(),
        })
    }

    /// Calls `f` with this thread's derivation of the model, deriving it on
    /// the thread's first use.
    fn with_prepared<R>(&self, f: impl FnOnce(&Prepared) -> Result<R, Error>) -> Result<R, Error> {
        let cached = PREPARED.with_borrow(|slot| {
            slot.as_ref()
                .filter(|(id, _)| *id == self.id)
                .map(|(_, p)| Rc::clone(p))
        });
        let prepared = match cached {
            Some(p) => p,
            None => {
                let model = chassis_runtime::parse(&self.source, &self.origin)?;
                let prepared =
                    Prepared::new(&model).map_err(|error| chassis_runtime::Error::Model {
                        origin: self.origin.clone(),
                        error,
                    })?;
                let prepared = Rc::new(prepared);
                PREPARED.set(Some((self.id, Rc::clone(&prepared))));
                prepared
            }
        };
        f(&prepared)
    }

    /// The fit's integrator.
    pub fn integrator(&self) -> Integrator {
        Integrator::Rk4 { step: self.step }
    }
}

/// Sets the initial value `name`; a velocity replaces the data's
/// velocities given in another form (mobility velocities, forward speed,
/// rim speeds), which the runtime takes one at a time.
fn set_initial(initial: &mut Named, name: &str, value: f64, runtime: &Runtime) {
    let forms: [Vec<String>; 3] = [
        runtime.eta().to_vec(),
        vec![SPEED.to_string()],
        rim_names(runtime),
    ];
    if let Some(form) = forms.iter().find(|f| f.iter().any(|n| n == name)) {
        initial.retain(|k, _| !forms.iter().any(|f| f.contains(k)) || form.contains(k));
    }
    initial.insert(name.to_string(), value);
}

/// `data` as a run of `nominal`: its inputs, outputs and initial state.
fn file_run(data: Data, nominal: &Runtime, options: &Options, step: f64) -> Result<FileRun, Error> {
    let t = data.time();
    let t0 = t[0];
    let times: Vec<f64> = t.iter().map(|v| v - t0).collect();
    let closed = data.names.iter().any(|n| n.starts_with(SETPOINT));
    let wheels = nominal.wheels();
    let mut inputs: Vec<String> = match closed {
        true => setpoint_names(nominal)?
            .iter()
            .map(|n| format!("{SETPOINT}{n}"))
            .collect(),
        false => wheels.iter().map(|w| format!("F_{w}")).collect(),
    };
    for w in steered_wheels(nominal) {
        inputs.push(format!("beta_{w}"));
        inputs.push(delta_name(&w));
    }
    let all: Vec<columns::Column> = columns::columns(nominal, closed);
    let outputs_known: Vec<String> = all
        .iter()
        .map(|c| c.name.clone())
        .filter(|n| n != TIME && !inputs.contains(n))
        .collect();
    for name in &data.names {
        if name != TIME && !inputs.contains(name) && !outputs_known.contains(name) {
            return Err(Error::UnknownColumn {
                path: data.path.clone(),
                column: name.clone(),
                inputs,
                outputs: outputs_known,
            });
        }
    }
    let wanted: Vec<String> = match &options.outputs {
        Some(names) => {
            for name in names {
                if data.column(name).is_none() || inputs.contains(name) {
                    return Err(Error::MissingOutput {
                        path: data.path.clone(),
                        column: name.clone(),
                        input: inputs.contains(name),
                    });
                }
            }
            names.clone()
        }
        None => DEFAULT_OUTPUTS
            .iter()
            .map(|n| n.to_string())
            .chain(rim_names(nominal))
            .filter(|n| data.column(n).is_some() && outputs_known.contains(n))
            .collect(),
    };
    if wanted.is_empty() {
        return Err(Error::NoOutputs {
            path: data.path.clone(),
        });
    }
    let initial = initial_of(&data, nominal);
    let outputs = wanted
        .iter()
        .map(|name| Output {
            name: name.clone(),
            quantity: all
                .iter()
                .find(|c| &c.name == name)
                .expect("an output is a column")
                .quantity,
            measured: data.column(name).expect("checked").to_vec(),
            skip_first: initial.contains_key(name),
        })
        .collect();
    let knots = |column: &str| -> Option<Knots> {
        data.column(column)
            .map(|values| times.iter().copied().zip(values.iter().copied()).collect())
    };
    let input = match closed {
        true => Input::Schedule(schedule(&data, &times)),
        false => Input::Forces(
            wheels
                .iter()
                .filter_map(|w| knots(&format!("F_{w}")).map(|k| (w.clone(), k)))
                .collect(),
        ),
    };
    // A wheel's steering from its `beta_` column, else from its `delta_`
    // column (`chassis simulate` writes both; they are one input).
    let (mut steer, mut delta) = (Vec::new(), Vec::new());
    for w in steered_wheels(nominal) {
        if let Some(k) = knots(&format!("beta_{w}")) {
            steer.push((w, k));
        } else if let Some(k) = knots(&delta_name(&w)) {
            delta.push((w, k));
        }
    }
    let run = Run {
        duration: times[times.len() - 1],
        dt: step,
        integrator: Integrator::Rk4 { step },
        input,
        initial,
        friction: true,
        steer,
        delta,
    };
    Ok(FileRun {
        data,
        run,
        times,
        outputs,
    })
}

/// The setpoint columns as knots where any of them changes.
fn schedule(data: &Data, times: &[f64]) -> Vec<(f64, Named)> {
    let columns: Vec<(&str, &[f64])> = data
        .names
        .iter()
        .filter_map(|n| {
            n.strip_prefix(SETPOINT)
                .map(|s| (s, data.column(n).expect("named")))
        })
        .collect();
    let at = |i: usize| -> Named {
        columns
            .iter()
            .map(|(name, values)| (name.to_string(), values[i]))
            .collect()
    };
    let mut knots = vec![(0.0, at(0))];
    for (i, &t) in times.iter().enumerate().skip(1) {
        let values = at(i);
        if values != knots[knots.len() - 1].1 {
            knots.push((t, values));
        }
    }
    knots
}

/// The initial state the first sample gives: the pose coordinates present,
/// the velocities in the first form the data give (mobility velocities,
/// the forward speed, rim speeds), and the steering and castor angles.
fn initial_of(data: &Data, nominal: &Runtime) -> Named {
    let first = |name: &str| data.column(name).map(|c| c[0]);
    let mut initial = Named::new();
    let take = |names: &[String], initial: &mut Named| {
        for n in names {
            if let Some(v) = first(n) {
                initial.insert(n.clone(), v);
            }
        }
    };
    take(&["x", "y", "phi"].map(String::from), &mut initial);
    let speed = match chassis_runtime::names::takes_speed(nominal) {
        true => vec![SPEED.to_string()],
        false => Vec::new(),
    };
    let forms = [nominal.eta().to_vec(), speed, rim_names(nominal)];
    // The runtime takes one form; names of it that the data lack are 0.
    if let Some(form) = forms.iter().find(|f| f.iter().any(|n| first(n).is_some())) {
        take(form, &mut initial);
    }
    take(&nominal.dynamics.angles, &mut initial);
    let from_ahead: Vec<String> = straight_ahead(nominal)
        .into_iter()
        .filter(|(w, _)| first(&format!("beta_{w}")).is_none())
        .map(|(w, _)| delta_name(&w))
        .collect();
    take(&from_ahead, &mut initial);
    initial
}

/// The fitted values checked against the model, their starts resolved: the
/// guess, else the model's value (or the first file's initial value)
/// moved into the bounds.
fn resolve(
    parameters: Vec<Parameter>,
    prepared: &Prepared,
    nominal: &Runtime,
    files: &[FileRun],
) -> Result<Vec<Parameter>, Error> {
    let mut known = prepared.value_names();
    known.extend(
        initial_names(nominal)
            .iter()
            .map(|n| format!("{INITIAL}{n}")),
    );
    let mut resolved: Vec<Parameter> = Vec::with_capacity(parameters.len());
    for mut p in parameters {
        if !known.contains(&p.name) {
            return Err(Error::UnknownName {
                name: p.name,
                known,
            });
        }
        if resolved.iter().any(|q| q.name == p.name) {
            return Err(Error::FittedTwice { name: p.name });
        }
        if p.lower.is_nan() || p.upper.is_nan() || p.lower > p.upper {
            return Err(Error::Bounds {
                name: p.name,
                lower: p.lower,
                upper: p.upper,
            });
        }
        let guess = match p.guess {
            Some(g) if !(p.lower..=p.upper).contains(&g) => {
                return Err(Error::GuessOutside {
                    name: p.name,
                    guess: g,
                    lower: p.lower,
                    upper: p.upper,
                })
            }
            Some(g) => g,
            None => {
                let model = match p.name.strip_prefix(INITIAL) {
                    Some(n) => files[0].run.initial.get(n).copied().unwrap_or(0.0),
                    None => group_value(&p.name, nominal),
                };
                model.clamp(p.lower, p.upper)
            }
        };
        p.guess = Some(guess);
        resolved.push(p);
    }
    Ok(resolved)
}

/// The model's value of `name`; a gain group (`controller.kp`) has its
/// first channel's.
fn group_value(name: &str, nominal: &Runtime) -> f64 {
    nominal.values.get(name).copied().unwrap_or_else(|| {
        nominal
            .values
            .iter()
            .find(|(k, _)| {
                k.strip_prefix(name)
                    .is_some_and(|rest| rest.starts_with('.'))
            })
            .map_or(0.0, |(_, v)| *v)
    })
}

/// Every output's standard deviation: the given weight, else its noise
/// level in all files' data together.
fn sigmas(
    files: &[FileRun],
    weights: &BTreeMap<String, f64>,
) -> Result<BTreeMap<String, f64>, Error> {
    let mut names: Vec<String> = Vec::new();
    for o in files.iter().flat_map(|f| &f.outputs) {
        if !names.contains(&o.name) {
            names.push(o.name.clone());
        }
    }
    for (column, &sigma) in weights {
        if !(names.contains(column) && sigma.is_finite() && sigma > 0.0) {
            return Err(Error::Weight {
                column: column.clone(),
                sigma,
                outputs: names,
            });
        }
    }
    Ok(names
        .iter()
        .map(|name| {
            let sigma = weights.get(name).copied().unwrap_or_else(|| {
                let series: Vec<&[f64]> = files
                    .iter()
                    .flat_map(|f| &f.outputs)
                    .filter(|o| &o.name == name)
                    .map(|o| o.measured.as_slice())
                    .collect();
                noise_level(&series)
            });
            (name.clone(), sigma)
        })
        .collect())
}

/// A measured signal's noise standard deviation, from its second
/// differences `y[i+1] - 2 y[i] + y[i-1]`: for a signal smooth on the
/// sampling scale they are the noise's, whose variance is 6 sigma^2. The
/// median absolute value (times 1.4826, a normal's ratio to sigma) is not
/// moved by the few kinks at breakaway; where most differences are 0
/// (quantised, or noise-free), their RMS, else 1.
pub fn noise_level(series: &[&[f64]]) -> f64 {
    let mut second: Vec<f64> = series
        .iter()
        .flat_map(|y| y.windows(3).map(|w| (w[2] - 2.0 * w[1] + w[0]).abs()))
        .collect();
    if second.is_empty() {
        return 1.0;
    }
    second.sort_by(f64::total_cmp);
    let median = second[second.len() / 2];
    let sigma = if median > 0.0 {
        1.4826 * median / 6f64.sqrt()
    } else {
        (second.iter().map(|d| d * d).sum::<f64>() / second.len() as f64 / 6.0).sqrt()
    };
    if sigma > 0.0 {
        sigma
    } else {
        1.0
    }
}
