//! Which hand-written reference belongs to which robot, by the robot's name
//! (`robot PaperDiffDrive { .. }`), with the reference's parameters taken
//! from the model's values so that the comparison follows any override.

use crate::points::Values;
use crate::reference::{mecanum4, omni3, paper_diff_drive, tricycle, unicycle};
use nalgebra::{DMatrix, SMatrix, SVector};

/// A reference matrix as a function of the configuration `q`.
pub type MatrixOf = Box<dyn Fn(&[f64]) -> DMatrix<f64>>;
/// A reference map `(q or eta, input) -> output`.
pub type MapOf = Box<dyn Fn(&[f64], &[f64]) -> Vec<f64>>;

/// A hand-written reference in the dynamic form the checks take.
pub struct Reference {
    /// The configuration the functions take, in this order.
    pub coordinates: Vec<String>,
    /// `A(q)`, rows per wheel rolling then sliding (declaration order).
    pub constraint_matrix: MatrixOf,
    /// `S(q)` and the names of its inputs.
    pub kinematic_model: MatrixOf,
    pub kinematic_inputs: Vec<String>,
    /// Wheel speeds (named `wheel_speeds`) to `[x_dot, y_dot, phi_dot]`.
    pub forward_kinematics: MapOf,
    pub wheel_speeds: Vec<String>,
    /// `[x_dot, y_dot, phi_dot]` to the wheel speeds named `wheel_speeds`.
    pub inverse_kinematics: MapOf,
    /// `(eta, net wheel forces) -> eta_dot` with the names of `eta`, where
    /// the reference has dynamics.
    pub dynamics: Option<(Vec<String>, MapOf)>,
}

/// The robots that have a reference, by name.
pub const REFERENCE_ROBOTS: [&str; 5] = [
    "PaperDiffDrive",
    "Unicycle",
    "Tricycle",
    "Omni3",
    "Mecanum4",
];

/// The reference for `robot` with parameters from `values`; `None` for a
/// robot without one, an error when `values` lacks a parameter it needs.
pub fn reference_for(robot: &str, values: &Values) -> Option<Result<Reference, String>> {
    let get = |name: &str| {
        values
            .get(name)
            .copied()
            .ok_or_else(|| format!("the reference of `{robot}` needs the parameter `{name}`"))
    };
    let reference = match robot {
        "PaperDiffDrive" => (|| {
            let p = paper_diff_drive::Params {
                r: get("r")?,
                b: get("b")?,
                m: get("m")?,
                inertia: get("J")?,
                ..paper_diff_drive::Params::default()
            };
            Ok(paper(p))
        })(),
        "Unicycle" => get("r").map(|r| unicycle_reference(unicycle::Params { r })),
        "Tricycle" => (|| {
            let p = tricycle::Params {
                r: get("r")?,
                b: get("b")?,
                wheelbase: get("L")?,
            };
            Ok(tricycle_reference(p))
        })(),
        "Omni3" => (|| {
            Ok(omni(omni3::Params {
                r: get("r")?,
                l: get("L")?,
            }))
        })(),
        "Mecanum4" => (|| {
            Ok(mecanum(mecanum4::Params {
                r: get("r")?,
                a: get("a")?,
            }))
        })(),
        _ => return None,
    };
    Some(reference)
}

fn names(list: &[&str]) -> Vec<String> {
    list.iter().map(|s| s.to_string()).collect()
}

fn dynamic<const R: usize, const C: usize>(m: SMatrix<f64, R, C>) -> DMatrix<f64> {
    DMatrix::from_column_slice(R, C, m.as_slice())
}

fn fixed<const N: usize>(v: &[f64]) -> SVector<f64, N> {
    SVector::<f64, N>::from_column_slice(&v[..N])
}

