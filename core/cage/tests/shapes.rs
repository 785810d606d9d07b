//! Base complex on analytic shapes: capped cylinder (sections on the skin, big, orthogonal),
//! polycube T and X (joints with every section edge, no Steiner left), torus and a genus-2 slab
//! (cage genus = mesh genus, loops from the automatic skeleton), a mirrored polycube character
//! (exactly symmetric sections).
mod common;

use cagelab_cage::{base_complex, BaseOptions, SymmetryMode};
use cagelab_field::{Field, FieldOptions};
use cagelab_mesh::topology;
use cagelab_mesh::{DVec3, TriMesh};
use cagelab_skeleton::bending::{self, BendingNode};
use cagelab_skeleton::{branches, Skeleton};
use cagelab_testkit::{cylinder, even, polycube, torus};

/// A polyline skeleton from the centre to each end (`k` nodes per arm, centre shared).
fn star(center: DVec3, ends: &[DVec3], k: usize) -> Skeleton {
    let mut nodes = vec![center];
    let mut edges = Vec::new();
    for &e in ends {
        let mut prev = 0u32;
        for i in 1..=k {
            nodes.push(center.lerp(e, i as f64 / k as f64));
            let id = nodes.len() as u32 - 1;
            edges.push([prev, id]);
            prev = id;
        }
    }
    Skeleton::new(nodes, edges)
}

fn mid_bending(s: &Skeleton, ts: &[f64]) -> Vec<BendingNode> {
    let bs = branches::branches(s);
    (0..bs.len() as u32).flat_map(|b| ts.iter().map(move |&t| (b, t))).map(|(b, t)| bending::at(s, &bs, b, t).unwrap()).collect()
}

fn polygon_vector_area(p: &[DVec3]) -> DVec3 {
    (0..p.len()).map(|k| p[k].cross(p[(k + 1) % p.len()])).sum::<DVec3>() * 0.5
}

#[test]
fn capped_cylinder_sections_on_the_skin_large_and_orthogonal() {
    let (r, l) = (1.0, 6.0);
    let mesh = cylinder(r, l, 96, 24);
    let diag = mesh.bbox_diagonal();
    let skel = Skeleton::new((0..=8).map(|i| DVec3::new(0.0, 0.0, -2.0 + 0.5 * i as f64)).collect(), (0..8).map(|i| [i, i + 1]).collect());
    let field = Field::build(&mesh, &skel, &FieldOptions::default(), &mut |_| {}).unwrap();
    let bn = mid_bending(&skel, &[0.25, 0.5, 0.75]);
    let opts = BaseOptions { symmetry: SymmetryMode::Off, ..Default::default() };
    let bc = base_complex(&mesh, &skel, &field, &bn, &opts, &mut |_, _| {}).unwrap();
    common::assert_closed_manifold(&bc, 0, "cylinder");
    assert_eq!(bc.cage.num_vertices(), 4 * (3 + 2));
    for s in &bc.sections {
        for p in &s.points {
            let d = cagelab_mesh::query::naive::closest_point(&mesh, *p).distance;
            assert!(d <= 1e-6 * diag, "section vertex {p} is {d} off the skin");
        }
    }
    // the three bending sections in the straight middle: area and orthogonality
    for s in bc.sections.iter().filter(|s| matches!(bc.control_nodes[s.node as usize].kind, cagelab_cage::ControlKind::Bending(_))) {
        let a = polygon_vector_area(&s.points);
        let angle = a.normalize().dot(DVec3::Z).clamp(-1.0, 1.0).acos().to_degrees();
        println!("cylinder section at z {:.2}: area {:.4} (2R² = {}), tilt {angle:.3}°", s.center.z, a.length(), 2.0 * r * r);
        assert!(a.length() >= 0.8 * 2.0 * r * r);
        assert!(angle <= 2.0, "section tilted by {angle}°");
    }
}

/// Polycube plus (X, 4 arms) or tee (3 arms), one cell thick, arms 3 cells long from the centre cell.
fn cross_mesh(arms: &[(i32, i32)]) -> TriMesh {
    let xs = even(-3.5, 3.5, 7);
    let zs = [-0.5, 0.5];
    polycube(&xs, &xs, &zs, |i, j, _| {
        let (x, y) = (i as i32 - 3, j as i32 - 3);
        (x == 0 && y == 0) || arms.iter().any(|&(dx, dy)| (1..=3).any(|s| x == dx * s && y == dy * s))
    })
}

