//! Tree checks for rigs: a rig (TGF, glTF skin) must be a tree so every joint has one parent.
//! Curve skeletons may have cycles (genus > 0 shapes); use these only where a tree is required.

use crate::{Skeleton, SkeletonError};

/// Checks the skeleton is one tree: connected and acyclic (#E = #N − 1).
pub fn check_tree(s: &Skeleton) -> Result<(), SkeletonError> {
    parents(s, 0).map(|_| ())
}

/// Orient the tree from `root`: returns #N parents (`None` for the root).
///
/// Errors: a cycle (naming an edge that closes it), a disconnected node, a bad root.
pub fn parents(s: &Skeleton, root: u32) -> Result<Vec<Option<u32>>, SkeletonError> {
    s.validate()?;
    let n = s.nodes.len();
    if root as usize >= n {
        return Err(SkeletonError::Invalid(format!("root {} is not a node (there are {n})", root + 1)));
    }
    let adj = s.adjacency();
    let mut parent: Vec<Option<u32>> = vec![None; n];
    let mut seen = vec![false; n];
    seen[root as usize] = true;
    let mut stack = vec![root];
    while let Some(v) = stack.pop() {
        let mut parent_edge_used = false;
        for &w in &adj[v as usize] {
            if Some(w) == parent[v as usize] && !parent_edge_used {
                parent_edge_used = true; // the edge we came in by (a second copy is a cycle)
                continue;
            }
            if seen[w as usize] {
                return Err(SkeletonError::Invalid(format!(
                    "the skeleton must be a tree but the bone between joints {} and {} closes a cycle",
                    v + 1,
                    w + 1
                )));
            }
            seen[w as usize] = true;
            parent[w as usize] = Some(v);
            stack.push(w);
        }
    }
    if let Some(i) = seen.iter().position(|&b| !b) {
        return Err(SkeletonError::Invalid(format!(
            "the skeleton must be one tree but joint {} is not connected to joint {}",
            i + 1,
            root + 1
        )));
    }
    Ok(parent)
}
