//! Loading a [`SerialChain`] from a URDF description: the chain from the root link to a
//! chosen tip link, every other branch folded into the body it hangs from.
//!
//! Supported: `<link>` with `<inertial>` (`<origin xyz rpy>`, `<mass value>`,
//! `<inertia ixx ixy ixz iyy iyz izz>`), `<joint>` of type `revolute`, `continuous`,
//! `prismatic` or `fixed` with `<parent link>`, `<child link>`, `<origin xyz rpy>`,
//! `<axis xyz>` (default `1 0 0`), `<limit lower upper effort velocity>` (stored;
//! `lower <= upper`) and `<mimic joint multiplier offset>`. `floating` and `planar`
//! joints are refused, naming the joint and its line. Errors name the file, the element
//! and its line. Gravity is the default `(0, 0, -9.8)`. `rpy` is the URDF fixed-axis
//! roll-pitch-yaw, `R = Rz(y) Ry(p) Rx(r)`.
//!
//! # The tree and the chain
//! The links and joints form a tree (one root, every other link the child of exactly
//! one joint; several roots and cycles are errors). The chain runs from the root to the
//! tip link ([`UrdfOptions::tip_link`]; by default the leaf whose path from the root has
//! the most moving joints, where a path through a coupled joint (a mimic or its leader)
//! stands for the link before it, leaves that tie on the same moving joints give their
//! deepest common link, and leaves that tie on different joints are an error listing
//! them). Every moving
//! joint on that path is a joint of the chain. Every other link is rigidly attached to
//! the nearest link on the path above it and its inertial merged into that body by the
//! parallel-axis theorem, `I_O = sum_k R_k I_k R_k^T + m_k (|c_k|^2 1 - c_k c_k^T)`
//! (Featherstone 2008, sec. 2.13): through fixed joints silently (a massless frame adds
//! nothing), through moving joints off the path locked at a configuration
//! ([`UrdfOptions::locked`], default 0 clamped to the joint's limits), each named in a
//! warning. A `<mimic>` joint off the path is locked at `multiplier * q_leader + offset`
//! of its locked leader; on the path it is an error unless it is locked explicitly
//! (coupled chain coordinates are not modelled). Links above the first moving joint
//! belong to the fixed base.
//!
//! # Inertias
//! Each `<inertia>` is checked with the tolerance [`super::model::INERTIA_TOL`] (relative
//! to the largest principal moment): violations inside it, as rounded text produces,
//! are warnings ([`UrdfWarning`]), beyond it errors.
//!
//! # References
//! ROS URDF specification, <http://wiki.ros.org/urdf/XML> (link, joint, mimic elements);
//! Featherstone, *Rigid Body Dynamics Algorithms*, 2008, sec. 2.13 (combining inertias).

use std::collections::HashMap;
use std::path::Path;

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use roxmltree::{Document, Node};

use super::model::{check_inertia, Joint, JointLimits, Link, SerialChain};
use super::output::FramePointMap;
use crate::error::{PlantError, Result};

/// What to build from a URDF tree: the tip link and the values of locked side joints.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct UrdfOptions {
    /// The link whose frame origin is the output point (default: the leaf at the end of
    /// the path with the most moving joints).
    pub tip_link: Option<String>,
    /// Joint values (rad or m) for moving joints off the path to the tip; any not listed
    /// is locked at 0, clamped to its limits. A `<mimic>` joint on the path may be listed
    /// too (then it is locked, not coupled).
    pub locked: Vec<(String, f64)>,
}

/// Something accepted with a caveat: the URDF file, the element's line, and what.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UrdfWarning {
    /// The URDF file (or `<URDF text>`).
    pub file: String,
    /// 1-based line of the element, when known.
    pub line: Option<usize>,
    /// What was accepted and how.
    pub message: String,
}

impl std::fmt::Display for UrdfWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some(l) = self.line {
            write!(f, ":{l}")?;
        }
        write!(f, ": {}", self.message)
    }
}

/// A chain loaded from a URDF tree, with its tip link and the loader's warnings.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfModel {
    /// The chain from the root to the tip link.
    pub chain: SerialChain,
    /// The tip link's name.
    pub tip_link: String,
    /// The tip link's frame in the frame of the chain's last link: rotation.
    pub tip_rotation: Rotation3<f64>,
    /// The tip link's frame origin in the frame of the chain's last link (m).
    pub tip_translation: Vector3<f64>,
    /// Joints locked, inertias accepted within tolerance.
    pub warnings: Vec<UrdfWarning>,
}

