//! The importer against the controllers' own formulas and sums by hand:
//! the shipped URDFs of `models/urdf/` imported, derived by model-dsl and
//! evaluated, and every kind of bad input with its position.

use chassis_import::wheels::{Kind, Wheel};
use chassis_import::{import, write, ErrorKind, Import, Options, Pos, Source};
use model_dsl::builder;
use rand_chacha::ChaCha12Rng;
use rand_core::{Rng, SeedableRng};
use std::path::{Path, PathBuf};

/// The shipped robots of `models/urdf/`, each a URDF and its YAML.
const SHIPPED: [&str; 5] = ["diff_drive", "car", "skid_steer", "mecanum", "tricycle"];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn read(relative: &str) -> String {
    std::fs::read_to_string(root().join(relative)).unwrap()
}

/// `models/urdf/<stem>.urdf` with its YAML, named as the shipped files name them.
fn shipped(stem: &str) -> Import {
    let urdf = read(&format!("models/urdf/{stem}.urdf"));
    let yaml = read(&format!("models/urdf/{stem}.yaml"));
    let (urdf_file, yaml_file) = (
        format!("models/urdf/{stem}.urdf"),
        format!("models/urdf/{stem}.yaml"),
    );
    let options = Options {
        controllers: Some(Source {
            text: &yaml,
            file: &yaml_file,
        }),
        ..Options::default()
    };
    import(
        Source {
            text: &urdf,
            file: &urdf_file,
        },
        &options,
    )
    .unwrap()
}

fn derive(model: &str) -> model_dsl::Derivation {
    model_dsl::derive(&model_dsl::parse_str(model).unwrap()).unwrap()
}

/// Evaluates a derived matrix at `phi` (the imported wheels hold numbers only).
fn at(l: &model_dsl::derive::Labeled, phi: f64) -> nalgebra::DMatrix<f64> {
    l.matrix
        .eval(&|s| (s == "phi").then_some(phi))
        .unwrap_or_else(|e| panic!("{e}"))
}

fn column(l: &model_dsl::derive::Labeled, name: &str) -> usize {
    l.cols.iter().position(|c| c == name).unwrap()
}

fn row(l: &model_dsl::derive::Labeled, name: &str) -> usize {
    l.rows.iter().position(|c| c == name).unwrap()
}

fn uniform(rng: &mut ChaCha12Rng, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
}

#[test]
fn every_shipped_model_is_what_the_importer_writes_now() {
    for stem in SHIPPED {
        let path = format!("models/urdf/{stem}.chassis");
        assert_eq!(
            read(&path),
            shipped(stem).model,
            "`{path}` is stale; refresh it with `chassis import models/urdf/{stem}.urdf \
             --controllers models/urdf/{stem}.yaml --out {path}`"
        );
    }
}

/// diff_drive_controller's odometry (its `Odometry::updateFromVelocity`):
/// `v = r (w_r + w_l) / 2`, `omega = r (w_r - w_l) / wheel_separation`,
/// with diff_drive.yaml's `wheel_radius = 0.05`, `wheel_separation = 0.30`.
#[test]
fn the_diff_drive_forward_kinematics_is_diff_drive_controllers_odometry() {
    let (r, separation) = (0.05, 0.30);
    let d = derive(&shipped("diff_drive").model);
    let fk = d.forward_kinematics.as_ref().unwrap();
    let (left, right) = (
        column(fk, "theta_left_wheel_joint_dot"),
        column(fk, "theta_right_wheel_joint_dot"),
    );
    assert_eq!(
        fk.cols.len(),
        2,
        "the ball caster is passive: {:?}",
        fk.cols
    );
    let mut rng = ChaCha12Rng::seed_from_u64(25);
    for _ in 0..20 {
        let (w_l, w_r) = (
            uniform(&mut rng, -20.0, 20.0),
            uniform(&mut rng, -20.0, 20.0),
        );
        let phi = uniform(&mut rng, -3.0, 3.0);
        let m = at(fk, phi);
        let g = [0, 1, 2].map(|i| m[(i, left)] * w_l + m[(i, right)] * w_r);
        let (v, omega) = (g[0] * phi.cos() + g[1] * phi.sin(), g[2]);
        let lateral = -g[0] * phi.sin() + g[1] * phi.cos();
        assert!(
            (v - r * (w_r + w_l) / 2.0).abs() < 1e-12,
            "v {v} at {w_l}, {w_r}"
        );
        assert!(
            (omega - r * (w_r - w_l) / separation).abs() < 1e-12,
            "omega {omega} at {w_l}, {w_r}"
        );
        assert!(lateral.abs() < 1e-12);
    }
}

