//! The validity report against independent computations: plain O(F) solid-angle sums for
//! inside/outside, brute-force all-pairs exact tests for self-intersections and mesh crossings
//! (no BVH), analytic distances on spheres and cubes.

use cagelab_cage::intersect::{adjacent_triangles_meet, triangles_meet};
use cagelab_cage::validity::{check, Mirror, ValidityOptions};
use cagelab_cage::Cage;
use cagelab_mesh::query::MeshQuery;
use cagelab_mesh::{DVec3, TriMesh};

fn data(rel: &str) -> String {
    format!("{}/../../data/{rel}", env!("CARGO_MANIFEST_DIR"))
}

/// Plain generalized winding number: Σ solid angles / 4π (Van Oosterom & Strackee), written
/// here so the test does not share the code under test.
fn winding_exact(tris: &[[DVec3; 3]], p: DVec3) -> f64 {
    let mut w = 0.0;
    for t in tris {
        let (a, b, c) = (t[0] - p, t[1] - p, t[2] - p);
        let (la, lb, lc) = (a.length(), b.length(), c.length());
        let det = a.dot(b.cross(c));
        let div = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
        w += 2.0 * det.atan2(div);
    }
    w / (4.0 * std::f64::consts::PI)
}

fn cage_tris(c: &Cage) -> Vec<[DVec3; 3]> {
    c.triangles.iter().map(|t| t.map(|i| c.positions[i as usize])).collect()
}

/// All pairs, no broad phase.
fn brute_self_intersections(c: &Cage) -> Vec<[u32; 2]> {
    let t = cage_tris(c);
    let mut out = Vec::new();
    for i in 0..t.len() {
        for j in i + 1..t.len() {
            if adjacent_triangles_meet(c.triangles[i], t[i], c.triangles[j], t[j]) {
                out.push([i as u32, j as u32]);
            }
        }
    }
    out
}

/// All pairs with only an exact bbox reject (a box test on exact min/max is exact).
fn brute_crossing_triangles(c: &Cage, m: &TriMesh) -> Vec<u32> {
    let bb = |t: &[DVec3; 3]| (t[0].min(t[1]).min(t[2]), t[0].max(t[1]).max(t[2]));
    let mt: Vec<([DVec3; 3], (DVec3, DVec3))> = (0..m.num_faces()).map(|f| (m.tri(f), bb(&m.tri(f)))).collect();
    let mut out = Vec::new();
    for (i, t) in cage_tris(c).iter().enumerate() {
        let (lo, hi) = bb(t);
        if mt.iter().any(|(s, (slo, shi))| lo.cmple(*shi).all() && slo.cmple(hi).all() && triangles_meet(*t, *s)) {
            out.push(i as u32);
        }
    }
    out
}

fn sphere_cage(level: u32, r: f64) -> Cage {
    let s = cagelab_testkit::icosphere(level);
    Cage::new(s.positions.iter().map(|p| *p * r).collect(), s.triangles.iter().map(|t| t.to_vec()).collect()).unwrap()
}

#[test]
fn beast_cage_is_invalid_with_626_outside() {
    let mesh = cagelab_mesh::io::read_path(data("meshes/beast.obj")).unwrap();
    let cage = Cage::read_path(data("cages/beast_cage.obj")).unwrap();
    let q = MeshQuery::new(&mesh);
    let r = check(&cage, &q, &ValidityOptions::default());
    println!("{}", r.summary());
    for p in &r.problems {
        println!("  {p}");
    }
    assert!(!r.valid);
    assert!(r.closed && r.manifold && r.oriented);
    // Independent: the plain solid-angle sum for every mesh vertex.
    let tris = cage_tris(&cage);
    let outside: Vec<u32> =
        (0..mesh.num_vertices()).filter(|&i| winding_exact(&tris, mesh.positions[i]) <= 0.5).map(|i| i as u32).collect();
    assert_eq!(outside.len(), 626);
    assert_eq!(r.outside, outside);
    // Independent: brute-force pairs.
    assert_eq!(r.self_intersections, brute_self_intersections(&cage));
    assert_eq!(r.triangles_crossing_mesh, brute_crossing_triangles(&cage, &mesh));
    assert!(!r.triangles_crossing_mesh.is_empty());
    println!(
        "beast: {} self-intersecting pairs, {} cage triangles crossing ({} pairs), {} outside, {} too close, \
         volume ratio {:.3}",
        r.self_intersections.len(),
        r.triangles_crossing_mesh.len(),
        r.mesh_crossing_pairs,
        r.outside.len(),
        r.too_close.len(),
        r.volume_ratio
    );
}

