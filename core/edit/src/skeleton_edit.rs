//! The Skeleton edit tool (issue 6 "Bending nodes", "Editing and display"): one skeleton plus its
//! bending nodes, picking in screen space, drags, edits and undo/redo. Plain Rust with native
//! tests: the camera comes in as a [`Screen`] (projection and view rays), the viewer only draws.
//!
//! Clicks (sub-mode *Bending*): a curve adds a bending node at the nearest point of that branch, a
//! bending node removes it, a drag slides it along its branch. Sub-mode *Nodes*: a click selects a
//! node or (on a curve) its branch. Both: dragging a node moves it in the view plane (depth kept),
//! Ctrl+click on a curve inserts a node there, Alt+click on a curve selects the branch.
//! Every change is one undo step (a drag is one step, taken at its first movement).
//!
//! Inside tests and radii use the exact O(F) queries ([`Character`]): this runs on the UI
//! thread, where building a BVH + winding-number tree for a 50k-face character takes ~150 ms,
//! while one exact winding number (one node per drag event) takes a few ms. Initial outside
//! flags come from the worker.

use cagelab_mesh::query::naive;
use cagelab_mesh::TriMesh;
use cagelab_skeleton::bending::{self, BendingNode, SuggestOptions};
use cagelab_skeleton::branches::{self, Branch};
use cagelab_skeleton::{edit, pick, rebind, Skeleton};
use glam::{DVec2, DVec3};

use crate::history::History;

/// What the tool edits: the skeleton, its bending nodes (sorted by branch, then t) and the
/// per-node outside flags (#N; kept with the snapshot so undo restores them without queries).
#[derive(Clone, Debug, PartialEq)]
pub struct Doc {
    pub skel: Skeleton,
    pub bending: Vec<BendingNode>,
    pub outside: Vec<bool>,
}

/// The character for inside tests (generalized winding number > 0.5) and radii (distance to
/// the skin), by exact sums over all F faces: no acceleration structure to build.
pub struct Character {
    mesh: TriMesh,
}

impl Character {
    pub fn new(mesh: TriMesh) -> Self {
        Character { mesh }
    }
    pub fn is_inside(&self, p: DVec3) -> bool {
        naive::winding_number(&self.mesh, p) > 0.5
    }
    pub fn distance(&self, p: DVec3) -> f64 {
        naive::closest_point(&self.mesh, p).distance
    }
}

/// The camera as the tool needs it: pixels (CSS px, y down) ↔ world.
pub struct Screen<'a> {
    /// World point → pixel, None when behind the eye.
    pub project: &'a dyn Fn(DVec3) -> Option<DVec2>,
    /// Pixel → view ray (origin, unit direction).
    pub ray: &'a dyn Fn(DVec2) -> (DVec3, DVec3),
    /// Unit vector from the target toward the eye (normal of the view plane).
    pub back: DVec3,
}

/// A highlighted thing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Item {
    Node(u32),
    Bending(usize),
    Branch(u32),
}

/// What is under the cursor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Target {
    Bending(usize),
    Node(u32),
    /// A point on segment `segment` of branch `branch`, at arc-length fraction `t`.
    Curve { branch: u32, segment: usize, t: f64, position: DVec3 },
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum SubMode {
    /// Clicks add / remove bending nodes.
    #[default]
    Bending,
    /// Clicks select nodes and branches (all nodes drawn).
    Nodes,
}

struct Press {
    target: Target,
    start: DVec2,
    moved: bool,
    ctrl: bool,
    alt: bool,
    /// For node drags: the node's position at the press (the view plane passes through it).
    origin: DVec3,
    /// Branches and bending nodes before the drag (bending nodes are re-anchored from them).
    before: Option<(Vec<Branch>, Vec<BendingNode>)>,
}

/// Pixels a press must move before it counts as a drag.
const DRAG_PX: f64 = 3.0;

pub struct SkeletonEdit {
    doc: Doc,
    bs: Vec<Branch>,
    history: History<Doc>,
    query: Option<Character>,
    press: Option<Press>,
    /// Tolerance of bending-node re-projection after topology edits (world units).
    tol: f64,
    pub selected: Option<Item>,
    pub hover: Option<Item>,
    pub sub: SubMode,
}