/// The Ackermann condition of car.yaml's `wheelbase = 0.33` and
/// `front_wheel_track = 0.28`: both front wheels' axles meet on the rear
/// axle's line, `1/tan(delta_right) - 1/tan(delta_left) = track / wheelbase`.
#[test]
fn the_cars_coordination_is_the_ackermann_condition_of_its_controller() {
    let (wheelbase, track) = (0.33, 0.28);
    let imported = shipped("car");
    let d = derive(&imported.model);
    assert_eq!(d.mobility.class, (1, 1));
    assert_eq!(d.steering_coordination.len(), 1);
    let steered: Vec<&Wheel> = imported
        .robot
        .wheels
        .iter()
        .filter(|w| matches!(w.kind, Kind::Steered { .. }))
        .collect();
    // beta of a steered wheel straight ahead is pi/2 - alpha (conventions.md).
    let beta = |w: &Wheel, delta: f64| delta + std::f64::consts::FRAC_PI_2 - w.y.atan2(w.x);
    let condition = |delta_left: f64, delta_right: f64| {
        let angle = |name: &str| {
            let (w, delta) = if name.ends_with("front_left_wheel_joint") {
                (steered[0], delta_left)
            } else {
                (steered[1], delta_right)
            };
            match name.split_once('_').map(|(p, _)| p) {
                Some("beta") => Some(beta(w, delta)),
                Some("delta") => Some(delta),
                _ => None,
            }
        };
        d.steering_coordination[0].eval(&angle).unwrap()
    };
    assert_eq!(steered[0].joint, "front_left_wheel_joint");
    let mut rng = ChaCha12Rng::seed_from_u64(1);
    for _ in 0..20 {
        // a left turn: the left wheel is the inner one
        let delta_left = uniform(&mut rng, 0.05, 0.6);
        let delta_right = (1.0 / delta_left.tan() + track / wheelbase).recip().atan();
        assert!(condition(delta_left, delta_right).abs() < 1e-12);
        assert!(condition(delta_left, delta_right * 1.01).abs() > 1e-6);
    }
}

/// mecanum_drive_controller's inverse kinematics with mecanum.yaml's
/// `wheels_radius = 0.05`, `wheels_k = 0.37`: `w_fl = (v_x - v_y - k
/// omega) / r`, `w_fr = (v_x + v_y + k omega) / r`, `w_rl = (v_x + v_y - k
/// omega) / r`, `w_rr = (v_x - v_y + k omega) / r`.
#[test]
fn the_mecanum_inverse_kinematics_is_mecanum_drive_controllers() {
    let (r, k) = (0.05, 0.37);
    let d = derive(&shipped("mecanum").model);
    assert_eq!(d.mobility.class, (3, 0));
    let ik = &d.inverse_kinematics;
    let mut rng = ChaCha12Rng::seed_from_u64(3);
    for _ in 0..20 {
        let (vx, vy, omega) = (
            uniform(&mut rng, -1.0, 1.0),
            uniform(&mut rng, -1.0, 1.0),
            uniform(&mut rng, -2.0, 2.0),
        );
        let m = at(ik, 0.0);
        let speed = |wheel: &str| {
            let i = row(ik, &format!("theta_{wheel}_wheel_joint_dot"));
            m[(i, 0)] * vx + m[(i, 1)] * vy + m[(i, 2)] * omega
        };
        let expected = [
            ("front_left", (vx - vy - k * omega) / r),
            ("front_right", (vx + vy + k * omega) / r),
            ("rear_left", (vx + vy - k * omega) / r),
            ("rear_right", (vx - vy + k * omega) / r),
        ];
        for (wheel, w) in expected {
            assert!(
                (speed(wheel) - w).abs() < 1e-12,
                "{wheel}: {} vs {w}",
                speed(wheel)
            );
        }
    }
}

