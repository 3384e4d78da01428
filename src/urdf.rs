//! Reading a URDF file into a [`Model`], with every check urdf-rs leaves out.
//!
//! urdf-rs accepts unknown parent links, cycles, duplicate names, a link with two parents, a
//! mimic of an unknown joint, a revolute joint without `<limit>` and NaN numbers, and its own
//! errors carry no line. So the XML is first read with roxmltree (line numbers, which elements
//! are present), then by urdf-rs, and the tree is checked here; every message names the file and
//! the link or joint.

use std::collections::HashMap;
use std::path::Path;

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

use crate::error::{Error, Result};
use crate::model::{Body, Dof, Frame, Inertia, JointInfo, JointKind, JointRole, Model};
use crate::spatial::Pose;

/// Reads and checks the URDF file at `path`.
pub fn load(path: &Path) -> Result<Model> {
    let file = path.display().to_string();
    let text = std::fs::read(path).map_err(|e| {
        let why = match e.kind() {
            std::io::ErrorKind::NotFound => "no such file".to_string(),
            std::io::ErrorKind::PermissionDenied => "permission denied: cannot read the file".to_string(),
            std::io::ErrorKind::IsADirectory => "is a directory, not a URDF file".to_string(),
            _ => format!("cannot read the file ({e})"),
        };
        Error::input(&file, "", why)
    })?;
    let text = String::from_utf8(text).map_err(|e| {
        Error::input(
            &file,
            "",
            format!("not UTF-8 text (byte {})", e.utf8_error().valid_up_to()),
        )
    })?;
    parse(&text, &file)
}

/// Parses URDF text; `file` names it in error messages.
pub fn parse(text: &str, file: &str) -> Result<Model> {
    let source = Source::scan(text, file)?;
    let robot = urdf_rs::read_from_string(text).map_err(|e| {
        let why = e.to_string();
        let why = first_line(&why);
        Error::input(
            file,
            "",
            format!("not a valid URDF: {}", why.strip_prefix("custom: ").unwrap_or(why)),
        )
    })?;
    build(&robot, &source, file)
}

fn first_line(s: &str) -> &str {
    s.lines().next().unwrap_or(s)
}

/// A number for a message: up to 6 significant digits, no trailing zeros, no `-0`.
fn num(x: f64) -> String {
    if !x.is_finite() {
        return x.to_string();
    }
    if x == 0.0 {
        return "0".to_string();
    }
    let magnitude = x.abs().log10().floor();
    if !(-4.0..6.0).contains(&magnitude) {
        return format!("{x:.5e}");
    }
    let decimals = (5.0 - magnitude).max(0.0) as usize;
    let text = format!("{x:.decimals$}");
    let text = if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.')
    } else {
        &text
    };
    if text == "-0" {
        "0".to_string()
    } else {
        text.to_string()
    }
}

/// Line and column of a roxmltree error, and a message without the position roxmltree appends.
fn xml_error(e: &roxmltree::Error, text: &str) -> (String, String) {
    let pos = e.pos();
    match e {
        roxmltree::Error::UnexpectedCloseTag(expected, actual, _) => (
            format!("line {}, column {}", pos.row, pos.col),
            format!("malformed XML: </{actual}> found while <{expected}> is still open (a <{expected}> is not closed)"),
        ),
        roxmltree::Error::UnclosedRootNode => (
            format!("line {} (end of file)", text.lines().count().max(1)),
            "malformed XML: the top element is never closed".to_string(),
        ),
        roxmltree::Error::NoRootNode => (
            "line 1".to_string(),
            "malformed XML: the file has no element (is it empty?)".to_string(),
        ),
        _ => {
            let why = e.to_string();
            let suffix = format!(" at {}:{}", pos.row, pos.col);
            let why = why.strip_suffix(&suffix).unwrap_or(&why);
            (
                format!("line {}, column {}", pos.row, pos.col),
                format!("malformed XML: {why}"),
            )
        }
    }
}

