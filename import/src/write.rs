//! The model file (model-language.md, its Cartesian form), every value
//! with a comment naming the URDF element or YAML key it came from.

use crate::wheels::{Kind, Wheel};
use crate::Robot;
use std::f64::consts::PI;
use std::fmt::Write;

/// The natural frequency (1/s) of the wheel loops the importer chooses:
/// `m/n s^2 + kp s + ki` with a double pole at `-OMEGA`.
const OMEGA: f64 = 10.0;
/// The acceleration (m/s^2) the chosen force limit allows each wheel's share of the mass.
const ACCELERATION: f64 = 2.0;

/// `v` with twelve significant digits, the shortest decimal that reads
/// back as that: the rounding of composed transforms (`0.15000000000000002`)
/// is not the URDF's.
pub fn number(v: f64) -> String {
    let rounded: f64 = format!("{v:.11e}").parse().unwrap_or(v);
    if rounded == 0.0 {
        "0".into()
    } else {
        format!("{rounded}")
    }
}

/// An angle as a multiple of `pi/4` where it is one (to 1e-9 rad), else
/// its number: a URDF's `1.5708` is the quarter turn it means.
pub fn angle(v: f64) -> String {
    let quarters = v / (PI / 4.0);
    let k = quarters.round();
    if (quarters - k).abs() * PI / 4.0 > 1e-9 {
        return number(v);
    }
    let k = k as i64;
    let (num, den) = match k % 4 {
        0 => (k / 4, 1),
        2 | -2 => (k / 2, 2),
        _ => (k, 4),
    };
    let sign = if num < 0 { "-" } else { "" };
    let times = match num.abs() {
        0 => return "0".into(),
        1 => String::new(),
        n => format!("{n}*"),
    };
    let over = if den == 1 {
        String::new()
    } else {
        format!("/{den}")
    };
    format!("{sign}{times}pi{over}")
}

/// The model language's keys of one wheel, in the order written.
pub fn entries(w: &Wheel) -> Vec<(&'static str, String)> {
    let mut e = vec![("x", number(w.x)), ("y", number(w.y))];
    match &w.kind {
        Kind::Fixed { yaw } => e.push(("yaw", angle(*yaw))),
        Kind::Swedish { yaw, gamma, .. } => {
            e.push(("yaw", angle(*yaw)));
            e.push(("gamma", angle(*gamma)));
        }
        Kind::Castor { d, .. } => e.push(("d", number(*d))),
        Kind::Steered { .. } | Kind::Spherical => {}
    }
    e.push((
        "radius",
        number(w.radius.expect("every wheel has its radius by now")),
    ));
    let default = matches!(
        w.kind,
        Kind::Fixed { .. } | Kind::Steered { .. } | Kind::Swedish { .. }
    );
    if w.actuated != default {
        e.push(("actuated", w.actuated.to_string()));
    }
    e
}

/// The kind's keyword.
pub fn keyword(kind: &Kind) -> &'static str {
    match kind {
        Kind::Fixed { .. } => "fixed",
        Kind::Steered { .. } => "steered",
        Kind::Castor { .. } => "castor",
        Kind::Swedish { .. } => "swedish",
        Kind::Spherical => "spherical",
    }
}

/// The comment lines above a wheel: where each of its values came from.
fn provenance(w: &Wheel, base: &str) -> Vec<String> {
    let joint = format!("<joint name=\"{}\">", w.joint);
    let mut position = match &w.kind {
        Kind::Spherical => format!(
            "x, y: the <link name=\"{}\">'s sphere, by {joint} from `{base}`",
            w.link
        ),
        Kind::Castor { steering, .. } => {
            format!("x, y: <joint name=\"{steering}\">'s vertical axis, its <origin> from `{base}`")
        }
        _ => format!("x, y: {joint} <origin> from `{base}`"),
    };
    if !w.position_from.is_empty() {
        position.push_str(&format!(", moved to {}", w.position_from.join(" and ")));
    }
    let mut lines = vec![position];
    match &w.kind {
        Kind::Fixed { .. } => lines.push(format!(
            "yaw: its <axis xyz=\"{}\"> turned into the base frame, so theta_{} turns as the joint does",
            w.axis_text, w.name
        )),
        Kind::Swedish { gamma_from, .. } => lines.push(format!(
            "yaw: its <axis xyz=\"{}\"> turned into the base frame; gamma: {gamma_from}",
            w.axis_text
        )),
        Kind::Steered { steering } => lines.push(format!(
            "steered by <joint name=\"{steering}\">, whose vertical axis passes through the centre"
        )),
        Kind::Castor { steering, .. } => lines.push(format!(
            "d: the centre's offset behind <joint name=\"{steering}\">'s axis, by {joint}"
        )),
        Kind::Spherical => {}
    }
    lines.push(format!("radius: {}", w.radius_from));
    if !w.actuated_from.is_empty() {
        lines.push(format!("actuated: {}", w.actuated_from));
    }
    lines
}

