//! *Auto cage* end to end on small shared meshes: the result's verdict is the exact report's (an
//! independent recount of outside vertices and self-intersections agrees), the fallback path
//! matches it, the connectivity is the final base complex's, symmetry is kept, and Cancel stops
//! with an error (the caller keeps its previous state).

mod common;

use cagelab_cage::intersect::adjacent_triangles_meet;
use cagelab_cage::pipeline::{auto_cage, AutoOptions, FallbackPath};
use cagelab_mesh::DVec3;

fn load(name: &str) -> cagelab_mesh::TriMesh {
    cagelab_mesh::io::read_path(format!("{}/../../data/meshes/{name}.obj", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

#[test]
fn six_models_are_valid_and_every_verdict_is_honest() {
    // Fully automatic VALID today (issue 16): horse, spot, cat, dinopet, lion, animal;
    // homer_simple is not (its legs are 0.018 of the diagonal apart) and checks that an INVALID
    // verdict is honest.
    let valid = ["horse", "spot", "cat", "dinopet", "lion", "animal"];
    for name in valid.into_iter().chain(["homer_simple"]) {
        let mesh = load(name);
        let mut stages = Vec::new();
        let r = auto_cage(&mesh, &AutoOptions::default(), &mut |s, _| stages.push(s.to_string()), &|| false).unwrap();
        let rep = &r.report;
        println!("{name}: {} vertices, {} faces, path {}; {}", r.cage.num_vertices(), r.cage.polygons.len(), r.path.describe(), rep.summary());
        assert!(stages.iter().any(|s| s == "inflation") && stages.iter().any(|s| s == "base complex"));
        assert_eq!(r.cage.polygons, r.base.cage.polygons, "{name}: inflation keeps the base complex's connectivity");
        assert_eq!(rep.valid, r.path != FallbackPath::Invalid, "{name}");
        assert_eq!(rep.valid, rep.problems.is_empty(), "{name}");
        // Independent recount: plain solid-angle sums and all-pairs exact tests.
        let t: Vec<[DVec3; 3]> = r.cage.triangles.iter().map(|t| t.map(|i| r.cage.positions[i as usize])).collect();
        let outside = mesh
            .positions
            .iter()
            .filter(|&&p| common::winding(&t, p) <= 0.5)
            .count();
        assert_eq!(outside, rep.outside.len(), "{name}");
        let pairs = (0..t.len())
            .flat_map(|i| (i + 1..t.len()).map(move |j| (i, j)))
            .filter(|&(i, j)| adjacent_triangles_meet(r.cage.triangles[i], t[i], r.cage.triangles[j], t[j]))
            .count();
        assert_eq!(pairs, rep.self_intersections.len(), "{name}");
        if let Some(e) = rep.symmetry_error {
            assert!(e < 1e-9, "{name}: symmetry error {e}");
        }
        if valid.contains(&name) {
            assert!(rep.valid, "{name}: {:?}", rep.problems);
            assert!(rep.volume_ratio < 3.0, "{name}: volume ratio {}", rep.volume_ratio);
        }
    }
}

#[test]
fn cancel_stops_with_an_error() {
    let mesh = load("homer_simple");
    let e = auto_cage(&mesh, &AutoOptions::default(), &mut |_, _| {}, &|| true).unwrap_err();
    assert!(e.to_string().contains("cancelled"), "{e}");
}

