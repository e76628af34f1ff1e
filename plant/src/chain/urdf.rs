//! Loading a [`SerialChain`] from a URDF description.
//!
//! Supported: `<link>` with `<inertial>` (`<origin xyz rpy>`, `<mass value>`,
//! `<inertia ixx ixy ixz iyy iyz izz>`), `<joint>` of type `revolute`, `continuous`,
//! `prismatic` or `fixed` with `<parent link>`, `<child link>`, `<origin xyz rpy>`,
//! `<axis xyz>` (default `1 0 0`) and `<limit lower upper effort velocity>` (stored;
//! `lower <= upper`). `<mimic>` is refused, not ignored: coupled joints are not
//! modelled yet. Errors name the file and the line of the offending element.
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

/// A URDF error without its position yet ([`at`] and the file are added on the way up).
fn invalid(what: impl Into<String>, reason: impl Into<String>) -> PlantError {
    PlantError::Urdf {
        file: String::new(),
        line: None,
        what: what.into(),
        reason: reason.into(),
    }
}

/// Places a URDF error at `node`'s line, unless an inner element already placed it.
fn at(e: PlantError, node: Node<'_, '_>) -> PlantError {
    match e {
        PlantError::Urdf {
            file,
            line: None,
            what,
            reason,
        } => PlantError::Urdf {
            file,
            line: Some(node.document().text_pos_at(node.range().start).row as usize),
            what,
            reason,
        },
        other => other,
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
        .ok_or_else(|| at(invalid(what, format!("missing attribute '{name}'")), node))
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
        Some(s) => vec3(s, &format!("{what} <origin> attribute 'xyz'")).map_err(|e| at(e, o))?,
        None => Vector3::zeros(),
    };
    let rpy = match o.attribute("rpy") {
        Some(s) => vec3(s, &format!("{what} <origin> attribute 'rpy'")).map_err(|e| at(e, o))?,
        None => Vector3::zeros(),
    };
    Ok(Pose {
        r: *Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]).matrix(),
        t: xyz,
    })
}

/// A link's inertial as (mass, COM, inertia) in the link frame.
fn inertial(link: Node<'_, '_>, name: &str) -> Result<(f64, Vector3<f64>, Matrix3<f64>)> {
    inertial_of(link, name).map_err(|e| at(e, link))
}