/// What the raw XML says that urdf-rs forgets: where each element is, and which children exist.
struct Source {
    links: HashMap<String, ElementInfo>,
    joints: HashMap<String, ElementInfo>,
}

#[derive(Default)]
struct ElementInfo {
    line: u32,
    has_limit: bool,
    has_inertial: bool,
    /// Which of `lower`, `upper`, `effort`, `velocity` the `<limit>` gives.
    limit_given: [bool; 4],
}

/// The attributes urdf-rs reads as numbers, by element, with how many numbers each holds.
const NUMBERS: &[(&str, &[(&str, usize)])] = &[
    ("origin", &[("xyz", 3), ("rpy", 3)]),
    ("axis", &[("xyz", 3)]),
    ("mass", &[("value", 1)]),
    (
        "inertia",
        &[("ixx", 1), ("ixy", 1), ("ixz", 1), ("iyy", 1), ("iyz", 1), ("izz", 1)],
    ),
    (
        "limit",
        &[
            ("lower", 1),
            ("upper", 1),
            ("effort", 1),
            ("velocity", 1),
            ("acceleration", 1),
            ("deceleration", 1),
            ("jerk", 1),
        ],
    ),
    ("mimic", &[("multiplier", 1), ("offset", 1)]),
    ("dynamics", &[("damping", 1), ("friction", 1)]),
    (
        "safety_controller",
        &[
            ("soft_lower_limit", 1),
            ("soft_upper_limit", 1),
            ("k_position", 1),
            ("k_velocity", 1),
        ],
    ),
    ("calibration", &[("rising", 1), ("falling", 1)]),
    ("box", &[("size", 3)]),
    ("cylinder", &[("radius", 1), ("length", 1)]),
    ("capsule", &[("radius", 1), ("length", 1)]),
    ("sphere", &[("radius", 1)]),
    ("mesh", &[("scale", 3)]),
    ("color", &[("rgba", 4)]),
];

/// Attributes urdf-rs cannot do without, by element.
const REQUIRED: &[(&str, &[&str])] = &[
    ("parent", &["link"]),
    ("child", &["link"]),
    ("mass", &["value"]),
    ("inertia", &["ixx", "ixy", "ixz", "iyy", "iyz", "izz"]),
    ("mimic", &["joint"]),
    ("box", &["size"]),
    ("cylinder", &["radius", "length"]),
    ("capsule", &["radius", "length"]),
    ("sphere", &["radius"]),
    ("mesh", &["filename"]),
];

const JOINT_TYPES: [&str; 7] = [
    "revolute",
    "continuous",
    "prismatic",
    "fixed",
    "floating",
    "planar",
    "spherical",
];

/// True when the `<robot version>` is 1.2 or later (urdf-rs then fills omitted limits with
/// infinity). Like urdf-rs, a missing or malformed version means 1.0.
fn version_at_least_1_2(root: roxmltree::Node) -> bool {
    let Some(v) = root.attribute("version") else {
        return false;
    };
    let mut parts = v.trim().split('.');
    let major = parts.next().and_then(|p| p.parse::<u32>().ok());
    let minor = parts.next().and_then(|p| p.parse::<u32>().ok());
    match (major, minor, parts.next()) {
        (Some(major), Some(minor), None) => (major, minor) >= (1, 2),
        _ => false,
    }
}

/// What a value urdf-rs cannot read as `count` numbers looks like to a person.
fn number_problem(value: &str, count: usize) -> Option<String> {
    let parts: Vec<&str> = value.split_whitespace().collect();
    let parsed = parts.iter().all(|p| p.parse::<f64>().is_ok());
    if parts.len() == count && parsed {
        return None;
    }
    let hint = if value.contains("${") || value.contains("$(") {
        " (a xacro expression: run xacro to expand the file first)"
    } else {
        ""
    };
    Some(if count == 1 {
        format!("is not a number{hint}")
    } else if parsed {
        format!("has {} numbers, {count} expected{hint}", parts.len())
    } else {
        format!("is not {count} numbers{hint}")
    })
}

