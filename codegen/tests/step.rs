//! The emitted step checked as text: its surface for a robot with dynamics,
//! the model-specific functions' closed forms, its absence (and why) for
//! robots without dynamics, and the float type and maths library of every
//! target. That it computes the simulator's trajectories is
//! `generated/tests/step.rs`.

use codegen::{generate_source, Float, Math, Options, Target};

const PAPER: &str = include_str!("../../models/paper_diff_drive.chassis");
const CAR: &str = include_str!("../../models/car.chassis");
const MECANUM: &str = include_str!("../../models/mecanum4.chassis");
const OMNI: &str = include_str!("../../models/omni3.chassis");
/// A tricycle driven by its steered front wheel.
const TRICYCLE_WITH_BODY: &str = "robot Trike {
    params { r = 0.05, b = 0.1, L = 0.3, m = 1.5, J = 0.02, g = 9.81 }
    wheels {
        front: steered { alpha = 0, l = L, radius = r },
        right: fixed { alpha = -pi/2, beta = pi, l = b, radius = r, actuated = false },
        left: fixed { alpha = pi/2, beta = 0, l = b, radius = r, actuated = false },
    }
    body { mass = m, inertia = J }
    friction { mu_k = 0.05, mu_s = 0.08, mu_v = 0.1, c_s = 20, normal = m * g / 2 }
    controller { loop = body, kp = 3, ki = 15, force_limit = 3 }
}";

fn emit(src: &str, float: Float, math: Math) -> String {
    let options = Options {
        target: Target { float, math },
        command: String::new(),
    };
    generate_source(src, &options).unwrap()
}

fn std_f64(src: &str) -> String {
    emit(src, Float::F64, Math::Std)
}

/// The body of `pub fn name`, up to the closing brace at column 0.
fn function<'a>(code: &'a str, name: &str) -> &'a str {
    let start = code
        .find(&format!("pub fn {name}("))
        .unwrap_or_else(|| panic!("no `{name}` in\n{code}"));
    let end = start + code[start..].find("\n}\n").unwrap();
    &code[start..end]
}

#[test]
fn the_paper_robot_has_the_step_surface() {
    let code = std_f64(PAPER);
    for item in [
        "pub fn step(\n    p: &Params,\n    s: &mut State,\n    input: &Input,\n    dt: f64,\n) -> Result<(), chassis_sim::Error<f64>> {",
        "pub fn initial_state(p: &Params, pose: [f64; 3], eta: [f64; K], input: &Input) -> State",
        "pub type State = chassis_sim::State<f64, K, NA, NC, NB>;",
        "impl chassis_sim::Plant<f64, K, NA, NB> for Dynamics<'_> {",
        "pub fn robot(p: &Params) -> chassis_sim::Robot<Dynamics<'_>, f64, NA, NC> {",
        "pub type Input = chassis_sim::StepInput<f64, NA, NC>;",
        "pub const K: usize = 2;",
        "pub const NC: usize = 2;",
        "pub const ETA_NAMES: [&str; K] = [\"v\", \"omega\"];",
        "//! Kinematics and dynamics of the robot `PaperDiffDrive`",
    ] {
        assert!(code.contains(item), "missing `{item}` in\n{code}");
    }
    // No heap, no dynamic dispatch, no panicking macros; and no copy of the
    // stepping algorithm: the emitted code is straight-line, without loops.
    for banned in [
        "Vec",
        "Box",
        "dyn ",
        "panic!",
        "unwrap",
        "expect(",
        "unreachable!",
        "while ",
        "loop {",
        " in 0..",
    ] {
        assert!(!code.contains(banned), "`{banned}` in\n{code}");
    }
}

#[test]
fn the_paper_robots_dynamics_are_eq_21_and_24() {
    let code = std_f64(PAPER);
    // v_dot = (F_R + F_L) / m, omega_dot = b (F_R - F_L) / J.
    assert!(function(&code, "mass_matrix").contains("[[p.m, 0.0], [0.0, p.J]]"));
    assert!(function(&code, "mass_matrix_inverse").contains("[[1.0 / p.m, 0.0], [0.0, 1.0 / p.J]]"));
    assert!(function(&code, "force_map").contains("[[1.0, 1.0], [p.b, -p.b]]"));
    // A differential drive has no Coriolis term along `v` and `omega`.
    assert!(function(&code, "bias").contains("[0.0, 0.0]"));
    assert!(function(&code, "body_velocity").contains("[eta[0], 0.0, eta[1]]"));
    // The rim speeds `v +- b omega`, and eq. (21), (24) for the net forces.
    let rims = function(&code, "rim_speeds");
    assert!(rims.contains("let t0 = p.b * eta[1];"), "{rims}");
    assert!(rims.contains("[t0 + eta[0], eta[0] - t0]"), "{rims}");
    let acc = function(&code, "acceleration");
    assert!(
        acc.contains("[(net[1] + net[0]) / p.m, (net[0] * p.b - net[1] * p.b) / p.J]"),
        "{acc}"
    );
    // F_R = F/2 + tau/(2b), F_L = F/2 - tau/(2b) (conventions.md).
    let alloc = function(&code, "allocation");
    assert!(alloc.contains("let t0 = 2.0 * p.b;"), "{alloc}");
    assert!(
        alloc.contains("[[0.5, 1.0 / t0], [0.5, -1.0 / t0]]"),
        "{alloc}"
    );
    // eq. (25): F_N = m g on each wheel.
    assert!(function(&code, "normal_loads").contains("[t0, t0]"));
    // One law per wheel, each with the block's coefficients.
    assert!(function(&code, "friction_coefficients")
        .contains("[[0.05, 0.05, 0.1, 20.0], [0.05, 0.05, 0.1, 20.0]]"));
    assert!(function(&code, "pi_gains").contains("[[10.0, 0.01], [50.0, 0.05]]"));
}

