//! The joint tree: every link's frame in the base link's, each joint's
//! `<origin>` composed down the chain at the joints' zero positions.

use crate::error::{Error, ErrorKind};
use crate::urdf::{Joint, Urdf};
use nalgebra::Isometry3;
use std::collections::BTreeMap;

/// The links' frames relative to the base link.
#[derive(Clone, Debug)]
pub struct Tree {
    pub base: String,
    /// Each link's parent joint (an index into the URDF's joints).
    parent: BTreeMap<String, usize>,
    /// Each link's frame in the base link's.
    frames: BTreeMap<String, Isometry3<f64>>,
}

impl Tree {
    /// Checks that the joints form one tree over the links and places every
    /// link relative to `base` (`asked`, else `base_link`, else
    /// `base_footprint`).
    pub fn new(urdf: &Urdf, asked: Option<&str>, file: &str) -> Result<Tree, Error> {
        let err = |joint: Option<&Joint>, kind| Error {
            file: file.to_string(),
            at: joint.map(|j| j.at),
            kind: Box::new(kind),
        };
        let known = |name: &str| urdf.links.iter().any(|l| l.name == name);
        let mut parent: BTreeMap<String, usize> = BTreeMap::new();
        for (i, j) in urdf.joints.iter().enumerate() {
            for (role, link) in [("parent", &j.parent), ("child", &j.child)] {
                if !known(link) {
                    return Err(err(
                        Some(j),
                        ErrorKind::MissingLink {
                            joint: j.name.clone(),
                            role,
                            link: link.clone(),
                        },
                    ));
                }
            }
            if let Some(&first) = parent.get(&j.child) {
                return Err(err(
                    Some(j),
                    ErrorKind::Loop {
                        link: j.child.clone(),
                        joints: vec![urdf.joints[first].name.clone(), j.name.clone()],
                    },
                ));
            }
            parent.insert(j.child.clone(), i);
        }
        // With one parent each, a loop is a chain that never reaches a root.
        for link in &urdf.links {
            let mut chain: Vec<usize> = Vec::new();
            let mut at = &link.name;
            while let Some(&i) = parent.get(at) {
                if chain.contains(&i) {
                    let joints = chain.iter().map(|&k| urdf.joints[k].name.clone()).collect();
                    return Err(err(
                        Some(&urdf.joints[i]),
                        ErrorKind::Loop {
                            link: at.clone(),
                            joints,
                        },
                    ));
                }
                chain.push(i);
                at = &urdf.joints[i].parent;
            }
        }
        let roots: Vec<String> = urdf
            .links
            .iter()
            .filter(|l| !parent.contains_key(&l.name))
            .map(|l| l.name.clone())
            .collect();
        if roots.len() > 1 {
            return Err(err(None, ErrorKind::Roots { roots }));
        }
        let names: Vec<String> = urdf.links.iter().map(|l| l.name.clone()).collect();
        let base = match asked {
            Some(b) if known(b) => b.to_string(),
            Some(b) => {
                return Err(err(
                    None,
                    ErrorKind::NoBase {
                        asked: Some(b.to_string()),
                        links: names,
                    },
                ))
            }
            None => ["base_link", "base_footprint"]
                .into_iter()
                .find(|b| known(b))
                .map(str::to_string)
                .ok_or_else(|| {
                    err(
                        None,
                        ErrorKind::NoBase {
                            asked: None,
                            links: names,
                        },
                    )
                })?,
        };
        let from_root = |link: &str| {
            let mut frame = Isometry3::identity();
            let mut at = link;
            while let Some(&i) = parent.get(at) {
                frame = urdf.joints[i].origin * frame;
                at = &urdf.joints[i].parent;
            }
            frame
        };
        let base_inverse = from_root(&base).inverse();
        let frames = urdf
            .links
            .iter()
            .map(|l| (l.name.clone(), base_inverse * from_root(&l.name)))
            .collect();
        Ok(Tree {
            base,
            parent,
            frames,
        })
    }

    /// `link`'s frame in the base link's.
    pub fn frame(&self, link: &str) -> Isometry3<f64> {
        self.frames[link]
    }

    /// The joints from `link` up to the base link, nearest first; `None`
    /// when `link` is not below the base link.
    pub fn chain_to_base<'u>(&self, urdf: &'u Urdf, link: &str) -> Option<Vec<&'u Joint>> {
        let mut chain = Vec::new();
        let mut at = link;
        while at != self.base {
            let &i = self.parent.get(at)?;
            chain.push(&urdf.joints[i]);
            at = &urdf.joints[i].parent;
        }
        Some(chain)
    }

    /// The joint whose child `link` is.
    pub fn parent_joint<'u>(&self, urdf: &'u Urdf, link: &str) -> Option<&'u Joint> {
        self.parent.get(link).map(|&i| &urdf.joints[i])
    }
}
