//! Per-wheel friction (model-language.md, "per-wheel friction"): an entry
//! `WHEEL { KEY = EXPR, .. }` inside `friction` gives that wheel its own law
//! (paper eq. 25-29) in the evaluator, by name in `--at`'s values, against
//! the closed form of a coasting differential drive worked out by hand.

use model_dsl::model::LoopKind;
use model_dsl::runtime::{Prepared, Runtime};
use model_dsl::sim::{
    simulate, Drive, InitialState, InitialVelocity, Integrator, PiConfig, Scenario, SimConfig,
    Trajectory,
};
use model_dsl::{parse_str, Model};
use std::collections::BTreeMap;

const PAPER: &str = include_str!("../../models/paper_diff_drive.chassis");
const F1TENTH: &str = include_str!("../../models/f1tenth.chassis");

fn model(source: &str) -> Model {
    parse_str(source).unwrap_or_else(|e| panic!("{e}\n{source}"))
}

fn runtime(source: &str, values: &[(&str, f64)]) -> Runtime {
    let values: BTreeMap<String, f64> = values.iter().map(|(k, v)| (k.to_string(), *v)).collect();
    Prepared::new(&model(source))
        .and_then(|p| p.runtime(&values))
        .unwrap_or_else(|e| panic!("{e}"))
}

/// The paper's robot with `entries` added to its `friction` block.
fn paper_with(entries: &str) -> String {
    let block = "friction { mu_k = 0.05, mu_s = 0.05, mu_v = 0.1, c_s = 20, normal = m * g";
    assert!(PAPER.contains(block), "the paper's friction block moved");
    PAPER.replace(block, &format!("{block},\n        {entries}"))
}

fn run(runtime: &Runtime, drive: Drive, eta: Vec<f64>, duration: f64) -> Trajectory {
    let scenario = Scenario {
        drive,
        friction: runtime.friction.clone(),
        initial: InitialState {
            pose: [0.0; 3],
            velocity: InitialVelocity::Eta(eta),
        },
        angles: Default::default(),
    };
    let config = SimConfig {
        duration,
        dt: 0.01,
        integrator: Integrator::DormandPrince {
            rtol: 1e-11,
            atol: 1e-13,
        },
        locate_events: true,
    };
    simulate(&runtime.plant, &scenario, &config).expect("the run finishes")
}

/// A differential drive (half axle `b`, mass `m`, inertia `J`) coasting
/// from `v0` under pure Coulomb friction (`mu_s = mu_k`, `mu_v = 0`), the
/// right wheel's `mu_k` twice the left's, each wheel loaded with `m g / 2`.
/// While both wheels slide forward, eq. (21), (24) with `F' = -F_fr` give
/// `v_dot = -(F_R + F_L) / m` and `omega_dot = -b (F_R - F_L) / J`, so the
/// robot yaws towards the rougher wheel, `phi(t) = -b (F_R - F_L) t^2 /
/// (2 J)`, until the right rim speed `v + b omega` reaches 0 at
/// `t_1 = v0 / ((F_R + F_L) / m + b^2 (F_R - F_L) / J)`.
#[test]
fn a_rougher_wheel_yaws_a_coasting_robot_towards_it() {
    let rt = runtime(
        &paper_with("right { mu_k = 0.06, mu_s = 0.06 }").replace("mu_v = 0.1", "mu_v = 0"),
        &[
            ("friction.mu_k", 0.03),
            ("friction.mu_s", 0.03),
            ("friction.normal", 0.5 * 9.81 / 2.0),
        ],
    );
    let (m, j, b, v0) = (0.5, 5e-4, 0.05, 0.5);
    let normal = m * 9.81 / 2.0;
    let (f_r, f_l) = (0.06 * normal, 0.03 * normal);
    let t1 = v0 / ((f_r + f_l) / m + b * b * (f_r - f_l) / j);
    let trajectory = run(
        &rt,
        Drive::OpenLoop(vec![Vec::new(), Vec::new()]),
        vec![v0, 0.0],
        0.5,
    );
    assert!(t1 > 0.5, "both wheels slide through the run: t1 = {t1}");
    for s in &trajectory.samples {
        let t = s.t;
        let (v, omega) = (v0 - (f_r + f_l) / m * t, -b * (f_r - f_l) / j * t);
        let phi = -b * (f_r - f_l) * t * t / (2.0 * j);
        assert!(
            (s.eta[0] - v).abs() < 1e-9,
            "t = {t}: v = {} vs {v}",
            s.eta[0]
        );
        assert!(
            (s.eta[1] - omega).abs() < 1e-9,
            "t = {t}: omega = {} vs {omega}",
            s.eta[1]
        );
        assert!(
            (s.pose[2] - phi).abs() < 1e-9,
            "t = {t}: phi = {} vs {phi}",
            s.pose[2]
        );
        assert_eq!(
            s.friction,
            [f_r, f_l],
            "t = {t}: each wheel's own Coulomb force"
        );
    }
    assert!(
        trajectory.samples.last().unwrap().pose[2] < -0.5,
        "a clear turn to the right"
    );
}

