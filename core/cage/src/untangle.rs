//! Untangling, before the inflation: a base complex can intersect itself where sections crowd
//! (a short thumb next to a joint, a tail bending back on itself; 6 of the 10 shared meshes
//! the inflation left INVALID started with 4–188 intersecting triangle pairs). The inflation
//! never creates a self-intersection but cannot be relied on to remove one, so first the
//! polygons of every intersecting pair are shrunk toward their sections' skeleton points (a
//! fraction at a time, with their mirror partners) until none intersect. A section shrunk to its
//! skeleton point is inside the character, so the pushes then grow it back out under the
//! inflation's guard.

use crate::inflate::{symmetrize_positions, vertices_of_pairs};
use crate::validity::{self, Mirror};
use crate::Cage;
use cagelab_mesh::DVec3;

/// Outcome of [`untangle`].
#[derive(Clone, Debug)]
pub struct Untangled {
    pub cage: Cage,
    /// Intersecting triangle pairs at the start and at the end (0 unless `rounds` ran out).
    pub pairs_before: usize,
    pub pairs_after: usize,
    /// The pairs left (empty unless `rounds` ran out): shrinking toward the anchors is a
    /// homothety around each section's own point, so a tube that folds at a section stays folded.
    pub left: Vec<[u32; 2]>,
    /// Shrink rounds used.
    pub rounds: usize,
}

/// Shrink the polygons of self-intersecting pairs of `cage` toward `anchors` (#C×3, per vertex
/// its section's skeleton point) by `keep` (e.g. 0.7: each round keeps 70 % of the distance),
/// at most `rounds` times. `mirror`: pairs kept mirror images.
pub fn untangle(cage: &Cage, anchors: &[DVec3], mirror: Option<&Mirror>, keep: f64, rounds: usize) -> Untangled {
    let mut pos = cage.positions.clone();
    let mut cur = cage.clone();
    let mut bad = validity::self_intersections(&cur, None);
    let pairs_before = bad.len();
    let mut used = 0;
    while !bad.is_empty() && used < rounds && anchors.len() == pos.len() {
        used += 1;
        let hit = vertices_of_pairs(&cur, &bad, mirror);
        for v in 0..pos.len() {
            if hit[v] {
                pos[v] = anchors[v] + keep * (pos[v] - anchors[v]);
            }
        }
        if let Some(mi) = mirror {
            symmetrize_positions(&mut pos, mi);
        }
        cur = cage.with_positions(pos.clone()).unwrap_or_else(|_| cage.clone());
        bad = validity::self_intersections(&cur, None);
    }
    Untangled { cage: cur, pairs_before, pairs_after: bad.len(), left: bad, rounds: used }
}
