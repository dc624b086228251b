//! The paper robot's `acceleration` (eq. 21, 24) evaluated through the tape,
//! against the tree walk of `Expr::eval` with the same values.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use model_dsl::dynamics::derive_dynamics;
use model_dsl::eval::Tape;
use model_dsl::expr::parse_decimal;
use model_dsl::model::{Body, Param, Wheel, WheelKind};
use model_dsl::{Expr, Model, SymMatrix};
use proc_macro2::Span;
use std::collections::BTreeMap;

fn paper_model() -> Model {
    let param = |name: &str, text: &str| Param {
        name: name.to_string(),
        value: Expr::rational(parse_decimal(text).expect("a decimal literal")),
        span: Span::call_site(),
    };
    let wheel = |name: &str, alpha: Expr, beta: Expr| Wheel {
        name: name.to_string(),
        kind: WheelKind::Fixed { beta },
        alpha,
        l: Expr::sym("b"),
        position: None,
        radius: Expr::sym("r"),
        actuated: true,
        span: Span::call_site(),
    };
    Model {
        name: "PaperDiffDrive".to_string(),
        name_span: Span::call_site(),
        params: vec![
            param("r", "0.02"),
            param("b", "0.05"),
            param("m", "0.5"),
            param("J", "5e-4"),
        ],
        wheels: vec![
            wheel("right", -Expr::pi() / Expr::int(2), Expr::pi()),
            wheel("left", Expr::pi() / Expr::int(2), Expr::zero()),
        ],
        body: Some(Body {
            mass: Expr::sym("m"),
            inertia: Expr::sym("J"),
            com: None,
            span: Span::call_site(),
        }),
        friction: None,
        controller: None,
    }
}

fn bench_acceleration(c: &mut Criterion) {
    let model = paper_model();
    let (zero, one, b) = (Expr::zero(), Expr::one(), Expr::sym("b"));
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
    let eta = ["v", "omega"].map(String::from);
    let wheels = ["right", "left"].map(String::from);
    let dynamics = derive_dynamics(&model, &sigma, &eta, &rolling, &wheels).expect("derives");
    let params = model.values(&BTreeMap::new()).expect("numeric parameters");
    let inputs: Vec<String> = ["v", "omega", "F_right", "F_left"]
        .map(String::from)
        .to_vec();
    let point = [0.4, 0.3, 0.2, 0.15];

    let tape = Tape::compile_with_constants(&dynamics.acceleration, &inputs, &params)
        .expect("every symbol is bound");
    for e in &dynamics.acceleration {
        eprintln!("acceleration: {e}");
    }
    eprintln!("tape: {:?}", tape.op_counts());
    let mut scratch = Vec::new();
    let mut out = [0.0; 2];
    c.bench_function("paper acceleration: tape", |bench| {
        bench.iter(|| {
            tape.eval(black_box(&point), &mut scratch, &mut out);
            black_box(out)
        })
    });

    let mut env = params.clone();
    for (name, value) in inputs.iter().zip(point) {
        env.insert(name.clone(), value);
    }
    c.bench_function("paper acceleration: Expr::eval", |bench| {
        bench.iter(|| {
            let env = black_box(&env);
            dynamics
                .acceleration
                .iter()
                .map(|e| e.eval_map(env).expect("every symbol is bound"))
                .sum::<f64>()
        })
    });
}

criterion_group!(benches, bench_acceleration);
criterion_main!(benches);
