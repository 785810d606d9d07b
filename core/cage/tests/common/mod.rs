//! Checks shared by the cage tests, computed independently of the code under test: topology from
//! the fan-triangulated polygons, exact segment/triangle crossings (robust predicates) for the
//! section disjointness, and the automatic setup (skeleton, suggested bending nodes, field).
#![allow(dead_code)]

use cagelab_cage::BaseComplex;
use cagelab_field::{Field, FieldOptions};
use cagelab_mesh::query::MeshQuery;
use cagelab_mesh::{topology, DVec3, TriMesh};
use cagelab_skeleton::bending::{self, BendingNode};
use cagelab_skeleton::{auto, Skeleton};
use robust::{orient3d, Coord3D};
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

fn c3(p: DVec3) -> Coord3D<f64> {
    Coord3D { x: p.x, y: p.y, z: p.z }
}
fn o3(a: DVec3, b: DVec3, c: DVec3, d: DVec3) -> f64 {
    orient3d(c3(a), c3(b), c3(c), c3(d))
}

/// Does segment pq touch triangle abc? (exact; a segment lying in the triangle's plane counts as
/// not touching — coplanar overlaps do not occur between distinct cutting sections)
pub fn segment_touches_triangle(p: DVec3, q: DVec3, a: DVec3, b: DVec3, c: DVec3) -> bool {
    let (sp, sq) = (o3(a, b, c, p), o3(a, b, c, q));
    if (sp > 0.0 && sq > 0.0) || (sp < 0.0 && sq < 0.0) || (sp == 0.0 && sq == 0.0) {
        return false;
    }
    let (s1, s2, s3) = (o3(p, q, a, b), o3(p, q, b, c), o3(p, q, c, a));
    (s1 >= 0.0 && s2 >= 0.0 && s3 >= 0.0) || (s1 <= 0.0 && s2 <= 0.0 && s3 <= 0.0)
}

pub fn triangles_touch(t: [DVec3; 3], u: [DVec3; 3]) -> bool {
    (0..3).any(|k| segment_touches_triangle(t[k], t[(k + 1) % 3], u[0], u[1], u[2]))
        || (0..3).any(|k| segment_touches_triangle(u[k], u[(k + 1) % 3], t[0], t[1], t[2]))
}

fn fan(p: &[DVec3]) -> Vec<[DVec3; 3]> {
    (1..p.len() - 1).map(|k| [p[0], p[k], p[k + 1]]).collect()
}

/// Pairs of sections (i, j) whose polygons (fan-triangulated) touch.
pub fn touching_sections(bc: &BaseComplex) -> Vec<(usize, usize)> {
    let tris: Vec<Vec<[DVec3; 3]>> = bc.sections.iter().map(|s| fan(&s.points)).collect();
    let bbox = |s: &[DVec3]| {
        let lo = s.iter().fold(DVec3::splat(f64::INFINITY), |a, b| a.min(*b));
        let hi = s.iter().fold(DVec3::splat(f64::NEG_INFINITY), |a, b| a.max(*b));
        (lo, hi)
    };
    let mut out = Vec::new();
    for i in 0..tris.len() {
        for j in i + 1..tris.len() {
            let (a, b) = (bbox(&bc.sections[i].points), bbox(&bc.sections[j].points));
            if (0..3).any(|k| a.1[k] < b.0[k] || b.1[k] < a.0[k]) {
                continue;
            }
            if tris[i].iter().any(|t| tris[j].iter().any(|u| triangles_touch(*t, *u))) {
                out.push((i, j));
            }
        }
    }
    out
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
