//! The environments under `chassis.gym` (python.md): `num_envs` runs of one
//! model, each a [`Driven`] run of the runtime, stepped together in one
//! call (no Python loop over environments), each with its task's target,
//! its observation and, for the built-in tasks, its reward. Resets and the
//! randomness behind them are the Python side's (`chassis/gym.py`).

use crate::errors::{self, input_error};
use crate::Model;
use chassis_runtime::driven::{Control, Driven};
use chassis_runtime::{Error, Runtime};
use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use std::collections::BTreeMap;

/// A target as the tasks give it: a pose `[x, y, phi]` moving at forward
/// speed `v` and turn rate `omega` from `t = 0` (a still goal for `v =
/// omega = 0`, a circle for both non-zero).
pub const TARGET: usize = 5;

/// A goal is reached within this distance in m ...
const GOAL_DISTANCE: f64 = 0.05;
/// ... and this heading error in rad.
const GOAL_HEADING: f64 = 0.2;
/// Metres of `goto`'s distance per radian of heading error.
const HEADING_WEIGHT: f64 = 0.1;

/// A task whose reward the environments compute themselves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Task {
    /// `-|p - p_ref(t)|`: the distance from the moving reference point.
    TrackCircle,
    /// `-(|p - g| + 0.1 m/rad |phi - phi_g|)`, terminated at the goal.
    Goto,
    /// A Python task object's: the reward is its own.
    Python,
}

impl Task {
    fn named(py: Python<'_>, name: Option<&str>) -> PyResult<Task> {
        match name {
            Some("track_circle") => Ok(Task::TrackCircle),
            Some("goto") => Ok(Task::Goto),
            None => Ok(Task::Python),
            Some(other) => Err(input_error(
                py,
                "task",
                &format!(
                    "`{other}` is not a task; expected `track_circle`, `goto` or a task object"
                ),
            )),
        }
    }

    /// The reward and whether the episode ends at observation `obs`.
    pub fn reward(self, obs: &[f64]) -> (f64, bool) {
        let distance = obs[0].hypot(obs[1]);
        match self {
            Task::TrackCircle => (-distance, false),
            Task::Goto => {
                let heading = obs[3].atan2(obs[2]).abs();
                (
                    -(distance + HEADING_WEIGHT * heading),
                    distance < GOAL_DISTANCE && heading < GOAL_HEADING,
                )
            }
            Task::Python => (0.0, false),
        }
    }
}

/// The pose of `target` at time `t`.
fn target_pose(target: &[f64; TARGET], t: f64) -> [f64; 3] {
    let [x, y, phi, v, omega] = *target;
    if omega == 0.0 {
        return [x + v * t * phi.cos(), y + v * t * phi.sin(), phi];
    }
    let turned = phi + omega * t;
    let radius = v / omega;
    [
        x + radius * (turned.sin() - phi.sin()),
        y - radius * (turned.cos() - phi.cos()),
        turned,
    ]
}

/// The observation of a robot at `pose` with mobility velocities `eta` and
/// rim speeds `rim` at time `t` into `out`: its position relative to the
/// target's in the target's frame, the cosine and sine of its heading
/// relative to the target's, then `eta` and `rim`.
pub fn observe(
    pose: &[f64; 3],
    eta: &[f64],
    rim: &[f64],
    target: &[f64; TARGET],
    t: f64,
    out: &mut [f64],
) {
    let [xr, yr, phir] = target_pose(target, t);
    let (s, c) = phir.sin_cos();
    let (dx, dy) = (pose[0] - xr, pose[1] - yr);
    let heading = pose[2] - phir;
    out[0] = c * dx + s * dy;
    out[1] = -s * dx + c * dy;
    out[2] = heading.cos();
    out[3] = heading.sin();
    out[4..4 + eta.len()].copy_from_slice(eta);
    out[4 + eta.len()..].copy_from_slice(rim);
}

/// What one call of [`Envs::step`] returns: observations `[n, d]`,
/// rewards, terminations, times and poses `[n, 3]`.
type Stepped<'py> = (
    Bound<'py, PyArray2<f32>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<bool>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray2<f64>>,
);

