//! `chassis._native`, the native module under the Python package `chassis`
//! (python.md): a model loaded or parsed, one run ([`Model::simulate`]) and
//! many in parallel ([`Model::rollout`]), all through `chassis_runtime`,
//! the runtime `chassis simulate` calls, so a run described by the same
//! names gives the same bits. The Pythonic API (keyword forms, pandas) is
//! the pure-Python package beside this crate.

mod errors;
pub mod gym;
mod rollout;
mod run;

use chassis_runtime::report::{self, Report};
use chassis_runtime::{Error, Knots, Prepared};
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use std::cell::RefCell;
use std::collections::BTreeMap;
use std::rc::Rc;
use std::sync::atomic::{AtomicU64, Ordering};

use run::{Args, Drive, Steering};

/// A model: its text (a derived model holds reference-counted expressions
/// and stays on its thread, so each thread derives its own from the text)
/// and what Python reads of it.
#[pyclass(frozen, module = "chassis._native")]
pub struct Model {
    /// Tells this model apart from every other in the process, so a
    /// thread's derivation is never one of another model.
    id: u64,
    source: String,
    origin: String,
    #[pyo3(get)]
    name: String,
    /// Every wheel, in declaration order.
    #[pyo3(get)]
    wheels: Vec<String>,
    /// The actuated wheels, which `forces` names.
    #[pyo3(get)]
    actuated_wheels: Vec<String>,
    /// Every value `values` can name, with the model's value.
    values: Vec<(String, f64)>,
}

static MODELS: AtomicU64 = AtomicU64::new(0);

thread_local! {
    /// This thread's derivation of the model with the id.
    static PREPARED: RefCell<Option<(u64, Rc<Prepared>)>> = const { RefCell::new(None) };
}

impl Model {
    /// Parses and derives `source`, checking that the model runs at its
    /// own values; errors name `origin`. A model without a `body` block
    /// has no dynamics: it loads for `derive`, and a run of it raises the
    /// error that says so.
    fn new(source: String, origin: String) -> Result<Model, Error> {
        let model = chassis_runtime::parse(&source, &origin)?;
        let id = MODELS.fetch_add(1, Ordering::Relaxed);
        let prepared = match derive(id, &source, &origin) {
            Ok(prepared) => prepared,
            Err(_) if model.body.is_none() => return Model::kinematic(&model, id, source, origin),
            Err(e) => return Err(e),
        };
        let nominal = chassis_runtime::at(&prepared, &origin, &BTreeMap::new())?;
        let values = prepared
            .value_names()
            .into_iter()
            .filter_map(|name| value_of(&nominal.values, &name).map(|v| (name, v)))
            .collect();
        Ok(Model {
            id,
            name: model.name.clone(),
            wheels: model.wheels.iter().map(|w| w.name.clone()).collect(),
            actuated_wheels: nominal.wheels().to_vec(),
            values,
            source,
            origin,
        })
    }

    /// A model without dynamics ([`Model::new`]): its kinematics derived
    /// (errors there are the model's), its values its parameters.
    fn kinematic(
        model: &model_dsl::Model,
        id: u64,
        source: String,
        origin: String,
    ) -> Result<Model, Error> {
        report::derivation(model, &origin)?;
        let values = model
            .values(&BTreeMap::new())
            .map_err(|e| Error::Evaluate {
                what: "the parameters",
                reason: e.to_string(),
            })?;
        Ok(Model {
            id,
            name: model.name.clone(),
            wheels: model.wheels.iter().map(|w| w.name.clone()).collect(),
            actuated_wheels: model
                .wheels
                .iter()
                .filter(|w| w.actuated)
                .map(|w| w.name.clone())
                .collect(),
            values: model
                .params
                .iter()
                .filter_map(|p| values.get(&p.name).map(|v| (p.name.clone(), *v)))
                .collect(),
            source,
            origin,
        })
    }

    /// This thread's derivation of the model.
    fn prepared(&self) -> Result<Rc<Prepared>, Error> {
        derive(self.id, &self.source, &self.origin)
    }
}

/// The derivation of model `id` (text `source`) on this thread, derived on
/// the thread's first call for it.
fn derive(id: u64, source: &str, origin: &str) -> Result<Rc<Prepared>, Error> {
    let cached = PREPARED.with_borrow(|slot| {
        slot.as_ref()
            .filter(|(held, _)| *held == id)
            .map(|(_, p)| Rc::clone(p))
    });
    if let Some(prepared) = cached {
        return Ok(prepared);
    }
    let model = chassis_runtime::parse(source, origin)?;
    let prepared = Rc::new(Prepared::new(&model).map_err(|error| Error::Model {
        origin: origin.to_string(),
        error,
    })?);
    PREPARED.set(Some((id, Rc::clone(&prepared))));
    Ok(prepared)
}

