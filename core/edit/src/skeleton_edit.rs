//! The Skeleton edit tool (issue 6 "Bending nodes", "Editing and display") as pure functions: a
//! document (skeleton, bending nodes, outside flags) and an input in, the next document out. The
//! app keeps the document, its selection and the one undo history (web/src/app/skeleton.ts); the
//! viewer only draws what it is given ([`crate::skeleton_draw`]). Plain Rust with native tests:
//! the camera comes in as a [`Screen`] (projection and view rays).
//!
//! Clicks (sub-mode *Bending*): a curve adds a bending node at the nearest point of that branch, a
//! bending node removes it, a drag slides it along its branch. Sub-mode *Nodes*: a click selects a
//! node or (on a curve) its branch. Both: dragging a node moves it in the view plane (depth kept),
//! Ctrl+click on a curve inserts a node there, Alt+click on a curve selects the branch.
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

/// What the tool edits: the skeleton, its bending nodes (sorted by branch, then t) and the
/// per-node outside flags (#N; part of the document so undo restores them without queries).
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

/// A selected or highlighted thing (ids into the document and its [`Doc::branches`]).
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

/// A press of the left button, until it is released. A drag is computed from the document at
/// the press (`start` in [`Tool::drag`]), so it is one undo step: the app records `start` at the
/// first movement.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Press {
    pub target: Target,
    pub start: DVec2,
    /// The press has moved past [`DRAG_PX`]: it is a drag, not a click.
    pub moved: bool,
    pub ctrl: bool,
    pub alt: bool,
    /// For node drags: the node's position at the press (the view plane passes through it).
    pub origin: DVec3,
}

/// Pixels a press must move before it counts as a drag.
pub const DRAG_PX: f64 = 3.0;

/// A drag step: the document after it (None: this step changes nothing) and the selection.
#[derive(Clone, Debug, PartialEq)]
pub struct Dragged {
    pub doc: Option<Doc>,
    pub selected: Option<Item>,
}

/// A released press: the document after it (None: unchanged), the selection after it, and what
/// happened: "added", "removed", "slid", "moved", "selected", "inserted" or "" (nothing).
#[derive(Clone, Debug, PartialEq)]
pub struct Released {
    pub doc: Option<Doc>,
    pub selected: Option<Item>,
    pub what: &'static str,
}

impl Doc {
    /// `skel` with bending nodes `bn` given as (branch, t, position): kept where the branch
    /// exists and t is a fraction, else re-addressed to the nearest branch point of the position
    /// (a node dropped when there is none). `outside`: #N flags when known, else tested on
    /// `character` (O(N·F); none without one).
    pub fn new(skel: Skeleton, bn: &[BendingNode], outside: Option<Vec<bool>>, character: Option<&Character>) -> Doc {
        let bs = branches::branches(&skel);
        let fits = |n: &BendingNode| (n.branch as usize) < bs.len() && (0.0..=1.0).contains(&n.t);
        let bending = bn.iter().filter_map(|n| if fits(n) { Some(*n) } else { bending::nearest_on_branch(&skel, &bs, n.position) }).collect();
        let n = skel.nodes.len();
        let outside = match outside.filter(|o| o.len() == n) {
            Some(o) => o,
            None => skel.nodes.iter().map(|p| character.is_some_and(|c| !c.is_inside(*p))).collect(),
        };
        let mut d = Doc { skel, bending, outside };
        d.sort_bending();
        d
    }

    pub fn branches(&self) -> Vec<Branch> {
        branches::branches(&self.skel)
    }

    pub fn outside_count(&self) -> usize {
        self.outside.iter().filter(|o| **o).count()
    }

    fn sort_bending(&mut self) {
        self.bending.sort_by(|a, b| a.branch.cmp(&b.branch).then(a.t.total_cmp(&b.t)));
    }

    /// Tolerance of bending-node re-projection after topology edits: 5 % of the nodes' box diagonal.
    fn tol(&self) -> f64 {
        let (lo, hi) = self.skel.nodes.iter().fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
        0.05 * if self.skel.nodes.is_empty() { 1.0 } else { (hi - lo).length() }
    }
}

/// What an edit needs besides the document: the character (inside tests and radii of edited
/// nodes; none: nothing is tested) and the sub-mode. Holds no state.
#[derive(Clone, Copy)]
pub struct Tool<'a> {
    pub character: Option<&'a Character>,
    pub sub: SubMode,
}