/// `num_envs` runs of one model driven step by step.
#[pyclass(unsendable, module = "chassis._native")]
pub struct Envs {
    // Declared before `runtime`, so dropped before the runtime they borrow.
    envs: Vec<Driven<'static>>,
    targets: Vec<[f64; TARGET]>,
    runtime: Box<Runtime>,
    control: Control,
    task: Task,
    dt: f64,
    step: f64,
    friction: bool,
    /// The names of an action's values, in order.
    #[pyo3(get)]
    inputs: Vec<String>,
    /// The names of an observation's values, in order.
    #[pyo3(get)]
    observations: Vec<String>,
    /// The model's force limit in N, `None` without a `controller` block.
    #[pyo3(get)]
    force_limit: Option<f64>,
}

impl Envs {
    /// The runtime, borrowed for as long as the environments live.
    fn runtime(&self) -> &'static Runtime {
        // SAFETY: the runtime is boxed, so it does not move when `self`
        // does; it is never replaced, and every `Driven` that borrows it is
        // in `self.envs`, which is dropped first (fields drop in order).
        unsafe { &*(self.runtime.as_ref() as *const Runtime) }
    }

    /// A new run at the origin, at rest.
    fn start(&self) -> Result<Driven<'static>, Error> {
        Driven::new(
            self.runtime(),
            self.control,
            self.step,
            &BTreeMap::new(),
            self.friction,
        )
    }

    fn width(&self) -> usize {
        self.observations.len()
    }

    /// Environment `i`'s observation into `out`.
    fn observe_into(&self, i: usize, out: &mut [f64]) {
        let s = self.envs[i].sample();
        observe(&s.pose, &s.eta, &s.rim_speed, &self.targets[i], s.t, out);
    }
}

