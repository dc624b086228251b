//! A chassis model file from a robot's URDF and, optionally, its
//! ros2_control parameters (`chassis import`, cli.md): the wheels found in
//! the joint tree below the base link, the body summed over the links'
//! inertials, the controllers' joints and geometry, written in the model
//! language's Cartesian form with each value's source in a comment.
//!
//! The pipeline is one small module a step: [`urdf`] reads the XML,
//! [`tree`] composes each joint's `<origin>` down from the base link,
//! [`wheels`] finds the rolling and steering joints and the ball casters,
//! [`body`] sums the inertials, [`controllers`] reads the YAML and checks
//! its geometry, [`write`] writes the model.
//!
//! ```
//! use chassis_import::{import, Options, Source};
//!
//! // Two wheels on an axle 0.3 m long, their joints turning about +y and -y.
//! let urdf = r#"<robot name="two_wheels">
//!   <link name="base_link">
//!     <inertial><mass value="2"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0.05"/></inertial>
//!   </link>
//!   <link name="left"><collision><geometry><cylinder radius="0.05" length="0.02"/></geometry></collision></link>
//!   <link name="right"><collision><geometry><cylinder radius="0.05" length="0.02"/></geometry></collision></link>
//!   <joint name="left_joint" type="continuous"><parent link="base_link"/><child link="left"/>
//!     <origin xyz="0 0.15 0"/><axis xyz="0 1 0"/></joint>
//!   <joint name="right-joint" type="continuous"><parent link="base_link"/><child link="right"/>
//!     <origin xyz="0 -0.15 0"/><axis xyz="0 -1 0"/></joint>
//! </robot>"#;
//! let imported = import(Source { text: urdf, file: "two.urdf" }, &Options::default())?;
//! // The joint `right-joint` is the wheel `right_joint`; turning about -y, its
//! // positive rotation rolls the robot backwards: yaw = pi.
//! assert!(imported.model.contains("right_joint: fixed { x = 0, y = -0.15, yaw = pi, radius = 0.05 }"));
//! // The file is a model: it derives the differential drive's class (2,0).
//! let model = model_dsl::parse_str(&imported.model).unwrap();
//! let derivation = model_dsl::derive(&model).unwrap();
//! assert_eq!(derivation.mobility.class, (2, 0));
//! // base_link holds all the mass; the wheels' links have none, and a warning says so.
//! assert!(imported.warnings.iter().any(|w| w.contains("`left`, `right`")));
//! # Ok::<(), chassis_import::Error>(())
//! ```

pub mod body;
pub mod controllers;
mod error;
pub mod tree;
pub mod urdf;
pub mod wheels;
pub mod write;

pub use error::{quoted, Error, ErrorKind, Pos};
use wheels::Kind;

/// A file's text and the name errors give it.
#[derive(Clone, Copy, Debug)]
pub struct Source<'a> {
    pub text: &'a str,
    pub file: &'a str,
}

/// What the URDF does not say.
#[derive(Clone, Debug, Default)]
pub struct Options<'a> {
    /// The ros2_control parameters file.
    pub controllers: Option<Source<'a>>,
    /// The base link (default `base_link`, else `base_footprint`).
    pub base: Option<&'a str>,
    /// Wheels (by joint or wheel name) to make Swedish, with their rollers' angle.
    pub swedish: Vec<(String, f64)>,
}

/// What the importer found: the robot the model file describes.
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    /// The URDF's robot name made an identifier (`UpperCamelCase`).
    pub name: String,
    pub urdf_name: String,
    pub urdf_file: String,
    pub controllers_file: Option<String>,
    pub base: String,
    pub wheels: Vec<wheels::Wheel>,
    pub body: Option<body::Body>,
}

/// An import: the robot, its model file's text, and the warnings for stderr.
#[derive(Clone, Debug)]
pub struct Import {
    pub robot: Robot,
    pub model: String,
    pub warnings: Vec<String>,
}

