//! Hostile sizes for the glTF export (issue 15): the weights animation is keys × keys numbers, so
//! the key count is bounded with a clear message. Runs under a time and memory budget.

use cagelab_anim::gltf_export::{write_glb, GlbScene, MAX_KEYS};
use cagelab_anim::Interpolation;
use cagelab_mesh::{DVec3, TriMesh};
use cagelab_testkit::budget::{within, PeakAlloc};
use std::time::Duration;

#[global_allocator]
static A: PeakAlloc = PeakAlloc;

const MB: usize = 1 << 20;

/// A tetrahedron with `k` keys (each one a small shift), one second apart.
fn scene(k: usize, interpolation: Interpolation) -> GlbScene {
    let p = vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z];
    let mesh = TriMesh::new(p.clone(), vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]);
    let keys = (0..k).map(|i| p.iter().map(|q| *q + DVec3::X * (i as f64 * 1e-3)).collect()).collect();
    GlbScene {
        name: "tet".into(),
        mesh,
        keys,
        times: (0..k).map(|i| i as f64).collect(),
        interpolation,
        cage: None,
        normals: false,
    }
}

#[test]
fn export_key_count_is_bounded() {
    // 8,000 keys wrote a 289 MB file (256 MB of weights); 40,000 keys asked for 6.4 GB.
    for k in [8_000, 40_000] {
        let s = scene(k, Interpolation::CatmullRom);
        let (r, c) = within(&format!("export {k} keys"), Duration::from_secs(1), 16 * MB, || write_glb(&s));
        let e = r.expect_err("too many keys").to_string();
        assert!(e.contains(&k.to_string()) && e.contains(&MAX_KEYS.to_string()), "{e}");
        println!("export-gltf, {k} keys: {c}: {e}");
    }
    // At the bound the file is written, and its size is what K × K weights predict.
    let s = scene(MAX_KEYS, Interpolation::Linear);
    let (r, c) = within("export at the bound", Duration::from_secs(10), 64 * MB, || write_glb(&s));
    let bytes = r.unwrap();
    let weights = 4 * MAX_KEYS * MAX_KEYS;
    assert!(bytes.len() > weights && bytes.len() < weights + 8 * MB, "{} bytes", bytes.len());
    println!("export-gltf, {MAX_KEYS} keys (linear): {c}, {} bytes", bytes.len());
}
