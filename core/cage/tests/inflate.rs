//! Inflation ends VALID (checked by the report and independently), keeps the connectivity and the
//! symmetry, stays tight: on cages whose vertices lie on the skin (faces inside) built here, and on
//! the shared beast and ogre cages, which leave mesh vertices outside.

mod common;

use cagelab_cage::inflate::{inflate, InflateOptions};
use cagelab_cage::intersect::adjacent_triangles_meet;
use cagelab_cage::tighten::{tighten, TightenOptions};
use cagelab_cage::validity::{check, Mirror, ValidityOptions};
use cagelab_cage::Cage;
use cagelab_mesh::query::MeshQuery;
use cagelab_mesh::{DVec3, TriMesh};

fn data(rel: &str) -> String {
    format!("{}/../../data/{rel}", env!("CARGO_MANIFEST_DIR"))
}

/// Independent check of the two properties inflation must never break: no cage triangle pair
/// meets beyond what it shares (all pairs), every mesh vertex has plain winding number ≈ 1.
fn independent_valid(c: &Cage, m: &TriMesh) -> (usize, usize) {
    let t: Vec<[DVec3; 3]> = c.triangles.iter().map(|t| t.map(|i| c.positions[i as usize])).collect();
    let mut pairs = 0;
    for i in 0..t.len() {
        for j in i + 1..t.len() {
            if adjacent_triangles_meet(c.triangles[i], t[i], c.triangles[j], t[j]) {
                pairs += 1;
            }
        }
    }
    let outside = m
        .positions
        .iter()
        .filter(|&&p| (common::winding(&t, p) - 1.0).abs() > 1e-6)
        .count();
    (pairs, outside)
}

/// A bumpy sphere (symmetric in x) and a coarse icosphere cage with its vertices on its skin.
fn bump(p: DVec3) -> DVec3 {
    p * (1.0 + 0.12 * (3.0 * p.y).sin() * (2.5 * p.z).cos() + 0.08 * (4.0 * p.x * p.x).cos())
}

fn bumpy(level: u32) -> TriMesh {
    let mut m = cagelab_testkit::icosphere(level);
    for p in &mut m.positions {
        *p = bump(*p);
    }
    m
}

fn on_skin_cage(mesh: &TriMesh, level: u32) -> Cage {
    let q = MeshQuery::new(mesh);
    let s = cagelab_testkit::icosphere(level);
    // Closest skin point to the smooth surface's point (both symmetric in x).
    let pos = s.positions.iter().map(|&d| q.closest_point(bump(d)).point).collect();
    Cage::new(pos, s.triangles.iter().map(|t| t.to_vec()).collect()).unwrap()
}

fn x_mirror(c: &Cage) -> Mirror {
    let pairs = (0..c.positions.len())
        .map(|i| {
            let m = c.positions[i] * DVec3::new(-1.0, 1.0, 1.0);
            let j = (0..c.positions.len())
                .min_by(|&a, &b| (c.positions[a] - m).length().total_cmp(&(c.positions[b] - m).length()))
                .unwrap();
            [i as u32, j as u32]
        })
        .collect();
    Mirror { normal: DVec3::X, offset: 0.0, pairs }
}

