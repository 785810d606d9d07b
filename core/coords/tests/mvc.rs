//! Mean Value Coordinates: the defining properties (partition of unity, linear precision, interpolation
//! on the cage) and agreement with a brute-force quadrature of the defining integral.

mod common;
use cagelab_coords::{mvc, Cage};
use common::*;
use glam::DVec3;

fn noop() -> impl FnMut(f64) {
    |_| {}
}

#[test]
fn random_star_cages_unity_and_linear_precision() {
    let mut rng = Rng::new(1);
    for trial in 0..6 {
        let cage = star_cage(&mut rng, 1 + trial % 2);
        let pts = star_points(&mut rng, &cage, 300);
        for (name, w) in [
            ("mvc", mvc::mvc(&cage, &pts, &mut noop()).unwrap()),
            ("reference", mvc::mvc_reference(&cage, &pts, &mut noop()).unwrap()),
        ] {
            let (e1, e2) = unity_and_precision(&w, cage.num_vertices(), &cage.positions, &pts);
            assert!(e1 < 1e-9 && e2 < 1e-9, "{name} trial {trial}: unity {e1:e}, precision {e2:e}");
        }
    }
}

#[test]
fn optimised_matches_reference() {
    let mut rng = Rng::new(2);
    let cage = star_cage(&mut rng, 2);
    let pts = star_points(&mut rng, &cage, 257);
    let a = mvc::mvc(&cage, &pts, &mut noop()).unwrap();
    let b = mvc::mvc_reference(&cage, &pts, &mut noop()).unwrap();
    let err = a.iter().zip(&b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    assert!(err < 1e-10, "max |mvc - reference| = {err:e}");
}

#[test]
fn row_ranges_concatenate_to_all_rows() {
    let mut rng = Rng::new(3);
    let cage = star_cage(&mut rng, 1);
    let pts = star_points(&mut rng, &cage, 103);
    let all = mvc::mvc(&cage, &pts, &mut noop()).unwrap();
    let mut parts = Vec::new();
    for r in [0..10, 10..11, 11..64, 64..103] {
        parts.extend(mvc::mvc_rows(&cage, &pts, r, &mut noop()).unwrap());
    }
    assert_eq!(all, parts);
    assert!(mvc::mvc_rows(&cage, &pts, 50..200, &mut noop()).is_err());
}

#[test]
fn positive_inside_convex_cage() {
    // MVC are positive inside a convex cage (Floater's property).
    let (v, f) = icosphere(1);
    let cage = Cage::new(v, f.iter().map(|t| t.to_vec()).collect()).unwrap();
    let mut rng = Rng::new(4);
    let pts = star_points(&mut rng, &cage, 200);
    let w = mvc::mvc(&cage, &pts, &mut noop()).unwrap();
    assert!(w.iter().all(|&x| x > 0.0));
}

/// Points within 1e-8 of faces, edges and vertices of the cage, on both sides, and exactly on it.
#[test]
fn near_and_on_the_cage() {
    let mut rng = Rng::new(5);
    let cage = star_cage(&mut rng, 1);
    let nc = cage.num_vertices();
    let mut near = Vec::new();
    let mut on = Vec::new();
    for _ in 0..200 {
        for s in points_on_cage(&mut rng, &cage) {
            on.push(s);
            let d = 10f64.powf(rng.range(-12.0, -8.0));
            near.push(s + rng.unit() * d);
        }
    }
    for (what, pts) in [("near", &near), ("on", &on)] {
        let w = mvc::mvc(&cage, pts, &mut noop()).unwrap();
        let (e1, e2) = unity_and_precision(&w, nc, &cage.positions, pts);
        assert!(e1 < 1e-9 && e2 < 1e-9, "{what}: unity {e1:e}, precision {e2:e}");
        if what == "on" {
            // Interpolation: on the cage only the containing face's corners have weight, ≥ 0.
            for (r, x) in pts.iter().enumerate() {
                let row = &w[r * nc..(r + 1) * nc];
                let support: Vec<usize> = (0..nc).filter(|&i| row[i].abs() > 1e-12).collect();
                assert!(support.len() <= 3, "point {x:?} on the cage has {} nonzero weights", support.len());
                assert!(row.iter().all(|&w| w > -1e-12));
                let on_one_face = cage.triangles.iter().any(|t| support.iter().all(|i| t.contains(&(*i as u32))));
                assert!(on_one_face);
            }
        }
    }
}

/// λ_i ∝ ∫_{S²} Γ_i(hit(ω)) / |hit(ω) − x| dω, sampled with a Fibonacci sphere (brute-force rays).
fn quadrature_sphere(cage: &Cage, x: DVec3, n: usize) -> Vec<f64> {
    let mut w = vec![0.0; cage.num_vertices()];
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    for k in 0..n {
        let z = 1.0 - (2.0 * k as f64 + 1.0) / n as f64;
        let r = (1.0 - z * z).sqrt();
        let phi = golden * k as f64;
        let d = DVec3::new(r * phi.cos(), r * phi.sin(), z);
        // Convex cage: exactly one hit.
        for t in &cage.triangles {
            let [a, b, c] = t.map(|i| cage.positions[i as usize]);
            if let Some(tt) = cagelab_mesh::query::ray_triangle(x, d, a, b, c) {
                let h = x + d * tt;
                let area = (b - a).cross(c - a).length();
                let la = (b - h).cross(c - h).length() / area;
                let lb = (c - h).cross(a - h).length() / area;
                let lc = 1.0 - la - lb;
                for (i, l) in [(t[0], la), (t[1], lb), (t[2], lc)] {
                    w[i as usize] += l / tt;
                }
                break;
            }
        }
    }
    let s: f64 = w.iter().sum();
    w.iter().map(|v| v / s).collect()
}

/// The same integral as a surface integral (dω = n·(ξ−x)/|ξ−x|³ dA), Dunavant degree-5 rule on
/// 4^5 sub-triangles per face: a much more accurate independent evaluation.
fn quadrature_surface(cage: &Cage, x: DVec3) -> Vec<f64> {
    let mut w = vec![0.0; cage.num_vertices()];
    surface_quadrature(cage, 32, |face, bary, p, nrm, wa| {
        let d = p - x;
        let r = d.length();
        let f = nrm.dot(d) / (r * r * r) / r * wa;
        for (k, &v) in cage.triangles[face].iter().enumerate() {
            w[v as usize] += f * bary[k];
        }
    });
    let s: f64 = w.iter().sum();
    w.iter().map(|v| v / s).collect()
}

#[test]
fn matches_quadrature_of_the_definition() {
    // Octahedron and a random convex-ish star cage (icosphere with radii in [0.9, 1.1] is convex enough
    // for one hit per ray from points near the centre).
    let oct = Cage::new(
        vec![DVec3::X, -DVec3::X, DVec3::Y, -DVec3::Y, DVec3::Z, -DVec3::Z],
        vec![vec![0, 2, 4], vec![2, 1, 4], vec![1, 3, 4], vec![3, 0, 4], vec![2, 0, 5], vec![1, 2, 5], vec![3, 1, 5], vec![0, 3, 5]],
    )
    .unwrap();
    let pts = [DVec3::new(0.1, -0.2, 0.15), DVec3::new(0.3, 0.25, -0.1), DVec3::new(-0.05, 0.02, -0.4)];
    let w = mvc::mvc(&oct, &pts, &mut noop()).unwrap();
    for (r, &x) in pts.iter().enumerate() {
        let row = &w[r * 6..(r + 1) * 6];
        let qs = quadrature_surface(&oct, x);
        let qh = quadrature_sphere(&oct, x, 400_000);
        for i in 0..6 {
            assert!((row[i] - qs[i]).abs() < 1e-7, "x={x:?} i={i}: mvc {} vs surface quadrature {}", row[i], qs[i]);
            assert!((row[i] - qh[i]).abs() < 2e-4, "x={x:?} i={i}: mvc {} vs sphere sampling {}", row[i], qh[i]);
        }
    }
}

#[test]
fn inverted_orientation_gives_same_weights() {
    let mut rng = Rng::new(6);
    let cage = star_cage(&mut rng, 1);
    let flipped = Cage::new(cage.positions.clone(), cage.polygons.iter().map(|p| p.iter().rev().copied().collect()).collect()).unwrap();
    let pts = star_points(&mut rng, &cage, 50);
    let a = mvc::mvc(&cage, &pts, &mut noop()).unwrap();
    let b = mvc::mvc(&flipped, &pts, &mut noop()).unwrap();
    let err = a.iter().zip(&b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    assert!(err < 1e-12);
}

#[test]
fn open_cage_is_refused_with_a_message() {
    let (v, mut f) = icosphere(0);
    f.pop();
    let cage = Cage::new(v, f.iter().map(|t| t.to_vec()).collect()).unwrap();
    let e = mvc::mvc(&cage, &[DVec3::ZERO], &mut noop()).unwrap_err().to_string();
    assert!(e.contains("open"), "{e}");
}

fn shared_cage_check(name: &str) {
    let (Some(mp), Some(cp)) = (shared(&format!("meshes/{name}.obj")), shared(&format!("cages/{name}_cage.obj"))) else {
        return;
    };
    let mesh = cagelab_mesh::io::read_path(mp).unwrap();
    let cage = Cage::read_path(cp).unwrap();
    // Subsample 2000 vertices, keep the ones inside the cage.
    let step = mesh.num_vertices() / 2000;
    let sub: Vec<DVec3> = mesh.positions.iter().step_by(step.max(1)).copied().collect();
    let outside = cagelab_coords::enclosure::outside_points(&cage, &sub, &mut noop());
    let inside: Vec<DVec3> = sub.iter().enumerate().filter(|(i, _)| outside.binary_search(&(*i as u32)).is_err()).map(|(_, p)| *p).collect();
    assert!(inside.len() > sub.len() * 9 / 10);
    let w = mvc::mvc(&cage, &inside, &mut noop()).unwrap();
    let scale = cage.bbox_diagonal();
    let (e1, e2) = unity_and_precision(&w, cage.num_vertices(), &cage.positions, &inside);
    assert!(e1 < 1e-9 && e2 < 1e-9 * scale.max(1.0), "{name}: unity {e1:e}, precision {e2:e} (diag {scale})");
}

#[test]
fn beast_cage_unity_and_precision() {
    shared_cage_check("beast");
}

#[test]
fn ogre_cage_unity_and_precision() {
    shared_cage_check("ogre");
}

/// The beast cage (planar quads split in two coplanar triangles, so points near a face are also in the
/// plane of its neighbour): points within 1e-14..1e-6 of faces, edges and vertices.
#[test]
fn beast_cage_near_surface_points() {
    let Some(cp) = shared("cages/beast_cage.obj") else { return };
    let cage = Cage::read_path(cp).unwrap();
    let nc = cage.num_vertices();
    let mut rng = Rng::new(9);
    let mut pts = Vec::new();
    for _ in 0..700 {
        for s in points_on_cage(&mut rng, &cage) {
            pts.push(s + rng.unit() * 10f64.powf(rng.range(-14.0, -6.0)));
        }
    }
    let w = mvc::mvc(&cage, &pts, &mut noop()).unwrap();
    let (e1, e2) = unity_and_precision(&w, nc, &cage.positions, &pts);
    assert!(e1 < 1e-9 && e2 < 1e-9, "unity {e1:e}, precision {e2:e}");
}
