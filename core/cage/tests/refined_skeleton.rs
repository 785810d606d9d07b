//! The base complex on the finer automatic skeleton (`refine: true`, the app's default): dinopet
//! and cow have a leaf branch whose only section is both its leaf cap and a loop of a branch
//! joint. The cap's triangulation and the joint must not both make a chord of that section (an
//! edge with four faces). Closedness, orientation, manifoldness and genus are recounted from the
//! polygons ([`common::assert_closed_manifold`]).
mod common;

use cagelab_cage::pipeline::{auto_skeleton, AutoOptions};
use cagelab_cage::{base_complex, proxy, ControlKind};
use cagelab_field::{Field, FieldOptions};
use cagelab_mesh::query::MeshQuery;
use cagelab_mesh::topology;
use cagelab_skeleton::bending;

/// The pipeline's first base complex (same proxy, stub-free skeleton, suggested bending nodes).
fn check(name: &str) {
    let mesh = common::load(name);
    let genus = topology::analyze(&mesh).genus.unwrap();
    let mut opts = AutoOptions::default();
    opts.skeleton.refine = true;
    let work = if mesh.num_faces() > opts.proxy_faces { proxy::decimate(&mesh, opts.proxy_faces) } else { mesh.clone() };
    let q = MeshQuery::new(&work);
    let skel = auto_skeleton(&work, &q, &opts).unwrap();
    let bn = bending::suggest_inside(&skel, &q, &opts.suggest).unwrap();
    let field = Field::build(&work, &skel, &FieldOptions::default(), &mut |_| {}).unwrap();
    let bc = match base_complex(&work, &skel, &field, &bn, &opts.base, &mut |_, _| {}) {
        Ok(bc) => bc,
        Err(e) => panic!("{name}: {e}"),
    };
    // the case this file is about: a leaf section alone on its branch, so it also joins a joint
    let lone_leaf = bc.control_nodes.iter().any(|c| {
        matches!(c.kind, ControlKind::Leaf(_)) && bc.control_nodes.iter().filter(|d| d.branch == c.branch).count() == 1
    });
    assert!(lone_leaf, "{name}: no leaf branch with a single section (the test no longer covers the case)");
    common::assert_closed_manifold(&bc, genus, name);
    common::assert_section_edges_in_cage(&bc, name);
}

#[test]
fn dinopet_refined_skeleton_base_complex_is_a_closed_manifold() {
    check("dinopet");
}

#[test]
fn cow_refined_skeleton_base_complex_is_a_closed_manifold() {
    check("cow");
}
