//! Loading a [`SerialChain`] from a URDF description.
//!
//! Supported: `<link>` with `<inertial>` (`<origin xyz rpy>`, `<mass value>`,
//! `<inertia ixx ixy ixz iyy iyz izz>`), `<joint>` of type `revolute`, `continuous`,
//! `prismatic` or `fixed` with `<parent link>`, `<child link>`, `<origin xyz rpy>`,
//! `<axis xyz>` (default `1 0 0`) and `<limit lower upper effort velocity>` (stored).
//! Fixed joints are merged into the parent body (masses, COMs and inertias combined
//! by the parallel-axis theorem); links before the first moving joint belong to the
//! fixed base. The tree must be a single unbranched chain. Gravity is the default
//! `(0, 0, -9.8)`. `rpy` is the URDF fixed-axis roll-pitch-yaw, `R = Rz(y) Ry(p) Rx(r)`.
//!
//! # References
//! ROS URDF specification, <http://wiki.ros.org/urdf/XML> (link, joint elements).

use std::collections::HashMap;
use std::path::Path;

use nalgebra::{Matrix3, Rotation3, Vector3};
use roxmltree::{Document, Node};

use super::model::{check_inertia, Joint, JointLimits, Link, SerialChain};
use crate::error::{PlantError, Result};

fn invalid(what: impl Into<String>, reason: impl Into<String>) -> PlantError {
    PlantError::InvalidModel {
        what: what.into(),
        reason: reason.into(),
    }
}

/// A rigid transform `x -> r x + t`.
#[derive(Clone, Copy, Debug)]
struct Pose {
    r: Matrix3<f64>,
    t: Vector3<f64>,
}

impl Pose {
    fn identity() -> Self {
        Self {
            r: Matrix3::identity(),
            t: Vector3::zeros(),
        }
    }
    fn then(&self, o: &Pose) -> Pose {
        Pose {
            r: self.r * o.r,
            t: self.t + self.r * o.t,
        }
    }
}

/// Mass properties about a frame origin: mass, first moment, rotational inertia.
#[derive(Clone, Copy, Debug)]
struct Body {
    m: f64,
    h: Vector3<f64>,
    ibar: Matrix3<f64>,
}

fn shift(m: f64, c: &Vector3<f64>) -> Matrix3<f64> {
    (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * m
}

impl Body {
    fn zero() -> Self {
        Self {
            m: 0.0,
            h: Vector3::zeros(),
            ibar: Matrix3::zeros(),
        }
    }
    fn add(&mut self, m: f64, c: Vector3<f64>, i: Matrix3<f64>) {
        self.m += m;
        self.h += c * m;
        self.ibar += i + shift(m, &c);
    }
    fn to_link(self, name: &str) -> Link {
        let c = if self.m > 0.0 {
            self.h / self.m
        } else {
            Vector3::zeros()
        };
        let i = self.ibar - shift(self.m, &c);
        Link::new(name, self.m, c, (i + i.transpose()) * 0.5)
    }
}

fn attr<'a>(node: Node<'a, '_>, name: &str, what: &str) -> Result<&'a str> {
    node.attribute(name)
        .ok_or_else(|| invalid(what, format!("missing attribute '{name}'")))
}

fn number(s: &str, what: &str) -> Result<f64> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(invalid(
            what,
            format!("expected a finite number, got '{s}'"),
        )),
    }
}

fn vec3(s: &str, what: &str) -> Result<Vector3<f64>> {
    let parts: Vec<&str> = s.split_whitespace().collect();
    if parts.len() != 3 {
        return Err(invalid(what, format!("expected three numbers, got '{s}'")));
    }
    Ok(Vector3::new(
        number(parts[0], what)?,
        number(parts[1], what)?,
        number(parts[2], what)?,
    ))
}

fn child<'a, 'i>(node: Node<'a, 'i>, tag: &str) -> Option<Node<'a, 'i>> {
    node.children().find(|c| c.has_tag_name(tag))
}

/// `<origin xyz rpy>` (both optional, default zero) as a pose.
fn origin(node: Node<'_, '_>, what: &str) -> Result<Pose> {
    let Some(o) = child(node, "origin") else {
        return Ok(Pose::identity());
    };
    let xyz = match o.attribute("xyz") {
        Some(s) => vec3(s, &format!("{what} <origin> attribute 'xyz'"))?,
        None => Vector3::zeros(),
    };
    let rpy = match o.attribute("rpy") {
        Some(s) => vec3(s, &format!("{what} <origin> attribute 'rpy'"))?,
        None => Vector3::zeros(),
    };
    Ok(Pose {
        r: *Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]).matrix(),
        t: xyz,
    })
}

