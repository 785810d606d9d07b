//! Queries on awkward input: empty mesh, one triangle, zero-area faces, duplicate vertices,
//! open meshes, query points exactly on vertices / edges / faces, bad indices, NaN. Nothing may
//! panic and, for finite input, nothing may be NaN.

use cagelab_mesh::query::{naive, MeshQuery};
use cagelab_mesh::{io, DVec3, TriMesh};

fn cube() -> TriMesh {
    let p = |i: usize| DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64);
    let quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
    let mut t = Vec::new();
    for q in quads {
        t.push([q[0], q[1], q[2]]);
        t.push([q[0], q[2], q[3]]);
    }
    TriMesh::new((0..8).map(p).collect(), t)
}

fn probe_points() -> Vec<DVec3> {
    let mut v = Vec::new();
    for i in 0..7 {
        for j in 0..7 {
            for k in 0..7 {
                v.push(DVec3::new(i as f64, j as f64, k as f64) * 0.25 - 0.25);
            }
        }
    }
    v
}

/// Every query at every point is finite (or the documented ∞) and does not panic.
fn all_finite(q: &MeshQuery, pts: &[DVec3]) {
    for &p in pts {
        let c = q.closest_point(p);
        assert!(c.distance.is_finite() && c.point.is_finite(), "closest at {p:?}: {c:?}");
        assert!(q.winding_number(p).is_finite(), "winding at {p:?}");
        assert!(q.winding_number_exact(p).is_finite());
        assert!(q.signed_distance(p).is_finite());
        let _ = q.ray_hit(p, DVec3::new(0.3, 0.2, 1.0), f64::INFINITY);
        let _ = q.segment_intersects(p, p + DVec3::ONE);
        let _ = q.triangles_intersecting_box(p - 0.1, p + 0.1);
        let _ = q.closest_point_within(p, 0.1);
    }
}

#[test]
fn empty_mesh_answers_infinity_and_zero() {
    for m in [TriMesh::default(), TriMesh::new(vec![DVec3::ONE], vec![])] {
        let q = MeshQuery::new(&m);
        let p = DVec3::new(0.1, 0.2, 0.3);
        assert_eq!(q.distance(p), f64::INFINITY);
        assert_eq!(q.closest_point(p).face, u32::MAX);
        assert_eq!(q.signed_distance(p), f64::INFINITY);
        assert_eq!(q.winding_number(p), 0.0);
        assert_eq!(q.winding_numbers(&[p, p]), vec![0.0, 0.0]);
        assert!(!q.is_inside(p));
        assert!(q.ray_hit(p, DVec3::X, f64::INFINITY).is_none());
        assert!(!q.segment_intersects(p, -p));
        assert!(q.closest_point_within(p, 1e9).is_none());
        assert!(q.triangles_intersecting_box(DVec3::splat(-1e9), DVec3::splat(1e9)).is_empty());
    }
}

#[test]
fn single_triangle() {
    let m = TriMesh::new(vec![DVec3::ZERO, DVec3::X, DVec3::Y], vec![[0, 1, 2]]);
    let q = MeshQuery::new(&m);
    // Above the interior: distance is the height, closest point the foot.
    let c = q.closest_point(DVec3::new(0.2, 0.3, -0.7));
    assert!((c.distance - 0.7).abs() < 1e-15 && (c.point - DVec3::new(0.2, 0.3, 0.0)).length() < 1e-15);
    // Beyond the hypotenuse: distance to the line x + y = 1.
    let c = q.closest_point(DVec3::new(1.0, 1.0, 0.0));
    assert!((c.distance - 0.5f64.sqrt()).abs() < 1e-15);
    // Winding number of one triangle is its solid angle / 4π, within ±½, 0 in its plane.
    // In front of the face (normal side, "outside") −½, behind it +½.
    assert!(q.winding_number(DVec3::new(0.2, 0.2, 1e-9)) < -0.49);
    assert!(q.winding_number(DVec3::new(0.2, 0.2, -1e-9)) > 0.49);
    assert_eq!(q.winding_number(DVec3::new(0.2, 0.2, 0.0)), 0.0);
    assert_eq!(q.winding_number(DVec3::new(3.0, 2.0, 0.0)), 0.0);
    let h = q.ray_hit(DVec3::new(0.25, 0.25, 2.0), DVec3::new(0.0, 0.0, -4.0), 1.0).unwrap();
    assert!((h.t - 0.5).abs() < 1e-15 && h.face == 0);
    all_finite(&q, &probe_points());
}

