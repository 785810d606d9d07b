//! Branch joints (thesis §4.1.3, after [LD17]): at a branching node, the vertices of the nearest
//! section of every incident branch are projected onto a sphere centred at their centroid; the
//! convex hull of the projected points (their spherical Delaunay triangulation) gives the joint's
//! connectivity. The hull faces inside each section polygon (its cap) are removed, so the joint
//! is a sphere with one hole per incident tube.
//!
//! Every section edge must be a hull edge. If one is missing, a Steiner vertex is added at its
//! midpoint (on the section) and the hull is recomputed, until all are present; at the end each
//! Steiner vertex is removed by collapsing its edge into a neighbour on the section, when the
//! joint stays a manifold surface with the sections as its boundary (else it is kept, reported,
//! and the neighbouring faces get it too). Hull predicates are exact ([`crate::hull`]).

use crate::hull::convex_hull;
use glam::DVec3;
use std::collections::{HashMap, HashSet};

/// A Steiner vertex `m` left on the section edge `u`–`v` (the collapse was not possible).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Steiner {
    pub m: u32,
    pub u: u32,
    pub v: u32,
}

/// A built joint.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Joint {
    /// Outward triangles (global vertex ids).
    pub faces: Vec<[u32; 3]>,
    pub steiner_added: usize,
    pub steiner_removed: usize,
    pub steiner_kept: Vec<Steiner>,
}

/// Build the joint.
///
/// * `loops`: per incident branch, the global vertex ids of its nearest section, ordered
///   counter-clockwise about the direction leaving the joint along that branch.
/// * `pos`: all vertex positions; Steiner vertices that are kept are appended.
/// * `centres`: sphere centres to try after the thesis's (the centroid of the section vertices),
///   in order, e.g. the branching node itself: when the centroid lies nearly in the plane of a
///   section (a short branch), that section is seen edge-on and overlaps the others.
///
/// * `shared`: per loop, whether its section is also used by another joint (a branch whose only
///   section joins two branching nodes) or by a leaf cap (a leaf branch with one section). Such
///   a loop gets no chord (an edge between two of its non-consecutive vertices): the other joint
///   or the cap's triangulation may make the same chord, and that edge would then have four
///   faces. A projection where the section is not convex gives chords; the next
///   centre or `alpha` is tried instead (the regular-polygon one never has chords).
///
/// The joint faces use every section edge reversed (u → v in a loop appears as v → u), so they
/// fit the tubes. Errors (a plain reason) when the sections overlap seen from the joint centre,
/// a vertex is hidden inside the others' hull, or a section faces the wrong way.
pub fn joint(loops: &[Vec<u32>], pos: &mut Vec<DVec3>, centres: &[DVec3], shared: &[bool]) -> Result<Joint, String> {
    let n0 = pos.len();
    let mut first_err = None;
    // alpha 0 stands for the regular-polygon projection, the last resort
    for alpha in [1.0, 0.5, 0.25, 0.1, 0.0] {
        for k in 0..=centres.len() {
            pos.truncate(n0);
            let res = joint_at(loops, pos, if k == 0 { None } else { Some(centres[k - 1]) }, alpha)
                .and_then(|j| no_chords(&j.faces, loops, shared).map(|_| j));
            match res {
                Ok(j) => return Ok(j),
                Err(e) => {
                    first_err.get_or_insert(e);
                }
            }
        }
    }
    pos.truncate(n0);
    Err(first_err.unwrap_or_default())
}