/// Checks that a `<link>`, `<joint>` or `<material>` element and everything inside it holds what
/// urdf-rs needs, so that its errors (which name no element) are not the ones a person sees.
fn check_element(doc: &roxmltree::Document, node: roxmltree::Node, place: &str, file: &str) -> Result<()> {
    let line_of = |n: roxmltree::Node| doc.text_pos_at(n.range().start).row;
    let tag = node.tag_name().name();
    if tag == "joint" {
        match node.attribute("type") {
            None => return Err(Error::input(file, place, "<joint> has no type attribute")),
            Some(t) if !JOINT_TYPES.contains(&t) => {
                let hint = crate::model::closest(t, JOINT_TYPES.iter().copied())
                    .map_or(String::new(), |c| format!(" (did you mean '{c}'?)"));
                return Err(Error::input(
                    file,
                    place,
                    format!(
                        "unknown joint type '{t}'{hint}; URDF joint types are {}",
                        JOINT_TYPES.join(", ")
                    ),
                ));
            }
            Some(_) => {}
        }
        for needed in ["parent", "child"] {
            if !node.children().any(|c| c.has_tag_name(needed)) {
                return Err(Error::input(file, place, format!("<joint> has no <{needed}> element")));
            }
        }
    }
    for inertial in node.children().filter(|c| c.has_tag_name("inertial")) {
        for needed in ["mass", "inertia"] {
            if !inertial.children().any(|c| c.has_tag_name(needed)) {
                return Err(Error::input(
                    file,
                    place,
                    format!("<inertial> on line {} has no <{needed}> element", line_of(inertial)),
                ));
            }
        }
    }
    for n in node.descendants().filter(|n| n.is_element()) {
        let name = n.tag_name().name();
        if let Some((_, attrs)) = REQUIRED.iter().find(|(t, _)| *t == name) {
            if let Some(missing) = attrs.iter().find(|a| n.attribute(**a).is_none()) {
                return Err(Error::input(
                    file,
                    place,
                    format!("<{name}> on line {} has no {missing} attribute", line_of(n)),
                ));
            }
        }
        if let Some((_, attrs)) = NUMBERS.iter().find(|(t, _)| *t == name) {
            for &(attr, count) in *attrs {
                let Some(value) = n.attribute(attr) else { continue };
                if let Some(why) = number_problem(value, count) {
                    return Err(Error::input(
                        file,
                        place,
                        format!("<{name}> {attr}=\"{value}\" on line {} {why}", line_of(n)),
                    ));
                }
            }
        }
    }
    Ok(())
}

impl Source {
    fn scan(text: &str, file: &str) -> Result<Source> {
        let options = roxmltree::ParsingOptions {
            allow_dtd: true,
            ..roxmltree::ParsingOptions::default()
        };
        let doc = roxmltree::Document::parse_with_options(text, options).map_err(|e| {
            let (place, why) = xml_error(&e, text);
            Error::input(file, place, why)
        })?;
        let root = doc.root_element();
        let root_line = doc.text_pos_at(root.range().start).row;
        if root.tag_name().name() != "robot" {
            return Err(Error::input(
                file,
                format!("line {root_line}"),
                format!("the top element is <{}>, a URDF needs <robot>", root.tag_name().name()),
            ));
        }
        let v1_2 = version_at_least_1_2(root);
        let mut links = HashMap::new();
        let mut joints = HashMap::new();
        for node in root.children().filter(|n| n.is_element()) {
            let tag = node.tag_name().name();
            if tag != "link" && tag != "joint" && tag != "material" {
                continue;
            }
            let line = doc.text_pos_at(node.range().start).row;
            let Some(name) = node.attribute("name") else {
                return Err(Error::input(
                    file,
                    format!("line {line}"),
                    format!("<{tag}> has no name attribute"),
                ));
            };
            let place = format!("{tag} '{name}' (line {line})");
            check_element(&doc, node, &place, file)?;
            if tag == "material" {
                continue;
            }
            let limit = node.children().find(|c| c.has_tag_name("limit"));
            if let Some(limit) = limit {
                if !v1_2 && limit.attribute("velocity").is_none() {
                    return Err(Error::input(
                        file,
                        &place,
                        format!(
                            "<limit> on line {} has no velocity attribute (URDF requires effort and velocity)",
                            doc.text_pos_at(limit.range().start).row
                        ),
                    ));
                }
            }
            let given = |attr: &str| limit.is_some_and(|l| l.attribute(attr).is_some());
            let info = ElementInfo {
                line,
                has_limit: limit.is_some(),
                has_inertial: node.children().any(|c| c.has_tag_name("inertial")),
                limit_given: [given("lower"), given("upper"), given("effort"), given("velocity")],
            };
            let map = if tag == "link" { &mut links } else { &mut joints };
            if let Some(first) = map.get(name) {
                let first: &ElementInfo = first;
                return Err(Error::input(
                    file,
                    &place,
                    format!(
                        "duplicate {tag} name: '{name}' is already defined on line {}",
                        first.line
                    ),
                ));
            }
            map.insert(name.to_string(), info);
        }
        if links.is_empty() {
            let robot = match root.attribute("name") {
                Some(name) => format!("robot '{name}' (line {root_line})"),
                None => format!("<robot> (line {root_line})"),
            };
            return Err(Error::input(file, robot, "empty robot: no <link> elements"));
        }
        Ok(Source { links, joints })
    }

