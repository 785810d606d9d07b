//! Hierarchical winding number against the exact solid-angle sum (`query::naive`), and the
//! signed distance built on it.

use cagelab_mesh::query::{naive, MeshQuery};
use cagelab_mesh::{DVec3, TriMesh};

mod common;
use common::{Rng, load};

/// Points in the bbox grown by 10% plus points 1e-3..1e-1·diag off random face centroids.
fn sample(m: &TriMesh, n: usize, rng: &mut Rng) -> Vec<DVec3> {
    let (lo, hi) = m.bbox();
    let e = hi - lo;
    let diag = e.length();
    let mut pts: Vec<DVec3> = (0..n).map(|_| lo - 0.1 * e + 1.2 * e * rng.v()).collect();
    for _ in 0..n {
        let f = (rng.f() * m.num_faces() as f64) as usize % m.num_faces();
        let [a, b, c] = m.tri(f);
        let nrm = (b - a).cross(c - a).normalize();
        let s = 10f64.powf(-3.0 + 2.0 * rng.f()) * diag * if rng.f() < 0.5 { -1.0 } else { 1.0 };
        pts.push((a + b + c) / 3.0 + nrm * s);
    }
    pts
}

/// Returns (max error, mean error) over points farther than 1e-3·diag, asserting the same
/// inside/outside classification as the exact sum there.
fn compare(m: &TriMesh, q: &MeshQuery, pts: &[DVec3]) -> (f64, f64) {
    let diag = m.bbox_diagonal();
    let fast = q.winding_numbers(pts);
    let (mut max, mut sum, mut n) = (0.0f64, 0.0, 0);
    for (p, w) in pts.iter().zip(&fast) {
        if naive::closest_point(m, *p).distance <= 1e-3 * diag {
            continue;
        }
        let exact = naive::winding_number(m, *p);
        assert_eq!(*w > 0.5, exact > 0.5, "classification differs at {p:?}: fast {w} exact {exact}");
        assert!(w.is_finite());
        max = max.max((w - exact).abs());
        sum += (w - exact).abs();
        n += 1;
    }
    assert!(n > pts.len() / 3, "too few test points away from the surface");
    (max, sum / n as f64)
}

#[test]
fn fast_winding_number_agrees_with_exact_sum() {
    for (name, n) in [("homer_simple", 600), ("bunny", 300), ("armadillo", 60)] {
        let Some(m) = load(name) else { return };
        let mut rng = Rng(0x2545f4914f6cdd1d);
        let pts = sample(&m, n, &mut rng);
        // Default β = 2: the documented accuracy (max ≲ 1e-2, mean ≲ 1e-3).
        let (max, mean) = compare(&m, &MeshQuery::new(&m), &pts);
        println!("{name} β=2: max {max:.2e} mean {mean:.2e}");
        assert!(max < 1e-2 && mean < 1.5e-3, "{name}: β=2 max {max:.2e} mean {mean:.2e}");
        // β = 3: ~1e-3 everywhere.
        let (max, mean) = compare(&m, &MeshQuery::new(&m).with_beta(3.0), &pts);
        println!("{name} β=3: max {max:.2e} mean {mean:.2e}");
        assert!(max < 2e-3 && mean < 5e-4, "{name}: β=3 max {max:.2e} mean {mean:.2e}");
        // Large β is (numerically) the exact sum.
        let exact = MeshQuery::new(&m).with_beta(1e9);
        for p in pts.iter().take(20) {
            assert!((exact.winding_number(*p) - naive::winding_number(&m, *p)).abs() < 1e-9);
        }
    }
}

#[test]
fn near_surface_points_are_classified_like_the_exact_sum() {
    // 1e-5·diag off the surface: well outside the ~1e-6·diag band where rounding decides.
    let Some(m) = load("bunny") else { return };
    let q = MeshQuery::new(&m);
    let diag = m.bbox_diagonal();
    let mut wrong = 0;
    for f in (0..m.num_faces()).step_by(7) {
        let [a, b, c] = m.tri(f);
        let nrm = (b - a).cross(c - a).normalize();
        let g = (a + b + c) / 3.0;
        for s in [-1.0, 1.0] {
            let p = g + nrm * (s * 1e-5 * diag);
            let exact = naive::winding_number(&m, p) > 0.5;
            assert_eq!(q.is_inside(p), exact, "face {f} side {s}");
            // Closed outward mesh: just behind a face centroid is inside.
            wrong += (exact != (s < 0.0)) as usize;
        }
    }
    assert!(wrong == 0, "{wrong} points on the wrong side of their face");
}

#[test]
fn batch_equals_single_point_calls() {
    let Some(m) = load("homer_simple") else { return };
    let q = MeshQuery::new(&m);
    let mut rng = Rng(99);
    let pts = sample(&m, 100, &mut rng);
    let batch = q.winding_numbers(&pts);
    assert_eq!(batch.len(), pts.len());
    for (p, w) in pts.iter().zip(batch) {
        assert_eq!(q.winding_number(*p), w);
    }
}

#[test]
fn signed_distance_is_distance_with_winding_sign() {
    let Some(m) = load("homer_simple") else { return };
    let q = MeshQuery::new(&m);
    let diag = m.bbox_diagonal();
    let mut rng = Rng(1234);
    for p in sample(&m, 300, &mut rng) {
        let d = naive::closest_point(&m, p).distance;
        let sd = q.signed_distance(p);
        assert!((sd.abs() - d).abs() <= 1e-12 * d);
        if d > 1e-3 * diag {
            assert_eq!(sd < 0.0, naive::winding_number(&m, p) > 0.5, "sign at {p:?}");
        }
    }
    // On a vertex the distance is exactly 0 and so is the signed distance.
    assert_eq!(q.signed_distance(m.positions[0]), 0.0);
}
