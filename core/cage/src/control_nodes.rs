//! Control nodes (thesis §4.1.3): the bending nodes B and the leaves L, where the cage gets a
//! cross section; plus one section in the middle of every branch that joins two branching nodes
//! without a bending node (a tube needs at least one section between its two joints).
//!
//! A few more middles keep the cage a 2-manifold where the thesis is silent: a branch from a
//! branching node back to itself, or a second branch joining the same two branching nodes, gets
//! two sections (otherwise one joint would hold a section twice, or two joints would both weld
//! the same pair of sections); a closed loop with no branching node (a torus) gets three.

use crate::CageError;
use cagelab_skeleton::bending::BendingNode;
use cagelab_skeleton::branches::Branch;
use cagelab_skeleton::Skeleton;
use glam::DVec3;

/// Why a control node exists.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ControlKind {
    /// A leaf node of the skeleton (its id in the input skeleton).
    Leaf(u32),
    /// A bending node (its index in the bending list given).
    Bending(u32),
    /// Added in a branch with too few sections (see the module docs).
    Middle,
}

/// A control node: where a section is cut.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControlNode {
    pub kind: ControlKind,
    /// Branch id (index into `branches(skeleton)`) and arc-length fraction along it.
    pub branch: u32,
    pub t: f64,
    pub position: DVec3,
    /// Unit skeleton direction at the node, pointing towards increasing t (averaged over about
    /// one radius each way, so a jagged automatic skeleton gives a steady direction).
    pub tangent: DVec3,
}

impl ControlNode {
    /// "leaf node 12", "bending node 3 (branch 5, t 0.42)", "the middle of branch 5" (1-based ids).
    pub fn describe(&self) -> String {
        match self.kind {
            ControlKind::Leaf(v) => format!("leaf node {}", v + 1),
            ControlKind::Bending(i) => format!("bending node {} (branch {}, t {:.3})", i + 1, self.branch, self.t),
            ControlKind::Middle => format!("the middle of branch {} (t {:.3})", self.branch, self.t),
        }
    }
}

/// What lies at one end of a branch.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum End {
    Leaf(u32),
    Joint(u32),
    /// A closed loop of valence-2 nodes: the branch continues into its own start.
    Loop,
}

/// Control nodes of one branch, sorted by t, and its ends.
#[derive(Clone, Debug, PartialEq)]
pub struct BranchNodes {
    pub start: End,
    pub end: End,
    /// Indices into the control node list, sorted by t.
    pub nodes: Vec<u32>,
}

/// (#K control nodes, one [`BranchNodes`] per branch, warnings).
pub type ControlNodes = (Vec<ControlNode>, Vec<BranchNodes>, Vec<String>);

