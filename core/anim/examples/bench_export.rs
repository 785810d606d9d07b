//! Figures for the animator exports: `cargo run --release -p cagelab-anim --example bench_export`.
//! Beast (28 388 vertices) with its 152-vertex cage, 10 keyframes between the rest and the deformed cage:
//! bind + bake time, .glb write time and size (with / without normals and cage), frame files, and the
//! animation text round trip.

use cagelab_anim::bake::{bake, Weights};
use cagelab_anim::frames::{frame_files, FrameFormat};
use cagelab_anim::gltf_export::{write_glb, GlbCage, GlbScene};
use cagelab_anim::{anim_text, Animation, Interpolation};
use cagelab_coords::{Cage, CoordsKind};
use glam::DVec3;
use std::time::Instant;

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data");

fn median_ms(runs: usize, mut f: impl FnMut()) -> f64 {
    let mut t: Vec<f64> = (0..runs)
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[runs / 2]
}

fn main() {
    let mesh = cagelab_mesh::io::read_path(format!("{DATA}/meshes/beast.obj")).expect("shared data");
    let cage = Cage::read_path(format!("{DATA}/cages/beast_cage_poly.obj")).unwrap();
    let posed = Cage::read_path(format!("{DATA}/cages/beast_cage_deformed_poly.obj")).unwrap();
    let k = 10;
    let times: Vec<f64> = (0..k).map(|i| i as f64 * 0.4).collect();
    let poses: Vec<Vec<DVec3>> = (0..k)
        .map(|i| {
            let s = (i as f64 * 0.7).sin().abs();
            cage.positions.iter().zip(&posed.positions).map(|(a, b)| a.lerp(*b, s)).collect()
        })
        .collect();
    println!("beast: {} vertices, {} triangles; cage {} vertices; {k} keys", mesh.num_vertices(), mesh.num_faces(), cage.num_vertices());

    let t = Instant::now();
    let keys = bake(&mesh.positions, &cage, Some(CoordsKind::Mvc), Weights::Compute, &poses, &mut |_| {}).unwrap();
    println!("bind MVC + bake {k} keys: {:.0} ms", t.elapsed().as_secs_f64() * 1e3);
    let w = cagelab_coords::mvc::mvc(&cage, &mesh.positions, &mut |_| {}).unwrap();
    let (rows, cols) = (mesh.num_vertices(), cage.num_vertices());
    let mut wt = vec![0f32; rows * cols];
    for r in 0..rows {
        for c in 0..cols {
            wt[c * rows + r] = w[r * cols + c] as f32;
        }
    }
    let ms = median_ms(5, || {
        bake(&mesh.positions, &cage, Some(CoordsKind::Mvc), Weights::Columns(wt.clone()), &poses, &mut |_| {}).unwrap();
    });
    println!("bake {k} keys with the app's weights: {ms:.1} ms");

    for (interp, with_cage, normals) in [
        (Interpolation::Linear, false, true),
        (Interpolation::Linear, false, false),
        (Interpolation::CatmullRom, true, true),
    ] {
        let scene = GlbScene {
            name: "beast".into(),
            mesh: mesh.clone(),
            keys: keys.clone(),
            times: times.clone(),
            interpolation: interp,
            cage: with_cage.then(|| GlbCage { rest: cage.clone(), keys: poses.clone() }),
            normals,
        };
        let mut bytes = 0;
        let ms = median_ms(5, || bytes = write_glb(&scene).unwrap().len());
        println!(
            "glb {:<22} cage={with_cage:<5} normals={normals:<5}: {:>9} bytes ({:.2} MB), {ms:.1} ms",
            interp.name(),
            bytes,
            bytes as f64 / 1e6
        );
    }

    for format in [FrameFormat::Obj, FrameFormat::Ply] {
        let mut total = 0;
        let ms = median_ms(3, || {
            total = frame_files("beast_", &times, &mesh, &keys, &cage, &poses, format).unwrap().iter().map(|f| f.1.len()).sum();
        });
        println!("frames {}: {} files, {total} bytes, {ms:.0} ms", format.ext(), 2 * k);
    }

    let anim = Animation::from_poses(times.clone(), &poses, &cage.positions).unwrap();
    let mut text = String::new();
    let w_ms = median_ms(21, || text = anim_text::write(&anim));
    let r_ms = median_ms(21, || {
        anim_text::read(&text, cage.num_vertices()).unwrap();
    });
    assert_eq!(anim_text::read(&text, cage.num_vertices()).unwrap(), anim);
    println!("anim text ({k} keys × {} vertices): {} bytes, write {w_ms:.2} ms, read {r_ms:.2} ms, round trip exact", cage.num_vertices(), text.len());
}
