//! Wheels found in the joint tree below the base link: a turning joint with
//! a horizontal axis rolls a wheel; a vertical-axis joint above it steers
//! it (`steered` when its axis passes through the wheel's centre, a
//! `castor` otherwise); a sphere hung on no rolling joint is a ball caster.

use crate::error::{Error, ErrorKind};
use crate::tree::Tree;
use crate::urdf::{Geometry, Joint, Link, Urdf};
use nalgebra::Vector3;

/// How far from horizontal or vertical (the sine of the angle) an axis may
/// be and still count as such: rounding in a URDF's `rpy`, not a tilt.
const AXIS_TOLERANCE: f64 = 1e-3;
/// Horizontal distances below this (metres) are zero: a steering axis this
/// close to a wheel's centre passes through it.
const OFFSET_TOLERANCE: f64 = 1e-6;

/// A wheel's kind, as model-language.md has them.
#[derive(Clone, Debug, PartialEq)]
pub enum Kind {
    /// `yaw`: the direction the joint's positive rotation rolls the robot.
    Fixed {
        yaw: f64,
    },
    /// Turned about a vertical axis through its centre by `steering`.
    Steered {
        steering: String,
    },
    /// Turned about a vertical axis at `x, y` by `steering`, its centre `d`
    /// behind the axis (negative: ahead).
    Castor {
        steering: String,
        d: f64,
    },
    /// `gamma`: the rollers' angle, from `gamma_from`.
    Swedish {
        yaw: f64,
        gamma: f64,
        gamma_from: String,
    },
    Spherical,
}

/// One wheel: where it is, what it is, and where each value came from.
#[derive(Clone, Debug, PartialEq)]
pub struct Wheel {
    /// The joint's name made an identifier: the model's wheel name.
    pub name: String,
    /// The URDF joint that rolls it (a ball caster: that fixes it).
    pub joint: String,
    /// The wheel's link.
    pub link: String,
    pub kind: Kind,
    /// The centre (a castor: the steering axis) in the base frame, on the ground.
    pub x: f64,
    pub y: f64,
    /// The controller keys that moved `x, y` from the URDF's position.
    pub position_from: Vec<String>,
    /// The turning axis in the base frame (a ball caster: zero).
    pub axis: Vector3<f64>,
    /// The joint's `<axis xyz>` as written.
    pub axis_text: String,
    pub radius: Option<f64>,
    /// Where the radius came from.
    pub radius_from: String,
    pub actuated: bool,
    /// Why it is or is not actuated.
    pub actuated_from: String,
}

impl Wheel {
    /// The direction (counter-clockwise from the robot's x axis) in which
    /// the joint's positive rotation rolls the robot: the centre moves at
    /// `omega axis x (r e_z)`, along `axis x e_z`.
    pub fn rolling_yaw(&self) -> f64 {
        let d = self.axis.cross(&Vector3::z());
        // in (-pi, pi]: `atan2(-0, -1)` is -pi
        let yaw = d.y.atan2(d.x);
        if yaw <= -std::f64::consts::PI + 1e-12 {
            yaw + 2.0 * std::f64::consts::PI
        } else {
            yaw
        }
    }

    /// The rolling direction's unit vector on the ground.
    fn rolling_direction(&self) -> (f64, f64) {
        let yaw = self.rolling_yaw();
        (yaw.cos(), yaw.sin())
    }
}

/// `name` made an identifier: characters outside `[A-Za-z0-9_]` become
/// `_`, a leading digit or a Rust keyword gets a `_` more.
pub fn identifier(name: &str) -> String {
    let mut id: String = name
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    if id.is_empty() || id.starts_with(|c: char| c.is_ascii_digit()) {
        id.insert(0, '_');
    }
    if KEYWORDS.contains(&id.as_str()) {
        id.push('_');
    }
    id
}

/// Rust's keywords, which the model language (Rust tokens) cannot take as names.
const KEYWORDS: &[&str] = &[
    "as", "async", "await", "break", "const", "continue", "crate", "dyn", "else", "enum", "extern",
    "false", "fn", "for", "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut", "pub",
    "ref", "return", "self", "Self", "static", "struct", "super", "trait", "true", "type",
    "unsafe", "use", "where", "while", "abstract", "become", "box", "do", "final", "macro",
    "override", "priv", "try", "typeof", "unsized", "virtual", "yield", "_",
];

/// The first cylinder or sphere of `link` (collision before visual), with
/// the element it came from.
fn radius_of(link: &Link) -> Option<(f64, String)> {
    link.shapes.first().map(|s| {
        let (radius, shape) = match s.geometry {
            Geometry::Cylinder { radius } => (radius, "cylinder"),
            Geometry::Sphere { radius } => (radius, "sphere"),
        };
        (
            radius,
            format!(
                "<link name=\"{}\"> <{}> <{shape} radius>",
                link.name,
                s.source.element()
            ),
        )
    })
}