impl SkeletonEdit {
    /// Start editing `skel` with bending nodes at `bending` (#B positions, re-addressed to the
    /// nearest branch point). `outside`: #N flags when known (else computed, O(N·F)); `query`:
    /// the character, for radii of moved nodes and outside flags of edited ones.
    pub fn new(skel: Skeleton, bending: &[DVec3], outside: Option<Vec<bool>>, query: Option<Character>) -> Self {
        let bs = branches::branches(&skel);
        let bn = bending.iter().filter_map(|p| bending::nearest_on_branch(&skel, &bs, *p)).collect();
        let (lo, hi) = skel.nodes.iter().fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
        let diag = if skel.nodes.is_empty() { 1.0 } else { (hi - lo).length() };
        let mut e = SkeletonEdit {
            doc: Doc { skel, bending: bn, outside: Vec::new() },
            bs,
            history: History::new(200),
            query,
            press: None,
            tol: 0.05 * diag,
            selected: None,
            hover: None,
            sub: SubMode::Bending,
        };
        e.sort_bending();
        let n = e.doc.skel.nodes.len();
        e.doc.outside = match outside.filter(|o| o.len() == n) {
            Some(o) => o,
            None => (0..n).map(|i| e.node_outside(e.doc.skel.nodes[i])).collect(),
        };
        e
    }

    pub fn doc(&self) -> &Doc {
        &self.doc
    }
    pub fn branches(&self) -> &[Branch] {
        &self.bs
    }
    /// Per node (#N): outside the character (winding number ≤ 0.5).
    pub fn outside(&self) -> &[bool] {
        &self.doc.outside
    }
    pub fn outside_count(&self) -> usize {
        self.doc.outside.iter().filter(|o| **o).count()
    }
    pub fn can_undo(&self) -> bool {
        self.history.can_undo()
    }
    pub fn can_redo(&self) -> bool {
        self.history.can_redo()
    }
    pub fn dragging(&self) -> bool {
        self.press.as_ref().is_some_and(|p| p.moved)
    }

    fn node_outside(&self, p: DVec3) -> bool {
        self.query.as_ref().is_some_and(|q| !q.is_inside(p))
    }

    fn sort_bending(&mut self) {
        self.doc.bending.sort_by(|a, b| a.branch.cmp(&b.branch).then(a.t.total_cmp(&b.t)));
    }

    /// After the document changed as a whole (undo, redo, topology edits).
    fn changed(&mut self) {
        self.bs = branches::branches(&self.doc.skel);
        self.sort_bending();
        self.selected = None;
        self.hover = None;
        self.press = None;
    }

    fn record(&mut self) {
        self.history.push(self.doc.clone());
    }

    // ---- picking ----

    /// The thing under pixel `q` within `tol` px: bending nodes first, then nodes (leaf and
    /// branching only in the Bending sub-mode, so clicks on a dense curve still add bending
    /// nodes), then the curves.
    pub fn pick(&self, scr: &Screen, q: DVec2, tol: f64) -> Option<Target> {
        let near = |p: DVec3| (scr.project)(p).map(|s| (s - q).length()).filter(|d| *d <= tol);
        let best_b = self
            .doc
            .bending
            .iter()
            .enumerate()
            .filter_map(|(i, n)| near(n.position).map(|d| (i, d)))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        if let Some((i, _)) = best_b {
            return Some(Target::Bending(i));
        }
        let val = self.doc.skel.valences();
        let all = self.sub == SubMode::Nodes;
        let best_n = (0..self.doc.skel.nodes.len())
            .filter(|&i| all || val[i] != 2 || self.doc.outside[i])
            .filter_map(|i| near(self.doc.skel.nodes[i]).map(|d| (i, d)))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        if let Some((i, _)) = best_n {
            return Some(Target::Node(i as u32));
        }
        let (bi, hit) = self.nearest_curve(scr, q, None)?;
        if hit.distance > tol {
            return None;
        }
        let (o, d) = (scr.ray)(q);
        let b = &self.bs[bi as usize];
        let (t, position) = pick::on_segment_under_ray(&self.doc.skel, b, hit.segment, o, d);
        Some(Target::Curve { branch: bi, segment: hit.segment, t, position })
    }

    /// Nearest projected branch polyline to `q` (only branch `only` when given).
    fn nearest_curve(&self, scr: &Screen, q: DVec2, only: Option<u32>) -> Option<(u32, pick::PolylineHit)> {
        let mut best: Option<(u32, pick::PolylineHit)> = None;
        for (bi, b) in self.bs.iter().enumerate() {
            if only.is_some_and(|o| o as usize != bi) {
                continue;
            }
            let pts: Vec<Option<DVec2>> = b.nodes.iter().map(|&v| (scr.project)(self.doc.skel.nodes[v as usize])).collect();
            if let Some(h) = pick::nearest_on_polyline_2d(&pts, q) {
                if best.is_none_or(|x| h.distance < x.1.distance) {
                    best = Some((bi as u32, h));
                }
            }
        }
        best
    }

