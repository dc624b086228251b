//! Static normal loads from the centre of mass (`body { com }` without a
//! `normal`, conventions.md "Static loads"), against the lever rule and the
//! plane load distribution of a body on equal springs, written by hand.

use model_dsl::dynamics::wheel_loads;
use model_dsl::{parse_str, Error, Model};
use std::collections::BTreeMap;

const G: f64 = 9.81;

fn model(source: &str) -> Model {
    parse_str(source).unwrap_or_else(|e| panic!("{e}\n{source}"))
}

/// A robot of ball casters at `positions` (the loads need no constraint
/// rows), mass 2 kg, centre of mass `com`.
fn robot(positions: &[(f64, f64)], com: (f64, f64)) -> String {
    let wheels: String = positions
        .iter()
        .enumerate()
        .map(|(i, (x, y))| format!("w{i}: spherical {{ x = {x}, y = {y}, radius = 0.03 }},"))
        .collect();
    format!(
        "robot R {{
    params {{ g = 9.81 }}
    wheels {{ {wheels} }}
    body {{ mass = 2, inertia = 0.1, com = [{}, {}] }}
    friction {{ mu_k = 0.1, mu_s = 0.2, mu_v = 0, c_s = 10 }}
}}",
        com.0, com.1
    )
}

/// The static loads, in wheel order.
fn loads(source: &str) -> Vec<f64> {
    let m = model(source);
    let values = m.values(&BTreeMap::new()).unwrap();
    wheel_loads(&m)
        .unwrap()
        .unwrap()
        .iter()
        .map(|e| e.eval_map(&values).unwrap())
        .collect()
}

/// A tricycle (rear axle of track `2 b` at `x = 0`, front wheel at `L`):
/// the front wheel carries `m g c_x / L` (the lever rule along the robot),
/// the rear ones the rest, split by the lever rule across the axle:
/// `N_left - N_right = m g c_y / b`.
#[test]
fn a_tricycle_follows_the_lever_rule() {
    let (b, l, m) = (0.1, 0.3, 2.0);
    for (cx, cy) in [(0.1, 0.0), (0.12, 0.02), (0.2, -0.03)] {
        let got = loads(&robot(&[(0.0, -b), (0.0, b), (l, 0.0)], (cx, cy)));
        let front = m * G * cx / l;
        let rear = m * G - front;
        let (right, left) = ((rear - m * G * cy / b) / 2.0, (rear + m * G * cy / b) / 2.0);
        for (g, w) in got.iter().zip([right, left, front]) {
            assert!(
                (g - w).abs() < 1e-12,
                "{got:?} vs {:?}",
                [right, left, front]
            );
        }
    }
}

/// Four wheels at the corners `(0 or L, +-w)` on equal springs carry the
/// plane distribution `N_i = m g/4 (1 + (c_x - L/2)(x_i - L/2)/(L/2)^2 +
/// c_y y_i / w^2)`.
#[test]
fn four_wheels_on_equal_springs_carry_a_plane_distribution() {
    let (l, w, m) = (0.33, 0.12, 2.0);
    let corners = [(0.0, -w), (0.0, w), (l, -w), (l, w)];
    for (cx, cy) in [(0.165, 0.0), (0.2, 0.03), (0.1, -0.05)] {
        let got = loads(&robot(&corners, (cx, cy)));
        for ((x, y), g) in corners.iter().zip(&got) {
            let h = l / 2.0;
            let want = m * G / 4.0 * (1.0 + (cx - h) * (x - h) / (h * h) + cy * y / (w * w));
            assert!((g - want).abs() < 1e-12, "({x}, {y}): {g} vs {want}");
        }
    }
}

/// Random sets of three to six wheels: the loads add to `m g` and have no
/// moment about the centre of mass.
#[test]
fn loads_add_to_the_weight_with_no_moment_about_the_centre_of_mass() {
    let mut state = 11u64;
    let mut next = |lo: f64, hi: f64| {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((state >> 11) as f64 / (1u64 << 53) as f64)
    };
    let mut checked = 0;
    while checked < 12 {
        let n = 3 + checked % 4;
        let positions: Vec<(f64, f64)> = (0..n)
            .map(|_| {
                (
                    (next(-0.4, 0.4) * 1e4).round() / 1e4,
                    (next(-0.4, 0.4) * 1e4).round() / 1e4,
                )
            })
            .collect();
        // The centre of mass at the wheels' centroid, moved a little.
        let centroid = positions
            .iter()
            .fold((0.0, 0.0), |a, p| (a.0 + p.0, a.1 + p.1));
        let com = (
            ((centroid.0 / n as f64 + next(-0.02, 0.02)) * 1e4).round() / 1e4,
            ((centroid.1 / n as f64 + next(-0.02, 0.02)) * 1e4).round() / 1e4,
        );
        let m = model(&robot(&positions, com));
        let Ok(Some(loads)) = wheel_loads(&m) else {
            continue;
        };
        let values = m.values(&BTreeMap::new()).unwrap();
        let got: Vec<f64> = loads.iter().map(|e| e.eval_map(&values).unwrap()).collect();
        let total: f64 = got.iter().sum();
        assert!((total - 2.0 * G).abs() < 1e-12, "{total}");
        let moment = positions.iter().zip(&got).fold((0.0, 0.0), |a, (p, f)| {
            (a.0 + f * (p.0 - com.0), a.1 + f * (p.1 - com.1))
        });
        assert!(
            moment.0.abs() < 1e-12 && moment.1.abs() < 1e-12,
            "{moment:?}"
        );
        checked += 1;
    }
}

/// A centre of mass behind the rear axle of a tricycle tips it: an error
/// at the `body` block naming the centre of mass and the unloaded wheel.
#[test]
fn a_centre_of_mass_outside_the_support_is_an_error() {
    let source = robot(&[(0.0, -0.1), (0.0, 0.1), (0.3, 0.0)], (-0.05, 0.0));
    let err = Error::from(wheel_loads(&model(&source)).unwrap_err());
    let first = err.first();
    assert_eq!((first.line, first.column), (4, 5), "{}", first.message);
    assert_eq!(
        first.message,
        "the centre of mass [-1/20, 0] of model `R` is outside the support of its wheels: wheel \
         `w2` would carry -3.2700 N; move `com` between the wheels or give `normal` in `friction`"
    );
}

/// The check runs before any derivation: a runtime refuses the model too.
#[test]
fn a_runtime_refuses_a_centre_of_mass_outside_the_support() {
    let source = "robot T {
    params { g = 9.81 }
    wheels {
        right: fixed { x = 0, y = -0.1, radius = 0.03 },
        left:  fixed { x = 0, y = 0.1, radius = 0.03 },
        front: castor { x = 0.3, y = 0, d = 0.02, radius = 0.01 },
    }
    body { mass = 2, inertia = 0.1, com = [0.4, 0] }
    friction { mu_k = 0.1, mu_s = 0.2, mu_v = 0, c_s = 10 }
}";
    let err = model_dsl::runtime::Runtime::new(&model(source), &BTreeMap::new()).unwrap_err();
    assert!(
        err.message().contains("outside the support"),
        "{}",
        err.message()
    );
    assert!(err.message().contains("wheel `right`"), "{}", err.message());
}