impl Tool<'_> {
    fn outside(&self, p: DVec3) -> bool {
        self.character.is_some_and(|q| !q.is_inside(p))
    }

    // ---- picking ----

    /// The thing under pixel `q` within `tol` px: bending nodes first, then nodes (leaf and
    /// branching only in the Bending sub-mode, so clicks on a dense curve still add bending
    /// nodes), then the curves.
    pub fn pick(&self, doc: &Doc, scr: &Screen, q: DVec2, tol: f64) -> Option<Target> {
        let near = |p: DVec3| (scr.project)(p).map(|s| (s - q).length()).filter(|d| *d <= tol);
        let best_b = doc.bending.iter().enumerate().filter_map(|(i, n)| near(n.position).map(|d| (i, d))).min_by(|a, b| a.1.total_cmp(&b.1));
        if let Some((i, _)) = best_b {
            return Some(Target::Bending(i));
        }
        let val = doc.skel.valences();
        let all = self.sub == SubMode::Nodes;
        let best_n = (0..doc.skel.nodes.len())
            .filter(|&i| all || val[i] != 2 || doc.outside.get(i).copied().unwrap_or(false))
            .filter_map(|i| near(doc.skel.nodes[i]).map(|d| (i, d)))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        if let Some((i, _)) = best_n {
            return Some(Target::Node(i as u32));
        }
        let bs = doc.branches();
        let (bi, hit) = nearest_curve(doc, &bs, scr, q, None)?;
        if hit.distance > tol {
            return None;
        }
        let (o, d) = (scr.ray)(q);
        let (t, position) = pick::on_segment_under_ray(&doc.skel, &bs[bi as usize], hit.segment, o, d);
        Some(Target::Curve { branch: bi, segment: hit.segment, t, position })
    }

    /// The hover highlight at `q`.
    pub fn hover(&self, doc: &Doc, scr: &Screen, q: DVec2, tol: f64) -> Option<Item> {
        self.pick(doc, scr, q, tol).map(|t| match t {
            Target::Bending(i) => Item::Bending(i),
            Target::Node(i) => Item::Node(i),
            Target::Curve { branch, .. } => Item::Branch(branch),
        })
    }

    // ---- pointer ----

    /// Left button down at `q`: the press, or None (nothing here: the caller orbits instead).
    pub fn press(&self, doc: &Doc, scr: &Screen, q: DVec2, tol: f64, ctrl: bool, alt: bool) -> Option<Press> {
        let target = self.pick(doc, scr, q, tol)?;
        let origin = match target {
            Target::Node(i) => doc.skel.nodes[i as usize],
            _ => DVec3::ZERO,
        };
        Some(Press { target, start: q, moved: false, ctrl, alt, origin })
    }

    /// The pointer moved to `q` with the button held: the document `start` (the one at the press)
    /// after the whole drag so far. Sets `press.moved` once past [`DRAG_PX`]; a press on a curve
    /// never drags. `selected`: the selection before (a dragged node becomes the selection).
    pub fn drag(&self, start: &Doc, press: &mut Press, scr: &Screen, q: DVec2, selected: Option<Item>) -> Dragged {
        let still = Dragged { doc: None, selected };
        if !press.moved {
            if (q - press.start).length() < DRAG_PX || matches!(press.target, Target::Curve { .. }) {
                return still;
            }
            press.moved = true;
        }
        let (o, d) = (scr.ray)(q);
        let bs = start.branches();
        match press.target {
            Target::Bending(i) => {
                let Some(n) = start.bending.get(i).copied() else { return still };
                let Some((_, hit)) = nearest_curve(start, &bs, scr, q, Some(n.branch)) else { return still };
                let (t, position) = pick::on_segment_under_ray(&start.skel, &bs[n.branch as usize], hit.segment, o, d);
                let mut doc = start.clone();
                doc.bending[i] = BendingNode { branch: n.branch, t, position };
                Dragged { doc: Some(doc), selected }
            }
            Target::Node(i) => {
                let Some(p) = pick::ray_plane(o, d, press.origin, scr.back) else { return still };
                let Ok(skel) = edit::move_node(&start.skel, i, p, None) else { return still };
                let new_bs = branches::branches(&skel);
                let map: Vec<Option<u32>> = (0..skel.nodes.len() as u32).map(Some).collect();
                let bending = rebind::rebind(&bs, &start.bending, &skel, &new_bs, &map, None, f64::INFINITY);
                let mut outside = start.outside.clone();
                // one exact winding number per drag event (the radius is updated on release)
                if let Some(f) = outside.get_mut(i as usize) {
                    *f = self.outside(p);
                }
                Dragged { doc: Some(Doc { skel, bending, outside }), selected: Some(Item::Node(i)) }
            }
            Target::Curve { .. } => still,
        }
    }

    /// Button up over document `doc` (after the drag, if it was one): finishes a drag ("moved" /
    /// "slid") or performs the click. `selected`: the selection before.
    pub fn release(&self, doc: &Doc, press: &Press, selected: Option<Item>) -> Released {
        let done = |doc: Option<Doc>, selected: Option<Item>, what| Released { doc, selected, what };
        if press.moved {
            let mut d = doc.clone();
            return match press.target {
                Target::Bending(_) => {
                    d.sort_bending();
                    done(Some(d), selected, "slid")
                }
                Target::Node(i) => {
                    if let (Some(q), Some(r)) = (self.character, d.skel.radii.as_mut()) {
                        r[i as usize] = q.distance(d.skel.nodes[i as usize]);
                    }
                    done(Some(d), Some(Item::Node(i)), "moved")
                }
                Target::Curve { .. } => done(None, selected, ""),
            };
        }
        match press.target {
            Target::Bending(i) if i < doc.bending.len() => {
                let mut d = doc.clone();
                d.bending.remove(i);
                done(Some(d), None, "removed")
            }
            Target::Bending(_) => done(None, selected, ""),
            Target::Node(i) => done(None, Some(Item::Node(i)), "selected"),
            Target::Curve { branch, segment, t, position } => {
                if press.ctrl {
                    match self.insert_node(doc, branch, segment, position) {
                        Some((d, id)) => done(Some(d), Some(Item::Node(id)), "inserted"),
                        None => done(None, selected, ""),
                    }
                } else if press.alt || self.sub == SubMode::Nodes {
                    done(None, Some(Item::Branch(branch)), "selected")
                } else {
                    match add_bending(doc, branch, t) {
                        Some(d) => done(Some(d), selected, "added"),
                        None => done(None, selected, ""),
                    }
                }
            }
        }
    }

    // ---- edits (each a new document, or None / an error when it would change nothing) ----

    /// The bending nodes replaced by the §4.2 suggestion (kept inside the character).
    pub fn suggest(&self, doc: &Doc, opts: &SuggestOptions) -> Result<Doc, String> {
        let bn = bending::suggest(&doc.skel, opts).map_err(|e| e.to_string())?;
        let mut d = doc.clone();
        d.bending = self.keep_inside(doc, bn);
        d.sort_bending();
        Ok(d)
    }

    /// Like [`bending::suggest_inside`] with the known flags: a suggestion on a segment whose
    /// ends are both inside is kept; otherwise it is tested, and if outside moved to the nearest
    /// inside node of its branch (or dropped).
    fn keep_inside(&self, doc: &Doc, bn: Vec<BendingNode>) -> Vec<BendingNode> {
        let (s, out, bs) = (&doc.skel, &doc.outside, doc.branches());
        let out_at = |i: u32| out.get(i as usize).copied().unwrap_or(false);
        bn.into_iter()
            .filter_map(|n| {
                let b = &bs[n.branch as usize];
                let (k, _) = b.locate(n.t);
                if !out_at(b.nodes[k]) && !out_at(b.nodes[k + 1]) || !self.outside(n.position) {
                    return Some(n);
                }
                let len = b.length();
                let best = (0..b.nodes.len())
                    .filter(|&j| !out_at(b.nodes[j]))
                    .min_by(|&x, &y| (b.cum[x] - n.t * len).abs().total_cmp(&(b.cum[y] - n.t * len).abs()))?;
                let t = if len > 0.0 { b.cum[best] / len } else { 0.0 };
                Some(BendingNode { branch: n.branch, t, position: s.nodes[b.nodes[best] as usize] })
            })
            .collect()
    }

    /// `new` replacing `doc`'s skeleton (`map`: old node → new node): bending nodes re-anchored,
    /// surviving nodes keep their outside flag, new ones (inserted) are tested.
    fn topology(&self, doc: &Doc, new: Skeleton, map: &[Option<u32>], deleted_branch: Option<u32>) -> Doc {
        let (old_bs, new_bs) = (doc.branches(), branches::branches(&new));
        let bending = rebind::rebind(&old_bs, &doc.bending, &new, &new_bs, map, deleted_branch, doc.tol());
        let mut flags: Vec<Option<bool>> = vec![None; new.nodes.len()];
        for (i, m) in map.iter().enumerate() {
            if let Some(j) = m {
                flags[*j as usize] = doc.outside.get(i).copied();
            }
        }
        let outside = flags.iter().enumerate().map(|(j, o)| o.unwrap_or_else(|| self.outside(new.nodes[j]))).collect();
        let mut d = Doc { skel: new, bending, outside };
        d.sort_bending();
        d
    }

    /// A node inserted on segment `segment` of branch `branch` near `p`: the document and its id.
    fn insert_node(&self, doc: &Doc, branch: u32, segment: usize, p: DVec3) -> Option<(Doc, u32)> {
        let bs = doc.branches();
        let b = bs.get(branch as usize)?;
        let (a, c) = (*b.nodes.get(segment)?, *b.nodes.get(segment + 1)?);
        let e = doc.skel.edges.iter().position(|e| *e == [a, c] || *e == [c, a])?;
        let [ea, eb] = doc.skel.edges[e];
        let (pa, pb) = (doc.skel.nodes[ea as usize], doc.skel.nodes[eb as usize]);
        let l2 = (pb - pa).length_squared();
        let u = if l2 > 0.0 { ((p - pa).dot(pb - pa) / l2).clamp(0.05, 0.95) } else { 0.5 };
        let (s, id) = edit::insert_on_edge(&doc.skel, e as u32, u).ok()?;
        let map: Vec<Option<u32>> = (0..doc.skel.nodes.len() as u32).map(Some).collect();
        Some((self.topology(doc, s, &map, None), id))
    }

    /// Node `i` deleted (a valence-2 node is dissolved, see [`edit::delete_node`]).
    pub fn delete_node(&self, doc: &Doc, i: u32) -> Result<Doc, String> {
        let s = edit::delete_node(&doc.skel, i).map_err(|e| e.to_string())?;
        let map = rebind::node_map_by_order(&doc.skel, &s);
        Ok(self.topology(doc, s, &map, None))
    }

    /// Branch `b` deleted with its bending nodes (see [`edit::delete_branch`]).
    pub fn delete_branch(&self, doc: &Doc, b: u32) -> Result<Doc, String> {
        let s = edit::delete_branch(&doc.skel, b).map_err(|e| e.to_string())?;
        let map = rebind::node_map_by_order(&doc.skel, &s);
        Ok(self.topology(doc, s, &map, Some(b)))
    }

    /// The selection deleted: the document and "node", "branch" or "bending node"; None when
    /// nothing (or nothing that exists) is selected.
    pub fn delete_selected(&self, doc: &Doc, selected: Option<Item>) -> Result<Option<(Doc, &'static str)>, String> {
        match selected {
            Some(Item::Node(i)) => self.delete_node(doc, i).map(|d| Some((d, "node"))),
            Some(Item::Branch(b)) => self.delete_branch(doc, b).map(|d| Some((d, "branch"))),
            Some(Item::Bending(i)) if i < doc.bending.len() => {
                let mut d = doc.clone();
                d.bending.remove(i);
                Ok(Some((d, "bending node")))
            }
            _ => Ok(None),
        }
    }

    /// The branch of the selection deleted (a selected branch, or the first branch through the
    /// selected node); None when the selection has no branch.
    pub fn delete_branch_of(&self, doc: &Doc, selected: Option<Item>) -> Result<Option<Doc>, String> {
        let b = match selected {
            Some(Item::Branch(b)) => Some(b),
            Some(Item::Node(i)) => doc.branches().iter().position(|b| b.nodes.contains(&i)).map(|b| b as u32),
            _ => None,
        };
        b.map(|b| self.delete_branch(doc, b)).transpose()
    }
}