fn check_cross(arms: &[(i32, i32)], what: &str) {
    let mesh = cross_mesh(arms);
    let ends: Vec<DVec3> = arms.iter().map(|&(dx, dy)| DVec3::new(3.0 * dx as f64, 3.0 * dy as f64, 0.0)).collect();
    let skel = star(DVec3::ZERO, &ends, 6);
    let field = Field::build(&mesh, &skel, &FieldOptions::default(), &mut |_| {}).unwrap();
    let bn = mid_bending(&skel, &[0.5]);
    for sides in [4, 6] {
        let opts = BaseOptions { sides, ..Default::default() };
        let bc = base_complex(&mesh, &skel, &field, &bn, &opts, &mut |_, _| {}).unwrap();
        let w = format!("{what} n={sides}");
        common::assert_closed_manifold(&bc, 0, &w);
        common::assert_section_edges_in_cage(&bc, &w);
        let r = &bc.report;
        println!("{w}: {} vertices, {} faces, Steiner +{} −{}, symmetry {:?}", r.vertices, r.faces, r.steiner_added, r.steiner_removed, r.symmetry_error);
        assert_eq!(r.steiner_added, r.steiner_removed, "{w}: Steiner vertices left");
        assert_eq!(bc.cage.num_vertices(), sides * 2 * arms.len(), "{w}: n·(bending + leaves)");
    }
}

#[test]
fn polycube_tee_and_plus_joints() {
    check_cross(&[(1, 0), (-1, 0), (0, -1)], "tee (Y, 3 branches)");
    check_cross(&[(1, 0), (-1, 0), (0, 1), (0, -1)], "plus (X, 4 branches)");
}

fn check_genus(mesh: &TriMesh, genus: i64, what: &str) {
    let t = topology::analyze(mesh);
    assert_eq!(t.genus, Some(genus), "{what}: test mesh");
    let (skel, bn, field) = common::auto_setup(mesh);
    assert_eq!(common::cycles(&skel), genus, "{what}: the automatic skeleton has {} loops", common::cycles(&skel));
    for sides in [4, 6] {
        let opts = BaseOptions { sides, ..Default::default() };
        let bc = base_complex(mesh, &skel, &field, &bn, &opts, &mut |_, _| {}).unwrap();
        common::assert_closed_manifold(&bc, genus, &format!("{what} n={sides}"));
        println!("{what} n={sides}: {} control nodes, {} vertices, {} faces, genus {}", bc.report.control_nodes, bc.report.vertices, bc.report.faces, bc.report.genus);
    }
}

#[test]
fn torus_cage_has_genus_one() {
    check_genus(&torus(3.0, 1.0, 96, 32), 1, "torus");
}

#[test]
fn two_hole_polycube_cage_has_genus_two() {
    let mesh = polycube(&even(0.0, 5.0, 5), &even(0.0, 3.0, 3), &[0.0, 1.0], |i, j, _| !((i == 1 || i == 3) && j == 1));
    check_genus(&mesh, 2, "genus-2 slab");
}

/// A character mirrored about x = 0 (and about no other plane): legs, torso, arms, head; torso
/// and head two cells deep, limbs one.
fn mirrored_character() -> TriMesh {
    let xs = even(-3.5, 3.5, 7);
    let ys = even(0.0, 9.0, 9);
    polycube(&xs, &ys, &[0.0, 1.0, 2.0], |i, j, k| {
        let leg = (i == 2 || i == 4) && j < 4 && k == 0;
        let torso = (2..=4).contains(&i) && (4..7).contains(&j);
        let arm = j == 6 && !(2..=4).contains(&i) && k == 0;
        let head = i == 3 && j >= 7;
        leg || torso || arm || head
    })
}

