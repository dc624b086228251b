//! A URDF read into links and joints, each with its position in the file.
//! Only what a wheeled base's model needs is kept: joint origins, types and
//! axes, the links' inertials and their cylinders and spheres, and which
//! joints the `<ros2_control>` block commands.

use crate::error::{Error, ErrorKind, Pos};
use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};
use roxmltree::{Document, Node};
use std::collections::BTreeSet;

/// The namespace xacro's elements live in.
const XACRO_NS: &str = "http://www.ros.org/wiki/xacro";

/// A parsed URDF.
#[derive(Clone, Debug)]
pub struct Urdf {
    pub name: String,
    pub links: Vec<Link>,
    pub joints: Vec<Joint>,
    /// Joints with a `<command_interface>` in a `<ros2_control>` block.
    pub commanded: BTreeSet<String>,
}

#[derive(Clone, Debug)]
pub struct Link {
    pub name: String,
    pub at: Pos,
    pub inertial: Option<Inertial>,
    /// `<collision>` shapes first, then `<visual>` ones.
    pub shapes: Vec<Shape>,
}

/// `<inertial>`: mass, and the inertia tensor in the frame of `origin`.
#[derive(Clone, Debug)]
pub struct Inertial {
    pub origin: Isometry3<f64>,
    pub mass: f64,
    pub inertia: Matrix3<f64>,
}

/// Where a shape was found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    Collision,
    Visual,
}

impl Source {
    pub fn element(self) -> &'static str {
        match self {
            Source::Collision => "collision",
            Source::Visual => "visual",
        }
    }
}

