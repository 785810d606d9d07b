//! Local refinement, the last rung of the fallback ladder: split cage edges where the inflation
//! is stuck, so the cage can bend around what its coarse faces cannot wrap (a bump between two
//! sections, an armpit, the inner side of a leg next to the other leg).
//!
//! The new vertex is the edge's midpoint, so the surface does not move: a cage without
//! self-intersections stays without them, and the inflation goes on from where it stopped. The
//! polygons around a split edge become triangles (a split quad is no longer a quad). Mirror
//! pairs follow: an edge's mirror edge is split too and the two midpoints are paired; a midpoint
//! on the plane is paired with itself.

use crate::validity::{self, Mirror};
use crate::Cage;
use cagelab_mesh::query::MeshQuery;
use cagelab_mesh::DVec3;
use std::collections::{HashMap, HashSet};

/// A refined cage and its mirror (pairs extended to the new vertices).
#[derive(Clone, Debug)]
pub struct Refined {
    pub cage: Cage,
    pub mirror: Option<Mirror>,
    /// Vertices added (the cage's new vertices are the last `added`).
    pub added: usize,
}

fn key(a: u32, b: u32) -> (u32, u32) {
    (a.min(b), a.max(b))
}

/// The cage's edges and how the mirror maps them.
struct MirrorEdges<'a> {
    cage: &'a Cage,
    mirror: Option<&'a Mirror>,
    partner: Vec<Option<u32>>,
    tri_edges: HashSet<(u32, u32)>,
    scale: f64,
}

impl<'a> MirrorEdges<'a> {
    fn new(cage: &'a Cage, mirror: Option<&'a Mirror>) -> Self {
        let partner = mirror.map(|m| m.partners(cage.positions.len())).unwrap_or_else(|| vec![None; cage.positions.len()]);
        let tri_edges =
            cage.triangles.iter().flat_map(|t| [key(t[0], t[1]), key(t[1], t[2]), key(t[2], t[0])]).collect();
        let scale = cage.positions.iter().map(|p| p.abs().max_element()).fold(0.0, f64::max).max(1.0);
        MirrorEdges { cage, mirror, partner, tri_edges, scale }
    }
    /// The mirror image of edge e when it is an edge of the triangulation.
    fn mirror_of(&self, (a, b): (u32, u32)) -> Option<(u32, u32)> {
        let e = key(self.partner[a as usize]?, self.partner[b as usize]?);
        self.tri_edges.contains(&e).then_some(e)
    }
    /// A midpoint on the plane is its own mirror image (a quad's diagonal across the plane).
    fn on_plane(&self, (a, b): (u32, u32)) -> bool {
        self.mirror.is_some_and(|mi| {
            let m = 0.5 * (self.cage.positions[a as usize] + self.cage.positions[b as usize]);
            (mi.normal.dot(m) - mi.offset).abs() <= 1e-12 * self.scale
        })
    }
    /// An edge of the triangulation that can be split; with a mirror, not one whose mirror image
    /// is no edge (the mirror quad triangulated along its other diagonal): its midpoint would
    /// have no partner.
    fn splittable(&self, e: (u32, u32)) -> bool {
        self.tri_edges.contains(&e) && (self.mirror.is_none() || self.mirror_of(e).is_some() || self.on_plane(e))
    }
    /// Triangle t's longest edge that can be split; None also when t is no triangle.
    fn longest_splittable(&self, t: usize) -> Option<(u32, u32)> {
        let tri = *self.cage.triangles.get(t)?;
        let [a, b, c] = validity::tri(self.cage, t);
        let lens = [(b - a).length(), (c - b).length(), (a - c).length()];
        let mut ks = [0, 1, 2];
        ks.sort_by(|&i, &j| lens[j].total_cmp(&lens[i]));
        ks.iter().map(|&k| key(tri[k], tri[(k + 1) % 3])).find(|&e| self.splittable(e))
    }
}

