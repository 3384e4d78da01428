//! The link tree of a URDF: each link's parent joint, the one root, and the depth-first order of
//! the joints, with the structural checks (unknown links, two parents, cycles, several roots).

use super::Reader;
use crate::error::{Error, Result};

/// Parents and children of the links, by index into the urdf-rs link and joint lists.
pub(super) struct LinkTree {
    /// The joint whose child each link is; `None` for the root.
    pub(super) parent_joint: Vec<Option<usize>>,
    /// The joints whose parent each link is, in file order.
    pub(super) children: Vec<Vec<usize>>,
    pub(super) root: usize,
}

/// Builds the link tree and checks that it is one tree.
pub(super) fn link_tree(r: &Reader) -> Result<LinkTree> {
    let n = r.robot.links.len();
    let mut tree = LinkTree {
        parent_joint: vec![None; n],
        children: vec![Vec::new(); n],
        root: 0,
    };
    for (ji, j) in r.robot.joints.iter().enumerate() {
        let place = r.src.joint_place(&j.name);
        let link = |name: &str, what: &str| {
            r.link_index
                .get(name)
                .copied()
                .ok_or_else(|| Error::input(r.file, &place, format!("{what} link '{name}' does not exist")))
        };
        let parent = link(&j.parent.link, "parent")?;
        let child = link(&j.child.link, "child")?;
        if parent == child {
            return Err(Error::input(
                r.file,
                &place,
                format!("joins link '{}' to itself", j.parent.link),
            ));
        }
        if let Some(other) = tree.parent_joint[child] {
            let o = &r.robot.joints[other];
            return Err(Error::input(
                r.file,
                r.src.link_place(&j.child.link),
                format!(
                    "has two parents: joint '{}' (from '{}') and joint '{}' (from '{}')",
                    o.name, o.parent.link, j.name, j.parent.link
                ),
            ));
        }
        tree.parent_joint[child] = Some(ji);
        tree.children[parent].push(ji);
    }
    tree.root = find_root(r, &tree)?;
    Ok(tree)
}

/// The one link without a parent joint.
fn find_root(r: &Reader, tree: &LinkTree) -> Result<usize> {
    let links = &r.robot.links;
    let roots: Vec<usize> = (0..links.len()).filter(|&l| tree.parent_joint[l].is_none()).collect();
    match roots.len() {
        0 => {
            let (l, path) = cycle_from(r, tree, 0);
            Err(Error::input(
                r.file,
                r.src.link_place(&links[l].name),
                format!(
                    "the joints form a cycle ({path}): every link has a parent, so there is no root link; URDF describes trees only"
                ),
            ))
        }
        1 => Ok(roots[0]),
        _ => {
            let names: Vec<String> = roots.iter().take(5).map(|&l| format!("'{}'", links[l].name)).collect();
            Err(Error::input(
                r.file,
                "<robot>",
                format!(
                    "several root links ({} links have no parent joint: {}{}); a URDF tree has one root",
                    roots.len(),
                    names.join(", "),
                    if roots.len() > 5 { ", ..." } else { "" }
                ),
            ))
        }
    }
}

/// Following parent joints up from a link that never reaches a root ends in a cycle; this names
/// the cycle's first link and the loop, parent to child.
fn cycle_from(r: &Reader, tree: &LinkTree, start: usize) -> (usize, String) {
    let parent_link = |l: usize| tree.parent_joint[l].map(|j| r.link_index[r.robot.joints[j].parent.link.as_str()]);
    let mut seen = vec![false; r.robot.links.len()];
    let mut l = start;
    while !seen[l] {
        seen[l] = true;
        l = parent_link(l).unwrap_or(l);
    }
    let mut path = vec![r.robot.links[l].name.as_str()];
    let mut k = l;
    loop {
        k = parent_link(k).expect("a link on a cycle has a parent joint");
        path.push(r.robot.links[k].name.as_str());
        if k == l {
            break;
        }
    }
    path.reverse();
    (l, path.join(" -> "))
}

/// The joints in depth-first order from the root, parents first; a link not reached lies on a
/// cycle.
pub(super) fn depth_first(r: &Reader, tree: &LinkTree) -> Result<Vec<usize>> {
    let mut order: Vec<usize> = Vec::with_capacity(r.robot.joints.len());
    let mut stack: Vec<usize> = tree.children[tree.root].iter().rev().copied().collect();
    let mut reached = vec![false; r.robot.links.len()];
    reached[tree.root] = true;
    while let Some(ji) = stack.pop() {
        let child = r.link_index[r.robot.joints[ji].child.link.as_str()];
        reached[child] = true;
        order.push(ji);
        stack.extend(tree.children[child].iter().rev());
    }
    if let Some(l) = reached.iter().position(|r| !r) {
        let (l, path) = cycle_from(r, tree, l);
        return Err(Error::input(
            r.file,
            r.src.link_place(&r.robot.links[l].name),
            format!(
                "lies on a cycle of joints ({path}) that does not reach the root link '{}'; URDF describes trees only",
                r.robot.links[tree.root].name
            ),
        ));
    }
    Ok(order)
}
