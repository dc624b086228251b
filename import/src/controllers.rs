//! A ros2_control parameters file: the controllers that drive a wheeled
//! base, which joints they name and the geometry they state. The named
//! wheels are actuated; where a controller's geometry differs from the
//! URDF's by more than 1 mm or 1 %, a warning names both values, and the
//! model takes the controller's (as the controller drives the robot by it).

use crate::error::{Error, ErrorKind};
use crate::wheels::{Kind, Wheel};
use serde_norway::{Mapping, Value};
use std::f64::consts::FRAC_PI_4;

/// One controller's parameters (`NAME: { ros__parameters: {..} }`).
#[derive(Clone, Debug)]
pub struct Controller {
    pub name: String,
    params: Mapping,
}

/// Reads the controllers of a parameters file; errors name `file`.
pub fn parse(text: &str, file: &str) -> Result<Vec<Controller>, Error> {
    let value: Value = serde_norway::from_str(text).map_err(|e| Error {
        file: file.to_string(),
        at: e.location().map(|l| crate::error::Pos {
            line: l.line() as u32,
            col: l.column() as u32,
        }),
        kind: Box::new(ErrorKind::Yaml(e.to_string())),
    })?;
    let Value::Mapping(top) = value else {
        return Ok(Vec::new());
    };
    Ok(top
        .into_iter()
        .filter_map(|(name, v)| {
            let name = name.as_str()?.to_string();
            let params = match v.get("ros__parameters") {
                Some(Value::Mapping(m)) => m.clone(),
                _ => return None,
            };
            Some(Controller { name, params })
        })
        .collect())
}

/// The geometry a check compares, with what the URDF's value is made of.
struct Check<'a> {
    controller: &'a str,
    key: &'a str,
    yaml: f64,
    urdf: f64,
    what: &'a str,
}

impl Check<'_> {
    /// A warning when the two differ by more than 1 mm or 1 %.
    fn warning(&self) -> Option<String> {
        let diff = (self.yaml - self.urdf).abs();
        (diff > 1e-3 || diff > 0.01 * self.yaml.abs()).then(|| {
            format!(
                "`{}.{}` is {} m but the URDF's {} is {} m; the model uses {} m, the controller's",
                self.controller,
                self.key,
                self.yaml,
                self.what,
                crate::write::number(self.urdf),
                self.yaml
            )
        })
    }
}

impl Controller {
    /// `key` (dotted for nested maps, as ROS flattens them).
    fn get(&self, key: &str) -> Option<&Value> {
        if let Some(v) = self.params.get(key) {
            return Some(v);
        }
        let mut at = &self.params;
        let mut parts = key.split('.').peekable();
        while let Some(part) = parts.next() {
            let v = at.get(part)?;
            if parts.peek().is_none() {
                return Some(v);
            }
            at = v.as_mapping()?;
        }
        None
    }

    fn has(&self, key: &str) -> bool {
        self.get(key).is_some()
    }

    fn error(&self, file: &str, key: &str, expected: &'static str) -> Error {
        Error {
            file: file.to_string(),
            at: None,
            kind: Box::new(ErrorKind::YamlValue {
                controller: self.name.clone(),
                key: key.to_string(),
                expected,
            }),
        }
    }

    fn number(&self, key: &str, file: &str) -> Result<Option<f64>, Error> {
        match self.get(key) {
            None => Ok(None),
            Some(v) => v
                .as_f64()
                .filter(|x| x.is_finite())
                .map(Some)
                .ok_or_else(|| self.error(file, key, "a number")),
        }
    }

    /// A list of joint names (a single name counts as a list of one).
    fn names(&self, key: &str, file: &str) -> Result<Vec<String>, Error> {
        match self.get(key) {
            None => Ok(Vec::new()),
            Some(Value::String(s)) => Ok(vec![s.clone()]),
            Some(Value::Sequence(items)) => items
                .iter()
                .map(|i| i.as_str().map(str::to_string))
                .collect::<Option<Vec<_>>>()
                .ok_or_else(|| self.error(file, key, "a list of joint names")),
            Some(_) => Err(self.error(file, key, "a list of joint names")),
        }
    }
}

/// Whether `c` is a drive controller that names its wheels.
pub fn names_wheels(c: &Controller) -> bool {
    [
        "left_wheel_names",
        "right_wheel_names",
        "traction_joints_names",
        "rear_wheels_names",
        "traction_joint_name",
    ]
    .iter()
    .chain(MECANUM.iter().map(|(k, _)| k))
    .any(|k| c.has(k))
}

