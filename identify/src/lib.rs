//! Fits a model's values (friction, body, controller, parameters, the
//! initial state) to measured runs, and says how sure the fit is.
//!
//! Each data file ([`Data`]) is replayed through the runtime: its inputs
//! (forces, setpoints, steering) drive a [`chassis_runtime::Run`] of the
//! model at candidate values, sampled at the file's times ([`Problem`]).
//! Levenberg-Marquardt ([`levenberg`]) minimises the weighted difference
//! to the measured outputs over every file at once, and the Gauss-Newton
//! covariance gives standard errors, correlations and warnings where the
//! data cannot tell values apart ([`report`]). The paper's friction law
//! (eq. 25-29) has a kink at breakaway; the simulator locates every
//! stick/slip event, so the residual stays piecewise smooth in the values.
//!
//! Here the paper's robot is pushed through its breakaway force and
//! coasts to rest; `mu_k` and `mu_v` come back from its measured rim speeds:
//!
//! ```
//! use chassis_identify::{fit, Data, Options, Parameter, Problem};
//! use chassis_runtime::{prepare, Input, Run};
//! use chassis_runtime::model_dsl::sim::Integrator;
//! use std::collections::BTreeMap;
//!
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/paper_diff_drive.chassis");
//! let source = std::fs::read_to_string(path).unwrap();
//! // The "measurement": the model at mu_k = 0.04, mu_v = 0.15, sampled at 50 Hz.
//! let truth = BTreeMap::from([("friction.mu_k".into(), 0.04), ("friction.mu_v".into(), 0.15)]);
//! let runtime = prepare(&chassis_runtime::parse(&source, path).unwrap(), path, &truth).unwrap();
//! let ramp = vec![(0.0, 0.0), (0.5, 0.4), (0.8, 0.0)];
//! let run = Run {
//!     duration: 1.0,
//!     dt: 0.02,
//!     integrator: Integrator::DormandPrince { rtol: 1e-10, atol: 1e-12 },
//!     input: Input::Forces(vec![("right".into(), ramp.clone()), ("left".into(), ramp)]),
//!     initial: BTreeMap::new(),
//!     friction: true,
//!     steer: Vec::new(),
//!     delta: Vec::new(),
//! };
//! let mut rows = vec![Vec::new(); 4];
//! run.stream(&runtime, &mut |s, _| {
//!     for (column, v) in rows.iter_mut().zip([s.t, s.force[0], s.force[1], s.rim_speed[0]]) {
//!         column.push(v);
//!     }
//! })
//! .unwrap();
//! let names = ["t", "F_right", "F_left", "v_right"].map(String::from).to_vec();
//! let data = Data::new("ramp.csv".as_ref(), names, rows).unwrap();
//!
//! let fitted = ["friction.mu_k", "friction.mu_v"].map(Parameter::free).to_vec();
//! let weights = BTreeMap::from([("v_right".to_string(), 1e-3)]);
//! let options = Options { weights, step: 2e-3, ..Options::default() };
//! let problem = Problem::new(&source, path, vec![data], fitted, &options).unwrap();
//! let fit = fit(&problem).unwrap();
//! assert!(fit.stop.converged());
//! assert!((fit.estimates[0] - 0.04).abs() < 1e-5, "{:?}", fit.estimates);
//! assert!((fit.estimates[1] - 0.15).abs() < 1e-4, "{:?}", fit.estimates);
//! ```

mod data;
mod error;
pub mod levenberg;
pub mod model_text;
mod problem;
pub mod report;

pub use data::{Data, TIME};
pub use error::Error;
pub use levenberg::{Settings, Stop};
pub use problem::{noise_level, Options, Parameter, Problem, Simulated, INITIAL, SETPOINT};
pub use report::{Uncertainty, Warning};

/// A finished fit.
#[derive(Clone, Debug, PartialEq)]
pub struct Fit {
    /// The fitted values' names, in the order given.
    pub names: Vec<String>,
    pub estimates: Vec<f64>,
    /// Each value's bounds.
    pub bounds: Vec<(f64, f64)>,
    /// Standard errors, correlations and warnings.
    pub uncertainty: Uncertainty,
    /// Per data file, per matched output: the residual's RMS in the
    /// output's unit and the samples it is over.
    pub rms: Vec<Vec<(String, f64, usize)>>,
    /// Steps tried.
    pub iterations: usize,
    pub stop: Stop,
}

impl Fit {
    /// Per output over every file, the residual's RMS in its unit.
    pub fn rms_by_output(&self) -> Vec<(String, f64)> {
        let mut sums: Vec<(String, f64, usize)> = Vec::new();
        for (name, rms, n) in self.rms.iter().flatten() {
            let square = rms * rms * *n as f64;
            match sums.iter_mut().find(|(m, _, _)| m == name) {
                Some(entry) => {
                    entry.1 += square;
                    entry.2 += n;
                }
                None => sums.push((name.clone(), square, *n)),
            }
        }
        sums.into_iter()
            .map(|(name, sum, n)| (name, (sum / n as f64).sqrt()))
            .collect()
    }
}

/// Fits `problem` with the default [`Settings`].
pub fn fit(problem: &Problem) -> Result<Fit, Error> {
    fit_with(problem, &Settings::default())
}

/// Fits `problem`: Levenberg-Marquardt from the starts, then the
/// uncertainty at the estimates.
pub fn fit_with(problem: &Problem, settings: &Settings) -> Result<Fit, Error> {
    let start = problem.start();
    let r0 = problem.residual(&start)?;
    let lower: Vec<f64> = problem.parameters.iter().map(|p| p.lower).collect();
    let upper: Vec<f64> = problem.parameters.iter().map(|p| p.upper).collect();
    let solution = levenberg::minimise(
        start,
        r0,
        (&lower, &upper),
        &|x| problem.residual(x).ok(),
        &|x, r| problem.jacobian(x, r),
        settings,
    );
    let names = problem.names();
    let uncertainty = report::uncertainty(
        &names,
        &solution.x,
        (&lower, &upper),
        &solution.residual,
        &solution.jacobian,
    );
    Ok(Fit {
        rms: problem.rms(&solution.residual),
        names,
        estimates: solution.x,
        bounds: lower.into_iter().zip(upper).collect(),
        uncertainty,
        iterations: solution.iterations,
        stop: solution.stop,
    })
}
