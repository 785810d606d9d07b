//! The Skeleton edit tool's pure functions (core/edit/src/skeleton_edit.rs): each edit returns a
//! new document and leaves its input alone (the app's undo keeps the input), on a "T" skeleton
//! inside a box, seen by an orthographic front camera.

use cagelab_edit::skeleton_draw::{self, Look};
use cagelab_edit::skeleton_edit::{add_bending, clear_bending, Character, Doc, Item, Screen, SubMode, Tool};
use cagelab_mesh::TriMesh;
use cagelab_skeleton::bending::SuggestOptions;
use cagelab_skeleton::{branches, Skeleton};
use glam::{DVec2, DVec3};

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

fn branch_with(doc: &Doc, node: u32) -> u32 {
    doc.branches().iter().position(|b| b.nodes.contains(&node)).unwrap() as u32
}

/// A click (press and release without moving) at `q`: the release.
fn click(tool: &Tool, doc: &Doc, q: DVec2, ctrl: bool, alt: bool, selected: Option<Item>) -> cagelab_edit::skeleton_edit::Released {
    ortho(|s| {
        let p = tool.press(doc, s, q, 8.0, ctrl, alt).expect("something under the cursor");
        tool.release(doc, &p, selected)
    })
}

#[test]
fn click_on_a_curve_adds_a_bending_node_at_the_nearest_branch_point_and_leaves_the_input_alone() {
    let ch = Character::new(box_mesh());
    let tool = Tool { character: Some(&ch), sub: SubMode::Bending };
    let doc = Doc::new(tee(), &[], None, Some(&ch));
    let before = doc.clone();
    // 5 px below the +x arm at x = 1.5
    let r = click(&tool, &doc, px(1.5, 0.0) + DVec2::new(0.0, 5.0), false, false, None);
    assert_eq!(r.what, "added");
    assert_eq!(doc, before, "the input document is what undo gives back");
    let d = r.doc.unwrap();
    let n = d.bending[0];
    assert!((n.position - DVec3::new(1.5, 0.0, 0.0)).length() < 1e-9);
    let bs = d.branches();
    assert!((bs[n.branch as usize].point_at(&d.skel, n.t) - n.position).length() < 1e-9);
    assert!((n.t - 0.75).abs() < 1e-9 || (n.t - 0.25).abs() < 1e-9, "arc fraction on a 2-long arm: {}", n.t);
    // too far from any curve: no press (the caller orbits)
    ortho(|s| assert!(tool.press(&d, s, px(1.5, 0.5), 8.0, false, false).is_none()));
}

#[test]
fn click_on_a_bending_node_removes_it_and_clears_the_selection() {
    let tool = Tool { character: None, sub: SubMode::Bending };
    let doc = add_bending(&Doc::new(tee(), &[], None, None), branch_with(&Doc::new(tee(), &[], None, None), 6), 0.5).unwrap();
    let at = doc.bending[0].position;
    let r = click(&tool, &doc, px(at.x, at.y) + DVec2::new(2.0, 0.0), false, false, Some(Item::Node(0)));
    assert_eq!(r.what, "removed");
    assert!(r.doc.unwrap().bending.is_empty());
    assert_eq!(r.selected, None);
    assert_eq!(doc.bending.len(), 1, "input kept");
}

#[test]
fn dragging_a_bending_node_slides_it_along_its_own_branch_from_the_document_at_the_press() {
    let tool = Tool { character: None, sub: SubMode::Bending };
    let d0 = Doc::new(tee(), &[], None, None);
    let start = add_bending(&d0, branch_with(&d0, 6), 0.5).unwrap();
    let before = start.bending[0];
    let (last, rel) = ortho(|s| {
        let mut p = tool.press(&start, s, (s.project)(before.position).unwrap(), 8.0, false, false).unwrap();
        // under 3 px: still a click
        assert_eq!(tool.drag(&start, &mut p, s, (s.project)(before.position).unwrap() + DVec2::new(1.0, 0.0), None).doc, None);
        assert!(!p.moved);
        // a first step, then the one that counts: each computed from the document at the press
        let first = tool.drag(&start, &mut p, s, px(0.4, 1.2), None).doc.unwrap();
        assert!(p.moved);
        let last = tool.drag(&first, &mut p, s, px(0.4, 1.8), None).doc.unwrap();
        let again = tool.drag(&start, &mut p, s, px(0.4, 1.8), None).doc.unwrap();
        // drag to the right of the +y arm at height 1.8: the node follows the arm, not the cursor
        assert_eq!(last.bending, again.bending);
        let rel = tool.release(&last, &p, None);
        (last, rel)
    });
    assert_eq!(rel.what, "slid");
    let n = rel.doc.unwrap().bending[0];
    assert_eq!(n.branch, before.branch);
    assert!((n.position - DVec3::new(0.0, 1.8, 0.0)).length() < 1e-9, "{:?}", n.position);
    assert_eq!(last.bending[0], n);
    assert_eq!(start.bending[0], before, "the press's document is kept for undo");
}