/// Skeleton from straight bones (pairs of points), each split into `k` edges; equal points merge.
fn bones(list: &[(DVec3, DVec3)], k: usize) -> Skeleton {
    let mut nodes: Vec<DVec3> = Vec::new();
    let id = |p: DVec3, nodes: &mut Vec<DVec3>| -> u32 {
        if let Some(i) = nodes.iter().position(|q| (*q - p).length() < 1e-12) {
            return i as u32;
        }
        nodes.push(p);
        nodes.len() as u32 - 1
    };
    let mut edges = Vec::new();
    for &(a, b) in list {
        let mut prev = id(a, &mut nodes);
        for i in 1..=k {
            let q = id(a.lerp(b, i as f64 / k as f64), &mut nodes);
            edges.push([prev, q]);
            prev = q;
        }
    }
    Skeleton::new(nodes, edges)
}

#[test]
fn mirrored_character_gets_exactly_symmetric_sections() {
    let mesh = mirrored_character();
    let diag = mesh.bbox_diagonal();
    let v = DVec3::new;
    let (hip, chest) = (v(0.0, 4.5, 1.0), v(0.0, 6.5, 1.0));
    // a symmetric rig, except the right limbs' bones are a little off (as a hand-placed rig is)
    let skel = bones(
        &[
            (hip, chest),
            (chest, v(0.0, 8.5, 1.0)),
            (hip, v(-1.0, 4.0, 0.5)),
            (v(-1.0, 4.0, 0.5), v(-1.0, 0.5, 0.5)),
            (hip, v(1.02, 4.0, 0.5)),
            (v(1.02, 4.0, 0.5), v(0.97, 0.45, 0.52)),
            (chest, v(-1.5, 6.5, 0.5)),
            (v(-1.5, 6.5, 0.5), v(-3.0, 6.5, 0.5)),
            (chest, v(1.5, 6.48, 0.5)),
            (v(1.5, 6.48, 0.5), v(3.05, 6.53, 0.47)),
        ],
        6,
    );
    let field = Field::build(&mesh, &skel, &FieldOptions::default(), &mut |_| {}).unwrap();
    let bs = branches::branches(&skel);
    let bn: Vec<BendingNode> = (0..bs.len() as u32).map(|b| bending::at(&skel, &bs, b, if b % 2 == 0 { 0.5 } else { 0.45 }).unwrap()).collect();
    // without symmetry the sections are not mirror images (the rig and the field grid are not)
    let off = BaseOptions { symmetry: SymmetryMode::Off, ..Default::default() };
    let plain = base_complex(&mesh, &skel, &field, &bn, &off, &mut |_, _| {}).unwrap();
    let bc = base_complex(&mesh, &skel, &field, &bn, &BaseOptions::default(), &mut |_, _| {}).unwrap();
    common::assert_closed_manifold(&bc, 0, "character");
    let r = &bc.report;
    let pl = bc.plane.expect("symmetry plane found and used");
    println!(
        "character: plane n {:?} d {:.2e}, error {:?}, {} sections paired, {} self-symmetric, residual {:.1e}",
        pl.normal, pl.offset, r.symmetry_error, r.sections_paired, r.sections_self_symmetric, r.symmetry_residual
    );
    assert!(pl.normal.x.abs() >= 1.0 - 1e-9 && pl.offset.abs() <= 1e-9 * diag, "plane {pl:?} is not x = 0");
    assert_eq!(r.sections_paired, 8, "legs and arms: bending and leaf sections pair up");
    let (mut checked, mut before) = (0, 0.0f64);
    for (i, m) in bc.mirror.iter().enumerate() {
        let Some(j) = m else { continue };
        let mirror = |p: DVec3| DVec3::new(-p.x, p.y, p.z);
        let err = (mirror(bc.cage.positions[i]) - bc.cage.positions[*j as usize]).length();
        assert!(err <= 1e-9 * diag, "vertex {i} and its mirror {j} differ by {err}");
        before = before.max((mirror(plain.cage.positions[i]) - plain.cage.positions[*j as usize]).length());
        checked += 1;
    }
    println!("character: {checked} mirrored vertices; before symmetrisation up to {:.2e}·diag apart", before / diag);
    assert!(checked >= 8 * 4);
    assert!(before > 1e-4 * diag, "the test needs an asymmetric start");
}