/// Every wheel given the block's own values is the block: the same laws
/// and the same closed-loop run, bit for bit.
#[test]
fn every_wheel_overridden_to_the_shared_values_is_the_shared_model() {
    let same = "mu_k = 0.05, mu_s = 0.05, mu_v = 0.1, c_s = 20, normal = m * g";
    let overridden = paper_with(&format!("right {{ {same} }}, left {{ {same} }}"));
    let (shared, each) = (runtime(PAPER, &[]), runtime(&overridden, &[]));
    assert_eq!(shared.friction, each.friction);
    let controller: &PiConfig = shared.controller.as_ref().unwrap();
    assert_eq!(controller.loop_kind, LoopKind::Body);
    let drive = || Drive::ClosedLoop {
        setpoint: vec![0.5, 0.5],
        controller: controller.clone(),
    };
    let (a, b) = (
        run(&shared, drive(), vec![0.0, 0.0], 2.0),
        run(&each, drive(), vec![0.0, 0.0], 2.0),
    );
    assert_eq!(a.samples, b.samples);
    assert_eq!(a.events, b.events);
}

/// A wheel's own value is a value of the model by name,
/// `friction.<wheel>.<key>`: set at run time it changes that wheel's law
/// only, and the block's value no longer reaches that wheel.
#[test]
fn a_wheels_own_value_is_named_friction_wheel_key() {
    let source = paper_with("left { mu_k = 0.04 }");
    let prepared = Prepared::new(&model(&source)).unwrap();
    assert!(prepared
        .value_names()
        .contains(&"friction.left.mu_k".to_string()));
    assert!(!prepared
        .value_names()
        .contains(&"friction.right.mu_k".to_string()));
    let laws = |values: &[(&str, f64)]| runtime(&source, values).friction.unwrap();
    let given = laws(&[]);
    assert_eq!((given[0].mu_k, given[1].mu_k), (0.05, 0.04));
    let set = laws(&[("friction.left.mu_k", 0.045)]);
    assert_eq!((set[0].mu_k, set[1].mu_k), (0.05, 0.045));
    let shared = laws(&[("friction.mu_k", 0.02)]);
    assert_eq!((shared[0].mu_k, shared[1].mu_k), (0.02, 0.04));
    assert!(given
        .iter()
        .zip(&set)
        .all(|(a, b)| a.mu_s == b.mu_s && a.normal == b.normal));
}

/// A wheel's own `normal` replaces its static load from the centre of mass;
/// the other wheels keep theirs (the F1TENTH car's rear axle, the centre of
/// mass `lr` ahead of it on a wheelbase `L`: `m g (1 - lr / L) / 2` each).
#[test]
fn a_wheels_own_normal_replaces_its_static_load() {
    let block = "friction { mu_k = 0.03, mu_s = 0.05, mu_v = 0.2, c_s = 20";
    assert!(
        F1TENTH.contains(block),
        "the F1TENTH car's friction block moved"
    );
    let source = F1TENTH.replace(block, &format!("{block}, rear_left {{ normal = 5 }}"));
    let laws = runtime(&source, &[]).friction.unwrap();
    let (m, l, lr, g) = (3.74, 0.3302, 0.17145, 9.81);
    let rear = m * g * (1.0 - lr / l) / 2.0;
    assert!(
        (laws[0].normal - rear).abs() < 1e-12,
        "{} vs {rear}",
        laws[0].normal
    );
    assert_eq!(laws[1].normal, 5.0);
}
