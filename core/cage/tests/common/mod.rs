//! Checks shared by the cage tests, computed independently of the code under test: topology from
//! the polygons themselves (directed edge counts, Euler characteristic), and the automatic setup
//! (skeleton, suggested bending nodes, field).
#![allow(dead_code)]

use cagelab_cage::BaseComplex;
use cagelab_field::{Field, FieldOptions};
use cagelab_mesh::query::MeshQuery;
use cagelab_mesh::{topology, DVec3, TriMesh};
use cagelab_skeleton::bending::{self, BendingNode};
use cagelab_skeleton::{auto, Skeleton};
use std::collections::HashMap;

pub const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data");

pub fn load(name: &str) -> TriMesh {
    let p = format!("{DATA}/meshes/{name}.obj");
    assert!(std::path::Path::new(&p).exists(), "test data missing: {p} (the test data is part of the repo)");
    cagelab_mesh::io::read_path(&p).unwrap()
}

/// Automatic skeleton, suggested bending nodes (moved inside), field.
pub fn auto_setup(mesh: &TriMesh) -> (Skeleton, Vec<BendingNode>, Field) {
    let q = MeshQuery::new(mesh);
    let s = auto::skeletonize_with(mesh, &q, &auto::AutoOptions::default(), &mut |_| {}).unwrap();
    let bn = bending::suggest_inside(&s, &q, &bending::SuggestOptions::default()).unwrap();
    let f = Field::build(mesh, &s, &FieldOptions::default(), &mut |_| {}).unwrap();
    (s, bn, f)
}

/// Cycle rank of a graph: E − V + components.
pub fn cycles(s: &Skeleton) -> i64 {
    s.edges.len() as i64 - s.nodes.len() as i64 + s.components().1 as i64
}

/// Closed, oriented, 2-manifold (edges and vertices), genus: asserted from the polygons alone
/// (directed edge counts and vertex fans), not from the code's own report.
pub fn assert_closed_manifold(bc: &BaseComplex, genus: i64, what: &str) {
    let c = &bc.cage;
    let mut dir: HashMap<(u32, u32), usize> = HashMap::new();
    for p in &c.polygons {
        assert!(p.len() >= 3, "{what}: polygon with {} vertices", p.len());
        for k in 0..p.len() {
            *dir.entry((p[k], p[(k + 1) % p.len()])).or_default() += 1;
        }
    }
    for (&(u, v), &m) in &dir {
        assert_eq!(m, 1, "{what}: directed edge {u}→{v} used {m} times (not oriented / not manifold)");
        assert!(dir.contains_key(&(v, u)), "{what}: edge {u}–{v} has one face (open cage)");
    }
    let t = topology::analyze(&c.trimesh());
    assert!(t.closed && t.manifold && t.oriented, "{what}: {t:?}");
    assert_eq!(t.unreferenced_vertices, 0, "{what}");
    // Euler characteristic of the polygon mesh itself
    let e = dir.len() as i64 / 2;
    let chi = c.num_vertices() as i64 - e + c.polygons.len() as i64;
    assert_eq!(chi, 2 * t.components as i64 - 2 * genus, "{what}: χ = {chi}, components {}", t.components);
    assert!(c.signed_volume() > 0.0, "{what}: faces point inward");
}

/// Pairs of sections (i, j) whose polygons (fan-triangulated) touch, by the crate's exact
/// triangle test (itself checked on hand-made pairs in `predicates`).
pub fn touching_sections(bc: &BaseComplex) -> Vec<(usize, usize)> {
    let polys: Vec<&[DVec3]> = bc.sections.iter().map(|s| s.points.as_slice()).collect();
    cagelab_cage::disjoint::touching_pairs(&polys)
}

/// Every edge of every section is an edge of the cage (both directions used).
pub fn assert_section_edges_in_cage(bc: &BaseComplex, what: &str) {
    let n = bc.report.sides as u32;
    let mut dir = std::collections::HashSet::new();
    for p in &bc.cage.polygons {
        for k in 0..p.len() {
            dir.insert((p[k], p[(k + 1) % p.len()]));
        }
    }
    for s in 0..bc.sections.len() as u32 {
        for k in 0..n {
            let (u, v) = (s * n + k, s * n + (k + 1) % n);
            assert!(dir.contains(&(u, v)) && dir.contains(&(v, u)), "{what}: section {s} edge {k} missing");
        }
    }
}

/// Generalized winding number of `tris` (#T triangles, 3 corners each) at `p`: the plain sum of
/// Van Oosterom–Strackee solid angles / 4π, no BVH, no far-field approximation.
pub fn winding(tris: &[[DVec3; 3]], p: DVec3) -> f64 {
    tris.iter()
        .map(|tr| {
            let (a, b, c) = (tr[0] - p, tr[1] - p, tr[2] - p);
            let (la, lb, lc) = (a.length(), b.length(), c.length());
            2.0 * a.dot(b.cross(c)).atan2(la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la)
        })
        .sum::<f64>()
        / (4.0 * std::f64::consts::PI)
}
