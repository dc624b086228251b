//! The draws: trajectory `k`'s values depend on `(seed, k)` alone, lie in
//! their distributions, and reach the run as `chassis simulate` would take
//! them; the shipped example spec opens and draws around the paper's values.

use chassis_runtime::Input;
use dataset::distribution::Distribution;
use dataset::draw::generator;
use dataset::{with_prepared, Dataset};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn example() -> Dataset {
    Dataset::open(&root().join("datasets/paper_friction.toml")).expect("the shipped spec opens")
}

#[test]
fn a_trajectory_draws_the_same_whatever_was_drawn_before() {
    let dataset = example();
    let draw = |k| with_prepared(&dataset, |p| dataset.draw(p, k).unwrap().0).unwrap();
    let forward: Vec<_> = (0..20).map(draw).collect();
    let backward: Vec<_> = (0..20).rev().map(draw).collect();
    for (a, b) in forward.iter().zip(backward.iter().rev()) {
        assert_eq!(a, b);
    }
    assert_ne!(forward[0].params, forward[1].params, "trajectories differ");
    let other_seed = {
        let mut d = dataset.clone();
        d.spec.seed += 1;
        with_prepared(&d, |p| d.draw(p, 0).unwrap().0).unwrap()
    };
    assert_ne!(other_seed.params, forward[0].params, "seeds differ");
}

#[test]
fn the_example_spec_draws_around_the_papers_values() {
    let dataset = example();
    assert_eq!(dataset.spec.trajectories, 1000);
    let names: Vec<&str> = dataset
        .spec
        .params
        .iter()
        .map(|e| e.name.as_str())
        .collect();
    assert_eq!(
        names,
        ["m", "friction.mu_k", "friction.mu_s", "friction.mu_v"]
    );
    let mut mass = Vec::new();
    with_prepared(&dataset, |prepared| {
        for k in 0..400 {
            let (draw, runtime) = dataset.draw(prepared, k).unwrap();
            let [m, mu_k, mu_s, mu_v] = draw.params[..] else {
                panic!("four parameters")
            };
            assert!((0.03..0.07).contains(&mu_k) && (0.05..0.09).contains(&mu_s));
            assert!(mu_s >= mu_k, "a draw with mu_s < mu_k is drawn again");
            assert!((0.05..0.15).contains(&mu_v));
            let law = runtime.friction.as_ref().unwrap()[0];
            assert_eq!((law.mu_k, law.mu_s, law.mu_v), (mu_k, mu_s, mu_v));
            assert_eq!(law.normal, m * 9.81, "the normal load follows the mass");
            assert_eq!(runtime.values["body.mass"], m);
            assert_eq!(
                draw.knot_t,
                (0..=10).map(|i| i as f64 * 0.5).collect::<Vec<_>>()
            );
            for forces in &draw.knots {
                assert!(forces.iter().all(|f| (-0.6..0.6).contains(f)));
            }
            let Input::Forces(knots) = dataset.run(&draw).input else {
                panic!("open loop")
            };
            assert_eq!(knots[0].0, "right");
            assert_eq!(knots[1].1[3], (1.5, draw.knots[1][3]));
            mass.push(m);
        }
    })
    .unwrap();
    let mean = mass.iter().sum::<f64>() / mass.len() as f64;
    let sd = (mass.iter().map(|m| (m - mean).powi(2)).sum::<f64>() / mass.len() as f64).sqrt();
    assert!(
        (mean - 0.5).abs() < 0.01 && (sd - 0.05).abs() < 0.01,
        "mean {mean}, sd {sd}"
    );
}

#[test]
fn distributions_draw_inside_their_support() {
    let mut rng = generator(1, 2);
    let uniform = Distribution::Uniform(-2.0, 3.0);
    let choice = Distribution::Choice(vec![1.0, 2.0, 4.0]);
    let mut seen = [0usize; 3];
    for _ in 0..3000 {
        let u = uniform.draw(&mut rng);
        assert!((-2.0..3.0).contains(&u));
        let c = choice.draw(&mut rng);
        seen[[1.0, 2.0, 4.0].iter().position(|x| *x == c).unwrap()] += 1;
    }
    assert!(seen.iter().all(|n| (850..1150).contains(n)), "{seen:?}");
    assert_eq!(Distribution::Fixed(0.25).draw(&mut rng), 0.25);
}