#[pymethods]
impl Envs {
    /// `num_envs` runs of `model` at `values`, driven by `control`
    /// (`"setpoint"` or `"forces"`) for `dt` s a step in RK4 steps of
    /// `step` s; `task` is a built-in task's name, or `None` for a Python
    /// task object.
    #[new]
    #[allow(clippy::too_many_arguments)]
    #[pyo3(signature = (model, *, num_envs, control, task, dt, step, friction, values))]
    fn new(
        py: Python<'_>,
        model: &Bound<'_, Model>,
        num_envs: usize,
        control: &str,
        task: Option<&str>,
        dt: f64,
        step: f64,
        friction: bool,
        values: BTreeMap<String, f64>,
    ) -> PyResult<Envs> {
        let control = match control {
            "setpoint" => Control::Setpoint,
            "forces" => Control::Forces,
            other => {
                return Err(input_error(
                    py,
                    "control",
                    &format!("`{other}` is not a control; expected `setpoint` or `forces`"),
                ))
            }
        };
        let task = Task::named(py, task)?;
        if num_envs == 0 {
            return Err(input_error(py, "num_envs", "give at least one environment"));
        }
        for (argument, value) in [("dt", dt), ("step", step)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(input_error(
                    py,
                    argument,
                    &format!("must be a number of seconds > 0, not {value}"),
                ));
            }
        }
        let model = model.get();
        let to_py = |e: Error| errors::to_py(py, &e);
        let prepared = model.prepared().map_err(to_py)?;
        let runtime = chassis_runtime::at(&prepared, &model.origin, &values).map_err(to_py)?;
        let inputs = control
            .inputs(&runtime)
            .map_err(|e| input_error(py, "control", &e.to_string()))?;
        let mut observations: Vec<String> = ["dx", "dy", "cos_dphi", "sin_dphi"]
            .map(String::from)
            .to_vec();
        observations.extend(runtime.eta().iter().cloned());
        observations.extend(chassis_runtime::names::rim_names(&runtime));
        let mut envs = Envs {
            envs: Vec::with_capacity(num_envs),
            targets: vec![[0.0; TARGET]; num_envs],
            force_limit: runtime.controller.as_ref().map(|c| c.force_limit),
            runtime: Box::new(runtime),
            control,
            task,
            dt,
            step,
            friction,
            inputs,
            observations,
        };
        for _ in 0..num_envs {
            let run = envs.start().map_err(to_py)?;
            envs.envs.push(run);
        }
        Ok(envs)
    }

    /// Starts environments `indices` again at the origin, at rest, each
    /// with its row of `targets` (`[len(indices), 5]`).
    fn reset(
        &mut self,
        py: Python<'_>,
        indices: Vec<usize>,
        targets: PyReadonlyArray2<'_, f64>,
    ) -> PyResult<()> {
        let targets = targets.as_array();
        if targets.shape() != [indices.len(), TARGET] {
            return Err(input_error(
                py,
                "targets",
                &format!(
                    "expected shape ({}, {TARGET}), not {:?}",
                    indices.len(),
                    targets.shape()
                ),
            ));
        }
        for (row, &i) in indices.iter().enumerate() {
            if i >= self.envs.len() {
                return Err(input_error(py, "indices", &format!("no environment {i}")));
            }
            let target: Vec<f64> = targets.row(row).to_vec();
            self.targets[i].copy_from_slice(&target);
            self.envs[i] = self.start().map_err(|e| errors::to_py(py, &e))?;
        }
        Ok(())
    }

    /// Every environment's observation now, `[num_envs, d]`.
    fn observe<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f32>> {
        let width = self.width();
        let mut row = vec![0.0; width];
        let mut out = Array2::<f32>::zeros((self.envs.len(), width));
        for i in 0..self.envs.len() {
            self.observe_into(i, &mut row);
            for (o, v) in out.row_mut(i).iter_mut().zip(&row) {
                *o = *v as f32;
            }
        }
        out.into_pyarray(py)
    }

    /// Holds each environment's row of `actions` (`[num_envs, inputs]`)
    /// for one control step, except where `skip` is set (an environment
    /// just reset: its observation is the reset's, its reward 0).
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: PyReadonlyArray2<'py, f64>,
        skip: PyReadonlyArray1<'py, bool>,
    ) -> PyResult<Stepped<'py>> {
        let actions = actions.as_array();
        let skip = skip.as_array();
        let n = self.envs.len();
        if actions.shape() != [n, self.inputs.len()] || skip.len() != n {
            return Err(input_error(
                py,
                "action",
                &format!(
                    "expected shape ({n}, {}) (one value per input: {}), not {:?}",
                    self.inputs.len(),
                    chassis_runtime::quoted(&self.inputs),
                    actions.shape()
                ),
            ));
        }
        let width = self.width();
        let mut obs = Array2::<f32>::zeros((n, width));
        let mut reward = Array1::<f64>::zeros(n);
        let mut terminated = Array1::<bool>::from_elem(n, false);
        let mut time = Array1::<f64>::zeros(n);
        let mut pose = Array2::<f64>::zeros((n, 3));
        let mut row = vec![0.0; width];
        let mut input = vec![0.0; self.inputs.len()];
        for i in 0..n {
            if !skip[i] {
                for (v, a) in input.iter_mut().zip(actions.row(i)) {
                    *v = *a;
                }
                self.envs[i].step(&input, self.dt).map_err(|e| {
                    errors::SimulationError::new_err(format!("environment {i}: {e}"))
                })?;
            }
            self.observe_into(i, &mut row);
            if !skip[i] {
                (reward[i], terminated[i]) = self.task.reward(&row);
            }
            for (o, v) in obs.row_mut(i).iter_mut().zip(&row) {
                *o = *v as f32;
            }
            let s = self.envs[i].sample();
            time[i] = s.t;
            for (p, v) in pose.row_mut(i).iter_mut().zip(&s.pose) {
                *p = *v;
            }
        }
        Ok((
            obs.into_pyarray(py),
            reward.into_pyarray(py),
            terminated.into_pyarray(py),
            time.into_pyarray(py),
            pose.into_pyarray(py),
        ))
    }

    /// A built-in task's reward and termination at observation `obs`.
    #[staticmethod]
    fn task_reward(py: Python<'_>, task: &str, obs: Vec<f64>) -> PyResult<(f64, bool)> {
        let task = Task::named(py, Some(task))?;
        if obs.len() < 4 {
            return Err(input_error(
                py,
                "obs",
                "an observation starts with dx, dy, cos_dphi, sin_dphi",
            ));
        }
        Ok(task.reward(&obs))
    }
}