impl UrdfModel {
    /// A point given in the tip link's frame, in the last chain link's frame:
    /// `t + R offset`.
    pub fn tip_point(&self, offset: Vector3<f64>) -> Vector3<f64> {
        self.tip_translation + self.tip_rotation * offset
    }

    /// The output map `y = (x, y, z)` of the point `offset` of the tip link's frame.
    ///
    /// # Errors
    /// [`PlantError::NonFinite`] for a non-finite offset.
    pub fn output_map(&self, offset: Vector3<f64>) -> Result<FramePointMap> {
        FramePointMap::new(&self.chain, self.tip_point(offset))
    }

    /// The tip link's frame in the world at `q`: its rotation `R_n(q) R_tip` and origin
    /// `p_n(q) + R_n(q) t_tip`, with `(R_n, p_n)` the last chain link's frame by forward
    /// kinematics (docs/models.md 3) and `(R_tip, t_tip)` the fixed joints from it to the
    /// tip link.
    ///
    /// # Errors
    /// A `q` of the wrong length or not finite.
    pub fn tip_pose(&self, q: &[f64]) -> Result<(Matrix3<f64>, Vector3<f64>)> {
        let n = self.chain.nq_internal();
        crate::error::check_vec("q", q, n)?;
        if n == 0 {
            return Ok((self.tip_rotation.into_inner(), self.tip_translation));
        }
        Ok(super::kinematics::with_scratch(
            n,
            super::kinematics::FrameNa::zero(),
            |fr| {
                super::kinematics::frames_na(&self.chain, q, fr);
                let last = &fr[n - 1];
                (
                    last.r * self.tip_rotation.matrix(),
                    last.p + last.r * self.tip_translation,
                )
            },
        ))
    }
}

/// A URDF error without its position yet ([`at`] and the file are added on the way up).
fn invalid(what: impl Into<String>, reason: impl Into<String>) -> PlantError {
    PlantError::Urdf {
        file: String::new(),
        line: None,
        what: what.into(),
        reason: reason.into(),
    }
}

/// An error in the options rather than the file (`what` is `tip_link` or `locked`).
fn bad_option(what: &str, reason: impl Into<String>) -> PlantError {
    PlantError::InvalidOptions {
        what: what.into(),
        reason: reason.into(),
    }
}