/// What the controllers say of the wheels, applied to them; the warnings
/// for stderr.
pub fn apply(
    controllers: &[Controller],
    wheels: &mut [Wheel],
    joints: &[String],
    file: &str,
) -> Result<Vec<String>, Error> {
    let mut cx = Apply {
        wheels,
        joints,
        file,
        warnings: Vec::new(),
    };
    for c in controllers {
        if c.has("left_wheel_names") || c.has("right_wheel_names") {
            cx.diff_drive(c)?;
        } else if c.has("traction_joints_names") || c.has("rear_wheels_names") {
            cx.steering(c)?;
        } else if c.has("traction_joint_name") {
            cx.tricycle(c)?;
        } else if MECANUM.iter().any(|(k, _)| c.has(k)) {
            cx.mecanum(c)?;
        }
    }
    Ok(cx.warnings)
}

/// The mecanum controller's joints and the roller angle each role's
/// inverse kinematics implies: `w_fl = (v_x - v_y - k omega) / r` is a
/// rolling row `[1, tan(gamma), ..]` with `gamma = -pi/4`.
const MECANUM: [(&str, f64); 4] = [
    ("front_left_wheel_command_joint_name", -FRAC_PI_4),
    ("front_right_wheel_command_joint_name", FRAC_PI_4),
    ("rear_right_wheel_command_joint_name", -FRAC_PI_4),
    ("rear_left_wheel_command_joint_name", FRAC_PI_4),
];

struct Apply<'a> {
    wheels: &'a mut [Wheel],
    joints: &'a [String],
    file: &'a str,
    warnings: Vec<String>,
}

