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

/// Checks one Auto cage result against an independent recount; returns it.
fn honest(name: &str, mesh: &cagelab_mesh::TriMesh, opts: &AutoOptions) -> cagelab_cage::pipeline::AutoCage {
    let mut stages = Vec::new();
    let r = auto_cage(mesh, opts, &mut |s, _| stages.push(s.to_string()), &|| false).unwrap();
    let rep = &r.report;
    println!("{name}: {} vertices, {} faces, path {}; {}", r.cage.num_vertices(), r.cage.polygons.len(), r.path_text(), rep.summary());
    assert!(stages.iter().any(|s| s == "inflation") && stages.iter().any(|s| s == "base complex"));
    // Refinement splits edges (on a VALID result and on an INVALID one that tried it): the base
    // complex's vertices come first, the additions after; otherwise the connectivity is the base's.
    // The loose refinement (a VALID cage still loose) adds vertices too, counted apart.
    if let FallbackPath::Refined { vertices, .. } = r.path {
        assert_eq!(vertices + r.loose_vertices, r.refined_vertices, "{name}");
    }
    assert!(r.loose_vertices <= r.refined_vertices, "{name}");
    if r.loose_vertices > 0 {
        assert!(r.path_text().contains(&format!("{} vertices added where the cage was loose", r.loose_vertices)), "{name}");
    }
    // The mirror kept with the result pairs the added vertices too.
    if let Some(m) = &r.mirror {
        assert!(m.error(&r.cage.positions) < 1e-9, "{name}: mirror error {}", m.error(&r.cage.positions));
        assert!(m.pairs.iter().flatten().all(|&v| (v as usize) < r.cage.num_vertices()), "{name}");
    }
    if r.refined_vertices > 0 {
        assert_eq!(r.cage.num_vertices(), r.base.cage.num_vertices() + r.refined_vertices, "{name}");
    } else {
        assert_eq!(r.cage.polygons, r.base.cage.polygons, "{name}: inflation keeps the base complex's connectivity");
    }
    assert_eq!(rep.valid, r.path != FallbackPath::Invalid, "{name}");
    assert_eq!(rep.valid, rep.problems.is_empty(), "{name}");
    // Independent recount: plain solid-angle sums and all-pairs exact tests.
    let t: Vec<[DVec3; 3]> = r.cage.triangles.iter().map(|t| t.map(|i| r.cage.positions[i as usize])).collect();
    let outside = mesh.positions.iter().filter(|&&p| common::winding(&t, p) <= 0.5).count();
    assert_eq!(outside, rep.outside.len(), "{name}");
    let pairs = (0..t.len())
        .flat_map(|i| (i + 1..t.len()).map(move |j| (i, j)))
        .filter(|&(i, j)| adjacent_triangles_meet(r.cage.triangles[i], t[i], r.cage.triangles[j], t[j]))
        .count();
    assert_eq!(pairs, rep.self_intersections.len(), "{name}");
    if let Some(e) = rep.symmetry_error {
        assert!(e < 1e-9, "{name}: symmetry error {e}");
    }
    r
}

#[test]
fn eleven_models_are_valid_and_every_verdict_is_honest() {
    // Fully automatic VALID today (issue 16): eight directly (dance thanks to face samples, arm
    // once its thumb and knuckle stubs get no tube), homer, homer_simple and knight through
    // bending nodes (homer and homer_simple with the wider margin).
    for name in ["horse", "spot", "cat", "dinopet", "lion", "animal", "dance", "arm", "homer", "homer_simple", "knight"] {
        let mesh = load(name);
        let r = honest(name, &mesh, &AutoOptions::default());
        assert!(r.report.valid, "{name}: {:?}", r.report.problems);
        assert!(r.report.volume_ratio < 3.0, "{name}: volume ratio {}", r.report.volume_ratio);
    }
}

#[test]
fn limbs_that_cannot_clear_are_merged_and_the_cage_is_valid() {
    // Cheburashka's arms rest against its body: no tube pair fits the gap, so the merging rung
    // shortens the arms' branches or gives them no tube of their own, and the cut again is VALID.
    let mesh = load("cheburashka");
    // On the pipeline's default field (the coarse first try is another path to VALID).
    let fine = AutoOptions { coarse_field_unknowns: 0, ..Default::default() };
    let r = honest("cheburashka", &mesh, &fine);
    assert!(r.report.valid, "{:?}", r.report.problems);
    assert!(r.merged_limbs + r.trimmed_limbs >= 1, "path {}", r.path_text());
    assert!(r.path_text().contains("merged") || r.path_text().contains("shortened"), "{}", r.path_text());
    // Without the rung it stays INVALID (so the rung is what made it VALID).
    let off = honest("cheburashka (no merging)", &mesh, &AutoOptions { merge_rounds: 0, straight_rung: false, ..fine });
    assert!(!off.report.valid);
    assert_eq!(off.merged_limbs + off.trimmed_limbs, 0);
}

