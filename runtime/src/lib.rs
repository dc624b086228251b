//! The one place a chassis front end goes to run a model: load a model
//! file or source, apply named values (parameters and `block.key`), build
//! the inputs from named knots (forces, setpoints, steering), run with
//! either integrator, stream the samples, and name the output columns with
//! their units. `chassis simulate`, `chassis dataset`, `chassis experiment`
//! and `verify` all run through it, so a run described by the same names
//! gives the same bits in each. Errors are typed values ([`Error`]) worded
//! for any caller: the command line adds its flags, a dataset its spec's
//! positions.
//!
//! ```
//! use chassis_runtime::{prepare, Input, Run};
//! use chassis_runtime::model_dsl::sim::Integrator;
//! use std::collections::BTreeMap;
//!
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/paper_diff_drive.chassis");
//! let model = chassis_runtime::load(path.as_ref()).unwrap();
//! let runtime = prepare(&model, path, &BTreeMap::from([("friction.mu_k".to_string(), 0.03)])).unwrap();
//! let run = Run {
//!     duration: 1.0,
//!     dt: 0.01,
//!     integrator: Integrator::Rk4 { step: 1e-3 },
//!     input: Input::Setpoint(BTreeMap::from([("v".into(), 0.5), ("omega".into(), 0.5)])),
//!     initial: BTreeMap::new(),
//!     friction: true,
//!     steer: Vec::new(),
//!     delta: Vec::new(),
//! };
//! let columns = run.columns(&runtime);
//! assert_eq!(columns[..4].iter().map(|c| c.name.as_str()).collect::<Vec<_>>(), ["t", "x", "y", "phi"]);
//! let mut last_v = 0.0;
//! let summary = run.stream(&runtime, &mut |_sample, body| last_v = body[0]).unwrap();
//! assert_eq!(summary.samples, 101);
//! // The PI loop of Fig. 4 has brought the robot close to its setpoint.
//! assert!((last_v - 0.5).abs() < 0.05, "{last_v}");
//! ```

pub mod columns;
pub mod csv;
pub mod driven;
mod error;
pub mod file;
mod load;
pub mod names;
pub mod report;
pub mod run;

pub use columns::{Column, Quantity};
pub use error::{quoted, Error, Field};
pub use load::{load, parse, read};
pub use model_dsl;
pub use model_dsl::runtime::{Prepared, Runtime};
pub use run::{Input, Knots, Named, Run, Summary};
use std::collections::BTreeMap;

/// Derives `model` and evaluates it at its values, `values` replacing
/// some of them (parameters and `block.key`, [`Prepared::value_names`]):
/// [`Prepared::new`] then [`at`]. Errors in the model name `origin`, the
/// file (or the name) the model's text came from.
pub fn prepare(
    model: &model_dsl::Model,
    origin: &str,
    values: &BTreeMap<String, f64>,
) -> Result<Runtime, Error> {
    let prepared = Prepared::new(model).map_err(|e| Error::model(origin, e))?;
    at(&prepared, origin, values)
}

/// `prepared` evaluated at its values with `values` replacing some of them;
/// a name that is not one of [`Prepared::value_names`] is an error naming it.
pub fn at(
    prepared: &Prepared,
    origin: &str,
    values: &BTreeMap<String, f64>,
) -> Result<Runtime, Error> {
    let known = prepared.value_names();
    if let Some(bad) = values.keys().find(|k| !known.contains(k)) {
        return Err(Error::UnknownValue {
            name: bad.clone(),
            robot: prepared.robot().to_string(),
            known,
        });
    }
    prepared
        .runtime(values)
        .map_err(|e| Error::model(origin, e))
}