impl Apply<'_> {
    /// The wheels `key` names by their rolling joints (`steering`: by
    /// their steering joints), each marked actuated unless steering.
    fn named(&mut self, c: &Controller, key: &str, steering: bool) -> Result<Vec<usize>, Error> {
        let mut found = Vec::new();
        for joint in c.names(key, self.file)? {
            let error = |kind| Error {
                file: self.file.to_string(),
                at: None,
                kind: Box::new(kind),
            };
            if !self.joints.contains(&joint) {
                return Err(error(ErrorKind::YamlJoint {
                    controller: c.name.clone(),
                    key: key.to_string(),
                    joint,
                    known: self.joints.to_vec(),
                }));
            }
            let i = self.wheels.iter().position(|w| match &w.kind {
                Kind::Steered { steering: s } | Kind::Castor { steering: s, .. } if steering => {
                    *s == joint
                }
                _ => !steering && w.joint == joint && w.kind != Kind::Spherical,
            });
            let Some(i) = i else {
                return Err(error(ErrorKind::NotAWheel {
                    controller: c.name.clone(),
                    key: key.to_string(),
                    joint,
                    wheels: self.wheels.iter().map(|w| w.joint.clone()).collect(),
                }));
            };
            if !steering {
                self.wheels[i].actuated = true;
                self.wheels[i].actuated_from = format!("{}.{key}", c.name);
            }
            found.push(i);
        }
        Ok(found)
    }

    /// `key`'s radius for `wheels`, checked against each one's URDF radius.
    fn radius(&mut self, c: &Controller, key: &str, wheels: &[usize]) -> Result<(), Error> {
        let Some(r) = c.number(key, self.file)? else {
            return Ok(());
        };
        for &i in wheels {
            let w = &mut self.wheels[i];
            if let Some(urdf) = w.radius {
                let what = format!("radius of `{}` ({})", w.joint, w.radius_from);
                self.warnings.extend(
                    Check {
                        controller: &c.name,
                        key,
                        yaml: r,
                        urdf,
                        what: &what,
                    }
                    .warning(),
                );
            }
            w.radius = Some(r);
            w.radius_from = format!("{}.{key}", c.name);
        }
        Ok(())
    }

    /// Moves `wheels` along `y` (or `x`) so that the distance between the
    /// mean of `a` and of `b` is `key`'s.
    fn distance(
        &mut self,
        c: &Controller,
        key: &str,
        (a, b): (&[usize], &[usize]),
        along_x: bool,
        what: &str,
    ) -> Result<(), Error> {
        let Some(yaml) = c.number(key, self.file)? else {
            return Ok(());
        };
        if a.is_empty() || b.is_empty() {
            return Ok(());
        }
        let coordinate = |w: &Wheel| if along_x { w.x } else { w.y };
        let mean = |s: &[usize], ws: &[Wheel]| {
            s.iter().map(|&i| coordinate(&ws[i])).sum::<f64>() / s.len() as f64
        };
        let urdf = mean(a, self.wheels) - mean(b, self.wheels);
        self.warnings.extend(
            Check {
                controller: &c.name,
                key,
                yaml,
                urdf: urdf.abs(),
                what,
            }
            .warning(),
        );
        let shift = (yaml.copysign(urdf) - urdf) / 2.0;
        if shift.abs() < 1e-12 {
            return Ok(());
        }
        let source = format!("{}.{key}", c.name);
        for (set, sign) in [(a, 1.0), (b, -1.0)] {
            for &i in set {
                let w = &mut self.wheels[i];
                if along_x {
                    w.x += sign * shift;
                } else {
                    w.y += sign * shift;
                }
                w.position_from.push(source.clone());
            }
        }
        Ok(())
    }

    fn diff_drive(&mut self, c: &Controller) -> Result<(), Error> {
        let left = self.named(c, "left_wheel_names", false)?;
        let right = self.named(c, "right_wheel_names", false)?;
        let both: Vec<usize> = left.iter().chain(&right).copied().collect();
        self.radius(c, "wheel_radius", &both)?;
        self.distance(
            c,
            "wheel_separation",
            (&left, &right),
            false,
            "wheel separation (the left and right wheels' <origin>)",
        )
    }

    fn steering(&mut self, c: &Controller) -> Result<(), Error> {
        let traction_key = if c.has("traction_joints_names") {
            "traction_joints_names"
        } else {
            "rear_wheels_names"
        };
        let steering_key = if c.has("steering_joints_names") {
            "steering_joints_names"
        } else {
            "front_wheels_names"
        };
        let traction = self.named(c, traction_key, false)?;
        let steered = self.named(c, steering_key, true)?;
        for key in ["traction_wheels_radius", "rear_wheels_radius"] {
            self.radius(c, key, &traction)?;
        }
        self.radius(c, "front_wheels_radius", &steered)?;
        self.distance(
            c,
            "wheelbase",
            (&steered, &traction),
            true,
            "wheelbase (the steered and the traction wheels' <origin>)",
        )?;
        for (key, set) in [
            ("front_wheel_track", &steered),
            ("steering_track_width", &steered),
            ("rear_wheel_track", &traction),
            ("traction_track_width", &traction),
            ("wheel_track", &traction),
        ] {
            if let [a, b] = set[..] {
                self.distance(c, key, (&[a], &[b]), false, "track (the wheels' <origin>)")?;
            }
        }
        Ok(())
    }

    /// ros2_controllers' `tricycle_controller`: one steered, driven wheel.
    fn tricycle(&mut self, c: &Controller) -> Result<(), Error> {
        let traction = self.named(c, "traction_joint_name", false)?;
        self.named(c, "steering_joint_name", true)?;
        self.radius(c, "wheel_radius", &traction)?;
        let rear: Vec<usize> = (0..self.wheels.len())
            .filter(|i| !traction.contains(i) && matches!(self.wheels[*i].kind, Kind::Fixed { .. }))
            .collect();
        self.distance(
            c,
            "wheelbase",
            (&traction, &rear),
            true,
            "wheelbase (the steered and the fixed wheels' <origin>)",
        )
    }

    fn mecanum(&mut self, c: &Controller) -> Result<(), Error> {
        let mut all = Vec::new();
        for (key, gamma) in MECANUM {
            for i in self.named(c, key, false)? {
                let w = &mut self.wheels[i];
                if let Kind::Fixed { yaw } = w.kind {
                    w.kind = Kind::Swedish {
                        yaw,
                        gamma,
                        gamma_from: format!(
                            "the role {}.{key} has in the controller's inverse kinematics",
                            c.name
                        ),
                    };
                }
                all.push(i);
            }
        }
        self.radius(c, "kinematics.wheels_radius", &all)?;
        for key in [
            "kinematics.wheels_k",
            "kinematics.sum_of_robot_center_projection_on_X_Y_axis",
        ] {
            let Some(yaml) = c.number(key, self.file)? else {
                continue;
            };
            if all.is_empty() {
                continue;
            }
            let k = |ws: &[Wheel]| {
                all.iter()
                    .map(|&i| ws[i].x.abs() + ws[i].y.abs())
                    .sum::<f64>()
                    / all.len() as f64
            };
            let urdf = k(self.wheels);
            self.warnings.extend(
                Check {
                    controller: &c.name,
                    key,
                    yaml,
                    urdf,
                    what: "|x| + |y| of the wheels (their <origin>)",
                }
                .warning(),
            );
            let scale = yaml / urdf;
            if (scale - 1.0).abs() < 1e-12 {
                continue;
            }
            for &i in &all {
                let w = &mut self.wheels[i];
                w.x *= scale;
                w.y *= scale;
                w.position_from.push(format!("{}.{key}", c.name));
            }
        }
        for axis in ["x", "y", "theta"] {
            let key = format!("kinematics.base_frame_offset.{axis}");
            if c.number(&key, self.file)?.is_some_and(|v| v != 0.0) {
                self.warnings.push(format!(
                    "`{}.{key}` is not zero; the model's reference point is the base link's origin, not the controller's offset frame",
                    c.name
                ));
            }
        }
        Ok(())
    }
}
