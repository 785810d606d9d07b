//! Bad input gives a message, never a panic or a silently wrong field.
mod common;

use cagelab_field::{cross_section, Field, FieldError, FieldOptions, FieldWarning, TraceStatus};
use cagelab_mesh::{DVec3, TriMesh};
use cagelab_skeleton::Skeleton;

fn sphere() -> TriMesh {
    common::icosphere(DVec3::ZERO, 1.0, 3)
}
fn o() -> FieldOptions {
    FieldOptions { spacing: Some(0.1), ..Default::default() }
}

#[test]
fn empty_skeleton_and_empty_mesh_are_errors() {
    let e = Field::build(&sphere(), &Skeleton::default(), &o(), &mut |_| {}).err().unwrap();
    assert!(matches!(e, FieldError::Skeleton(_)), "{e}");
    println!("{e}");
    let s = Skeleton::new(vec![DVec3::ZERO], vec![]);
    let e = Field::build(&TriMesh::default(), &s, &o(), &mut |_| {}).err().unwrap();
    assert!(matches!(e, FieldError::Mesh(_)), "{e}");
    println!("{e}");
}

#[test]
fn skeleton_outside_is_an_error() {
    let s = Skeleton::new(vec![DVec3::new(5.0, 0.0, 0.0)], vec![]);
    let e = Field::build(&sphere(), &s, &o(), &mut |_| {}).err().unwrap();
    assert_eq!(e, FieldError::SkeletonOutside);
    println!("{e}");
}

#[test]
fn outside_nodes_are_moved_or_excluded_with_warnings() {
    // Node 2 outside, bone to node 1 inside: moved. Node 3 isolated outside: excluded.
    let s = Skeleton::new(
        vec![DVec3::new(0.2, 0.0, 0.0), DVec3::new(1.5, 0.0, 0.0), DVec3::new(0.0, 3.0, 0.0)],
        vec![[0, 1]],
    );
    let f = Field::build(&sphere(), &s, &o(), &mut |_| {}).unwrap();
    let w = f.warnings();
    println!("{:?}", w.iter().map(|w| w.to_string()).collect::<Vec<_>>());
    assert!(w.contains(&FieldWarning::NodesProjected(vec![1])));
    assert!(w.contains(&FieldWarning::NodesExcluded(vec![2])));
    assert!(w.contains(&FieldWarning::Disconnected(2)));
    assert_eq!(f.input_node(1), Some(1));
    let p = f.skeleton().nodes[1];
    assert!(p.length() < 1.0 && p.x > 0.2, "moved to {p:?}");
}

#[test]
fn open_mesh_and_degenerate_faces_warn_but_work() {
    let mut m = sphere();
    m.triangles.truncate(m.triangles.len() - 2); // a small hole
    let n = m.positions.len() as u32;
    m.positions.push(DVec3::new(0.3, 0.3, 0.3));
    m.triangles.push([0, 0, n]); // repeated index
    m.triangles.push([1, 2, 1]);
    let s = Skeleton::new(vec![DVec3::ZERO], vec![]);
    let f = Field::build(&m, &s, &o(), &mut |_| {}).unwrap();
    let w: Vec<String> = f.warnings().iter().map(|w| w.to_string()).collect();
    println!("{w:?}");
    assert!(f.warnings().iter().any(|w| matches!(w, FieldWarning::OpenMesh(_))));
    assert!(f.warnings().iter().any(|w| matches!(w, FieldWarning::DegenerateFaces(2))));
    let traces = cross_section::sample(&f, f.skeleton(), 0, 0.3, 20).unwrap();
    let reached = traces.iter().filter(|t| t.status == TraceStatus::Reached).count();
    assert!(reached >= 18, "{reached}");
    // Bad query arguments are errors.
    assert!(cross_section::sample(&f, f.skeleton(), 7, 0.2, 20).is_err());
    assert!(cross_section::sample(&f, f.skeleton(), 0, 1.5, 20).is_err());
    // A seed outside M does not trace.
    assert_eq!(f.trace(DVec3::new(3.0, 0.0, 0.0)).status, TraceStatus::LeftVolume);
    assert!(f.value(DVec3::new(30.0, 0.0, 0.0)).is_nan());
}
