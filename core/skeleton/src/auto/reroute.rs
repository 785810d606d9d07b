//! Inside paths between two skeleton nodes whose straight edge crosses the skin.
//!
//! Two parts closer together than a voxel (a thin flap folded onto the body, a horn touching the
//! head) touch in the voxel set, and the thinned curve may run straight across the gap between
//! them. Inserting nodes on the chord cannot help when its two ends sit in different parts; the
//! edge has to go around, through the solid. [`inside_path`] finds that way by weighted A* on a
//! fine local lattice whose links never cross a triangle (so every lattice point reached from an
//! inside start is inside, for a closed mesh), and keeps only the corners needed for straight
//! chords that do not cross the skin either. A shortest path hugs the skin at its corners (a
//! cost pushing it inwards was tried and tripled the points expanded): the caller centres them
//! with [`centre_between`], as the skeleton builder does for every node it adds.

use cagelab_mesh::query::MeshQuery;
use glam::{DVec3, IVec3};
use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap};
use std::hash::{BuildHasherDefault, Hasher};

/// Multiplicative hash of lattice coordinates: the default SipHash dominated the search in wasm.
#[derive(Default)]
struct LatticeHasher(u64);

impl Hasher for LatticeHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(b as u64);
        }
    }
    fn write_i32(&mut self, v: i32) {
        self.write_u64(v as u32 as u64);
    }
    fn write_u64(&mut self, v: u64) {
        self.0 = (self.0.rotate_left(21) ^ v).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    }
}

type LatticeMap<V> = HashMap<IVec3, V, BuildHasherDefault<LatticeHasher>>;

/// Heuristic inflation of the A* search (weighted A*): the path found costs at most this factor
/// more than the best one, for far fewer expanded points.
const GREED: f64 = 1.5;

/// Interior points of an inside polyline from `pa` to `pb` (both inside the mesh).
///
/// * `step`: lattice spacing (a quarter of a voxel or less).
/// * `budget`: expanded lattice points this call may use; decreased by what it used. `None` when
///   no path is found within it.
///
/// Every chord of the returned polyline `pa, p1, …, pk, pb` crosses no triangle of the mesh.
pub fn inside_path(q: &MeshQuery, pa: DVec3, pb: DVec3, step: f64, budget: &mut usize) -> Option<Vec<DVec3>> {
    if !q.segment_intersects(pa, pb) {
        return Some(Vec::new());
    }
    // an irrational sub-step shift keeps lattice links off the edges of axis-aligned meshes (the
    // ray test is not watertight on a shared edge); the start itself is `pa`
    let jitter = DVec3::new(0.137_035_999, 0.271_828_182, 0.314_159_265);
    let at = |c: IVec3| if c == IVec3::ZERO { pa } else { pa + (c.as_dvec3() + jitter) * step };
    let mut best: LatticeMap<(f64, IVec3)> = LatticeMap::default();
    let mut heap = BinaryHeap::new();
    let key = |f: f64| Reverse((f * 1e9) as u64);
    best.insert(IVec3::ZERO, (0.0, IVec3::ZERO));
    heap.push((key((pb - pa).length() / step), [0, 0, 0]));
    let mut goal = None;
    let mut visits = 0;
    while let Some((_, c)) = heap.pop() {
        let c = IVec3::from_array(c);
        if visits == *budget {
            break;
        }
        visits += 1;
        let (g, _) = best[&c];
        let p = at(c);
        if (p - pb).length() <= 1.8 * step && !crosses(q, p, pb) {
            goal = Some(c);
            break;
        }
        for dz in -1..=1 {
            for dy in -1..=1 {
                for dx in -1..=1 {
                    let o = IVec3::new(dx, dy, dz);
                    if o == IVec3::ZERO {
                        continue;
                    }
                    let n = c + o;
                    let len = o.as_dvec3().length();
                    let gn = g + len;
                    if best.get(&n).is_some_and(|&(gb, _)| gb <= gn) {
                        continue;
                    }
                    if crosses(q, p, at(n)) {
                        continue;
                    }
                    best.insert(n, (gn, c));
                    heap.push((key(gn + GREED * (at(n) - pb).length() / step), n.to_array()));
                }
            }
        }
    }
    *budget -= visits;
    let mut c = goal?;
    let mut path = vec![pb];
    while c != IVec3::ZERO {
        path.push(at(c));
        c = best[&c].1;
    }
    path.push(pa);
    path.reverse();
    let pts = simplify(q, &path);
    Some(pts[1..pts.len() - 1].to_vec())
}

/// Does the segment a→b, stretched by a millionth at both ends, cross a triangle? The stretch
/// catches a segment that starts or ends exactly on the skin (a lattice point on a face plane),
/// which the half-open ray test would let through.
fn crosses(q: &MeshQuery, a: DVec3, b: DVec3) -> bool {
    let e = (b - a) * 1e-6;
    q.segment_intersects(a - e, b + e)
}

