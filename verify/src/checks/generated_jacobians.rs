//! The checked-in generated Jacobians of every shipped model against
//! central finite differences ([`super::jacobians`]) of the generated
//! functions themselves: `kinematic_jacobians` of `kinematic_model`,
//! `discrete_kinematics_jacobians` of `discrete_kinematics` (and its
//! `q_next` equal to it), and for the models with dynamics
//! `dynamics_jacobians` and `closed_loop_jacobians` of the simulator's plant
//! (for the car and the tricycle at their steering angles and rates too).
//! As for the shipped step, a check applies only to the model its module
//! was emitted from.

use super::jacobians::{
    against_plant, angle_states, central_differences, closed_loop_rates, slipping_rates,
    DIFFERENCE_TOLERANCE, JACOBIAN_POINTS, STEP,
};
use super::kinematics::show;
use super::shipped::emitted_from;
use super::{CheckResult, Worst};
use crate::points::{configurations, Rng};
use model_dsl::runtime::Runtime;
use model_dsl::Derivation;
use nalgebra::DMatrix;

/// A row-major nested array as a matrix.
fn matrix<const R: usize, const C: usize>(m: &[[f64; C]; R]) -> DMatrix<f64> {
    DMatrix::from_fn(R, C, |i, j| m[i][j])
}

/// `[A B]` side by side.
fn side_by_side(a: DMatrix<f64>, b: DMatrix<f64>) -> DMatrix<f64> {
    let mut out = DMatrix::zeros(a.nrows(), a.ncols() + b.ncols());
    out.view_mut((0, 0), a.shape()).copy_from(&a);
    out.view_mut((0, a.ncols()), b.shape()).copy_from(&b);
    out
}

macro_rules! kinematic_checks {
    ($($stem:literal => $module:ident),* $(,)?) => {
        /// `jacobian/generated-kinematic` and `jacobian/generated-discrete` for
        /// a shipped model whose generated module is checked in; none for any
        /// other model. `values` are the model's parameters.
        pub fn generated_kinematic_jacobians(
            source: &str,
            derivation: &Derivation,
            values: &crate::points::Values,
            rng: &mut Rng,
        ) -> Vec<CheckResult> {
            let robot = derivation.robot.as_str();
            $(
                let checked_in = include_str!(concat!("../../../generated/src/", $stem, ".rs"));
                if emitted_from(source, robot, $stem, checked_in) {
                    use generated::$module as m;
                    let p = m::Params::default();
                    let points = configurations(derivation, values, JACOBIAN_POINTS, rng);
                    let mut kin = Worst::new(DIFFERENCE_TOLERANCE);
                    let mut rk4 = Worst::new(DIFFERENCE_TOLERANCE);
                    for q in &points {
                        let u: Vec<f64> = rng.vector(m::NU).iter().map(|x| 5.0 * x).collect();
                        let x: Vec<f64> = q.iter().chain(&u).copied().collect();
                        let split = |x: &[f64]| -> ([f64; m::NQ], [f64; m::NU]) {
                            (std::array::from_fn(|i| x[i]), std::array::from_fn(|i| x[m::NQ + i]))
                        };
                        let (qa, ua) = split(&x);
                        let (a, b) = m::kinematic_jacobians(&p, &qa, &ua);
                        let rates = |x: &[f64]| {
                            let (q, u) = split(x);
                            m::kinematic_model(&p, &q, &u).to_vec()
                        };
                        kin.compare_matrices(
                            &side_by_side(matrix(&a), matrix(&b)),
                            &central_differences(&rates, &x),
                            1.0,
                            |i, j| format!("entry ({i}, {j}) at {}", show(&x)),
                        );
                        let (q_next, f, g) = m::discrete_kinematics_jacobians(&p, &qa, &ua, STEP);
                        let stepped = |x: &[f64]| {
                            let (q, u) = split(x);
                            m::discrete_kinematics(&p, &q, &u, STEP).to_vec()
                        };
                        let plain = m::discrete_kinematics(&p, &qa, &ua, STEP);
                        for i in 0..m::NQ {
                            rk4.compare(q_next[i], plain[i], 1.0, || format!("q_next[{i}] against discrete_kinematics at {}", show(&x)));
                        }
                        rk4.compare_matrices(
                            &side_by_side(matrix(&f), matrix(&g)),
                            &central_differences(&stepped, &x),
                            1.0,
                            |i, j| format!("entry ({i}, {j}) of [F G] at {}", show(&x)),
                        );
                    }
                    let n = points.len();
                    return vec![
                        kin.result(
                            "jacobian/generated-kinematic",
                            robot,
                            &format!(concat!("generated::", stringify!($module), "::kinematic_jacobians against central differences of kinematic_model at {} points"), n),
                        ),
                        rk4.result(
                            "jacobian/generated-discrete",
                            robot,
                            &format!(concat!("generated::", stringify!($module), "::discrete_kinematics_jacobians against central differences of discrete_kinematics (h = {} s) at {} points"), STEP, n),
                        ),
                    ];
                }
            )*
            Vec::new()
        }
    };
}