/// Wraps a reference whose functions take `Params` and fixed-size vectors.
macro_rules! wrap {
    ($p:ident, $module:ident, $n:literal, $w:literal) => {{
        let (a, s, f, i) = ($p.clone(), $p.clone(), $p.clone(), $p);
        (
            Box::new(move |q: &[f64]| dynamic($module::constraint_matrix(&a, &fixed::<$n>(q))))
                as MatrixOf,
            Box::new(move |q: &[f64]| dynamic($module::kinematic_model(&s, &fixed::<$n>(q))))
                as MatrixOf,
            Box::new(move |q: &[f64], u: &[f64]| {
                $module::forward_kinematics(&f, &fixed::<$n>(q), &fixed::<$w>(u))
                    .as_slice()
                    .to_vec()
            }) as MapOf,
            Box::new(move |q: &[f64], xi: &[f64]| {
                $module::inverse_kinematics(&i, &fixed::<$n>(q), &fixed::<3>(xi))
                    .as_slice()
                    .to_vec()
            }) as MapOf,
        )
    }};
}

fn paper(p: paper_diff_drive::Params) -> Reference {
    let d = p.clone();
    let (constraint_matrix, kinematic_model, forward_kinematics, inverse_kinematics) =
        wrap!(p, paper_diff_drive, 5, 2);
    Reference {
        coordinates: names(&["x", "y", "phi", "theta_right", "theta_left"]),
        constraint_matrix,
        kinematic_model,
        kinematic_inputs: names(&["theta_right_dot", "theta_left_dot"]),
        forward_kinematics,
        wheel_speeds: names(&["theta_right_dot", "theta_left_dot"]),
        inverse_kinematics,
        dynamics: Some((
            names(&["v", "omega"]),
            Box::new(move |_eta: &[f64], f: &[f64]| {
                paper_diff_drive::dynamics(&d, [f[0], f[1]]).to_vec()
            }),
        )),
    }
}

fn unicycle_reference(p: unicycle::Params) -> Reference {
    let (constraint_matrix, kinematic_model, forward_kinematics, inverse_kinematics) =
        wrap!(p, unicycle, 4, 1);
    Reference {
        coordinates: names(&["x", "y", "phi", "theta_wheel"]),
        constraint_matrix,
        kinematic_model,
        kinematic_inputs: names(&["v", "omega"]),
        forward_kinematics,
        wheel_speeds: names(&["theta_wheel_dot"]),
        inverse_kinematics,
        dynamics: None,
    }
}

fn tricycle_reference(p: tricycle::Params) -> Reference {
    let (constraint_matrix, kinematic_model, forward_kinematics, inverse_kinematics) =
        wrap!(p, tricycle, 7, 3);
    Reference {
        coordinates: names(&[
            "x",
            "y",
            "phi",
            "theta_front",
            "theta_right",
            "theta_left",
            "beta_front",
        ]),
        constraint_matrix,
        kinematic_model,
        kinematic_inputs: names(&["v_front", "beta_front_dot"]),
        forward_kinematics,
        wheel_speeds: names(&["theta_front_dot", "theta_right_dot", "theta_left_dot"]),
        inverse_kinematics,
        dynamics: None,
    }
}

fn omni(p: omni3::Params) -> Reference {
    let (constraint_matrix, kinematic_model, forward_kinematics, inverse_kinematics) =
        wrap!(p, omni3, 6, 3);
    let wheels = names(&["theta_one_dot", "theta_two_dot", "theta_three_dot"]);
    Reference {
        coordinates: names(&["x", "y", "phi", "theta_one", "theta_two", "theta_three"]),
        constraint_matrix,
        kinematic_model,
        kinematic_inputs: wheels.clone(),
        forward_kinematics,
        wheel_speeds: wheels,
        inverse_kinematics,
        dynamics: None,
    }
}

fn mecanum(p: mecanum4::Params) -> Reference {
    let (constraint_matrix, kinematic_model, forward_kinematics, inverse_kinematics) =
        wrap!(p, mecanum4, 7, 4);
    let wheels = ["front_left", "front_right", "rear_left", "rear_right"];
    let mut coordinates = names(&["x", "y", "phi"]);
    coordinates.extend(wheels.iter().map(|w| format!("theta_{w}")));
    Reference {
        coordinates,
        constraint_matrix,
        kinematic_model,
        kinematic_inputs: names(&["x_dot_L", "y_dot_L", "phi_dot"]),
        forward_kinematics,
        wheel_speeds: wheels.iter().map(|w| format!("theta_{w}_dot")).collect(),
        inverse_kinematics,
        dynamics: None,
    }
}
