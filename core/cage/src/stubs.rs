//! Stubs: leaf branches too short to carry a tube of their own. A leaf whose tip sticks out of
//! its junction's ball (radius r_j) by less than `ratio` × its own mean radius ends inside, or
//! just outside, the junction's own tube; its sections crowd the junction's and the inflation
//! cannot separate them (the arm's thumb and a knuckle: 0.5 and 1.3 radii out). Dropping the stub
//! leaves its bump to the junction's tube, which the inflation then pushes out around it.
//! Scale-free: every length is in units of the local radius.
//!
//! The pipeline's merging rung uses the two edits here on the limbs that own the violations of
//! an INVALID cage: [`trim_leaf_branches`] (the leaf section leaves a crowded tip: armadillo's
//! toes) and, when that is not enough, [`drop_leaf_branches`].

use cagelab_skeleton::{branches, edit, Skeleton};

/// `s` without its stubs (leaf branches with (length − r_junction) < `ratio` × their mean radius),
/// repeated until none is left (a junction can become a leaf's end when its last sibling goes);
/// the number of branches dropped. Never drops a branch of a two-leaf skeleton (a capsule's
/// only branch) and needs radii (none: `s` unchanged).
pub fn drop_stubs(s: &Skeleton, ratio: f64) -> (Skeleton, usize) {
    let mut s = s.clone();
    let mut dropped = 0;
    while let Some(r) = s.radii.clone() {
        let val = s.valences();
        let bs = branches::branches(&s);
        let leaves = val.iter().filter(|&&v| v == 1).count();
        if leaves <= 2 {
            break;
        }
        let stub = bs.iter().enumerate().filter_map(|(i, b)| {
            let (a, z) = (b.nodes[0] as usize, *b.nodes.last()? as usize);
            let junc = match (val[a], val[z]) {
                (1, v) if v > 2 => z,
                (v, 1) if v > 2 => a,
                _ => return None,
            };
            let own: Vec<f64> = b.nodes.iter().filter(|&&v| v as usize != junc).map(|&v| r[v as usize]).collect();
            let mean = own.iter().sum::<f64>() / own.len().max(1) as f64;
            let k = (b.length() - r[junc]) / mean.max(1e-300);
            (k < ratio).then_some((k, i))
        });
        let Some((_, i)) = stub.min_by(|a, b| a.0.total_cmp(&b.0)) else { break };
        match edit::delete_branch(&s, i as u32) {
            Ok(t) => s = t,
            Err(_) => break,
        }
        dropped += 1;
    }
    (s, dropped)
}

/// `s` without the leaf branches `drop` (ids into [`branches::branches`]`(s)`; other branches
/// are ignored): each goes with its nodes up to, not including, its junction.
pub fn drop_leaf_branches(s: &Skeleton, drop: &[u32]) -> Skeleton {
    let val = s.valences();
    let bs = branches::branches(s);
    let mut keep = vec![true; s.nodes.len()];
    for &i in drop {
        let Some(b) = bs.get(i as usize) else { continue };
        let (a, z) = (b.nodes[0] as usize, *b.nodes.last().unwrap_or(&b.nodes[0]) as usize);
        if val[a] != 1 && val[z] != 1 {
            continue;
        }
        for (j, &v) in b.nodes.iter().enumerate() {
            let end = j == 0 || j + 1 == b.nodes.len();
            if !end || val[v as usize] == 1 {
                keep[v as usize] = false;
            }
        }
    }
    edit::retain_nodes(s, &keep)
}