#[test]
fn a_node_dragged_outside_is_flagged_keeps_its_depth_and_its_radius_follows() {
    let ch = Character::new(box_mesh());
    let tool = Tool { character: Some(&ch), sub: SubMode::Bending };
    let start = Doc::new(tee(), &[], None, Some(&ch));
    assert_eq!(start.outside_count(), 0);
    let rel = ortho(|s| {
        let mut p = tool.press(&start, s, px(2.0, 0.0), 8.0, false, false).unwrap();
        let mid = tool.drag(&start, &mut p, s, px(2.5, 0.0), None);
        assert_eq!(mid.doc.as_ref().unwrap().outside_count(), 0, "still inside the box");
        assert_eq!(mid.selected, Some(Item::Node(4)), "a dragged node is the selection");
        let end = tool.drag(&start, &mut p, s, px(4.0, 0.5), None).doc.unwrap();
        tool.release(&end, &p, None)
    });
    assert_eq!(rel.what, "moved");
    let d = rel.doc.unwrap();
    assert_eq!(d.skel.nodes[4], DVec3::new(4.0, 0.5, 0.0));
    assert_eq!(d.outside_count(), 1);
    assert!(d.outside[4]);
    // the distance to the box from (4, 0.5, 0) is 1
    assert!((d.skel.radii.as_ref().unwrap()[4] - 1.0).abs() < 1e-9);
    assert_eq!(start.outside_count(), 0);
}

#[test]
fn outside_flags_survive_topology_edits_and_an_inserted_node_is_tested() {
    let ch = Character::new(box_mesh());
    let tool = Tool { character: Some(&ch), sub: SubMode::Bending };
    let mut s = tee();
    s.nodes[6] = DVec3::new(0.0, 4.0, 0.0); // the +y tip sticks out of the box
    let d0 = Doc::new(s, &[], None, Some(&ch));
    assert_eq!(d0.outside, vec![false, false, false, false, false, false, true]);
    let d1 = tool.delete_node(&d0, 1).unwrap(); // dissolve a −x node: ids shift down by one
    assert_eq!(d1.outside_count(), 1);
    assert!(d1.outside[5]);
    // Ctrl+click the edge into the tip beyond the box (y = 3.5): an inserted node, outside
    let r = click(&tool, &d1, px(0.0, 3.5), true, false, None);
    assert_eq!(r.what, "inserted");
    let d2 = r.doc.unwrap();
    assert_eq!(d2.outside_count(), 2);
    assert_eq!(r.selected, Some(Item::Node(d2.skel.nodes.len() as u32 - 1)));
    assert_eq!(d0.outside, vec![false, false, false, false, false, false, true]);
}

#[test]
fn a_bending_node_follows_a_moved_node_of_its_branch() {
    let tool = Tool { character: None, sub: SubMode::Bending };
    let d0 = Doc::new(tee(), &[], None, None);
    let start = add_bending(&d0, branch_with(&d0, 4), 0.75).unwrap(); // (1.5, 0, 0) or (0.5, 0, 0)
    let p0 = start.bending[0].position;
    let d = ortho(|s| {
        let mut p = tool.press(&start, s, px(2.0, 0.0), 8.0, false, false).unwrap();
        let end = tool.drag(&start, &mut p, s, px(2.0, 1.0), None).doc.unwrap();
        tool.release(&end, &p, None).doc.unwrap()
    });
    let p1 = d.bending[0].position;
    if (p0 - DVec3::new(1.5, 0.0, 0.0)).length() < 1e-9 {
        assert!((p1 - DVec3::new(1.5, 0.5, 0.0)).length() < 1e-9, "{p1:?}");
    } else {
        assert!((p1 - p0).length() < 1e-9, "the other edge did not move");
    }
}

#[test]
fn in_the_nodes_sub_mode_a_click_selects_a_branch_and_deleting_it_drops_a_leaf_and_its_bending_nodes() {
    let tool = Tool { character: None, sub: SubMode::Nodes };
    let d0 = Doc::new(tee(), &[], None, None);
    let by = branch_with(&d0, 6);
    let doc = add_bending(&d0, by, 0.5).unwrap();
    let r = click(&tool, &doc, px(0.0, 1.5) + DVec2::new(3.0, 0.0), false, false, None);
    assert_eq!((r.what, r.doc.is_none()), ("selected", true));
    assert_eq!(r.selected, Some(Item::Branch(by)));
    let leaves = |d: &Doc| branches::node_kinds(&d.skel).0;
    let (d, what) = tool.delete_selected(&doc, r.selected).unwrap().unwrap();
    assert_eq!(what, "branch");
    assert_eq!((leaves(&doc), leaves(&d)), (3, 2));
    assert!(d.bending.is_empty());
    assert_eq!(d.skel.nodes.len(), 5);
    assert_eq!(tool.delete_branch_of(&doc, Some(Item::Node(6))).unwrap().unwrap(), d, "the branch through a selected node");
    assert_eq!(tool.delete_selected(&doc, None), Ok(None), "nothing selected: no step");
}

