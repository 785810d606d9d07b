//! The 18 shared meshes, fully automatic (automatic skeleton, suggested bending nodes, field),
//! n = 4, 6, 8 and 12: closed, oriented, 2-manifold, genus = mesh genus, vertex count
//! n·(|B| + |L| + middles) with no Steiner vertex left, sections pairwise disjoint, the section
//! preview equal to the sections used. Prints per
//! model the control nodes, vertices, faces, symmetry error and base-complex time.
mod common;

use cagelab_cage::{base_complex, preview_sections, BaseOptions};
use cagelab_mesh::topology;

fn check(name: &str, sides_list: &[usize]) {
    let mesh = common::load(name);
    let genus = topology::analyze(&mesh).genus.unwrap();
    let (skel, bn, field) = common::auto_setup(&mesh);
    let leaves = skel.valences().iter().filter(|&&v| v == 1).count();
    for &sides in sides_list {
        let opts = BaseOptions { sides, ..Default::default() };
        let t0 = std::time::Instant::now();
        let mut stages: Vec<String> = Vec::new();
        let mut on_stage = |st: &str, _: f64| {
            if stages.last().is_none_or(|l| l != st) {
                stages.push(st.to_string());
            }
        };
        let bc = match base_complex(&mesh, &skel, &field, &bn, &opts, &mut on_stage) {
            Ok(bc) => bc,
            Err(e) => panic!("{name} n={sides}: {e}"),
        };
        let ms = t0.elapsed().as_secs_f64() * 1e3;
        let r = &bc.report;
        let what = format!("{name} n={sides}");
        // the progress bar's stages, in pipeline order (a dropped bending node repeats the middle)
        let order = ["symmetry plane", "control nodes", "sections", "symmetry", "tubes", "branch joints", "assemble", "done"];
        for st in order.iter().filter(|&&s| s != "symmetry" || r.symmetry_used) {
            assert!(stages.iter().any(|s| s == st), "{what}: no {st:?} stage in {stages:?}");
        }
        assert_eq!(stages.first().map(String::as_str), Some("symmetry plane"));
        assert_eq!(stages.last().map(String::as_str), Some("done"));
        common::assert_closed_manifold(&bc, genus, &what);
        common::assert_section_edges_in_cage(&bc, &what);
        assert_eq!(r.leaves, leaves, "{what}: one section per leaf");
        assert!(r.bending_nodes <= bn.len());
        assert_eq!(r.control_nodes, r.bending_nodes + r.leaves + r.middle_sections);
        assert_eq!(r.steiner_added, r.steiner_removed, "{what}: Steiner vertices left");
        assert_eq!(bc.cage.num_vertices(), sides * r.control_nodes, "{what}: C_v = n·(|B| + |L| + middles)");
        // the preview the app draws while adjusting is the sections Generate then uses
        if !r.warnings.iter().any(|w| w.contains("first assembly")) {
            let pv = preview_sections(&mesh, &skel, &field, &bn, &opts).unwrap();
            assert_eq!(pv.sections.len(), bc.sections.len(), "{what}: preview sections");
            for (a, b) in pv.sections.iter().zip(&bc.sections) {
                assert_eq!(a.points, b.points, "{what}: preview section {}", a.node);
            }
        }
        let touching = common::touching_sections(&bc);
        println!(
            "{name:<13} n={sides} faces {:>6}  BN {:>3}/{:<3} leaves {:>2} middles {:>2} control {:>3}  C_v {:>4} C_f {:>4} \
             (tri {:>4} quad {:>3})  steiner +{}  sym err {:.4} used {}  residual {:.1e}  touching {:?}  {ms:.1} ms",
            mesh.num_faces(),
            r.bending_nodes,
            bn.len(),
            r.leaves,
            r.middle_sections,
            r.control_nodes,
            r.vertices,
            r.faces,
            r.triangles,
            r.quads,
            r.steiner_added,
            r.symmetry_error.unwrap_or(f64::NAN),
            r.symmetry_used,
            r.symmetry_residual,
            touching
        );
        let stages: Vec<String> = r.stage_ms.iter().map(|(s, t)| format!("{s} {t:.1}")).collect();
        println!("  stages (ms): {}", stages.join(", "));
        for w in &r.warnings {
            println!("  warning: {w}");
        }
        assert!(touching.is_empty(), "{what}: sections {touching:?} intersect");
    }
}

// One module per model: `cat::n4_n6` (the thesis's quads and hexagons), `cat::n8_n12` (the top
// of the Sides range).
macro_rules! models {
    ($($name:ident),*) => { $(
        mod $name {
            #[test]
            fn n4_n6() {
                super::check(stringify!($name), &[4, 6]);
            }
            #[test]
            fn n8_n12() {
                super::check(stringify!($name), &[8, 12]);
            }
        }
    )* };
}

models!(
    animal,
    arm,
    armadillo,
    beast,
    bunny,
    cat,
    cheburashka,
    cow,
    dance,
    dinopet,
    elephant,
    homer,
    homer_simple,
    horse,
    knight,
    lion,
    ogre,
    spot
);
