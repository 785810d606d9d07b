//! `cagelab cage` on a shared mesh: a closed cage file with n·(control nodes) vertices and a JSON
//! report; bad settings and a skeleton outside the mesh give one clear error line, exit 1.

use std::path::PathBuf;
use std::process::Command;

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data");

fn dir(test: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("cagelab-cli-cage-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn cagelab(d: &PathBuf, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_cagelab")).args(args).current_dir(d).output().unwrap()
}

fn json_num(text: &str, key: &str) -> f64 {
    let k = format!("\"{key}\": ");
    let s = &text[text.find(&k).unwrap_or_else(|| panic!("no {key} in report")) + k.len()..];
    s[..s.find([',', '\n']).unwrap()].trim().parse().unwrap()
}

#[test]
fn cage_writes_a_closed_cage_and_a_report() {
    let d = dir("ok");
    let mesh = format!("{DATA}/meshes/homer_simple.obj");
    for sides in ["4", "6"] {
        let o = cagelab(&d, &["cage", &mesh, "--stage", "base", "--sides", sides, "-o", "c.obj", "--report", "r.json"]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let cage = cagelab_coords::Cage::read_path(d.join("c.obj")).unwrap();
        cage.check_closed().unwrap();
        let r = std::fs::read_to_string(d.join("r.json")).unwrap();
        let n: f64 = sides.parse().unwrap();
        assert_eq!(cage.num_vertices() as f64, json_num(&r, "vertices"));
        assert_eq!(cage.num_vertices() as f64, n * json_num(&r, "control_nodes"));
        assert_eq!(cage.polygons.len() as f64, json_num(&r, "faces"));
        assert_eq!(json_num(&r, "genus"), 0.0);
        assert!(
            r.contains("\"base.sections_symmetry_assembly\"")
                && r.contains("\"field\"")
                && r.contains("\"symmetry_error\""),
            "{r}"
        );
    }
}

#[test]
fn cage_bad_input_says_what_is_wrong() {
    let d = dir("bad");
    let mesh = format!("{DATA}/meshes/homer_simple.obj");
    let o = cagelab(&d, &["cage", &mesh, "--sides", "2", "-o", "c.obj"]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("sides must be 3 to 12"), "{err}");
    // a skeleton far outside the mesh
    std::fs::write(d.join("far.tgf"), "1 100 100 100\n2 101 100 100\n#\n1 2\n").unwrap();
    let o = cagelab(&d, &["cage", &mesh, "--skeleton", "far.tgf", "-o", "c.obj"]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("skeleton") && err.lines().count() == 1, "{err}");
    assert!(!d.join("c.obj").exists());
}

/// `--stage final` goes down *Auto cage*'s fallback ladder: the report's path, its VALID word, the
/// exit status and an independent `cagelab validate` of the written cage (same genus required) agree.
fn final_stage_agrees_with_validate(model: &str) {
    let d = dir(&format!("final-{model}"));
    let mesh = format!("{DATA}/meshes/{model}.obj");
    let o = cagelab(&d, &["cage", &mesh, "-o", "c.obj", "--report", "r.json"]);
    let out = String::from_utf8_lossy(&o.stdout);
    let r: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(d.join("r.json")).unwrap()).unwrap();
    let path = r["path"].as_str().unwrap_or_else(|| panic!("no path in the report: {r}"));
    let valid = r["validity"]["valid"].as_bool().unwrap();
    let added = r["bending_added"].as_u64().unwrap();
    assert_eq!(r["stage"], "final");
    // The loose refinement of a VALID cage is named after the rung with the vertices it added.
    let loose = r["loose_vertices_added"].as_u64().unwrap();
    let loose_text = format!(", {loose} vertices added where the cage was loose");
    assert_eq!(path.contains(&loose_text), loose > 0, "{path}: {loose} loose vertices");
    assert!(r["vertices_added"].as_u64().unwrap() >= loose);
    let rung = path.replace(&loose_text, "");
    // The path is one rung of the ladder and says the same as the verdict and the added nodes.
    // A wider inflation margin than the first is named after the rung ("direct, margin …").
    match rung.split(", margin").next().unwrap_or(&rung) {
        "direct" => assert!(valid && added == 0, "{path}: valid {valid}, {added} added"),
        "invalid" => assert!(!valid, "{path} but VALID"),
        p => assert!(valid && p == format!("{added} bending node(s) added"), "{p}: valid {valid}, {added} added"),
    }
    assert!(out.contains(&format!("path            {path}")), "{out}");
    assert_eq!(o.status.success(), valid, "exit {:?} for valid {valid}", o.status.code());
    // The cage file on disk, checked by the other command.
    let genus = r["genus"].as_i64().unwrap().to_string();
    let v = cagelab(&d, &["validate", &mesh, "c.obj", "--genus", &genus, "--report", "v.json"]);
    let vr: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(d.join("v.json")).unwrap()).unwrap();
    assert_eq!(v.status.success(), valid, "validate says {:?}, cage says valid {valid}", vr["problems"]);
    assert_eq!(vr["valid"].as_bool(), Some(valid));
    for k in ["vertices_outside", "self_intersecting_pairs", "vertices_too_close"] {
        assert_eq!(vr[k], r["validity"][k], "{k}");
    }
    println!("{model}: path {path}, valid {valid}, exit {:?}, {} cage vertices", o.status.code(), vr["cage_vertices"]);
}