/// The skeleton `s` with each leaf branch of `trim` (ids into `branches(s)`) shortened by
/// `frac` (0–1) of its length at its leaf end: the nodes in that stretch go, and when only the
/// junction would be left, the tip moves back instead. Other ids are ignored.
pub fn trim_leaf_branches(s: &Skeleton, trim: &[u32], frac: f64) -> Skeleton {
    let val = s.valences();
    let bs = branches::branches(s);
    let mut keep = vec![true; s.nodes.len()];
    let mut moved = s.clone();
    for &i in trim {
        let Some(b) = bs.get(i as usize) else { continue };
        let k = b.nodes.len();
        let (nodes, cum): (Vec<u32>, Vec<f64>) = match (val[b.nodes[0] as usize], val[b.nodes[k - 1] as usize]) {
            (_, 1) => (b.nodes.clone(), b.cum.clone()),
            (1, _) => (b.nodes.iter().rev().copied().collect(), b.cum.iter().rev().map(|c| b.length() - c).collect()),
            _ => continue,
        };
        let cut = (1.0 - frac.clamp(0.0, 1.0)) * b.length();
        let last = (1..k).take_while(|&j| cum[j] <= cut).last();
        match last {
            Some(j) => nodes[j + 1..].iter().for_each(|&v| keep[v as usize] = false),
            None => {
                // Junction and tip only: the tip slides back along the first edge.
                let (a, z) = (nodes[0] as usize, nodes[1] as usize);
                let t = cut / cum[1].max(1e-300);
                moved.nodes[z] = s.nodes[a].lerp(s.nodes[z], t.max(0.05));
                nodes[2..].iter().for_each(|&v| keep[v as usize] = false);
            }
        }
    }
    edit::retain_nodes(&moved, &keep)
}

#[cfg(test)]
mod tests {
    use super::*;
    use cagelab_mesh::DVec3;

    /// A trunk along x (radius 1) with side leaves at x = 4 (tip 1 + `a` out, radius 0.5) and at
    /// x = 8 (tip 1 + `b` out, radius 0.5).
    fn comb(a: f64, b: f64) -> Skeleton {
        let mut nodes: Vec<DVec3> = (0..=12).map(|i| DVec3::new(i as f64, 0.0, 0.0)).collect();
        let mut edges: Vec<[u32; 2]> = (0..12).map(|i| [i, i + 1]).collect();
        let mut radii = vec![1.0; 13];
        for (x, out) in [(4u32, a), (8u32, b)] {
            let tip = nodes.len() as u32;
            nodes.push(DVec3::new(x as f64, 1.0 + out, 0.0));
            radii.push(0.5);
            edges.push([x, tip]);
        }
        Skeleton { nodes, edges, radii: Some(radii) }
    }

    #[test]
    fn drops_only_the_leaf_that_barely_sticks_out() {
        // Leaf 1: 1.25 − 1 = 0.25 out of the junction ball = 0.5 own radii; leaf 2: 3.5 radii.
        let s = comb(0.25, 1.75);
        let (t, n) = drop_stubs(&s, 1.5);
        assert_eq!(n, 1);
        assert_eq!(t.nodes.len(), s.nodes.len() - 1);
        assert!(t.nodes.iter().all(|p| p.y != 1.25), "the stub's tip is gone");
        assert!(t.nodes.iter().any(|p| p.y == 2.75), "the long leaf stays");
        assert_eq!(t.valences().iter().filter(|&&v| v == 1).count(), 3);
        t.validate().unwrap();
    }

    #[test]
    fn keeps_long_leaves_two_leaf_skeletons_and_skeletons_without_radii() {
        let s = comb(1.0, 2.0);
        assert_eq!(drop_stubs(&s, 1.5).1, 0, "both leaves stick out ≥ 2 radii");
        let capsule = Skeleton { nodes: vec![DVec3::ZERO, DVec3::X * 0.1], edges: vec![[0, 1]], radii: Some(vec![1.0, 1.0]) };
        assert_eq!(drop_stubs(&capsule, 1.5).1, 0);
        let bare = Skeleton { radii: None, ..comb(0.1, 0.1) };
        assert_eq!(drop_stubs(&bare, 1.5).1, 0);
    }

