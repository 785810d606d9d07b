//! Mutation fuzzing of the cage, weight-file and animation-text readers and the steps after them
//! (issue 15): cages go on through the closed check and topology, animations through the poses
//! and a glTF export. None may panic; each input stays within a time and memory budget.

use cagelab_anim::gltf_export::{write_glb, GlbScene};
use cagelab_anim::{anim_text, Animation, Interpolation};
use cagelab_coords::{weights_file, Cage, CoordsKind};
use cagelab_mesh::{topology, DVec3};
use cagelab_testkit::budget::PeakAlloc;
use cagelab_testkit::fuzz::{mutate, Probe, Rng};
use std::time::Duration;

#[global_allocator]
static A: PeakAlloc = PeakAlloc;

/// A cube cage of quads (8 vertices).
fn cube() -> Cage {
    let (c, f) = cagelab_testkit::cube_cage();
    Cage::new(c, f).unwrap()
}

fn cage_run(bytes: &[u8], name: &str) -> bool {
    let Ok(c) = Cage::read_bytes(bytes, name) else { return false };
    let _ = c.check_closed();
    let t = topology::analyze(&c.trimesh());
    assert_eq!(t.faces, c.num_triangles());
    true
}

fn anim_run(bytes: &[u8], cage: &Cage) -> bool {
    let Ok(text) = std::str::from_utf8(bytes) else { return false };
    let Ok(a) = anim_text::read(text, cage.num_vertices()) else { return false };
    let Ok(poses) = a.poses(&cage.positions) else { return true };
    let scene = GlbScene {
        name: "cube".into(),
        mesh: cage.trimesh(),
        keys: poses,
        times: a.times.clone(),
        interpolation: Interpolation::CatmullRom,
        cage: None,
        normals: true,
    };
    let _ = write_glb(&scene);
    true
}

#[test]
fn cage_weight_and_animation_readers_survive_mutations() {
    let cage = cube();
    // 5 s and 64 MB + 64 bytes per input byte, per input.
    let mut p = Probe::new(Duration::from_secs(5), 64 << 20, 64);
    let mut rng = Rng(0xCA6E);
    let cages = [("c.obj", cage.to_obj()), ("c.off", cage.to_off()), ("c.ply", cage.to_ply())];
    for (name, text) in &cages {
        assert!(cage_run(text.as_bytes(), name), "{name} reads");
        for _ in 0..800 {
            let v = mutate(&mut rng, text.as_bytes());
            p.run(name, &v, |b| cage_run(b, name));
        }
    }
    let keys: Vec<Vec<DVec3>> = (0..3).map(|k| vec![DVec3::new(0.1 * k as f64, 0.0, 0.0); 8]).collect();
    let anim = anim_text::write(&Animation::new(vec![0.0, 1.0, 2.5], keys).unwrap());
    assert!(anim_run(anim.as_bytes(), &cage));
    for _ in 0..1500 {
        let v = mutate(&mut rng, anim.as_bytes());
        p.run("anim.txt", &v, |b| anim_run(b, &cage));
    }
    let w = weights_file::write(&[0.125; 3 * 8], 8);
    for _ in 0..800 {
        let v = mutate(&mut rng, w.as_bytes());
        p.run("w.txt", &v, |b| std::str::from_utf8(b).is_ok_and(|t| weights_file::read(t, 3, 8, CoordsKind::Mvc).is_ok()));
    }
    println!("cage / anim / weights fuzz: {}", p.summary());
    assert!(p.accepted > 0);
    assert!(p.problems.is_empty(), "problems:\n{}", p.problems.join("\n"));
}
