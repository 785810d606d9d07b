//! Local refinement (the ladder's last rung) splits edges without moving the surface: the cage
//! stays closed, oriented and manifold with the same volume, every new vertex lies on the old
//! surface, mirror pairs stay mirror images, and no self-intersection appears. The inflation's
//! face samples lie on the mesh and cover it at their spacing.

use cagelab_cage::inflate::test_points;
use cagelab_cage::refine::{split_edges, stuck_edges};
use cagelab_cage::validity::{self_intersections, Mirror};
use cagelab_cage::Cage;
use cagelab_mesh::query::MeshQuery;
use cagelab_mesh::{topology, DVec3};
use std::collections::HashMap;

/// Every directed edge once, its reverse present: closed, oriented, manifold (polygons as given).
fn assert_oriented_closed(c: &Cage) {
    let mut dir: HashMap<(u32, u32), usize> = HashMap::new();
    for p in &c.polygons {
        for k in 0..p.len() {
            *dir.entry((p[k], p[(k + 1) % p.len()])).or_default() += 1;
        }
    }
    for (&(u, v), &m) in &dir {
        assert_eq!(m, 1, "directed edge {u}→{v} used {m} times");
        assert!(dir.contains_key(&(v, u)), "edge {u}–{v} has one face");
    }
    let t = topology::analyze(&c.trimesh());
    assert!(t.closed && t.manifold && t.oriented && t.unreferenced_vertices == 0, "{t:?}");
}

/// The x-mirror of a cage symmetric about `x = x0`, by nearest reflected vertex.
fn x_mirror(c: &Cage, x0: f64) -> Mirror {
    let mi = Mirror { normal: DVec3::X, offset: x0, pairs: Vec::new() };
    let pairs = (0..c.positions.len())
        .filter_map(|i| {
            let m = mi.reflect(c.positions[i]);
            let j = (0..c.positions.len()).min_by(|&a, &b| (c.positions[a] - m).length().total_cmp(&(c.positions[b] - m).length()))?;
            (i <= j).then_some([i as u32, j as u32])
        })
        .collect();
    Mirror { pairs, ..mi }
}

fn check_split(cage: &Cage, mirror: &Mirror, edges: &[[u32; 2]], expect_added: usize) {
    let r = split_edges(cage, edges, Some(mirror));
    assert_eq!(r.added, expect_added, "vertices added");
    assert_eq!(r.cage.positions.len(), cage.positions.len() + expect_added);
    assert_oriented_closed(&r.cage);
    // Same surface: same volume, new vertices on the old surface, old vertices unmoved.
    let (v0, v1) = (cage.signed_volume(), r.cage.signed_volume());
    assert!((v0 - v1).abs() < 1e-12 * v0.abs(), "volume {v0} → {v1}");
    assert_eq!(&r.cage.positions[..cage.positions.len()], &cage.positions[..]);
    let old = cage.trimesh();
    let q = MeshQuery::new(&old);
    for p in &r.cage.positions[cage.positions.len()..] {
        assert!(q.closest_point(*p).distance < 1e-12, "new vertex {p} off the old surface");
    }
    assert!(self_intersections(&r.cage, None).is_empty(), "the split created a self-intersection");
    // Mirror: every new vertex paired, pairs are mirror images.
    let mi = r.mirror.expect("mirror kept");
    assert!(mi.error(&r.cage.positions) < 1e-12, "mirror error {}", mi.error(&r.cage.positions));
    for v in cage.positions.len()..r.cage.positions.len() {
        assert!(mi.pairs.iter().any(|p| p.contains(&(v as u32))), "new vertex {v} has no mirror partner");
    }
}

#[test]
fn cube_edges_split_in_place_with_their_mirrors() {
    let (p, f) = cagelab_testkit::cube_cage();
    let cage = Cage::new(p, f).unwrap();
    let mirror = x_mirror(&cage, 0.5);
    assert_eq!(mirror.pairs.len(), 4);
    // 0–2 (x = 0, a quad edge; its mirror 1–3 is split too), 0–1 (crosses the plane: its own
    // mirror, the midpoint is self-paired on it), 0–3 (the fan diagonal of quad 0,2,3,1).
    check_split(&cage, &mirror, &[[0, 2]], 2);
    check_split(&cage, &mirror, &[[0, 1]], 1);
    check_split(&cage, &mirror, &[[0, 3]], 1);
    check_split(&cage, &mirror, &[[0, 2], [1, 3], [0, 1], [0, 3]], 4);
    // Not an edge of the triangulation: nothing happens.
    let r = split_edges(&cage, &[[0, 7]], Some(&mirror));
    assert_eq!(r.added, 0);
    assert_eq!(r.cage, cage);
}

#[test]
fn icosphere_many_splits_stay_valid() {
    let s = cagelab_testkit::icosphere(1);
    let cage = Cage::new(s.positions.clone(), s.triangles.iter().map(|t| t.to_vec()).collect()).unwrap();
    let mirror = x_mirror(&cage, 0.0);
    assert!(mirror.error(&cage.positions) < 1e-9);
    // The longest edges of the triangles nearest a few points, as the ladder picks them.
    let pts = [DVec3::new(0.9, 0.1, 0.2), DVec3::new(-0.2, 0.8, -0.5), DVec3::new(0.0, -1.0, 0.1)];
    let edges = stuck_edges(&cage, Some(&mirror), &[0, 5, 17], &pts, 16);
    assert!(!edges.is_empty() && edges.len() <= 6);
    let r = split_edges(&cage, &edges, Some(&mirror));
    assert!(r.added >= edges.len(), "{} added for {} edges (mirrors add more)", r.added, edges.len());
    assert_oriented_closed(&r.cage);
    assert!(self_intersections(&r.cage, None).is_empty());
    assert!(r.mirror.unwrap().error(&r.cage.positions) < 1e-9);
    // Twice more on the result: still fine.
    let again = split_edges(&r.cage, &stuck_edges(&r.cage, None, &[1, 2, 3], &pts, 16), None);
    assert_oriented_closed(&again.cage);
    assert!((again.cage.signed_volume() - cage.signed_volume()).abs() < 1e-12);
}

#[test]
fn face_samples_lie_on_the_mesh_and_cover_it() {
    // A coarse mesh (an octahedron-like icosphere level 0) with large faces.
    let m = cagelab_testkit::icosphere(0);
    let spacing = 0.05;
    let pts = test_points(&m, spacing);
    assert_eq!(&pts[..m.positions.len()], &m.positions[..], "vertices first, in order");
    assert!(pts.len() > 10 * m.positions.len(), "{} points", pts.len());
    let q = MeshQuery::new(&m);
    for p in &pts {
        assert!(q.closest_point(*p).distance < 1e-12);
    }
    // Any point of any face is within the spacing of a test point.
    let h = spacing * m.bbox_diagonal();
    for (k, t) in m.triangles.iter().enumerate() {
        let [a, b, c] = t.map(|v| m.positions[v as usize]);
        let (u, v) = (((k * 37) % 11) as f64 / 11.0, ((k * 53) % 7) as f64 / 7.0);
        let x = if u + v <= 1.0 { a + (b - a) * u + (c - a) * v } else { a + (b - a) * (1.0 - u) + (c - a) * (1.0 - v) };
        let near = pts.iter().map(|p| (*p - x).length()).fold(f64::INFINITY, f64::min);
        assert!(near <= h, "a face point is {near} from the samples (spacing {h})");
    }
    // No samples on a mesh finer than the spacing.
    let fine = cagelab_testkit::icosphere(4);
    assert_eq!(test_points(&fine, spacing).len(), fine.positions.len());
}