    fn link_place(&self, name: &str) -> String {
        match self.links.get(name) {
            Some(i) => format!("link '{name}' (line {})", i.line),
            None => format!("link '{name}'"),
        }
    }

    fn joint_place(&self, name: &str) -> String {
        match self.joints.get(name) {
            Some(i) => format!("joint '{name}' (line {})", i.line),
            None => format!("joint '{name}'"),
        }
    }
}

fn finite3(v: &[f64; 3]) -> bool {
    v.iter().all(|x| x.is_finite())
}

fn vec_text(v: &[f64; 3]) -> String {
    format!("{} {} {}", v[0], v[1], v[2])
}

/// An `<origin>` with a NaN or infinite number, said with the numbers.
fn origin_problem(what: &str, origin: &urdf_rs::Pose) -> Option<String> {
    for (attr, v) in [("xyz", &origin.xyz.0), ("rpy", &origin.rpy.0)] {
        if !finite3(v) {
            return Some(format!(
                "{what} {attr}=\"{}\" has a NaN or infinite number",
                vec_text(v)
            ));
        }
    }
    None
}

/// Checks one link's `<inertial>` and returns it in the link frame.
fn link_inertia(link: &urdf_rs::Link, src: &Source, file: &str) -> Result<Inertia> {
    let place = || src.link_place(&link.name);
    let has_inertial = src.links.get(&link.name).is_some_and(|i| i.has_inertial);
    if !has_inertial {
        return Ok(Inertia::ZERO);
    }
    let inertial = &link.inertial;
    let m = inertial.mass.value;
    let i = &inertial.inertia;
    if !m.is_finite() {
        return Err(Error::input(
            file,
            place(),
            format!("<mass> value {m} is not a finite number"),
        ));
    }
    let moments = [
        ("ixx", i.ixx),
        ("ixy", i.ixy),
        ("ixz", i.ixz),
        ("iyy", i.iyy),
        ("iyz", i.iyz),
        ("izz", i.izz),
    ];
    if let Some((what, v)) = moments.iter().find(|(_, v)| !v.is_finite()) {
        return Err(Error::input(
            file,
            place(),
            format!("<inertia> {what} {v} is not a finite number"),
        ));
    }
    if let Some(why) = origin_problem("<inertial> <origin>", &inertial.origin) {
        return Err(Error::input(file, place(), why));
    }
    if m < 0.0 {
        return Err(Error::input(file, place(), format!("negative mass {m} kg")));
    }
    let tensor = Matrix3::new(i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz);
    check_inertia_tensor(&tensor).map_err(|why| Error::input(file, place(), why))?;
    let pose = Pose::from_xyz_rpy(inertial.origin.xyz.0, inertial.origin.rpy.0);
    Ok(Inertia {
        mass: m,
        com: Vector3::zeros(),
        tensor,
    }
    .transformed(&pose))
}

