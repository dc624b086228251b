//! The spec's reading: defaults as `chassis simulate`, spec order, nested
//! blocks, and every mistake of a spec at its line and column in one error.

use dataset::distribution::Distribution;
use dataset::spec::{InputSpec, IntegratorSpec, Spec};

#[test]
fn defaults_are_chassis_simulates_and_entries_keep_their_order() {
    let spec = Spec::parse(
        "model = \"m.chassis\"\ntrajectories = 5\n[params]\nz = 1\na = { normal = [0, 1] }\nfriction = { mu_k = { uniform = [0.1, 0.2] }, mu_s = 0.3 }\n",
        "s.toml",
    )
    .unwrap();
    assert_eq!(
        (spec.seed, spec.duration, spec.dt, spec.part_size),
        (0, 5.0, 1e-3, 100)
    );
    assert_eq!(
        spec.integrator,
        IntegratorSpec::Dopri {
            rtol: 1e-9,
            atol: 1e-12
        }
    );
    let names: Vec<&str> = spec.params.iter().map(|e| e.name.as_str()).collect();
    assert_eq!(names, ["z", "a", "friction.mu_k", "friction.mu_s"]);
    assert_eq!(spec.params[2].distribution, Distribution::Uniform(0.1, 0.2));
    assert_eq!((spec.params[1].at.line, spec.params[1].at.column), (5, 1));
    assert_eq!(spec.parts(), 1);
    assert_eq!(spec.part_range(0), 0..5);
}

#[test]
fn knots_cover_the_run() {
    let forces = InputSpec::Forces {
        knot_interval: 0.4,
        range: (-1.0, 1.0),
    };
    assert_eq!(forces.knot_times(1.0), [0.0, 0.4, 0.8, 1.2000000000000002]);
    let setpoints = InputSpec::Setpoints {
        knot_interval: 0.5,
        setpoint: Vec::new(),
    };
    assert_eq!(setpoints.knot_times(1.0), [0.0, 0.5]);
    assert_eq!(setpoints.knot_times(0.0), [0.0]);
}

#[test]
fn every_mistake_is_reported_at_once() {
    let text = "model = 3\ntrajectories = -1\ndt = 0\nintegrator = \"euler\"\n[params]\nm = { uniform = [2, 1] }\nb = { normal = [1, 0] }\nc = { choice = [] }\nd = { gauss = [1, 2] }\ne = \"x\"\n";
    let err = Spec::parse(text, "s.toml").unwrap_err().to_string();
    for expected in [
        "s.toml:1:9: error: `3` is not a string in quotes",
        "s.toml:2:16: error: `-1` is not a whole number >= 1",
        "s.toml:3:6: error: `0` is not a number of seconds > 0",
        "s.toml:4:14: error: unknown integrator `\"euler\"`",
        "s.toml:6:17: error: `{ uniform = [2, 1] }` is an inverted range",
        "s.toml:7:16: error: `{ normal = [1, 0] }`: the standard deviation must be > 0",
        "s.toml:8:16: error: `{ choice = [] }` has nothing to choose from",
        "s.toml:9:7: error: unknown distribution `gauss`",
        "s.toml:10:5: error: `\"x\"` is not a number or a distribution",
    ] {
        assert!(err.contains(expected), "{err}\nlacks {expected}");
    }
    assert_eq!(err.lines().count(), 9, "{err}");
}
