//! Automatic skeleton on analytic shapes: a torus keeps its loop, two boxes give two components
//! each spanning its bar, parts lying closer than a voxel keep their own branches, parts thinner
//! than a voxel end quickly and inside, small holes are tolerated.

use cagelab_mesh::query::MeshQuery;
use cagelab_mesh::TriMesh;
use cagelab_skeleton::{auto, branches};
use glam::DVec3;

/// Axis-aligned box [lo, hi], outward oriented.
fn boxed(lo: DVec3, hi: DVec3, base: u32, p: &mut Vec<DVec3>, t: &mut Vec<[u32; 3]>) {
    for k in 0..8 {
        p.push(DVec3::new(if k & 1 == 0 { lo.x } else { hi.x }, if k & 2 == 0 { lo.y } else { hi.y }, if k & 4 == 0 { lo.z } else { hi.z }));
    }
    for f in [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]] {
        t.push([base + f[0], base + f[1], base + f[2]]);
        t.push([base + f[0], base + f[2], base + f[3]]);
    }
}

#[test]
fn torus_keeps_its_loop() {
    let m = cagelab_testkit::shapes::torus(1.0, 0.3, 64, 24);
    let s = auto::skeletonize(&m, &Default::default(), &mut |_| {}).unwrap();
    let (_, comps) = s.components();
    assert_eq!(comps, 1);
    assert_eq!(s.edges.len() + comps - s.nodes.len(), 1, "one independent cycle (genus 1)");
    // the loop is the core circle: every node at distance ≈ R from the axis, z ≈ 0, r ≈ 0.3
    let q = MeshQuery::new(&m);
    for (i, p) in s.nodes.iter().enumerate() {
        let rho = (p.x * p.x + p.y * p.y).sqrt();
        assert!((rho - 1.0).abs() < 0.06 && p.z.abs() < 0.06, "node {i} at {p}");
        assert!(q.is_inside(*p));
    }
    assert_eq!(branches::node_kinds(&s).0, 0, "no leaves on a torus");
}

#[test]
fn two_boxes_give_two_components() {
    let (mut p, mut t) = (Vec::new(), Vec::new());
    boxed(DVec3::ZERO, DVec3::new(4.0, 1.0, 1.0), 0, &mut p, &mut t);
    boxed(DVec3::new(0.0, 3.0, 0.0), DVec3::new(4.0, 4.0, 1.0), 8, &mut p, &mut t);
    let m = TriMesh::new(p, t);
    let s = auto::skeletonize(&m, &Default::default(), &mut |_| {}).unwrap();
    assert_eq!(s.components().1, 2, "one skeleton component per mesh component");
    // each bar 4×1×1 gives a chain along x spanning most of its length, inside the bar
    let q = MeshQuery::new(&m);
    let (comp, _) = s.components();
    for c in 0..2u32 {
        let xs: Vec<f64> = s.nodes.iter().zip(&comp).filter(|(_, &k)| k == c).map(|(p, _)| p.x).collect();
        let span = xs.iter().cloned().fold(f64::NEG_INFINITY, f64::max) - xs.iter().cloned().fold(f64::INFINITY, f64::min);
        assert!(span >= 3.0, "component {c} spans {span}");
    }
    assert!(s.nodes.iter().all(|&p| q.is_inside(p)));
}

/// Every node and every edge (31 samples each) of `s` inside `q`'s mesh, by winding number.
fn assert_inside(s: &cagelab_skeleton::Skeleton, q: &MeshQuery, what: &str) {
    for (i, &p) in s.nodes.iter().enumerate() {
        assert!(q.is_inside(p) && q.distance(p) > 0.0, "{what}: node {i} at {p} is not inside");
    }
    for e in &s.edges {
        let (a, b) = (s.nodes[e[0] as usize], s.nodes[e[1] as usize]);
        for k in 1..32 {
            let p = a.lerp(b, k as f64 / 32.0);
            assert!(q.is_inside(p), "{what}: edge {e:?} leaves the mesh at {p}");
        }
    }
}

/// The automatic skeleton of `m` with default settings, checked: `components` components, every
/// node and edge inside.
fn skeleton_inside(m: &TriMesh, components: usize, what: &str) -> cagelab_skeleton::Skeleton {
    let q = MeshQuery::new(m);
    let s = auto::skeletonize_with(m, &q, &Default::default(), &mut |_| {}).unwrap();
    assert_eq!(s.components().1, components, "{what}: skeleton components");
    assert_inside(&s, &q, what);
    s
}