fn line_of(node: Node<'_, '_>) -> usize {
    node.document().text_pos_at(node.range().start).row as usize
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
            line: Some(line_of(node)),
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

/// `m (|c|^2 1 - c c^T)`: the parallel-axis term (Featherstone 2008, sec. 2.13).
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
type Inertial = (f64, Vector3<f64>, Matrix3<f64>);

/// A link's inertial, and a warning (line, text) if its inertia is accepted within
/// tolerance.
fn inertial(link: Node<'_, '_>, name: &str) -> Result<(Inertial, Option<(usize, String)>)> {
    inertial_of(link, name).map_err(|e| at(e, link))
}

fn inertial_of(link: Node<'_, '_>, name: &str) -> Result<(Inertial, Option<(usize, String)>)> {
    let what = format!("link \"{name}\" <inertial>");
    let Some(inl) = child(link, "inertial") else {
        return Ok(((0.0, Vector3::zeros(), Matrix3::zeros()), None));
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
    let note = check_inertia(&iw, &i).map_err(|e| {
        let full = e.to_string();
        let reason = full
            .strip_prefix(&format!("{iw}: "))
            .unwrap_or(&full)
            .to_string();
        at(invalid(&iw, format!("bad inertia: {reason}")), inode)
    })?;
    let warning = note.map(|n| (line_of(inode), format!("{iw}: {n}")));
    Ok(((mass, pose.t, pose.r * i * pose.r.transpose()), warning))
}

/// `<mimic joint multiplier offset>`: `q = multiplier * q_leader + offset`.
struct Mimic {
    leader: String,
    multiplier: f64,
    offset: f64,
    line: usize,
}

/// One `<joint>` element, parsed.
struct UrdfJoint {
    name: String,
    kind: String,
    line: usize,
    parent: usize,
    child: usize,
    origin: Pose,
    axis: Vector3<f64>,
    limits: Option<JointLimits>,
    mimic: Option<Mimic>,
}

impl UrdfJoint {
    fn moving(&self) -> bool {
        self.kind != "fixed"
    }

    fn unit(&self) -> &'static str {
        if self.kind == "prismatic" {
            "m"
        } else {
            "rad"
        }
    }

    /// The joint's own motion at `q`: rotation about or translation along the unit axis.
    fn motion(&self, q: f64) -> Result<Pose> {
        let Some(axis) = Unit::try_new(self.axis, 1e-12) else {
            return Err(PlantError::Urdf {
                file: String::new(),
                line: Some(self.line),
                what: format!("joint \"{}\" <axis>", self.name),
                reason: "must be a nonzero vector".into(),
            });
        };
        Ok(match self.kind.as_str() {
            "fixed" => Pose::identity(),
            "prismatic" => Pose {
                r: Matrix3::identity(),
                t: axis.into_inner() * q,
            },
            _ => Pose {
                r: *Rotation3::from_axis_angle(&axis, q).matrix(),
                t: Vector3::zeros(),
            },
        })
    }
}

fn parse_joint(j: Node<'_, '_>, links: &HashMap<String, usize>) -> Result<UrdfJoint> {
    let name = attr(j, "name", "<joint>")?.to_string();
    let what = format!("joint \"{name}\"");
    let kind = attr(j, "type", &what)?.to_string();
    if !matches!(
        kind.as_str(),
        "revolute" | "continuous" | "prismatic" | "fixed"
    ) {
        let why = if matches!(kind.as_str(), "floating" | "planar") {
            format!("{kind} joints (several degrees of freedom) are not supported: agon models chains fixed at the base with revolute, continuous, prismatic or fixed joints")
        } else {
            format!("expected revolute, continuous, prismatic or fixed, got '{kind}'")
        };
        return Err(at(invalid(format!("{what} attribute 'type'"), why), j));
    }
    let link_of = |tag: &str| -> Result<usize> {
        let n = child(j, tag).ok_or_else(|| invalid(&what, format!("missing <{tag}>")))?;
        let l = attr(n, "link", &format!("{what} <{tag}>"))?;
        links.get(l).copied().ok_or_else(|| {
            invalid(
                format!("{what} <{tag}> attribute 'link'"),
                format!("no link named \"{l}\""),
            )
        })
    };
    let parent = link_of("parent").map_err(|e| at(e, j))?;
    let child_link = link_of("child").map_err(|e| at(e, j))?;
    let pose = origin(j, &what).map_err(|e| at(e, j))?;
    let axis = match child(j, "axis") {
        Some(a) => vec3(
            attr(a, "xyz", &format!("{what} <axis>"))?,
            &format!("{what} <axis> attribute 'xyz'"),
        )
        .map_err(|e| at(e, a))?,
        None => Vector3::x(),
    };
    let mut limits = None;
    if kind != "continuous" && kind != "fixed" {
        if let Some(l) = child(j, "limit") {
            let lw = format!("{what} <limit>");
            let opt = |k: &str| -> Result<Option<f64>> {
                l.attribute(k)
                    .map(|s| number(s, &format!("{lw} attribute '{k}'")))
                    .transpose()
                    .map_err(|e| at(e, l))
            };
            let (lower, upper) = (opt("lower")?.unwrap_or(0.0), opt("upper")?.unwrap_or(0.0));
            if lower > upper {
                return Err(at(
                    invalid(
                        lw,
                        format!(
                            "lower = {lower} is above upper = {upper}: expected lower <= upper"
                        ),
                    ),
                    l,
                ));
            }
            limits = Some(JointLimits {
                lower,
                upper,
                effort: opt("effort")?,
                velocity: opt("velocity")?,
            });
        }
    }
    let mimic = match child(j, "mimic") {
        None => None,
        Some(m) => {
            let mw = format!("{what} <mimic>");
            let leader = attr(m, "joint", &mw)?.to_string();
            let num = |k: &str, default: f64| -> Result<f64> {
                m.attribute(k)
                    .map_or(Ok(default), |s| number(s, &format!("{mw} attribute '{k}'")))
                    .map_err(|e| at(e, m))
            };
            Some(Mimic {
                leader,
                multiplier: num("multiplier", 1.0)?,
                offset: num("offset", 0.0)?,
                line: line_of(m),
            })
        }
    };
    Ok(UrdfJoint {
        name,
        kind,
        line: line_of(j),
        parent,
        child: child_link,
        origin: pose,
        axis,
        limits,
        mimic,
    })
}

impl SerialChain {
    /// Loads a serial chain from URDF text with the default [`UrdfOptions`] (see the
    /// module documentation for the supported subset); warnings are dropped, use
    /// [`SerialChain::from_urdf_str_with`] to see them.
    ///
    /// # Errors
    /// As [`SerialChain::from_urdf_str_with`].
    ///
    /// # References
    /// ROS URDF specification, <http://wiki.ros.org/urdf/XML>.
    pub fn from_urdf_str(text: &str) -> Result<Self> {
        Self::from_urdf_str_with(text, &UrdfOptions::default()).map(|m| m.chain)
    }

    /// Loads the chain from the root to the tip link of a URDF tree, with its tip frame
    /// and warnings (see the module documentation).
    ///
    /// # Errors
    /// [`PlantError::Urdf`] naming the element, attribute and line for malformed XML,
    /// missing or non-numeric attributes, unknown joint types (`floating`, `planar`),
    /// inertias beyond tolerance or negative masses, unknown links, several roots,
    /// cycles, no moving joint on the path, a `<limit>` with `lower > upper`, a
    /// `<mimic>` joint on the path or coupled to a chain joint; then the checks of
    /// [`SerialChain::with_gravity`], as a [`PlantError::Urdf`] without a line.
    /// [`PlantError::InvalidOptions`] (`what` = `tip_link` or `locked`) for an unknown
    /// tip, leaves that tie for the default tip, and unknown, fixed, on-path or
    /// out-of-limits locked joints.
    pub fn from_urdf_str_with(text: &str, options: &UrdfOptions) -> Result<UrdfModel> {
        Self::from_urdf_named(text, "<URDF text>", options)
    }

    /// As [`SerialChain::from_urdf_str_with`], naming `file` in its errors and warnings.
    fn from_urdf_named(text: &str, file: &str, options: &UrdfOptions) -> Result<UrdfModel> {
        let with_file = |e: PlantError| match e {
            PlantError::Urdf {
                line, what, reason, ..
            } => PlantError::Urdf {
                file: file.to_string(),
                line,
                what,
                reason,
            },
            e @ PlantError::InvalidOptions { .. } => e,
            // The chain's own checks after parsing (no element to point at).
            other => PlantError::Urdf {
                file: file.to_string(),
                line: None,
                what: "URDF".into(),
                reason: other.to_string(),
            },
        };
        let mut model = Self::parse_urdf(text, options).map_err(with_file)?;
        for w in &mut model.warnings {
            w.file = file.to_string();
        }
        Ok(model)
    }

    fn parse_urdf(text: &str, options: &UrdfOptions) -> Result<UrdfModel> {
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
        let mut warnings: Vec<(Option<usize>, String)> = Vec::new();
        // ---- links
        let mut index: HashMap<String, usize> = HashMap::new();
        let mut names: Vec<String> = Vec::new();
        let mut inertials: Vec<Inertial> = Vec::new();
        for l in robot.children().filter(|c| c.has_tag_name("link")) {
            let name = attr(l, "name", "<link>")?.to_string();
            if index.insert(name.clone(), names.len()).is_some() {
                return Err(at(
                    invalid(format!("link \"{name}\""), "duplicate link name"),
                    l,
                ));
            }
            let (inl, warning) = inertial(l, &name)?;
            if let Some((line, w)) = warning {
                warnings.push((Some(line), w));
            }
            names.push(name);
            inertials.push(inl);
        }
        let n_links = names.len();
        // ---- joints
        let mut joints: Vec<UrdfJoint> = Vec::new();
        let mut joint_index: HashMap<String, usize> = HashMap::new();
        let mut parent_joint: Vec<Option<usize>> = vec![None; n_links];
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); n_links];
        for j in robot.children().filter(|c| c.has_tag_name("joint")) {
            let uj = parse_joint(j, &index)?;
            let k = joints.len();
            if joint_index.insert(uj.name.clone(), k).is_some() {
                return Err(at(
                    invalid(format!("joint \"{}\"", uj.name), "duplicate joint name"),
                    j,
                ));
            }
            if parent_joint[uj.child].is_some() {
                return Err(at(
                    invalid(
                        format!("link \"{}\"", names[uj.child]),
                        "is the child of more than one joint",
                    ),
                    j,
                ));
            }
            parent_joint[uj.child] = Some(k);
            children[uj.parent].push(k);
            joints.push(uj);
        }
        // ---- the root, and every link reachable from it (preorder)
        let roots: Vec<usize> = (0..n_links)
            .filter(|&l| parent_joint[l].is_none())
            .collect();
        let root = match roots.as_slice() {
            [r] => *r,
            [] => return Err(invalid("URDF", "no root link (the joints form a cycle)")),
            many => {
                let list: Vec<String> = many.iter().map(|&l| format!("\"{}\"", names[l])).collect();
                return Err(invalid(
                    "URDF",
                    format!(
                        "expected one root link (a link that is no joint's child), found {}: {}",
                        many.len(),
                        list.join(", ")
                    ),
                ));
            }
        };
        let mut order: Vec<usize> = Vec::with_capacity(joints.len()); // joints, preorder
        let mut stack: Vec<usize> = children[root].iter().rev().copied().collect();
        while let Some(k) = stack.pop() {
            order.push(k);
            stack.extend(children[joints[k].child].iter().rev().copied());
        }
        if order.len() + 1 != n_links {
            let mut reached = vec![false; n_links];
            reached[root] = true;
            for &k in &order {
                reached[joints[k].child] = true;
            }
            let lost: Vec<String> = (0..n_links)
                .filter(|&l| !reached[l])
                .map(|l| format!("\"{}\"", names[l]))
                .collect();
            return Err(invalid(
                "URDF",
                format!(
                    "links {} are not reachable from the root link \"{}\": their joints form a cycle",
                    lost.join(", "),
                    names[root]
                ),
            ));
        }
        // ---- the locked values the user gave
        let mut user_lock: HashMap<usize, f64> = HashMap::new();
        for (name, v) in &options.locked {
            let Some(&k) = joint_index.get(name) else {
                let mut movable: Vec<&str> = joints
                    .iter()
                    .filter(|j| j.moving())
                    .map(|j| j.name.as_str())
                    .collect();
                movable.sort_unstable();
                return Err(bad_option(
                    "locked",
                    format!(
                        "no joint named \"{name}\"; the moving joints are: {}",
                        movable.join(", ")
                    ),
                ));
            };
            let j = &joints[k];
            if !j.moving() {
                return Err(bad_option(
                    "locked",
                    format!("joint \"{name}\" is fixed: there is nothing to lock"),
                ));
            }
            if !v.is_finite() {
                return Err(bad_option(
                    "locked",
                    format!("joint \"{name}\": expected a finite value, got {v}"),
                ));
            }
            if let Some(l) = j.limits.filter(|_| j.kind != "continuous") {
                if *v < l.lower || *v > l.upper {
                    return Err(bad_option(
                        "locked",
                        format!(
                            "joint \"{name}\" = {v} {} is outside its limits [{}, {}]",
                            j.unit(),
                            l.lower,
                            l.upper
                        ),
                    ));
                }
            }
            if user_lock.insert(k, *v).is_some() {
                return Err(bad_option(
                    "locked",
                    format!("joint \"{name}\" is locked twice"),
                ));
            }
        }
        // ---- the tip and the path to it
        let path_of = |link: usize| -> Vec<usize> {
            let mut p = Vec::new();
            let mut l = link;
            while let Some(k) = parent_joint[l] {
                p.push(k);
                l = joints[k].parent;
            }
            p.reverse();
            p
        };
        let tip = match &options.tip_link {
            Some(t) => *index.get(t).ok_or_else(|| {
                let mut leaves: Vec<&str> = (0..n_links)
                    .filter(|&l| children[l].is_empty())
                    .map(|l| names[l].as_str())
                    .collect();
                leaves.sort_unstable();
                bad_option(
                    "tip_link",
                    format!(
                        "no link named \"{t}\"; the leaf links are: {}",
                        leaves.join(", ")
                    ),
                )
            })?,
            None => {
                // Leaves ranked by the moving joints on their paths, first among those
                // whose path has no unlocked mimic and no user-locked joint; if there is
                // none such, among all (the path check below then says why).
                // A joint that another joint mimics (a gripper's leading finger) makes
                // its path unusable too, unless locked: its follower would be coupled.
                let leaders: std::collections::HashSet<&str> = joints
                    .iter()
                    .filter_map(|j| j.mimic.as_ref().map(|m| m.leader.as_str()))
                    .collect();
                // A coupled joint: a mimic (unless locked) or the leader of one.
                let coupled = |k: usize| match joints[k].mimic {
                    Some(_) => !user_lock.contains_key(&k),
                    None => leaders.contains(joints[k].name.as_str()),
                };
                // With `only_usable`, a leaf whose path crosses a coupled joint stands
                // for the link just before the first such joint (a gripper's fingers
                // stand for the hand).
                // At equal moving joints a leaf beats a stand-in (a Panda-like hand's
                // `panda_hand_tcp` beats the hand its fingers stand for).
                let rank = |only_usable: bool| -> (Vec<usize>, usize) {
                    let mut best: Vec<usize> = Vec::new();
                    let mut best_key = (0usize, false);
                    for leaf in (0..n_links).filter(|&l| children[l].is_empty()) {
                        let mut p = path_of(leaf);
                        let mut l = leaf;
                        if only_usable {
                            // A user-locked joint of the chain is refused below: such a
                            // path is no default.
                            let locked_on = p
                                .iter()
                                .any(|&k| joints[k].mimic.is_none() && user_lock.contains_key(&k));
                            if locked_on {
                                continue;
                            }
                            if let Some(cut) = p.iter().position(|&k| coupled(k)) {
                                l = joints[p[cut]].parent;
                                p.truncate(cut);
                            }
                        }
                        let n = p
                            .iter()
                            .filter(|&&k| joints[k].moving() && !user_lock.contains_key(&k))
                            .count();
                        let key = (n, l == leaf);
                        if key > best_key {
                            best_key = key;
                            best.clear();
                        }
                        if key == best_key && n > 0 && !best.contains(&l) {
                            best.push(l);
                        }
                    }
                    (best, best_key.0)
                };
                let (mut best, mut best_n) = rank(true);
                if best.is_empty() {
                    (best, best_n) = rank(false);
                }
                // Leaves that tie on the same moving joints (a UR's `tool0` and
                // `ft_frame` on the last link) differ by fixed frames only: the tip is
                // then their deepest common link, the end of the moving chain's frames.
                let moving_of = |l: usize| -> Vec<usize> {
                    path_of(l)
                        .into_iter()
                        .filter(|&k| joints[k].moving() && !user_lock.contains_key(&k))
                        .collect()
                };
                let common = match best.as_slice() {
                    [first, rest @ ..]
                        if !rest.is_empty()
                            && rest.iter().all(|&l| moving_of(l) == moving_of(*first)) =>
                    {
                        // Walk up from the first leaf to the deepest link above all.
                        let above = |anc: usize, mut l: usize| loop {
                            if l == anc {
                                break true;
                            }
                            match parent_joint[l] {
                                Some(k) => l = joints[k].parent,
                                None => break false,
                            }
                        };
                        let mut a = *first;
                        while !best.iter().all(|&l| above(a, l)) {
                            match parent_joint[a] {
                                Some(k) => a = joints[k].parent,
                                None => break,
                            }
                        }
                        Some(a)
                    }
                    _ => None,
                };
                match (common, best.as_slice()) {
                    (Some(a), _) => a,
                    (None, [one]) => *one,
                    (None, []) => return Err(invalid("URDF", "no revolute, continuous or prismatic joint on a path from the root to a leaf link")),
                    (None, many) => {
                        let list: Vec<String> =
                            many.iter().map(|&l| format!("\"{}\"", names[l])).collect();
                        return Err(bad_option(
                            "tip_link",
                            format!(
                                "the leaf links {} tie with {best_n} moving joints each on their paths from the root: choose the tip link (--tip LINK on the command line, tip_link = \"LINK\" in a design file)",
                                list.join(", ")
                            ),
                        ));
                    }
                }
            }
        };
        let tip_name = names[tip].clone();
        let path = path_of(tip);
        let mut on_path = vec![false; joints.len()];
        for &k in &path {
            on_path[k] = true;
        }
        for &k in &path {
            let j = &joints[k];
            match (&j.mimic, user_lock.contains_key(&k)) {
                (Some(m), false) => {
                    return Err(PlantError::Urdf {
                        file: String::new(),
                        line: Some(m.line),
                        what: format!("joint \"{}\" <mimic>", j.name),
                        reason: format!(
                            "mimics joint \"{}\" and is on the path to the tip link \"{tip_name}\": coupled joints on the chain are not supported; choose a tip whose path avoids it (--tip LINK, tip_link = \"LINK\") or lock it (--lock {}=VALUE, locked = {{ {} = VALUE }})",
                            m.leader, j.name, j.name
                        ),
                    })
                }
                (None, true) => {
                    return Err(bad_option(
                        "locked",
                        format!(
                            "joint \"{}\" is on the path to the tip link \"{tip_name}\": it is a joint of the chain and cannot be locked (choose another tip to lock it)",
                            j.name
                        ),
                    ))
                }
                _ => {}
            }
        }
        // ---- the value of every joint not in the chain
        let is_chain_joint =
            |k: usize| on_path[k] && joints[k].moving() && !user_lock.contains_key(&k);
        let mut lock_value: Vec<Option<f64>> = vec![None; joints.len()];
        for (k, j) in joints.iter().enumerate() {
            if !j.moving() || is_chain_joint(k) || j.mimic.is_some() {
                continue;
            }
            let (v, note) = match user_lock.get(&k) {
                Some(v) => (*v, String::new()),
                None => match j.limits.filter(|_| j.kind != "continuous") {
                    Some(l) if !(l.lower..=l.upper).contains(&0.0) => {
                        let v = if l.lower > 0.0 { l.lower } else { l.upper };
                        (
                            v,
                            format!(" (0 is outside its limits [{}, {}])", l.lower, l.upper),
                        )
                    }
                    _ => (0.0, String::new()),
                },
            };
            lock_value[k] = Some(v);
            warnings.push((
                Some(j.line),
                format!(
                    "joint \"{}\" ({}) is not on the path to tip \"{tip_name}\": locked at {v:?} {}{note}",
                    j.name,
                    j.kind,
                    j.unit()
                ),
            ));
        }
        // Mimic joints off the path (or locked on it by the user): their relation applied
        // to the locked leader, following chains of mimics.
        for (k, j) in joints.iter().enumerate() {
            let Some(m) = &j.mimic else { continue };
            if let Some(v) = user_lock.get(&k) {
                lock_value[k] = Some(*v);
                warnings.push((
                    Some(j.line),
                    format!(
                        "joint \"{}\" ({}) mimics \"{}\": locked at {v:?} {} as given, not coupled",
                        j.name,
                        j.kind,
                        m.leader,
                        j.unit()
                    ),
                ));
                continue;
            }
            let (mut a, mut b) = (m.multiplier, m.offset); // q = a q_leader + b
            let mut leader = m.leader.clone();
            let mut steps = 0;
            let value = loop {
                let mimic_err = |reason: String| PlantError::Urdf {
                    file: String::new(),
                    line: Some(m.line),
                    what: format!("joint \"{}\" <mimic>", j.name),
                    reason,
                };
                let Some(&l) = joint_index.get(&leader) else {
                    return Err(mimic_err(format!("no joint named \"{leader}\"")));
                };
                let lj = &joints[l];
                if !lj.moving() {
                    return Err(mimic_err(format!(
                        "joint \"{leader}\" is fixed: expected a moving joint to mimic"
                    )));
                }
                if is_chain_joint(l) {
                    return Err(mimic_err(format!(
                        "follows joint \"{leader}\", a joint of the chain to tip \"{tip_name}\": coupled joints are not supported; lock it (--lock {}=VALUE, locked = {{ {} = VALUE }}) or choose another tip",
                        j.name, j.name
                    )));
                }
                if let Some(v) =
                    lock_value[l].filter(|_| lj.mimic.is_none() || user_lock.contains_key(&l))
                {
                    break a * v + b;
                }
                match &lj.mimic {
                    Some(lm) if steps < joints.len() => {
                        b += a * lm.offset;
                        a *= lm.multiplier;
                        leader = lm.leader.clone();
                        steps += 1;
                    }
                    _ => return Err(mimic_err("the <mimic> joints form a cycle".into())),
                }
            };
            lock_value[k] = Some(value);
            warnings.push((
                Some(j.line),
                format!(
                    "joint \"{}\" ({}) mimics \"{}\" and is not on the path to tip \"{tip_name}\": locked at {value:?} {} (multiplier {} and offset {} applied to its locked leader)",
                    j.name, j.kind, m.leader, j.unit(), m.multiplier, m.offset
                ),
            ));
        }
        // ---- bodies: every link in the frame of the chain body it is fixed to
        let mut body_of: Vec<Option<usize>> = vec![None; n_links];
        let mut pose: Vec<Pose> = vec![Pose::identity(); n_links];
        let mut chain_joints: Vec<Joint> = Vec::new();
        let mut body_names: Vec<String> = Vec::new();
        for &k in &order {
            let j = &joints[k];
            let placed = pose[j.parent].then(&j.origin);
            if is_chain_joint(k) {
                let axis_parent = placed.r * j.axis;
                let rot = Rotation3::from_matrix_unchecked(placed.r);
                let mut joint = if j.kind == "prismatic" {
                    Joint::prismatic(&j.name, axis_parent)
                } else {
                    Joint::revolute(&j.name, axis_parent)
                }
                .with_placement(rot, placed.t);
                if let Some(l) = j.limits {
                    joint = joint.with_limits(l);
                }
                body_of[j.child] = Some(chain_joints.len());
                pose[j.child] = Pose::identity();
                chain_joints.push(joint);
                body_names.push(names[j.child].clone());
            } else {
                let q = lock_value[k].unwrap_or(0.0);
                pose[j.child] = placed.then(&j.motion(q)?);
                body_of[j.child] = body_of[j.parent];
            }
        }
        if chain_joints.is_empty() {
            return Err(invalid(
                "URDF",
                format!("no revolute, continuous or prismatic joint on the path from the root link \"{}\" to the tip link \"{tip_name}\"", names[root]),
            ));
        }
        let mut bodies = vec![Body::zero(); chain_joints.len()];
        for l in 0..n_links {
            if let Some(b) = body_of[l] {
                let (m, c, i) = inertials[l];
                let p = pose[l];
                bodies[b].add(m, p.r * c + p.t, p.r * i * p.r.transpose());
            }
        }
        let links: Vec<Link> = bodies
            .into_iter()
            .zip(&body_names)
            .map(|(b, n)| b.to_link(n))
            .collect();
        if body_of[tip] != Some(chain_joints.len() - 1) {
            return Err(invalid(
                "URDF",
                format!("the tip link \"{tip_name}\" is not carried by the chain's last joint"),
            ));
        }
        let chain = SerialChain::new(chain_joints, links)?;
        let tip_pose = pose[tip];
        Ok(UrdfModel {
            chain,
            tip_link: tip_name,
            tip_rotation: Rotation3::from_matrix_unchecked(tip_pose.r),
            tip_translation: tip_pose.t,
            warnings: warnings
                .into_iter()
                .map(|(line, message)| UrdfWarning {
                    file: String::new(),
                    line,
                    message,
                })
                .collect(),
        })
    }

    /// Loads a serial chain from a URDF file with the default [`UrdfOptions`].
    ///
    /// # Errors
    /// As [`SerialChain::from_urdf_file_with`].
    pub fn from_urdf_file(path: &Path) -> Result<Self> {
        Self::from_urdf_file_with(path, &UrdfOptions::default()).map(|m| m.chain)
    }

    /// Loads the chain to the tip link of a URDF file, with its tip frame and warnings.
    ///
    /// # Errors
    /// [`PlantError::Urdf`] naming the path if the file cannot be read, then
    /// as [`SerialChain::from_urdf_str_with`].
    pub fn from_urdf_file_with(path: &Path, options: &UrdfOptions) -> Result<UrdfModel> {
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
        Self::from_urdf_named(text, &file, options)
    }
}
