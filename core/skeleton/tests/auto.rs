//! Automatic curve skeleton on every shared mesh: inside, connected, radii = distance to the
//! skin, leaf counts that follow from the shape, leaves near the rig's leaf joints.

use cagelab_mesh::query::MeshQuery;
use cagelab_skeleton::{auto, branches, io, Skeleton};
use glam::DVec3;

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data");

/// Minimum leaves by shape: quadrupeds with head and tail ≥ 6 (4 feet, head, tail);
/// bipeds/humanoids ≥ 5 (2 hands, 2 feet, head); spot (a cow without a tail) ≥ 5;
/// bunny ≥ 3 (2 ears, body); arm ≥ 2 (shoulder, hand).
const MODELS: &[(&str, usize)] = &[
    ("animal", 6),
    ("arm", 2),
    ("armadillo", 6),
    ("beast", 5),
    ("bunny", 3),
    ("cat", 6),
    ("cheburashka", 5),
    ("cow", 6),
    ("dance", 5),
    ("dinopet", 6),
    ("elephant", 6),
    ("homer", 5),
    ("homer_simple", 5),
    ("horse", 6),
    ("knight", 5),
    ("lion", 6),
    ("ogre", 5),
    ("spot", 5),
];

fn leaves(s: &Skeleton) -> Vec<DVec3> {
    s.valences().iter().enumerate().filter(|(_, &v)| v == 1).map(|(i, _)| s.nodes[i]).collect()
}

#[test]
fn auto_skeleton_on_every_shared_mesh() {
    if !std::path::Path::new(DATA).join("meshes").exists() {
        panic!("test data missing: the test data is part of the repo (data/)");
    }
    println!("{:<13} {:>6} {:>6} {:>4} {:>6} {:>6} {:>9} {:>8}", "model", "faces", "nodes", "br", "leaves", "branch", "rig-leaf", "centred");
    for &(name, min_leaves) in MODELS {
        let mesh = cagelab_mesh::io::read_path(format!("{DATA}/meshes/{name}.obj")).unwrap();
        let q = MeshQuery::new(&mesh);
        let mut calls = 0;
        let mut last = -1.0;
        let s = auto::skeletonize_with(&mesh, &q, &auto::AutoOptions::default(), &mut |f| {
            assert!(f >= last && (0.0..=1.0).contains(&f), "progress is monotone in [0, 1]");
            last = f;
            calls += 1;
        })
        .unwrap();
        assert!(calls <= 120, "{name}: {calls} progress calls");
        s.validate().unwrap();
        assert_eq!(s.components().1, 1, "{name}: one mesh component → one skeleton component");
        let r = s.radii.as_ref().unwrap();
        for (i, &p) in s.nodes.iter().enumerate() {
            let w = q.winding_number(p);
            let d = q.distance(p);
            assert!(w > 0.5 && d > 0.0, "{name}: node {i} at {p} is outside (winding {w}, distance {d})");
            assert!((r[i] - d).abs() <= 1e-12 * (1.0 + d), "{name}: radius = distance to the skin");
        }
        // centred: at a chain node, the distance to the skin is (nearly) a local maximum within the
        // plane normal to the branch — probe 8 directions at a quarter radius
        let adj = s.adjacency();
        let (mut chain, mut centred) = (0, 0);
        for i in 0..s.nodes.len() {
            if adj[i].len() != 2 {
                continue;
            }
            let t = (s.nodes[adj[i][1] as usize] - s.nodes[adj[i][0] as usize]).normalize_or_zero();
            let u = t.any_orthonormal_vector();
            let v = t.cross(u);
            let best = (0..8)
                .map(|k| {
                    let a = k as f64 * std::f64::consts::FRAC_PI_4;
                    q.distance(s.nodes[i] + (u * a.cos() + v * a.sin()) * (0.25 * r[i]))
                })
                .fold(0.0, f64::max);
            chain += 1;
            if r[i] >= 0.9 * best {
                centred += 1;
            }
        }
        // the graph lies strictly inside: every edge, sampled at 31 interior points (winding number,
        // independent of the ray tests the builder uses)
        for e in &s.edges {
            let (pa, pb) = (s.nodes[e[0] as usize], s.nodes[e[1] as usize]);
            for k in 1..32 {
                let p = pa.lerp(pb, k as f64 / 32.0);
                assert!(q.is_inside(p), "{name}: edge {e:?} leaves the mesh at {p} ({k}/32)");
            }
        }
        let frac_centred = centred as f64 / chain.max(1) as f64;
        assert!(frac_centred >= 0.85, "{name}: only {:.0}% of chain nodes are centred", 100.0 * frac_centred);
        let lv = leaves(&s);
        let (nl, nb) = branches::node_kinds(&s);
        assert!(nl >= min_leaves, "{name}: {nl} leaves < {min_leaves}");
        // rig leaf joints (hand, feet, head, tail tips…) should each have an automatic leaf nearby:
        // within 1/8 of the bbox diagonal
        let mut rig_note = String::from("-");
        let rig_path = format!("{DATA}/skeletons/{name}.tgf");
        if std::path::Path::new(&rig_path).exists() {
            let rig = io::read_path(&rig_path).unwrap();
            let diag = mesh.bbox_diagonal();
            let rl = leaves(&rig);
            let d: Vec<f64> = rl.iter().map(|&j| lv.iter().map(|&l| (l - j).length()).fold(f64::INFINITY, f64::min) / diag).collect();
            let matched = d.iter().filter(|&&x| x <= 0.125).count();
            rig_note = format!("{matched}/{}", rl.len());
            for (j, x) in rl.iter().zip(&d) {
                if *x > 0.125 {
                    println!("  {name}: rig leaf at {j:.3} has no automatic leaf within diag/8 (nearest {x:.3} diag)");
                }
            }
            // every rig leaf but at most one has an automatic leaf nearby. The misses: cheburashka's
            // head (a ball between two big ears: its medial axis is a point, no branch survives
            // thinning) and elephant joint 7 (the head-tip joint lies outside the mesh, SOURCES.md)
            assert!(matched + 1 >= rl.len(), "{name}: only {matched} of {} rig leaves matched", rl.len());
        }
        println!(
            "{:<13} {:>6} {:>6} {:>4} {:>6} {:>6} {:>9} {:>7.0}%",
            name,
            mesh.num_faces(),
            s.nodes.len(),
            branches::branches(&s).len(),
            nl,
            nb,
            rig_note,
            100.0 * frac_centred
        );
    }
}

