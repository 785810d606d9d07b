//! One row of the issue-12 tip table, shared by `tests/auto_tips.rs` and `examples/auto_bench.rs`:
//! leaves, branching nodes, reference tips (tube / sheet, `cagelab_testkit::tips`), tips reached,
//! tip recall, leaf precision, suggested bending nodes (total, most on one branch, mean per leaf
//! branch).

use cagelab_mesh::query::MeshQuery;
use cagelab_skeleton::{bending, branches, Skeleton};
use cagelab_testkit::tips;
use glam::DVec3;

pub const HEADER: &str = "model         leaves branch   tips sheet reach  recall  precis  bend max/br mean/lf";

/// Leaf node positions of `s` (#L×3).
pub fn leaves(s: &Skeleton) -> Vec<DVec3> {
    let val = s.valences();
    (0..s.nodes.len()).filter(|&i| val[i] == 1).map(|i| s.nodes[i]).collect()
}

/// The row for skeleton `s` of `mesh` (query `q`) scored against `reference`, and the score.
pub fn row(name: &str, reference: &tips::Reference, q: &MeshQuery, s: &Skeleton) -> (String, tips::Score) {
    let sc = reference.score(&leaves(s));
    let (nl, nb) = branches::node_kinds(s);
    let bn = bending::suggest_inside(s, q, &Default::default()).unwrap();
    let bs = branches::branches(s);
    let val = s.valences();
    let mut per = vec![0usize; bs.len()];
    for n in &bn {
        per[n.branch as usize] += 1;
    }
    let leaf_br: Vec<usize> = (0..bs.len())
        .filter(|&b| val[bs[b].nodes[0] as usize] == 1 || val[*bs[b].nodes.last().unwrap() as usize] == 1)
        .collect();
    let mean_leaf = leaf_br.iter().map(|&b| per[b]).sum::<usize>() as f64 / leaf_br.len().max(1) as f64;
    let text = format!(
        "{:<13} {:>6} {:>6} {:>6} {:>5} {:>5} {:>6.0}% {:>6.0}% {:>5} {:>6} {:>7.1}",
        name,
        nl,
        nb,
        sc.tips,
        sc.sheets,
        sc.reached,
        100.0 * sc.recall(),
        100.0 * sc.precision(),
        bn.len(),
        per.iter().max().copied().unwrap_or(0),
        mean_leaf
    );
    (text, sc)
}