/// Appends `text` as `//` comment lines indented by `indent`, wrapped at 96 columns.
fn comment(out: &mut String, indent: &str, text: &str) {
    let mut line = String::new();
    for word in text.split_whitespace() {
        if !line.is_empty() && indent.len() + 3 + line.len() + 1 + word.len() > 96 {
            let _ = writeln!(out, "{indent}// {line}");
            line.clear();
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.is_empty() {
        let _ = writeln!(out, "{indent}// {line}");
    }
}

/// The model file's text.
pub fn model(robot: &Robot) -> String {
    let mut out = String::new();
    let sources = match &robot.controllers_file {
        Some(y) => format!(
            "the URDF `{}` (robot `{}`) and the ros2_control parameters `{y}`",
            robot.urdf_file, robot.urdf_name
        ),
        None => format!(
            "the URDF `{}` (robot `{}`)",
            robot.urdf_file, robot.urdf_name
        ),
    };
    comment(
        &mut out,
        "",
        &format!(
            "Imported by `chassis import` from {sources}. The reference point is the origin of \
             the base link `{}`; each wheel is placed where its joint's <origin>, composed down \
             the tree from the base link, meets the ground plane. Each value's comment names \
             the URDF element or YAML key it came from.",
            robot.base
        ),
    );
    let _ = writeln!(out, "robot {} {{", robot.name);
    if let Some(b) = &robot.body {
        let _ = writeln!(out, "    params {{");
        let links = crate::error::quoted(&b.massive);
        let param = |out: &mut String, name: &str, value: f64, why: &str| {
            comment(out, "        ", why);
            let _ = writeln!(out, "        {name} = {},", number(value));
        };
        param(
            &mut out,
            "m",
            b.mass,
            &format!("mass [kg]: the <inertial> <mass> of {links}"),
        );
        param(
            &mut out,
            "Jc",
            b.inertia,
            "moment of inertia about the vertical axis through the centre of mass [kg m^2]: \
             each <inertial> <inertia> turned into the base frame, moved there by the \
             parallel-axis theorem",
        );
        param(
            &mut out,
            "cx",
            b.com[0],
            "centre of mass ahead of the reference point [m]: the <inertial> <origin>s weighted by mass",
        );
        param(
            &mut out,
            "cy",
            b.com[1],
            "centre of mass left of the reference point [m]",
        );
        let _ = writeln!(out, "    }}");
        if !b.massless.is_empty() {
            comment(
                &mut out,
                "    ",
                &format!(
                    "massless (no <inertial>): {}",
                    crate::error::quoted(&b.massless)
                ),
            );
        }
    }
    let _ = writeln!(out, "    wheels {{");
    for w in &robot.wheels {
        comment(&mut out, "        ", &provenance(w, &robot.base).join("; "));
        let keys: Vec<String> = entries(w)
            .into_iter()
            .map(|(k, v)| format!("{k} = {v}"))
            .collect();
        let _ = writeln!(
            out,
            "        {}: {} {{ {} }},",
            w.name,
            keyword(&w.kind),
            keys.join(", ")
        );
    }
    let _ = writeln!(out, "    }}");
    if robot.body.is_some() {
        let _ = writeln!(out, "    body {{ mass = m, inertia = Jc, com = [cx, cy] }}");
        let n = robot.wheels.iter().filter(|w| w.actuated).count();
        if n > 0 {
            comment(
                &mut out,
                "    ",
                &format!(
                    "chosen, not in a URDF: each of the {n} actuated wheels' loops drives its \
                     share of the mass, m/{n} s^2 + kp s + ki with a double pole at -{} 1/s, and \
                     may accelerate it at {} m/s^2; no friction block, as a URDF gives no \
                     friction (add `friction {{ .. }}`)",
                    number(OMEGA),
                    number(ACCELERATION)
                ),
            );
            let share = |k: f64| match n {
                1 => format!("{} * m", number(k)),
                _ => format!("{} * m / {n}", number(k)),
            };
            let _ = writeln!(
                out,
                "    controller {{ loop = wheels, kp = {}, ki = {}, force_limit = {} }}",
                share(2.0 * OMEGA),
                share(OMEGA * OMEGA),
                share(ACCELERATION)
            );
        }
    }
    let _ = writeln!(out, "}}");
    out
}
