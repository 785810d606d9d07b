//! `cagelab export-gltf`, `anim-frames`, `weights` and `deform` on a small octahedron in a cube cage.

mod common;

use std::path::PathBuf;
use std::process::Command;

fn setup(test: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("cagelab-cli-anim-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    common::octahedron_in_cube(&d);
    // Key 0 at rest, key 1 at 0.5 s: the cage scaled by 2 (offset = rest position), key 2 at 1 s: rest.
    let mut anim = String::from("k 0\nk 0.5\nk 1\n");
    for k in 0..3 {
        for i in 0..8 {
            let o = if k == 1 { [(i & 1) * 2 - 1, ((i >> 1) & 1) * 2 - 1, ((i >> 2) & 1) * 2 - 1] } else { [0, 0, 0] };
            anim += &format!("c {k} {} {} {}\n", o[0], o[1], o[2]);
        }
    }
    std::fs::write(d.join("anim.txt"), anim).unwrap();
    d
}

fn cagelab(dir: &PathBuf, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_cagelab")).args(args).current_dir(dir).output().unwrap()
}

#[test]
fn export_gltf_writes_a_glb_and_refuses_a_wrong_cage() {
    let d = setup("glb");
    let o = cagelab(&d, &["export-gltf", "--coords", "mvc", "octa.obj", "cage.obj", "anim.txt", "-o", "out.glb", "--interp", "smooth", "--with-cage"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("3 keys, 6 vertices"), "{stdout}");
    let bytes = std::fs::read(d.join("out.glb")).unwrap();
    assert_eq!(&bytes[..4], b"glTF");
    // The mesh reader sees the rest character (and the cage as a second mesh).
    let m = cagelab_mesh::io::read_bytes(&bytes, "out.glb").unwrap();
    assert_eq!(m.num_vertices(), 6 + 8);
    std::fs::write(d.join("small.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n").unwrap();
    let o = cagelab(&d, &["export-gltf", "octa.obj", "small.obj", "anim.txt", "-o", "bad.glb"]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("The animation has 8 vertices per keyframe but the cage has 4."));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn anim_frames_writes_one_file_per_key() {
    let d = setup("frames");
    let o = cagelab(&d, &["anim-frames", "--coords", "green", "octa.obj", "cage.obj", "anim.txt", "--format", "obj", "--prefix", "f_", "-o", "frames"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut names: Vec<String> = std::fs::read_dir(d.join("frames")).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into()).collect();
    names.sort();
    assert_eq!(names, ["f_0.5.obj", "f_0.obj", "f_1.obj", "f_cage_0.5.obj", "f_cage_0.obj", "f_cage_1.obj"]);
    // Cage scaled by 2 → the character scaled by 2 (Green reproduces similarities).
    let m = cagelab_mesh::io::read_path(d.join("frames/f_0.5.obj")).unwrap();
    assert!((m.positions[0] - glam::DVec3::new(1.0, 0.0, 0.0)).length() < 1e-5, "{}", m.positions[0]);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn weights_and_deform_for_every_coordinates_kind() {
    let d = setup("kinds");
    let mut big = String::new();
    for i in 0..8 {
        big += &format!("v {} {} {}\n", ((i & 1) * 2 - 1) * 2, (((i >> 1) & 1) * 2 - 1) * 2, (((i >> 2) & 1) * 2 - 1) * 2);
    }
    big += "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
    std::fs::write(d.join("big.obj"), big).unwrap();
    for (kind, cols) in [("mvc", 8), ("green", 20), ("qmvc", 8), ("harmonic", 8)] {
        let o = cagelab(&d, &["weights", "--coords", kind, "octa.obj", "cage.obj", "-o", "w.txt"]);
        assert!(o.status.success(), "{kind}: {}", String::from_utf8_lossy(&o.stderr));
        let text = std::fs::read_to_string(d.join("w.txt")).unwrap();
        let rows: Vec<&str> = text.lines().filter(|l| !l.trim().is_empty() && !l.starts_with('#')).collect();
        assert_eq!(rows.len(), 6, "{kind}: one row per character vertex");
        assert!(rows.iter().all(|r| r.split_whitespace().count() == cols), "{kind}: {cols} columns");
        // The cage scaled by 2: coordinates with linear precision scale the character by 2.
        let o = cagelab(&d, &["deform", "--coords", kind, "octa.obj", "cage.obj", "big.obj", "-o", "out.obj"]);
        assert!(o.status.success(), "{kind}: {}", String::from_utf8_lossy(&o.stderr));
        let m = cagelab_mesh::io::read_path(d.join("out.obj")).unwrap();
        assert!((m.positions[0] - glam::DVec3::new(1.0, 0.0, 0.0)).length() < 1e-5, "{kind}: {}", m.positions[0]);
    }
    let o = cagelab(&d, &["weights", "--coords", "bogus", "octa.obj", "cage.obj", "-o", "w.txt"]);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("harmonic"));
    let _ = std::fs::remove_dir_all(&d);
}
