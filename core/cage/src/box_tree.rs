//! A bounding-box tree over axis-aligned boxes, for the inflation's budgets: after each step every
//! mesh point near the moved triangles needs its distance to the nearest swept box. Scanning all
//! boxes per point was a third of cow's inflation time (#P × #B box distances per iteration); the
//! tree visits only the boxes that can come closer than the point's budget.
//!
//! ```
//! use cagelab_cage::box_tree::BoxTree;
//! use glam::DVec3;
//! let boxes = [(DVec3::ZERO, DVec3::ONE), (DVec3::splat(5.0), DVec3::splat(6.0))];
//! let t = BoxTree::new(&boxes);
//! assert_eq!(t.min_distance_below(DVec3::new(3.0, 0.5, 0.5), 10.0), Some(2.0));
//! assert_eq!(t.min_distance_below(DVec3::new(3.0, 0.5, 0.5), 1.5), None);
//! ```

use crate::inflate::{box_distance, union_box};
use glam::DVec3;

/// Boxes per leaf.
const LEAF: usize = 4;

/// The tree: nodes in depth-first order, each a box and either two children or a run of `boxes`.
pub struct BoxTree {
    nodes: Vec<Node>,
    boxes: Vec<(DVec3, DVec3)>,
}

struct Node {
    bounds: (DVec3, DVec3),
    /// Leaf: first box and count. Inner: the right child's index (the left one follows the node).
    first: u32,
    count: u32,
}

impl BoxTree {
    /// The tree over `boxes` (#B (lo, hi) pairs), split at the median centre along the longest axis.
    pub fn new(boxes: &[(DVec3, DVec3)]) -> BoxTree {
        let mut b = boxes.to_vec();
        let mut nodes = Vec::with_capacity(2 * boxes.len() / LEAF + 1);
        if !b.is_empty() {
            build(&mut nodes, &mut b, 0);
        }
        BoxTree { nodes, boxes: b }
    }

    /// The smallest distance from `p` to a box, when it is below `bound`; None when every box is at
    /// `bound` or farther (or there are none). The same value as the minimum over all boxes.
    pub fn min_distance_below(&self, p: DVec3, bound: f64) -> Option<f64> {
        if self.nodes.is_empty() {
            return None;
        }
        let mut best = bound;
        // No allocation per query (one per point and step): median splits keep the depth ≤ 32.
        let mut stack = [0u32; 64];
        let mut sp = 1;
        while sp > 0 {
            sp -= 1;
            let i = stack[sp];
            let n = &self.nodes[i as usize];
            if box_distance(p, n.bounds) >= best {
                continue;
            }
            if n.count > 0 {
                for &b in &self.boxes[n.first as usize..(n.first + n.count) as usize] {
                    let d = box_distance(p, b);
                    if d < best {
                        best = d;
                    }
                }
            } else {
                stack[sp] = n.first;
                stack[sp + 1] = i + 1;
                sp += 2;
            }
        }
        (best < bound).then_some(best)
    }
}

/// Appends the subtree over `b` (whose boxes start at `offset` in the final order); returns its index.
fn build(nodes: &mut Vec<Node>, b: &mut [(DVec3, DVec3)], offset: usize) -> usize {
    let at = nodes.len();
    nodes.push(Node { bounds: union_box(b), first: offset as u32, count: b.len() as u32 });
    if b.len() <= LEAF {
        return at;
    }
    let (lo, hi) = nodes[at].bounds;
    let axis = (hi - lo).max_position();
    let mid = b.len() / 2;
    b.select_nth_unstable_by(mid, |x, y| (x.0[axis] + x.1[axis]).total_cmp(&(y.0[axis] + y.1[axis])));
    let (left, right) = b.split_at_mut(mid);
    build(nodes, left, offset);
    let r = build(nodes, right, offset + mid);
    nodes[at].first = r as u32;
    nodes[at].count = 0;
    at
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against the scan over every box, on random boxes and points, with and without a bound.
    #[test]
    fn same_minimum_as_the_scan() {
        let mut rng = cagelab_testkit::fuzz::Rng(7);
        let mut r = || (rng.next() >> 11) as f64 / (1u64 << 53) as f64;
        for n in [1usize, 3, 4, 5, 17, 200] {
            let boxes: Vec<(DVec3, DVec3)> = (0..n)
                .map(|_| {
                    let c = DVec3::new(r(), r(), r()) * 10.0;
                    let h = DVec3::new(r(), r(), r());
                    (c - h, c + h)
                })
                .collect();
            let t = BoxTree::new(&boxes);
            for _ in 0..500 {
                let p = DVec3::new(r(), r(), r()) * 14.0 - 2.0;
                let scan = boxes.iter().map(|&b| box_distance(p, b)).fold(f64::INFINITY, f64::min);
                assert_eq!(t.min_distance_below(p, f64::INFINITY), Some(scan));
                let bound = r() * 3.0;
                assert_eq!(t.min_distance_below(p, bound), (scan < bound).then_some(scan), "n {n} p {p} bound {bound}");
            }
        }
        assert_eq!(BoxTree::new(&[]).min_distance_below(DVec3::ZERO, 1.0), None);
    }
}