/// A link's inertial as (mass, COM, inertia) in the link frame.
fn inertial(link: Node<'_, '_>, name: &str) -> Result<(f64, Vector3<f64>, Matrix3<f64>)> {
    let what = format!("URDF link '{name}' <inertial>");
    let Some(inl) = child(link, "inertial") else {
        return Ok((0.0, Vector3::zeros(), Matrix3::zeros()));
    };
    let pose = origin(inl, &what)?;
    let mass_node = child(inl, "mass").ok_or_else(|| invalid(&what, "missing <mass>"))?;
    let mass = number(
        attr(mass_node, "value", &format!("{what} <mass>"))?,
        &format!("{what} <mass> attribute 'value'"),
    )?;
    if mass < 0.0 {
        return Err(invalid(
            format!("{what} <mass> attribute 'value'"),
            format!("expected a non-negative mass, got {mass}"),
        ));
    }
    let inode = child(inl, "inertia").ok_or_else(|| invalid(&what, "missing <inertia>"))?;
    let iw = format!("{what} <inertia>");
    let mut v = [0.0; 6];
    for (x, key) in v.iter_mut().zip(["ixx", "ixy", "ixz", "iyy", "iyz", "izz"]) {
        *x = number(attr(inode, key, &iw)?, &format!("{iw} attribute '{key}'"))?;
    }
    let i = Matrix3::new(v[0], v[1], v[2], v[1], v[3], v[4], v[2], v[4], v[5]);
    check_inertia(&iw, &i).map_err(|e| invalid(&iw, format!("bad inertia: {e}")))?;
    Ok((mass, pose.t, pose.r * i * pose.r.transpose()))
}

struct UrdfJoint<'a, 'i> {
    node: Node<'a, 'i>,
    name: String,
    kind: String,
}

