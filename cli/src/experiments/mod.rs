//! The experiments of `chassis experiment` and `chassis paper`: the seed
//! paper's two (section 3, Fig. 7-10) on its robot ([`paper`]), and the
//! car's turn ([`car_turn`]), each with CSV files, SVG plots and a table of
//! the figures its claims rest on.

mod car_turn;
mod common;
mod paper;

pub use common::Report;

use crate::args::{Experiment, IntegratorName};
use common::SAMPLE_INTERVAL;
use model_dsl::runtime::Runtime;
use model_dsl::sim::Integrator;
use std::collections::BTreeMap;
use std::path::Path;

/// The paper's robot, shipped in `models/`, built into the binary so the
/// experiments run from any directory.
pub const PAPER_MODEL: &str = include_str!("../../../models/paper_diff_drive.chassis");

/// The car of `car-turn`, built in like [`PAPER_MODEL`].
pub const CAR_MODEL: &str = include_str!("../../../models/car.chassis");

/// The model file `experiment` runs, as `(file name, text)`.
fn model(experiment: Experiment) -> (&'static str, &'static str) {
    match experiment {
        Experiment::OpenLoop | Experiment::ClosedLoop => ("paper_diff_drive.chassis", PAPER_MODEL),
        Experiment::CarTurn => ("car.chassis", CAR_MODEL),
    }
}

/// Runs `experiment` on its built-in model with the integrator `integrator`
/// and writes its files to `dir`.
pub fn run(
    experiment: Experiment,
    dir: &Path,
    integrator: IntegratorName,
) -> Result<Report, String> {
    let (origin, source) = model(experiment);
    let model = model_dsl::parse_str(source).map_err(|e| e.render(origin))?;
    let runtime = Runtime::new(&model, &BTreeMap::new()).map_err(|e| e.render(origin))?;
    std::fs::create_dir_all(dir)
        .map_err(|e| format!("error: cannot create `{}`: {e}", dir.display()))?;
    let integrator = integrator_of(integrator);
    match experiment {
        Experiment::OpenLoop => paper::open_loop(&runtime, dir, integrator),
        Experiment::ClosedLoop => paper::closed_loop(&runtime, dir, integrator),
        Experiment::CarTurn => car_turn::run(&runtime, dir, integrator),
    }
}

/// `name` at the experiments' settings: Dormand-Prince at `rtol = 1e-10`,
/// `atol = 1e-12`, or classical RK4 at the sample interval, to compare with.
fn integrator_of(name: IntegratorName) -> Integrator {
    match name {
        IntegratorName::Dopri => Integrator::DormandPrince {
            rtol: 1e-10,
            atol: 1e-12,
        },
        IntegratorName::Rk4 => Integrator::Rk4 {
            step: SAMPLE_INTERVAL,
        },
    }
}