/// Split every edge of `edges` (#E×2 vertex indices; edges that are not edges of the cage's
/// triangulation, or not splittable with the mirror, are ignored) at its midpoint, with its
/// mirror edge when `mirror` has one. Output: the refined cage (#C + added vertices), its mirror.
pub fn split_edges(cage: &Cage, edges: &[[u32; 2]], mirror: Option<&Mirror>) -> Refined {
    let nv = cage.positions.len();
    let me = MirrorEdges::new(cage, mirror);
    // The edges to split, closed under the mirror, in a fixed order.
    let mut todo: Vec<(u32, u32)> = Vec::new();
    let mut seen = HashSet::new();
    for &[a, b] in edges {
        let e = key(a, b);
        if a == b || !me.splittable(e) {
            continue;
        }
        for e in std::iter::once(e).chain(me.mirror_of(e)) {
            if seen.insert(e) {
                todo.push(e);
            }
        }
    }
    if todo.is_empty() {
        return Refined { cage: cage.clone(), mirror: mirror.cloned(), added: 0 };
    }
    // Polygons whose triangulation holds a split edge become their triangles.
    let mut split_poly = vec![false; cage.polygons.len()];
    for (t, tri) in cage.triangles.iter().enumerate() {
        if [key(tri[0], tri[1]), key(tri[1], tri[2]), key(tri[2], tri[0])].iter().any(|e| seen.contains(e)) {
            split_poly[cage.triangle_polygon[t] as usize] = true;
        }
    }
    let mut polys: Vec<Vec<u32>> = Vec::with_capacity(cage.polygons.len() + 2 * todo.len());
    for (p, poly) in cage.polygons.iter().enumerate() {
        if split_poly[p] {
            for k in 1..poly.len() - 1 {
                polys.push(vec![poly[0], poly[k], poly[k + 1]]);
            }
        } else {
            polys.push(poly.clone());
        }
    }
    let mut pos = cage.positions.clone();
    let mut mid: HashMap<(u32, u32), u32> = HashMap::new();
    for &(a, b) in &todo {
        let m = pos.len() as u32;
        pos.push(0.5 * (pos[a as usize] + pos[b as usize]));
        mid.insert((a, b), m);
        // Bisect every triangle holding the edge (two on a closed manifold), keeping orientation.
        let mut extra = Vec::new();
        for poly in polys.iter_mut().filter(|p| p.len() == 3) {
            for r in 0..3 {
                let (x, y, z) = (poly[r], poly[(r + 1) % 3], poly[(r + 2) % 3]);
                if key(x, y) == (a, b) {
                    *poly = vec![x, m, z];
                    extra.push(vec![m, y, z]);
                    break;
                }
            }
        }
        polys.extend(extra);
    }
    let mirror = mirror.map(|mi| {
        let mut pairs = mi.pairs.clone();
        for (&e, &m) in &mid {
            if me.on_plane(e) || me.mirror_of(e) == Some(e) {
                pairs.push([m, m]);
            } else if let Some(&n) = me.mirror_of(e).and_then(|f| mid.get(&f)) {
                if m < n {
                    pairs.push([m, n]);
                }
            }
        }
        pairs.sort_unstable();
        Mirror { normal: mi.normal, offset: mi.offset, pairs }
    });
    let added = pos.len() - nv;
    let cage = Cage::new(pos, polys).unwrap_or_else(|_| cage.clone());
    Refined { cage, mirror, added }
}

/// The edges to split where the inflation is stuck (#E×2, at most `max` before mirroring): for
/// the cage triangle closest to each point of `stuck` (mesh vertices outside or too close), then
/// for each triangle of `tris` (those crossing the mesh, those whose collision stopped a step),
/// its longest edge that [`split_edges`] can split with `mirror`.
pub fn stuck_edges(cage: &Cage, mirror: Option<&Mirror>, tris: &[u32], stuck: &[DVec3], max: usize) -> Vec<[u32; 2]> {
    let me = MirrorEdges::new(cage, mirror);
    let tm = cage.trimesh();
    let q = MeshQuery::new(&tm);
    let near = stuck.iter().map(|&p| q.closest_point(p).face).filter(|&f| f != u32::MAX);
    let mut out = Vec::new();
    let mut seen = HashSet::new();
    for t in near.chain(tris.iter().copied()) {
        let Some(e) = me.longest_splittable(t as usize) else { continue };
        if seen.insert(e) {
            out.push([e.0, e.1]);
            if out.len() >= max {
                break;
            }
        }
    }
    out
}

/// The edges to split where the VALID cage is loosest (#E×2, at most `max` before mirroring):
/// cage triangles ranked by area × gap, the gap being the distance of the triangle's centroid to
/// the mesh of `mesh` (the volume a triangle keeps between itself and the skin, roughly); each
/// triangle whose gap is at least `min_gap` gives its longest edge that [`split_edges`] can
/// split with `mirror`. Mirror triangles rank alike, so a pair's edges come together.
pub fn loose_edges(cage: &Cage, mirror: Option<&Mirror>, mesh: &MeshQuery, min_gap: f64, max: usize) -> Vec<[u32; 2]> {
    let me = MirrorEdges::new(cage, mirror);
    let mut ranked: Vec<(f64, usize)> = (0..cage.triangles.len())
        .filter_map(|t| {
            let [a, b, c] = validity::tri(cage, t);
            let gap = mesh.closest_point((a + b + c) / 3.0).distance;
            (gap >= min_gap).then(|| (0.5 * (b - a).cross(c - a).length() * gap, t))
        })
        .collect();
    ranked.sort_by(|x, y| y.0.total_cmp(&x.0).then(x.1.cmp(&y.1)));
    let mut out = Vec::new();
    let mut seen = HashSet::new();
    for (_, t) in ranked {
        let Some(e) = me.longest_splittable(t) else { continue };
        // An edge already taken, or its mirror image, is split once.
        if seen.contains(&e) || me.mirror_of(e).is_some_and(|f| seen.contains(&f)) {
            continue;
        }
        seen.insert(e);
        out.push([e.0, e.1]);
        if out.len() >= max {
            break;
        }
    }
    out
}
