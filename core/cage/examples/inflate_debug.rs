//! One model through the pipeline, every stage's cage written as OBJ (base, pre, final) to the
//! directory given, with the inflation log.
//! `cargo run -p cagelab-cage --example inflate_debug MODEL DIR [PATIENCE]`.

use cagelab_cage::pipeline::{auto_cage, AutoOptions};
use cagelab_cage::validity::{check, ValidityOptions};
use cagelab_mesh::query::MeshQuery;

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let name = a.first().map(|s| s.as_str()).unwrap_or("arm");
    let dir = a.get(1).map(|s| s.as_str()).unwrap_or("/tmp");
    let data = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/meshes");
    let mesh = cagelab_mesh::io::read_path(format!("{data}/{name}.obj")).unwrap();
    // Optional third argument: the inflation's patience (iterations without progress).
    let mut opts = AutoOptions::default();
    if let Some(p) = a.get(2).and_then(|s| s.parse().ok()) {
        opts.inflate.patience = p;
    }
    // Experiments: CAGE_SIDES, CAGE_SYM=off, CAGE_MARGIN, CAGE_ROUNDS, CAGE_SAMPLES, CAGE_REFINE, CAGE_BN_THRESH, CAGE_BN_SEP, CAGE_BN=none, CAGE_SKEL_REFINE=on, CAGE_STUB, CAGE_MERGE, CAGE_STRAIGHT=off, CAGE_COARSE, CAGE_UNKNOWNS, CAGE_SHEETS=on, CAGE_SKEL=FILE, CAGE_TRIM_FIRST=off, CAGE_LOOSE=off, CAGE_LOOSE_{ABOVE,GAP,GAIN,ROUNDS,EDGES,MAXV} override the defaults.
    let env = |k: &str| std::env::var(k).ok();
    if let Some(n) = env("CAGE_SIDES").and_then(|v| v.parse().ok()) {
        opts.base.sides = n;
    }
    if env("CAGE_SYM").as_deref() == Some("off") {
        opts.base.symmetry = cagelab_cage::SymmetryMode::Off;
    }
    if let Some(m) = env("CAGE_MARGIN").and_then(|v| v.parse().ok()) {
        opts.inflate.margin = m;
    }
    if let Some(h) = env("CAGE_SAMPLES").and_then(|v| v.parse().ok()) {
        opts.inflate.face_samples = h;
    }
    if let Some(k) = env("CAGE_KEEP").and_then(|v| v.parse().ok()) {
        if let Some(t) = opts.tighten.as_mut() {
            t.keep = k;
        }
    }
    if let Some(k) = env("CAGE_TROUNDS").and_then(|v| v.parse().ok()) {
        if let Some(t) = opts.tighten.as_mut() {
            t.rounds = k;
        }
    }
    if let Some(k) = env("CAGE_REFINE").and_then(|v| v.parse().ok()) {
        opts.refine_rounds = k;
    }
    if let Some(t) = env("CAGE_BN_THRESH").and_then(|v| v.parse().ok()) {
        opts.suggest.threshold = t;
    }
    if let Some(t) = env("CAGE_BN_SEP").and_then(|v| v.parse().ok()) {
        opts.suggest.separation = t;
    }
    if env("CAGE_SKEL_REFINE").as_deref() == Some("on") {
        opts.skeleton.refine = true;
    }
    if let Some(t) = env("CAGE_STUB").and_then(|v| v.parse().ok()) {
        opts.stub_ratio = t;
    }
    if env("CAGE_BN").as_deref() == Some("none") {
        opts.given_bending = Some(Vec::new());
    }
    if let Some(k) = env("CAGE_ROUNDS").and_then(|v| v.parse().ok()) {
        opts.fallback_rounds = k;
    }
    if let Some(k) = env("CAGE_MERGE").and_then(|v| v.parse().ok()) {
        opts.merge_rounds = k;
    }
    if env("CAGE_STRAIGHT").as_deref() == Some("off") {
        opts.straight_rung = false;
    }
    if let Some(k) = env("CAGE_COARSE").and_then(|v| v.parse().ok()) {
        opts.coarse_field_unknowns = k;
    }
    if let Some(k) = env("CAGE_UNKNOWNS").and_then(|v| v.parse().ok()) {
        opts.field.max_unknowns = k;
    }
    if env("CAGE_TRIM_FIRST").as_deref() == Some("off") {
        opts.trim_first = false;
    }
    if env("CAGE_LOOSE").as_deref() == Some("off") {
        opts.loose = None;
    }
    if let Some(lo) = opts.loose.as_mut() {
        for (k, f) in [("CAGE_LOOSE_ABOVE", &mut lo.above), ("CAGE_LOOSE_GAP", &mut lo.min_gap), ("CAGE_LOOSE_GAIN", &mut lo.min_gain)] {
            if let Some(v) = env(k).and_then(|v| v.parse().ok()) {
                *f = v;
            }
        }
        for (k, f) in [("CAGE_LOOSE_ROUNDS", &mut lo.rounds), ("CAGE_LOOSE_EDGES", &mut lo.edges), ("CAGE_LOOSE_MAXV", &mut lo.max_vertices)] {
            if let Some(v) = env(k).and_then(|v| v.parse().ok()) {
                *f = v;
            }
        }
    }
    if env("CAGE_SHEETS").as_deref() == Some("on") {
        opts.skeleton.sheets = true;
    }
    if let Some(p) = env("CAGE_SKEL") {
        let s = cagelab_skeleton::io::read_path(&p).unwrap();
        let q = MeshQuery::new(&mesh);
        opts.given_skeleton = Some(cagelab_skeleton::radius::resample_by_radius(&s, &q, 0.5, mesh.bbox_diagonal() / 400.0).unwrap());
    }
    let r = match auto_cage(&mesh, &opts, &mut |_, _| {}, &|| false) {
        Ok(r) => r,
        Err(e) => return println!("{name}: {e}"),
    };
    let q = MeshQuery::new(&mesh);
    cagelab_skeleton::io::write_path(&r.skeleton, format!("{dir}/{name}_skel.tgf")).unwrap();
    for (tag, c) in [("base", &r.base.cage), ("pre", &r.pre_inflated), ("final", &r.cage)] {
        std::fs::write(format!("{dir}/{name}_{tag}.obj"), c.to_obj()).unwrap();
        println!("{tag}: {}", check(c, &q, &ValidityOptions::default()).summary());
    }
    for (i, (n, mv)) in r.inflate_log.iter().enumerate() {
        println!("  iteration {i}: {n} violations, largest move {:.4} of the diagonal", mv / mesh.bbox_diagonal());
    }
    // Where the pushes collide: the blocking pairs, with the sections of their corners.
    let sec = |t: u32| -> Vec<u32> {
        let tri = r.cage.triangles[t as usize];
        tri.iter().map(|&v| r.base.vertex_section.get(v as usize).copied().unwrap_or(u32::MAX)).collect()
    };
    let mut bp = r.blocked_pairs.clone();
    bp.sort();
    bp.dedup();
    for [a, b] in bp.iter().take(40) {
        let (ta, tb) = (r.cage.triangles[*a as usize], r.cage.triangles[*b as usize]);
        let shared = ta.iter().filter(|v| tb.contains(v)).count();
        let kinds = |t: u32| sec(t).iter().map(|&s| r.base.control_nodes.get(s as usize).map(|n| n.describe()).unwrap_or("-".into())).collect::<Vec<_>>().join("|");
        println!("  blocked {a}-{b}: shared {shared}; [{}] vs [{}]", kinds(*a), kinds(*b));
    }
    // Pairs the untangling left (the inflation cannot remove them).
    for [a, b] in cagelab_cage::validity::self_intersections(&r.pre_inflated, None).iter().take(12) {
        let d = |t: u32| {
            let tri = r.pre_inflated.triangles[t as usize];
            tri.iter()
                .map(|&v| {
                    let s = r.base.vertex_section.get(v as usize).copied().unwrap_or(u32::MAX);
                    let k = r.base.control_nodes.get(s as usize).map(|n| n.describe()).unwrap_or("steiner".into());
                    format!("v{v} {k}")
                })
                .collect::<Vec<_>>()
                .join(" | ")
        };
        println!("  tangled {a}-{b}: [{}] vs [{}]", d(*a), d(*b));
    }
    for &i in r.report.outside.iter().take(20) {
        println!("  outside: mesh vertex {i} at {:.3?}", mesh.positions[i as usize]);
    }
    // Offenders as points (outside mesh vertices, centroids of cage triangles crossing the mesh).
    let mut pts = String::new();
    for &i in r.report.outside.iter().chain(&r.report.too_close) {
        let p = mesh.positions[i as usize];
        pts += &format!("{} {} {}\n", p.x, p.y, p.z);
    }
    for &t in &r.report.triangles_crossing_mesh {
        let c = r.cage.triangles[t as usize].iter().map(|&v| r.cage.positions[v as usize]).sum::<cagelab_mesh::DVec3>() / 3.0;
        pts += &format!("{} {} {}\n", c.x, c.y, c.z);
    }
    std::fs::write(format!("{dir}/{name}_offenders.txt"), pts).unwrap();
    println!("path {}, {} iterations, {} blocked; stages {:?}", r.path_text(), r.inflate_iterations, r.blocked_moves, r.stage_ms);
}