#[test]
fn a_wheel_loop_allocates_by_the_identity() {
    let code = std_f64(OMNI);
    assert!(code.contains("pub const NC: usize = 3;"));
    assert!(function(&code, "allocation")
        .contains("[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]"));
    // An omnidirectional body has the Coriolis terms `-m omega v_y`, `m omega v_x`.
    let bias = function(&code, "bias");
    assert!(bias.contains("eta[2]") && bias.contains("p.m"), "{bias}");
}

#[test]
fn a_robot_without_body_has_kinematics_only_and_says_why() {
    let code = std_f64(&CAR.replace("body {", "// body {"));
    assert!(!code.contains("pub fn step("));
    assert!(!code.contains("pub type State"));
    assert!(code.contains(
        "//! No `step`: the model has no `body` block, so this module has kinematics only."
    ));
}

/// A steered robot's functions take its angles, its bias and accelerations
/// the steering rates too, and its `Input` carries the independent
/// steering angles at the step's start and end.
#[test]
fn a_steered_robot_steps_with_its_angles() {
    let src = TRICYCLE_WITH_BODY;
    let code = std_f64(src);
    for item in [
        "pub const NB: usize = 1;",
        "pub const NS: usize = 1;",
        "pub const STEERING: [&str; NS] = [\"beta_front\"];",
        "pub const STEERING_SLOTS: [usize; NS] = [0];",
        "pub type Input = chassis_sim::SteeredStepInput<f64, NA, NC, NS>;",
        "const STEERED: bool = true;",
    ] {
        assert!(code.contains(item), "missing `{item}` in\n{code}");
    }
    let mass = function(&code, "mass_matrix");
    assert!(
        mass.starts_with("pub fn mass_matrix(p: &Params, angles: &Angles)"),
        "{mass}"
    );
    // The steering angle's sine and cosine are read, taken once per
    // evaluation by `chassis_sim::Angles`, not computed again here.
    assert!(mass.contains("angles.cos[0]"), "{mass}");
    assert!(
        !mass.contains(".cos()") && !mass.contains(".sin()"),
        "{mass}"
    );
    assert!(code.contains("pub type Angles = chassis_sim::Angles<f64, NB>;"));
    let bias = function(&code, "bias");
    assert!(bias.contains("steering: &[f64; NB]"), "{bias}");
    // The rate term of the moving basis: `Sigma^T M (dSigma/dbeta zeta) eta`.
    assert!(bias.contains("steering[0]"), "{bias}");
    assert!(function(&code, "angle_rates").contains("steering[0]"));
}

#[test]
fn mecanum_body_loop_has_one_channel_per_mobility_velocity() {
    let code = std_f64(MECANUM);
    assert!(code.contains("pub fn step("));
    assert!(code.contains("pub type Input = chassis_sim::StepInput<f64, NA, NC>;"));
    assert!(code.contains("pub const NC: usize = 3;"));
}

#[test]
fn gains_that_fit_no_channel_count_are_refused_where_the_controller_is() {
    // Two gains for the three body channels of a mecanum base: the evaluator
    // refuses the model when it reads it, and so does the emitter.
    let src = MECANUM.replace("kp = [200, 200, 8]", "kp = [200, 8]");
    let options = Options {
        target: Target {
            float: Float::F64,
            math: Math::Std,
        },
        command: String::new(),
    };
    let err = generate_source(&src, &options)
        .unwrap_err()
        .render("m.chassis");
    assert_eq!(
        err,
        "m.chassis:22:5: error: `kp` has 2 gains but this robot's loop has 3 channels (`v`, `v_y`, \
         `omega`); give one gain, or one per channel"
    );
}

#[test]
fn f32_emits_f32_throughout() {
    let code = emit(PAPER, Float::F32, Math::Std);
    assert!(code.contains("    dt: f32,\n) -> Result<(), chassis_sim::Error<f32>> {"));
    assert!(code.contains("impl chassis_sim::Plant<f32, K, NA, NB> for Dynamics<'_> {"));
    assert!(!code.contains("f64"), "f64 in\n{code}");
}

#[test]
fn no_std_calls_libm_for_every_float_function() {
    for (float, suffix) in [(Float::F64, ""), (Float::F32, "f")] {
        let code = emit(PAPER, float, Math::Libm);
        for f in ["sin", "cos"] {
            assert!(
                code.contains(&format!("libm::{f}{suffix}(q[2])")),
                "no libm::{f}{suffix} in\n{code}"
            );
        }
        for method in [
            ".exp()",
            ".sqrt()",
            ".sin()",
            ".cos()",
            ".sin_cos()",
            ".abs()",
        ] {
            assert!(!code.contains(method), "`{method}` in\n{code}");
        }
    }
}
