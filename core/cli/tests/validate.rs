//! `cagelab validate`: exit status 0 only for a VALID cage; the beast's own cage is INVALID with
//! 626 mesh vertices outside (the JSON report says so); bad input exits 1 with one message.
//! `cagelab table` writes one row per mesh.

mod common;

use std::path::PathBuf;
use std::process::Command;

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data");

fn dir(test: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("cagelab-cli-validate-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn cagelab(dir: &PathBuf, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_cagelab")).args(args).current_dir(dir).output().unwrap()
}

#[test]
fn beast_cage_is_invalid_with_626_outside() {
    let d = dir("beast");
    let o = cagelab(&d, &["validate", &format!("{DATA}/meshes/beast.obj"), &format!("{DATA}/cages/beast_cage.obj"), "--report", "r.json"]);
    assert_eq!(o.status.code(), Some(1), "{}", String::from_utf8_lossy(&o.stdout));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("INVALID") && out.contains("mesh vertices out    626"), "{out}");
    let j: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(d.join("r.json")).unwrap()).unwrap();
    assert_eq!(j["valid"], false);
    assert_eq!(j["vertices_outside"], 626);
    assert_eq!(j["outside"].as_array().unwrap().len(), 626);
}

#[test]
fn a_cube_cage_around_an_octahedron_is_valid() {
    let d = dir("cube");
    common::octahedron_in_cube(&d);
    let o = cagelab(&d, &["validate", "octa.obj", "cage.obj", "--genus", "0"]);
    assert!(o.status.success(), "{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("VALID"));
    // The same cage expected to have genus 1: INVALID.
    let o = cagelab(&d, &["validate", "octa.obj", "cage.obj", "--genus", "1"]);
    assert_eq!(o.status.code(), Some(1));
    // Bad input: one clear line, exit 1.
    let o = cagelab(&d, &["validate", "octa.obj", "missing.obj"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("missing.obj"));
    let o = cagelab(&d, &["validate", "octa.obj", "cage.obj", "--clearance", "-1"]);
    assert_eq!(o.status.code(), Some(1));
}

#[test]
fn table_has_one_row_per_mesh() {
    let d = dir("table");
    let m = d.join("meshes");
    std::fs::create_dir_all(&m).unwrap();
    std::fs::copy(format!("{DATA}/meshes/homer_simple.obj"), m.join("homer_simple.obj")).unwrap();
    std::fs::write(m.join("notes.txt"), "not a mesh").unwrap();
    let o = cagelab(&d, &["table", "meshes", "--jobs", "1", "-o", "t.csv"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let t = std::fs::read_to_string(d.join("t.csv")).unwrap();
    let lines: Vec<&str> = t.lines().collect();
    assert_eq!(lines.len(), 2, "{t}");
    assert!(lines[0].starts_with("model,M_v,M_f,BN,C_v,C_f") && lines[0].contains("VALID"));
    let row: Vec<&str> = lines[1].split(',').collect();
    assert_eq!(row[0], "homer_simple");
    assert_eq!(row[2], "298");
    assert!(row[12] == "VALID" || row[12] == "INVALID", "{t}");
    // The path column agrees with the verdict.
    assert_eq!(row[12] == "INVALID", row[18] == "invalid", "{t}");
}
