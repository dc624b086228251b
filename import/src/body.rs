//! The body's mass, centre of mass and moment of inertia about the vertical
//! axis through it, summed over every link's `<inertial>` (the paper's
//! single rigid body, eq. (20)-(24), with the centre of mass of
//! conventions.md's "Centre of mass").

use crate::tree::Tree;
use crate::urdf::Urdf;

/// The robot as one rigid body, in the base frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    pub mass: f64,
    /// The centre of mass on the ground plane.
    pub com: [f64; 2],
    /// About the vertical axis through the centre of mass.
    pub inertia: f64,
    /// The links that have mass.
    pub massive: Vec<String>,
    /// Links without `<inertial>` (or with zero mass), counted as massless.
    pub massless: Vec<String>,
}

/// Sums every link's inertial: each tensor turned into the base frame
/// (`R I R^T`), its vertical component moved to the common centre of mass
/// by the parallel-axis theorem. `None` when no link has mass.
pub fn sum(urdf: &Urdf, tree: &Tree) -> Option<Body> {
    let mut parts = Vec::new();
    let mut massive = Vec::new();
    let mut massless = Vec::new();
    for link in &urdf.links {
        match &link.inertial {
            Some(i) if i.mass > 0.0 => {
                let frame = tree.frame(&link.name) * i.origin;
                let r = frame.rotation.to_rotation_matrix();
                let turned = r.matrix() * i.inertia * r.matrix().transpose();
                parts.push((
                    i.mass,
                    frame.translation.x,
                    frame.translation.y,
                    turned[(2, 2)],
                ));
                massive.push(link.name.clone());
            }
            _ => massless.push(link.name.clone()),
        }
    }
    let mass: f64 = parts.iter().map(|p| p.0).sum();
    if parts.is_empty() {
        return None;
    }
    let cx = parts.iter().map(|p| p.0 * p.1).sum::<f64>() / mass;
    let cy = parts.iter().map(|p| p.0 * p.2).sum::<f64>() / mass;
    let inertia = parts
        .iter()
        .map(|&(m, x, y, izz)| izz + m * ((x - cx).powi(2) + (y - cy).powi(2)))
        .sum();
    Some(Body {
        mass,
        com: [cx, cy],
        inertia,
        massive,
        massless,
    })
}
