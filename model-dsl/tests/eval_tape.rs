//! The tape agrees with the tree walk of `Expr::eval` and shares what it
//! should.

use model_dsl::eval::Tape;
use model_dsl::{Expr, Func};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

const INPUTS: [&str; 3] = ["x", "y", "z"];

fn leaf() -> impl Strategy<Value = Expr> {
    prop_oneof![
        (-6i64..=6, 1i64..=4).prop_map(|(p, q)| Expr::frac(p, q)),
        Just(Expr::pi()),
        prop::sample::select(INPUTS.to_vec()).prop_map(Expr::sym),
    ]
}

fn expr() -> impl Strategy<Value = Expr> {
    leaf().prop_recursive(5, 48, 2, |inner| {
        prop_oneof![
            inner.clone().prop_map(|a| -a),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| a + b),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| a - b),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| a * b),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| a / b),
            (inner.clone(), -3i32..=5).prop_map(|(a, n)| a.pow(n)),
            (prop::sample::select(Func::ALL.to_vec()), inner).prop_map(|(f, a)| Expr::func(f, a)),
        ]
    })
}

/// Equal up to the rounding that lowering may change (`x/c` becomes
/// `x*(1/c)`, `x^n` repeated squaring instead of `powi`), or both not finite
/// in the same way.
fn agree(tape: f64, tree: f64) -> bool {
    if tape.is_nan() || tree.is_nan() {
        return tape.is_nan() && tree.is_nan();
    }
    if tape.is_infinite() || tree.is_infinite() {
        return tape == tree || (tape.abs() > 1e12 && tree.abs() > 1e12);
    }
    (tape - tree).abs() <= 1e-9 * (1.0 + tree.abs().max(tape.abs()))
}

/// 2000 cases from a fixed seed: several outputs compiled together (so that
/// sharing across outputs is exercised) over three inputs.
#[test]
fn agrees_with_the_tree_walk_on_random_expressions() {
    let config = Config {
        cases: 2000,
        failure_persistence: None,
        ..Config::default()
    };
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[42; 32]);
    let mut runner = TestRunner::new_with_rng(config, rng);
    let strategy = (
        prop::collection::vec(expr(), 1..4),
        prop::array::uniform3(-2.0f64..2.0),
    );
    let names: Vec<String> = INPUTS.iter().map(|s| s.to_string()).collect();
    runner
        .run(&strategy, |(outputs, values)| {
            let tape = Tape::compile(&outputs, &names).expect("every symbol is an input");
            let got = tape.eval_vec(&values);
            let env = |s: &str| INPUTS.iter().position(|i| *i == s).map(|i| values[i]);
            for (e, g) in outputs.iter().zip(&got) {
                let want = e.eval(&env).expect("every symbol has a value");
                prop_assert!(agree(*g, want), "{e} at {values:?}: tape {g}, tree {want}");
            }
            Ok(())
        })
        .unwrap();
}

#[test]
fn sin_phi_built_twice_is_one_sin() {
    let (phi, x, y) = (Expr::sym("phi"), Expr::sym("x"), Expr::sym("y"));
    let e = phi.sin() * x + phi.sin() * y;
    let names = ["phi", "x", "y"].map(String::from);
    let tape = Tape::compile(&[e], &names).unwrap();
    let counts = tape.op_counts();
    assert_eq!((counts.sin, counts.mul, counts.add), (1, 2, 1));
}

/// `e = e + e` sixty times is a tree of 2^60 leaves but a DAG of 61 nodes:
/// compiling follows the DAG, not the tree.
#[test]
fn shared_pointers_compile_in_linear_time() {
    let mut e = Expr::sym("x");
    for _ in 0..60 {
        e = &e + &e;
    }
    let tape = Tape::compile(&[e], &["x".to_string()]).unwrap();
    assert_eq!(tape.op_counts().add, 60);
    assert_eq!(tape.eval_vec(&[1.0])[0], 2f64.powi(60));
}

/// A deep chain does not overflow the stack while compiling.
#[test]
fn deep_chains_compile() {
    let mut e = Expr::sym("x");
    for i in 0..10_000 {
        e = e + Expr::int(i % 3);
    }
    let tape = Tape::compile(&[e], &["x".to_string()]).unwrap();
    assert_eq!(tape.eval_vec(&[0.5])[0], 0.5 + 9_999.0);
}
