//! The output columns of a run: their names, units and what each holds of
//! a sample, in `chassis simulate`'s CSV order (cli.md) and a dataset's
//! samples (dataset.md).

use crate::names::{delta_name, delta_of, wheel_of};
use model_dsl::runtime::Runtime;
use model_dsl::sim::Sample;

/// One output column: its name, its unit, and what it holds.
#[derive(Clone, Debug, PartialEq)]
pub struct Column {
    pub name: String,
    /// SI unit (`m/s`, `N`, `rad`), empty for a flag.
    pub unit: &'static str,
    pub quantity: Quantity,
}

/// What a [`Column`] holds of a [`Sample`]; the index is the actuated
/// wheel's, or the body velocity's in `[v, v_y, omega]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Quantity {
    Time,
    Pose(usize),
    BodyVelocity(usize),
    RimSpeed(usize),
    Force(usize),
    Friction(usize),
    Stuck(usize),
    WheelAngle(usize),
    /// A steered or castor wheel's angle.
    Angle(usize),
    /// A steered wheel's angle from straight ahead, `delta_<wheel>`: angle
    /// state `angle` less `straight`, its `beta` straight ahead
    /// ([`crate::names::delta_of`]).
    Delta {
        angle: usize,
        straight: f64,
    },
    Command(usize),
}

impl Quantity {
    /// Whether the column is a flag (`stuck_*`) rather than a number.
    pub fn is_flag(self) -> bool {
        matches!(self, Quantity::Stuck(_))
    }

    /// The value of a number column at `sample`, whose body velocity
    /// `[v, v_y, omega]` is `body` (`EvaluatedPlant::body_velocity`); a flag as 1 or 0.
    pub fn number(self, sample: &Sample, body: &[f64; 3]) -> f64 {
        match self {
            Quantity::Time => sample.t,
            Quantity::Pose(i) => sample.pose[i],
            Quantity::BodyVelocity(i) => body[i],
            Quantity::RimSpeed(i) => sample.rim_speed[i],
            Quantity::Force(i) => sample.force[i],
            Quantity::Friction(i) => sample.friction[i],
            Quantity::Stuck(i) => f64::from(u8::from(sample.stuck[i])),
            Quantity::WheelAngle(i) => sample.wheel_angle[i],
            Quantity::Angle(i) => sample.angles[i],
            Quantity::Delta { angle, straight } => delta_of(sample.angles[angle], straight),
            Quantity::Command(i) => sample.command[i],
        }
    }
}

/// The columns of `chassis simulate`'s CSV for `runtime` (cli.md): `t, x,
/// y, phi, v, omega` (and `v_y` for robots that move sideways), then per
/// actuated wheel `v_, F_, Ffr_, stuck_, theta_`, per steered and castor
/// wheel `beta_` (a steered wheel's followed by its `delta_`), and in closed
/// loop, last,
/// per wheel `u_`, its command before saturation (it differs from `F_` while
/// the wheel is saturated, and equals the limit while it slides along it).
pub fn columns(runtime: &Runtime, closed_loop: bool) -> Vec<Column> {
    let column = |name: &str, unit, quantity| Column {
        name: name.to_string(),
        unit,
        quantity,
    };
    let mut columns = vec![
        column("t", "s", Quantity::Time),
        column("x", "m", Quantity::Pose(0)),
        column("y", "m", Quantity::Pose(1)),
        column("phi", "rad", Quantity::Pose(2)),
        column("v", "m/s", Quantity::BodyVelocity(0)),
        column("omega", "rad/s", Quantity::BodyVelocity(2)),
    ];
    if runtime.eta().iter().any(|n| n == "v_y") {
        columns.push(column("v_y", "m/s", Quantity::BodyVelocity(1)));
    }
    for (i, w) in runtime.wheels().iter().enumerate() {
        columns.push(column(&format!("v_{w}"), "m/s", Quantity::RimSpeed(i)));
        columns.push(column(&format!("F_{w}"), "N", Quantity::Force(i)));
        columns.push(column(&format!("Ffr_{w}"), "N", Quantity::Friction(i)));
        columns.push(column(&format!("stuck_{w}"), "", Quantity::Stuck(i)));
        columns.push(column(
            &format!("theta_{w}"),
            "rad",
            Quantity::WheelAngle(i),
        ));
    }
    let angles = runtime.dynamics.angles.iter().zip(&runtime.straight_ahead);
    for (i, (beta, straight)) in angles.enumerate() {
        columns.push(column(beta, "rad", Quantity::Angle(i)));
        if let Some(straight) = *straight {
            let delta = delta_name(wheel_of(beta));
            columns.push(column(
                &delta,
                "rad",
                Quantity::Delta { angle: i, straight },
            ));
        }
    }
    if closed_loop {
        for (i, w) in runtime.wheels().iter().enumerate() {
            columns.push(column(&format!("u_{w}"), "N", Quantity::Command(i)));
        }
    }
    columns
}

/// The robot-frame velocity `[v, v_y, omega] = Sigma eta` of `sample`, at
/// its angles for a steered robot.
pub fn body_velocity(runtime: &Runtime, sample: &Sample) -> [f64; 3] {
    runtime.plant.body_velocity_at(&sample.eta, &sample.angles)
}
