//! Accelerated queries (BVH) against the O(F) brute force of `query::naive` on the shared meshes.

use cagelab_mesh::query::{naive, tri_box_overlap, MeshQuery};
use cagelab_mesh::{DVec3, TriMesh};

mod common;
use common::{Rng, load};

/// `n` points in the bbox grown by 20%, plus `n` points just off the surface (face centroids and
/// vertices moved by ±1e-4..1e-2 of the diagonal) and some exactly on vertices.
fn sample_points(m: &TriMesh, n: usize, rng: &mut Rng) -> Vec<DVec3> {
    let (lo, hi) = m.bbox();
    let e = hi - lo;
    let diag = e.length();
    let mut pts: Vec<DVec3> = (0..n).map(|_| lo - 0.2 * e + 1.4 * e * rng.v()).collect();
    for _ in 0..n {
        let f = (rng.f() * m.num_faces() as f64) as usize % m.num_faces();
        let [a, b, c] = m.tri(f);
        let s = 10f64.powf(-4.0 + 2.0 * rng.f()) * diag;
        pts.push((a + b + c) / 3.0 + rng.dir() * s);
    }
    for _ in 0..n / 10 {
        pts.push(m.positions[(rng.f() * m.num_vertices() as f64) as usize % m.num_vertices()]);
    }
    pts
}

fn check_closest(name: &str, n: usize) {
    let Some(m) = load(name) else { return };
    let q = MeshQuery::new(&m);
    let mut rng = Rng(0x9e3779b97f4a7c15 ^ n as u64);
    for p in sample_points(&m, n, &mut rng) {
        let want = naive::closest_point(&m, p);
        let got = q.closest_point(p);
        assert!(
            (got.distance - want.distance).abs() <= 1e-12 * want.distance,
            "{name}: p={p:?} fast {} naive {}",
            got.distance,
            want.distance
        );
        // The reported point is at the reported distance and lies on the reported face.
        assert!(((got.point - p).length() - got.distance).abs() <= 1e-12 * (1.0 + got.distance));
        let [a, b, c] = m.tri(got.face as usize);
        let nrm = (b - a).cross(c - a).normalize();
        assert!((got.point - a).dot(nrm).abs() <= 1e-9 * m.bbox_diagonal(), "point off its face plane");
        assert_eq!(q.distance(p), got.distance);
    }
}

#[test]
fn closest_point_matches_naive_homer_simple() {
    check_closest("homer_simple", 1000);
}

#[test]
fn closest_point_matches_naive_bunny() {
    check_closest("bunny", 500);
}

#[test]
fn closest_point_matches_naive_armadillo() {
    check_closest("armadillo", 150);
}

#[test]
fn closest_point_within_is_some_exactly_when_naive_distance_is_within() {
    let Some(m) = load("bunny") else { return };
    let q = MeshQuery::new(&m);
    let diag = m.bbox_diagonal();
    let mut rng = Rng(7);
    for p in sample_points(&m, 300, &mut rng) {
        let want = naive::closest_point(&m, p).distance;
        for r in [0.0, 1e-3 * diag, 0.02 * diag, 0.1 * diag, want] {
            match q.closest_point_within(p, r) {
                Some(cp) => {
                    assert!(cp.distance <= r, "reported {} > radius {r}", cp.distance);
                    assert!((cp.distance - want).abs() <= 1e-12 * want);
                }
                None => assert!(want > r, "missed: naive {want} radius {r}"),
            }
        }
    }
}

#[test]
fn ray_hit_matches_naive() {
    for name in ["homer_simple", "bunny"] {
        let Some(m) = load(name) else { return };
        let q = MeshQuery::new(&m);
        let diag = m.bbox_diagonal();
        let mut rng = Rng(11);
        let pts = sample_points(&m, 300, &mut rng);
        for (i, &o) in pts.iter().enumerate() {
            let d = rng.dir() * (0.1 + rng.f()); // not unit on purpose
            let t_max = if i % 3 == 0 { f64::INFINITY } else { rng.f() * diag };
            let want = naive::ray_hit(&m, o, d, t_max);
            let got = q.ray_hit(o, d, t_max);
            match (want, got) {
                (None, None) => {}
                (Some(w), Some(g)) => {
                    assert!((w.t - g.t).abs() <= 1e-12 * w.t, "{name}: t {} vs {}", g.t, w.t);
                    assert!(g.t > 0.0 && g.t <= t_max);
                    assert!((g.point - (o + d * g.t)).length() <= 1e-12 * diag);
                }
                _ => panic!("{name}: o={o:?} d={d:?}: naive {want:?} fast {got:?}"),
            }
        }
    }
}