/// Every wheel below the base link, in the URDF's joint order. Radii are
/// left `None` where the link has no shape (the controllers may give them).
pub fn find(urdf: &Urdf, tree: &Tree, file: &str) -> Result<(Vec<Wheel>, Vec<String>), Error> {
    let link = |name: &str| {
        urdf.links
            .iter()
            .find(|l| l.name == name)
            .expect("the tree checked every joint's links")
    };
    let mut wheels: Vec<Wheel> = Vec::new();
    let mut notes = Vec::new();
    let rolling = |j: &Joint| {
        j.kind.turns() && {
            let a = tree.frame(&j.child).rotation * j.axis.normalize();
            a.z.abs() < AXIS_TOLERANCE
        }
    };
    let vertical = |j: &Joint| {
        j.kind.turns() && {
            let a = tree.frame(&j.child).rotation * j.axis.normalize();
            a.z.abs() > 1.0 - AXIS_TOLERANCE
        }
    };
    for j in &urdf.joints {
        // the joint that holds the base link up is not below it
        let Some(chain) = tree.chain_to_base(urdf, &j.child).filter(|c| !c.is_empty()) else {
            continue;
        };
        let frame = tree.frame(&j.child);
        let child = link(&j.child);
        let (x, y) = (frame.translation.x, frame.translation.y);
        let radius = radius_of(child);
        if rolling(j) {
            let axis = frame.rotation * j.axis.normalize();
            let mut wheel = Wheel {
                name: identifier(&j.name),
                joint: j.name.clone(),
                link: j.child.clone(),
                kind: Kind::Fixed { yaw: 0.0 },
                x,
                y,
                position_from: Vec::new(),
                axis,
                axis_text: j.axis_text.clone(),
                radius: radius.as_ref().map(|r| r.0),
                radius_from: radius.map(|r| r.1).unwrap_or_default(),
                actuated: true,
                actuated_from: String::new(),
            };
            wheel.kind = match chain[1..].iter().find(|s| vertical(s)) {
                None => Kind::Fixed {
                    yaw: wheel.rolling_yaw(),
                },
                Some(s) => {
                    let axis_at = tree.frame(&s.child).translation;
                    let (ox, oy) = (x - axis_at.x, y - axis_at.y);
                    if ox.hypot(oy) < OFFSET_TOLERANCE {
                        if wheel.rolling_yaw().cos() < 0.0 {
                            notes.push(format!(
                                "steered wheel `{}`: joint `{}` rolls the robot backwards when it turns positively, straight ahead; `theta_{}` is the negative of its angle",
                                wheel.name, j.name, wheel.name
                            ));
                        }
                        Kind::Steered {
                            steering: s.name.clone(),
                        }
                    } else {
                        let (dx, dy) = wheel.rolling_direction();
                        let lateral = ox * dy - oy * dx;
                        if lateral.abs() > 1e-3 {
                            notes.push(format!(
                                "castor `{}`: its wheel is {:.4} m beside the plane of joint `{}`'s axis; the model keeps only the trailing offset",
                                j.name, lateral.abs(), s.name
                            ));
                        }
                        wheel.x = axis_at.x;
                        wheel.y = axis_at.y;
                        Kind::Castor {
                            steering: s.name.clone(),
                            d: -(ox * dx + oy * dy),
                        }
                    }
                }
            };
            wheels.push(wheel);
        } else if let Some((radius, from)) = radius
            .filter(|_| !vertical(j))
            .filter(|_| matches!(child.shapes[0].geometry, Geometry::Sphere { .. }))
            .filter(|_| !chain.iter().any(|c| rolling(c)))
        {
            let centre = frame * nalgebra::Point3::from(child.shapes[0].origin.translation.vector);
            wheels.push(Wheel {
                name: identifier(&j.name),
                joint: j.name.clone(),
                link: j.child.clone(),
                kind: Kind::Spherical,
                x: centre.x,
                y: centre.y,
                position_from: Vec::new(),
                axis: Vector3::zeros(),
                axis_text: String::new(),
                radius: Some(radius),
                radius_from: from,
                actuated: false,
                actuated_from: "a ball caster is passive".into(),
            });
        }
    }
    if wheels.is_empty() {
        return Err(Error {
            file: file.to_string(),
            at: urdf
                .links
                .iter()
                .find(|l| l.name == tree.base)
                .map(|l| l.at),
            kind: Box::new(ErrorKind::NoWheel {
                base: tree.base.clone(),
            }),
        });
    }
    for (i, w) in wheels.iter().enumerate() {
        if let Some(other) = wheels[..i].iter().find(|o| o.name == w.name) {
            return Err(Error {
                file: file.to_string(),
                at: urdf.joints.iter().find(|j| j.name == w.joint).map(|j| j.at),
                kind: Box::new(ErrorKind::SameName {
                    first: other.joint.clone(),
                    second: w.joint.clone(),
                    name: w.name.clone(),
                }),
            });
        }
    }
    Ok((wheels, notes))
}
