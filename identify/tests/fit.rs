//! Fits to data made by the simulator with Dormand-Prince at `rtol =
//! 1e-10` and seeded Gaussian noise, fitted with RK4 at 1 ms, so that the
//! fit does not share the data's integrator: the estimates land within
//! three standard errors of the values that made the data, and data that
//! cannot separate values get the warning naming them.

use chassis_identify::{fit, Data, Fit, Options, Parameter, Problem, Warning};
use chassis_runtime::model_dsl::sim::Integrator;
use chassis_runtime::{Input, Knots, Named, Run, Runtime};
use rand_chacha::ChaCha12Rng;
use rand_core::{Rng, SeedableRng};
use std::collections::BTreeMap;

fn model(name: &str) -> (String, String) {
    let path = format!("{}/../models/{name}.chassis", env!("CARGO_MANIFEST_DIR"));
    (std::fs::read_to_string(&path).unwrap(), path)
}

fn runtime(name: &str, truth: &[(&str, f64)]) -> Runtime {
    let (source, path) = model(name);
    let values = truth.iter().map(|(k, v)| (k.to_string(), *v)).collect();
    chassis_runtime::prepare(
        &chassis_runtime::parse(&source, &path).unwrap(),
        &path,
        &values,
    )
    .unwrap()
}

