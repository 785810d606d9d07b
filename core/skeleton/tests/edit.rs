//! Skeleton edits: counts and connectivity after each edit follow from the definitions.

use cagelab_skeleton::{branches, edit, Skeleton};
use glam::DVec3;

fn star() -> Skeleton {
    // centre 0 with three arms: 0-1-2, 0-3, 0-4-5
    Skeleton {
        nodes: vec![DVec3::ZERO, DVec3::X, DVec3::new(2.0, 0.0, 0.0), DVec3::Y, DVec3::Z, DVec3::new(0.0, 0.0, 2.0)],
        edges: vec![[0, 1], [1, 2], [0, 3], [0, 4], [4, 5]],
        radii: Some(vec![1.0, 0.5, 0.25, 0.5, 0.5, 0.25]),
    }
}

#[test]
fn edits_keep_the_graph_consistent() {
    let s = star();
    // dissolving a chain node keeps the arm connected
    let d = edit::delete_node(&s, 1).unwrap();
    assert_eq!((d.nodes.len(), d.edges.len(), d.components().1), (5, 4, 1));
    d.validate().unwrap();
    // deleting the centre splits into three pieces
    let c = edit::delete_node(&s, 0).unwrap();
    assert_eq!((c.nodes.len(), c.edges.len(), c.components().1), (5, 2, 3));
    // deleting a branch removes its interior and its leaf
    let bs = branches::branches(&s);
    let arm = bs.iter().position(|b| b.nodes.contains(&5)).unwrap() as u32;
    let b = edit::delete_branch(&s, arm).unwrap();
    assert_eq!((b.nodes.len(), b.edges.len(), b.components().1), (4, 3, 1));
    assert_eq!(branches::node_kinds(&b), (2, 0));
    let single = bs.iter().position(|b| b.nodes.contains(&3)).unwrap() as u32;
    let b2 = edit::delete_branch(&s, single).unwrap();
    assert_eq!((b2.nodes.len(), b2.edges.len()), (5, 4));
    // insertion splits an edge, radius interpolated
    let (i, id) = edit::insert_on_edge(&s, 0, 0.25).unwrap();
    assert_eq!(i.nodes[id as usize], DVec3::new(0.25, 0.0, 0.0));
    assert_eq!(i.radii.as_ref().unwrap()[id as usize], 0.875);
    assert_eq!(i.edges.len(), 6);
    i.validate().unwrap();
    // move
    let m = edit::move_node(&s, 2, DVec3::new(3.0, 0.0, 0.0), None).unwrap();
    assert_eq!(m.nodes[2].x, 3.0);
    // bad ids / values are errors, not panics
    assert!(edit::delete_node(&s, 99).is_err());
    assert!(edit::delete_branch(&s, 99).is_err());
    assert!(edit::insert_on_edge(&s, 0, 1.0).is_err());
    assert!(edit::move_node(&s, 0, DVec3::NAN, None).is_err());
}

#[test]
fn outside_nodes_are_flagged() {
    let tet = cagelab_mesh::TriMesh::new(
        vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z],
        vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
    );
    let q = cagelab_mesh::query::MeshQuery::new(&tet);
    let s = Skeleton::new(vec![DVec3::splat(0.1), DVec3::splat(2.0)], vec![[0, 1]]);
    assert_eq!(edit::outside_nodes(&s, &q), vec![1]);
}
