//! The linearisations of `model_dsl::jacobians` for the paper's robot, in
//! the forms a person derives by hand (eq. 19, 21, 24, 28), and for every
//! shipped model that they exist and have the shapes the conventions give.
//! The numeric checks against finite differences are `verify`'s.

use model_dsl::dynamics::check_supported;
use model_dsl::jacobians::{kinematic, slipping_mode, DiscreteKinematics};
use model_dsl::{Expr, Model};
use std::time::Instant;

fn load(stem: &str) -> (Model, model_dsl::Derivation) {
    let path = format!("{}/../models/{stem}.chassis", env!("CARGO_MANIFEST_DIR"));
    let model = model_dsl::parse_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let derivation = model_dsl::derive(&model).unwrap();
    (model, derivation)
}

fn entry(m: &model_dsl::SymMatrix, i: usize, j: usize) -> String {
    m.get(i, j).to_string()
}

#[test]
fn paper_kinematic_jacobian_is_the_derivative_of_eq_19() {
    let (model, d) = load("paper_diff_drive");
    let k = kinematic(&model, &d).unwrap();
    assert_eq!(k.inputs, ["theta_right_dot", "theta_left_dot"]);
    // Only the heading moves the velocity: d x_dot / d phi and d y_dot / d phi.
    for i in 0..5 {
        for j in 0..5 {
            if j != 2 || i > 1 {
                assert_eq!(entry(&k.a, i, j), "0", "A[{i}][{j}]");
            }
        }
    }
    assert_eq!(
        entry(&k.a, 0, 2),
        "-r*sin(phi)*(theta_left_dot + theta_right_dot)/2"
    );
    assert_eq!(
        entry(&k.a, 1, 2),
        "r*cos(phi)*(theta_left_dot + theta_right_dot)/2"
    );
    assert_eq!(entry(&k.b, 2, 1), "-r/(2*b)");
}

#[test]
fn paper_slipping_mode_is_eq_21_24_with_viscous_friction() {
    let (model, d) = load("paper_diff_drive");
    let mode = slipping_mode(&model, &d).unwrap().unwrap();
    let a = &mode.open_loop.a;
    assert_eq!(mode.open_loop.state, ["x", "y", "phi", "v", "omega"]);
    assert_eq!(mode.open_loop.inputs, ["F_right", "F_left"]);
    // mu_s = mu_k: no Stribeck drop, so friction is Coulomb plus viscous and
    // its slope is mu_v on each wheel: v_dot = (F_R + F_L - 2 mu_v v)/m.
    assert_eq!(entry(a, 3, 3), "-1/(5*m)");
    assert_eq!(entry(a, 4, 4), "-b^2/(5*J)");
    assert_eq!(entry(a, 0, 2), "-v*sin(phi)");
    assert_eq!(entry(a, 0, 3), "cos(phi)");
    assert_eq!(entry(&mode.open_loop.b, 4, 0), "b/J");
    assert_eq!(mode.rim_speeds[0].to_string(), "b*omega + v");
    let closed = mode.closed_loop.unwrap();
    assert_eq!(
        closed.linearisation.state,
        ["x", "y", "phi", "v", "omega", "int_v", "int_omega"]
    );
    assert_eq!(closed.linearisation.inputs, ["v_w", "omega_w"]);
    assert_eq!(entry(&closed.linearisation.a, 5, 3), "-1");
}

#[test]
fn a_stribeck_drop_puts_its_slope_in_the_jacobian() {
    let (model, d) = load("omni3");
    let mode = slipping_mode(&model, &d).unwrap().unwrap();
    let text = mode
        .open_loop
        .a
        .entries()
        .iter()
        .map(Expr::to_string)
        .collect::<Vec<_>>();
    assert!(text.iter().any(|e| e.contains("exp(")), "{text:?}");
    assert!(
        !text
            .iter()
            .any(|e| e.contains("abs(") && e.contains("/abs(")),
        "no sign left: {text:?}"
    );
}