#[test]
fn bumpy_sphere_from_skin_vertices() {
    let mesh = bumpy(4);
    let q = MeshQuery::new(&mesh);
    let cage = on_skin_cage(&mesh, 1);
    let mirror = x_mirror(&cage);
    assert!(mirror.error(&cage.positions) < 1e-9, "the test cage is symmetric");
    let t0 = std::time::Instant::now();
    let r = inflate(&cage, &q, Some(&mirror), None, &InflateOptions { expected_genus: Some(0), ..Default::default() }, &mut |_| {}, &|| false);
    let secs = t0.elapsed().as_secs_f64();
    let rep = &r.report;
    println!(
        "bumpy sphere: {} iterations, {} blocked, {:.3} s; {}; symmetry {:?}",
        r.iterations,
        r.blocked_moves,
        secs,
        rep.summary(),
        rep.symmetry_error
    );
    assert!(rep.valid, "{:?}", rep.problems);
    assert_eq!(r.cage.polygons, cage.polygons, "connectivity kept");
    assert_eq!(independent_valid(&r.cage, &mesh), (0, 0));
    assert!(rep.symmetry_error.unwrap() < 1e-9);
    assert!(rep.volume_ratio < 1.5, "tight: {}", rep.volume_ratio);

    // Tightening toward the start keeps it VALID (independently checked), symmetric, and never
    // looser; it must actually pull some corners back.
    let points = cagelab_cage::inflate::test_points(&mesh, 0.02);
    let t = tighten(&r.cage, &cage.positions, &q, &points, Some(&mirror), &TightenOptions::default(), &|| false);
    let after = check(&t.cage, &q, &ValidityOptions { expected_genus: Some(0), mirror: Some(mirror.clone()), ..Default::default() });
    println!("tightened: {} steps kept, {} undone; {}", t.accepted, t.undone, after.summary());
    assert!(after.valid, "{:?}", after.problems);
    assert_eq!(independent_valid(&t.cage, &mesh), (0, 0));
    assert!(after.symmetry_error.unwrap() < 1e-9);
    assert!(t.accepted > 0);
    assert!(after.volume_ratio < rep.volume_ratio, "{} → {}", rep.volume_ratio, after.volume_ratio);
    assert_eq!(t.cage.polygons, cage.polygons);
}

fn torus(nu: usize, nv: usize, rr: f64, r: f64, phase: f64) -> (Vec<DVec3>, Vec<Vec<u32>>) {
    let mut p = Vec::new();
    for i in 0..nu {
        let u = std::f64::consts::TAU * i as f64 / nu as f64;
        for j in 0..nv {
            let v = std::f64::consts::TAU * (j as f64 + phase) / nv as f64;
            p.push(DVec3::new((rr + r * v.cos()) * u.cos(), (rr + r * v.cos()) * u.sin(), r * v.sin()));
        }
    }
    let id = |i: usize, j: usize| ((i % nu) * nv + j % nv) as u32;
    let mut f = Vec::new();
    for i in 0..nu {
        for j in 0..nv {
            f.push(vec![id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    (p, f)
}

#[test]
fn torus_keeps_genus() {
    let (p, f) = torus(96, 32, 1.0, 0.3, 0.0);
    let tris: Vec<[u32; 3]> = f.iter().flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]]).collect();
    let mesh = TriMesh::new(p, tris);
    assert!(mesh.signed_volume() > 0.0);
    let q = MeshQuery::new(&mesh);
    // Coarse quad cage, vertices on the torus (faces cut inside).
    let (cp, cf) = torus(8, 4, 1.0, 0.3, 0.5);
    let cage = Cage::new(cp, cf).unwrap();
    let r = inflate(&cage, &q, None, None, &InflateOptions { expected_genus: Some(1), ..Default::default() }, &mut |_| {}, &|| false);
    println!("torus: {} iterations; {}", r.iterations, r.report.summary());
    assert!(r.report.valid, "{:?}", r.report.problems);
    assert_eq!(r.report.genus, Some(1));
    assert_eq!(independent_valid(&r.cage, &mesh), (0, 0));
    assert!(r.report.volume_ratio < 2.5, "{}", r.report.volume_ratio);
}

#[test]
fn shared_cages_become_valid() {
    for name in ["beast", "ogre"] {
        let mesh = cagelab_mesh::io::read_path(data(&format!("meshes/{name}.obj"))).unwrap();
        let cage = Cage::read_path(data(&format!("cages/{name}_cage.obj"))).unwrap();
        let q = MeshQuery::new(&mesh);
        let t0 = std::time::Instant::now();
        let r = inflate(&cage, &q, None, None, &InflateOptions::default(), &mut |_| {}, &|| false);
        println!(
            "{name}: {} iterations, {} blocked, {:.2} s; {}",
            r.iterations,
            r.blocked_moves,
            t0.elapsed().as_secs_f64(),
            r.report.summary()
        );
        assert!(r.report.valid, "{name}: {:?}", r.report.problems);
        assert_eq!(r.cage.polygons, cage.polygons);
        assert_eq!(independent_valid(&r.cage, &mesh), (0, 0));
    }
}