fn inertial_of(link: Node<'_, '_>, name: &str) -> Result<(f64, Vector3<f64>, Matrix3<f64>)> {
    let what = format!("URDF link '{name}' <inertial>");
    let Some(inl) = child(link, "inertial") else {
        return Ok((0.0, Vector3::zeros(), Matrix3::zeros()));
    };
    let pose = origin(inl, &what).map_err(|e| at(e, inl))?;
    let mass_node = child(inl, "mass").ok_or_else(|| at(invalid(&what, "missing <mass>"), inl))?;
    let mass = number(
        attr(mass_node, "value", &format!("{what} <mass>"))?,
        &format!("{what} <mass> attribute 'value'"),
    )
    .map_err(|e| at(e, mass_node))?;
    if mass < 0.0 {
        return Err(at(
            invalid(
                format!("{what} <mass> attribute 'value'"),
                format!("expected a non-negative mass, got {mass}"),
            ),
            mass_node,
        ));
    }
    let inode =
        child(inl, "inertia").ok_or_else(|| at(invalid(&what, "missing <inertia>"), inl))?;
    let iw = format!("{what} <inertia>");
    let mut v = [0.0; 6];
    for (x, key) in v.iter_mut().zip(["ixx", "ixy", "ixz", "iyy", "iyz", "izz"]) {
        *x = number(attr(inode, key, &iw)?, &format!("{iw} attribute '{key}'"))
            .map_err(|e| at(e, inode))?;
    }
    let i = Matrix3::new(v[0], v[1], v[2], v[1], v[3], v[4], v[2], v[4], v[5]);
    // The check names `iw` itself: say it once.
    check_inertia(&iw, &i).map_err(|e| {
        let full = e.to_string();
        let reason = full
            .strip_prefix(&format!("{iw}: "))
            .unwrap_or(&full)
            .to_string();
        at(invalid(&iw, format!("bad inertia: {reason}")), inode)
    })?;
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
    /// [`PlantError::Urdf`] naming the element, attribute and line for malformed XML,
    /// missing or non-numeric attributes, unknown joint types (`floating`, `planar`),
    /// bad inertias or negative masses, unknown links, branching trees, several roots,
    /// unreachable links, no moving joint, a `<limit>` with `lower > upper`, or a
    /// `<mimic>` joint (not supported yet); then the checks of
    /// [`SerialChain::with_gravity`], as a [`PlantError::Urdf`] without a line.
    ///
    /// # References
    /// ROS URDF specification, <http://wiki.ros.org/urdf/XML>.
    pub fn from_urdf_str(text: &str) -> Result<Self> {
        Self::from_urdf_named(text, "<URDF text>")
    }

    /// As [`SerialChain::from_urdf_str`], naming `file` in its errors.
    fn from_urdf_named(text: &str, file: &str) -> Result<Self> {
        let with_file = |e: PlantError| match e {
            PlantError::Urdf {
                line, what, reason, ..
            } => PlantError::Urdf {
                file: file.to_string(),
                line,
                what,
                reason,
            },
            // The chain's own checks after parsing (no element to point at).
            other => PlantError::Urdf {
                file: file.to_string(),
                line: None,
                what: "URDF".into(),
                reason: other.to_string(),
            },
        };
        Self::parse_urdf(text).map_err(with_file)
    }

    fn parse_urdf(text: &str) -> Result<Self> {
        let doc = Document::parse(text).map_err(|e| PlantError::Urdf {
            file: String::new(),
            line: Some(e.pos().row as usize),
            what: "URDF".into(),
            reason: format!("not XML: {e}"),
        })?;
        let robot = doc.root_element();
        if !robot.has_tag_name("robot") {
            return Err(at(
                invalid(
                    "URDF root element",
                    format!("expected <robot>, got <{}>", robot.tag_name().name()),
                ),
                robot,
            ));
        }
        let mut links: HashMap<String, Node> = HashMap::new();
        let mut link_order = Vec::new();
        for l in robot.children().filter(|c| c.has_tag_name("link")) {
            let name = attr(l, "name", "URDF <link>")?.to_string();
            if links.insert(name.clone(), l).is_some() {
                return Err(at(
                    invalid(format!("URDF link '{name}'"), "duplicate link name"),
                    l,
                ));
            }
            link_order.push(name);
        }
        // child link -> joint
        let mut by_child: HashMap<String, UrdfJoint> = HashMap::new();
        // parent link -> child links
        let mut children: HashMap<String, Vec<String>> = HashMap::new();
        for j in robot.children().filter(|c| c.has_tag_name("joint")) {
            Self::check_joint_element(j)?;
        }
        for j in robot.children().filter(|c| c.has_tag_name("joint")) {
            let name = attr(j, "name", "URDF <joint>")?.to_string();
            let what = format!("URDF joint '{name}'");
            let kind = attr(j, "type", &what)?.to_string();
            if !matches!(
                kind.as_str(),
                "revolute" | "continuous" | "prismatic" | "fixed"
            ) {
                return Err(at(
                    invalid(
                        format!("{what} attribute 'type'"),
                        format!("expected revolute, continuous, prismatic or fixed, got '{kind}'"),
                    ),
                    j,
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
            let parent = link_of("parent").map_err(|e| at(e, j))?;
            let child_link = link_of("child").map_err(|e| at(e, j))?;
            children.entry(parent).or_default().push(child_link.clone());
            let uj = UrdfJoint {
                node: j,
                name,
                kind,
            };
            if by_child.insert(child_link.clone(), uj).is_some() {
                return Err(at(
                    invalid(
                        format!("URDF link '{child_link}'"),
                        "is the child of more than one joint",
                    ),
                    j,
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
                    return Err(at(
                        invalid(
                            format!("URDF link '{current}'"),
                            format!(
                                "has {} child joints; only unbranched serial chains are supported",
                                many.len()
                            ),
                        ),
                        node,
                    ))
                }
            };
            let uj = by_child
                .get(&next)
                .ok_or_else(|| invalid(format!("URDF link '{next}'"), "has no parent joint"))?;
            let what = format!("URDF joint '{}'", uj.name);
            let pose = acc.then(&origin(uj.node, &what).map_err(|e| at(e, uj.node))?);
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
                    )
                    .map_err(|e| at(e, a))?,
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
                                .map_err(|e| at(e, l))
                        };
                        let (lower, upper) =
                            (opt("lower")?.unwrap_or(0.0), opt("upper")?.unwrap_or(0.0));
                        if lower > upper {
                            return Err(at(
                                invalid(
                                    lw,
                                    format!("lower = {lower} is above upper = {upper}: expected lower <= upper"),
                                ),
                                l,
                            ));
                        }
                        joint = joint.with_limits(JointLimits {
                            lower,
                            upper,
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
    /// [`PlantError::Urdf`] naming the path if the file cannot be read, then
    /// as [`SerialChain::from_urdf_str`].
    pub fn from_urdf_file(path: &Path) -> Result<Self> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| {
            let cause = e.to_string();
            let cause = match cause.find(" (os error") {
                Some(i) => cause[..i].to_string(),
                None => cause,
            };
            PlantError::Urdf {
                file: file.clone(),
                line: None,
                what: "(file)".into(),
                reason: format!("cannot read: {cause}"),
            }
        })?;
        let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
        Self::from_urdf_named(text, &file)
    }

    /// Refuses what this loader does not model rather than ignoring it: `<mimic>`
    /// (coupled joints; a later version adds them).
    fn check_joint_element(j: Node<'_, '_>) -> Result<()> {
        if let Some(m) = child(j, "mimic") {
            let name = j.attribute("name").unwrap_or("?");
            return Err(at(
                invalid(
                    format!("URDF joint '{name}' <mimic>"),
                    "mimic joints are not supported yet: remove <mimic> (the joint would move freely) or couple the joints outside agon",
                ),
                m,
            ));
        }
        Ok(())
    }
}