/// A physical inertia tensor is positive semi-definite and its principal moments obey the
/// triangle inequality (each at most the sum of the other two).
pub fn check_inertia_tensor(t: &Matrix3<f64>) -> std::result::Result<(), String> {
    let scale = t.abs().max().max(f64::MIN_POSITIVE);
    let tol = 1e-9 * scale;
    let mut eig: Vec<f64> = SymmetricEigen::new(*t).eigenvalues.iter().copied().collect();
    eig.sort_by(f64::total_cmp);
    let (a, b, c) = (eig[0], eig[1], eig[2]);
    if a < -tol {
        return Err(format!(
            "inertia tensor is not positive semi-definite: its principal moments are {}, {} and {} kg m^2, and none may be negative",
            num(a),
            num(b),
            num(c)
        ));
    }
    // The largest moment is the only one that can exceed the sum of the other two.
    if c > a + b + tol {
        return Err(format!(
            "inertia tensor breaks the triangle inequality: principal moment {} kg m^2 exceeds the sum of the other two ({} + {}), which no rigid body can have",
            num(c),
            num(a),
            num(b)
        ));
    }
    Ok(())
}

fn build(robot: &urdf_rs::Robot, src: &Source, file: &str) -> Result<Model> {
    if robot.links.is_empty() {
        // The XML scan saw links, urdf-rs none: the two readers disagree about the document
        // (a processing instruction or markup urdf-rs reads differently).
        return Err(Error::input(
            file,
            "<robot>",
            "urdf-rs reads no <link> in this file although it has some; remove processing instructions or other markup before <robot>",
        ));
    }
    let link_index: HashMap<&str, usize> = robot
        .links
        .iter()
        .enumerate()
        .map(|(i, l)| (l.name.as_str(), i))
        .collect();
    let joint_index: HashMap<&str, usize> = robot
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| (j.name.as_str(), i))
        .collect();

    // Parents and children, with the structural checks.
    let mut parent_joint: Vec<Option<usize>> = vec![None; robot.links.len()];
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); robot.links.len()];
    for (ji, j) in robot.joints.iter().enumerate() {
        let place = src.joint_place(&j.name);
        let parent = *link_index
            .get(j.parent.link.as_str())
            .ok_or_else(|| Error::input(file, &place, format!("parent link '{}' does not exist", j.parent.link)))?;
        let child = *link_index
            .get(j.child.link.as_str())
            .ok_or_else(|| Error::input(file, &place, format!("child link '{}' does not exist", j.child.link)))?;
        if parent == child {
            return Err(Error::input(
                file,
                &place,
                format!("joins link '{}' to itself", j.parent.link),
            ));
        }
        if let Some(other) = parent_joint[child] {
            return Err(Error::input(
                file,
                src.link_place(&j.child.link),
                format!(
                    "has two parents: joint '{}' (from '{}') and joint '{}' (from '{}')",
                    robot.joints[other].name, robot.joints[other].parent.link, j.name, j.parent.link
                ),
            ));
        }
        parent_joint[child] = Some(ji);
        children[parent].push(ji);
    }
    // Following parent joints up from a link that never reaches a root ends in a cycle; this names
    // the cycle's first link and the loop, parent to child.
    let cycle_from = |start: usize| -> (usize, String) {
        let mut seen = vec![false; robot.links.len()];
        let mut l = start;
        while !seen[l] {
            seen[l] = true;
            l = parent_joint[l].map_or(l, |j| link_index[robot.joints[j].parent.link.as_str()]);
        }
        let mut path = vec![robot.links[l].name.as_str()];
        let mut k = l;
        loop {
            let j = parent_joint[k].expect("a link on a cycle has a parent joint");
            k = link_index[robot.joints[j].parent.link.as_str()];
            path.push(robot.links[k].name.as_str());
            if k == l {
                break;
            }
        }
        path.reverse();
        (l, path.join(" -> "))
    };
    let roots: Vec<usize> = (0..robot.links.len()).filter(|&l| parent_joint[l].is_none()).collect();
    match roots.len() {
        0 => {
            let (l, path) = cycle_from(0);
            return Err(Error::input(
                file,
                src.link_place(&robot.links[l].name),
                format!(
                    "the joints form a cycle ({path}): every link has a parent, so there is no root link; URDF describes trees only"
                ),
            ));
        }
        1 => {}
        _ => {
            let names: Vec<String> = roots
                .iter()
                .take(5)
                .map(|&l| format!("'{}'", robot.links[l].name))
                .collect();
            return Err(Error::input(
                file,
                "<robot>",
                format!(
                    "several root links ({} links have no parent joint: {}{}); a URDF tree has one root",
                    roots.len(),
                    names.join(", "),
                    if roots.len() > 5 { ", ..." } else { "" }
                ),
            ));
        }
    }
    let root = roots[0];

    // Depth-first order from the root; links not reached sit on a cycle.
    let mut order: Vec<usize> = Vec::with_capacity(robot.joints.len()); // joints, parents first
    let mut stack: Vec<usize> = children[root].iter().rev().copied().collect();
    let mut reached = vec![false; robot.links.len()];
    reached[root] = true;
    while let Some(ji) = stack.pop() {
        let child = link_index[robot.joints[ji].child.link.as_str()];
        reached[child] = true;
        order.push(ji);
        stack.extend(children[child].iter().rev());
    }
    if let Some(l) = reached.iter().position(|r| !r) {
        let (l, path) = cycle_from(l);
        return Err(Error::input(
            file,
            src.link_place(&robot.links[l].name),
            format!(
                "lies on a cycle of joints ({path}) that does not reach the root link '{}'; URDF describes trees only",
                robot.links[root].name
            ),
        ));
    }

    // Per-joint checks and kinds.
    let mut kinds: Vec<Option<JointKind>> = vec![None; robot.joints.len()];
    for (ji, j) in robot.joints.iter().enumerate() {
        let place = src.joint_place(&j.name);
        if let Some(why) = origin_problem("<origin>", &j.origin) {
            return Err(Error::input(file, &place, why));
        }
        let kind = match j.joint_type {
            urdf_rs::JointType::Fixed => None,
            urdf_rs::JointType::Revolute => Some(JointKind::Revolute),
            urdf_rs::JointType::Continuous => Some(JointKind::Continuous),
            urdf_rs::JointType::Prismatic => Some(JointKind::Prismatic),
            ref other => {
                let name = format!("{other:?}").to_lowercase();
                return Err(Error::input(
                    file,
                    &place,
                    format!("joint type '{name}' is not supported yet (revolute, continuous, prismatic and fixed are)"),
                ));
            }
        };
        if let Some(kind) = kind {
            if !finite3(&j.axis.xyz) {
                return Err(Error::input(
                    file,
                    &place,
                    format!(
                        "<axis> xyz=\"{}\" has a NaN or infinite number",
                        vec_text(&j.axis.xyz.0)
                    ),
                ));
            }
            if Vector3::from(j.axis.xyz.0).norm() < 1e-12 {
                return Err(Error::input(
                    file,
                    &place,
                    "zero <axis>: a moving joint needs a direction",
                ));
            }
            if kind != JointKind::Continuous {
                let has_limit = src.joints.get(&j.name).is_some_and(|i| i.has_limit);
                if !has_limit {
                    return Err(Error::input(
                        file,
                        &place,
                        format!(
                            "{} joint has no <limit>: URDF requires lower, upper, effort and velocity",
                            kind.urdf_name()
                        ),
                    ));
                }
                let l = &j.limit;
                let given = src.joints.get(&j.name).map_or([false; 4], |i| i.limit_given);
                for (k, what, v) in [(0, "lower", l.lower), (1, "upper", l.upper)] {
                    if v.is_finite() {
                        continue;
                    }
                    let why = if given[k] {
                        format!("<limit> {what} is {v}, not a finite number")
                    } else {
                        // URDF 1.2 reads an omitted limit as no limit.
                        format!(
                            "<limit> gives no {what} limit: a {} joint needs finite position limits (a joint without them is 'continuous')",
                            kind.urdf_name()
                        )
                    };
                    return Err(Error::input(file, &place, why));
                }
                if l.lower > l.upper {
                    return Err(Error::input(
                        file,
                        &place,
                        format!("lower limit {} is above upper limit {}", l.lower, l.upper),
                    ));
                }
            }
            let l = &j.limit;
            let given = src.joints.get(&j.name).map_or([false; 4], |i| i.limit_given);
            for (k, what, v) in [(2, "effort", l.effort), (3, "velocity", l.velocity)] {
                // An omitted effort or velocity is read as 0 (URDF 1.0) or infinity (URDF 1.2):
                // both mean "no limit given".
                if given[k] && !v.is_finite() {
                    return Err(Error::input(
                        file,
                        &place,
                        format!("<limit> {what} is {v}, not a finite number"),
                    ));
                }
                if v < 0.0 {
                    return Err(Error::input(file, &place, format!("<limit> {what} {v} is negative")));
                }
            }
        }
        kinds[ji] = kind;
    }

    // Mimic joints: resolve to the degree of freedom they follow (mimics of mimics compose).
    let mut dofs: Vec<Dof> = Vec::new();
    let mut dof_of_joint: Vec<Option<usize>> = vec![None; robot.joints.len()];
    for &ji in &order {
        let j = &robot.joints[ji];
        if let (Some(kind), None) = (kinds[ji], &j.mimic) {
            dof_of_joint[ji] = Some(dofs.len());
            let limited = kind != JointKind::Continuous;
            dofs.push(Dof {
                name: j.name.clone(),
                kind,
                body: usize::MAX,
                lower: if limited { j.limit.lower } else { f64::NEG_INFINITY },
                upper: if limited { j.limit.upper } else { f64::INFINITY },
                effort: (j.limit.effort > 0.0 && j.limit.effort.is_finite()).then_some(j.limit.effort),
                velocity: (j.limit.velocity > 0.0 && j.limit.velocity.is_finite()).then_some(j.limit.velocity),
            });
        }
    }
    let resolve_mimic = |start: usize| -> Result<(usize, f64, f64)> {
        let (mut scale, mut offset) = (1.0, 0.0);
        let mut chain = vec![start];
        let mut ji = start;
        loop {
            let j = &robot.joints[ji];
            let Some(m) = &j.mimic else {
                return Ok((
                    dof_of_joint[ji].expect("non-mimic moving joint has a dof"),
                    scale,
                    offset,
                ));
            };
            // Problems are reported at the joint whose <mimic> has them.
            let place = src.joint_place(&j.name);
            let mult = m.multiplier.unwrap_or(1.0);
            let off = m.offset.unwrap_or(0.0);
            if !mult.is_finite() || !off.is_finite() {
                return Err(Error::input(
                    file,
                    &place,
                    format!("<mimic> multiplier {mult} or offset {off} is not a finite number"),
                ));
            }
            let target = *joint_index.get(m.joint.as_str()).ok_or_else(|| {
                let hint = crate::model::closest(&m.joint, robot.joints.iter().map(|j| j.name.as_str()))
                    .map_or(String::new(), |c| format!(" (did you mean '{c}'?)"));
                Error::input(
                    file,
                    &place,
                    format!("<mimic> names joint '{}', which does not exist{hint}", m.joint),
                )
            })?;
            if kinds[target].is_none() {
                return Err(Error::input(
                    file,
                    &place,
                    format!("<mimic> names joint '{}', which is fixed", m.joint),
                ));
            }
            if let Some(k) = chain.iter().position(|&c| c == target) {
                let names: Vec<&str> = chain[k..]
                    .iter()
                    .chain(std::iter::once(&target))
                    .map(|&c| robot.joints[c].name.as_str())
                    .collect();
                return Err(Error::input(
                    file,
                    src.joint_place(&robot.joints[target].name),
                    format!(
                        "<mimic> joints form a cycle ({}): none of them has a value to follow",
                        names.join(" mimics ")
                    ),
                ));
            }
            // q_j = mult * q_target + off, and q_target = scale' * q + offset'.
            offset += scale * off;
            scale *= mult;
            chain.push(target);
            ji = target;
        }
    };

    // Lump links: each link belongs to the body of the nearest moving joint above it.
    let mut link_body: Vec<Option<usize>> = vec![None; robot.links.len()];
    let mut link_offset: Vec<Pose> = vec![Pose::IDENTITY; robot.links.len()];
    let mut bodies: Vec<Body> = Vec::new();
    let mut base_inertia = link_inertia(&robot.links[root], src, file)?;
    // Each link's own inertia, in its own frame, kept on its frame.
    let mut own_inertia: Vec<Inertia> = vec![Inertia::ZERO; robot.links.len()];
    own_inertia[root] = base_inertia;
    let mut joints_info = Vec::with_capacity(order.len());
    for &ji in &order {
        let j = &robot.joints[ji];
        let parent = link_index[j.parent.link.as_str()];
        let child = link_index[j.child.link.as_str()];
        let origin = link_offset[parent].compose(&Pose::from_xyz_rpy(j.origin.xyz.0, j.origin.rpy.0));
        let axis = Vector3::from(j.axis.xyz.0);
        let axis = if axis.norm() > 0.0 { axis.normalize() } else { axis };
        let inertia = link_inertia(&robot.links[child], src, file)?;
        own_inertia[child] = inertia;
        let role;
        match kinds[ji] {
            None => {
                role = JointRole::Fixed;
                link_body[child] = link_body[parent];
                link_offset[child] = origin;
                let lumped = inertia.transformed(&origin);
                match link_body[parent] {
                    Some(b) => bodies[b].inertia = bodies[b].inertia.combined(&lumped),
                    None => base_inertia = base_inertia.combined(&lumped),
                }
            }
            Some(kind) => {
                let (dof, scale, offset) = resolve_mimic(ji)?;
                role = match &j.mimic {
                    None => JointRole::Dof(dof),
                    Some(m) => JointRole::Mimic {
                        joint: m.joint.clone(),
                        multiplier: m.multiplier.unwrap_or(1.0),
                        offset: m.offset.unwrap_or(0.0),
                    },
                };
                let index = bodies.len();
                if j.mimic.is_none() {
                    dofs[dof].body = index;
                }
                bodies.push(Body {
                    link: j.child.link.clone(),
                    joint: j.name.clone(),
                    parent: link_body[parent],
                    subtree_end: index + 1,
                    origin_turns: origin.rot != nalgebra::Matrix3::identity(),
                    origin,
                    axis,
                    kind,
                    dof,
                    scale,
                    offset,
                    inertia,
                });
                link_body[child] = Some(index);
                link_offset[child] = Pose::IDENTITY;
            }
        }
        joints_info.push(JointInfo {
            name: j.name.clone(),
            urdf_type: match kinds[ji] {
                None => "fixed",
                Some(k) => k.urdf_name(),
            },
            parent: j.parent.link.clone(),
            child: j.child.link.clone(),
            axis,
            role,
            lower: j.limit.lower,
            upper: j.limit.upper,
        });
    }
    // Subtree ranges: depth-first order makes each subtree contiguous.
    for i in (0..bodies.len()).rev() {
        if let Some(p) = bodies[i].parent {
            bodies[p].subtree_end = bodies[p].subtree_end.max(bodies[i].subtree_end);
        }
    }
    let frames = robot
        .links
        .iter()
        .enumerate()
        .map(|(l, link)| Frame {
            name: link.name.clone(),
            body: link_body[l],
            offset: link_offset[l],
            inertia: own_inertia[l],
        })
        .collect();
    Ok(Model::new(
        robot.name.clone(),
        robot.links[root].name.clone(),
        bodies,
        dofs,
        frames,
        joints_info,
        base_inertia,
    ))
}