/// diff_drive.urdf's inertials summed by hand: base_link 4 kg at (-0.04,
/// 0), izz 0.04; each wheel 0.3 kg at (0, +-0.15), turned by rpy -pi/2 about
/// x so its vertical inertia is its iyy, 0.0002; the caster 0.1 kg at
/// (-0.2, 0), izz 1e-5.
#[test]
fn the_body_is_the_links_inertials_summed_by_hand() {
    let b = shipped("diff_drive").robot.body.unwrap();
    let mass: f64 = 4.0 + 0.3 + 0.3 + 0.1;
    let cx = (4.0 * -0.04 + 0.1 * -0.2) / mass;
    let inertia = 0.04
        + 4.0 * (-0.04 - cx).powi(2)
        + 2.0 * (0.0002 + 0.3 * (cx.powi(2) + 0.15f64.powi(2)))
        + 1e-5
        + 0.1 * (-0.2 - cx).powi(2);
    assert!((b.mass - mass).abs() < 1e-12);
    assert!((b.com[0] - cx).abs() < 1e-12 && b.com[1].abs() < 1e-12);
    assert!(
        (b.inertia - inertia).abs() < 1e-12,
        "{} vs {inertia}",
        b.inertia
    );
    assert_eq!(b.massless, ["base_footprint", "lidar"]);
}

/// A builder-made model of what the importer found: the same wheels by
/// the builder's API, so the text's derivation is compared with one that
/// no text went into.
fn built(imported: &Import) -> model_dsl::Model {
    let mut robot = builder::Robot::new(&imported.robot.name);
    for w in &imported.robot.wheels {
        let mut b = match w.kind {
            Kind::Fixed { .. } => builder::Wheel::fixed(),
            Kind::Steered { .. } => builder::Wheel::steered(),
            Kind::Castor { .. } => builder::Wheel::castor(),
            Kind::Swedish { .. } => builder::Wheel::swedish(),
            Kind::Spherical => builder::Wheel::spherical(),
        };
        b = b
            .x(w.x)
            .y(w.y)
            .radius(w.radius.unwrap())
            .actuated(w.actuated);
        match &w.kind {
            Kind::Fixed { yaw } => b = b.yaw_expr(write::angle(*yaw).as_str()).unwrap(),
            Kind::Swedish { yaw, gamma, .. } => {
                b = b
                    .yaw_expr(write::angle(*yaw).as_str())
                    .unwrap()
                    .gamma_expr(write::angle(*gamma).as_str())
                    .unwrap()
            }
            Kind::Castor { d, .. } => b = b.d(*d),
            Kind::Steered { .. } | Kind::Spherical => {}
        }
        robot = robot.wheel(&w.name, b);
    }
    robot.build().unwrap()
}

/// Whether two derived matrices agree at random values of their symbols
/// (the simplifier's forms of one expression may differ).
fn same(
    a: &model_dsl::derive::Labeled,
    b: &model_dsl::derive::Labeled,
    coordinates: &[String],
    rng: &mut ChaCha12Rng,
) -> bool {
    let values: std::collections::BTreeMap<&str, f64> = coordinates
        .iter()
        .map(|n| (n.as_str(), uniform(rng, -1.5, 1.5)))
        .collect();
    let env = |s: &str| values.get(s).copied();
    let (x, y) = (a.matrix.eval(&env).unwrap(), b.matrix.eval(&env).unwrap());
    a.rows == b.rows && a.cols == b.cols && (x - y).amax() < 1e-12
}

