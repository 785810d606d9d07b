//! Bending nodes follow skeleton edits. A bending node is stored as (branch id, t), but branch
//! ids and arc lengths change when the skeleton is edited, so each node is re-anchored on the
//! skeleton edge it sat on: (edge end nodes a, b, fraction u along a→b). After the edit the same
//! edge (through the node-id map) gives the new branch and t, so a node on a moved node's branch
//! moves with it. A node whose edge is gone is dropped when its branch was deleted, otherwise
//! re-projected to the nearest branch point if that is within `tol` (an inserted node splits an
//! edge; a dissolved node joins two).

use crate::bending::BendingNode;
use crate::branches::{nearest_on_any, Branch};
use crate::Skeleton;
use std::collections::HashMap;

/// Old → new node ids for an edit that removes nodes but keeps the survivors in order with the
/// same positions (what [`crate::edit::delete_node`] / [`crate::edit::delete_branch`] do).
/// Returns #N_old entries, None = removed.
pub fn node_map_by_order(old: &Skeleton, new: &Skeleton) -> Vec<Option<u32>> {
    let mut j = 0usize;
    old.nodes
        .iter()
        .map(|p| {
            if j < new.nodes.len() && new.nodes[j] == *p {
                j += 1;
                Some(j as u32 - 1)
            } else {
                None
            }
        })
        .collect()
}