/// Two bars 3 × 1 × 1 stacked in y, a fifth of a voxel (at the default resolution) apart; with
/// `wall`, joined by a wall at the far end (x ∈ [2.6, 3]). Returns the mesh and the gap.
fn two_bars(wall: bool) -> (TriMesh, f64) {
    let gap = 0.2 * 3.0 / 96.0;
    let xs = cagelab_testkit::even(0.0, 3.0, 15);
    let c = cagelab_testkit::even(0.0, 1.0, 5);
    let mut ys = c.clone();
    ys.extend(c.iter().map(|y| y + 1.0 + gap));
    (cagelab_testkit::polycube(&xs, &ys, &c, |i, j, _| j != 5 || (wall && i >= 13)), gap)
}

#[test]
fn parts_lying_closer_than_a_voxel_keep_their_own_branches() {
    // two bars 3 × 1 × 1 stacked in y, a gap of a fifth of a voxel between them, joined only by
    // a wall at the far end (x ∈ [2.6, 3]): a hairpin. The voxels merge across the gap into one
    // 3 × 2 × 1 slab, which would thin to one curve through one bar; the skeleton must run
    // along each bar (through the wall), inside the mesh everywhere.
    let (m, gap) = two_bars(true);
    let s = skeleton_inside(&m, 1, "hairpin");
    for (bar, lo, hi) in [("lower", 0.0, 1.0), ("upper", 1.0 + gap, 2.0 + gap)] {
        let xs: Vec<f64> = s.nodes.iter().filter(|p| p.y > lo && p.y < hi).map(|p| p.x).collect();
        let span = xs.iter().cloned().fold(f64::NEG_INFINITY, f64::max) - xs.iter().cloned().fold(f64::INFINITY, f64::min);
        assert!(span >= 1.5, "{bar} bar: the skeleton spans {span} of its 3 units");
    }
}

#[test]
fn touching_meshes_give_one_skeleton_each() {
    // the same two bars without the wall: two mesh components a fifth of a voxel apart, one
    // voxel solid until the contact is opened. One skeleton component per mesh component.
    let (m, _) = two_bars(false);
    assert_eq!(cagelab_mesh::topology::analyze(&m).components, 2);
    skeleton_inside(&m, 2, "two touching bars");
}

#[test]
fn thin_parts_end_quickly_and_stay_inside() {
    // a unit box with a fin 0.3 voxel thick and a rod 0.6 × 0.6 voxels, both one unit long:
    // thinner than the voxels resolve. The skeleton must still come out, inside, in one piece.
    let h = 2.0 / 96.0;
    let xs = [0.0, 0.5, 0.5 + 0.6 * h, 1.0, 2.0];
    let ys = [0.0, 0.3, 0.3 + 0.3 * h, 0.7, 0.7 + 0.6 * h, 1.0];
    let zs = [0.0, 0.5, 0.5 + 0.6 * h, 1.0];
    // body: x < 1 (i ≤ 2); fin: x in [1, 2], y slab j = 1, all z; rod: x in [1, 2], j = 3, k = 1, i = 3
    let m = cagelab_testkit::polycube(&xs, &ys, &zs, |i, j, k| i <= 2 || (i == 3 && (j == 1 || (j == 3 && k == 1))));
    skeleton_inside(&m, 1, "box with a fin and a rod");
}

#[test]
fn small_holes_are_tolerated() {
    // spot with 12 triangles removed here and there (holes of one triangle each): the same kind
    // of skeleton as the closed mesh, every node inside the closed mesh
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/meshes/spot.obj");
    if !std::path::Path::new(path).exists() {
        panic!("test data missing: the test data is part of the repo (data/)");
    }
    let closed = cagelab_mesh::io::read_path(path).unwrap();
    let n = closed.num_faces();
    let drop: Vec<usize> = (0..12).map(|k| (k * 7919 + 123) % n).collect();
    let tris: Vec<[u32; 3]> = (0..n).filter(|f| !drop.contains(f)).map(|f| closed.triangles[f]).collect();
    let holed = TriMesh::new(closed.positions.clone(), tris);
    assert!(!cagelab_mesh::topology::analyze(&holed).closed);
    let a = auto::skeletonize(&closed, &Default::default(), &mut |_| {}).unwrap();
    let b = auto::skeletonize(&holed, &Default::default(), &mut |_| {}).unwrap();
    assert_eq!(b.components().1, 1);
    let (la, lb) = (branches::node_kinds(&a).0, branches::node_kinds(&b).0);
    assert!(lb >= 5 && lb.abs_diff(la) <= 1, "leaves: closed {la}, with holes {lb}");
    let q = MeshQuery::new(&closed);
    assert_inside(&b, &q, "spot with holes (checked against the closed mesh)");
}