    #[test]
    fn trim_shortens_a_leaf_branch_at_its_tip_only() {
        // A spine 0..12 on x, a 3-edge leg at x = 4 (y = 1, 2, 3) and a one-edge leaf at x = 8 (y = 2).
        let mut nodes: Vec<DVec3> = (0..=12).map(|i| DVec3::new(i as f64, 0.0, 0.0)).collect();
        let mut edges: Vec<[u32; 2]> = (0..12).map(|i| [i, i + 1]).collect();
        nodes.extend([DVec3::new(4.0, 1.0, 0.0), DVec3::new(4.0, 2.0, 0.0), DVec3::new(4.0, 3.0, 0.0), DVec3::new(8.0, 2.0, 0.0)]);
        edges.extend([[4, 13], [13, 14], [14, 15], [8, 16]]);
        let s = Skeleton { radii: Some(vec![0.5; nodes.len()]), nodes, edges };
        s.validate().unwrap();
        let bs = branches::branches(&s);
        let val = s.valences();
        let with = |v: u32| (0..bs.len() as u32).find(|&i| bs[i as usize].nodes.contains(&v)).unwrap();
        let (leg, short) = (with(15), with(16));
        let t = trim_leaf_branches(&s, &[leg, short], 0.3);
        t.validate().unwrap();
        // The leg (length 3) loses its last 0.9: the node at y = 3 goes, y = 2 stays.
        assert!(!t.nodes.contains(&DVec3::new(4.0, 3.0, 0.0)));
        assert!(t.nodes.contains(&DVec3::new(4.0, 2.0, 0.0)));
        // The one-edge leaf (length 2) keeps its nodes; its tip moves back to 70 % of the way.
        assert!(t.nodes.iter().any(|p| (*p - DVec3::new(8.0, 1.4, 0.0)).length() < 1e-12));
        assert_eq!(t.valences().iter().filter(|&&v| v == 1).count(), val.iter().filter(|&&v| v == 1).count());
        // A branch between two junctions is nobody's leaf: nothing changes.
        let inner: Vec<u32> = (0..bs.len() as u32)
            .filter(|&i| {
                let b = &bs[i as usize];
                val[b.nodes[0] as usize] > 2 && val[*b.nodes.last().unwrap() as usize] > 2
            })
            .collect();
        assert_eq!(inner.len(), 1);
        assert_eq!(trim_leaf_branches(&s, &inner, 0.3).nodes, s.nodes);
    }

    #[test]
    fn drop_leaf_branches_takes_only_leaf_branches_and_keeps_junctions() {
        let s = comb(1.0, 2.0);
        let bs = branches::branches(&s);
        let leafy: Vec<u32> = (0..bs.len() as u32)
            .filter(|&i| {
                let b = &bs[i as usize];
                b.nodes.iter().any(|&v| s.nodes[v as usize].y == 3.0)
            })
            .collect();
        assert_eq!(leafy.len(), 1);
        let t = drop_leaf_branches(&s, &leafy);
        assert_eq!(t.nodes.len(), s.nodes.len() - 1, "the tip goes, its junction stays");
        assert!(t.nodes.iter().any(|p| *p == DVec3::new(8.0, 0.0, 0.0)));
        t.validate().unwrap();
        // A branch between two junctions is not a leaf branch: nothing happens.
        let inner: Vec<u32> = (0..bs.len() as u32)
            .filter(|&i| {
                let b = &bs[i as usize];
                let v = s.valences();
                v[b.nodes[0] as usize] > 2 && v[*b.nodes.last().unwrap() as usize] > 2
            })
            .collect();
        assert_eq!(inner.len(), 1);
        assert_eq!(drop_leaf_branches(&s, &inner).nodes.len(), s.nodes.len());
    }

    #[test]
    fn the_scale_does_not_matter() {
        let mut s = comb(0.25, 1.75);
        for p in &mut s.nodes {
            *p *= 1e-3;
        }
        for r in s.radii.as_mut().unwrap() {
            *r *= 1e-3;
        }
        assert_eq!(drop_stubs(&s, 1.5).1, 1);
    }
}