#[test]
fn every_written_model_parses_back_to_the_derivation_of_what_was_found() {
    let mut rng = ChaCha12Rng::seed_from_u64(7);
    for stem in SHIPPED {
        let imported = shipped(stem);
        let text = derive(&imported.model);
        let found = model_dsl::derive(&built(&imported)).unwrap();
        assert_eq!(text.coordinates, found.coordinates, "{stem}");
        assert_eq!(text.mobility.class, found.mobility.class, "{stem}");
        assert_eq!(
            text.steering_coordination.len(),
            found.steering_coordination.len()
        );
        for _ in 0..5 {
            for (a, b) in [
                (&text.constraint_matrix, &found.constraint_matrix),
                (&text.kinematic_model, &found.kinematic_model),
                (&text.inverse_kinematics, &found.inverse_kinematics),
            ] {
                assert!(
                    same(a, b, &text.coordinates, &mut rng),
                    "{stem}: {:?}",
                    a.rows
                );
            }
        }
    }
}

#[test]
fn the_shipped_robots_are_the_kinds_their_urdfs_describe() {
    let kinds = |stem| -> Vec<(String, &'static str, bool)> {
        shipped(stem)
            .robot
            .wheels
            .iter()
            .map(|w| (w.name.clone(), write::keyword(&w.kind), w.actuated))
            .collect()
    };
    let names = |v: &[(String, &'static str, bool)]| -> Vec<(&'static str, bool)> {
        v.iter().map(|(_, k, a)| (*k, *a)).collect()
    };
    assert_eq!(
        names(&kinds("diff_drive")),
        [("fixed", true), ("fixed", true), ("spherical", false)]
    );
    assert_eq!(
        names(&kinds("car")),
        [
            ("fixed", true),
            ("fixed", true),
            ("steered", false),
            ("steered", false)
        ]
    );
    assert_eq!(
        names(&kinds("tricycle")),
        [("steered", true), ("fixed", false), ("fixed", false)]
    );
    assert_eq!(names(&kinds("mecanum")), [("swedish", true); 4]);
    assert_eq!(names(&kinds("skid_steer")), [("fixed", true); 4]);
}

/// A joint turning about -y rolls the robot backwards when it turns
/// positively: its wheel gets `yaw = pi`, so that driving forward turns
/// `theta_<wheel>` negatively, as an encoder on that joint reads.
#[test]
fn a_wheel_turns_as_its_joint_does() {
    let urdf = read("models/urdf/diff_drive.urdf").replace(
        "<origin xyz=\"0 -0.15 0\" rpy=\"-1.5707963267948966 0 0\"/>\n    <axis xyz=\"0 0 1\"/>",
        "<origin xyz=\"0 -0.15 0\" rpy=\"-1.5707963267948966 0 0\"/>\n    <axis xyz=\"0 0 -1\"/>",
    );
    let imported = import(
        Source {
            text: &urdf,
            file: "flipped.urdf",
        },
        &Options::default(),
    )
    .unwrap();
    assert!(imported
        .model
        .contains("right_wheel_joint: fixed { x = 0, y = -0.15, yaw = pi, radius = 0.05 }"));
    let d = derive(&imported.model);
    let ik = at(&d.inverse_kinematics, 0.0);
    let right = row(&d.inverse_kinematics, "theta_right_wheel_joint_dot");
    let left = row(&d.inverse_kinematics, "theta_left_wheel_joint_dot");
    // forward at 1 m/s: the joints turn at -1/r and +1/r
    assert!((ik[(right, 0)] + 20.0).abs() < 1e-12 && (ik[(left, 0)] - 20.0).abs() < 1e-12);
}

/// A swivel castor: a vertical `continuous` joint at (-0.2, 0) whose wheel
/// hangs 0.03 m behind its axis (behind for the wheel's rolling direction
/// at the joints' zero, +x): `castor { x = -0.2, y = 0, d = 0.03 }`, passive.
#[test]
fn a_wheel_hung_off_a_vertical_axis_is_a_castor_with_its_trailing_offset() {
    let caster = "<link name=\"fork\"/>\n  <link name=\"castor_wheel\"><collision><geometry>\
                  <cylinder radius=\"0.02\" length=\"0.01\"/></geometry></collision></link>\n  \
                  <joint name=\"swivel\" type=\"continuous\"><parent link=\"base_link\"/>\
                  <child link=\"fork\"/><origin xyz=\"-0.2 0 0\"/><axis xyz=\"0 0 1\"/></joint>\n  \
                  <joint name=\"castor_wheel_joint\" type=\"continuous\"><parent link=\"fork\"/>\
                  <child link=\"castor_wheel\"/><origin xyz=\"-0.03 0 -0.03\"/><axis xyz=\"0 1 0\"/></joint>\n";
    let urdf = read("models/urdf/diff_drive.urdf")
        .replace("  <ros2_control", &format!("  {caster}  <ros2_control"));
    let imported = import(
        Source {
            text: &urdf,
            file: "castor.urdf",
        },
        &Options::default(),
    )
    .unwrap();
    assert!(
        imported
            .model
            .contains("castor_wheel_joint: castor { x = -0.2, y = 0, d = 0.03, radius = 0.02 },"),
        "{}",
        imported.model
    );
    let d = derive(&imported.model);
    assert_eq!(d.mobility.class, (2, 0));
    assert!(d
        .coordinates
        .contains(&"beta_castor_wheel_joint".to_string()));
}

/// `--base` below the root: only what hangs below it counts as wheels
/// (the wheel asked for as the base is none of its own), and positions are
/// measured from it.
#[test]
fn a_base_link_asked_for_places_the_wheels_from_it() {
    let urdf = read("models/urdf/car.urdf");
    let options = Options {
        base: Some("front_left_hub"),
        ..Options::default()
    };
    let imported = import(
        Source {
            text: &urdf,
            file: "car.urdf",
        },
        &options,
    )
    .unwrap();
    let wheels: Vec<(&str, f64, f64)> = imported
        .robot
        .wheels
        .iter()
        .map(|w| (w.joint.as_str(), w.x, w.y))
        .collect();
    assert_eq!(wheels, [("front_left_wheel_joint", 0.0, 0.0)]);
    let e = import(
        Source {
            text: &urdf,
            file: "car.urdf",
        },
        &Options {
            base: Some("front_left_wheel"),
            ..Options::default()
        },
    )
    .unwrap_err();
    assert!(
        matches!(&*e.kind, ErrorKind::NoWheel { base } if base == "front_left_wheel"),
        "{e}"
    );
}

fn diff_drive_with_yaml(yaml: &str) -> Import {
    let urdf = read("models/urdf/diff_drive.urdf");
    let options = Options {
        controllers: Some(Source {
            text: yaml,
            file: "c.yaml",
        }),
        ..Options::default()
    };
    import(
        Source {
            text: &urdf,
            file: "d.urdf",
        },
        &options,
    )
    .unwrap()
}

#[test]
fn a_controllers_geometry_beyond_1_mm_or_1_percent_is_warned_and_used() {
    let yaml = |separation: f64, radius: f64| {
        format!(
            "dd:\n  ros__parameters:\n    left_wheel_names: [left_wheel_joint]\n    \
             right_wheel_names: [right_wheel_joint]\n    wheel_separation: {separation}\n    \
             wheel_radius: {radius}\n"
        )
    };
    let far = diff_drive_with_yaml(&yaml(0.32, 0.0502));
    let warnings = far.warnings.join("\n");
    assert!(
        warnings.contains("`dd.wheel_separation` is 0.32 m but the URDF's wheel separation")
            && warnings.contains("is 0.3 m; the model uses 0.32 m, the controller's"),
        "{warnings}"
    );
    // 0.2 mm on a 50 mm radius is 0.4 %: below both bounds, no warning
    assert!(!warnings.contains("wheel_radius"), "{warnings}");
    assert!(far
        .model
        .contains("left_wheel_joint: fixed { x = 0, y = 0.16, yaw = 0, radius = 0.0502 }"));
    // 0.6 mm on a 50 mm radius is 1.2 %
    let radius = diff_drive_with_yaml(&yaml(0.3, 0.0506)).warnings.join("\n");
    assert!(
        radius
            .contains("`dd.wheel_radius` is 0.0506 m but the URDF's radius of `left_wheel_joint`"),
        "{radius}"
    );
    let near = diff_drive_with_yaml(&yaml(0.3005, 0.05));
    assert!(
        !near.warnings.iter().any(|w| w.contains("wheel_separation")),
        "{:?}",
        near.warnings
    );
}

#[test]
fn without_controllers_or_ros2_control_every_rolling_joint_drives() {
    let urdf = read("models/urdf/car.urdf");
    let urdf = &urdf[..urdf.find("<ros2_control").unwrap()];
    let imported = import(
        Source {
            text: &format!("{urdf}</robot>"),
            file: "car.urdf",
        },
        &Options::default(),
    )
    .unwrap();
    assert!(imported.robot.wheels.iter().all(|w| w.actuated));
}

#[test]
fn a_swedish_wheel_asked_for_takes_its_roller_angle() {
    let urdf = read("models/urdf/mecanum.urdf");
    let gamma = std::f64::consts::FRAC_PI_4;
    let options = Options {
        swedish: vec![("front_left_wheel_joint".into(), -gamma)],
        ..Options::default()
    };
    let imported = import(
        Source {
            text: &urdf,
            file: "m.urdf",
        },
        &options,
    )
    .unwrap();
    assert!(imported.model.contains(
        "front_left_wheel_joint: swedish { x = 0.2, y = 0.17, yaw = 0, gamma = -pi/4, radius = 0.05 }"
    ));
    let options = Options {
        swedish: vec![("front_left".into(), gamma)],
        ..Options::default()
    };
    let e = import(
        Source {
            text: &urdf,
            file: "m.urdf",
        },
        &options,
    )
    .unwrap_err();
    assert!(e.to_string().starts_with(
        "m.urdf: no wheel `front_left` to make Swedish; wheels: `front_left_wheel_joint`"
    ));
}

/// The error of importing `urdf` (and `yaml`).
fn error(urdf: &str, yaml: Option<&str>) -> chassis_import::Error {
    let options = Options {
        controllers: yaml.map(|text| Source {
            text,
            file: "bad.yaml",
        }),
        ..Options::default()
    };
    import(
        Source {
            text: urdf,
            file: "bad.urdf",
        },
        &options,
    )
    .unwrap_err()
}

#[test]
fn xml_that_is_not_well_formed_is_an_error_at_its_line_and_column() {
    let e = error("<robot name=\"r\">\n  <link name=\"a\">\n</robot>\n", None);
    assert!(matches!(*e.kind, ErrorKind::Xml(_)), "{e}");
    // the parser finds the mistake at the end tag that does not match
    assert_eq!(e.at, Some(Pos { line: 3, col: 1 }), "{e}");
    assert!(
        e.to_string()
            .starts_with("bad.urdf:3:1: not well-formed XML: expected 'link' tag, not 'robot'"),
        "{e}"
    );
}

#[test]
fn an_unexpanded_xacro_file_says_to_run_xacro() {
    let declared = "<robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\n  \
                    <xacro:property name=\"r\" value=\"0.05\"/>\n</robot>\n";
    let e = error(declared, None);
    assert_eq!(*e.kind, ErrorKind::Xacro);
    assert_eq!(e.at, Some(Pos { line: 2, col: 3 }));
    assert!(e
        .to_string()
        .contains("expand it first: `xacro FILE.urdf.xacro > FILE.urdf`"));
    let undeclared = "<robot name=\"r\">\n  <xacro:macro name=\"w\"/>\n</robot>\n";
    assert_eq!(*error(undeclared, None).kind, ErrorKind::Xacro);
    let expression = "<robot name=\"r\">\n  <link name=\"${prefix}base\"/>\n</robot>\n";
    assert_eq!(*error(expression, None).kind, ErrorKind::Xacro);
}

#[test]
fn a_urdf_without_a_wheel_below_the_base_is_an_error() {
    let urdf = "<robot name=\"r\">\n  <link name=\"base_link\"/>\n  <link name=\"arm\"/>\n  \
                <joint name=\"j\" type=\"revolute\"><parent link=\"base_link\"/><child link=\"arm\"/>\
                <axis xyz=\"0 0 1\"/></joint>\n</robot>\n";
    let e = error(urdf, None);
    assert_eq!(
        e.to_string(),
        "bad.urdf:2:3: no wheel below `base_link`: no `continuous` or `revolute` joint with a \
         horizontal axis, and no sphere"
    );
}

#[test]
fn a_wheel_with_no_radius_anywhere_is_an_error_at_its_joint() {
    let urdf = read("models/urdf/diff_drive.urdf").replacen(
        "<cylinder radius=\"0.05\" length=\"0.03\"/>",
        "<box size=\"0.1 0.1 0.03\"/>",
        1,
    );
    let e = error(&urdf, None);
    assert!(
        matches!(&*e.kind, ErrorKind::NoRadius { joint, link } if joint == "left_wheel_joint" && link == "left_wheel"),
        "{e}"
    );
    let line = urdf
        .lines()
        .position(|l| l.contains("<joint name=\"left_wheel_joint\""))
        .unwrap() as u32
        + 1;
    assert_eq!(e.at, Some(Pos { line, col: 3 }));
    // the controller's radius is enough
    let yaml = "dd:\n  ros__parameters:\n    left_wheel_names: [left_wheel_joint]\n    \
                right_wheel_names: [right_wheel_joint]\n    wheel_radius: 0.05\n";
    assert!(import(
        Source {
            text: &urdf,
            file: "d.urdf"
        },
        &Options {
            controllers: Some(Source {
                text: yaml,
                file: "c.yaml"
            }),
            ..Options::default()
        }
    )
    .is_ok());
}

#[test]
fn a_joint_loop_and_a_missing_parent_link_are_errors_naming_the_joints() {
    let links = "<link name=\"base_link\"/><link name=\"a\"/><link name=\"b\"/>";
    let joint = |name: &str, parent: &str, child: &str| {
        format!(
            "<joint name=\"{name}\" type=\"fixed\"><parent link=\"{parent}\"/><child link=\"{child}\"/></joint>"
        )
    };
    let looped = format!(
        "<robot name=\"r\">{links}\n{}\n{}\n</robot>",
        joint("ab", "a", "b"),
        joint("ba", "b", "a")
    );
    let e = error(&looped, None);
    assert!(
        matches!(&*e.kind, ErrorKind::Loop { joints, .. } if joints.len() == 2),
        "{e}"
    );
    assert!(e.to_string().contains("a URDF is a tree"), "{e}");
    let two_parents = format!(
        "<robot name=\"r\">{links}\n{}\n{}\n</robot>",
        joint("one", "base_link", "a"),
        joint("two", "b", "a")
    );
    let e = error(&two_parents, None);
    assert_eq!(
        e.to_string(),
        "bad.urdf:3:1: the joints `one`, `two` close a loop at link `a`; a URDF is a tree"
    );
    let missing = format!(
        "<robot name=\"r\">{links}\n{}\n</robot>",
        joint("j", "chassis", "a")
    );
    assert_eq!(
        error(&missing, None).to_string(),
        "bad.urdf:2:1: joint `j` names parent link `chassis`, which the URDF does not define"
    );
}

#[test]
fn a_yaml_naming_a_joint_the_urdf_lacks_is_an_error() {
    let urdf = read("models/urdf/diff_drive.urdf");
    let yaml =
        "diff_drive_controller:\n  ros__parameters:\n    left_wheel_names: [left_wheel]\n    \
                right_wheel_names: [right_wheel_joint]\n";
    let e = error(&urdf, Some(yaml));
    assert!(
        e.to_string().starts_with(
            "bad.yaml: `diff_drive_controller.left_wheel_names` names joint `left_wheel`, which \
             the URDF does not have; its joints: `base_joint`, `left_wheel_joint`"
        ),
        "{e}"
    );
    let e = error(&urdf, Some("a: [b\n"));
    assert!(matches!(*e.kind, ErrorKind::Yaml(_)), "{e}");
    assert!(e.at.is_some(), "{e}");
}
