//! Bending-node suggestion (thesis §4.2) on the shared arm, plus per-model counts.

use cagelab_mesh::query::MeshQuery;
use cagelab_skeleton::{auto, bending, branches, io, radius, Skeleton};
use glam::DVec3;

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data");

fn have_data() -> bool {
    let ok = std::path::Path::new(DATA).join("meshes/arm.obj").exists();
    if !ok {
        panic!("test data missing: the test data is part of the repo (data/)");
    }
    ok
}

/// arm.tgf resampled into polylines (spacing half the local radius), radii from the mesh.
fn arm_rig(q: &MeshQuery, diag: f64) -> Skeleton {
    let rig = io::read_path(format!("{DATA}/skeletons/arm.tgf")).unwrap();
    let s = radius::resample_by_radius(&rig, q, 0.5, diag / 400.0).unwrap();
    assert!(s.edges.iter().all(|e| (s.nodes[e[0] as usize] - s.nodes[e[1] as usize]).length() <= 0.5 * 0.13 + 1e-9));
    s
}

#[test]
fn arm_suggestion_has_a_node_near_the_elbow() {
    if !have_data() {
        return;
    }
    let mesh = cagelab_mesh::io::read_path(format!("{DATA}/meshes/arm.obj")).unwrap();
    let q = MeshQuery::new(&mesh);
    let rig = io::read_path(format!("{DATA}/skeletons/arm.tgf")).unwrap();
    // the chain is 1-2-3-4-5 (shoulder tip, shoulder, elbow, wrist, hand); the elbow is joint 3
    assert_eq!(rig.edges, vec![[0, 1], [1, 2], [2, 3], [3, 4]]);
    let elbow = rig.nodes[2];
    let r_elbow = q.distance(elbow);
    let diag = mesh.bbox_diagonal();
    let auto_s = auto::skeletonize_with(&mesh, &q, &auto::AutoOptions::default(), &mut |_| {}).unwrap();
    for (name, s) in [("arm.tgf resampled", arm_rig(&q, diag)), ("auto", auto_s)] {
        let bn = bending::suggest(&s, &bending::SuggestOptions::default()).unwrap();
        let bs = branches::branches(&s);
        let d = bn.iter().map(|n| (n.position - elbow).length()).fold(f64::INFINITY, f64::min);
        println!("{name}: {} branches, {} bending nodes, nearest to elbow {:.3} (= {:.2} r_elbow, r_elbow {:.3})", bs.len(), bn.len(), d, d / r_elbow, r_elbow);
        for n in &bn {
            println!("   branch {} t {:.3} at {:.3?}  |p-elbow|/r {:.2}", n.branch, n.t, n.position, (n.position - elbow).length() / r_elbow);
            assert_eq!(n.position, bs[n.branch as usize].point_at(&s, n.t));
        }
        // "near": within two elbow radii (the elbow's cross-section is about 2 r wide)
        assert!(d <= 2.0 * r_elbow, "{name}: no suggestion within 2 r of the elbow");
    }
}

#[test]
fn branch_points_slide_and_pick() {
    // an L-shaped chain of length 2 with a T branch: analytic arc lengths
    let s = Skeleton {
        nodes: vec![DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::new(2.0, 0.0, 0.0)],
        edges: vec![[0, 1], [1, 2], [1, 3]],
        radii: Some(vec![1.0, 2.0, 3.0, 4.0]),
    };
    let bs = branches::branches(&s);
    assert_eq!(bs.len(), 3);
    assert_eq!(branches::node_kinds(&s), (3, 1));
    let n = bending::at(&s, &bs, 0, 0.5).unwrap();
    assert_eq!(n.position, DVec3::new(0.5, 0.0, 0.0));
    assert_eq!(bs[0].radius_at(&s, 0.5), Some(1.5));
    let m = bending::slide(&s, &bs, &n, 0.25).unwrap();
    assert!((m.position - DVec3::new(0.75, 0.0, 0.0)).length() < 1e-12);
    let far = bending::slide(&s, &bs, &n, 10.0).unwrap();
    assert_eq!(far.t, 1.0);
    let pick = bending::nearest_on_branch(&s, &bs, DVec3::new(1.2, 0.6, 0.3)).unwrap();
    assert!((pick.position - DVec3::new(1.0, 0.6, 0.0)).length() < 1e-12);
    assert!(bending::at(&s, &bs, 7, 0.5).is_err());
    // a view ray looking down −z through (0.3, 0.1): hits branch 0 (the x axis) at x = 0.3
    let (b, hit) = branches::nearest_to_ray(&s, &bs, DVec3::new(0.3, 0.1, 5.0), -DVec3::Z).unwrap();
    assert_eq!(b, 0);
    assert!((hit.position - DVec3::new(0.3, 0.0, 0.0)).length() < 1e-12 && (hit.distance - 0.1).abs() < 1e-12);
    assert!((hit.t - 0.3).abs() < 1e-12);
    // the ray starts beyond the skeleton pointing away: the origin end is what counts
    let (_, away) = branches::nearest_to_ray(&s, &bs, DVec3::new(0.5, 0.0, 1.0), DVec3::Z).unwrap();
    assert!((away.distance - 1.0).abs() < 1e-12);
    let txt = bending::write_txt(&[n, m, pick]);
    assert_eq!(bending::read_txt(&txt).unwrap(), vec![n, m, pick]);
    assert!(bending::read_txt("0 1.5 0 0 0").is_err());
}