/// Re-address `nodes` (bending nodes on the old skeleton's branches `old_bs`) on `new` (branches `new_bs`).
///
/// * `map`: #N_old new node ids (None = removed); identity for moves and inserts.
/// * `deleted_branch`: an old branch id whose bending nodes go with it.
/// * `tol`: largest distance (world units) of a re-projection.
///
/// Output keeps the input order (dropped nodes left out), each with its new branch, t and position.
pub fn rebind(
    old_bs: &[Branch],
    nodes: &[BendingNode],
    new: &Skeleton,
    new_bs: &[Branch],
    map: &[Option<u32>],
    deleted_branch: Option<u32>,
    tol: f64,
) -> Vec<BendingNode> {
    // (a, b) consecutive on a new branch → (branch, segment, a comes first)
    let mut seg: HashMap<(u32, u32), (u32, usize, bool)> = HashMap::new();
    for (bi, b) in new_bs.iter().enumerate() {
        for k in 0..b.nodes.len().saturating_sub(1) {
            let (a, c) = (b.nodes[k], b.nodes[k + 1]);
            seg.entry((a, c)).or_insert((bi as u32, k, true));
            seg.entry((c, a)).or_insert((bi as u32, k, false));
        }
    }
    let mut out = Vec::with_capacity(nodes.len());
    for n in nodes {
        let anchored = old_bs.get(n.branch as usize).filter(|b| b.nodes.len() >= 2).and_then(|b| {
            let (k, u) = b.locate(n.t);
            let (a, c) = (map.get(b.nodes[k] as usize).copied().flatten()?, map.get(b.nodes[k + 1] as usize).copied().flatten()?);
            let &(nb, nk, fwd) = seg.get(&(a, c))?;
            let u = if fwd { u } else { 1.0 - u };
            let t = crate::pick::arc_fraction(&new_bs[nb as usize], nk, u);
            Some(BendingNode { branch: nb, t, position: new_bs[nb as usize].point_at(new, t) })
        });
        if let Some(m) = anchored {
            out.push(m);
            continue;
        }
        if deleted_branch == Some(n.branch) {
            continue;
        }
        if let Some((b, p)) = nearest_on_any(new, new_bs, n.position) {
            if p.distance <= tol {
                out.push(BendingNode { branch: b, t: p.t, position: p.position });
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bending;
    use crate::branches::branches;
    use crate::edit;
    use glam::DVec3;

    /// A "T": 0 centre, arms 0-1-2 (−x), 0-3-4 (+x), 0-5-6 (+y); unit spacing.
    fn tee() -> Skeleton {
        let p = |x: f64, y: f64| DVec3::new(x, y, 0.0);
        Skeleton::new(
            vec![p(0.0, 0.0), p(-1.0, 0.0), p(-2.0, 0.0), p(1.0, 0.0), p(2.0, 0.0), p(0.0, 1.0), p(0.0, 2.0)],
            vec![[0, 1], [1, 2], [0, 3], [3, 4], [0, 5], [5, 6]],
        )
    }

    fn branch_with(bs: &[Branch], node: u32) -> u32 {
        bs.iter().position(|b| b.nodes.contains(&node)).unwrap() as u32
    }

    #[test]
    fn a_move_carries_the_bending_node_along_its_edge() {
        let s = tee();
        let bs = branches(&s);
        let b = branch_with(&bs, 4);
        let n = bending::nearest_on_branch(&s, &bs, DVec3::new(1.5, 0.0, 0.0)).unwrap();
        assert_eq!(n.branch, b);
        let moved = edit::move_node(&s, 4, DVec3::new(1.0, 1.0, 0.0), None).unwrap();
        let mbs = branches(&moved);
        let map: Vec<_> = (0..s.nodes.len() as u32).map(Some).collect();
        let r = rebind(&bs, &[n], &moved, &mbs, &map, None, 0.0);
        assert_eq!(r.len(), 1);
        // still half way along edge 3→4, now from (1,0) to (1,1)
        assert!((r[0].position - DVec3::new(1.0, 0.5, 0.0)).length() < 1e-12, "{:?}", r[0].position);
        assert!((mbs[r[0].branch as usize].point_at(&moved, r[0].t) - r[0].position).length() < 1e-12);
    }

    #[test]
    fn deleting_a_branch_drops_its_nodes_and_readdresses_the_others() {
        let s = tee();
        let bs = branches(&s);
        let on_x = bending::nearest_on_branch(&s, &bs, DVec3::new(1.5, 0.0, 0.0)).unwrap();
        let on_y = bending::nearest_on_branch(&s, &bs, DVec3::new(0.0, 1.5, 0.0)).unwrap();
        let by = branch_with(&bs, 6);
        let out = edit::delete_branch(&s, by).unwrap();
        let obs = branches(&out);
        let map = node_map_by_order(&s, &out);
        assert_eq!(map, vec![Some(0), Some(1), Some(2), Some(3), Some(4), None, None]);
        let r = rebind(&bs, &[on_x, on_y], &out, &obs, &map, Some(by), 1.0);
        assert_eq!(r.len(), 1, "the +y arm's node is gone");
        // the centre now has valence 2: −x and +x arms are one branch of length 4
        assert_eq!(obs.len(), 1);
        assert!((r[0].position - DVec3::new(1.5, 0.0, 0.0)).length() < 1e-12);
        assert!((obs[0].point_at(&out, r[0].t) - r[0].position).length() < 1e-12);
    }

    #[test]
    fn an_inserted_node_keeps_a_bending_node_on_the_split_edge_in_place() {
        let s = tee();
        let bs = branches(&s);
        let n = bending::nearest_on_branch(&s, &bs, DVec3::new(1.25, 0.0, 0.0)).unwrap();
        let e = s.edges.iter().position(|e| *e == [3, 4]).unwrap() as u32;
        let (out, id) = edit::insert_on_edge(&s, e, 0.5).unwrap();
        assert_eq!(id, 7);
        let obs = branches(&out);
        let map: Vec<_> = (0..s.nodes.len() as u32).map(Some).collect();
        let r = rebind(&bs, &[n], &out, &obs, &map, None, 1e-9);
        assert_eq!(r.len(), 1);
        assert!((r[0].position - DVec3::new(1.25, 0.0, 0.0)).length() < 1e-12);
    }

    #[test]
    fn a_node_far_from_every_branch_is_dropped() {
        let s = tee();
        let bs = branches(&s);
        let stray = BendingNode { branch: 99, t: 0.5, position: DVec3::new(0.0, 0.0, 5.0) };
        let map: Vec<_> = (0..s.nodes.len() as u32).map(Some).collect();
        assert!(rebind(&bs, &[stray], &s, &bs, &map, None, 1.0).is_empty());
        assert_eq!(rebind(&bs, &[stray], &s, &bs, &map, None, 10.0).len(), 1);
    }
}
