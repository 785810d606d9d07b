//! QMVC (quads as bilinear patches): partition of unity and linear precision on the shared quad cages,
//! equality with MVC on triangle cages, interpolation of the bilinear patch on a quad, and agreement
//! with an independent quadrature of the mean value integral over the patches.

mod common;
use cagelab_coords::{mvc, qmvc, Cage};
use cagelab_mesh::query::MeshQuery;
use common::*;
use glam::DVec3;

fn noop() -> impl FnMut(f64) {
    |_| {}
}

/// Random points strictly inside a cage (rejection sampling in its bounding box, generalized winding
/// number of the triangulated cage > 0.5).
fn random_inside(rng: &mut Rng, cage: &Cage, n: usize) -> Vec<DVec3> {
    let mesh = cage.trimesh();
    let q = MeshQuery::new(&mesh);
    let (lo, hi) = mesh.bbox();
    let mut out = Vec::new();
    while out.len() < n {
        let p = DVec3::new(rng.range(lo.x, hi.x), rng.range(lo.y, hi.y), rng.range(lo.z, hi.z));
        if q.winding_number(p) > 0.5 {
            out.push(p);
        }
    }
    out
}

#[test]
fn partition_of_unity_and_linear_precision_on_the_shared_quad_cages() {
    let mut rng = Rng::new(41);
    for name in ["beast", "ogre"] {
        let cage = Cage::read_path(shared(&format!("cages/{name}_cage_poly.obj")).unwrap()).unwrap();
        assert!(cage.polygons.iter().any(|p| p.len() == 4), "{name}: the poly cage has quads");
        let pts = random_inside(&mut rng, &cage, 400);
        let w = qmvc::qmvc(&cage, &pts, &mut noop()).unwrap();
        let (e1, e2) = unity_and_precision(&w, cage.num_vertices(), &cage.positions, &pts);
        let diag = cage.bbox_diagonal();
        assert!(e1 < 1e-9 && e2 < 1e-9 * diag, "{name}: |Σw − 1| = {e1:e}, |Σ w v − x| = {e2:e} (diag {diag})");
    }
}

#[test]
fn partition_of_unity_and_linear_precision_on_twisted_quads() {
    let mut rng = Rng::new(42);
    for _ in 0..5 {
        let cage = quad_cube(&mut rng, 0.3);
        let pts = random_inside(&mut rng, &cage, 300);
        let w = qmvc::qmvc(&cage, &pts, &mut noop()).unwrap();
        let (e1, e2) = unity_and_precision(&w, cage.num_vertices(), &cage.positions, &pts);
        assert!(e1 < 1e-9 && e2 < 1e-9, "|Σw − 1| = {e1:e}, |Σ w v − x| = {e2:e}");
    }
}