#[test]
fn suggestion_finds_a_step_in_thickness() {
    // straight branch of length 10; r = 2 for x < 5, r = 1 beyond (smooth step of width 1)
    let nodes: Vec<DVec3> = (0..=100).map(|i| DVec3::new(i as f64 * 0.1, 0.0, 0.0)).collect();
    let radii: Vec<f64> = nodes.iter().map(|p| 1.5 - 0.5 * ((p.x - 5.0) / 0.5).tanh()).collect();
    let edges = (0..100).map(|i| [i, i + 1]).collect();
    let s = Skeleton { nodes, edges, radii: Some(radii) };
    let steep = bending::SuggestOptions { smoothing: 0.3, criterion: bending::Criterion::Steepest, ..Default::default() };
    let bn = bending::suggest(&s, &steep).unwrap();
    assert_eq!(bn.len(), 1, "{bn:?}");
    assert!((bn[0].position.x - 5.0).abs() < 0.15, "{bn:?}");
    // a monotone step has no extremum of r
    let ext = bending::SuggestOptions { criterion: bending::Criterion::Extrema, ..Default::default() };
    assert!(bending::suggest(&s, &ext).unwrap().is_empty());
    // the default (both criteria) finds the step too
    let bn = bending::suggest(&s, &bending::SuggestOptions { smoothing: 0.3, ..Default::default() }).unwrap();
    assert_eq!(bn.len(), 1, "{bn:?}");
    // a bulge r = 1 + 0.5 exp(-(x-5)²) (an elbow): one node at its top, for the Extrema criterion
    let bulge: Vec<f64> = s.nodes.iter().map(|p| 1.0 + 0.5 * (-(p.x - 5.0).powi(2)).exp()).collect();
    let sb = Skeleton { radii: Some(bulge), ..s.clone() };
    let bn = bending::suggest(&sb, &bending::SuggestOptions { smoothing: 0.3, ..ext.clone() }).unwrap();
    assert_eq!(bn.len(), 1, "{bn:?}");
    assert!((bn[0].position.x - 5.0).abs() < 0.1, "{bn:?}");
    // constant radius: nothing to suggest
    let flat = Skeleton { radii: Some(vec![1.0; 101]), ..s.clone() };
    assert!(bending::suggest(&flat, &Default::default()).unwrap().is_empty());
    // no radii: clear error
    let none = Skeleton { radii: None, ..s };
    assert!(bending::suggest(&none, &Default::default()).unwrap_err().to_string().contains("radius"));
}

#[test]
fn per_model_suggestion_counts() {
    if !have_data() {
        return;
    }
    let dir = format!("{DATA}/meshes");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter_map(|n| n.strip_suffix(".obj").map(str::to_string))
        .collect();
    names.sort();
    println!("{:<13} {:>9} {:>8} {:>9} {:>8}", "model", "auto br", "auto bn", "rig br", "rig bn");
    for name in names {
        let mesh = cagelab_mesh::io::read_path(format!("{dir}/{name}.obj")).unwrap();
        let q = MeshQuery::new(&mesh);
        let s = auto::skeletonize_with(&mesh, &q, &Default::default(), &mut |_| {}).unwrap();
        let raw = bending::suggest(&s, &Default::default()).unwrap();
        let bn = bending::suggest_inside(&s, &q, &Default::default()).unwrap();
        assert!(bn.len() <= raw.len());
        let bs = branches::branches(&s);
        for n in &bn {
            // each suggestion lies on its branch, inside the mesh
            assert!((n.position - bs[n.branch as usize].point_at(&s, n.t)).length() < 1e-12);
            let w = q.winding_number(n.position);
            assert!(w > 0.5, "{name}: bending node outside (winding {w:.3}, distance {:.4}, r at t {:?}, branch len {:.3})", q.distance(n.position), bs[n.branch as usize].radius_at(&s, n.t), bs[n.branch as usize].length());
        }
        let rig_path = format!("{DATA}/skeletons/{name}.tgf");
        let (rb, rn) = if std::path::Path::new(&rig_path).exists() {
            let rig = radius::resample_by_radius(&io::read_path(&rig_path).unwrap(), &q, 0.5, mesh.bbox_diagonal() / 400.0).unwrap();
            let bn = bending::suggest(&rig, &Default::default()).unwrap();
            (branches::branches(&rig).len().to_string(), bn.len().to_string())
        } else {
            ("-".into(), "-".into())
        };
        println!("{:<13} {:>9} {:>8} {:>9} {:>8}", name, bs.len(), bn.len(), rb, rn);
    }
}