#[test]
fn arm_has_one_main_chain_along_its_length() {
    if !std::path::Path::new(DATA).join("meshes").exists() {
        return;
    }
    let mesh = cagelab_mesh::io::read_path(format!("{DATA}/meshes/arm.obj")).unwrap();
    let s = auto::skeletonize(&mesh, &Default::default(), &mut |_| {}).unwrap();
    // the two farthest leaves span the arm (≥ 80 % of the bbox length along x, the arm's axis)
    let lv = leaves(&s);
    let mut span: f64 = 0.0;
    for a in &lv {
        for b in &lv {
            span = span.max((a.x - b.x).abs());
        }
    }
    let (lo, hi) = mesh.bbox();
    assert!(span >= 0.8 * (hi.x - lo.x), "span {span} of {}", hi.x - lo.x);
}

#[test]
fn bad_inputs_give_clear_errors() {
    let tet = cagelab_mesh::TriMesh::new(
        vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z],
        vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
    );
    let bad_res = auto::AutoOptions { resolution: 4, ..Default::default() };
    assert!(auto::skeletonize(&tet, &bad_res, &mut |_| {}).unwrap_err().to_string().contains("resolution"));
    let nan = auto::AutoOptions { prune: f64::NAN, ..Default::default() };
    assert!(auto::skeletonize(&tet, &nan, &mut |_| {}).unwrap_err().to_string().contains("prune"));
    let empty = cagelab_mesh::TriMesh::default();
    assert!(auto::skeletonize(&empty, &Default::default(), &mut |_| {}).is_err());
    // a tetrahedron: a valid tiny skeleton inside
    let s = auto::skeletonize(&tet, &Default::default(), &mut |_| {}).unwrap();
    let q = MeshQuery::new(&tet);
    assert!(s.nodes.iter().all(|&p| q.winding_number(p) > 0.5 && q.distance(p) > 0.0));
}