/// [`joint`] with one sphere centre (None: the centroid of the section vertices) and each
/// section's projected polygon shrunk by `alpha` about its mean direction (1 = the thesis's
/// projection; smaller separates sections that overlap seen from the centre, for the
/// connectivity only — the vertices keep their positions). `alpha` = 0: each section becomes a
/// small regular polygon about its mean direction, in loop order, starting at its first vertex's
/// angle (always convex and simple, so only coinciding mean directions can fail).
fn joint_at(loops: &[Vec<u32>], pos: &mut Vec<DVec3>, centre: Option<DVec3>, alpha: f64) -> Result<Joint, String> {
    let mut loops: Vec<Vec<u32>> = loops.to_vec();
    {
        let mut u: Vec<u32> = loops.iter().flatten().copied().collect();
        let all_len = u.len();
        u.sort_unstable();
        u.dedup();
        if u.len() != all_len {
            return Err("a section appears twice".into());
        }
    }
    let c = centre.unwrap_or_else(|| {
        let v: Vec<u32> = loops.iter().flatten().copied().collect();
        v.iter().map(|&i| pos[i as usize]).sum::<DVec3>() / v.len() as f64
    });
    let mut steiner: Vec<Steiner> = Vec::new();
    let mut rounds = 0;
    let mut last_missing = usize::MAX;
    let hull_faces = loop {
        let dir = |i: u32| (pos[i as usize] - c).normalize_or_zero();
        let means: Vec<DVec3> =
            loops.iter().map(|lp| lp.iter().map(|&i| dir(i)).sum::<DVec3>().normalize_or_zero()).collect();
        let mut sph: Vec<DVec3> = Vec::new();
        for (lp, &mean) in loops.iter().zip(&means) {
            if alpha > 0.0 {
                sph.extend(lp.iter().map(|&i| (mean + alpha * (dir(i) - mean)).normalize_or_zero()));
                continue;
            }
            // a quarter of the angle to the nearest other section, at most 0.3 rad
            let sep = means
                .iter()
                .filter(|m| **m != mean)
                .map(|m| m.dot(mean).clamp(-1.0, 1.0).acos())
                .fold(std::f64::consts::PI, f64::min);
            let rho = (0.25 * sep).min(0.3);
            let u = (dir(lp[0]) - mean * dir(lp[0]).dot(mean))
                .try_normalize()
                .unwrap_or_else(|| mean.any_orthonormal_vector());
            let v = mean.cross(u);
            let m = lp.len();
            sph.extend((0..m).map(|k| {
                let a = std::f64::consts::TAU * k as f64 / m as f64;
                (mean + rho.tan() * (u * a.cos() + v * a.sin())).normalize()
            }));
        }
        let all: Vec<u32> = loops.iter().flatten().copied().collect();
        for (a, p) in sph.iter().enumerate() {
            if *p == DVec3::ZERO {
                return Err("a section vertex lies at the centre of the joint".into());
            }
            if let Some(b) = sph[..a].iter().position(|q| (*q - *p).length() < 1e-12) {
                return Err(format!(
                    "two section vertices ({} and {}) lie in the same direction from its centre",
                    all[b] + 1,
                    all[a] + 1
                ));
            }
        }
        let (tris, off) = convex_hull(&sph)?;
        if let Some(&k) = off.first() {
            return Err(format!("section vertex {} is hidden behind the other sections", all[k as usize] + 1));
        }
        let faces: Vec<[u32; 3]> = tris.iter().map(|t| t.map(|k| all[k as usize])).collect();
        let mut edges: HashSet<(u32, u32)> = HashSet::new();
        for f in &faces {
            for e in 0..3 {
                edges.insert((f[e].min(f[(e + 1) % 3]), f[e].max(f[(e + 1) % 3])));
            }
        }
        let before = steiner.len();
        for lp in loops.iter_mut() {
            let mut k = 0;
            while k < lp.len() {
                let (u, v) = (lp[k], lp[(k + 1) % lp.len()]);
                if !edges.contains(&(u.min(v), u.max(v))) {
                    let m = pos.len() as u32;
                    pos.push(0.5 * (pos[u as usize] + pos[v as usize]));
                    lp.insert(k + 1, m);
                    steiner.push(Steiner { m, u, v });
                    k += 1;
                }
                k += 1;
            }
        }
        let missing = steiner.len() - before;
        if missing == 0 {
            break faces;
        }
        rounds += 1;
        // Steiner rounds that stop shrinking the number of missing edges do not converge (a
        // 9-branch joint on the elephant went the full 8 rounds, hulls of up to 165 points, at
        // every centre and shrink before one worked): give up early, the next one is tried.
        if rounds > 8 || (rounds >= 3 && missing >= last_missing) {
            return Err(format!("section edges still missing from the hull after {rounds} rounds of Steiner vertices"));
        }
        last_missing = missing;
    };
    let mut faces = remove_caps(&hull_faces, &loops)?;
    let added = steiner.len();
    let mut removed = 0;
    let mut kept = Vec::new();
    for st in steiner.iter().rev() {
        let mut done = false;
        for into in [st.u, st.v] {
            let mut lp2 = loops.clone();
            for lp in lp2.iter_mut() {
                lp.retain(|&x| x != st.m);
            }
            let f2: Vec<[u32; 3]> = faces
                .iter()
                .map(|f| f.map(|x| if x == st.m { into } else { x }))
                .filter(|f| f[0] != f[1] && f[1] != f[2] && f[0] != f[2])
                .collect();
            if is_joint_surface(&f2, &lp2) {
                faces = f2;
                loops = lp2;
                removed += 1;
                done = true;
                break;
            }
        }
        if !done {
            kept.push(*st);
        }
    }
    Ok(Joint { faces, steiner_added: added, steiner_removed: removed, steiner_kept: kept })
}

