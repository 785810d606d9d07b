//! Inflation ends VALID (checked by the report and independently), keeps the connectivity and the
//! symmetry, stays tight: on cages whose vertices lie on the skin (faces inside) built here, and on
//! the shared beast and ogre cages, which leave mesh vertices outside.

mod common;

use cagelab_cage::inflate::{inflate, InflateOptions};
use cagelab_cage::intersect::adjacent_triangles_meet;
use cagelab_cage::tighten::{tighten, tighten_loose, LooseOptions, TightenOptions};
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

#[test]
fn a_loose_cage_is_refined_where_it_is_loose_and_stays_valid() {
    // A cube around the bumpy sphere: VALID, far from the skin everywhere (volume ratio ~8).
    let mesh = bumpy(4);
    let q = MeshQuery::new(&mesh);
    let s = 1.7;
    let corners: Vec<DVec3> = (0..8).map(|i| DVec3::new(if i & 1 == 0 { -s } else { s }, if i & 2 == 0 { -s } else { s }, if i & 4 == 0 { -s } else { s })).collect();
    let quads = vec![vec![0, 2, 3, 1], vec![4, 5, 7, 6], vec![0, 1, 5, 4], vec![2, 6, 7, 3], vec![0, 4, 6, 2], vec![1, 3, 7, 5]];
    let cage = Cage::new(corners, quads).unwrap();
    let mirror = x_mirror(&cage);
    let vo = ValidityOptions { expected_genus: Some(0), mirror: Some(mirror.clone()), ..Default::default() };
    let rep = check(&cage, &q, &vo);
    assert!(rep.valid && rep.volume_ratio > 5.0, "{}", rep.summary());

    // The loosest triangles come first: area × centroid gap, computed here independently.
    let diag = mesh.bbox_diagonal();
    let edges = cagelab_cage::refine::loose_edges(&cage, Some(&mirror), &q, 0.02 * diag, 4);
    assert!(!edges.is_empty());
    let score = |t: usize| {
        let [a, b, c] = cage.triangles[t].map(|i| cage.positions[i as usize]);
        // Brute force over the mesh's triangles, not the BVH.
        let x = (a + b + c) / 3.0;
        let gap = mesh.triangles.iter().map(|t| (cagelab_mesh::query::closest_point_on_triangle(x, mesh.positions[t[0] as usize], mesh.positions[t[1] as usize], mesh.positions[t[2] as usize]) - x).length()).fold(f64::MAX, f64::min);
        0.5 * (b - a).cross(c - a).length() * gap
    };
    let best = (0..cage.triangles.len()).map(score).fold(0.0, f64::max);
    let [u, v] = edges[0];
    let owner = (0..cage.triangles.len()).filter(|&t| cage.triangles[t].contains(&u) && cage.triangles[t].contains(&v)).map(score).fold(0.0, f64::max);
    assert!((owner - best).abs() <= 1e-12 * best, "first edge from the loosest triangle: {owner} vs {best}");
    // Nothing is loose when the gap asked for is beyond every triangle's.
    assert!(cagelab_cage::refine::loose_edges(&cage, Some(&mirror), &q, 10.0 * diag, 4).is_empty());

    let points = cagelab_cage::inflate::test_points(&mesh, 0.02);
    let lo = LooseOptions { above: 1.5, rounds: 4, edges: 8, min_gap: 0.02, max_vertices: 200, min_gain: 0.005 };
    let l = tighten_loose(&cage, &rep, Some(&mirror), &q, &points, &vo, &lo, &TightenOptions::default(), &|| false).expect("a round kept");
    println!("cube around the bumpy sphere: {} vertices added; {} → {}", l.added, rep.summary(), l.report.summary());
    assert_eq!(l.cage.positions.len(), cage.positions.len() + l.added);
    assert!(l.added > 0);
    assert!(l.report.valid, "{:?}", l.report.problems);
    assert_eq!(independent_valid(&l.cage, &mesh), (0, 0));
    let mi = l.mirror.as_ref().expect("mirror kept");
    assert!(mi.error(&l.cage.positions) < 1e-9, "symmetry {}", mi.error(&l.cage.positions));
    // Tighter by the cage's own volume (divergence theorem, not the report's figure).
    assert!(l.cage.signed_volume() < 0.8 * cage.signed_volume(), "{} → {}", cage.signed_volume(), l.cage.signed_volume());
    assert!(l.report.volume_ratio < rep.volume_ratio);
}

/// A run stopped by a short patience and continued with a longer one is the longer run, bit for
/// bit; asked the other way, the longer run is not passed off as the short one's.
#[test]
fn a_stalled_inflation_continues_as_if_never_stopped() {
    use cagelab_cage::inflate::{inflate_with_patience, patience_stop};
    // Hand-made log: 100 → 100 over 2 iterations (the 6th) is not a 1 % drop.
    let log: Vec<(usize, f64)> = [1000, 400, 200, 100, 100, 100].iter().map(|&n| (n, 0.0)).collect();
    assert_eq!(patience_stop(&log, 2), Some(6));
    assert_eq!(patience_stop(&log, 5), None);

    let mesh = bumpy(4);
    let q = MeshQuery::new(&mesh);
    let cage = on_skin_cage(&mesh, 1);
    let mirror = x_mirror(&cage);
    // Short steps and a large margin: the violation count creeps, so patience decides the end.
    let long = InflateOptions { expected_genus: Some(0), max_step: 0.004, margin: 0.03, patience: 12, ..Default::default() };
    let short = InflateOptions { patience: 2, ..long.clone() };
    let run = |o: &InflateOptions| inflate(&cage, &q, Some(&mirror), None, o, &mut |_| {}, &|| false);
    let (a, b) = (run(&short), run(&long));
    println!("short: {:?}; long: {:?} {}", a.log.iter().map(|l| l.0).collect::<Vec<_>>(), b.log.iter().map(|l| l.0).collect::<Vec<_>>(), b.report.summary());
    assert!(a.resume.is_some(), "the short run was stopped by its patience");
    assert!(a.iterations < b.iterations, "{} vs {}", a.iterations, b.iterations);
    // Every test point starts inside the margin, so the count stays put until the moves add up.
    assert!(!a.report.valid && b.report.valid, "the short patience gave up where the long one gets VALID");
    let c = inflate_with_patience(&a, &cage, &q, Some(&mirror), None, &long, &mut |_| {}, &|| false).expect("continued");
    assert_eq!(c.iterations, b.iterations);
    assert_eq!(c.log, b.log);
    assert_eq!(c.blocked_moves, b.blocked_moves);
    let bits = |x: &Cage| x.positions.iter().flat_map(|p| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()]).collect::<Vec<_>>();
    assert_eq!(bits(&c.cage), bits(&b.cage));
    assert_eq!(c.report.valid, b.report.valid);
    assert_eq!(c.stuck, b.stuck);
    // The long run went past where patience 2 stops: it cannot stand for the short one.
    assert!(inflate_with_patience(&b, &cage, &q, Some(&mirror), None, &short, &mut |_| {}, &|| false).is_none());
    // The short one again from itself: itself.
    let d = inflate_with_patience(&a, &cage, &q, Some(&mirror), None, &short, &mut |_| {}, &|| false).unwrap();
    assert_eq!(bits(&d.cage), bits(&a.cage));
}