/// A `<cylinder>` or `<sphere>` of a link (other geometry says nothing of a wheel).
#[derive(Clone, Debug)]
pub struct Shape {
    pub source: Source,
    pub origin: Isometry3<f64>,
    pub geometry: Geometry,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Geometry {
    Cylinder { radius: f64 },
    Sphere { radius: f64 },
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointType {
    Revolute,
    Continuous,
    Prismatic,
    Fixed,
    Floating,
    Planar,
}

impl JointType {
    /// A joint that turns about its axis.
    pub fn turns(self) -> bool {
        matches!(self, JointType::Revolute | JointType::Continuous)
    }
}

#[derive(Clone, Debug)]
pub struct Joint {
    pub name: String,
    pub at: Pos,
    pub kind: JointType,
    pub parent: String,
    pub child: String,
    /// The child's frame in the parent's.
    pub origin: Isometry3<f64>,
    /// The axis in the joint's (the child's) frame, as written.
    pub axis: Vector3<f64>,
    /// `<axis xyz>` as written, for the model's comments.
    pub axis_text: String,
}

/// Reads URDF text; errors name `file`.
pub fn parse(text: &str, file: &str) -> Result<Urdf, Error> {
    let err = |at: Option<Pos>, kind| Error {
        file: file.to_string(),
        at,
        kind: Box::new(kind),
    };
    let doc = Document::parse(text).map_err(|e| {
        let p = e.pos();
        let at = Some(Pos {
            line: p.row,
            col: p.col,
        });
        // An undeclared `xacro:` prefix is how an unexpanded file usually fails.
        if text.contains("<xacro:") {
            err(at, ErrorKind::Xacro)
        } else {
            err(at, ErrorKind::Xml(e.to_string()))
        }
    })?;
    let pos = |n: Node| {
        let p = doc.text_pos_at(n.range().start);
        Some(Pos {
            line: p.row,
            col: p.col,
        })
    };
    if let Some(n) = doc.descendants().find(|n| is_xacro(n)) {
        return Err(err(pos(n), ErrorKind::Xacro));
    }
    let root = doc.root_element();
    if root.tag_name().name() != "robot" {
        return Err(err(
            pos(root),
            ErrorKind::NotRobot {
                root: root.tag_name().name().to_string(),
            },
        ));
    }
    let cx = Cx { file, doc: &doc };
    let mut links: Vec<Link> = Vec::new();
    let mut joints: Vec<Joint> = Vec::new();
    let mut commanded = BTreeSet::new();
    for n in root.children().filter(Node::is_element) {
        match n.tag_name().name() {
            "link" => {
                let link = cx.link(n)?;
                if links.iter().any(|l| l.name == link.name) {
                    return Err(cx.error(
                        n,
                        ErrorKind::Duplicate {
                            what: "link",
                            name: link.name,
                        },
                    ));
                }
                links.push(link);
            }
            "joint" => {
                let joint = cx.joint(n)?;
                if joints.iter().any(|j| j.name == joint.name) {
                    return Err(cx.error(
                        n,
                        ErrorKind::Duplicate {
                            what: "joint",
                            name: joint.name,
                        },
                    ));
                }
                joints.push(joint);
            }
            "ros2_control" => {
                for j in n.children().filter(|c| c.has_tag_name("joint")) {
                    if j.children().any(|c| c.has_tag_name("command_interface")) {
                        commanded.insert(cx.attribute(j, "name")?.to_string());
                    }
                }
            }
            _ => {}
        }
    }
    Ok(Urdf {
        name: root.attribute("name").unwrap_or("Imported").to_string(),
        links,
        joints,
        commanded,
    })
}

/// An element of xacro's, or an attribute holding a `${..}` expression.
fn is_xacro(n: &Node) -> bool {
    n.is_element()
        && (n.tag_name().namespace() == Some(XACRO_NS)
            || n.attributes().any(|a| a.value().contains("${")))
}

struct Cx<'a, 'input> {
    file: &'a str,
    doc: &'a Document<'input>,
}

impl Cx<'_, '_> {
    fn pos(&self, n: Node) -> Pos {
        let p = self.doc.text_pos_at(n.range().start);
        Pos {
            line: p.row,
            col: p.col,
        }
    }

    fn error(&self, n: Node, kind: ErrorKind) -> Error {
        Error {
            file: self.file.to_string(),
            at: Some(self.pos(n)),
            kind: Box::new(kind),
        }
    }

    fn attribute<'n>(&self, n: Node<'n, '_>, attribute: &'static str) -> Result<&'n str, Error> {
        n.attribute(attribute).ok_or_else(|| {
            self.error(
                n,
                ErrorKind::MissingAttribute {
                    element: n.tag_name().name().to_string(),
                    attribute,
                },
            )
        })
    }

    /// `count` numbers in `attribute`, or `default` when it is absent.
    fn numbers(
        &self,
        n: Node,
        attribute: &'static str,
        count: usize,
        default: Option<&[f64]>,
    ) -> Result<Vec<f64>, Error> {
        let text = match (n.attribute(attribute), default) {
            (Some(t), _) => t,
            (None, Some(d)) => return Ok(d.to_vec()),
            (None, None) => self.attribute(n, attribute)?,
        };
        let values: Option<Vec<f64>> = text
            .split_whitespace()
            .map(|v| v.parse::<f64>().ok().filter(|v| v.is_finite()))
            .collect();
        match values {
            Some(v) if v.len() == count => Ok(v),
            _ => Err(self.error(
                n,
                ErrorKind::BadNumber {
                    element: n.tag_name().name().to_string(),
                    attribute,
                    value: text.to_string(),
                    count,
                },
            )),
        }
    }

    /// An `<origin xyz rpy>` child of `n` (identity when absent); `rpy` is
    /// roll about x, pitch about y, yaw about z, in fixed axes.
    fn origin(&self, n: Node) -> Result<Isometry3<f64>, Error> {
        let Some(o) = n.children().find(|c| c.has_tag_name("origin")) else {
            return Ok(Isometry3::identity());
        };
        let xyz = self.numbers(o, "xyz", 3, Some(&[0.0; 3]))?;
        let rpy = self.numbers(o, "rpy", 3, Some(&[0.0; 3]))?;
        Ok(Isometry3::from_parts(
            Translation3::new(xyz[0], xyz[1], xyz[2]),
            UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
        ))
    }

