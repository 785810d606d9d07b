//! Skeletons good enough to cage (issue 12): every protrusion reached by a leaf, no leaf
//! elsewhere. Measured against shapes with known tips (testkit shapes) and against the reference
//! tip detector of `cagelab_testkit::tips` (independent of the skeleton code) on the shared meshes.

use cagelab_mesh::query::MeshQuery;
use cagelab_mesh::TriMesh;
use cagelab_skeleton::{auto, bending, branches, Skeleton};
use cagelab_testkit::{shapes, tips};
use glam::DVec3;

#[path = "common/tip_table.rs"]
mod tip_table;
use tip_table::leaves;

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data");

/// Default automatic skeleton, checked inside: every node (winding number > ½, positive distance)
/// and every edge at 31 interior samples.
fn skeleton(m: &TriMesh, what: &str) -> (Skeleton, MeshQuery) {
    let q = MeshQuery::new(m);
    let s = auto::skeletonize_with(m, &q, &Default::default(), &mut |_| {}).unwrap();
    for (i, &p) in s.nodes.iter().enumerate() {
        assert!(q.is_inside(p) && q.distance(p) > 0.0, "{what}: node {i} at {p} is not inside");
    }
    for e in &s.edges {
        let (a, b) = (s.nodes[e[0] as usize], s.nodes[e[1] as usize]);
        for k in 1..32 {
            assert!(q.is_inside(a.lerp(b, k as f64 / 32.0)), "{what}: edge {e:?} leaves the mesh");
        }
    }
    assert_eq!(s.components().1, 1, "{what}: one component");
    (s, q)
}

#[test]
fn tentacles_each_get_a_leaf_at_the_tip() {
    // 8 tentacles tapering to a tip radius of 1/200 of the diagonal (a voxel is ~1/160 of it)
    let t = shapes::tentacles(1.0 / 200.0);
    let (s, q) = skeleton(&t.mesh, "tentacles");
    let lv = leaves(&s);
    let d: Vec<f64> = t
        .tips
        .iter()
        .map(|&a| lv.iter().map(|&l| (l - a).length()).fold(f64::INFINITY, f64::min) / t.tip_radius)
        .collect();
    println!("tentacles: {} leaves; nearest leaf to each tip / tip radius: {d:.2?}", lv.len());
    let bn = bending::suggest_inside(&s, &q, &Default::default()).unwrap();
    println!("tentacles: {} bending nodes on {} branches", bn.len(), branches::branches(&s).len());
    assert_eq!(lv.len(), 8, "one leaf per tentacle");
    for (k, x) in d.iter().enumerate() {
        assert!(*x <= 1.5, "tentacle {k}: nearest leaf {x:.2} tip radii from the tip");
    }
}

#[test]
fn a_thin_wide_plate_gets_no_leaf_on_its_rim() {
    // a bar through a square plate (thickness 1/100, width 1/4 of the diagonal): leaves at the
    // bar's two ends only
    let p = shapes::bar_with_plate();
    let (s, _) = skeleton(&p.mesh, "bar with plate");
    let lv = leaves(&s);
    println!("bar with plate: leaves {lv:.3?}");
    for l in &lv {
        let on_plate =
            l.y.abs().max(l.z.abs()) > p.bar_half && l.x > p.plate_x[0] - p.bar_half && l.x < p.plate_x[1] + p.bar_half;
        assert!(!on_plate, "leaf {l:.3} lies in the plate");
    }
    assert_eq!(lv.len(), 2, "{lv:?}");
    for e in p.ends {
        let d = lv.iter().map(|&l| (l - e).length()).fold(f64::INFINITY, f64::min);
        assert!(d <= 1.5 * p.bar_half * 2f64.sqrt(), "bar end {e}: nearest leaf {d:.3}");
    }
}

#[test]
fn a_capsule_has_two_leaves_at_its_ends() {
    let (half, r) = (1.0, 0.25);
    let (s, _) = skeleton(&shapes::capsule(half, r, 32, 8, 24), "capsule");
    let lv = leaves(&s);
    assert_eq!(lv.len(), 2, "{lv:?}");
    for end in [-1.0, 1.0] {
        let apex = DVec3::new(0.0, 0.0, end * (half + r));
        let d = lv.iter().map(|&l| (l - apex).length()).fold(f64::INFINITY, f64::min);
        assert!(d <= 1.5 * r, "end {end}: nearest leaf {d:.3} = {:.2} r", d / r);
    }
}