#[test]
fn segment_intersects_matches_naive_ray_on_unit_interval() {
    let Some(m) = load("bunny") else { return };
    let q = MeshQuery::new(&m);
    let (lo, hi) = m.bbox();
    let mut rng = Rng(5);
    let mut hits = 0;
    for _ in 0..2000 {
        let a = lo + (hi - lo) * rng.v();
        let b = a + rng.dir() * rng.f() * 0.3 * (hi - lo).length();
        let want = naive::ray_hit(&m, a, b - a, 1.0).is_some();
        assert_eq!(q.segment_intersects(a, b), want, "a={a:?} b={b:?}");
        hits += want as usize;
    }
    assert!(hits > 100 && hits < 1900, "test segments should both hit and miss ({hits})");
}

#[test]
fn triangles_in_box_match_brute_force() {
    let Some(m) = load("bunny") else { return };
    let q = MeshQuery::new(&m);
    let (lo, hi) = m.bbox();
    let e = hi - lo;
    let mut rng = Rng(3);
    for i in 0..200 {
        let c = lo + e * rng.v();
        let h = e * (0.002 + 0.1 * rng.f()) * rng.v();
        let (blo, bhi) = (c - h, c + h);
        let mut got = q.triangles_intersecting_box(blo, bhi);
        got.sort_unstable();
        let want: Vec<u32> = (0..m.num_faces())
            .filter(|&f| {
                let [a, b, cc] = m.tri(f);
                tri_box_overlap(c, h, a, b, cc)
            })
            .map(|f| f as u32)
            .collect();
        assert_eq!(got, want, "box {i}");
        assert_eq!(q.box_intersects_surface(blo, bhi), !want.is_empty());
        // Independent necessary conditions: a corner inside the box ⇒ reported;
        // triangle bbox disjoint from the box ⇒ not reported.
        for f in 0..m.num_faces() {
            let t = m.tri(f);
            let inside = t.iter().any(|v| v.cmpge(blo).all() && v.cmple(bhi).all());
            let tlo = t[0].min(t[1]).min(t[2]);
            let thi = t[0].max(t[1]).max(t[2]);
            let disjoint = tlo.cmpgt(bhi).any() || thi.cmplt(blo).any();
            if inside {
                assert!(want.binary_search(&(f as u32)).is_ok());
            }
            if disjoint {
                assert!(want.binary_search(&(f as u32)).is_err());
            }
        }
    }
}

#[test]
fn random_triangle_soup_matches_naive() {
    for seed in [0xdeadbeef, 1, 2, 3] {
        check_soup(seed);
    }
}

/// Overlapping triangles of very different sizes, long slivers and some degenerate ones:
/// stresses the SAH split and the pruning bounds (the shared meshes are all well shaped).
fn check_soup(seed: u64) {
    let mut rng = Rng(seed);
    let mut m = TriMesh::default();
    for i in 0..1500u32 {
        let c = rng.v() * 10.0;
        let s = 10f64.powf(-2.0 + 3.0 * rng.f());
        let a = c + rng.dir() * s;
        let b = if i % 7 == 0 { a } else { c + rng.dir() * s * (0.01 + rng.f()) };
        let d = if i % 5 == 0 { a + (b - a) * 2.0 } else { c + rng.dir() * s };
        m.positions.extend([a, b, d]);
        m.triangles.push([3 * i, 3 * i + 1, 3 * i + 2]);
    }
    let q = MeshQuery::new(&m);
    for _ in 0..400 {
        let p = rng.v() * 14.0 - 2.0;
        let want = naive::closest_point(&m, p).distance;
        assert!((q.distance(p) - want).abs() <= 1e-12 * want, "p={p:?}");
        let d = rng.dir();
        let (w, g) = (naive::ray_hit(&m, p, d, f64::INFINITY), q.ray_hit(p, d, f64::INFINITY));
        assert_eq!(w.is_some(), g.is_some());
        if let (Some(w), Some(g)) = (w, g) {
            assert!((w.t - g.t).abs() <= 1e-12 * w.t);
        }
        let r = 0.3 * rng.f();
        assert_eq!(q.closest_point_within(p, r).is_some(), want <= r);
        let h = DVec3::splat(0.5 * rng.f());
        let mut got = q.triangles_intersecting_box(p - h, p + h);
        got.sort_unstable();
        let want_box: Vec<u32> = (0..m.num_faces() as u32)
            .filter(|&f| {
                let [a, b, c] = m.tri(f as usize);
                tri_box_overlap(p, h, a, b, c)
            })
            .collect();
        assert_eq!(got, want_box);
        // A soup has no inside; the fast sum still tracks the exact one.
        let we = naive::winding_number(&m, p);
        assert!((q.winding_number(p) - we).abs() < 2e-2, "winding at {p:?}");
    }
}