impl SerialChain {
    /// Loads a serial chain from URDF text (see the module documentation for the
    /// supported subset).
    ///
    /// # Errors
    /// [`PlantError::InvalidModel`] naming the element and attribute for malformed XML,
    /// missing or non-numeric attributes, unknown joint types (`floating`, `planar`),
    /// bad inertias or negative masses, unknown links, branching trees, several roots,
    /// unreachable links or no moving joint; then the errors of
    /// [`SerialChain::with_gravity`].
    ///
    /// # References
    /// ROS URDF specification, <http://wiki.ros.org/urdf/XML>.
    pub fn from_urdf_str(text: &str) -> Result<Self> {
        let doc = Document::parse(text).map_err(|e| invalid("URDF", format!("not XML: {e}")))?;
        let robot = doc.root_element();
        if !robot.has_tag_name("robot") {
            return Err(invalid(
                "URDF root element",
                format!("expected <robot>, got <{}>", robot.tag_name().name()),
            ));
        }
        let mut links: HashMap<String, Node> = HashMap::new();
        let mut link_order = Vec::new();
        for l in robot.children().filter(|c| c.has_tag_name("link")) {
            let name = attr(l, "name", "URDF <link>")?.to_string();
            if links.insert(name.clone(), l).is_some() {
                return Err(invalid(
                    format!("URDF link '{name}'"),
                    "duplicate link name",
                ));
            }
            link_order.push(name);
        }
        // child link -> joint
        let mut by_child: HashMap<String, UrdfJoint> = HashMap::new();
        // parent link -> child links
        let mut children: HashMap<String, Vec<String>> = HashMap::new();
        for j in robot.children().filter(|c| c.has_tag_name("joint")) {
            let name = attr(j, "name", "URDF <joint>")?.to_string();
            let what = format!("URDF joint '{name}'");
            let kind = attr(j, "type", &what)?.to_string();
            if !matches!(
                kind.as_str(),
                "revolute" | "continuous" | "prismatic" | "fixed"
            ) {
                return Err(invalid(
                    format!("{what} attribute 'type'"),
                    format!("expected revolute, continuous, prismatic or fixed, got '{kind}'"),
                ));
            }
            let link_of = |tag: &str| -> Result<String> {
                let n = child(j, tag).ok_or_else(|| invalid(&what, format!("missing <{tag}>")))?;
                let l = attr(n, "link", &format!("{what} <{tag}>"))?;
                if !links.contains_key(l) {
                    return Err(invalid(
                        format!("{what} <{tag}> attribute 'link'"),
                        format!("no link named '{l}'"),
                    ));
                }
                Ok(l.to_string())
            };
            let parent = link_of("parent")?;
            let child_link = link_of("child")?;
            children.entry(parent).or_default().push(child_link.clone());
            let uj = UrdfJoint {
                node: j,
                name,
                kind,
            };
            if by_child.insert(child_link.clone(), uj).is_some() {
                return Err(invalid(
                    format!("URDF link '{child_link}'"),
                    "is the child of more than one joint",
                ));
            }
        }
        let roots: Vec<&String> = link_order
            .iter()
            .filter(|l| !by_child.contains_key(*l))
            .collect();
        let root = match roots.as_slice() {
            [r] => (*r).clone(),
            [] => return Err(invalid("URDF", "no root link (the joints form a cycle)")),
            many => {
                return Err(invalid(
                    "URDF",
                    format!("expected one root link, found {}: {many:?}", many.len()),
                ))
            }
        };

        let mut joints = Vec::new();
        let mut out_links: Vec<Link> = Vec::new();
        let mut body: Option<(String, Body)> = None; // None: the fixed base
        let mut acc = Pose::identity(); // current link in the current moving frame
        let mut current = root;
        let mut visited = 1usize;
        loop {
            let node = links
                .get(&current)
                .copied()
                .ok_or_else(|| invalid(format!("URDF link '{current}'"), "not defined"))?;
            let (m, c, i) = inertial(node, &current)?;
            if let Some((_, b)) = body.as_mut() {
                b.add(m, acc.r * c + acc.t, acc.r * i * acc.r.transpose());
            }
            let next = match children.get(&current).map(Vec::as_slice) {
                None | Some([]) => break,
                Some([one]) => one.clone(),
                Some(many) => {
                    return Err(invalid(
                        format!("URDF link '{current}'"),
                        format!(
                            "has {} child joints; only unbranched serial chains are supported",
                            many.len()
                        ),
                    ))
                }
            };
            let uj = by_child
                .get(&next)
                .ok_or_else(|| invalid(format!("URDF link '{next}'"), "has no parent joint"))?;
            let what = format!("URDF joint '{}'", uj.name);
            let pose = acc.then(&origin(uj.node, &what)?);
            if uj.kind == "fixed" {
                acc = pose;
            } else {
                if let Some((name, b)) = body.take() {
                    out_links.push(b.to_link(&name));
                }
                let axis = match child(uj.node, "axis") {
                    Some(a) => vec3(
                        attr(a, "xyz", &format!("{what} <axis>"))?,
                        &format!("{what} <axis> attribute 'xyz'"),
                    )?,
                    None => Vector3::x(),
                };
                let axis_parent = pose.r * axis;
                let rot = Rotation3::from_matrix_unchecked(pose.r);
                let mut joint = if uj.kind == "prismatic" {
                    Joint::prismatic(&uj.name, axis_parent)
                } else {
                    Joint::revolute(&uj.name, axis_parent)
                }
                .with_placement(rot, pose.t);
                if uj.kind != "continuous" {
                    if let Some(l) = child(uj.node, "limit") {
                        let lw = format!("{what} <limit>");
                        let opt = |k: &str| -> Result<Option<f64>> {
                            l.attribute(k)
                                .map(|s| number(s, &format!("{lw} attribute '{k}'")))
                                .transpose()
                        };
                        joint = joint.with_limits(JointLimits {
                            lower: opt("lower")?.unwrap_or(0.0),
                            upper: opt("upper")?.unwrap_or(0.0),
                            effort: opt("effort")?,
                            velocity: opt("velocity")?,
                        });
                    }
                }
                joints.push(joint);
                body = Some((next.clone(), Body::zero()));
                acc = Pose::identity();
            }
            current = next;
            visited += 1;
        }
        if let Some((name, b)) = body.take() {
            out_links.push(b.to_link(&name));
        }
        if visited != link_order.len() {
            return Err(invalid(
                "URDF",
                format!(
                    "{} of {} links are not on the chain from the root",
                    link_order.len() - visited,
                    link_order.len()
                ),
            ));
        }
        if joints.is_empty() {
            return Err(invalid(
                "URDF",
                "no revolute, continuous or prismatic joint",
            ));
        }
        SerialChain::new(joints, out_links)
    }

    /// Loads a serial chain from a URDF file.
    ///
    /// # Errors
    /// [`PlantError::InvalidModel`] if the file cannot be read (naming the path), then
    /// as [`SerialChain::from_urdf_str`].
    pub fn from_urdf_file(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| invalid(format!("URDF file {}", path.display()), e.to_string()))?;
        Self::from_urdf_str(&text)
    }
}