/// A standard normal draw (Box-Muller).
fn normal(rng: &mut ChaCha12Rng) -> f64 {
    let unit = |rng: &mut ChaCha12Rng| (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    (-2.0 * (1.0 - unit(rng)).ln()).sqrt() * (std::f64::consts::TAU * unit(rng)).cos()
}

/// A measured run: `run` of `model` at `truth` (Dormand-Prince, rtol
/// 1e-10), every `dt` s, the columns `inputs` as simulated, the columns
/// `outputs` with Gaussian noise of their sigma from `seed`, and a setpoint
/// column per name of a schedule.
fn measure(
    name: &str,
    truth: &[(&str, f64)],
    run: &Run,
    inputs: &[&str],
    outputs: &[(&str, f64)],
    seed: u64,
) -> Data {
    let runtime = runtime(name, truth);
    let columns = run.columns(&runtime);
    let quantity = |n: &str| columns.iter().find(|c| c.name == n).unwrap().quantity;
    let mut names: Vec<String> = vec!["t".into()];
    names.extend(
        inputs
            .iter()
            .chain(outputs.iter().map(|(n, _)| n))
            .map(|n| n.to_string()),
    );
    let mut values = vec![Vec::new(); names.len()];
    run.stream(&runtime, &mut |s, body| {
        for (column, n) in values.iter_mut().zip(&names) {
            column.push(quantity(n).number(s, body));
        }
    })
    .unwrap();
    let mut rng = ChaCha12Rng::seed_from_u64(seed);
    for (k, (_, sigma)) in outputs.iter().enumerate() {
        for v in &mut values[1 + inputs.len() + k] {
            *v += sigma * normal(&mut rng);
        }
    }
    if let Input::Schedule(knots) = &run.input {
        for setpoint in knots[0].1.keys() {
            let column: Vec<f64> = values[0]
                .iter()
                .map(|t| {
                    let i = knots.partition_point(|(tk, _)| tk <= t).max(1);
                    knots[i - 1].1[setpoint]
                })
                .collect();
            names.push(format!("setpoint_{setpoint}"));
            values.push(column);
        }
    }
    Data::new(format!("{name}-{seed}.csv").as_ref(), names, values).unwrap()
}

fn data_run(duration: f64, dt: f64, input: Input) -> Run {
    Run {
        duration,
        dt,
        integrator: Integrator::DormandPrince {
            rtol: 1e-10,
            atol: 1e-12,
        },
        input,
        initial: BTreeMap::new(),
        friction: true,
        steer: Vec::new(),
        delta: Vec::new(),
    }
}

fn forces(right: Knots, left: Knots) -> Input {
    Input::Forces(vec![("right".into(), right), ("left".into(), left)])
}

/// The paper's robot pushed through its breakaway force `mu_s N` (0.294 N
/// at these values), driven up to speed, and coasting to rest.
const PAPER_TRUTH: [(&str, f64); 4] = [
    ("friction.mu_k", 0.04),
    ("friction.mu_s", 0.06),
    ("friction.mu_v", 0.15),
    ("friction.c_s", 20.0),
];

fn ramp() -> Input {
    forces(
        vec![(0.0, 0.0), (1.0, 0.5), (2.0, 0.5), (2.5, 0.0)],
        vec![(0.0, 0.0), (1.2, 0.45), (2.0, 0.45), (2.5, 0.0)],
    )
}

const SIGMA: f64 = 2e-3;

fn paper_ramp(seed: u64) -> Data {
    measure(
        "paper_diff_drive",
        &PAPER_TRUTH,
        &data_run(3.5, 0.01, ramp()),
        &["F_right", "F_left"],
        &[("v_right", SIGMA), ("v_left", SIGMA)],
        seed,
    )
}

fn bounded(name: &str, lower: f64, upper: f64, guess: f64) -> Parameter {
    Parameter {
        name: name.into(),
        lower,
        upper,
        guess: Some(guess),
    }
}

/// The four friction values from a start whose `mu_s = 0.08` breaks away
/// at 0.39 N, later than the data's 0.294 N.
fn paper_start() -> Vec<Parameter> {
    vec![
        bounded("friction.mu_k", 0.0, 1.0, 0.03),
        bounded("friction.mu_s", 0.0, 1.0, 0.08),
        bounded("friction.mu_v", 0.0, f64::INFINITY, 0.1),
        bounded("friction.c_s", 0.0, f64::INFINITY, 15.0),
    ]
}

fn weights(names: &[(&str, f64)]) -> Options {
    Options {
        weights: names.iter().map(|(n, s)| (n.to_string(), *s)).collect(),
        ..Options::default()
    }
}

fn fitted(model_name: &str, data: Vec<Data>, parameters: Vec<Parameter>, options: &Options) -> Fit {
    let (source, path) = model(model_name);
    let problem = Problem::new(&source, &path, data, parameters, options).unwrap();
    fit(&problem).unwrap()
}

fn assert_within_three_standard_errors(fit: &Fit, truth: &[(&str, f64)]) {
    assert!(fit.stop.converged(), "{}", fit.stop);
    for (name, value) in truth {
        let k = fit.names.iter().position(|n| n == name).unwrap();
        let se = fit.uncertainty.std_errors[k].unwrap();
        let off = (fit.estimates[k] - value).abs();
        assert!(
            off <= 3.0 * se,
            "{name}: {} is {off:.3e} from {value}, standard error {se:.3e}",
            fit.estimates[k]
        );
    }
}

/// The first breakaway of `truth`'s run of the ramp.
fn first_breakaway(truth: &[(&str, f64)]) -> f64 {
    let mut run = data_run(3.5, 0.01, ramp());
    run.integrator = Integrator::Rk4 { step: 1e-3 };
    let summary = run
        .stream(&runtime("paper_diff_drive", truth), &mut |_, _| {})
        .unwrap();
    summary
        .events
        .iter()
        .find(|e| e.kind == chassis_runtime::model_dsl::sim::EventKind::Breakaway)
        .unwrap()
        .t
}

/// Open loop through the breakaway: the four values of eq. (25)-(28)
/// come back within three standard errors, from a start that breaks away
/// 0.2 s (20 samples) after the data's robot does (the residual's kink moves across
/// samples as `mu_s` changes; the located events keep it continuous).
#[test]
fn the_paper_robot_breaking_away_gives_back_its_friction() {
    let start: Vec<(String, f64)> = paper_start()
        .into_iter()
        .map(|p| (p.name, p.guess.unwrap()))
        .collect();
    let start: Vec<(&str, f64)> = start.iter().map(|(n, v)| (n.as_str(), *v)).collect();
    let later = first_breakaway(&start) - first_breakaway(&PAPER_TRUTH);
    assert!(later > 0.15, "{later}");
    let fit = fitted(
        "paper_diff_drive",
        vec![paper_ramp(1)],
        paper_start(),
        &weights(&[("v_right", SIGMA), ("v_left", SIGMA)]),
    );
    assert_within_three_standard_errors(&fit, &PAPER_TRUTH);
    // A right model leaves the noise: the RMS is the noise's sigma.
    for (name, rms) in fit.rms_by_output() {
        assert!((rms / SIGMA - 1.0).abs() < 0.15, "{name}: {rms}");
    }
    // Unit weights would have given the same estimates; these give s^2 near 1.
    assert!(
        (fit.uncertainty.variance - 1.0).abs() < 0.3,
        "{}",
        fit.uncertainty.variance
    );
}

/// Two runs fitted jointly share their values: each file's RMS is its
/// noise, and the estimates are within three standard errors.
#[test]
fn two_files_fit_jointly() {
    let truth = [("friction.mu_k", 0.04), ("friction.mu_v", 0.15)];
    let ramp = measure(
        "paper_diff_drive",
        &truth,
        &data_run(3.5, 0.01, ramp()),
        &["F_right", "F_left"],
        &[("v_right", SIGMA), ("v_left", SIGMA)],
        3,
    );
    let turn = measure(
        "paper_diff_drive",
        &truth,
        &data_run(
            2.0,
            0.01,
            forces(vec![(0.0, 0.0), (0.5, 0.45)], vec![(0.0, 0.0), (0.5, 0.35)]),
        ),
        &["F_right", "F_left"],
        &[("v", SIGMA), ("omega", 10.0 * SIGMA)],
        2,
    );
    let parameters = vec![
        bounded("friction.mu_k", 0.0, 0.06, 0.03),
        bounded("friction.mu_v", 0.0, f64::INFINITY, 0.2),
    ];
    let options = weights(&[
        ("v_right", SIGMA),
        ("v_left", SIGMA),
        ("v", SIGMA),
        ("omega", 10.0 * SIGMA),
    ]);
    let fit = fitted("paper_diff_drive", vec![ramp, turn], parameters, &options);
    assert_within_three_standard_errors(&fit, &truth);
    assert_eq!(fit.rms.len(), 2);
    let sigma = |name: &str| options.weights[name];
    for (name, rms, _) in fit.rms.iter().flatten() {
        assert!((rms / sigma(name) - 1.0).abs() < 0.2, "{name}: {rms}");
    }
}

/// The car's PI loop tracks a setpoint profile while it steers; its
/// friction comes back from the measured speed and rear-wheel forces.
#[test]
fn the_car_in_closed_loop_gives_back_its_friction() {
    let truth = [("friction.mu_k", 0.035), ("friction.mu_v", 0.25)];
    let setpoints: Vec<(f64, Named)> = [(0.0, 0.5), (1.5, 1.0), (3.0, 0.3)]
        .iter()
        .map(|&(t, v)| (t, Named::from([("v".to_string(), v)])))
        .collect();
    let straight = std::f64::consts::FRAC_PI_2 + std::f64::consts::FRAC_PI_6;
    let mut run = data_run(4.0, 0.02, Input::Schedule(setpoints));
    run.steer = vec![(
        "front_right".into(),
        vec![(0.0, straight), (2.0, straight + 0.2), (3.0, straight)],
    )];
    run.initial = Named::from([("beta_front_right".to_string(), straight)]);
    let (sv, sf) = (5e-3, 1e-2);
    let data = measure(
        "car",
        &truth,
        &run,
        &["beta_front_right"],
        &[("v", sv), ("F_rear_right", sf), ("F_rear_left", sf)],
        4,
    );
    let options = Options {
        outputs: Some(
            ["v", "F_rear_right", "F_rear_left"]
                .map(String::from)
                .to_vec(),
        ),
        ..weights(&[("v", sv), ("F_rear_right", sf), ("F_rear_left", sf)])
    };
    let parameters = vec![
        bounded("friction.mu_k", 0.0, 0.05, 0.02),
        bounded("friction.mu_v", 0.0, f64::INFINITY, 0.1),
    ];
    let fit = fitted("car", vec![data], parameters, &options);
    assert_within_three_standard_errors(&fit, &truth);
}

/// At one constant speed `mu_k N` and `mu_v v` are one constant force, and
/// a robot that never stops says nothing of `mu_s`: both get the warning
/// that names them.
#[test]
fn constant_speed_cannot_separate_coulomb_from_viscous_friction() {
    let runtime = runtime("paper_diff_drive", &PAPER_TRUTH);
    let hold = runtime.friction.as_ref().unwrap()[0].sliding(0.5);
    let mut run = data_run(2.0, 0.01, forces(vec![(0.0, hold)], vec![(0.0, hold)]));
    run.initial = Named::from([("v".to_string(), 0.5)]);
    let data = || {
        measure(
            "paper_diff_drive",
            &PAPER_TRUTH,
            &run,
            &["F_right", "F_left"],
            &[("v", SIGMA)],
            5,
        )
    };
    let options = weights(&[("v", SIGMA)]);
    let pair = vec![
        bounded("friction.mu_k", 0.0, 0.06, 0.03),
        bounded("friction.mu_v", 0.0, f64::INFINITY, 0.2),
    ];
    let fit = fitted("paper_diff_drive", vec![data()], pair, &options);
    let names_pair = |w: &Warning| match w {
        Warning::Correlated { a, b, .. } => a == "friction.mu_k" && b == "friction.mu_v",
        Warning::Singular { names, .. } => {
            names.contains(&"friction.mu_k".into()) && names.contains(&"friction.mu_v".into())
        }
        _ => false,
    };
    assert!(
        fit.uncertainty.warnings.iter().any(names_pair),
        "{:?}",
        fit.uncertainty.warnings
    );
    let alone = vec![bounded("friction.mu_s", 0.04, 1.0, 0.08)];
    let fit = fitted("paper_diff_drive", vec![data()], alone, &options);
    let names_mu_s = |w: &Warning| match w {
        Warning::Undetermined { name, .. } | Warning::NoEffect { name } => name == "friction.mu_s",
        Warning::Singular { names, .. } => names == &["friction.mu_s".to_string()],
        _ => false,
    };
    assert!(
        fit.uncertainty.warnings.iter().any(names_mu_s),
        "{:?}",
        fit.uncertainty.warnings
    );
}

/// Over 50 noise seeds the standard errors match the estimates' observed
/// spread within a factor of 1.5: the covariance is the estimator's.
/// Costly in a debug build; `.ci/run` runs it in release (`cargo test
/// --release -p chassis-identify -- --ignored`).
#[test]
#[ignore]
fn over_fifty_seeds_the_standard_errors_are_the_spread() {
    let fits: Vec<Fit> = (100..150)
        .map(|seed| {
            fitted(
                "paper_diff_drive",
                vec![paper_ramp(seed)],
                paper_start(),
                &weights(&[("v_right", SIGMA), ("v_left", SIGMA)]),
            )
        })
        .collect();
    for (k, (name, _)) in PAPER_TRUTH.iter().enumerate() {
        let estimates: Vec<f64> = fits.iter().map(|f| f.estimates[k]).collect();
        let mean = estimates.iter().sum::<f64>() / 50.0;
        let spread = (estimates.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / 49.0).sqrt();
        let se = fits
            .iter()
            .map(|f| f.uncertainty.std_errors[k].unwrap())
            .sum::<f64>()
            / 50.0;
        let ratio = se / spread;
        assert!(
            (1.0 / 1.5..=1.5).contains(&ratio),
            "{name}: standard error {se:.3e}, spread {spread:.3e}"
        );
    }
}
