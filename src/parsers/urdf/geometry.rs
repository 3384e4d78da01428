//! A link's shapes from its `<collision>` elements, or its `<visual>` ones when it has no
//! collision geometry, for clearance ([`crate::multibody::collision`]).
//!
//! Primitives become [`Convex`] shapes: a box is itself, a sphere a capsule of no length, a
//! cylinder of radius r and length L the capsule of radius r whose ends are flush with the
//! cylinder's end faces (length L - 2r between the centres of its caps: it leaves out the rims
//! of the end faces, at most `r (1 - 1/sqrt 2)` from the capsule), or, when L < 2r (a disc),
//! the box 2r x 2r x L around it; a `<capsule radius length>` (an extension some tools write)
//! is a capsule. A mesh, or a primitive whose numbers cannot be read, is left out and listed
//! ([`Shapes::skipped`]): geometry never stops a model.

use roxmltree::Node;

use crate::multibody::collision::{LinkShape, Shapes};
use crate::spatial::shapes::Convex;
use crate::spatial::Pose;

/// Adds the shapes of the `<link>` `node` (called `name`) to `shapes`.
pub(super) fn read(node: Node, name: &str, shapes: &mut Shapes) {
    let of = |tag: &str| -> Vec<Node> {
        node.children()
            .filter(|c| c.is_element() && c.tag_name().namespace() == node.tag_name().namespace())
            .filter(|c| c.has_tag_name(tag))
            .collect()
    };
    let (elements, source) = match of("collision") {
        c if !c.is_empty() => (c, "collision"),
        _ => (of("visual"), "visual"),
    };
    for e in elements {
        let origin = e.children().find(|c| c.has_tag_name("origin"));
        let local = match origin {
            None => Some(Pose::IDENTITY),
            Some(o) => (|| {
                let xyz = numbers::<3>(o.attribute("xyz").unwrap_or("0 0 0"))?;
                let rpy = numbers::<3>(o.attribute("rpy").unwrap_or("0 0 0"))?;
                Some(Pose::from_xyz_rpy(xyz, rpy))
            })(),
        };
        let Some(geometry) = e.children().find(|c| c.has_tag_name("geometry")) else {
            continue;
        };
        let Some(g) = geometry.children().find(|c| c.is_element()) else {
            continue;
        };
        match (primitive(g), local) {
            (Some((shape, extra)), Some(local)) => shapes.items.push(LinkShape {
                link: name.to_string(),
                shape,
                local: local.compose(&extra),
                source,
            }),
            _ => {
                let what = match g.tag_name().name() {
                    "mesh" => format!("mesh {}", g.attribute("filename").unwrap_or("")),
                    other => format!("<{other}> whose numbers cannot be read"),
                };
                shapes.skipped.push(format!("link '{name}': {source} {what}"));
            }
        }
    }
}

/// `count` finite numbers from an attribute's text.
fn numbers<const N: usize>(text: &str) -> Option<[f64; N]> {
    let parts: Vec<f64> = text
        .split_whitespace()
        .map(|p| p.parse::<f64>().ok())
        .collect::<Option<_>>()?;
    let out: [f64; N] = parts.try_into().ok()?;
    out.iter().all(|v| v.is_finite()).then_some(out)
}

/// One positive finite number.
fn positive(node: Node, attr: &str) -> Option<f64> {
    let [v] = numbers::<1>(node.attribute(attr)?)?;
    (v > 0.0).then_some(v)
}

/// The shape of a primitive, and where it sits in the element's frame (a capsule lies along its
/// z axis, as a URDF cylinder does).
fn primitive(g: Node) -> Option<(Convex, Pose)> {
    let shape = match g.tag_name().name() {
        "box" => {
            let size = numbers::<3>(g.attribute("size")?)?;
            if size.iter().any(|s| *s <= 0.0) {
                return None;
            }
            Convex::cuboid(size)
        }
        "sphere" => Convex::sphere(positive(g, "radius")?),
        "cylinder" => {
            let (r, l) = (positive(g, "radius")?, positive(g, "length")?);
            if l >= 2.0 * r {
                Convex::Capsule {
                    radius: r,
                    half_length: 0.5 * l - r,
                }
            } else {
                Convex::cuboid([2.0 * r, 2.0 * r, l])
            }
        }
        "capsule" => Convex::Capsule {
            radius: positive(g, "radius")?,
            half_length: 0.5 * positive(g, "length")?,
        },
        _ => return None,
    };
    Some((shape, Pose::IDENTITY))
}