#[test]
fn zero_area_faces_change_nothing() {
    let mut m = cube();
    let base = MeshQuery::new(&m);
    // Point-like, collinear (repeated and distinct corners), some on the surface.
    let n = m.positions.len() as u32;
    m.positions.extend([
        DVec3::new(0.5, 0.5, 1.0),
        DVec3::new(0.25, 0.5, 0.5),
        DVec3::new(0.75, 0.5, 0.5),
        DVec3::new(0.5, 0.5, 0.5),
    ]);
    m.triangles.extend([[0, 0, 0], [0, 1, 1], [n, n, n], [n + 1, n + 2, n + 1], [n + 1, n + 3, n + 2], [4, 5, 5]]);
    let q = MeshQuery::new(&m);
    let pts = probe_points();
    all_finite(&q, &pts);
    for &p in &pts {
        let inner = (p - DVec3::new(0.5, 0.5, 0.5)).abs().max_element();
        // The degenerate faces inside the cube (segment y = 0.5, z = 0.5) may be the closest.
        let seg_d = {
            let a = DVec3::new(0.25, 0.5, 0.5);
            let b = DVec3::new(0.75, 0.5, 0.5);
            let t = ((p - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
            (p - (a + (b - a) * t)).length()
        };
        let want = base.distance(p).min(seg_d);
        assert!((q.distance(p) - want).abs() < 1e-12, "p={p:?}: {} vs {want}", q.distance(p));
        assert!((q.distance(p) - naive::closest_point(&m, p).distance).abs() < 1e-12);
        assert!((q.winding_number_exact(p) - base.winding_number_exact(p)).abs() < 1e-12, "at {p:?}");
        assert!((q.winding_number(p) - base.winding_number_exact(p)).abs() < 1e-2, "fast at {p:?}");
        if (inner - 0.5).abs() > 1e-9 {
            assert_eq!(q.is_inside(p), inner < 0.5);
        }
    }
}

#[test]
fn duplicate_vertices_give_the_welded_answers() {
    // Every face gets its own three vertices (an unwelded "soup" of the same cube).
    let c = cube();
    let mut soup = TriMesh::default();
    for f in 0..c.num_faces() {
        let k = soup.positions.len() as u32;
        soup.positions.extend(c.tri(f));
        soup.triangles.push([k, k + 1, k + 2]);
    }
    let (a, b) = (MeshQuery::new(&c), MeshQuery::new(&soup));
    for p in probe_points() {
        assert_eq!(a.distance(p), b.distance(p));
        assert!((a.winding_number(p) - b.winding_number(p)).abs() < 1e-12);
    }
}

#[test]
fn open_mesh_is_finite_and_half_open_cube_winding_is_fractional() {
    let mut m = cube();
    m.triangles.truncate(10); // drop the x = 1 face
    let q = MeshQuery::new(&m);
    all_finite(&q, &probe_points());
    // Centre of the missing face: the open cube subtends 5/6 of the sphere… seen from the centre.
    let w = q.winding_number_exact(DVec3::splat(0.5));
    assert!((w - 5.0 / 6.0).abs() < 1e-12, "{w}");
    assert!((q.winding_number(DVec3::splat(0.5)) - w).abs() < 1e-3);
}

#[test]
fn points_exactly_on_vertices_edges_and_faces_of_a_real_mesh() {
    let path = format!("{}/../../data/meshes/homer_simple.obj", env!("CARGO_MANIFEST_DIR"));
    if !std::path::Path::new(&path).exists() {
        panic!("test data missing; the test data is part of the repo (data/)");
    }
    let m = io::read_path(&path).unwrap();
    let q = MeshQuery::new(&m);
    let mut pts = m.positions.clone();
    for f in 0..m.num_faces() {
        let [a, b, c] = m.tri(f);
        pts.extend([(a + b) * 0.5, (a + b + c) / 3.0, a * 0.2 + b * 0.3 + c * 0.5]);
    }
    for &p in &pts {
        let d = q.distance(p);
        assert!(d < 1e-12 * m.bbox_diagonal(), "on-surface point at distance {d}");
        let w = q.winding_number(p);
        let we = q.winding_number_exact(p);
        // On the surface the winding number is the local interior solid-angle fraction (faces
        // through p count 0); the fast one keeps its far-field error.
        assert!(w.is_finite() && we.is_finite() && (-1e-9..=1.0 + 1e-9).contains(&we), "exact {we}");
        assert!((w - we).abs() < 2e-2, "fast {w} exact {we}");
        assert!(q.signed_distance(p).abs() < 1e-12);
        assert!(q.closest_point_within(p, 0.0).is_some() || d > 0.0);
    }
    for &v in &m.positions {
        assert_eq!(q.distance(v), 0.0);
    }
}

#[test]
fn bad_indices_and_non_finite_input_do_not_panic() {
    let mut m = cube();
    m.triangles.push([0, 1, 99]); // out of range: ignored
    m.positions.push(DVec3::new(f64::NAN, 0.0, 0.0));
    m.triangles.push([0, 1, 8]); // NaN corner: ignored
    let q = MeshQuery::new(&m);
    let base = MeshQuery::new(&cube());
    for p in probe_points() {
        assert_eq!(q.distance(p), base.distance(p));
        assert_eq!(q.winding_number(p), base.winding_number(p));
    }
    // NaN / infinite query input: no panic.
    for p in [DVec3::NAN, DVec3::INFINITY, DVec3::new(0.5, f64::NEG_INFINITY, 0.5)] {
        let _ = q.closest_point(p);
        let _ = q.winding_number(p);
        let _ = q.ray_hit(p, DVec3::X, 1.0);
        let _ = q.ray_hit(DVec3::splat(0.5), p, 1.0);
        let _ = q.triangles_intersecting_box(p, DVec3::ONE);
        let _ = q.closest_point_within(DVec3::ZERO, p.x);
    }
    assert!(q.ray_hit(DVec3::splat(0.5), DVec3::ZERO, 1.0).is_none());
}

#[test]
fn many_identical_triangles_build_a_bounded_tree() {
    // 20 000 copies of one triangle: no centroid spread, so every split is a median split.
    let m = TriMesh::new(vec![DVec3::ZERO, DVec3::X, DVec3::Y], vec![[0, 1, 2]; 20_000]);
    let q = MeshQuery::new(&m);
    assert!((q.distance(DVec3::new(0.2, 0.2, 0.5)) - 0.5).abs() < 1e-15);
    let w = q.winding_number(DVec3::new(0.2, 0.2, 1.0));
    let one = naive::winding_number(&TriMesh::new(m.positions.clone(), vec![[0, 1, 2]]), DVec3::new(0.2, 0.2, 1.0));
    assert!((w - 20_000.0 * one).abs() < 1e-6 * 20_000.0);
    assert!(q.ray_hit(DVec3::new(0.2, 0.2, 1.0), -DVec3::Z, 2.0).is_some());
}
