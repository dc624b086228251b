//! The derived dynamics reduce to the paper's eq. (21), (24) for its robot,
//! carry the Coriolis term for an omnidirectional one, and solve the
//! projected Newton-Euler equations for any constant `Sigma`; the numeric
//! plant over them equals the hand-written one.

mod sim_support;

use model_dsl::dynamics::{derive_dynamics, net_force_symbol, Dynamics};
use model_dsl::expr::parse_decimal;
use model_dsl::model::{Body, Friction, Param, Wheel, WheelKind};
use model_dsl::sim::EvaluatedPlant;
use model_dsl::sym::normal::{canonical, equivalent};
use model_dsl::{Expr, Model, SymMatrix};
use nalgebra::{DMatrix, DVector};
use proc_macro2::Span;
use sim_support::DiffDrive;
use std::collections::BTreeMap;

fn num(text: &str) -> Expr {
    Expr::rational(parse_decimal(text).expect("a decimal literal"))
}

fn sym(name: &str) -> Expr {
    Expr::sym(name)
}

fn names(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

fn param(name: &str, value: Expr) -> Param {
    Param {
        name: name.to_string(),
        value,
        span: Span::call_site(),
    }
}

fn fixed(name: &str, alpha: Expr, beta: Expr) -> Wheel {
    Wheel {
        name: name.to_string(),
        kind: WheelKind::Fixed { beta },
        alpha,
        l: sym("b"),
        position: None,
        radius: sym("r"),
        actuated: true,
        span: Span::call_site(),
    }
}

/// The model file of `model-language.md`, built by hand.
fn paper_model() -> Model {
    Model {
        name: "PaperDiffDrive".to_string(),
        name_span: Span::call_site(),
        params: vec![
            param("r", num("0.02")),
            param("b", num("0.05")),
            param("m", num("0.5")),
            param("J", num("5e-4")),
            param("g", num("9.81")),
        ],
        wheels: vec![
            fixed("right", -Expr::pi() / Expr::int(2), Expr::pi()),
            fixed("left", Expr::pi() / Expr::int(2), Expr::zero()),
        ],
        body: Some(Body {
            mass: sym("m"),
            inertia: sym("J"),
            com: None,
            span: Span::call_site(),
        }),
        friction: Some(Friction {
            mu_k: num("0.05"),
            mu_s: num("0.05"),
            mu_v: num("0.1"),
            c_s: num("20"),
            normal: Some(sym("m") * sym("g")),
            overrides: Vec::new(),
            span: Span::call_site(),
        }),
        controller: None,
    }
}

/// The paper's `Sigma`, `eta` and rolling rows, written by hand.
fn paper_inputs() -> (SymMatrix, Vec<String>, SymMatrix, Vec<String>) {
    let (zero, one, b) = (Expr::zero(), Expr::one(), sym("b"));
    let sigma = SymMatrix::from_rows(
        vec![
            vec![one.clone(), zero.clone()],
            vec![zero.clone(), zero.clone()],
            vec![zero.clone(), one.clone()],
        ],
        2,
    );
    let rolling = SymMatrix::from_rows(
        vec![
            vec![one.clone(), zero.clone(), b.clone()],
            vec![one, zero, -b],
        ],
        3,
    );
    (
        sigma,
        names(&["v", "omega"]),
        rolling,
        names(&["right", "left"]),
    )
}

fn paper_dynamics(model: &Model) -> syn::Result<Dynamics> {
    let (sigma, eta, rolling, actuated) = paper_inputs();
    derive_dynamics(model, &sigma, &eta, &rolling, &actuated)
}

/// A small deterministic generator of test points (xorshift64*).
struct Points(u64);

impl Points {
    fn next(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let u = (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }

    fn env(&mut self, symbols: &[&str]) -> BTreeMap<String, f64> {
        symbols
            .iter()
            .map(|s| (s.to_string(), self.next(0.1, 3.0)))
            .collect()
    }
}

#[test]
fn paper_acceleration_is_eq_21_and_24() {
    let d = paper_dynamics(&paper_model()).unwrap();
    assert_eq!(d.eta, names(&["v", "omega"]));
    assert_eq!(
        (net_force_symbol("right"), net_force_symbol("left")),
        ("F_right".to_string(), "F_left".to_string())
    );
    // Symbolically: eq. (21) `v_dot = (F_R + F_L)/m` and eq. (24)
    // `omega_dot = b (F_R - F_L)/J`, in the exact normal form.
    let (fr, fl) = (sym("F_right"), sym("F_left"));
    let eq21 = (&fr + &fl) / sym("m");
    let eq24 = sym("b") * (&fr - &fl) / sym("J");
    assert!(equivalent(&d.acceleration[0], &eq21));
    assert!(equivalent(&d.acceleration[1], &eq24));
    assert_eq!(d.acceleration, vec![canonical(&eq21), canonical(&eq24)]);
    assert_eq!(d.acceleration[0].to_string(), "(F_left + F_right)/m");
    let mut points = Points(0x5eed);
    for _ in 0..200 {
        let env = points.env(&["m", "J", "b", "v", "omega", "F_right", "F_left"]);
        let [m, j, b, fr, fl] = ["m", "J", "b", "F_right", "F_left"].map(|s| env[s]);
        let v_dot = d.acceleration[0].eval_map(&env).unwrap();
        let omega_dot = d.acceleration[1].eval_map(&env).unwrap();
        assert!((v_dot - (fr + fl) / m).abs() < 1e-12 * (1.0 + v_dot.abs()));
        assert!((omega_dot - b * (fr - fl) / j).abs() < 1e-12 * (1.0 + omega_dot.abs()));
    }
}

#[test]
fn paper_matrices_are_diag_m_j_and_the_axle() {
    let d = paper_dynamics(&paper_model()).unwrap();
    let m = &d.mass_matrix;
    assert_eq!((m.nrows(), m.ncols()), (2, 2));
    assert_eq!(m.get(0, 0), &sym("m"));
    assert_eq!(m.get(1, 1), &sym("J"));
    assert!(m.get(0, 1).is_zero_literal() && m.get(1, 0).is_zero_literal());
    let f = &d.force_map;
    assert_eq!((f.nrows(), f.ncols()), (2, 2));
    assert!(f.get(0, 0).is_one_literal() && f.get(0, 1).is_one_literal());
    assert_eq!(f.get(1, 0), &sym("b"));
    assert_eq!(f.get(1, 1), &-sym("b"));
    // The differential drive does not slide sideways: no Coriolis term.
    assert!(d.bias.iter().all(Expr::is_zero_literal));
    assert_eq!(d.normal_loads, vec![canonical(&(sym("m") * sym("g"))); 2]);
}

/// Three Swedish-like wheels at 120 degrees and `Sigma = I`: every body
/// velocity is admissible, so the Coriolis term shows in full.
fn omni() -> (Model, Dynamics) {
    let mut model = paper_model();
    model.name = "Omni".to_string();
    let alphas = [0i64, 2, 4].map(|k| Expr::int(k) * Expr::pi() / Expr::int(3));
    model.wheels = ["a", "b", "c"]
        .iter()
        .zip(&alphas)
        .map(|(n, a)| fixed(n, a.clone(), Expr::zero()))
        .collect();
    let rolling = SymMatrix::from_rows(
        alphas
            .iter()
            .map(|a| vec![a.sin(), -a.cos(), -sym("b")])
            .collect(),
        3,
    );
    let d = derive_dynamics(
        &model,
        &SymMatrix::identity(3),
        &names(&["v", "v_y", "omega"]),
        &rolling,
        &names(&["a", "b", "c"]),
    )
    .unwrap();
    (model, d)
}

#[test]
fn omni_bias_is_the_coriolis_term() {
    let (_, d) = omni();
    assert!(d.bias[2].is_zero_literal());
    let (m, w) = (sym("m"), sym("omega"));
    assert!(equivalent(&d.bias[0], &-(&m * &w * sym("v_y"))));
    assert!(equivalent(&d.bias[1], &(&m * &w * sym("v"))));
    let mut points = Points(0x0a11);
    for _ in 0..100 {
        let env = points.env(&["m", "v", "v_y", "omega"]);
        let [m, v, vy, w] = ["m", "v", "v_y", "omega"].map(|s| env[s]);
        let bias: Vec<f64> = d.bias.iter().map(|e| e.eval_map(&env).unwrap()).collect();
        assert!((bias[0] - (-m * w * vy)).abs() < 1e-12);
        assert!((bias[1] - m * w * v).abs() < 1e-12);
        assert_eq!(bias[2], 0.0);
    }
    // With `g` shared by three wheels when `normal` is absent.
    let (mut model, _) = omni();
    model.friction.as_mut().unwrap().normal = None;
    let d = derive_dynamics(
        &model,
        &d.sigma,
        &d.eta,
        &SymMatrix::zeros(3, 3),
        &names(&["a", "b", "c"]),
    )
    .unwrap();
    let env = BTreeMap::from([("m".to_string(), 0.6), ("g".to_string(), 10.0)]);
    for load in &d.normal_loads {
        assert!((load.eval_map(&env).unwrap() - 2.0).abs() < 1e-12);
    }
}

/// For any constant `Sigma` of full column rank, the acceleration solves
/// `Sigma^T M Sigma eta_dot = force_map F' - bias`, checked as a residual.
#[test]
fn acceleration_solves_the_projected_newton_euler_equations() {
    let sigmas = [
        // A coupled 3x2 basis: the mass matrix is not diagonal.
        vec![vec![1, 1], vec![0, 0], vec![0, 1]],
        vec![vec![2, -1], vec![1, 1], vec![0, 3]],
        vec![vec![1, 0, 2], vec![1, 1, 0], vec![0, 1, 1]],
        vec![vec![1], vec![2], vec![-1]],
    ];
    let mut points = Points(0xbeef);
    for rows in sigmas {
        let k = rows[0].len();
        let sigma = SymMatrix::from_rows(
            rows.iter()
                .map(|r| r.iter().map(|&x| Expr::int(x)).collect())
                .collect(),
            k,
        );
        let eta: Vec<String> = (0..k).map(|i| format!("eta_{i}")).collect();
        let rolling = SymMatrix::from_rows(
            vec![
                vec![Expr::one(), Expr::zero(), sym("b")],
                vec![Expr::one(), Expr::zero(), -sym("b")],
            ],
            3,
        );
        let model = paper_model();
        let d =
            derive_dynamics(&model, &sigma, &eta, &rolling, &names(&["right", "left"])).unwrap();
        for _ in 0..50 {
            let mut symbols = vec!["m", "J", "b", "F_right", "F_left"];
            symbols.extend(eta.iter().map(String::as_str));
            let env = points.env(&symbols);
            let lookup = |s: &str| env.get(s).copied();
            let mass = d.mass_matrix.eval(&lookup).unwrap();
            let force_map = d.force_map.eval(&lookup).unwrap();
            let forces = DVector::from_vec(vec![env["F_right"], env["F_left"]]);
            let bias = DVector::from_iterator(k, d.bias.iter().map(|e| e.eval(&lookup).unwrap()));
            let acc =
                DVector::from_iterator(k, d.acceleration.iter().map(|e| e.eval(&lookup).unwrap()));
            let residual = &mass * &acc - (&force_map * &forces - &bias);
            assert!(residual.norm() < 1e-9 * (1.0 + acc.norm()), "{residual}");
            // The mass matrix is the projection of diag(m, m, J).
            let s = sigma.eval(&lookup).unwrap();
            let inertia =
                DMatrix::from_diagonal(&DVector::from_vec(vec![env["m"], env["m"], env["J"]]));
            assert!((s.transpose() * inertia * &s - mass).norm() < 1e-12);
        }
    }
}

#[test]
fn a_model_without_body_has_no_dynamics() {
    let mut model = paper_model();
    model.body = None;
    let err = paper_dynamics(&model).unwrap_err();
    assert_eq!(
        err.to_string(),
        "model `PaperDiffDrive` has no `body` block; dynamics need `body { mass = .., inertia = .. }`"
    );
}

#[test]
fn shared_normal_load_needs_g() {
    let mut model = paper_model();
    model.params.retain(|p| p.name != "g");
    model.friction.as_mut().unwrap().normal = None;
    let err = paper_dynamics(&model).unwrap_err();
    assert_eq!(
        err.to_string(),
        "`friction` has no `normal` and model `PaperDiffDrive` has no parameter `g` to share \
         `m g` by the wheels; add `g = 9.81` to `params` or `normal = <expr>` to `friction`"
    );
    // Without friction no load is needed, so none is asked for.
    model.friction = None;
    assert!(paper_dynamics(&model).unwrap().normal_loads.is_empty());
}

#[test]
fn mismatched_shapes_and_unknown_wheels_are_errors() {
    let model = paper_model();
    let (sigma, eta, rolling, actuated) = paper_inputs();
    let err = derive_dynamics(&model, &sigma, &eta[..1], &rolling, &actuated).unwrap_err();
    assert_eq!(
        err.to_string(),
        "`Sigma` is 3x2, expected 3x1 (one column per mobility velocity)"
    );
    let err = derive_dynamics(&model, &sigma, &eta, &rolling, &actuated[..1]).unwrap_err();
    assert_eq!(
        err.to_string(),
        "the rolling rows are 2x3, expected 1x3 (one row per actuated wheel)"
    );
    let err =
        derive_dynamics(&model, &sigma, &eta, &rolling, &names(&["right", "rear"])).unwrap_err();
    assert_eq!(
        err.to_string(),
        "model `PaperDiffDrive` has no wheel named `rear`"
    );
    let err =
        derive_dynamics(&model, &SymMatrix::zeros(3, 2), &eta, &rolling, &actuated).unwrap_err();
    assert_eq!(
        err.to_string(),
        "the mass matrix `Sigma^T M Sigma` is singular at pivot 1; the columns of `Sigma` must be independent"
    );
    // Dependent columns: the second pivot vanishes exactly after elimination.
    let dependent = SymMatrix::from_rows(
        vec![
            vec![Expr::one(), Expr::int(2)],
            vec![Expr::zero(), Expr::zero()],
            vec![Expr::one(), Expr::int(2)],
        ],
        2,
    );
    let err = derive_dynamics(&model, &dependent, &eta, &rolling, &actuated).unwrap_err();
    assert!(err.to_string().contains("singular at pivot 2"), "{err}");
}

#[test]
fn evaluated_paper_plant_equals_the_hand_written_one() {
    let model = paper_model();
    let d = paper_dynamics(&model).unwrap();
    let values = model.values(&BTreeMap::new()).unwrap();
    let radii: Vec<Expr> = model.actuated_wheels().map(|w| w.radius.clone()).collect();
    let plant = EvaluatedPlant::new(&d, &values, &radii).unwrap();
    let hand = DiffDrive {
        m: 0.5,
        j: 5e-4,
        b: 0.05,
        r: 0.02,
    }
    .plant();
    assert_eq!(plant.mobility(), hand.mobility());
    assert_eq!(plant.wheels(), hand.wheels());
    assert_eq!(plant.mass_matrix(), hand.mass_matrix());
    assert_eq!(plant.force_map(), hand.force_map());
    for i in 0..2 {
        assert_eq!(plant.wheel_radius(i), hand.wheel_radius(i));
    }
    let mut points = Points(0x91a7);
    for _ in 0..20 {
        let eta = [points.next(-1.0, 1.0), points.next(-1.0, 1.0)];
        let (mut got, mut want) = ([1.0; 2], [1.0; 2]);
        plant.bias(&eta, &mut got);
        hand.bias(&eta, &mut want);
        assert_eq!(got, want);
        assert_eq!(plant.body_velocity(&eta), hand.body_velocity(&eta));
    }
    let loads = plant.normal_loads();
    assert_eq!(loads.len(), 2);
    assert!(loads.iter().all(|f| (f - 0.5 * 9.81).abs() < 1e-12));
}

#[test]
fn evaluated_omni_plant_runs_the_coriolis_term() {
    let (model, d) = omni();
    let values = model.values(&BTreeMap::new()).unwrap();
    let radii = vec![sym("r"); 3];
    let plant = EvaluatedPlant::new(&d, &values, &radii).unwrap();
    let mut out = [0.0; 3];
    plant.bias(&[0.3, -0.2, 0.5], &mut out);
    let m = 0.5;
    assert!((out[0] - (-m * 0.5 * -0.2)).abs() < 1e-15);
    assert!((out[1] - m * 0.5 * 0.3).abs() < 1e-15);
    assert_eq!(out[2], 0.0);
    assert_eq!(plant.body_velocity(&[0.3, -0.2, 0.5]), [0.3, -0.2, 0.5]);
}

#[test]
fn evaluated_plant_rejects_bad_values() {
    let model = paper_model();
    let d = paper_dynamics(&model).unwrap();
    let radii = vec![sym("r"); 2];
    let overrides = BTreeMap::from([("m".to_string(), -1.0)]);
    let values = model.values(&overrides).unwrap();
    let err = EvaluatedPlant::new(&d, &values, &radii).unwrap_err();
    assert_eq!(
        err.message(),
        "the mass matrix `Sigma^T M Sigma` is not positive definite at these values; the mass \
         and the inertia must be positive"
    );
    let mut values = model.values(&BTreeMap::new()).unwrap();
    values.remove("J");
    let err = EvaluatedPlant::new(&d, &values, &radii).unwrap_err();
    assert_eq!(
        err.message(),
        "cannot evaluate the dynamics: `J` has no value"
    );
    let values = model.values(&BTreeMap::new()).unwrap();
    let err = EvaluatedPlant::new(&d, &values, &radii[..1]).unwrap_err();
    assert_eq!(err.message(), "1 wheel radii given for 2 actuated wheels");
}
