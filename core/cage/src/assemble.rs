//! Assembly (thesis §4.1.3, last step): tubes, leaf caps and branch joints welded into one
//! closed, consistently oriented polygon mesh. Section s's vertex k is cage vertex s·n + k; kept
//! Steiner vertices follow. Cycles of the skeleton become handles, so the cage's genus is the
//! skeleton's number of independent cycles — checked here, with closedness, orientation and
//! manifoldness, before anything is returned.

use crate::branch_joint::{joint, Steiner};
use crate::control_nodes::{BranchNodes, End};
use crate::pca::pca;
use crate::predicates::orient3d;
use crate::section::Section;
use crate::tube::tube;
use crate::CageError;
use cagelab_coords::Cage;
use cagelab_mesh::topology;
use glam::{DVec2, DVec3};

/// The assembled cage and what the joints did.
#[derive(Clone, Debug, PartialEq)]
pub struct Assembled {
    pub cage: Cage,
    /// Section of each cage vertex (#C); `u32::MAX` for a kept Steiner vertex.
    pub vertex_section: Vec<u32>,
    pub steiner_added: usize,
    pub steiner_removed: usize,
    pub genus: i64,
    pub components: usize,
}

/// Assemble the cage.
///
/// * `sections`: #S sections of n vertices each (index = control node index);
/// * `per`: control nodes per branch (from [`crate::control_nodes::control_nodes`]);
/// * `cycles`: independent cycles of the skeleton (the expected genus);
/// * `flatness`: quad / cap planarity tolerance (0 = triangles only).
/// * `joint_pos`: position of each skeleton node (#N), a fallback centre for its joint;
/// * `progress(stage, fraction)`: "tubes" (0.8), "branch joints" (0.85), "assemble" (0.95).
pub fn assemble(
    sections: &[Section],
    per: &[BranchNodes],
    joint_pos: &[DVec3],
    cycles: i64,
    flatness: f64,
    progress: &mut dyn FnMut(&str, f64),
) -> Result<Assembled, CageError> {
    progress("tubes", 0.8);
    let n = sections.first().map_or(0, |s| s.points.len());
    let mut pos: Vec<DVec3> = sections.iter().flat_map(|s| s.points.iter().copied()).collect();
    let ids = |s: u32| -> Vec<u32> { (0..n as u32).map(|k| s * n as u32 + k).collect() };
    let rev = |mut v: Vec<u32>| {
        v.reverse();
        v
    };
    let mut polys: Vec<Vec<u32>> = Vec::new();
    for bn in per {
        for w in bn.nodes.windows(2) {
            polys.extend(tube(&ids(w[0]), &ids(w[1]), &pos, flatness));
        }
        if matches!(bn.start, End::Loop) && bn.nodes.len() >= 2 {
            polys.extend(tube(&ids(*bn.nodes.last().unwrap()), &ids(bn.nodes[0]), &pos, flatness));
        }
        if let (End::Leaf(_), Some(&s)) = (bn.start, bn.nodes.first()) {
            polys.extend(cap(rev(ids(s)), &pos, -sections[s as usize].axis, flatness));
        }
        if let (End::Leaf(_), Some(&s)) = (bn.end, bn.nodes.last()) {
            polys.extend(cap(ids(s), &pos, sections[s as usize].axis, flatness));
        }
    }
    progress("branch joints", 0.85);
    // Joints, in node order.
    let mut joints: Vec<(u32, Vec<Vec<u32>>)> = Vec::new();
    for bn in per {
        for (end, first) in [(bn.start, true), (bn.end, false)] {
            let End::Joint(v) = end else { continue };
            let Some(&s) = (if first { bn.nodes.first() } else { bn.nodes.last() }) else { continue };
            // ccw about the direction leaving the joint: +axis at a branch start, −axis at its end
            let lp = if first { ids(s) } else { rev(ids(s)) };
            match joints.iter_mut().find(|j| j.0 == v) {
                Some(j) => j.1.push(lp),
                None => joints.push((v, vec![lp])),
            }
        }
    }
    joints.sort_by_key(|j| j.0);
    // A section in two joints (the only section of a branch between two branching nodes), or in
    // a joint and a leaf cap (the only section of a leaf branch): the other side may triangulate
    // it with the chord the joint would use (dinopet and cow with the refined skeleton: a cap
    // diagonal the joint also made, an edge with four faces).
    let mut uses: std::collections::HashMap<u32, usize> = std::collections::HashMap::new();
    for (_, loops) in &joints {
        for l in loops {
            *uses.entry(l[0] / n as u32).or_default() += 1;
        }
    }
    for bn in per {
        for (end, s) in [(bn.start, bn.nodes.first()), (bn.end, bn.nodes.last())] {
            if let (End::Leaf(_), Some(&s)) = (end, s) {
                *uses.entry(s).or_default() += 1;
            }
        }
    }
    let (mut added, mut removed) = (0, 0);
    let mut kept: Vec<Steiner> = Vec::new();
    for (v, loops) in &joints {
        // fallback centres: the branching node, then the mean of the section centres
        let centres = [
            joint_pos[*v as usize],
            loops.iter().map(|l| sections[(l[0] as usize) / n].center).sum::<DVec3>() / loops.len() as f64,
        ];
        let shared: Vec<bool> = loops.iter().map(|l| uses[&(l[0] / n as u32)] > 1).collect();
        let j = joint(loops, &mut pos, &centres, &shared)
            .map_err(|reason| CageError::Joint { joint: format!("branching node {}", v + 1), reason })?;
        added += j.steiner_added;
        removed += j.steiner_removed;
        for st in &j.steiner_kept {
            // the other faces on that section edge get the vertex too (no T-junction)
            for p in polys.iter_mut() {
                split_edge(p, st.u, st.v, st.m);
            }
        }
        kept.extend(j.steiner_kept.iter().copied());
        polys.extend(j.faces.iter().map(|f| f.to_vec()));
    }
    progress("assemble", 0.95);
    // Drop collapsed Steiner positions, keep the kept ones after the section vertices.
    let base = sections.len() * n;
    let mut remap: Vec<u32> = (0..pos.len() as u32).collect();
    let mut out_pos: Vec<DVec3> = pos[..base].to_vec();
    let mut vertex_section: Vec<u32> = (0..base).map(|i| (i / n.max(1)) as u32).collect();
    for st in &kept {
        remap[st.m as usize] = out_pos.len() as u32;
        out_pos.push(pos[st.m as usize]);
        vertex_section.push(u32::MAX);
    }
    for p in polys.iter_mut() {
        for x in p.iter_mut() {
            *x = remap[*x as usize];
        }
    }
    let cage = Cage::new(out_pos, polys).map_err(|e| CageError::Topology(e.to_string()))?;
    let t = topology::analyze(&cage.trimesh());
    let mut bad = Vec::new();
    if t.boundary_edges > 0 {
        bad.push(format!("{} boundary edges", t.boundary_edges));
    }
    if t.nonmanifold_edges > 0 || t.nonmanifold_vertices > 0 {
        bad.push(format!(
            "{} non-manifold edges, {} non-manifold vertices",
            t.nonmanifold_edges, t.nonmanifold_vertices
        ));
    }
    if t.misoriented_edges > 0 {
        bad.push(format!("{} edges with inconsistent orientation", t.misoriented_edges));
    }
    if t.unreferenced_vertices > 0 {
        bad.push(format!("{} vertices in no face", t.unreferenced_vertices));
    }
    let genus = t.genus.unwrap_or(-1);
    if bad.is_empty() && genus != cycles {
        bad.push(format!("genus {genus} but the skeleton has {cycles} independent cycles"));
    }
    if !bad.is_empty() {
        return Err(CageError::Topology(bad.join("; ")));
    }
    Ok(Assembled {
        cage,
        vertex_section,
        steiner_added: added,
        steiner_removed: removed,
        genus,
        components: t.components,
    })
}