    fn link(&self, n: Node) -> Result<Link, Error> {
        let name = self.attribute(n, "name")?.to_string();
        let inertial = match n.children().find(|c| c.has_tag_name("inertial")) {
            None => None,
            Some(i) => {
                let mass = match i.children().find(|c| c.has_tag_name("mass")) {
                    Some(m) => self.numbers(m, "value", 1, None)?[0],
                    None => 0.0,
                };
                let inertia = match i.children().find(|c| c.has_tag_name("inertia")) {
                    None => Matrix3::zeros(),
                    Some(t) => {
                        let get = |a| self.numbers(t, a, 1, Some(&[0.0])).map(|v| v[0]);
                        let (xx, xy, xz) = (get("ixx")?, get("ixy")?, get("ixz")?);
                        let (yy, yz, zz) = (get("iyy")?, get("iyz")?, get("izz")?);
                        Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz)
                    }
                };
                Some(Inertial {
                    origin: self.origin(i)?,
                    mass,
                    inertia,
                })
            }
        };
        let mut shapes = Vec::new();
        for source in [Source::Collision, Source::Visual] {
            for s in n.children().filter(|c| c.has_tag_name(source.element())) {
                let Some(g) = s.children().find(|c| c.has_tag_name("geometry")) else {
                    continue;
                };
                for shape in g.children().filter(Node::is_element) {
                    let geometry = match shape.tag_name().name() {
                        "cylinder" => Geometry::Cylinder {
                            radius: self.numbers(shape, "radius", 1, None)?[0],
                        },
                        "sphere" => Geometry::Sphere {
                            radius: self.numbers(shape, "radius", 1, None)?[0],
                        },
                        _ => continue,
                    };
                    shapes.push(Shape {
                        source,
                        origin: self.origin(s)?,
                        geometry,
                    });
                }
            }
        }
        Ok(Link {
            name,
            at: self.pos(n),
            inertial,
            shapes,
        })
    }

    fn joint(&self, n: Node) -> Result<Joint, Error> {
        let name = self.attribute(n, "name")?.to_string();
        let kind = match self.attribute(n, "type")? {
            "revolute" => JointType::Revolute,
            "continuous" => JointType::Continuous,
            "prismatic" => JointType::Prismatic,
            "fixed" => JointType::Fixed,
            "floating" => JointType::Floating,
            "planar" => JointType::Planar,
            other => {
                return Err(self.error(
                    n,
                    ErrorKind::JointType {
                        joint: name,
                        value: other.to_string(),
                    },
                ))
            }
        };
        let link_of = |role: &'static str| -> Result<String, Error> {
            let e = n.children().find(|c| c.has_tag_name(role)).ok_or_else(|| {
                self.error(
                    n,
                    ErrorKind::MissingAttribute {
                        element: format!("joint name=\"{name}\"> <{role}"),
                        attribute: "link",
                    },
                )
            })?;
            Ok(self.attribute(e, "link")?.to_string())
        };
        let (axis, axis_text) = match n.children().find(|c| c.has_tag_name("axis")) {
            Some(a) => (
                self.numbers(a, "xyz", 3, Some(&[1.0, 0.0, 0.0]))?,
                a.attribute("xyz").unwrap_or("1 0 0").to_string(),
            ),
            None => (vec![1.0, 0.0, 0.0], "1 0 0".to_string()),
        };
        Ok(Joint {
            at: self.pos(n),
            kind,
            parent: link_of("parent")?,
            child: link_of("child")?,
            origin: self.origin(n)?,
            axis: Vector3::new(axis[0], axis[1], axis[2]),
            axis_text,
            name,
        })
    }
}