#[test]
fn alt_click_selects_a_branch_and_a_ctrl_click_inserted_node_dissolves_again() {
    let tool = Tool { character: None, sub: SubMode::Bending };
    let doc = Doc::new(tee(), &[], None, None);
    let r = click(&tool, &doc, px(-1.5, 0.0), false, true, None);
    assert_eq!(r.selected, Some(Item::Branch(branch_with(&doc, 2))));
    let r = click(&tool, &doc, px(-1.5, 0.0), true, false, None);
    let d = r.doc.unwrap();
    assert_eq!(d.skel.nodes.len(), 8);
    assert!((d.skel.nodes[7] - DVec3::new(-1.5, 0.0, 0.0)).length() < 1e-9);
    assert_eq!(r.selected, Some(Item::Node(7)));
    assert_eq!(d.branches().len(), 3, "same branches");
    let (d2, what) = tool.delete_selected(&d, r.selected).unwrap().unwrap();
    assert_eq!(what, "node");
    assert_eq!(d2.skel.nodes.len(), 7);
    assert_eq!(d2.branches().len(), 3);
}

#[test]
fn a_bad_edit_is_an_error_and_the_document_stays() {
    let tool = Tool { character: None, sub: SubMode::Bending };
    let doc = Doc::new(tee(), &[], None, None);
    let e = tool.delete_selected(&doc, Some(Item::Node(99))).unwrap_err();
    assert!(!e.is_empty());
    assert!(tool.delete_branch(&doc, 42).is_err());
    assert_eq!(add_bending(&doc, 42, 0.5), None);
    assert_eq!(tool.delete_selected(&doc, Some(Item::Bending(0))), Ok(None), "no such bending node");
}

#[test]
fn suggest_replaces_the_set_and_clear_empties_it() {
    // a branch whose radius narrows sharply half way: one suggestion near the neck
    let n = 41;
    let nodes: Vec<DVec3> = (0..n).map(|i| DVec3::new(i as f64 * 0.1, 0.0, 0.0)).collect();
    let edges = (1..n as u32).map(|i| [i - 1, i]).collect();
    let mut s = Skeleton::new(nodes, edges);
    s.radii = Some((0..n).map(|i| if i < 20 { 0.4 } else { 0.15 }).collect());
    let tool = Tool { character: None, sub: SubMode::Bending };
    let manual = add_bending(&Doc::new(s, &[], None, None), 0, 0.1).unwrap();
    let d = tool.suggest(&manual, &SuggestOptions { smoothing: 0.5, ..Default::default() }).unwrap();
    assert!(!d.bending.is_empty());
    assert!(d.bending.iter().any(|b| (b.position.x - 2.0).abs() < 0.5), "{:?}", d.bending);
    assert_eq!(manual.bending.len(), 1, "the manual node is what undo gives back");
    let cleared = clear_bending(&d).unwrap();
    assert!(cleared.bending.is_empty());
    assert_eq!(cleared.skel, d.skel);
    assert_eq!(clear_bending(&cleared), None, "nothing to clear: no step");
}

#[test]
fn a_document_keeps_valid_branch_positions_and_readdresses_the_others() {
    let d0 = Doc::new(tee(), &[], None, None);
    let good = add_bending(&d0, branch_with(&d0, 6), 0.25).unwrap().bending[0];
    let mut bad = good;
    bad.branch = 17; // a branch that does not exist: found again from the position
    let d = Doc::new(tee(), &[bad, good], None, None);
    assert_eq!(d.bending.len(), 2);
    assert!(d.bending.contains(&good), "a fitting (branch, t) is kept as given");
    for n in &d.bending {
        assert_eq!(n.branch, good.branch);
        assert!((n.position - good.position).length() < 1e-9 && (n.t - good.t).abs() < 1e-9);
    }
    // flags of the wrong length are tested again (no character: none outside)
    assert_eq!(Doc::new(tee(), &[], Some(vec![true]), None).outside, vec![false; 7]);
}

#[test]
fn draw_buffers_follow_the_look() {
    let d0 = Doc::new(tee(), &[], None, None);
    let doc = add_bending(&d0, 0, 0.5).unwrap();
    let bs = doc.branches();
    let plain = Look::default();
    let (v, i) = skeleton_draw::line_buffers(&doc, &bs, &plain);
    assert_eq!((v.len(), i.len()), (6 * 12, 12), "two vertices of 6 floats per edge");
    // three leaves, one branching node, one bending node; valence-2 nodes only in the Nodes mode
    assert_eq!(skeleton_draw::sphere_instances(&doc, 0.1, &plain).len(), 5 * 8);
    assert_eq!(skeleton_draw::sphere_instances(&doc, 0.1, &Look { all_nodes: true, ..plain }).len(), 8 * 8);
    let sel = Look { selected: Some(Item::Branch(0)), hover: Some(Item::Node(0)), ..plain };
    let (v2, _) = skeleton_draw::line_buffers(&doc, &bs, &sel);
    let cyan = v2.chunks_exact(6).filter(|c| c[3] == 0.1 && c[5] == 1.0).count();
    assert_eq!(cyan, 2 * (bs[0].nodes.len() - 1), "the selected branch's edges are cyan");
    assert_eq!(skeleton_draw::highlight_instances(&doc, 0.1, &sel).len(), 8, "a node hovered; a branch has no sphere");
}