kinematic_checks! {
    "car" => car,
    "f1tenth" => f1tenth,
    "mecanum4" => mecanum4,
    "omni3" => omni3,
    "paper_diff_drive" => paper_diff_drive,
    "paper_diff_drive_castor" => paper_diff_drive_castor,
    "skid_steer4" => skid_steer4,
    "tricycle" => tricycle,
    "two_steered" => two_steered,
    "unicycle" => unicycle,
}

macro_rules! dynamics_checks {
    (
        open: [$($stem:literal => $module:ident),* $(,)?],
        closed: [$($cstem:literal => $cmodule:ident),* $(,)?],
        steered: [$($sstem:literal => $smodule:ident),* $(,)?] $(,)?
    ) => {
        /// `jacobian/generated-dynamics` and, with a controller,
        /// `jacobian/generated-closed-loop` for a shipped model with dynamics
        /// whose generated module is checked in, against the simulator's
        /// plant; none for any other model. A steered robot's functions take
        /// every angle state (the coordinated ones where [`angle_states`]
        /// puts them) and the steering rates.
        pub fn generated_dynamics_jacobians(source: &str, runtime: &Runtime, rng: &mut Rng) -> Vec<CheckResult> {
            let robot = runtime.derivation.robot.as_str();
            let mut results = Vec::new();
            $(
                let checked_in = include_str!(concat!("../../../generated/src/", $stem, ".rs"));
                if emitted_from(source, robot, $stem, checked_in) {
                    use generated::$module as m;
                    let p = m::Params::default();
                    let k = m::K;
                    results.push(against_plant(
                        ("jacobian/generated-dynamics", concat!("generated::", stringify!($module), "::dynamics_jacobians against central differences of the simulator's plant")),
                        runtime,
                        rng,
                        (0, m::NA),
                        &[],
                        false,
                        &|x| {
                            let (pose, eta, forces) = (std::array::from_fn(|i| x[i]), std::array::from_fn(|i| x[3 + i]), std::array::from_fn(|i| x[3 + m::K + i]));
                            m::dynamics_jacobians(&p, &pose, &eta, &forces).map(|(a, b)| side_by_side(matrix(&a), matrix(&b)))
                        },
                        &|x| slipping_rates(runtime, &x[..3 + k], &x[3 + k..]),
                    ));
                }
            )*
            $(
                let checked_in = include_str!(concat!("../../../generated/src/", $cstem, ".rs"));
                if emitted_from(source, robot, $cstem, checked_in) {
                    use generated::$cmodule as m;
                    let p = m::Params::default();
                    let (k, nc) = (m::K, m::NC);
                    results.push(against_plant(
                        ("jacobian/generated-closed-loop", concat!("generated::", stringify!($cmodule), "::closed_loop_jacobians against central differences of the simulator's closed loop")),
                        runtime,
                        rng,
                        (nc, nc),
                        &[],
                        true,
                        &|x| {
                            let pose = std::array::from_fn(|i| x[i]);
                            let eta = std::array::from_fn(|i| x[3 + i]);
                            let integrals = std::array::from_fn(|i| x[3 + m::K + i]);
                            let setpoint = std::array::from_fn(|i| x[3 + m::K + m::NC + i]);
                            m::closed_loop_jacobians(&p, &pose, &eta, &integrals, &setpoint).map(|(a, b)| side_by_side(matrix(&a), matrix(&b)))
                        },
                        &|x| closed_loop_rates(runtime, &x[..3 + k + nc], &x[3 + k + nc..]).unwrap_or_default(),
                    ));
                }
            )*
            $(
                let checked_in = include_str!(concat!("../../../generated/src/", $sstem, ".rs"));
                if emitted_from(source, robot, $sstem, checked_in) {
                    use generated::$smodule as m;
                    let p = m::Params::default();
                    let (k, ns, nc) = (m::K, m::NS, m::NC);
                    let open = 3 + k + ns;
                    // The state's parts: pose, eta, beta_s; every angle state
                    // from beta_s.
                    let parts = |x: &[f64]| -> Option<([f64; 3], [f64; m::K], [f64; m::NB])> {
                        let angles = angle_states(runtime, &x[3 + k..open])?;
                        Some((std::array::from_fn(|i| x[i]), std::array::from_fn(|i| x[3 + i]), std::array::from_fn(|i| angles[i])))
                    };
                    let steering = |x: &[f64]| -> [f64; m::NS] { std::array::from_fn(|i| x[x.len() - m::NS + i]) };
                    results.push(against_plant(
                        ("jacobian/generated-dynamics", concat!("generated::", stringify!($smodule), "::dynamics_jacobians against central differences of the simulator's plant")),
                        runtime,
                        rng,
                        (0, m::NA + ns),
                        &[],
                        false,
                        &|x| {
                            let (pose, eta, angles) = parts(x)?;
                            let forces = std::array::from_fn(|i| x[open + i]);
                            m::dynamics_jacobians(&p, &pose, &eta, &angles, &forces, &steering(x)).map(|(a, b)| side_by_side(matrix(&a), matrix(&b)))
                        },
                        &|x| slipping_rates(runtime, &x[..open], &x[open..]),
                    ));
                    results.push(against_plant(
                        ("jacobian/generated-closed-loop", concat!("generated::", stringify!($smodule), "::closed_loop_jacobians against central differences of the simulator's closed loop")),
                        runtime,
                        rng,
                        (nc, nc + ns),
                        &[],
                        true,
                        &|x| {
                            let (pose, eta, angles) = parts(x)?;
                            let integrals = std::array::from_fn(|i| x[open + i]);
                            let setpoint = std::array::from_fn(|i| x[open + nc + i]);
                            m::closed_loop_jacobians(&p, &pose, &eta, &angles, &integrals, &setpoint, &steering(x)).map(|(a, b)| side_by_side(matrix(&a), matrix(&b)))
                        },
                        &|x| closed_loop_rates(runtime, &x[..open + nc], &x[open + nc..]).unwrap_or_default(),
                    ));
                }
            )*
            results
        }
    };
}

dynamics_checks! {
    open: [
        "mecanum4" => mecanum4,
        "omni3" => omni3,
        "paper_diff_drive" => paper_diff_drive,
        "paper_diff_drive_castor" => paper_diff_drive_castor,
    ],
    closed: [
        "mecanum4" => mecanum4,
        "omni3" => omni3,
        "paper_diff_drive" => paper_diff_drive,
        "paper_diff_drive_castor" => paper_diff_drive_castor,
    ],
    steered: [
        "car" => car,
        "tricycle" => tricycle,
    ],
}