/// A bending node added at fraction `t` of branch `branch` (None when there is no such branch).
pub fn add_bending(doc: &Doc, branch: u32, t: f64) -> Option<Doc> {
    let n = bending::at(&doc.skel, &doc.branches(), branch, t).ok()?;
    let mut d = doc.clone();
    d.bending.push(n);
    d.sort_bending();
    Some(d)
}

/// Every bending node removed (None when there are none: no step).
pub fn clear_bending(doc: &Doc) -> Option<Doc> {
    (!doc.bending.is_empty()).then(|| Doc { bending: Vec::new(), ..doc.clone() })
}

/// Nearest projected branch polyline to `q` (only branch `only` when given).
fn nearest_curve(doc: &Doc, bs: &[Branch], scr: &Screen, q: DVec2, only: Option<u32>) -> Option<(u32, pick::PolylineHit)> {
    let mut best: Option<(u32, pick::PolylineHit)> = None;
    for (bi, b) in bs.iter().enumerate() {
        if only.is_some_and(|o| o as usize != bi) {
            continue;
        }
        let pts: Vec<Option<DVec2>> = b.nodes.iter().map(|&v| (scr.project)(doc.skel.nodes[v as usize])).collect();
        if let Some(h) = pick::nearest_on_polyline_2d(&pts, q) {
            if best.is_none_or(|x| h.distance < x.1.distance) {
                best = Some((bi as u32, h));
            }
        }
    }
    best
}