/// The URDF's robot name as a model's: words capitalised, the rest dropped.
fn robot_name(urdf_name: &str) -> String {
    let name: String = urdf_name
        .split(|c: char| !c.is_ascii_alphanumeric())
        .filter(|w| !w.is_empty())
        .map(|w| {
            let mut c = w.chars();
            c.next()
                .map(|f| f.to_ascii_uppercase().to_string() + c.as_str())
                .unwrap_or_default()
        })
        .collect();
    match name.chars().next() {
        Some(c) if c.is_ascii_alphabetic() => name,
        _ => format!("Robot{name}"),
    }
}

/// Imports a URDF (and the options' controllers) into a model.
pub fn import(urdf_source: Source, options: &Options) -> Result<Import, Error> {
    let file = urdf_source.file;
    let urdf = urdf::parse(urdf_source.text, file)?;
    let tree = tree::Tree::new(&urdf, options.base, file)?;
    let (mut wheels, mut warnings) = wheels::find(&urdf, &tree, file)?;
    let controllers = match options.controllers {
        Some(c) => controllers::parse(c.text, c.file)?,
        None => Vec::new(),
    };
    // Named actuation replaces the default that every rolling joint drives.
    let names_wheels = controllers.iter().any(controllers::names_wheels);
    if !urdf.commanded.is_empty() || names_wheels {
        for w in wheels.iter_mut().filter(|w| w.kind != Kind::Spherical) {
            w.actuated = urdf.commanded.contains(&w.joint);
            w.actuated_from = if w.actuated {
                format!(
                    "<ros2_control> <joint name=\"{}\"> <command_interface>",
                    w.joint
                )
            } else {
                "neither <ros2_control> nor a controller commands it".into()
            };
        }
    } else {
        for w in wheels.iter_mut().filter(|w| w.kind != Kind::Spherical) {
            w.actuated = !matches!(w.kind, Kind::Castor { .. });
        }
    }
    let joints: Vec<String> = urdf.joints.iter().map(|j| j.name.clone()).collect();
    if let Some(c) = options.controllers {
        warnings.extend(controllers::apply(
            &controllers,
            &mut wheels,
            &joints,
            c.file,
        )?);
    }
    let rolling: Vec<String> = wheels
        .iter()
        .filter(|w| w.kind != Kind::Spherical)
        .map(|w| w.joint.clone())
        .collect();
    for (asked, gamma) in &options.swedish {
        let w = wheels
            .iter_mut()
            .find(|w| (w.joint == *asked || w.name == *asked) && w.kind != Kind::Spherical)
            .ok_or_else(|| Error {
                file: file.to_string(),
                at: None,
                kind: Box::new(ErrorKind::UnknownSwedish {
                    wheel: asked.clone(),
                    wheels: rolling.clone(),
                }),
            })?;
        let yaw = match w.kind {
            Kind::Fixed { yaw } | Kind::Swedish { yaw, .. } => yaw,
            _ => w.rolling_yaw(),
        };
        w.kind = Kind::Swedish {
            yaw,
            gamma: *gamma,
            gamma_from: "the roller angle asked for".into(),
        };
    }
    if let Some(w) = wheels.iter().find(|w| w.radius.is_none()) {
        return Err(Error {
            file: file.to_string(),
            at: urdf.joints.iter().find(|j| j.name == w.joint).map(|j| j.at),
            kind: Box::new(ErrorKind::NoRadius {
                joint: w.joint.clone(),
                link: w.link.clone(),
            }),
        });
    }
    let body = body::sum(&urdf, &tree);
    match &body {
        Some(b) if !b.massless.is_empty() => warnings.push(format!(
            "links without <inertial>, counted as massless: {}",
            quoted(&b.massless)
        )),
        Some(_) => {}
        None => warnings.push(
            "no link has an <inertial> mass; the model has no body block and cannot be simulated until one is added"
                .into(),
        ),
    }
    let robot = Robot {
        name: robot_name(&urdf.name),
        urdf_name: urdf.name.clone(),
        urdf_file: file.to_string(),
        controllers_file: options.controllers.map(|c| c.file.to_string()),
        base: tree.base.clone(),
        wheels,
        body,
    };
    let model = write::model(&robot);
    Ok(Import {
        robot,
        model,
        warnings,
    })
}