/// The value of `name` among a runtime's `values`: a value's own, or for a
/// gain group (`controller.kp`) the value all its channels share; `None`
/// for a group whose channels differ.
fn value_of(values: &BTreeMap<String, f64>, name: &str) -> Option<f64> {
    if let Some(v) = values.get(name) {
        return Some(*v);
    }
    let prefix = format!("{name}.");
    let mut members = values
        .iter()
        .filter(|(k, _)| k.starts_with(&prefix))
        .map(|(_, v)| *v);
    let first = members.next()?;
    members.all(|v| v == first).then_some(first)
}

/// Reads and parses the model file at `path`.
#[pyfunction]
fn load(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Model> {
    let origin = path.display().to_string();
    let source = chassis_runtime::read(&path).map_err(|e| errors::to_py(py, &e))?;
    Model::new(source, origin).map_err(|e| errors::to_py(py, &e))
}

/// Parses model text; errors name `origin`.
#[pyfunction]
#[pyo3(signature = (text, origin = "<string>".to_string()), text_signature = "(text, origin='<string>')")]
fn parse(py: Python<'_>, text: String, origin: String) -> PyResult<Model> {
    Model::new(text, origin).map_err(|e| errors::to_py(py, &e))
}

/// Columns of one run: names, units, and each column's values.
type Table<'py> = (Vec<String>, Vec<String>, Vec<Bound<'py, PyArray1<f64>>>);

#[pymethods]
impl Model {
    /// Every value `values` can name, with the model's value.
    #[getter]
    fn parameters(&self) -> BTreeMap<String, f64> {
        self.values.iter().cloned().collect()
    }

    /// The names of `parameters` in the model's order.
    #[getter]
    fn parameter_names(&self) -> Vec<String> {
        self.values.iter().map(|(n, _)| n.clone()).collect()
    }

    /// `chassis derive --json`'s object at the point `at` (its `--at`
    /// names) as JSON text, and the point's coordination warnings.
    fn derive_json(
        &self,
        py: Python<'_>,
        at: BTreeMap<String, f64>,
    ) -> PyResult<(String, Vec<String>)> {
        let derived = chassis_runtime::parse(&self.source, &self.origin)
            .and_then(|model| Report::new(&model, &self.origin, &at));
        match derived {
            Ok(report) => Ok((report.json().to_string(), report.warnings)),
            // The forward speed is `at`'s here, not a setpoint's.
            Err(e @ Error::SpeedUndetermined { .. }) => {
                Err(errors::input_error(py, "at", &e.to_string()))
            }
            Err(e) => Err(errors::to_py(py, &e)),
        }
    }

    /// One run, as `chassis simulate` makes it from the same flags.
    #[allow(clippy::too_many_arguments)]
    #[pyo3(signature = (*, duration, dt, integrator, step, rtol, atol, friction, kinematic, values, initial, forces, setpoint, schedule, steer, delta))]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        duration: f64,
        dt: f64,
        integrator: String,
        step: Option<f64>,
        rtol: f64,
        atol: f64,
        friction: bool,
        kinematic: bool,
        values: BTreeMap<String, f64>,
        initial: BTreeMap<String, f64>,
        forces: Option<Vec<(String, Knots)>>,
        setpoint: Option<BTreeMap<String, f64>>,
        schedule: Option<Vec<(f64, BTreeMap<String, f64>)>>,
        steer: Vec<(String, Knots)>,
        delta: Vec<(String, Knots)>,
    ) -> PyResult<Table<'py>> {
        let args = Args::new(py, duration, dt, &integrator, step, rtol, atol)?;
        let drive = Drive {
            forces,
            setpoint,
            schedule,
        };
        let run = args
            .run(
                drive,
                initial,
                friction,
                kinematic,
                Steering { steer, delta },
            )
            .map_err(|b| b.to_py(py))?;
        let outcome = py.detach(|| -> Result<_, Error> {
            let prepared = self.prepared()?;
            let runtime = chassis_runtime::at(&prepared, &self.origin, &values)?;
            let columns = run.columns(&runtime);
            // The stream fills one buffer per column, which becomes its array.
            let (data, result) = rollout::simulate(&run, &runtime);
            result.map(|()| (columns, data))
        });
        let (columns, data) = outcome.map_err(|e| errors::to_py(py, &e))?;
        Ok((
            columns.iter().map(|c| c.name.clone()).collect(),
            columns.iter().map(|c| c.unit.to_string()).collect(),
            data.into_iter().map(|c| c.into_pyarray(py)).collect(),
        ))
    }
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add_class::<Model>()?;
    m.add_class::<gym::Envs>()?;
    m.add_function(wrap_pyfunction!(load, m)?)?;
    m.add_function(wrap_pyfunction!(parse, m)?)?;
    m.add_function(wrap_pyfunction!(rollout::rollout, m)?)?;
    m.add("ModelError", py.get_type::<errors::ModelError>())?;
    m.add("InputError", py.get_type::<errors::InputError>())?;
    m.add("SimulationError", py.get_type::<errors::SimulationError>())?;
    Ok(())
}