#[test]
fn straight_tubes_are_the_last_rung_and_the_cow_is_valid() {
    // Without shortened limbs (which make it VALID first) and with one merging round, the cow's
    // suggested bending nodes fold its head's tube whatever the other rungs do (INVALID: 356
    // mesh vertices outside); the same skeleton without the bending nodes of the branches that
    // own the violations is VALID.
    let mesh = load("cow");
    let r = honest("cow (no shortening)", &mesh, &AutoOptions { trim_frac: 0.0, merge_rounds: 1, coarse_field_unknowns: 0, ..Default::default() });
    assert!(r.report.valid, "{:?}", r.report.problems);
    assert!(r.straightened > 0, "path {}", r.path_text());
    assert!(r.path_text().contains("straight tubes"), "{}", r.path_text());
}

#[test]
fn limbs_are_shortened_at_crowded_tips_and_the_armadillo_is_valid() {
    // Armadillo's toes crowd its feet's leaf sections (INVALID after every other rung: 69 mesh
    // vertices outside); shortening the limbs that own the violations makes it VALID. On this
    // field alone that takes the rungs the main pass's patience (at the default 12 it ends
    // INVALID there; the default run is VALID on the coarse field, through straight tubes and
    // shortened limbs, see the README's table).
    let mesh = load("armadillo");
    let r = honest("armadillo", &mesh, &AutoOptions { coarse_field_unknowns: 0, rung_patience: 25, ..Default::default() });
    assert!(r.report.valid, "{:?}", r.report.problems);
    assert!(r.trimmed_limbs > 0, "path {}", r.path_text());
    assert!(r.path_text().contains("shortened at the tip"), "{}", r.path_text());
}

#[test]
fn an_invalid_verdict_is_honest() {
    // Without the ladder (one margin, no bending nodes added, no refinement) homer_simple's legs,
    // 0.018 of the diagonal apart, stay INVALID: the verdict must say so and agree with the recount.
    let opts = AutoOptions {
        margins: vec![2e-3],
        fallback_rounds: 0,
        refine_rounds: 0,
        merge_rounds: 0,
        straight_rung: false,
        ..Default::default()
    };
    let r = honest("homer_simple (no ladder)", &load("homer_simple"), &opts);
    assert!(!r.report.valid);
    assert_eq!(r.path, FallbackPath::Invalid);
    // INVALID on the coarse field, so the finer one was tried too (and the path says so).
    assert!(r.finer_field && r.path_text().contains("finer field"), "{}", r.path_text());
}

#[test]
fn cancel_stops_with_an_error() {
    let mesh = load("homer_simple");
    let e = auto_cage(&mesh, &AutoOptions::default(), &mut |_, _| {}, &|| true).unwrap_err();
    assert!(e.to_string().contains("cancelled"), "{e}");
}


#[test]
fn shortened_limbs_are_tried_first_and_give_the_same_cow() {
    // The cow's direct pass is INVALID at its crowded tips; with the limbs that own the
    // violations shortened it is VALID directly, so that try comes before the bending-node rungs.
    let mesh = load("cow");
    let r = honest("cow", &mesh, &AutoOptions::default());
    assert!(r.report.valid, "{:?}", r.report.problems);
    assert!(r.trimmed_limbs > 0 && r.merged_limbs == 0 && r.added_bending.is_empty(), "path {}", r.path_text());
    assert!(r.stage_ms.iter().any(|(n, _)| n.starts_with("trimmed first")), "{:?}", r.stage_ms);
    // The full ladder reaches the same cage after the bending-node rungs: the try changes the
    // order, not the result (and the rungs that repeat a pass reuse its field and inflation).
    let off = honest("cow (trimmed first off)", &mesh, &AutoOptions { trim_first: false, ..Default::default() });
    assert!(off.report.valid && off.trimmed_limbs == r.trimmed_limbs, "path {}", off.path_text());
    assert_eq!(off.cage.positions, r.cage.positions);
    assert!(off.stage_ms.len() > r.stage_ms.len());
}