/// Insert `m` between consecutive `u`, `v` (either order) of polygon `p`.
fn split_edge(p: &mut Vec<u32>, u: u32, v: u32, m: u32) {
    let k = p.len();
    for i in 0..k {
        let (a, b) = (p[i], p[(i + 1) % k]);
        if (a == u && b == v) || (a == v && b == u) {
            p.insert(i + 1, m);
            return;
        }
    }
}

/// Leaf cap: the section polygon `ids` (counter-clockwise about `outward`) as one face when it is
/// planar within `flatness` × its size, else ear-clipped in its PCA plane.
fn cap(ids: Vec<u32>, pos: &[DVec3], outward: DVec3, flatness: f64) -> Vec<Vec<u32>> {
    let pts: Vec<DVec3> = ids.iter().map(|&i| pos[i as usize]).collect();
    let (c, lam, e) = pca(&pts);
    let size = lam[0].max(0.0).sqrt() + lam[1].max(0.0).sqrt();
    let off = pts.iter().map(|p| (*p - c).dot(e[2]).abs()).fold(0.0, f64::max);
    if ids.len() == 3 || (flatness > 0.0 && off <= flatness * size) {
        return vec![ids];
    }
    let nrm = if e[2].dot(outward) >= 0.0 { e[2] } else { -e[2] };
    let (u, v) = (e[0], nrm.cross(e[0]));
    let xy: Vec<DVec2> = pts.iter().map(|p| DVec2::new((*p - c).dot(u), (*p - c).dot(v))).collect();
    ear_clip(&ids, &xy)
}

/// Ear clipping of a counter-clockwise polygon (`xy` its 2D points); a fan if no ear is found.
fn ear_clip(ids: &[u32], xy: &[DVec2]) -> Vec<Vec<u32>> {
    let o2 = |a: DVec2, b: DVec2, c: DVec2| {
        orient3d(
            DVec3::new(a.x, a.y, 0.0),
            DVec3::new(b.x, b.y, 0.0),
            DVec3::new(c.x, c.y, 0.0),
            DVec3::new(0.0, 0.0, 1.0),
        )
    };
    let mut idx: Vec<usize> = (0..ids.len()).collect();
    let mut out = Vec::new();
    while idx.len() > 3 {
        let m = idx.len();
        let ear = (0..m).find(|&i| {
            let (a, b, c) = (xy[idx[(i + m - 1) % m]], xy[idx[i]], xy[idx[(i + 1) % m]]);
            // counter-clockwise corner: d = (0,0,1) lies below the plane when (a, b, c) turns left
            o2(a, b, c) < 0.0
                && idx.iter().all(|&j| {
                    let p = xy[j];
                    [idx[(i + m - 1) % m], idx[i], idx[(i + 1) % m]].contains(&j)
                        || o2(a, b, p) > 0.0
                        || o2(b, c, p) > 0.0
                        || o2(c, a, p) > 0.0
                })
        });
        let Some(i) = ear else {
            // no ear (rounding on a degenerate polygon): fan the rest
            for k in 1..idx.len() - 1 {
                out.push(vec![ids[idx[0]], ids[idx[k]], ids[idx[k + 1]]]);
            }
            return out;
        };
        out.push(vec![ids[idx[(i + m - 1) % m]], ids[idx[i]], ids[idx[(i + 1) % m]]]);
        idx.remove(i);
    }
    out.push(idx.iter().map(|&j| ids[j]).collect());
    out
}