#[test]
fn final_stage_horse_path_exit_and_validate_agree() {
    final_stage_agrees_with_validate("horse");
}

#[test]
fn final_stage_homer_simple_path_exit_and_validate_agree() {
    final_stage_agrees_with_validate("homer_simple");
}

#[test]
fn final_stage_uses_a_given_skeleton_and_no_bending_nodes() {
    let d = dir("final-given");
    let mesh = format!("{DATA}/meshes/cheburashka.obj");
    let skel = format!("{DATA}/skeletons/cheburashka.tgf");
    let o = cagelab(&d, &["cage", &mesh, "--skeleton", &skel, "--bending", "none", "-o", "c.obj", "--report", "r.json"]);
    let r: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(d.join("r.json")).unwrap()).unwrap();
    // The rig's branching nodes (valence ≥ 3), counted here from the file's edges.
    let text = std::fs::read_to_string(&skel).unwrap();
    let mut valence = std::collections::HashMap::new();
    for l in text.split('#').nth(1).unwrap().lines() {
        for n in l.split_whitespace() {
            *valence.entry(n.to_string()).or_insert(0) += 1;
        }
    }
    let branching = valence.values().filter(|&&v| v >= 3).count() as u64;
    assert_eq!(r["branching_nodes"].as_u64(), Some(branching), "{r}");
    // No bending node given: the base complex has at most those the ladder added (a node whose
    // section touches another is dropped).
    assert!(r["bending_nodes"].as_u64().unwrap() <= r["bending_added"].as_u64().unwrap(), "{r}");
    let valid = r["validity"]["valid"].as_bool().unwrap();
    assert_eq!(o.status.success(), valid);
    assert_eq!(r["path"] == "invalid", !valid);
    println!("cheburashka with its rig: {branching} branching nodes, path {}, valid {valid}", r["path"]);
}

#[test]
fn final_stage_loose_refinement_follows_its_flags() {
    // The arm's cage is VALID directly at 1.876 (below the default 2.0): refined only when asked.
    let d = dir("final-loose");
    let mesh = format!("{DATA}/meshes/arm.obj");
    let run = |extra: &[&str], name: &str| {
        let mut args = vec!["cage", mesh.as_str(), "-o", "c.obj", "--report", name];
        args.extend_from_slice(extra);
        let o = cagelab(&d, &args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let r: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(d.join(name)).unwrap()).unwrap();
        let v = cagelab(&d, &["validate", &mesh, "c.obj", "--report", "v.json"]);
        assert!(v.status.success(), "the written cage is VALID by the other command");
        let vr: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(d.join("v.json")).unwrap()).unwrap();
        (r["loose_vertices_added"].as_u64().unwrap(), vr["cage_vertices"].as_u64().unwrap(), vr["volume_ratio"].as_f64().unwrap())
    };
    let (l0, v0, r0) = run(&["--loose-above", "0"], "off.json");
    let (l1, v1, r1) = run(&["--loose-above", "1.6", "--max-vertices", "200"], "on.json");
    println!("arm: off {v0} vertices {r0:.3}; --loose-above 1.6: {v1} vertices ({l1} added) {r1:.3}");
    assert_eq!(l0, 0);
    assert!(l1 > 0 && v1 == v0 + l1, "{l1} added: {v0} -> {v1}");
    assert!(r1 < r0, "tighter: {r0} -> {r1}");
    let o = cagelab(&d, &["cage", &mesh, "-o", "bad.obj", "--loose-above", "-1"]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("--loose-above"));
    assert!(!d.join("bad.obj").exists());
}
