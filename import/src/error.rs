//! The importer's errors: typed values naming the file, the line and column
//! and the element, joint or key at fault, worded for any caller.

use std::fmt;

/// A line and column (1-based) in a URDF or YAML file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Pos {
    pub line: u32,
    pub col: u32,
}

/// Why a URDF and its controllers could not be made a model.
#[derive(Clone, Debug, PartialEq)]
pub struct Error {
    /// The file at fault, as the caller named it.
    pub file: String,
    /// Where in it, when a position is known.
    pub at: Option<Pos>,
    /// Boxed: an `Err` stays small on the paths that succeed.
    pub kind: Box<ErrorKind>,
}

/// What is wrong.
#[derive(Clone, Debug, PartialEq)]
pub enum ErrorKind {
    /// XML that is not well-formed, in the XML parser's words.
    Xml(String),
    /// A xacro file (`xacro:` elements or `${..}` values), not its expansion.
    Xacro,
    /// The root element is not `<robot>`.
    NotRobot { root: String },
    /// An element without an attribute the URDF requires.
    MissingAttribute {
        element: String,
        attribute: &'static str,
    },
    /// An attribute whose value is not the numbers it must be.
    BadNumber {
        element: String,
        attribute: &'static str,
        value: String,
        count: usize,
    },
    /// A joint type the URDF does not have.
    JointType { joint: String, value: String },
    /// Two links or two joints of one name.
    Duplicate { what: &'static str, name: String },
    /// A joint whose parent or child is no link of the URDF.
    MissingLink {
        joint: String,
        role: &'static str,
        link: String,
    },
    /// A link reached twice, or a chain of joints that closes on itself.
    Loop { link: String, joints: Vec<String> },
    /// More than one link without a parent.
    Roots { roots: Vec<String> },
    /// The base link asked for, or none of the usual names.
    NoBase {
        asked: Option<String>,
        links: Vec<String>,
    },
    /// No rolling joint and no sphere below the base link.
    NoWheel { base: String },
    /// A wheel whose radius neither its link's geometry nor the controllers give.
    NoRadius { joint: String, link: String },
    /// Two wheels whose identifiers coincide.
    SameName {
        first: String,
        second: String,
        name: String,
    },
    /// YAML that does not parse.
    Yaml(String),
    /// A controller key of the wrong type.
    YamlValue {
        controller: String,
        key: String,
        expected: &'static str,
    },
    /// A controller naming a joint the URDF lacks.
    YamlJoint {
        controller: String,
        key: String,
        joint: String,
        known: Vec<String>,
    },
    /// A controller naming a joint that is no wheel.
    NotAWheel {
        controller: String,
        key: String,
        joint: String,
        wheels: Vec<String>,
    },
    /// A Swedish wheel asked for by a name that is no wheel.
    UnknownSwedish { wheel: String, wheels: Vec<String> },
}

/// `` `a`, `b`, `c` ``.
pub fn quoted(names: &[String]) -> String {
    let v: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
    if v.is_empty() {
        "none".into()
    } else {
        v.join(", ")
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.at {
            Some(p) => write!(f, "{}:{}:{}: ", self.file, p.line, p.col)?,
            None => write!(f, "{}: ", self.file)?,
        }
        write!(f, "{}", self.kind)
    }
}

impl fmt::Display for ErrorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ErrorKind::Xml(m) => write!(f, "not well-formed XML: {m}"),
            ErrorKind::Xacro => write!(
                f,
                "this is a xacro file, not a URDF; expand it first: `xacro FILE.urdf.xacro > FILE.urdf`"
            ),
            ErrorKind::NotRobot { root } => {
                write!(f, "the root element is `<{root}>`; a URDF's is `<robot>`")
            }
            ErrorKind::MissingAttribute { element, attribute } => {
                write!(f, "`<{element}>` has no `{attribute}` attribute")
            }
            ErrorKind::BadNumber {
                element,
                attribute,
                value,
                count,
            } => write!(
                f,
                "`<{element} {attribute}=\"{value}\">`: expected {count} number{}",
                if *count == 1 { "" } else { "s" }
            ),
            ErrorKind::JointType { joint, value } => write!(
                f,
                "joint `{joint}` has type `{value}`; a URDF joint is `revolute`, `continuous`, `prismatic`, `fixed`, `floating` or `planar`"
            ),
            ErrorKind::Duplicate { what, name } => write!(f, "a second {what} named `{name}`"),
            ErrorKind::MissingLink { joint, role, link } => write!(
                f,
                "joint `{joint}` names {role} link `{link}`, which the URDF does not define"
            ),
            ErrorKind::Loop { link, joints } => write!(
                f,
                "the joints {} close a loop at link `{link}`; a URDF is a tree",
                quoted(joints)
            ),
            ErrorKind::Roots { roots } => write!(
                f,
                "links {} have no parent; a URDF is one tree",
                quoted(roots)
            ),
            ErrorKind::NoBase { asked: Some(b), links } => write!(
                f,
                "there is no link `{b}` to take as the base; links: {}",
                quoted(links)
            ),
            ErrorKind::NoBase { asked: None, links } => write!(
                f,
                "no link `base_link` or `base_footprint`; name the base link (links: {})",
                quoted(links)
            ),
            ErrorKind::NoWheel { base } => write!(
                f,
                "no wheel below `{base}`: no `continuous` or `revolute` joint with a horizontal axis, and no sphere"
            ),
            ErrorKind::NoRadius { joint, link } => write!(
                f,
                "wheel joint `{joint}`: its link `{link}` has no `<cylinder>` or `<sphere>` in `<collision>` or `<visual>`, and no controller gives its radius; add `<collision><geometry><cylinder radius=\"..\" length=\"..\"/></geometry></collision>`"
            ),
            ErrorKind::SameName {
                first,
                second,
                name,
            } => write!(
                f,
                "joints `{first}` and `{second}` both become the wheel name `{name}`; rename one"
            ),
            ErrorKind::Yaml(m) => write!(f, "not valid YAML: {m}"),
            ErrorKind::YamlValue {
                controller,
                key,
                expected,
            } => write!(f, "`{controller}.{key}` must be {expected}"),
            ErrorKind::YamlJoint {
                controller,
                key,
                joint,
                known,
            } => write!(
                f,
                "`{controller}.{key}` names joint `{joint}`, which the URDF does not have; its joints: {}",
                quoted(known)
            ),
            ErrorKind::NotAWheel {
                controller,
                key,
                joint,
                wheels,
            } => write!(
                f,
                "`{controller}.{key}` names joint `{joint}`, which is no wheel's rolling joint; wheels: {}",
                quoted(wheels)
            ),
            ErrorKind::UnknownSwedish { wheel, wheels } => write!(
                f,
                "no wheel `{wheel}` to make Swedish; wheels: {}",
                quoted(wheels)
            ),
        }
    }
}

impl std::error::Error for Error {}