#[test]
fn sphere_in_sphere_cage() {
    let mesh = cagelab_testkit::icosphere(3);
    let q = MeshQuery::new(&mesh);
    let diag = mesh.bbox_diagonal();
    // An icosphere(1) of radius 1.5: its faces' inradius is > 1.4, so it encloses the unit sphere.
    let cage = sphere_cage(1, 1.5);
    let r = check(&cage, &q, &ValidityOptions { expected_genus: Some(0), ..Default::default() });
    assert!(r.valid, "{:?}", r.problems);
    assert_eq!(r.genus, Some(0));
    // Analytic figures: cage vertices at radius 1.5, mesh inside the unit sphere and outside the
    // inscribed sphere of its faces (radius > 0.99).
    assert!(r.mean_distance * diag >= 0.5 - 1e-12 && r.max_distance * diag <= 0.51, "{r:?}");
    let v_cage = cage.signed_volume();
    assert!((r.volume_ratio - v_cage / mesh.signed_volume()).abs() < 1e-12);
    assert!(r.min_clearance > 0.4 && r.min_clearance < 0.5);

    // The same cage at radius 1.0: vertices on the sphere, faces inside: crossings and outside
    // vertices, counted independently.
    let cage = sphere_cage(1, 1.0);
    let r = check(&cage, &q, &ValidityOptions::default());
    assert!(!r.valid);
    assert_eq!(r.triangles_crossing_mesh, brute_crossing_triangles(&cage, &mesh));
    let tris = cage_tris(&cage);
    let n_out = mesh.positions.iter().filter(|&&p| winding_exact(&tris, p) <= 0.5).count();
    assert!(n_out > 0);
    assert_eq!(r.outside.len(), n_out);
    assert!(r.self_intersections.is_empty());
}

#[test]
fn self_intersecting_cage() {
    let mesh = cagelab_testkit::icosphere(2);
    let q = MeshQuery::new(&mesh);
    let mut cage = sphere_cage(1, 1.5);
    // Pull one vertex through the sphere to the far side: its fan pierces the opposite faces.
    cage.positions[0] *= -1.2;
    let r = check(&cage, &q, &ValidityOptions::default());
    assert!(!r.valid);
    let brute = brute_self_intersections(&cage);
    assert!(!brute.is_empty());
    assert_eq!(r.self_intersections, brute);
    assert!(r.self_intersecting_polygons.len() >= 5);
    assert!(r.problems.iter().any(|p| p.contains("intersect")));
}

#[test]
fn clearance_on_a_cube() {
    let cube = |lo: f64, hi: f64| cagelab_testkit::polycube(&[lo, hi], &[lo, hi], &[lo, hi], |_, _, _| true);
    let mesh = cube(0.0, 1.0);
    let q = MeshQuery::new(&mesh);
    let diag = 3f64.sqrt();
    // Clearance 1e-4·diag ≈ 1.73e-4: a cage 0.5e-4 away is too close for all 8 corners,
    // one 2e-4 away is valid.
    let near = Cage::from_trimesh(&cube(-0.5e-4, 1.0 + 0.5e-4)).unwrap();
    let r = check(&near, &q, &ValidityOptions::default());
    assert!(!r.valid);
    assert_eq!(r.too_close.len(), 8);
    assert!(r.outside.is_empty() && r.triangles_crossing_mesh.is_empty());
    assert!((r.min_clearance - 0.5e-4).abs() < 1e-12);
    let far = Cage::from_trimesh(&cube(-2e-4, 1.0 + 2e-4)).unwrap();
    let r = check(&far, &q, &ValidityOptions::default());
    assert!(r.valid, "{:?}", r.problems);
    assert!((r.clearance - 1e-4 * diag).abs() < 1e-15);
    // A cage face exactly on the mesh face: touching counts.
    let touch = Cage::from_trimesh(&cagelab_testkit::polycube(&[-1.0, 1.0], &[-1.0, 2.0], &[-1.0, 2.0], |_, _, _| true)).unwrap();
    let r = check(&touch, &q, &ValidityOptions::default());
    assert!(!r.valid && !r.triangles_crossing_mesh.is_empty());
}