/// Greedy: from each kept point, the farthest later point reachable by a chord that crosses no
/// triangle (the chords of a lattice path of non-crossing links always exist point to point).
fn simplify(q: &MeshQuery, path: &[DVec3]) -> Vec<DVec3> {
    let mut out = vec![path[0]];
    let mut i = 0;
    while i + 1 < path.len() {
        let mut j = i + 1;
        while j + 1 < path.len() && !crosses(q, path[i], path[j + 1]) {
            j += 1;
        }
        out.push(path[j]);
        i = j;
    }
    out
}

/// Hill-climb the point `p` of a curve between `prev` and `next` onto the ridge of the distance
/// to the skin within its normal plane (orthogonal to the chord prev→next): probe 8 directions
/// at a quarter of its distance, move to the best probe while the distance grows and both chords
/// stay clear of the skin (≤ 8 moves). A probe at a quarter of the distance stays inside the
/// empty ball around `p`, so a point inside stays inside.
pub fn centre_between(q: &MeshQuery, mut p: DVec3, prev: DVec3, next: DVec3) -> DVec3 {
    let t = (next - prev).normalize_or_zero();
    if t == DVec3::ZERO {
        return p;
    }
    let u = t.any_orthonormal_vector();
    let v = t.cross(u);
    let mut d0 = q.distance(p);
    for _ in 0..8 {
        let mut best = (d0, p);
        for k in 0..8 {
            let a = k as f64 * std::f64::consts::FRAC_PI_4;
            let cand = p + (u * a.cos() + v * a.sin()) * (0.25 * d0);
            let d = q.distance(cand);
            if d > best.0 && !crosses(q, prev, cand) && !crosses(q, cand, next) {
                best = (d, cand);
            }
        }
        if best.1 == p {
            break;
        }
        (d0, p) = best;
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;
    use cagelab_mesh::TriMesh;
    use cagelab_testkit::polycube;

    /// Two unit boxes stacked in y with a slab of width `gap` between them, bridged by the cells
    /// x < 0.2 of the slab (a U seen from the side).
    fn u_shape(gap: f64) -> TriMesh {
        let c = polycube::even(0.0, 1.0, 10);
        let mut ys = c.clone();
        ys.extend(c.iter().map(|y| y + 1.0 + gap));
        polycube::polycube(&c, &ys, &c, |i, j, _| j != 10 || i < 2)
    }

    #[test]
    fn path_goes_around_a_gap_through_the_bridge() {
        let gap = 0.01;
        let m = u_shape(gap);
        let q = MeshQuery::new(&m);
        // off the lattice of the faces' edges, so the ray tests see clean crossings
        let (pa, pb) = (DVec3::new(0.63, 0.9, 0.47), DVec3::new(0.63, 1.1 + gap, 0.47));
        assert!(q.is_inside(pa) && q.is_inside(pb) && q.segment_intersects(pa, pb));
        let mid = inside_path(&q, pa, pb, 0.02, &mut 1_000_000).expect("a path through the bridge");
        let mut poly = vec![pa];
        poly.extend(&mid);
        poly.push(pb);
        for w in poly.windows(2) {
            assert!(!q.segment_intersects(w[0], w[1]), "chord {:?} crosses the skin", w);
            for k in 0..=16 {
                assert!(q.is_inside(w[0].lerp(w[1], k as f64 / 16.0)));
            }
        }
        // it must pass through the bridge (x < 0.2) to get from one box to the other
        assert!(mid.iter().any(|p| p.x < 0.2 && (1.0..1.0 + gap).contains(&p.y)) || poly.windows(2).any(|w| w[0].y < 1.0 && w[1].y > 1.0 + gap && w[0].lerp(w[1], ((1.0 - w[0].y) / (w[1].y - w[0].y)).clamp(0.0, 1.0)).x < 0.2));
        for p in &mid {
            assert!(q.distance(*p) > 0.0);
        }
    }

    #[test]
    fn straight_edge_needs_no_path() {
        let m = u_shape(0.01);
        let q = MeshQuery::new(&m);
        let mid = inside_path(&q, DVec3::new(0.53, 0.2, 0.47), DVec3::new(0.53, 0.8, 0.47), 0.02, &mut 1000).unwrap();
        assert!(mid.is_empty());
    }

    #[test]
    fn no_path_when_parts_are_apart() {
        // pb outside the solid: the search fills the solid (or runs out of budget) and gives up
        let m = u_shape(0.01);
        let q = MeshQuery::new(&m);
        let r = inside_path(&q, DVec3::new(0.63, 0.53, 0.47), DVec3::new(0.63, 0.53, 1.53), 0.1, &mut 20_000);
        assert!(r.is_none());
    }
}