/// Recall ≥ 95 % and precision ≥ 90 % (the goal of issue 12) are asserted on these models, the
/// ones that reach it at the default settings; the others are printed.
const GOAL_MET: &[&str] = &["arm", "dance"];

#[test]
fn tip_recall_and_leaf_precision_on_the_shared_meshes() {
    let dir = format!("{DATA}/meshes");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .expect("test data missing: the test data is part of the repo (data/)")
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter_map(|n| n.strip_suffix(".obj").map(str::to_string))
        .collect();
    names.sort();
    assert_eq!(names.len(), 18);
    println!("{}", tip_table::HEADER);
    let mut failed = Vec::new();
    let (mut tips_all, mut reached_all, mut leaves_all, mut precise_all) = (0, 0, 0, 0);
    for name in names {
        let mesh = cagelab_mesh::io::read_path(format!("{dir}/{name}.obj")).unwrap();
        let q = MeshQuery::new(&mesh);
        let s = auto::skeletonize_with(&mesh, &q, &Default::default(), &mut |_| {}).unwrap();
        let reference = tips::find(&mesh, &Default::default());
        let (text, sc) = tip_table::row(&name, &reference, &q, &s);
        println!("{text}");
        let diag = mesh.bbox_diagonal();
        for m in &sc.missed {
            println!(
                "    missed tip at {:.3?} (nearest leaf {:.3} diag)",
                m,
                leaves(&s).iter().map(|l| (*l - *m).length()).fold(f64::INFINITY, f64::min) / diag
            );
        }
        for l in &sc.stray {
            println!("    stray leaf at {l:.3?}");
        }
        (tips_all, reached_all, leaves_all, precise_all) =
            (tips_all + sc.tips, reached_all + sc.reached, leaves_all + sc.leaves, precise_all + sc.precise);
        if GOAL_MET.contains(&name.as_str()) && (sc.recall() < 0.95 || sc.precision() < 0.9) {
            failed.push(name);
        }
    }
    assert!(failed.is_empty(), "below the goal: {failed:?}");
    // all 18 together, against the reference: before issue 12 (voxel skeleton only) 47 of 149 tips
    // reached and 87 of 144 leaves near a tip (60 %); with tip walks 65 and 95 of 125 (76 %); with
    // finer grids on the thin parts (auto::refine) 107 and 135 of 168 (80 %); with up to three
    // rounds of finer grids and grafts that keep a tip's way in from a stretch or past the box
    // 117 and 152 of 186 (82 %); after the reference's fix for the farthest point (the bunny's
    // lower back is a sheet tip now) 116 of 148 and 153 of 186; with fair shares of the fine
    // cells 117 of 148 and 157 of 188 (84 %); with sheet fans collapsed (auto::sheet) and tip
    // walks down to 1e-4 of the diagonal 118 of 148 and 156 of 180 (87 %). Floors a little under
    // the present figures catch a regression.
    let precision = precise_all as f64 / leaves_all as f64;
    println!(
        "all: {reached_all} of {tips_all} tips reached, {precise_all} of {leaves_all} leaves near a tip ({:.0} %)",
        100.0 * precision
    );
    assert!(reached_all >= 114 && precision >= 0.85, "{reached_all} tips reached, precision {precision:.2}");
}

#[test]
fn a_flat_ear_gets_one_branch() {
    // the elephant's ears are sheets (the reference marks their tips as such) hanging beside the
    // head at |x| > 12, y > 60 (the head and trunk lie within |x| < 12; the legs below y = 50);
    // thinning turns each into a fan of branches from the head: 3 leaves per ear without auto::sheet
    let mesh = cagelab_mesh::io::read_path(format!("{DATA}/meshes/elephant.obj")).unwrap();
    let (s, _) = skeleton(&mesh, "elephant");
    let reference = tips::find(&mesh, &Default::default());
    let ear_tips = reference.tips.iter().filter(|t| t.sheet && t.position.x.abs() > 12.0 && t.position.y > 60.0).count();
    assert_eq!(ear_tips, 2, "the reference finds both ears as sheets");
    let lv = leaves(&s);
    let per_ear = [-1.0, 1.0].map(|side: f64| lv.iter().filter(|l| side * l.x > 12.0 && l.y > 60.0).count());
    println!("elephant: {} leaves, in the ears {per_ear:?}", lv.len());
    assert!(per_ear.iter().all(|&c| c <= 1), "an ear with more than one leaf: {per_ear:?}");
    let sc = reference.score(&lv);
    assert_eq!(sc.reached, sc.tips, "every tube tip (feet, trunk) keeps its leaf");
}