/// Control nodes of the whole skeleton: (#K nodes, one [`BranchNodes`] per branch, warnings).
///
/// * `s`: the skeleton (#N nodes) the bending nodes refer to; `bs` = `branches(s)`.
/// * `bending`: bending nodes (branch id, t); t is clamped to the branch, the cached position
///   is ignored (recomputed from `s`).
/// * `radius`: r(p), the max-ball radius, used to space and drop nodes.
/// * `min_gap`: a bending node closer than `min_gap·r` to a branch end with a leaf or branching
///   node is dropped with a warning naming it (its section would coincide with that node's).
pub fn control_nodes(
    s: &Skeleton,
    bs: &[Branch],
    bending: &[BendingNode],
    radius: &dyn Fn(DVec3) -> f64,
    min_gap: f64,
) -> Result<ControlNodes, CageError> {
    if bs.is_empty() {
        return Err(CageError::Skeleton("it has no branch (at least one edge is needed)".into()));
    }
    let val = s.valences();
    let mut warnings = Vec::new();
    let mut ts: Vec<Vec<(f64, ControlKind)>> = vec![Vec::new(); bs.len()];
    for (i, b) in bending.iter().enumerate() {
        let Some(br) = bs.get(b.branch as usize) else {
            return Err(CageError::Bending(format!(
                "bending node {} is on branch {}, but the skeleton has {} branches",
                i + 1,
                b.branch,
                bs.len()
            )));
        };
        if !b.t.is_finite() {
            return Err(CageError::Bending(format!("bending node {} has a position that is not a number", i + 1)));
        }
        let t = b.t.clamp(0.0, 1.0);
        let len = br.length();
        let p = br.point_at(s, t);
        let r = radius(p).max(0.0);
        let gap = min_gap * r;
        let near_start = !br.is_loop() && t * len <= gap;
        let near_end = !br.is_loop() && (1.0 - t) * len <= gap;
        if near_start || near_end {
            let v = if near_start { br.nodes[0] } else { *br.nodes.last().unwrap() };
            let what = if val[v as usize] == 1 { "leaf" } else { "branching" };
            warnings.push(format!(
                "bending node {} lies on {what} node {} (within {:.2} radii); ignored",
                i + 1,
                v + 1,
                min_gap
            ));
            continue;
        }
        ts[b.branch as usize].push((t, ControlKind::Bending(i as u32)));
    }
    let end_of = |v: u32, is_loop: bool| match val[v as usize] {
        1 => End::Leaf(v),
        2 if is_loop => End::Loop,
        _ => End::Joint(v),
    };
    let ends: Vec<(End, End)> = bs
        .iter()
        .map(|b| {
            let lp = b.is_loop() && val[b.nodes[0] as usize] == 2;
            (end_of(b.nodes[0], lp), end_of(*b.nodes.last().unwrap(), lp))
        })
        .collect();
    let mut seen_pairs: Vec<(u32, u32)> = Vec::new();
    for (bi, &(a, z)) in ends.iter().enumerate() {
        let list = &mut ts[bi];
        list.sort_by(|x, y| x.0.total_cmp(&y.0));
        list.dedup_by(|x, y| {
            let dup = (x.0 - y.0).abs() < 1e-9;
            if dup {
                warnings.push(format!("two bending nodes at the same place on branch {bi}; one kept"));
            }
            dup
        });
        let need = match (a, z) {
            (End::Loop, _) | (_, End::Loop) => 3,
            (End::Joint(u), End::Joint(w)) if u == w => 2,
            (End::Joint(u), End::Joint(w)) => {
                let key = (u.min(w), u.max(w));
                if seen_pairs.contains(&key) {
                    2
                } else {
                    seen_pairs.push(key);
                    1
                }
            }
            _ => 0,
        };
        let cyclic = matches!(a, End::Loop);
        if list.is_empty() && need > 0 {
            // evenly spaced (a loop: from t = 0)
            let k = if cyclic { need } else { need + 1 };
            for i in 0..need {
                let t = if cyclic { i as f64 / k as f64 } else { (i + 1) as f64 / k as f64 };
                list.push((t, ControlKind::Middle));
            }
        }
        while list.len() < need {
            let t = largest_gap_middle(list, cyclic);
            list.push((t, ControlKind::Middle));
            list.sort_by(|x, y| x.0.total_cmp(&y.0));
        }
        if let End::Leaf(v) = a {
            list.insert(0, (0.0, ControlKind::Leaf(v)));
        }
        if let End::Leaf(v) = z {
            list.push((1.0, ControlKind::Leaf(v)));
        }
    }
    let mut nodes = Vec::new();
    let mut per = Vec::new();
    for (bi, list) in ts.iter().enumerate() {
        let b = &bs[bi];
        let mut ids = Vec::new();
        for &(t, kind) in list {
            let position = b.point_at(s, t);
            ids.push(nodes.len() as u32);
            nodes.push(ControlNode { kind, branch: bi as u32, t, position, tangent: smooth_tangent(s, b, t, radius(position)) });
        }
        per.push(BranchNodes { start: ends[bi].0, end: ends[bi].1, nodes: ids });
    }
    Ok((nodes, per, warnings))
}

/// The middle of the largest gap between the sorted t's of `list` (and the ends 0, 1; on a
/// cyclic branch the gap across t = 0 counts too).
fn largest_gap_middle(list: &[(f64, ControlKind)], cyclic: bool) -> f64 {
    let mut t: Vec<f64> = list.iter().map(|x| x.0).collect();
    if t.is_empty() {
        return if cyclic { 0.0 } else { 0.5 };
    }
    if cyclic {
        t.push(t[0] + 1.0);
    } else {
        t.insert(0, 0.0);
        t.push(1.0);
    }
    let (k, _) = t.windows(2).enumerate().map(|(k, w)| (k, w[1] - w[0])).max_by(|a, b| a.1.total_cmp(&b.1)).unwrap();
    let m = 0.5 * (t[k] + t[k + 1]);
    if m >= 1.0 {
        m - 1.0
    } else {
        m
    }
}

/// Unit direction of branch `b` at t: the chord from t − δ to t + δ with δ about one local
/// radius of arc (clamped to the branch; wraps on a loop), else the local segment direction.
pub fn smooth_tangent(s: &Skeleton, b: &Branch, t: f64, r: f64) -> DVec3 {
    let len = b.length();
    if len <= 0.0 {
        return DVec3::Z;
    }
    let dt = (r.max(0.0) / len).clamp(1e-3, 0.25);
    let at = |u: f64| {
        if b.is_loop() {
            b.point_at(s, u.rem_euclid(1.0))
        } else {
            b.point_at(s, u.clamp(0.0, 1.0))
        }
    };
    let d = at(t + dt) - at(t - dt);
    d.try_normalize().unwrap_or_else(|| b.tangent_at(s, t).normalize_or(DVec3::Z))
}
