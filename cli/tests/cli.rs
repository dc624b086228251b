//! The `chassis` binary against its contract (`../shared/spec/cli.md`):
//! names, fields, columns, exit codes, and nothing on stdout on an error.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn chassis(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_chassis"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("the chassis binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A scratch directory of this test's own.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("chassis-cli-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Fails with non-zero exit, an empty stdout, and `expected` in stderr.
fn assert_error(o: &Output, expected: &str) {
    assert!(!o.status.success(), "exit status {:?}", o.status);
    assert_eq!(
        stdout(o),
        "",
        "nothing may be printed to stdout on an error"
    );
    assert!(
        stderr(o).contains(expected),
        "stderr {:?} lacks {expected:?}",
        stderr(o)
    );
}

fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "{}", stderr(o));
    serde_json::from_slice(&o.stdout).expect("stdout is one JSON object")
}

#[test]
fn derive_json_has_the_contract_fields_for_the_castor_robot() {
    let v = json(&chassis(&[
        "derive",
        "models/paper_diff_drive_castor.chassis",
        "--json",
        "--at",
        "phi=0.3",
    ]));
    assert_eq!(v["robot"], "DiffDriveWithCastor");
    assert_eq!(
        v["coordinates"],
        serde_json::json!([
            "x",
            "y",
            "phi",
            "theta_right",
            "theta_left",
            "theta_rear",
            "beta_rear"
        ])
    );
    assert_eq!(v["at"]["phi"], 0.3);
    assert_eq!(v["at"]["r"], 0.02);
    assert_eq!(v["at"]["beta_rear"], 0.0);
    assert_eq!(v["mobility"]["degree_of_mobility"], 2);
    assert_eq!(v["mobility"]["degree_of_steerability"], 0);
    assert_eq!(v["mobility"]["degree_of_maneuverability"], 2);
    assert_eq!(v["mobility"]["class"], "(2,0)");
    assert_eq!(v["constraint_matrix"]["rows"][0], "right.rolling");
    assert_eq!(v["constraint_matrix"]["rows"][1], "right.sliding");
    // The right wheel's sliding row, eq. (6): -sin(phi) x_dot + cos(phi) y_dot.
    assert_eq!(v["constraint_matrix"]["symbolic"][1][0], "-sin(phi)");
    let n = v["constraint_matrix"]["numeric"][1][0].as_f64().unwrap();
    assert!((n + 0.3f64.sin()).abs() < 1e-15);
    assert_eq!(
        v["kinematic_model"]["inputs"],
        serde_json::json!(["theta_right_dot", "theta_left_dot"])
    );
    assert_eq!(v["kinematic_model"]["symbolic"][0][0], "r*cos(phi)/2");
    let k = v["kinematic_model"]["numeric"][0][0].as_f64().unwrap();
    assert!((k - 0.02 * 0.3f64.cos() / 2.0).abs() < 1e-15);
    assert_eq!(
        v["forward_kinematics"]["outputs"],
        serde_json::json!(["x_dot", "y_dot", "phi_dot"])
    );
    assert_eq!(
        v["inverse_kinematics"]["outputs"],
        serde_json::json!([
            "theta_right_dot",
            "theta_left_dot",
            "theta_rear_dot",
            "beta_rear_dot"
        ])
    );
    assert!(v.get("steering_coordination").is_none());
}

#[test]
fn symbolic_entries_read_back_to_their_numeric_values() {
    for model in [
        "models/omni3.chassis",
        "models/mecanum4.chassis",
        "models/tricycle.chassis",
    ] {
        let v = json(&chassis(&["derive", model, "--json", "--at", "phi=0.7"]));
        let at = v["at"].as_object().unwrap().clone();
        for key in ["constraint_matrix", "kinematic_model", "inverse_kinematics"] {
            let sym = v[key]["symbolic"].as_array().unwrap();
            let num = v[key]["numeric"].as_array().unwrap();
            for (srow, nrow) in sym.iter().zip(num) {
                for (s, n) in srow
                    .as_array()
                    .unwrap()
                    .iter()
                    .zip(nrow.as_array().unwrap())
                {
                    let e = model_dsl::parse_expr(s.as_str().unwrap()).unwrap();
                    let value = e
                        .eval(&|name| at.get(name).and_then(|x| x.as_f64()))
                        .unwrap();
                    let n = n.as_f64().unwrap();
                    assert!(
                        (value - n).abs() < 1e-12 * (1.0 + n.abs()),
                        "{model} {key}: {s}"
                    );
                }
            }
        }
    }
}

#[test]
fn a_car_derives_its_ackermann_coordination_and_warns_off_it() {
    let o = chassis(&[
        "derive",
        "models/car.chassis",
        "--json",
        "--at",
        "beta_front_left=0.3",
    ]);
    let v = json(&o);
    assert_eq!(v["mobility"]["class"], "(1,1)");
    assert_eq!(v["steering_coordination"].as_array().unwrap().len(), 1);
    assert!(v.get("forward_kinematics").is_none());
    // One front wheel turned, the other not: no common centre of rotation.
    assert!(stderr(&o).contains("warning: the steering angles violate the coordination"));
}