#[test]
fn every_shipped_model_linearises() {
    let dir = format!("{}/../models", env!("CARGO_MANIFEST_DIR"));
    let mut stems: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "chassis"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    stems.sort();
    assert_eq!(stems.len(), 10);
    for stem in stems {
        let started = Instant::now();
        let (model, d) = load(&stem);
        let k = kinematic(&model, &d).unwrap();
        let n = d.coordinates.len();
        assert_eq!((k.a.nrows(), k.a.ncols()), (n, n), "{stem}");
        assert_eq!((k.b.nrows(), k.b.ncols()), (n, k.inputs.len()), "{stem}");
        let rk4 = DiscreteKinematics::new(&k, &Expr::sym("h"));
        assert_eq!(rk4.q_next.len(), n);
        assert_eq!((rk4.f.nrows(), rk4.g.ncols()), (n, k.inputs.len()));
        let mode = slipping_mode(&model, &d).unwrap();
        let simulated = model.body.is_some() && check_supported(&model).is_ok();
        assert_eq!(mode.is_some(), simulated, "{stem}");
        if let Some(mode) = mode {
            // The independent steering angles close the state, their rates
            // the inputs.
            let nx = 3 + d.sigma.cols.len() + d.independent_steering.len();
            assert_eq!(
                (mode.open_loop.a.nrows(), mode.open_loop.a.ncols()),
                (nx, nx),
                "{stem}"
            );
            assert_eq!(
                mode.open_loop.state[nx - mode.steering.len()..],
                d.independent_steering
            );
            assert_eq!(
                mode.open_loop.b.ncols(),
                mode.wheels.len() + d.independent_steering.len()
            );
        }
        eprintln!("{stem}: {:?}", started.elapsed());
    }
}

fn paper_source() -> String {
    let path = format!(
        "{}/../models/paper_diff_drive.chassis",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read_to_string(path).unwrap()
}

#[test]
fn without_friction_the_slipping_mode_holds_at_rest_too() {
    let src: String = paper_source()
        .lines()
        .filter(|l| !l.trim_start().starts_with("friction"))
        .collect::<Vec<_>>()
        .join("\n");
    let model = model_dsl::parse_str(&src).unwrap();
    let d = model_dsl::derive(&model).unwrap();
    let mode = slipping_mode(&model, &d).unwrap().unwrap();
    assert!(!mode.friction);
    let at_rest = |s: &str| Some(if s == "b" { 0.05 } else { 0.0 });
    assert_eq!(mode.stopped_wheel(&at_rest), Ok(None));
    // No friction, no damping: d v_dot / d v = 0.
    assert_eq!(mode.open_loop.a.get(3, 3).to_string(), "0");
}

#[test]
fn with_friction_a_stopped_wheel_is_named() {
    let (model, d) = load("paper_diff_drive");
    let mode = slipping_mode(&model, &d).unwrap().unwrap();
    let env = |v: f64, omega: f64| {
        move |s: &str| match s {
            "v" => Some(v),
            "omega" => Some(omega),
            "b" => Some(0.05),
            _ => None,
        }
    };
    assert_eq!(mode.stopped_wheel(&env(0.1, 2.0)), Ok(Some("left")));
    assert_eq!(mode.stopped_wheel(&env(-0.1, 2.0)), Ok(Some("right")));
    assert_eq!(mode.stopped_wheel(&env(0.1, 1.0)), Ok(None));
}

#[test]
fn a_parameter_named_like_a_setpoint_is_an_error_at_the_parameter() {
    let src = paper_source().replace("g = 9.81,", "g = 9.81, v_w = 1,");
    let model = model_dsl::parse_str(&src).unwrap();
    let d = model_dsl::derive(&model).unwrap();
    let err = slipping_mode(&model, &d).unwrap_err();
    let rendered = model_dsl::Error::from(err).render("paper.chassis");
    assert!(
        rendered.contains("parameter `v_w` has the name of a setpoint of the linearisation"),
        "{rendered}"
    );
    assert!(rendered.contains("paper.chassis:"), "{rendered}");
}