    /// Update the hover highlight; true when it changed.
    pub fn hover_at(&mut self, scr: &Screen, q: DVec2, tol: f64) -> bool {
        let h = self.pick(scr, q, tol).map(|t| match t {
            Target::Bending(i) => Item::Bending(i),
            Target::Node(i) => Item::Node(i),
            Target::Curve { branch, .. } => Item::Branch(branch),
        });
        let changed = h != self.hover;
        self.hover = h;
        changed
    }

    // ---- pointer ----

    /// Left button down at `q`: "bending", "node", "curve", or "none" (nothing here: the
    /// caller orbits the camera instead).
    pub fn down(&mut self, scr: &Screen, q: DVec2, tol: f64, ctrl: bool, alt: bool) -> &'static str {
        self.press = None;
        let Some(target) = self.pick(scr, q, tol) else { return "none" };
        let origin = match target {
            Target::Node(i) => self.doc.skel.nodes[i as usize],
            _ => DVec3::ZERO,
        };
        self.press = Some(Press { target, start: q, moved: false, ctrl, alt, origin, before: None });
        match target {
            Target::Bending(_) => "bending",
            Target::Node(_) => "node",
            Target::Curve { .. } => "curve",
        }
    }

    /// Pointer moved to `q` with the button held; true when something changed.
    pub fn drag_to(&mut self, scr: &Screen, q: DVec2) -> bool {
        let Some(press) = self.press.as_mut() else { return false };
        if !press.moved {
            if (q - press.start).length() < DRAG_PX || matches!(press.target, Target::Curve { .. }) {
                return false;
            }
            press.moved = true;
            press.before = Some((self.bs.clone(), self.doc.bending.clone()));
            let snapshot = self.doc.clone();
            self.history.push(snapshot);
        }
        let press = self.press.as_ref().unwrap();
        let (o, d) = (scr.ray)(q);
        match press.target {
            Target::Bending(i) => {
                let Some(n) = self.doc.bending.get(i).copied() else { return false };
                let Some((_, hit)) = self.nearest_curve(scr, q, Some(n.branch)) else { return false };
                let b = &self.bs[n.branch as usize];
                let (t, position) = pick::on_segment_under_ray(&self.doc.skel, b, hit.segment, o, d);
                self.doc.bending[i] = BendingNode { branch: n.branch, t, position };
                true
            }
            Target::Node(i) => {
                let Some(p) = pick::ray_plane(o, d, press.origin, scr.back) else { return false };
                let (old_bs, old_bn) = press.before.clone().unwrap_or_default();
                let Ok(s) = edit::move_node(&self.doc.skel, i, p, None) else { return false };
                self.doc.skel = s;
                self.bs = branches::branches(&self.doc.skel);
                let map: Vec<Option<u32>> = (0..self.doc.skel.nodes.len() as u32).map(Some).collect();
                self.doc.bending = rebind::rebind(&old_bs, &old_bn, &self.doc.skel, &self.bs, &map, None, f64::INFINITY);
                // one exact winding number per drag event (the radius is updated at the end)
                self.doc.outside[i as usize] = self.node_outside(p);
                self.selected = Some(Item::Node(i));
                true
            }
            Target::Curve { .. } => false,
        }
    }

    /// Button up: finishes a drag ("moved" / "slid") or performs the click: "removed",
    /// "selected", "added", "inserted", or "" (nothing).
    pub fn up(&mut self) -> &'static str {
        let Some(press) = self.press.take() else { return "" };
        if press.moved {
            return match press.target {
                Target::Bending(_) => {
                    self.sort_bending();
                    self.hover = None;
                    "slid"
                }
                Target::Node(i) => {
                    if let (Some(q), Some(r)) = (&self.query, self.doc.skel.radii.as_mut()) {
                        r[i as usize] = q.distance(self.doc.skel.nodes[i as usize]);
                    }
                    "moved"
                }
                Target::Curve { .. } => "",
            };
        }
        match press.target {
            Target::Bending(i) => {
                self.record();
                self.doc.bending.remove(i);
                self.selected = None;
                self.hover = None;
                "removed"
            }
            Target::Node(i) => {
                self.selected = Some(Item::Node(i));
                "selected"
            }
            Target::Curve { branch, segment, t, position } => {
                if press.ctrl {
                    if self.insert_node(branch, segment, position) {
                        "inserted"
                    } else {
                        ""
                    }
                } else if press.alt || self.sub == SubMode::Nodes {
                    self.selected = Some(Item::Branch(branch));
                    "selected"
                } else {
                    self.add_bending(branch, t);
                    "added"
                }
            }
        }
    }

    /// Forget a press (e.g. the pointer was cancelled). A drag already applied stays (undoable).
    pub fn cancel_press(&mut self) {
        self.press = None;
    }

    // ---- edits ----

    /// Add a bending node at fraction `t` of branch `branch` (one undo step).
    pub fn add_bending(&mut self, branch: u32, t: f64) -> bool {
        let Ok(n) = bending::at(&self.doc.skel, &self.bs, branch, t) else { return false };
        self.record();
        self.doc.bending.push(n);
        self.sort_bending();
        self.hover = None;
        true
    }

    /// Replace the bending nodes by the §4.2 suggestion (one undo step); returns how many.
    pub fn suggest(&mut self, opts: &SuggestOptions) -> Result<usize, String> {
        let bn = bending::suggest(&self.doc.skel, opts).map_err(|e| e.to_string())?;
        let bn = self.keep_inside(bn);
        self.record();
        self.doc.bending = bn;
        self.changed();
        Ok(self.doc.bending.len())
    }

    /// Remove every bending node (one undo step; nothing recorded when there are none).
    pub fn clear_bending(&mut self) -> bool {
        if self.doc.bending.is_empty() {
            return false;
        }
        self.record();
        self.doc.bending.clear();
        self.changed();
        true
    }

    /// Like [`bending::suggest_inside`] with the known flags: a suggestion on a segment whose
    /// ends are both inside is kept; otherwise it is tested, and if outside moved to the nearest
    /// inside node of its branch (or dropped).
    fn keep_inside(&self, bn: Vec<BendingNode>) -> Vec<BendingNode> {
        let s = &self.doc.skel;
        let out = &self.doc.outside;
        bn.into_iter()
            .filter_map(|n| {
                let b = &self.bs[n.branch as usize];
                let (k, _) = b.locate(n.t);
                if !out[b.nodes[k] as usize] && !out[b.nodes[k + 1] as usize] || !self.node_outside(n.position) {
                    return Some(n);
                }
                let len = b.length();
                let best = (0..b.nodes.len())
                    .filter(|&j| !out[b.nodes[j] as usize])
                    .min_by(|&x, &y| (b.cum[x] - n.t * len).abs().total_cmp(&(b.cum[y] - n.t * len).abs()))?;
                let t = if len > 0.0 { b.cum[best] / len } else { 0.0 };
                Some(BendingNode { branch: n.branch, t, position: s.nodes[b.nodes[best] as usize] })
            })
            .collect()
    }

    fn apply_topology(&mut self, new: Skeleton, map: Vec<Option<u32>>, deleted_branch: Option<u32>) {
        self.record();
        let old_bs = std::mem::take(&mut self.bs);
        let new_bs = branches::branches(&new);
        self.doc.bending = rebind::rebind(&old_bs, &self.doc.bending, &new, &new_bs, &map, deleted_branch, self.tol);
        // surviving nodes keep their flag; new ones (inserted) are tested
        let mut outside: Vec<Option<bool>> = vec![None; new.nodes.len()];
        for (i, m) in map.iter().enumerate() {
            if let Some(j) = m {
                outside[*j as usize] = self.doc.outside.get(i).copied();
            }
        }
        self.doc.outside = outside.iter().enumerate().map(|(j, o)| o.unwrap_or_else(|| self.node_outside(new.nodes[j]))).collect();
        self.doc.skel = new;
        self.changed();
    }

    fn insert_node(&mut self, branch: u32, segment: usize, p: DVec3) -> bool {
        let b = &self.bs[branch as usize];
        let (a, c) = (b.nodes[segment], b.nodes[segment + 1]);
        let Some(e) = self.doc.skel.edges.iter().position(|e| *e == [a, c] || *e == [c, a]) else { return false };
        let [ea, eb] = self.doc.skel.edges[e];
        let (pa, pb) = (self.doc.skel.nodes[ea as usize], self.doc.skel.nodes[eb as usize]);
        let l2 = (pb - pa).length_squared();
        let u = if l2 > 0.0 { ((p - pa).dot(pb - pa) / l2).clamp(0.05, 0.95) } else { 0.5 };
        let Ok((s, id)) = edit::insert_on_edge(&self.doc.skel, e as u32, u) else { return false };
        let map = (0..self.doc.skel.nodes.len() as u32).map(Some).collect();
        self.apply_topology(s, map, None);
        self.selected = Some(Item::Node(id));
        true
    }

    /// Delete node `i` (a valence-2 node is dissolved, see [`edit::delete_node`]).
    pub fn delete_node(&mut self, i: u32) -> Result<(), String> {
        let s = edit::delete_node(&self.doc.skel, i).map_err(|e| e.to_string())?;
        let map = rebind::node_map_by_order(&self.doc.skel, &s);
        self.apply_topology(s, map, None);
        Ok(())
    }

    /// Delete branch `b` with its bending nodes (see [`edit::delete_branch`]).
    pub fn delete_branch(&mut self, b: u32) -> Result<(), String> {
        let s = edit::delete_branch(&self.doc.skel, b).map_err(|e| e.to_string())?;
        let map = rebind::node_map_by_order(&self.doc.skel, &s);
        self.apply_topology(s, map, Some(b));
        Ok(())
    }

    /// Delete the selection: "node", "branch", or "" when nothing is selected.
    pub fn delete_selected(&mut self) -> Result<&'static str, String> {
        match self.selected {
            Some(Item::Node(i)) => self.delete_node(i).map(|_| "node"),
            Some(Item::Branch(b)) => self.delete_branch(b).map(|_| "branch"),
            Some(Item::Bending(i)) if i < self.doc.bending.len() => {
                self.record();
                self.doc.bending.remove(i);
                self.changed();
                Ok("bending node")
            }
            _ => Ok(""),
        }
    }

    pub fn undo(&mut self) -> bool {
        let cur = self.doc.clone();
        match self.history.undo(cur) {
            Ok(prev) => {
                self.doc = prev;
                self.changed();
                true
            }
            Err(_) => false,
        }
    }

    pub fn redo(&mut self) -> bool {
        let cur = self.doc.clone();
        match self.history.redo(cur) {
            Ok(next) => {
                self.doc = next;
                self.changed();
                true
            }
            Err(_) => false,
        }
    }

    // ---- drawing ----

    /// Line layer: #E×2 vertices of x y z r g b (edges of the hovered branch lighter, of the
    /// selected branch cyan) and their indices.
    pub fn line_buffers(&self) -> (Vec<f32>, Vec<u32>) {
        let base = [0.98f32, 0.55, 0.05];
        let pairs = |it: Option<Item>| -> Vec<(u32, u32)> {
            match it {
                Some(Item::Branch(b)) => self.bs.get(b as usize).map(|b| b.nodes.windows(2).map(|w| (w[0].min(w[1]), w[0].max(w[1]))).collect()).unwrap_or_default(),
                _ => Vec::new(),
            }
        };
        let (sel, hov) = (pairs(self.selected), pairs(self.hover));
        let mut v = Vec::with_capacity(self.doc.skel.edges.len() * 12);
        let mut idx = Vec::with_capacity(self.doc.skel.edges.len() * 2);
        for e in &self.doc.skel.edges {
            let key = (e[0].min(e[1]), e[0].max(e[1]));
            let c = if sel.contains(&key) {
                [0.1f32, 0.95, 1.0]
            } else if hov.contains(&key) {
                [1.0, 0.9, 0.6]
            } else {
                base
            };
            for &i in e {
                let p = self.doc.skel.nodes[i as usize];
                idx.push((v.len() / 6) as u32);
                v.extend_from_slice(&[p.x as f32, p.y as f32, p.z as f32, c[0], c[1], c[2]]);
            }
        }
        (v, idx)
    }

    /// Node spheres (#S×8: centre, radius, rgb, 0): leaves green, branching yellow, bending
    /// magenta, outside nodes red, isolated nodes grey; valence-2 nodes small orange dots in the
    /// Nodes sub-mode.
    pub fn sphere_instances(&self, r: f32, tool_on: bool) -> Vec<f32> {
        let val = self.doc.skel.valences();
        let mut inst = Vec::new();
        let mut put = |p: DVec3, r: f32, c: [f32; 3]| inst.extend_from_slice(&[p.x as f32, p.y as f32, p.z as f32, r, c[0], c[1], c[2], 0.0]);
        for (i, p) in self.doc.skel.nodes.iter().enumerate() {
            if self.doc.outside.get(i).copied().unwrap_or(false) {
                put(*p, r * 1.3, [1.0, 0.05, 0.05]);
                continue;
            }
            match val[i] {
                // an isolated node (left by deletions) grey, so it can still be picked and deleted
                0 => put(*p, r, [0.6, 0.6, 0.6]),
                1 => put(*p, r, [0.05, 0.8, 0.1]),
                2 if tool_on && self.sub == SubMode::Nodes => put(*p, r * 0.6, [0.98, 0.55, 0.05]),
                2 => {}
                _ => put(*p, r, [0.95, 0.85, 0.05]),
            }
        }
        for n in &self.doc.bending {
            put(n.position, r * 1.4, [0.9, 0.05, 0.8]);
        }
        inst
    }

    /// Highlight spheres drawn on top: the hovered item white, the selected one cyan.
    pub fn highlight_instances(&self, r: f32) -> Vec<f32> {
        let mut inst = Vec::new();
        for (it, c) in [(self.hover, [1.0f32, 1.0, 1.0]), (self.selected, [0.1, 0.95, 1.0])] {
            let (p, s) = match it {
                Some(Item::Node(i)) => match self.doc.skel.nodes.get(i as usize) {
                    Some(p) => (*p, 1.8),
                    None => continue,
                },
                Some(Item::Bending(i)) => match self.doc.bending.get(i) {
                    Some(n) => (n.position, 2.0),
                    None => continue,
                },
                _ => continue,
            };
            inst.extend_from_slice(&[p.x as f32, p.y as f32, p.z as f32, r * s, c[0], c[1], c[2], 0.0]);
        }
        inst
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cagelab_mesh::TriMesh;

    /// A "T" in the z = 0 plane: centre 0, arms to (−2,0), (2,0), (0,2), nodes every 1.
    fn tee() -> Skeleton {
        let p = |x: f64, y: f64| DVec3::new(x, y, 0.0);
        let mut s = Skeleton::new(
            vec![p(0.0, 0.0), p(-1.0, 0.0), p(-2.0, 0.0), p(1.0, 0.0), p(2.0, 0.0), p(0.0, 1.0), p(0.0, 2.0)],
            vec![[0, 1], [1, 2], [0, 3], [3, 4], [0, 5], [5, 6]],
        );
        s.radii = Some(vec![0.5; 7]);
        s
    }

    /// Axis-aligned box [-3, 3]² × [-1, 1] as a closed triangle mesh (outward normals).
    fn box_mesh() -> TriMesh {
        let (a, b, c) = (3.0, 3.0, 1.0);
        let v: Vec<DVec3> = (0..8).map(|i| DVec3::new(if i & 1 == 1 { a } else { -a }, if i & 2 == 2 { b } else { -b }, if i & 4 == 4 { c } else { -c })).collect();
        let f = vec![[0, 2, 1], [1, 2, 3], [4, 5, 6], [5, 7, 6], [0, 1, 4], [1, 5, 4], [2, 6, 3], [3, 6, 7], [0, 4, 2], [2, 4, 6], [1, 3, 5], [3, 7, 5]];
        TriMesh::new(v, f)
    }

    /// Orthographic front view, 100 px per unit, origin at pixel (300, 300), y up.
    fn ortho<R>(f: impl FnOnce(&Screen) -> R) -> R {
        let project = |p: DVec3| Some(DVec2::new(300.0 + 100.0 * p.x, 300.0 - 100.0 * p.y));
        let ray = |q: DVec2| (DVec3::new((q.x - 300.0) / 100.0, (300.0 - q.y) / 100.0, 10.0), -DVec3::Z);
        f(&Screen { project: &project, ray: &ray, back: DVec3::Z })
    }

    fn px(x: f64, y: f64) -> DVec2 {
        DVec2::new(300.0 + 100.0 * x, 300.0 - 100.0 * y)
    }

    fn editor() -> SkeletonEdit {
        SkeletonEdit::new(tee(), &[], None, Some(Character::new(box_mesh())))
    }

    #[test]
    fn click_on_a_curve_adds_a_bending_node_at_the_nearest_branch_point() {
        let mut e = editor();
        ortho(|s| {
            // 5 px below the +x arm at x = 1.5
            assert_eq!(e.down(s, px(1.5, 0.0) + DVec2::new(0.0, 5.0), 8.0, false, false), "curve");
            assert_eq!(e.up(), "added");
        });
        let n = e.doc().bending[0];
        assert!((n.position - DVec3::new(1.5, 0.0, 0.0)).length() < 1e-9);
        let b = &e.branches()[n.branch as usize];
        assert!((b.point_at(&e.doc().skel, n.t) - n.position).length() < 1e-9);
        assert!((n.t - 0.75).abs() < 1e-9 || (n.t - 0.25).abs() < 1e-9, "arc fraction on a 2-long arm: {}", n.t);
        // too far from any curve: nothing
        ortho(|s| assert_eq!(e.down(s, px(1.5, 0.5), 8.0, false, false), "none"));
    }

    #[test]
    fn click_on_a_bending_node_removes_it_and_undo_redo_toggle_it() {
        let mut e = editor();
        ortho(|s| {
            e.down(s, px(0.0, 1.5), 8.0, false, false);
            e.up();
            assert_eq!(e.doc().bending.len(), 1);
            assert_eq!(e.down(s, px(0.0, 1.5) + DVec2::new(2.0, 0.0), 8.0, false, false), "bending");
            assert_eq!(e.up(), "removed");
        });
        assert!(e.doc().bending.is_empty());
        assert!(e.undo());
        assert_eq!(e.doc().bending.len(), 1);
        assert!(e.redo());
        assert!(e.doc().bending.is_empty());
        assert!(e.undo() && e.undo() && !e.undo());
    }

    #[test]
    fn dragging_a_bending_node_slides_it_along_its_own_branch() {
        let mut e = editor();
        e.add_bending(e.branches().iter().position(|b| b.nodes.contains(&6)).unwrap() as u32, 0.5);
        let before = e.doc().bending[0];
        ortho(|s| {
            assert_eq!(e.down(s, (s.project)(before.position).unwrap(), 8.0, false, false), "bending");
            // drag to the right of the +y arm at height 1.8: the node follows the arm, not the cursor
            assert!(e.drag_to(s, px(0.4, 1.8)));
            assert_eq!(e.up(), "slid");
        });
        let n = e.doc().bending[0];
        assert_eq!(n.branch, before.branch);
        assert!((n.position - DVec3::new(0.0, 1.8, 0.0)).length() < 1e-9, "{:?}", n.position);
        assert!(e.undo());
        assert_eq!(e.doc().bending[0], before, "a drag is one undo step");
    }

    #[test]
    fn a_node_dragged_outside_is_flagged_and_keeps_its_depth() {
        let mut e = editor();
        assert_eq!(e.outside_count(), 0);
        ortho(|s| {
            assert_eq!(e.down(s, px(2.0, 0.0), 8.0, false, false), "node");
            e.drag_to(s, px(2.5, 0.0));
            assert_eq!(e.outside_count(), 0, "still inside the box");
            e.drag_to(s, px(4.0, 0.5));
            e.up();
        });
        assert_eq!(e.doc().skel.nodes[4], DVec3::new(4.0, 0.5, 0.0));
        assert_eq!(e.outside_count(), 1);
        assert!(e.outside()[4]);
        // its radius follows (distance to the box from (4, 0.5, 0) is 1)
        assert!((e.doc().skel.radii.as_ref().unwrap()[4] - 1.0).abs() < 1e-9);
        assert!(e.undo());
        assert_eq!(e.outside_count(), 0);
    }

    #[test]
    fn outside_flags_survive_topology_edits_and_an_inserted_node_is_tested() {
        let mut s = tee();
        s.nodes[6] = DVec3::new(0.0, 4.0, 0.0); // the +y tip sticks out of the box
        let mut e = SkeletonEdit::new(s, &[], None, Some(Character::new(box_mesh())));
        assert_eq!(e.outside(), &[false, false, false, false, false, false, true]);
        e.delete_node(1).unwrap(); // dissolve a −x node: ids shift down by one
        assert_eq!(e.outside_count(), 1);
        assert!(e.outside()[5]);
        // insert on the edge into the tip, beyond the box (y = 3.5): outside
        let b = e.branches().iter().position(|b| b.nodes.contains(&5)).unwrap() as u32;
        let k = e.branches()[b as usize].nodes.iter().position(|&v| v == 5).unwrap();
        let seg = if k > 0 { k - 1 } else { 0 };
        e.insert_node(b, seg, DVec3::new(0.0, 3.5, 0.0));
        assert_eq!(e.outside_count(), 2);
        assert!(e.undo() && e.undo());
        assert_eq!(e.outside(), &[false, false, false, false, false, false, true]);
    }

    #[test]
    fn a_bending_node_follows_a_moved_node_of_its_branch() {
        let mut e = editor();
        let bx = e.branches().iter().position(|b| b.nodes.contains(&4)).unwrap() as u32;
        e.add_bending(bx, 0.75); // (1.5, 0, 0) or (0.5, 0, 0) depending on direction
        let p0 = e.doc().bending[0].position;
        ortho(|s| {
            e.down(s, px(2.0, 0.0), 8.0, false, false);
            e.drag_to(s, px(2.0, 1.0));
            e.up();
        });
        let p1 = e.doc().bending[0].position;
        if (p0 - DVec3::new(1.5, 0.0, 0.0)).length() < 1e-9 {
            assert!((p1 - DVec3::new(1.5, 0.5, 0.0)).length() < 1e-9, "{p1:?}");
        } else {
            assert!((p1 - p0).length() < 1e-9, "the other edge did not move");
        }
    }

    #[test]
    fn deleting_a_branch_drops_a_leaf_and_its_bending_nodes() {
        let mut e = editor();
        e.sub = SubMode::Nodes;
        let by = e.branches().iter().position(|b| b.nodes.contains(&6)).unwrap() as u32;
        e.add_bending(by, 0.5);
        ortho(|s| {
            // in the Nodes sub-mode a click on the curve between nodes selects the branch
            assert_eq!(e.down(s, px(0.0, 1.0) + DVec2::new(3.0, 0.0), 8.0, false, false), "bending");
            e.cancel_press();
            assert_eq!(e.down(s, px(0.0, 1.5) + DVec2::new(3.0, 0.0), 8.0, false, false), "curve");
            assert_eq!(e.up(), "selected");
        });
        assert_eq!(e.selected, Some(Item::Branch(by)));
        let leaves = |e: &SkeletonEdit| branches::node_kinds(&e.doc().skel).0;
        assert_eq!(leaves(&e), 3);
        assert_eq!(e.delete_selected(), Ok("branch"));
        assert_eq!(leaves(&e), 2);
        assert!(e.doc().bending.is_empty());
        assert_eq!(e.doc().skel.nodes.len(), 5);
        assert!(e.undo());
        assert_eq!(leaves(&e), 3);
        assert_eq!(e.doc().bending.len(), 1);
    }

    #[test]
    fn ctrl_click_inserts_a_node_and_delete_dissolves_it() {
        let mut e = editor();
        ortho(|s| {
            e.down(s, px(-1.5, 0.0), 8.0, true, false);
            assert_eq!(e.up(), "inserted");
        });
        assert_eq!(e.doc().skel.nodes.len(), 8);
        assert!((e.doc().skel.nodes[7] - DVec3::new(-1.5, 0.0, 0.0)).length() < 1e-9);
        assert_eq!(e.selected, Some(Item::Node(7)));
        assert_eq!(e.branches().len(), 3, "same branches");
        assert_eq!(e.delete_selected(), Ok("node"));
        assert_eq!(e.doc().skel.nodes.len(), 7);
        assert_eq!(e.branches().len(), 3);
    }

    #[test]
    fn suggest_replaces_the_set_in_one_step_and_clear_empties_it() {
        // a branch whose radius narrows sharply half way: one suggestion near the neck
        let n = 41;
        let nodes: Vec<DVec3> = (0..n).map(|i| DVec3::new(i as f64 * 0.1, 0.0, 0.0)).collect();
        let edges = (1..n as u32).map(|i| [i - 1, i]).collect();
        let mut s = Skeleton::new(nodes, edges);
        s.radii = Some((0..n).map(|i| if i < 20 { 0.4 } else { 0.15 }).collect());
        let mut e = SkeletonEdit::new(s, &[], None, None);
        e.add_bending(0, 0.1);
        let k = e.suggest(&SuggestOptions { smoothing: 0.5, ..Default::default() }).unwrap();
        assert!(k >= 1);
        assert!(e.doc().bending.iter().any(|b| (b.position.x - 2.0).abs() < 0.5), "{:?}", e.doc().bending);
        assert!(e.undo());
        assert_eq!(e.doc().bending.len(), 1, "back to the manual node");
        assert!(e.redo());
        assert!(e.clear_bending());
        assert!(e.doc().bending.is_empty());
        assert!(!e.clear_bending(), "nothing to clear: no step");
    }
}