/// Regression: the simplifier rationalised the coordinated front wheel's
/// rate `-(dg/dbeta_R) / (dg/dbeta_L)` by the conjugate of its denominator,
/// which vanishes straight ahead, so the rate was 0/0 there: `derive --at`
/// printed 0 for it and every car simulation failed at its first step.
/// Straight ahead the left wheel turns as fast as the right one (rate 1).
#[test]
fn a_car_steers_and_simulates_straight_ahead() {
    let straight = "beta_front_right=2.0943951023931953";
    let at = format!("{straight},beta_front_left=1.0471975511965976");
    let v = json(&chassis(&[
        "derive",
        "models/car.chassis",
        "--json",
        "--at",
        &at,
    ]));
    let rows = v["kinematic_model"]["numeric"].as_array().unwrap();
    let left = rows.last().unwrap();
    assert!((left[1].as_f64().unwrap() - 1.0).abs() < 1e-12, "{left}");

    let dir = scratch("car-straight");
    let out = dir.join("car.csv");
    let o = chassis(&[
        "simulate",
        "models/car.chassis",
        "--setpoint",
        "v=0.5",
        "--initial",
        straight,
        "--duration",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (header, rows) = csv(&out);
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let end = rows.last().unwrap();
    assert!((end[col("beta_front_left")] - std::f64::consts::FRAC_PI_3).abs() < 1e-12);
    assert!(end[col("y")].abs() < 1e-12 && end[col("phi")].abs() < 1e-12);
    // The loop's double pole at -10 1/s has the speed within 1 mm/s after 1 s.
    assert!((end[col("v")] - 0.5).abs() < 1e-3, "v = {}", end[col("v")]);
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn a_skid_steer_base_derives_outside_campions_classes() {
    let v = json(&chassis(&[
        "derive",
        "models/skid_steer4.chassis",
        "--json",
    ]));
    assert_eq!(v["mobility"]["class"], "(1,0)");
    assert_eq!(v["mobility"]["campion"], false);
    assert!(v["mobility"]["note"]
        .as_str()
        .unwrap()
        .contains("front_left"));
}

#[test]
fn derive_errors_have_positions_and_print_nothing() {
    let dir = scratch("derive");
    let bad = dir.join("bad.chassis");
    std::fs::write(
        &bad,
        "robot Bad {\n    wheels {\n        a: fixed { alpha = 0, beta = 0, l = 1, radus = 1 },\n    }\n}\n",
    )
    .unwrap();
    let o = chassis(&["derive", bad.to_str().unwrap()]);
    assert_error(&o, "bad.chassis:3:48: error: unknown key `radus`");
    let locked = dir.join("locked.chassis");
    std::fs::write(
        &locked,
        "robot Locked {\n    wheels {\n        a: fixed { alpha = 0, beta = 0, l = 1, radius = 1 },\n        \
         b: fixed { alpha = pi/2, beta = 0, l = 1, radius = 1 },\n        \
         c: fixed { alpha = pi, beta = pi/4, l = 1, radius = 1 },\n    }\n}\n",
    )
    .unwrap();
    let o = chassis(&["derive", locked.to_str().unwrap()]);
    assert_error(
        &o,
        "locked.chassis:3:9: error: robot `Locked` has no admissible motion",
    );
    assert_error(
        &chassis(&["derive", "models/paper_diff_drive.chassis", "--at", "rr=1"]),
        "`rr` is not a parameter",
    );
    assert_error(
        &chassis(&["derive", "models/nowhere.chassis"]),
        "cannot read",
    );
}

fn csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

#[test]
fn simulate_writes_the_contract_columns_and_exact_zeros_under_stiction() {
    let dir = scratch("simulate");
    let out = dir.join("held.csv");
    // 0.2 N per wheel is below breakaway, F_s = mu_s m g = 0.05 * 0.5 * 9.81 = 0.245 N.
    let o = chassis(&[
        "simulate",
        "models/paper_diff_drive.chassis",
        "--duration",
        "0.5",
        "--force",
        "right=0:0.2",
        "--force",
        "left=0:0.2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (header, rows) = csv(&out);
    for column in [
        "t",
        "x",
        "y",
        "phi",
        "v",
        "omega",
        "v_right",
        "F_right",
        "Ffr_right",
        "stuck_right",
        "v_left",
        "F_left",
        "Ffr_left",
        "stuck_left",
    ] {
        assert!(header.iter().any(|h| h == column), "no column {column}");
    }
    assert_eq!(rows.len(), 501);
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    for r in &rows {
        assert_eq!((r[col("x")], r[col("y")], r[col("phi")]), (0.0, 0.0, 0.0));
        assert_eq!(r[col("stuck_right")], 1.0);
        assert_eq!(r[col("F_right")] - r[col("Ffr_right")], 0.0);
    }
}

#[test]
fn simulate_rejects_bad_input_with_a_message_and_no_file() {
    let dir = scratch("simulate-errors");
    let out = dir.join("never.csv");
    let o = out.to_str().unwrap();
    let paper = "models/paper_diff_drive.chassis";
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["--force", "middle=0:1"], "no actuated wheel `middle`"),
        (vec!["--duration", "-1"], "the duration must be"),
        (vec!["--dt", "-0.1"], "the sample interval must be"),
        (
            vec!["--force", "right=0:1", "--setpoint", "v=0.5,omega=0.5"],
            "`--force` and `--setpoint` exclude each other",
        ),
        (
            vec!["--setpoint", "speed=1"],
            "`speed` is not a mobility velocity",
        ),
        (
            vec!["--setpoint", "v=20,omega=0"],
            "the setpoint cannot be held",
        ),
        (vec!["--force", "right=1:0,0:1"], "knot times must increase"),
    ];
    for (extra, expected) in cases {
        let mut args = vec!["simulate", paper, "--out", o];
        args.extend(extra);
        assert_error(&chassis(&args), expected);
        assert!(!out.exists(), "nothing half-written");
    }
    assert_error(
        &chassis(&["simulate", "models/two_steered.chassis", "--out", o]),
        "model `TwoSteered` has no `body` block",
    );
    assert_error(
        &chassis(&["simulate", "models/unicycle.chassis", "--out", o]),
        "has no `body` block",
    );
}

/// The car's straight-ahead `beta_front_right` (`pi/2 - alpha`, `alpha = -pi/6`).
const CAR_STRAIGHT: &str = "2.0943951023931953";

#[test]
fn simulate_rejects_bad_steering_with_a_message_and_no_file() {
    let dir = scratch("steer-errors");
    let out = dir.join("never.csv");
    let o = out.to_str().unwrap();
    let straight = format!("beta_front_right={CAR_STRAIGHT}");
    let held = format!("front_right=0:{CAR_STRAIGHT},0.5:{CAR_STRAIGHT}");
    // beta_front_right = pi puts the front right wheel across the car: its
    // forward speed no longer moves it, `x_dot_L = -4 w sin(beta) eta_1 = 0`;
    // the ramp from 2 pi/3 at 0.5 s to 3.6 at 1.5 s passes pi at
    // 0.5 + (pi - 2 pi/3) / (3.6 - 2 pi/3) = 1.1955 s.
    let singular = format!("front_right=0:{CAR_STRAIGHT},0.5:{CAR_STRAIGHT},1.5:3.6");
    let cases: Vec<(&str, Vec<&str>, &str)> = vec![
        (
            "models/paper_diff_drive.chassis",
            vec!["--steer", "right=0:0.1"],
            "`right` is not a steered wheel of `PaperDiffDrive`; its independent steered wheels: none",
        ),
        (
            "models/car.chassis",
            vec!["--steer", "rear_left=0:0.1"],
            "`rear_left` is not a steered wheel of `Car`; its independent steered wheels: `front_right`",
        ),
        (
            "models/car.chassis",
            vec!["--steer", "front_left=0:1.0"],
            "wheel `front_left` is coordinated: it follows `front_right`",
        ),
        (
            "models/car.chassis",
            vec!["--steer", "front_right=1:2.0,0.5:2.1"],
            "knot times must increase (0.5 after 1)",
        ),
        (
            "models/car.chassis",
            vec!["--steer", "front_right=0:2.0,0.5"],
            "knot `0.5` is not `T:ANGLE`",
        ),
        (
            "models/car.chassis",
            vec!["--setpoint", "v=0.5", "--initial", &straight, "--steer", &singular],
            "steered wheel `front_right` reaches beta = 3.14159265358979",
        ),
        (
            "models/car.chassis",
            vec!["--setpoint", "omega=0.5", "--initial", &straight, "--steer", &held],
            "`omega` is not a mobility velocity of this robot; expected one of `eta_1`",
        ),
        (
            "models/tricycle.chassis",
            vec!["--setpoint", "v=0.5,omega=1"],
            "`omega` is not a mobility velocity of this robot",
        ),
    ];
    for (model, extra, expected) in cases {
        let mut args = vec!["simulate", model, "--out", o];
        args.extend(extra);
        assert_error(&chassis(&args), expected);
        assert!(!out.exists(), "nothing half-written");
    }
    let o = chassis(&[
        "simulate",
        "models/car.chassis",
        "--setpoint",
        "v=0.5",
        "--initial",
        &straight,
        "--steer",
        &singular,
        "--out",
        o,
    ]);
    assert!(
        stderr(&o).contains("at t = 1.1955327741435"),
        "{}",
        stderr(&o)
    );
}

/// The car steered in at its cruising speed: the CSV carries both front
/// wheels' angles, the steered one through its knots and the coordinated
/// one on the Ackermann condition, and `v` is the forward speed.
#[test]
fn simulate_steers_the_car_and_writes_its_angles() {
    let dir = scratch("steer");
    let out = dir.join("car.csv");
    let o = chassis(&[
        "simulate",
        "models/car.chassis",
        "--setpoint",
        "v=0.5",
        "--initial",
        &format!("v=0.5,beta_front_right={CAR_STRAIGHT}"),
        "--steer",
        &format!("front_right=0:{CAR_STRAIGHT},1:{CAR_STRAIGHT},2:2.4"),
        "--duration",
        "3",
        "--dt",
        "0.01",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (header, rows) = csv(&out);
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (first, last) = (&rows[0], rows.last().unwrap());
    assert_eq!(first[col("v")], 0.5);
    assert_eq!(
        first[col("beta_front_right")],
        CAR_STRAIGHT.parse::<f64>().unwrap()
    );
    // Straight ahead the left wheel is parallel to the right one: pi/3 (its alpha is +pi/6).
    assert!((first[col("beta_front_left")] - std::f64::consts::FRAC_PI_3).abs() < 1e-12);
    assert!((last[col("beta_front_right")] - 2.4).abs() < 1e-12);
    // Turned left (beta_front_right above straight ahead), the car yaws left
    // and the coordinated inner wheel turns further than the outer one.
    assert!(last[col("omega")] > 0.0);
    let turn = |c: &str, straight: f64| last[col(c)] - straight;
    assert!(
        turn("beta_front_left", std::f64::consts::FRAC_PI_3)
            > turn("beta_front_right", CAR_STRAIGHT.parse().unwrap())
    );
}

/// The car's CSV after `chassis simulate models/car.chassis ARGS`, from a
/// scratch directory of its own.
fn car_run(name: &str, args: &[&str]) -> (Vec<String>, Vec<Vec<f64>>) {
    let dir = scratch(name);
    let out = dir.join("car.csv");
    let mut all = vec![
        "simulate",
        "models/car.chassis",
        "--out",
        out.to_str().unwrap(),
    ];
    all.extend(args);
    let o = chassis(&all);
    assert!(o.status.success(), "{}", stderr(&o));
    let table = csv(&out);
    std::fs::remove_dir_all(dir).unwrap();
    table
}

/// `--delta` is `--steer` from straight ahead (cli.md): the same turn given
/// both ways is the same trajectory, and each steered wheel's `delta_`
/// column, right after its `beta_`, is that angle less its straight-ahead
/// `beta`, read where the run starts straight ahead.
#[test]
fn delta_steers_as_steer_does_from_straight_ahead() {
    let timing = [
        "--setpoint",
        "v=0.5",
        "--initial",
        "v=0.5",
        "--duration",
        "2",
        "--dt",
        "0.01",
    ];
    let mut by_delta = timing.to_vec();
    by_delta.extend(["--delta", "front_right=0:0,0.5:0,1.5:0.3"]);
    let (header, delta_rows) = car_run("delta", &by_delta);
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    for wheel in ["front_right", "front_left"] {
        assert_eq!(
            col(&format!("delta_{wheel}")),
            col(&format!("beta_{wheel}")) + 1
        );
    }
    let straight = delta_rows[0][col("beta_front_right")];
    let turned = straight + 0.3;
    let knots = format!("front_right=0:{straight},0.5:{straight},1.5:{turned}");
    let mut by_steer = timing.to_vec();
    by_steer.extend(["--steer", &knots]);
    let (steer_header, steer_rows) = car_run("steer-as-delta", &by_steer);
    assert_eq!(steer_header, header);
    assert_eq!(steer_rows.len(), delta_rows.len());
    for (a, b) in delta_rows.iter().zip(&steer_rows) {
        for (name, (x, y)) in header.iter().zip(a.iter().zip(b)) {
            assert!((x - y).abs() <= 1e-12, "{name} at t = {}: {x} vs {y}", a[0]);
        }
    }
    let (first, last) = (&delta_rows[0], delta_rows.last().unwrap());
    let left_straight = first[col("beta_front_left")];
    assert_eq!(first[col("delta_front_right")], 0.0);
    assert!(first[col("delta_front_left")].abs() < 1e-12);
    assert!((last[col("delta_front_right")] - 0.3).abs() < 1e-12);
    assert!(
        (last[col("delta_front_left")] - (last[col("beta_front_left")] - left_straight)).abs()
            < 1e-12
    );
    // Turned left the inner (left) wheel turns further than the outer one.
    assert!(last[col("delta_front_left")] > 0.3 && last[col("omega")] > 0.0);
}

/// A steered wheel not given an angle starts straight ahead, so the car
/// told only its speed drives straight: no sideways motion, no yaw.
#[test]
fn a_car_given_only_its_speed_drives_straight() {
    let (header, rows) = car_run("only-speed", &["--setpoint", "v=1"]);
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    for r in &rows {
        assert!(
            r[col("y")].abs() < 1e-12 && r[col("phi")].abs() < 1e-12,
            "{r:?}"
        );
        assert!(r[col("delta_front_right")].abs() < 1e-12);
        assert!(r[col("delta_front_left")].abs() < 1e-12);
    }
    let end = rows.last().unwrap();
    assert!(end[col("x")] > 3.0, "x = {}", end[col("x")]);
    assert!((end[col("v")] - 1.0).abs() < 1e-3, "v = {}", end[col("v")]);
}

/// `delta_` names only a steered wheel, once, in one of its two forms;
/// each mistake names the flag and the wheel, exits non-zero, and writes
/// nothing.
#[test]
fn delta_of_a_wheel_that_is_not_steered_is_an_error() {
    let dir = scratch("delta-errors");
    let out = dir.join("never.csv");
    let o = out.to_str().unwrap();
    let cases: Vec<(&str, Vec<&str>, &str)> = vec![
        (
            "models/car.chassis",
            vec!["--delta", "rear_left=0:0.1"],
            "error: `--delta rear_left=..`: `rear_left` is not a steered wheel of `Car`; its independent steered wheels: `front_right`",
        ),
        (
            "models/car.chassis",
            vec!["--setpoint", "v=0.5", "--initial", "delta_rear_left=0.1"],
            "error: `--initial delta_rear_left=..`: `rear_left` is not a steered wheel of `Car`; its steered wheels: `front_right`, `front_left`",
        ),
        (
            "models/paper_diff_drive_castor.chassis",
            vec!["--initial", "delta_rear=0.1"],
            "error: `--initial delta_rear=..`: `rear` is not a steered wheel of `DiffDriveWithCastor`; its steered wheels: none",
        ),
        (
            "models/car.chassis",
            vec!["--delta", "front_left=0:0.1"],
            "error: `--delta front_left=..`: wheel `front_left` is coordinated",
        ),
        (
            "models/car.chassis",
            vec!["--steer", "front_right=0:2", "--delta", "front_right=0:0.1"],
            "error: `--steer front_right=..` and `--delta front_right=..` both steer wheel `front_right`",
        ),
        (
            "models/car.chassis",
            vec!["--delta", "front_right=0:0", "--delta", "front_right=0:0.1"],
            "error: `--delta` names wheel `front_right` twice",
        ),
        (
            "models/car.chassis",
            vec!["--initial", "beta_front_right=2,delta_front_right=0"],
            "error: `--initial beta_front_right=..,delta_front_right=..`: wheel `front_right`'s steering is given both",
        ),
    ];
    for (model, extra, expected) in cases {
        let mut args = vec!["simulate", model, "--out", o];
        args.extend(extra);
        assert_error(&chassis(&args), expected);
        assert!(!out.exists(), "nothing half-written");
    }
    assert_error(
        &chassis(&["derive", "models/car.chassis", "--at", "delta_rear_left=0.1"]),
        "error: `--at delta_rear_left=..`: `rear_left` is not a steered wheel of `Car`; its steered wheels: `front_right`, `front_left`",
    );
    std::fs::remove_dir_all(dir).unwrap();
}

/// `derive --at delta_<wheel>=D` is `--at beta_<wheel>=S+D`, `S` the
/// wheel's straight-ahead `pi/2 - alpha`; an unnamed angle stays `beta = 0`.
#[test]
fn derive_takes_steering_from_straight_ahead() {
    let at = |point: &str| {
        json(&chassis(&[
            "derive",
            "models/car.chassis",
            "--json",
            "--at",
            point,
        ]))
    };
    let by_delta = at("delta_front_right=0.2,delta_front_left=0");
    let point = &by_delta["at"];
    let (right, left) = (
        point["beta_front_right"].as_f64().unwrap(),
        point["beta_front_left"].as_f64().unwrap(),
    );
    let by_beta = at(&format!("beta_front_right={right},beta_front_left={left}"));
    for matrix in ["kinematic_model", "constraint_matrix"] {
        assert_eq!(by_delta[matrix]["symbolic"], by_beta[matrix]["symbolic"]);
        let numbers = |v: &serde_json::Value| -> Vec<f64> {
            let rows = v[matrix]["numeric"].as_array().unwrap();
            rows.iter()
                .flat_map(|r| r.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()))
                .collect()
        };
        // JSON numbers read back to within an ulp here.
        for (a, b) in numbers(&by_delta).iter().zip(numbers(&by_beta)) {
            assert!((a - b).abs() < 1e-12, "{matrix}: {a} vs {b}");
        }
    }
    // Straight ahead the two front wheels are parallel: their betas differ
    // by their alphas' difference, and the right one is 0.2 rad past it.
    let ahead = at("delta_front_right=0,delta_front_left=0");
    let (s_right, s_left) = (
        ahead["at"]["beta_front_right"].as_f64().unwrap(),
        ahead["at"]["beta_front_left"].as_f64().unwrap(),
    );
    assert!((right - s_right - 0.2).abs() < 1e-14 && left == s_left);
    let unnamed = at("delta_front_left=0");
    assert_eq!(unnamed["at"]["beta_front_right"], 0.0);
}

/// In closed loop the CSV ends with each wheel's command `u_<wheel>`: the
/// force equals it while the wheel is linear, and is the limit (5 N for
/// `omni3`) while the command is beyond it or, sliding, on it.
#[test]
fn closed_loop_csv_carries_the_commands() {
    let dir = scratch("commands");
    let out = dir.join("omni.csv");
    let o = chassis(&[
        "simulate",
        "models/omni3.chassis",
        "--setpoint",
        "one=1.5,two=0,three=-1.5",
        "--duration",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (header, rows) = csv(&out);
    assert_eq!(&header[header.len() - 3..], ["u_one", "u_two", "u_three"]);
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (mut beyond, mut on) = (0, 0);
    for r in &rows {
        for w in ["one", "two", "three"] {
            let (f, u) = (r[col(&format!("F_{w}"))], r[col(&format!("u_{w}"))]);
            if f == u {
                continue;
            }
            assert_eq!(f.abs(), 5.0, "{w} at t = {}: F = {f}, u = {u}", r[0]);
            assert!(
                f.signum() * u >= 5.0 - 1e-9,
                "{w} at t = {}: F = {f}, u = {u}",
                r[0]
            );
            if f.signum() * u > 5.0 + 1e-3 {
                beyond += 1;
            } else {
                on += 1;
            }
        }
    }
    assert!(
        beyond > 0 && on > 0,
        "saturated beyond the limit {beyond}, on it {on}"
    );
}

#[test]
fn kinematic_simulation_follows_the_unit_circle() {
    let dir = scratch("kinematic");
    let out = dir.join("circle.csv");
    let o = chassis(&[
        "simulate",
        "models/paper_diff_drive.chassis",
        "--kinematic",
        "--setpoint",
        "v=0.5,omega=0.5",
        "--duration",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (header, rows) = csv(&out);
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    // From the origin heading along X, radius v/omega = 1: phi = omega t,
    // x = sin(phi), y = 1 - cos(phi).
    for r in &rows {
        let phi = 0.5 * r[col("t")];
        assert!((r[col("phi")] - phi).abs() < 1e-9);
        assert!((r[col("x")] - phi.sin()).abs() < 1e-7);
        assert!((r[col("y")] - (1.0 - phi.cos())).abs() < 1e-7);
        assert_eq!(r[col("F_right")], 0.0);
        assert_eq!(r[col("stuck_right")], 0.0);
    }
}

#[test]
fn codegen_reproduces_the_checked_in_file() {
    let o = chassis(&["codegen", "models/paper_diff_drive.chassis"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let checked_in =
        std::fs::read_to_string(root().join("generated/src/paper_diff_drive.rs")).unwrap();
    // Only the command named in the header differs: this run has no `--out`.
    let body = |s: &str| {
        s.lines()
            .filter(|l| !l.contains("chassis codegen"))
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(body(&stdout(&o)), body(&checked_in));
    let dir = scratch("codegen");
    let out = dir.join("f32.rs");
    let o = chassis(&[
        "codegen",
        "models/paper_diff_drive.chassis",
        "--float",
        "f32",
        "--no-std",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let code = std::fs::read_to_string(out).unwrap();
    assert!(code.contains("libm::"));
    assert!(!code.contains("f64"));
}

/// The numeric matrix `field` (`"A"` or `"B"`) of `jacobians.<part>`.
fn jacobian_numeric(v: &serde_json::Value, part: &str, field: &str) -> Vec<Vec<f64>> {
    v["jacobians"][part][field]["numeric"]
        .as_array()
        .unwrap_or_else(|| panic!("no jacobians.{part}.{field}.numeric in {v}"))
        .iter()
        .map(|row| {
            row.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        })
        .collect()
}

#[test]
fn derive_jacobians_json_has_the_contract_fields() {
    let v = json(&chassis(&[
        "derive",
        "models/paper_diff_drive.chassis",
        "--json",
        "--jacobians",
        "--at",
        "phi=0.5,theta_right_dot=10,theta_left_dot=4,v=0.3,omega=0.5,F_right=0.2",
    ]));
    let k = &v["jacobians"]["kinematic"];
    assert_eq!(k["state"], serde_json::json!(v["coordinates"]));
    assert_eq!(k["inputs"], v["kinematic_model"]["inputs"]);
    assert_eq!(k["B"]["symbolic"], v["kinematic_model"]["symbolic"]);
    // d x_dot / d phi = -r/2 sin(phi) (omega_R + omega_L), the only heading term.
    let a = jacobian_numeric(&v, "kinematic", "A");
    assert!(
        (a[0][2] + 0.01 * 0.5f64.sin() * 14.0).abs() < 1e-12,
        "{a:?}"
    );
    assert!(
        (a[1][2] - 0.01 * 0.5f64.cos() * 14.0).abs() < 1e-12,
        "{a:?}"
    );
    let d = &v["jacobians"]["dynamics"];
    assert_eq!(
        d["state"],
        serde_json::json!(["x", "y", "phi", "v", "omega"])
    );
    assert_eq!(d["inputs"], serde_json::json!(["F_right", "F_left"]));
    let a = jacobian_numeric(&v, "dynamics", "A");
    // Viscous friction on both wheels: d v_dot / d v = -2 mu_v / m.
    assert!((a[3][3] + 2.0 * 0.1 / 0.5).abs() < 1e-12, "{a:?}");
    assert!((a[0][2] + 0.3 * 0.5f64.sin()).abs() < 1e-12, "{a:?}");
    let b = jacobian_numeric(&v, "dynamics", "B");
    assert!((b[4][0] - 0.05 / 5e-4).abs() < 1e-9, "{b:?}");
    for (name, value) in [("theta_right_dot", 10.0), ("v", 0.3), ("F_left", 0.0)] {
        assert_eq!(v["at"][name], serde_json::json!(value), "at.{name}");
    }
    // Every symbolic entry reads back to its numeric value.
    let symbolic = d["A"]["symbolic"].as_array().unwrap();
    let values = v["at"].as_object().unwrap();
    let numeric = jacobian_numeric(&v, "dynamics", "A");
    for (i, row) in symbolic.iter().enumerate() {
        for (j, text) in row.as_array().unwrap().iter().enumerate() {
            let e = model_dsl::parse_expr(text.as_str().unwrap()).unwrap();
            let x = e.eval(&|s| values.get(s).and_then(|x| x.as_f64())).unwrap();
            assert!(
                (x - numeric[i][j]).abs() <= 1e-12 * (1.0 + x.abs()),
                "{text}"
            );
        }
    }
}

#[test]
fn derive_jacobians_at_rest_leaves_the_dynamics_out_with_a_note() {
    let o = chassis(&[
        "derive",
        "models/paper_diff_drive.chassis",
        "--json",
        "--jacobians",
    ]);
    let v = json(&o);
    assert!(v["jacobians"]["kinematic"]["A"]["numeric"].is_array());
    assert!(
        v["jacobians"].get("dynamics").is_none(),
        "{}",
        v["jacobians"]
    );
    assert!(
        stderr(&o).contains("wheel `right` has rim speed 0"),
        "{}",
        stderr(&o)
    );
    // The same for a person, and at a point where only the left wheel stops
    // (v = b omega): the note names it.
    let o = chassis(&[
        "derive",
        "models/paper_diff_drive.chassis",
        "--jacobians",
        "--at",
        "v=0.1,omega=2",
    ]);
    assert!(o.status.success());
    assert!(stdout(&o).contains("A = d(S(q) u)/dq"), "{}", stdout(&o));
    assert!(!stdout(&o).contains("slipping mode"), "{}", stdout(&o));
    assert!(
        stderr(&o).contains("wheel `left` has rim speed 0"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn derive_jacobians_of_a_robot_without_dynamics_are_kinematic_only_with_a_note() {
    let o = chassis(&[
        "derive",
        "models/two_steered.chassis",
        "--json",
        "--jacobians",
    ]);
    let v = json(&o);
    let parts: Vec<&String> = v["jacobians"].as_object().unwrap().keys().collect();
    assert_eq!(parts, ["kinematic"]);
    assert_eq!(
        stderr(&o),
        "note: the dynamics and closed-loop Jacobians are left out: model `TwoSteered` has no \
         `body` block, so no dynamics\n"
    );
}

/// Issue 29: the car's dynamics and closed-loop Jacobians, at a point on a
/// turn, with the steering angle in the state and its rate an input; the
/// coordinated front left wheel is put on its condition, with a note.
#[test]
fn derive_jacobians_of_the_car_have_its_dynamics_and_closed_loop() {
    let o = chassis(&[
        "derive",
        "models/car.chassis",
        "--json",
        "--jacobians",
        "--at",
        "beta_front_right=2.3,eta_1=-1.4,int_eta_1=0.01,eta_1_w=-1.4",
    ]);
    let v = json(&o);
    let d = &v["jacobians"]["dynamics"];
    assert_eq!(
        d["state"],
        serde_json::json!(["x", "y", "phi", "eta_1", "beta_front_right"])
    );
    assert_eq!(
        d["inputs"],
        serde_json::json!(["F_rear_right", "F_rear_left", "beta_front_right_dot"])
    );
    let c = &v["jacobians"]["closed_loop"];
    assert_eq!(
        c["state"],
        serde_json::json!(["x", "y", "phi", "eta_1", "beta_front_right", "int_eta_1"])
    );
    assert_eq!(
        c["inputs"],
        serde_json::json!(["eta_1_w", "beta_front_right_dot"])
    );
    // The steering angle's rate is its input.
    let b = jacobian_numeric(&v, "dynamics", "B");
    assert_eq!(b[4], [0.0, 0.0, 1.0]);
    assert!(
        stderr(&o).contains("the dynamics Jacobians take `beta_front_left` ="),
        "{}",
        stderr(&o)
    );
}

/// Issue 29: where a coordinated wheel's condition has no root (a steered
/// wheel on the fixed axle's line, the front wheel's axle through it), the
/// dynamics Jacobians are a clear error naming the wheel, and nothing is
/// printed.
#[test]
fn derive_jacobians_where_the_coordination_has_no_root_is_an_error() {
    let path = scratch("pivot").join("pivot.chassis");
    std::fs::write(
        &path,
        "robot Pivot {
            params { r = 0.05, w = 0.1, L = 0.3, m = 1, g = 9.81 }
            wheels {
                front: steered { alpha = 0, l = L, radius = r },
                rear:  fixed   { alpha = -pi/2, beta = pi, l = w, radius = r, actuated = false },
                side:  steered { alpha = pi/2, l = w, radius = r, actuated = false },
            }
            body { mass = m, inertia = 0.01 }
        }",
    )
    .unwrap();
    let at = format!("beta_front={},eta_1=1", 0.1f64.atan2(-0.3));
    let o = chassis(&["derive", path.to_str().unwrap(), "--jacobians", "--at", &at]);
    assert_error(
        &o,
        "error: the dynamics Jacobians: coordinated wheel `side` has no root of its coordination condition",
    );
    // Away from that angle the side wheel follows and the dynamics print.
    let o = chassis(&[
        "derive",
        path.to_str().unwrap(),
        "--jacobians",
        "--at",
        "beta_front=2,eta_1=1",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("dynamics in the slipping mode"),
        "{}",
        stdout(&o)
    );
}

#[test]
fn derive_jacobians_bad_at_input_is_an_error() {
    let bad = |at: &str, expected: &str| {
        let o = chassis(&[
            "derive",
            "models/paper_diff_drive.chassis",
            "--jacobians",
            "--at",
            at,
        ]);
        assert_error(&o, expected);
    };
    bad("v=fast", "error: `--at v=fast`: `fast` is not a number");
    bad(
        "theta_right_dot",
        "error: `--at theta_right_dot`: expected `NAME=VALUE`",
    );
    bad("v=1,v=2", "error: `--at` names `v` twice");
    bad(
        "F_rear=1",
        "`F_rear` is not a parameter, pose coordinate, input or steering angle",
    );
    // Without `--jacobians` the velocities are not names of the point.
    let o = chassis(&["derive", "models/paper_diff_drive.chassis", "--at", "v=1"]);
    assert_error(&o, "`v` is not a parameter");
}

/// The columns `names` of a CSV file, each parsed as numbers.
fn csv_columns<const N: usize>(path: &Path, names: [&str; N]) -> Vec<[f64; N]> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let at = names.map(|n| header.iter().position(|h| *h == n).unwrap());
    lines
        .map(|l| {
            let cells: Vec<&str> = l.split(',').collect();
            at.map(|i| cells[i].parse().unwrap())
        })
        .collect()
}

/// Fig. 9's deviation panel plots what its table says: at every sample the
/// distance it plots is the distance between the path CSVs' positions, it
/// starts at 0 (all three start at the origin), and its last values are the
/// table's final distances.
#[test]
fn closed_loop_deviation_is_the_distance_between_the_paths() {
    let dir = scratch("closed-loop");
    let o = chassis(&["experiment", "closed-loop", "--out", dir.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let report = stdout(&o);
    for file in ["closed_loop_deviation.csv", "closed_loop_deviation.svg"] {
        assert!(report.contains(file), "{file} is listed: {report}");
    }
    let path = |name: &str| csv_columns(&dir.join(name), ["t", "x", "y"]);
    let kinematic = path("closed_loop_kinematic.csv");
    let dynamic = [
        path("closed_loop_no_friction.csv"),
        path("closed_loop_friction.csv"),
    ];
    let deviation = csv_columns(
        &dir.join("closed_loop_deviation.csv"),
        ["t", "d_no_friction", "d_friction"],
    );
    assert_eq!(deviation.len(), kinematic.len());
    for (i, row) in deviation.iter().enumerate() {
        for (j, run) in dynamic.iter().enumerate() {
            let (k, d) = (kinematic[i], run[i]);
            assert_eq!((row[0], d[0]), (k[0], k[0]), "sample times");
            let between = (d[1] - k[1]).hypot(d[2] - k[2]);
            assert!((row[1 + j] - between).abs() <= 1e-15, "row {i}: {row:?}");
        }
    }
    assert_eq!(deviation[0][1..], [0.0, 0.0]);
    let end = deviation.last().unwrap();
    for (line, d) in [
        ("final distance kinematic - no friction:", end[1]),
        ("final distance kinematic - friction:", end[2]),
    ] {
        let printed = report.lines().find(|l| l.contains(line)).unwrap();
        assert!(
            printed.contains(&format!("{d:.4} m")),
            "{printed} against {d}"
        );
    }
    // The friction's slower start leaves its path further behind.
    assert!(end[2] > end[1] && end[1] > 0.01, "{end:?}");
    let svg = std::fs::read_to_string(dir.join("closed_loop_trajectory.svg")).unwrap();
    assert!(svg.contains("the end points"), "the inset is drawn");
    std::fs::remove_dir_all(dir).unwrap();
}

/// `chassis experiment car-turn` into a scratch directory `name` with the
/// integrator `integrator`; the directory and the printed report.
fn car_turn(name: &str, integrator: &str) -> (PathBuf, String) {
    let dir = scratch(name);
    let o = chassis(&[
        "experiment",
        "car-turn",
        "--integrator",
        integrator,
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    (dir, stdout(&o))
}

/// The number in the report's line that starts with `label`, in column
/// `column` (0 the first number after the label).
fn reported(report: &str, label: &str, column: usize) -> f64 {
    let line = report
        .lines()
        .find(|l| l.trim_start().starts_with(label))
        .unwrap_or_else(|| panic!("no line {label:?} in {report}"));
    let numbers: Vec<f64> = line[line.find(label).unwrap() + label.len()..]
        .split_whitespace()
        .filter_map(|w| w.parse().ok())
        .collect();
    numbers[column]
}

/// The rows of a car-turn CSV from `from` to `to` seconds.
fn rows_between(rows: &[Vec<f64>], from: f64, to: f64) -> Vec<&Vec<f64>> {
    rows.iter()
        .filter(|r| r[0] >= from - 5e-4 && r[0] <= to + 5e-4)
        .collect()
}

/// The car's wheelbase `L` and half track `w` in `models/car.chassis`: the
/// front wheels at `(sqrt(3) w, -+w)`, `w = 0.1 m`.
const CAR_W: f64 = 0.1;

/// RK4 and Dormand-Prince agree on the experiment: RK4 at the 1 ms sample
/// interval against Dormand-Prince at `rtol = 1e-10`. The difference is
/// RK4's own error: measured 1.6e-12 m (friction) and 1.9e-12 m (none);
/// halving RK4's step shrinks it 11-fold (fourth order, 16, less rounding),
/// and Dormand-Prince at `rtol = 1e-12` moves by 6e-17 m. The bound 2e-11 m
/// keeps a factor 10 over the measurement; a lost order (a steering knot or a
/// stick/slip event inside a step) shows as 1e-9 m or more.
#[test]
fn car_turn_rk4_and_dormand_prince_agree() {
    let (dopri, _) = car_turn("car-turn-dopri", "dopri");
    let (rk4, _) = car_turn("car-turn-rk4", "rk4");
    for file in ["car_turn_friction.csv", "car_turn_no_friction.csv"] {
        let a = csv_columns(&dopri.join(file), ["t", "x", "y"]);
        let b = csv_columns(&rk4.join(file), ["t", "x", "y"]);
        assert_eq!(a.len(), b.len(), "{file}");
        assert_eq!(a.len(), 8001, "{file}: 0 to 8 s every 1 ms");
        let worst = a
            .iter()
            .zip(&b)
            .map(|(p, q)| {
                assert_eq!(p[0], q[0], "sample times");
                (p[1] - q[1]).hypot(p[2] - q[2])
            })
            .fold(0.0, f64::max);
        assert!(worst < 2e-11, "{file}: the paths differ by {worst:e} m");
    }
    std::fs::remove_dir_all(dopri).unwrap();
    std::fs::remove_dir_all(rk4).unwrap();
}

/// Without friction the car in the held turn runs on the circle its geometry
/// gives: the right front wheel at its own angle `delta_R` is square to the
/// line from the centre of rotation on the rear axle line, so
/// `tan(delta_R) = L / (R + w)`, `R = L / tan(delta_R) - w` (not `L /
/// tan(delta_R)`, 0.1 m more). At every held sample `v / omega` is that `R`,
/// and the table's circle fit and prediction agree with it.
#[test]
fn car_turn_radius_is_the_geometrys_without_friction() {
    let (dir, report) = car_turn("car-turn-radius", "dopri");
    let (l, w, delta_r) = (3f64.sqrt() * CAR_W, CAR_W, 0.3f64);
    let radius = l / delta_r.tan() - w;
    let (header, rows) = csv(&dir.join("car_turn_no_friction.csv"));
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let straight = 2.0 * std::f64::consts::FRAC_PI_3;
    let held = rows_between(&rows, 2.5, 5.0);
    assert_eq!(held.len(), 2501);
    for r in held {
        let beta = r[col("beta_front_right")];
        assert!((beta - straight - delta_r).abs() < 1e-12, "beta = {beta}");
        let r_measured = r[col("v")] / r[col("omega")];
        assert!(
            (r_measured - radius).abs() < 1e-9 * radius,
            "t = {}: v / omega = {r_measured}, R = {radius}",
            r[0]
        );
    }
    let predicted = reported(&report, "predicted radius L / tan(delta) [m]", 0);
    assert!((predicted - radius).abs() < 1e-6, "{predicted} vs {radius}");
    for column in [0, 1] {
        let fitted = reported(
            &report,
            "measured radius, circle fit over 2.5-5 s [m]",
            column,
        );
        assert!((fitted - radius).abs() < 1e-6, "{fitted} vs {radius}");
        let residual = reported(&report, "the fit's rms residual [m]", column);
        assert!(
            residual < 1e-9,
            "the held positions lie on a circle: {residual}"
        );
    }
    assert!(report.contains(&format!("{:.6}", l / delta_r.tan())));
    std::fs::remove_dir_all(dir).unwrap();
}

/// The turn costs speed and the loop wins it back: steering in raises the
/// mass the forward speed sees, `m + J tan^2(delta)/L^2`, so at kept energy
/// the speed would drop by the table's coasting loss; the loop holds the dip
/// to a fraction of that, and 2.5 s after the turn (25 of the loop's time
/// constants) both runs are back at the setpoint to 1e-9 m/s (measured
/// 9e-12 with friction).
#[test]
fn car_turn_speed_dips_and_settles_back_at_the_setpoint() {
    let (dir, report) = car_turn("car-turn-speed", "dopri");
    let coasting = reported(&report, "a coasting car would lose", 0);
    for (column, file) in ["car_turn_no_friction.csv", "car_turn_friction.csv"]
        .iter()
        .enumerate()
    {
        let v = csv_columns(&dir.join(file), ["t", "v"]);
        let lowest = v
            .iter()
            .filter(|r| r[0] >= 2.0 && r[0] <= 5.0)
            .map(|r| r[1])
            .fold(f64::INFINITY, f64::min);
        let lost = reported(
            &report,
            "speed lost in the turn, 0.5 - lowest v over 2-5 s [m/s]",
            column,
        );
        assert!((lost - (0.5 - lowest)).abs() < 1e-6, "{file}: {lost}");
        assert!(
            lost > 1e-4 && lost < coasting / 10.0,
            "{file}: {lost} vs {coasting}"
        );
        let end = v.last().unwrap();
        assert_eq!(end[0], 8.0);
        assert!((end[1] - 0.5).abs() < 1e-9, "{file}: v = {} at 8 s", end[1]);
    }
    std::fs::remove_dir_all(dir).unwrap();
}

/// In the held turn with friction the car is in steady state: each rear
/// wheel's friction is the law's at its rim speed, `F_k + (F_s - F_k)
/// exp(-c_s v) + mu_v v` with `F_k = 0.03 m g / 4`, `F_s = 0.05 m g / 4`,
/// `c_s = 20`, `mu_v = 0.2` (`models/car.chassis`), and the kinetic energy is
/// constant, so the wheels' net power `sum v_i (F_i - Ffr_i)` is 0. The one
/// loop channel splits its force in proportion to the rim speeds, so the
/// outer (right) wheel pushes more than its friction and the inner less;
/// straight again, each wheel's traction is its friction.
#[test]
fn car_turn_held_turn_forces_balance_friction() {
    let (dir, report) = car_turn("car-turn-forces", "dopri");
    let (header, rows) = csv(&dir.join("car_turn_friction.csv"));
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let normal = 9.81 / 4.0;
    let law = |v: f64| {
        let (f_k, f_s) = (0.03 * normal, 0.05 * normal);
        f_k + (f_s - f_k) * (-20.0 * v).exp() + 0.2 * v
    };
    let wheels = ["rear_right", "rear_left"];
    let at = |t: f64| rows_between(&rows, t, t)[0].clone();
    let held = at(5.0);
    let v = wheels.map(|w| held[col(&format!("v_{w}"))]);
    let f = wheels.map(|w| held[col(&format!("F_{w}"))]);
    let ffr = wheels.map(|w| held[col(&format!("Ffr_{w}"))]);
    for i in 0..2 {
        assert!(
            (ffr[i] - law(v[i])).abs() < 1e-12,
            "{}: {} vs {}",
            wheels[i],
            ffr[i],
            law(v[i])
        );
    }
    // Measured -3e-9 W at 5 s, the loop's tail after the ramp.
    let power = v[0] * (f[0] - ffr[0]) + v[1] * (f[1] - ffr[1]);
    assert!(power.abs() < 3e-8, "net power {power:e} W");
    let split = (v[0] * ffr[0] + v[1] * ffr[1]) / (v[0] * v[0] + v[1] * v[1]);
    for i in 0..2 {
        assert!(
            (f[i] - v[i] * split).abs() < 1e-7,
            "{}: {} vs {}",
            wheels[i],
            f[i],
            v[i] * split
        );
    }
    assert!(
        f[0] > ffr[0] + 0.01 && f[1] < ffr[1] - 0.01,
        "{f:?} {ffr:?}"
    );
    let printed = reported(&report, "held turn, 5.0 s, rear_right", 1);
    assert!((printed - f[0]).abs() < 1e-6, "{printed} vs {}", f[0]);
    let end = at(8.0);
    for w in wheels {
        let (f, ffr) = (end[col(&format!("F_{w}"))], end[col(&format!("Ffr_{w}"))]);
        assert!((f - ffr).abs() < 1e-9, "{w} straight: {f} vs {ffr}");
    }
    std::fs::remove_dir_all(dir).unwrap();
}

/// The experiment lists what it wrote, and an unknown name's error lists the
/// experiments.
#[test]
fn car_turn_writes_its_files_and_is_listed() {
    let (dir, report) = car_turn("car-turn-files", "dopri");
    for file in [
        "car_turn_no_friction.csv",
        "car_turn_friction.csv",
        "car_turn_path.svg",
        "car_turn_speed.svg",
        "car_turn_forces.svg",
        "car_turn_table.txt",
    ] {
        assert!(dir.join(file).is_file(), "{file}");
        assert!(report.contains(file), "{file} is listed: {report}");
    }
    let table = std::fs::read_to_string(dir.join("car_turn_table.txt")).unwrap();
    assert!(
        report.starts_with(&table),
        "the table file is the printed table"
    );
    let svg = std::fs::read_to_string(dir.join("car_turn_path.svg")).unwrap();
    assert!(svg.contains("predicted circle"));
    // Each run is the `chassis simulate` command docs/experiments.md gives for it.
    let delta = "front_right=0:0,2:0,2.5:0.3,5:0.3,5.5:0";
    for (file, extra) in [
        ("car_turn_friction.csv", None),
        ("car_turn_no_friction.csv", Some("--no-friction")),
    ] {
        let out = dir.join(format!("simulated_{file}"));
        let mut args = vec![
            "simulate",
            "models/car.chassis",
            "--setpoint",
            "v=0.5",
            "--rtol",
            "1e-10",
            "--delta",
            delta,
            "--duration",
            "8",
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend(extra);
        let o = chassis(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        let read = |p: PathBuf| std::fs::read_to_string(p).unwrap();
        assert!(
            read(out) == read(dir.join(file)),
            "{file} is not `chassis simulate`'s"
        );
    }
    assert_error(&chassis(&["experiment", "nope"]), "car-turn");
    std::fs::remove_dir_all(dir).unwrap();
}

/// `derive --at v=..` takes a car's forward speed as `simulate --setpoint
/// v=..` does (issue 30): the same numbers as `--at eta_1=` the speed over
/// the kinematic model's `x_dot` entry at the same steering, heading 0.
#[test]
fn derive_takes_a_cars_forward_speed_as_simulate_does() {
    let steering = "beta_front_right=2.0,beta_front_left=1.1";
    let derive = |at: &str| {
        json(&chassis(&[
            "derive",
            "models/car.chassis",
            "--json",
            "--jacobians",
            "--at",
            &format!("{steering},{at}"),
        ]))
    };
    let x_dot = derive("eta_1=1")["kinematic_model"]["numeric"][0][0]
        .as_f64()
        .unwrap();
    let by_speed = derive("v=0.5");
    let by_eta = derive(&format!("eta_1={}", 0.5 / x_dot));
    let eta = by_speed["at"]["eta_1"].as_f64().unwrap();
    assert!((eta * x_dot - 0.5).abs() < 1e-15, "eta_1 = {eta}");
    assert_eq!(by_speed["at"]["v"].as_f64(), Some(0.5), "`at` echoes `v`");
    let numbers = |v: &serde_json::Value| -> Vec<f64> {
        let mut out = Vec::new();
        for block in ["kinematic", "dynamics"] {
            for m in ["A", "B"] {
                let rows = &v["jacobians"][block][m]["numeric"];
                for row in rows.as_array().unwrap_or(&Vec::new()) {
                    out.extend(row.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()));
                }
            }
        }
        out
    };
    let (a, b) = (numbers(&by_speed), numbers(&by_eta));
    assert!(!a.is_empty());
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() <= 1e-12 * (1.0 + y.abs()), "{x} against {y}");
    }
}

/// Where the forward row of `Sigma(beta)` vanishes (the car's `x_dot =
/// -4 w sin(beta_front_right) eta_1` at `beta_front_right = 0` or `pi`), a
/// forward speed does not determine the motion: `derive` refuses the point,
/// `simulate` names the time its steering gets there.
#[test]
fn a_forward_speed_where_it_does_not_determine_the_motion_is_an_error() {
    let o = chassis(&[
        "derive",
        "models/car.chassis",
        "--json",
        "--at",
        "beta_front_right=0,v=0.5",
    ]);
    assert_error(
        &o,
        "error: `--at v=..`: the forward speed `v = 0.5` does not determine the motion here",
    );

    let dir = scratch("car-singular");
    let out = dir.join("car.csv");
    let o = chassis(&[
        "simulate",
        "models/car.chassis",
        "--setpoint",
        "0:v=0.5",
        "--setpoint",
        "0.5:v=0.3",
        "--initial",
        "beta_front_right=2.0943951023931953",
        "--steer",
        "front_right=0:2.0943951023931953,1:3.3",
        "--duration",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_error(
        &o,
        "where the forward speed no longer determines the motion",
    );
    let message = stderr(&o);
    let t: f64 = message
        .split("at t = ")
        .nth(1)
        .and_then(|rest| rest.split(' ').next())
        .and_then(|t| t.parse().ok())
        .unwrap_or_else(|| panic!("the error names the time: {message}"));
    // Linear steering from 2 pi / 3 to 3.3 in 1 s reaches pi at
    // t = (pi / 3) / (3.3 - 2 pi / 3).
    let expected = std::f64::consts::FRAC_PI_3 / (3.3 - 2.0943951023931953);
    assert!((t - expected).abs() < 1e-9, "t = {t}, expected {expected}");
    assert!(!out.exists(), "no output file on an error");
}

/// `--out FILE.parquet` (issue 28) holds the CSV's columns value for value,
/// read back by PyArrow: float64 (bit for bit the CSV's shortest
/// round-trip numbers), `stuck_*` as bool, each unit in its field's
/// metadata, as a dataset's samples; runs with stiction (open loop) and a
/// steered closed loop, longer than one row group.
#[test]
fn simulate_writes_parquet_equal_to_its_csv() {
    let Some(python) = common::pyarrow_python(&root()) else {
        return;
    };
    let dir = scratch("parquet");
    let runs: [&[&str]; 2] = [
        &[
            "models/paper_diff_drive.chassis",
            "--force",
            "right=0:0,1:0.4,2:0",
            "--force",
            "left=0:0,1:0.2",
            "--duration",
            "70",
            "--integrator",
            "rk4",
        ],
        &[
            "models/car.chassis",
            "--setpoint",
            "v=0.5",
            "--initial",
            "beta_front_right=2.0943951023931953",
            "--steer",
            "front_right=0:2.0943951023931953,1:2.3",
            "--duration",
            "2",
        ],
    ];
    for (i, run) in runs.iter().enumerate() {
        let csv = dir.join(format!("run{i}.csv"));
        let parquet = dir.join(format!("run{i}.parquet"));
        for out in [&csv, &parquet] {
            let mut args = vec!["simulate"];
            args.extend_from_slice(run);
            args.extend(["--out", out.to_str().unwrap()]);
            let o = chassis(&args);
            assert!(o.status.success(), "{}", stderr(&o));
        }
        let script = r#"
import csv, sys
import pyarrow.parquet as pq
table = pq.read_table(sys.argv[2])
rows = list(csv.reader(open(sys.argv[1])))
header, body = rows[0], rows[1:]
assert table.schema.names == header, (table.schema.names, header)
assert table.num_rows == len(body), (table.num_rows, len(body))
units = {"t": "s", "x": "m", "phi": "rad", "v": "m/s", "omega": "rad/s"}
for j, name in enumerate(header):
    field = table.schema.field(name)
    column = table.column(name).to_pylist()
    if name.startswith("stuck_"):
        assert str(field.type) == "bool", (name, field.type)
        assert column == [r[j] == "1" for r in body], name
        assert field.metadata is None or b"unit" not in field.metadata, name
    else:
        assert str(field.type) == "double", (name, field.type)
        assert column == [float(r[j]) for r in body], name
        unit = field.metadata[b"unit"].decode()
        assert unit == units.get(name, unit), (name, unit)
        if name.startswith("F_"):
            assert unit == "N", (name, unit)
print(table.num_rows, table.num_columns, pq.ParquetFile(sys.argv[2]).num_row_groups)
"#;
        let o = Command::new(&python)
            .args([
                "-c",
                script,
                csv.to_str().unwrap(),
                parquet.to_str().unwrap(),
            ])
            .output()
            .unwrap();
        assert!(o.status.success(), "run {i}: {}", stderr(&o));
        if i == 0 {
            let groups: usize = stdout(&o)
                .split_whitespace()
                .nth(2)
                .unwrap()
                .parse()
                .unwrap();
            assert!(groups >= 2, "70,001 samples are more than one row group");
        }
    }
}

/// `--format` names the format where the extension says neither, and
/// contradicting the extension is an error.
#[test]
fn simulate_format_follows_the_flag_or_the_extension() {
    let dir = scratch("format");
    let base = [
        "simulate",
        "models/paper_diff_drive.chassis",
        "--setpoint",
        "v=0.2,omega=0",
        "--duration",
        "0.1",
    ];
    let run = |out: &Path, format: Option<&str>| {
        let mut args = base.to_vec();
        args.extend(["--out", out.to_str().unwrap()]);
        if let Some(f) = format {
            args.extend(["--format", f]);
        }
        chassis(&args)
    };
    let data = dir.join("run.data");
    assert!(run(&data, Some("parquet")).status.success());
    assert_eq!(&std::fs::read(&data).unwrap()[..4], b"PAR1");
    let text = dir.join("run.log");
    assert!(run(&text, None).status.success());
    assert!(std::fs::read_to_string(&text)
        .unwrap()
        .starts_with("t,x,y,phi,"));
    let csv = dir.join("run.csv");
    assert_error(
        &run(&csv, Some("parquet")),
        "error: `--format parquet` contradicts `--out",
    );
    assert!(!csv.exists());
}

/// A write that fails mid-run (here the file-size limit, `ulimit -f`, with
/// its signal ignored, as a full disk fails a write) is an error naming the
/// file, and leaves neither the output nor its temporary file (issue 28).
#[test]
fn a_write_error_mid_run_leaves_no_file() {
    for name in ["run.csv", "run.parquet"] {
        let dir = scratch(&format!("write-error-{name}"));
        let out = dir.join(name);
        // 64 blocks of 512 bytes: the 2 s run's CSV is about 600 kB.
        let command = format!(
            "trap '' XFSZ; ulimit -f 64; exec \"$0\" simulate models/paper_diff_drive.chassis \
             --setpoint v=0.5,omega=0.5 --duration 20 --out '{}'",
            out.display()
        );
        let o = Command::new("sh")
            .args(["-c", &command, env!("CARGO_BIN_EXE_chassis")])
            .current_dir(root())
            .output()
            .unwrap();
        assert_error(&o, &format!("cannot write `{}`", out.display()));
        assert!(stderr(&o).contains("File too large"), "{}", stderr(&o));
        let left: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
        assert!(left.is_empty(), "{name}: {left:?} left behind");
    }
}