/// Err when a face edge joins two non-consecutive vertices of a `shared` loop (see [`joint`]).
fn no_chords(faces: &[[u32; 3]], loops: &[Vec<u32>], shared: &[bool]) -> Result<(), String> {
    for (lp, _) in loops.iter().zip(shared).filter(|(_, &s)| s) {
        let at: HashMap<u32, usize> = lp.iter().enumerate().map(|(k, &v)| (v, k)).collect();
        let m = lp.len();
        for f in faces {
            for e in 0..3 {
                if let (Some(&a), Some(&b)) = (at.get(&f[e]), at.get(&f[(e + 1) % 3])) {
                    if (a + 1) % m != b && (b + 1) % m != a {
                        return Err(format!(
                            "the joint joins section vertices {} and {} across a section shared with another joint",
                            f[e] + 1,
                            f[(e + 1) % 3] + 1
                        ));
                    }
                }
            }
        }
    }
    Ok(())
}

/// Remove each loop's cap: the hull faces reached from a face holding a loop edge in the loop's
/// direction without crossing a loop edge. Errors if a cap reaches a vertex of another loop.
fn remove_caps(faces: &[[u32; 3]], loops: &[Vec<u32>]) -> Result<Vec<[u32; 3]>, String> {
    let mut loop_edges: HashSet<(u32, u32)> = HashSet::new();
    for lp in loops {
        for k in 0..lp.len() {
            let (u, v) = (lp[k], lp[(k + 1) % lp.len()]);
            loop_edges.insert((u.min(v), u.max(v)));
        }
    }
    let mut by_dir: HashMap<(u32, u32), usize> = HashMap::new();
    for (i, f) in faces.iter().enumerate() {
        for e in 0..3 {
            by_dir.insert((f[e], f[(e + 1) % 3]), i);
        }
    }
    let mut cap = vec![false; faces.len()];
    for (li, lp) in loops.iter().enumerate() {
        let own: HashSet<u32> = lp.iter().copied().collect();
        let mut stack = Vec::new();
        for k in 0..lp.len() {
            let (u, v) = (lp[k], lp[(k + 1) % lp.len()]);
            match by_dir.get(&(u, v)) {
                Some(&f) => stack.push(f),
                None => return Err(format!("the section of incident branch {} faces the wrong way", li + 1)),
            }
        }
        while let Some(f) = stack.pop() {
            if cap[f] {
                continue;
            }
            if faces[f].iter().any(|x| !own.contains(x)) {
                return Err(format!(
                    "the section of incident branch {} overlaps another one seen from the joint",
                    li + 1
                ));
            }
            cap[f] = true;
            for e in 0..3 {
                let (u, v) = (faces[f][e], faces[f][(e + 1) % 3]);
                if loop_edges.contains(&(u.min(v), u.max(v))) {
                    continue;
                }
                if let Some(&g) = by_dir.get(&(v, u)) {
                    stack.push(g);
                }
            }
        }
    }
    Ok(faces.iter().zip(&cap).filter(|(_, &c)| !c).map(|(f, _)| *f).collect())
}

/// Is `faces` an oriented surface whose boundary is exactly the loops, reversed? (every directed
/// edge once; an interior edge in both directions; a loop edge u → v only as v → u.)
fn is_joint_surface(faces: &[[u32; 3]], loops: &[Vec<u32>]) -> bool {
    let mut dir: HashSet<(u32, u32)> = HashSet::new();
    for f in faces {
        for e in 0..3 {
            if !dir.insert((f[e], f[(e + 1) % 3])) {
                return false;
            }
        }
    }
    let mut boundary: HashSet<(u32, u32)> = HashSet::new();
    for lp in loops {
        for k in 0..lp.len() {
            let (u, v) = (lp[k], lp[(k + 1) % lp.len()]);
            if !dir.contains(&(v, u)) || dir.contains(&(u, v)) {
                return false;
            }
            boundary.insert((v, u));
        }
    }
    dir.iter().all(|&(u, v)| boundary.contains(&(u, v)) || dir.contains(&(v, u)))
}
