//! Sheets collapsed to one curve (issue 12): thinning a flat part (an elephant's ear, a wing, a
//! plate) leaves the tree of its 2D medial axis, and a big head joins it through several
//! branches at once, so the ear becomes a fan of branches that wander along its rim. A cage puts
//! one tube on each branch; the ear wants one.
//!
//! At every branching node J, the subtrees hanging from J whose nodes are mostly on a sheet
//! (wider across the branch than [`super::refine::SHEET`] radii) and that point the same way
//! (within 60°, any angle when J lies on the sheet itself) and see each other through the solid
//! are one flat part: the one reaching farthest from J stays, the others go. Applied at every
//! branching node until nothing changes, a fan becomes one path. Scale-free (a ratio of widths
//! and an angle).

use super::reach;
use crate::Skeleton;
use cagelab_mesh::query::MeshQuery;

/// Collapses the sheet fans of the tree skeleton `s` (#N nodes with radii; a forest is handled
/// per component, cycles are left alone). Returns how many nodes were removed.
pub fn collapse_sheets(s: &mut Skeleton, q: &MeshQuery) -> usize {
    let n0 = s.nodes.len();
    let mut adj = s.adjacency();
    let mut sheet: Vec<Option<bool>> = vec![None; n0];
    // one change at a time, then look again: removing a fan changes the subtrees above it
    for _ in 0..64 {
        // the flags (8 rays a node) are kept across rounds, taken again only where a node's
        // degree changed (a branching node that lost a branch)
        for (i, f) in sheet.iter_mut().enumerate() {
            if f.is_none() {
                *f = Some(is_sheet_node(s, q, &adj, i));
            }
        }
        let flags: Vec<bool> = sheet.iter().map(|f| f.unwrap_or(false)).collect();
        let Some(remove) = one_fan(s, q, &adj, &flags) else { break };
        let keep: Vec<bool> = remove.iter().map(|&r| !r).collect();
        let degree: Vec<usize> = adj.iter().map(Vec::len).collect();
        let (old, kept): (Vec<usize>, Vec<Option<bool>>) =
            (0..keep.len()).filter(|&i| keep[i]).map(|i| (i, sheet[i])).unzip();
        super::keep_nodes(s, &keep);
        adj = s.adjacency();
        sheet = kept;
        for (k, &i) in old.iter().enumerate() {
            if adj[k].len() != degree[i] {
                sheet[k] = None;
            }
        }
    }
    n0 - s.nodes.len()
}

/// Whether node `i` of `s` (adjacency `adj`) lies on a sheet: the part across its branch is wider
/// than `SHEET` radii. Branching nodes have no branch direction and are not.
fn is_sheet_node(s: &Skeleton, q: &MeshQuery, adj: &[Vec<u32>], i: usize) -> bool {
    let Some(r) = s.radii.as_ref() else { return false };
    let t = match adj[i].len() {
        1 => s.nodes[i] - s.nodes[adj[i][0] as usize],
        2 => s.nodes[adj[i][1] as usize] - s.nodes[adj[i][0] as usize],
        _ => return false,
    };
    reach::half_width(q, s.nodes[i], t) > super::refine::SHEET * r[i].max(1e-300)
}

/// The subtrees hanging from branching node `j`, one per neighbour; `None` when a cycle runs
/// through `j` (not a tree there).
fn subtrees(s: &Skeleton, adj: &[Vec<u32>], sheet: &[bool], j: usize) -> Option<Vec<Sub>> {
    let (n, pj) = (s.nodes.len(), s.nodes[j]);
    let mut subs = Vec::new();
    for &w in &adj[j] {
        let mut nodes = vec![w as usize];
        let mut parent = vec![(w as usize, j)];
        let mut k = 0;
        while k < nodes.len() {
            let (u, pu) = parent[k];
            for &x in &adj[u] {
                let x = x as usize;
                if x == pu {
                    continue;
                }
                if x == j || nodes.len() > n {
                    return None;
                }
                nodes.push(x);
                parent.push((x, u));
            }
            k += 1;
        }
        let chain: Vec<usize> = nodes.iter().copied().filter(|&u| adj[u].len() <= 2).collect();
        let flat = chain.iter().filter(|&&u| sheet[u]).count();
        let far = *nodes.iter().max_by(|&&a, &&b| (s.nodes[a] - pj).length().total_cmp(&(s.nodes[b] - pj).length())).unwrap();
        subs.push(Sub { nodes, far, is_sheet: !chain.is_empty() && 2 * flat > chain.len() });
    }
    Some(subs)
}

/// The nodes to remove for the first sheet fan found in `s` (adjacency `adj`, sheet flags
/// `sheet`: #N), or `None`.
fn one_fan(s: &Skeleton, q: &MeshQuery, adj: &[Vec<u32>], sheet: &[bool]) -> Option<Vec<bool>> {
    let n = s.nodes.len();
    for j in 0..n {
        if adj[j].len() < 3 {
            continue;
        }
        let pj = s.nodes[j];
        let Some(subs) = subtrees(s, adj, sheet, j) else { continue };
        let mut sheets: Vec<usize> = (0..subs.len()).filter(|&k| subs[k].is_sheet).collect();
        // j inside the sheet (most of its neighbours are sheet nodes): its branches fan out in
        // the sheet's plane at any angle; j on a body: only branches heading the same way
        let inner = 2 * adj[j].iter().filter(|&&w| sheet[w as usize]).count() > adj[j].len();
        // farthest-reaching first: it heads its group
        let reach_of = |k: usize| (s.nodes[subs[k].far] - pj).length();
        sheets.sort_by(|&a, &b| reach_of(b).total_cmp(&reach_of(a)));
        let mut used = vec![false; sheets.len()];
        for a in 0..sheets.len() {
            if used[a] {
                continue;
            }
            used[a] = true;
            let head = sheets[a];
            let da = (s.nodes[subs[head].far] - pj).normalize_or_zero();
            let mut group = vec![head];
            for b in a + 1..sheets.len() {
                let k = sheets[b];
                let db = (s.nodes[subs[k].far] - pj).normalize_or_zero();
                if !used[b] && (inner || da.dot(db) > 0.5) && same_part(s, q, &subs[head].nodes, &subs[k].nodes) {
                    used[b] = true;
                    group.push(k);
                }
            }
            if group.len() < 2 {
                continue;
            }
            let mut remove = vec![false; n];
            for &k in &group[1..] {
                for &u in &subs[k].nodes {
                    remove[u] = true;
                }
            }
            return Some(remove);
        }
    }
    None
}

/// Whether the subtree nodes `b` lie in the same flat part as `a`: most of them see their nearest
/// node of `a` through the solid (two branches on one ear do; the two ears of a rabbit, side by
/// side, see each other across the air).
fn same_part(s: &Skeleton, q: &MeshQuery, a: &[usize], b: &[usize]) -> bool {
    let seen = b
        .iter()
        .filter(|&&u| {
            let p = s.nodes[u];
            let near = a.iter().map(|&v| s.nodes[v]).min_by(|x, y| (*x - p).length_squared().total_cmp(&(*y - p).length_squared()));
            near.is_some_and(|c| !q.segment_intersects(p, c))
        })
        .count();
    2 * seen > b.len()
}

/// A subtree hanging from a branching node.
struct Sub {
    /// its nodes (the neighbour of the branching node first), the one farthest from the
    /// branching node, whether most of its chain nodes are on a sheet
    nodes: Vec<usize>,
    far: usize,
    is_sheet: bool,
}