#[test]
fn equals_mvc_on_triangle_cages() {
    let mut rng = Rng::new(43);
    for level in [1, 2] {
        let cage = star_cage(&mut rng, level);
        let pts = star_points(&mut rng, &cage, 300);
        let a = qmvc::qmvc(&cage, &pts, &mut noop()).unwrap();
        let b = mvc::mvc(&cage, &pts, &mut noop()).unwrap();
        let err = a.iter().zip(&b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
        assert!(err < 1e-10, "max |qmvc − mvc| = {err:e}");
    }
}

#[test]
fn interpolates_the_bilinear_patch_on_a_quad() {
    let mut rng = Rng::new(44);
    let cage = quad_cube(&mut rng, 0.3);
    let nc = cage.num_vertices();
    for (f, poly) in cage.polygons.iter().enumerate() {
        let q: [DVec3; 4] = [0, 1, 2, 3].map(|k| cage.positions[poly[k] as usize]);
        for _ in 0..20 {
            let (u, v) = (rng.range(0.02, 0.98), rng.range(0.02, 0.98));
            let b = qmvc::bilinear(u, v);
            let on = qmvc::bilinear_point(&q, u, v);
            let w = qmvc::qmvc(&cage, &[on], &mut noop()).unwrap();
            let mut want = vec![0.0; nc];
            for k in 0..4 {
                want[poly[k] as usize] = b[k];
            }
            let err = w.iter().zip(&want).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
            assert!(err < 1e-9, "face {f} (u, v) = ({u:.3}, {v:.3}): on the patch, max |w − B| = {err:e}");
            // Approaching from inside, the weights tend to the bilinear ones (continuity at the face).
            let pu = (q[1] - q[0]) * (1.0 - v) + (q[2] - q[3]) * v;
            let pv = (q[3] - q[0]) * (1.0 - u) + (q[2] - q[1]) * u;
            let inward = -pu.cross(pv).normalize();
            let mut last = f64::INFINITY;
            for eps in [1e-2, 1e-3, 1e-4, 1e-5] {
                let w = qmvc::qmvc(&cage, &[on + inward * eps], &mut noop()).unwrap();
                let err = w.iter().zip(&want).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
                assert!(err < last, "face {f}: at distance {eps:e} the error {err:e} did not shrink (was {last:e})");
                last = err;
            }
            assert!(last < 1e-3, "face {f}: at distance 1e-5 still {last:e} from the bilinear weights");
        }
    }
}

/// 1D Gauss–Legendre, 8 points on [0, 1].
#[allow(clippy::excessive_precision)]
fn gauss8() -> [(f64, f64); 8] {
    const X: [f64; 4] = [0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363];
    const W: [f64; 4] = [0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763];
    let mut out = [(0.0, 0.0); 8];
    for k in 0..4 {
        out[2 * k] = (0.5 - 0.5 * X[k], 0.5 * W[k]);
        out[2 * k + 1] = (0.5 + 0.5 * X[k], 0.5 * W[k]);
    }
    out
}

/// The mean value integral ∫ B_k(ξ)/|ξ−η| dω over every bilinear patch, by brute force: in (u, v) the
/// integrand is B_k (P−η)·(P_u × P_v) / |P−η|⁴; 24×24 cells × 8×8 Gauss points per quad. Normalised.
fn mean_value_quadrature(cage: &Cage, eta: DVec3) -> Vec<f64> {
    let g = gauss8();
    let m = 24;
    let mut w = vec![0.0; cage.num_vertices()];
    for poly in &cage.polygons {
        let q: [DVec3; 4] = [0, 1, 2, 3].map(|k| cage.positions[poly[k] as usize]);
        for ci in 0..m {
            for cj in 0..m {
                for &(gu, wu) in &g {
                    for &(gv, wv) in &g {
                        let (u, v) = ((ci as f64 + gu) / m as f64, (cj as f64 + gv) / m as f64);
                        let p = qmvc::bilinear_point(&q, u, v);
                        let pu = (q[1] - q[0]) * (1.0 - v) + (q[2] - q[3]) * v;
                        let pv = (q[3] - q[0]) * (1.0 - u) + (q[2] - q[1]) * u;
                        let d = p - eta;
                        let r2 = d.length_squared();
                        let dens = d.dot(pu.cross(pv)) / (r2 * r2) * wu * wv / (m * m) as f64;
                        let b = qmvc::bilinear(u, v);
                        for k in 0..4 {
                            w[poly[k] as usize] += b[k] * dens;
                        }
                    }
                }
            }
        }
    }
    let s: f64 = w.iter().sum();
    w.iter().map(|x| x / s).collect()
}

/// A 2×2×`layers` tower of quads (jittered): points near its bottom see far quads at its top.
fn quad_tower(rng: &mut Rng, layers: usize, jitter: f64) -> Cage {
    let mut v = Vec::new();
    for k in 0..=layers {
        for (x, y) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            let j = DVec3::new(rng.range(-jitter, jitter), rng.range(-jitter, jitter), rng.range(-jitter, jitter));
            v.push(DVec3::new(x, y, 2.0 * k as f64) + j);
        }
    }
    let l = 4 * layers as u32;
    let mut f = vec![vec![0, 3, 2, 1], vec![l, l + 1, l + 2, l + 3]];
    for k in 0..layers as u32 {
        for a in 0..4 {
            let b = (a + 1) % 4;
            f.push(vec![4 * k + a, 4 * k + b, 4 * (k + 1) + b, 4 * (k + 1) + a]);
        }
    }
    let cage = Cage::new(v, f).unwrap();
    assert!(cage.signed_volume() > 0.0);
    cage
}

#[test]
fn matches_quadrature_of_the_mean_value_integral_over_the_patches() {
    let mut rng = Rng::new(45);
    let mut worst: f64 = 0.0;
    for trial in 0..4 {
        // Cubes (every quad near) and a tower (most quads far, the Gauss rule and the blend).
        let (cage, pts): (Cage, Vec<DVec3>) = if trial < 3 {
            (quad_cube(&mut rng, 0.3), (0..8).map(|_| DVec3::new(rng.range(-0.5, 0.5), rng.range(-0.5, 0.5), rng.range(-0.5, 0.5))).collect())
        } else {
            (quad_tower(&mut rng, 4, 0.2), (0..12).map(|_| DVec3::new(rng.range(-0.5, 0.5), rng.range(-0.5, 0.5), rng.range(0.5, 7.5))).collect())
        };
        let w = qmvc::qmvc(&cage, &pts, &mut noop()).unwrap();
        let nc = cage.num_vertices();
        for (r, &x) in pts.iter().enumerate() {
            let want = mean_value_quadrature(&cage, x);
            for i in 0..nc {
                worst = worst.max((w[r * nc + i] - want[i]).abs());
            }
        }
    }
    eprintln!("QMVC vs quadrature of the mean value integral: max |Δw| = {worst:e}");
    assert!(worst < 1e-3, "QMVC vs quadrature of the mean value integral: max |Δw| = {worst:e}");
}

#[test]
fn row_ranges_and_bad_cages() {
    let mut rng = Rng::new(46);
    let cage = quad_cube(&mut rng, 0.2);
    let pts = random_inside(&mut rng, &cage, 37);
    let all = qmvc::qmvc(&cage, &pts, &mut noop()).unwrap();
    let mut parts = Vec::new();
    for r in [0..10, 10..11, 11..37] {
        parts.extend(qmvc::qmvc_rows(&cage, &pts, r, &mut noop()).unwrap());
    }
    assert_eq!(all, parts);
    assert!(qmvc::qmvc_rows(&cage, &pts, 30..40, &mut noop()).is_err());
    // An open cage (one quad removed) is refused with a message, not a panic.
    let open = Cage::new(cage.positions.clone(), cage.polygons[1..].to_vec()).unwrap();
    let e = qmvc::qmvc(&open, &pts, &mut noop()).unwrap_err().to_string();
    assert!(e.contains("open"), "{e}");
    // On a cage vertex: that vertex's weight is 1.
    let w = qmvc::qmvc(&cage, &[cage.positions[5]], &mut noop()).unwrap();
    assert!((w[5] - 1.0).abs() < 1e-12 && w.iter().sum::<f64>() == 1.0);
}