#[test]
fn topology_and_genus_problems() {
    let mesh = cagelab_testkit::icosphere(2);
    let q = MeshQuery::new(&mesh);
    let c = sphere_cage(1, 1.5);
    let open = Cage::new(c.positions.clone(), c.polygons[1..].to_vec()).unwrap();
    let r = check(&open, &q, &ValidityOptions::default());
    assert!(!r.valid && !r.closed);
    let r = check(&c, &q, &ValidityOptions { expected_genus: Some(1), ..Default::default() });
    assert!(!r.valid && r.problems.iter().any(|p| p.contains("genus")));
    // Flipped faces: still inside by |winding|, reported as inward.
    let flipped = Cage::new(c.positions.clone(), c.polygons.iter().map(|p| p.iter().rev().copied().collect()).collect()).unwrap();
    let r = check(&flipped, &q, &ValidityOptions::default());
    assert!(r.valid && !r.outward);
}

#[test]
fn symmetry_error() {
    let mesh = cagelab_testkit::icosphere(2);
    let q = MeshQuery::new(&mesh);
    let mut c = sphere_cage(1, 1.5);
    // Mirror x = 0: pair each vertex with its reflection (the icosphere is symmetric in x).
    let pairs: Vec<[u32; 2]> = (0..c.positions.len())
        .map(|i| {
            let m = c.positions[i] * DVec3::new(-1.0, 1.0, 1.0);
            let j = (0..c.positions.len()).min_by(|&a, &b| (c.positions[a] - m).length().total_cmp(&(c.positions[b] - m).length())).unwrap();
            [i as u32, j as u32]
        })
        .collect();
    let mirror = Mirror { normal: DVec3::X, offset: 0.0, pairs };
    let opts = ValidityOptions { mirror: Some(mirror), ..Default::default() };
    let r = check(&c, &q, &opts);
    assert!(r.symmetry_error.unwrap() < 1e-12);
    c.positions[3].y += 0.01;
    let r = check(&c, &q, &opts);
    let diag = mesh.bbox_diagonal();
    assert!((r.symmetry_error.unwrap() - 0.01 / diag).abs() < 1e-9);
}

#[test]
fn json_lists_are_capped_and_counts_are_not() {
    use cagelab_cage::validity::{ValidityReport, JSON_LIST_CAP};
    let n = JSON_LIST_CAP + 2345;
    let r = ValidityReport { outside: (0..n as u32).collect(), too_close: vec![7, 9], ..Default::default() };
    let j = r.to_json();
    assert_eq!(j["vertices_outside"], n);
    let out = j["outside"].as_array().unwrap();
    assert_eq!(out.len(), JSON_LIST_CAP);
    assert_eq!((out[0].as_u64(), out[JSON_LIST_CAP - 1].as_u64()), (Some(0), Some(JSON_LIST_CAP as u64 - 1)));
    assert_eq!(j["too_close"], serde_json::json!([7, 9]));
}

/// The restricted checks the inflation and tightening call after each step (`only` flags) against
/// brute force over all pairs: self-intersections with a flagged triangle, and (cage, mesh)
/// triangle pairs that meet for flagged cage triangles.
#[test]
fn flagged_checks_match_brute_force() {
    use cagelab_cage::validity::{mesh_crossings, self_intersections};
    let mut cage = sphere_cage(1, 1.5);
    cage.positions[0] *= -1.2;
    let all = brute_self_intersections(&cage);
    let mesh = cagelab_mesh::io::read_path(data("meshes/beast.obj")).unwrap();
    let beast = Cage::read_path(data("cages/beast_cage.obj")).unwrap();
    let q = MeshQuery::new(&mesh);
    let bt = cage_tris(&beast);
    let mut pairs = Vec::new();
    for (i, t) in bt.iter().enumerate() {
        for f in 0..mesh.num_faces() {
            if triangles_meet(*t, mesh.tri(f)) {
                pairs.push([i as u32, f as u32]);
            }
        }
    }
    assert!(!pairs.is_empty() && !all.is_empty());
    for k in [1usize, 2, 3, 7] {
        let flags: Vec<bool> = (0..cage.triangles.len()).map(|t| t % k == 0).collect();
        let want: Vec<[u32; 2]> = all.iter().copied().filter(|p| flags[p[0] as usize] || flags[p[1] as usize]).collect();
        assert_eq!(self_intersections(&cage, Some(&flags)), want, "every {k}th triangle flagged");
        let flags: Vec<bool> = (0..beast.triangles.len()).map(|t| t % k == 0).collect();
        let want: Vec<[u32; 2]> = pairs.iter().copied().filter(|p| flags[p[0] as usize]).collect();
        assert_eq!(mesh_crossings(&beast, &q, Some(&flags)), want, "every {k}th cage triangle flagged");
    }
    assert_eq!(self_intersections(&cage, None), all);
    assert_eq!(mesh_crossings(&beast, &q, None), pairs);
}
