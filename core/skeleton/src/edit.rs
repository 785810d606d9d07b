//! Skeleton edits for the UI (issue 6 "Editing"): move, delete a node or a branch, insert a node
//! on an edge, and the inside check that flags nodes dragged outside. Each edit returns a new
//! skeleton (undo/redo = keep the previous value). Branch ids change when the topology changes:
//! recompute [`crate::branches::branches`] and re-pick bending nodes by position
//! ([`crate::bending::nearest_on_branch`]).

use crate::{Skeleton, SkeletonError};
use cagelab_mesh::query::MeshQuery;
use glam::DVec3;

fn check_node(s: &Skeleton, i: u32) -> Result<(), SkeletonError> {
    if i as usize >= s.nodes.len() {
        return Err(SkeletonError::Invalid(format!("node {} does not exist (there are {})", i + 1, s.nodes.len())));
    }
    Ok(())
}

/// Keep only nodes with `keep[i]` (#N flags); edges touching a removed node are dropped.
pub fn retain_nodes(s: &Skeleton, keep: &[bool]) -> Skeleton {
    let mut map = vec![u32::MAX; s.nodes.len()];
    let mut out = Skeleton { nodes: Vec::new(), edges: Vec::new(), radii: s.radii.as_ref().map(|_| Vec::new()) };
    for i in 0..s.nodes.len() {
        if keep[i] {
            map[i] = out.nodes.len() as u32;
            out.nodes.push(s.nodes[i]);
            if let (Some(o), Some(r)) = (out.radii.as_mut(), s.radii.as_ref()) {
                o.push(r[i]);
            }
        }
    }
    for e in &s.edges {
        let (a, b) = (map[e[0] as usize], map[e[1] as usize]);
        if a != u32::MAX && b != u32::MAX {
            out.edges.push([a, b]);
        }
    }
    out
}

/// Move node `i` to `p`. The radius, if any, is recomputed when `q` is given.
pub fn move_node(s: &Skeleton, i: u32, p: DVec3, q: Option<&MeshQuery>) -> Result<Skeleton, SkeletonError> {
    check_node(s, i)?;
    if !p.is_finite() {
        return Err(SkeletonError::NonFinite { node: i as usize });
    }
    let mut out = s.clone();
    out.nodes[i as usize] = p;
    if let (Some(r), Some(q)) = (out.radii.as_mut(), q) {
        r[i as usize] = q.distance(p);
    }
    Ok(out)
}

/// Delete node `i`. A valence-2 node is dissolved (its two neighbours get joined, so the branch
/// stays connected); any other node is removed with its edges.
pub fn delete_node(s: &Skeleton, i: u32) -> Result<Skeleton, SkeletonError> {
    check_node(s, i)?;
    let adj = s.adjacency();
    let nb = &adj[i as usize];
    let mut t = s.clone();
    if nb.len() == 2 && nb[0] != nb[1] {
        t.edges.push([nb[0], nb[1]]);
    }
    let mut keep = vec![true; s.nodes.len()];
    keep[i as usize] = false;
    Ok(retain_nodes(&t, &keep))
}

/// Delete branch `b` (index into [`crate::branches::branches`]): its interior nodes and edges go;
/// its end nodes stay unless they are leaves of this branch.
pub fn delete_branch(s: &Skeleton, b: u32) -> Result<Skeleton, SkeletonError> {
    let bs = crate::branches::branches(s);
    let br = bs
        .get(b as usize)
        .ok_or_else(|| SkeletonError::Invalid(format!("branch {b} does not exist (there are {})", bs.len())))?;
    let val = s.valences();
    let mut keep = vec![true; s.nodes.len()];
    let k = br.nodes.len();
    for (j, &v) in br.nodes.iter().enumerate() {
        let end = j == 0 || j == k - 1;
        if !end || val[v as usize] == 1 {
            keep[v as usize] = false;
        }
    }
    // remove the branch's edges between kept end nodes too (a single-edge branch)
    let mut t = s.clone();
    if k == 2 {
        let (a, z) = (br.nodes[0], br.nodes[1]);
        if let Some(pos) = t.edges.iter().position(|e| (e[0] == a && e[1] == z) || (e[0] == z && e[1] == a)) {
            t.edges.remove(pos);
        }
    }
    Ok(retain_nodes(&t, &keep))
}

/// Insert a node on edge `e` at fraction `u` ∈ (0, 1) from its first node; returns the new
/// skeleton and the new node's id (#N, appended). Radius interpolated if present.
pub fn insert_on_edge(s: &Skeleton, e: u32, u: f64) -> Result<(Skeleton, u32), SkeletonError> {
    let [a, b] = *s
        .edges
        .get(e as usize)
        .ok_or_else(|| SkeletonError::Invalid(format!("edge {} does not exist (there are {})", e + 1, s.edges.len())))?;
    if !(u > 0.0 && u < 1.0) {
        return Err(SkeletonError::Invalid("the insertion point must be strictly inside the edge".into()));
    }
    let mut out = s.clone();
    let id = out.nodes.len() as u32;
    out.nodes.push(s.nodes[a as usize].lerp(s.nodes[b as usize], u));
    if let Some(r) = out.radii.as_mut() {
        let (ra, rb) = (r[a as usize], r[b as usize]);
        r.push(ra + (rb - ra) * u);
    }
    out.edges[e as usize] = [a, id];
    out.edges.push([id, b]);
    Ok((out, id))
}

/// Nodes outside the mesh (winding number ≤ 0.5) — the UI flags them.
pub fn outside_nodes(s: &Skeleton, q: &MeshQuery) -> Vec<u32> {
    (0..s.nodes.len() as u32).filter(|&i| !q.is_inside(s.nodes[i as usize])).collect()
}
