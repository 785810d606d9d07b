//! Mutation fuzzing of the skeleton readers and the steps after them (issue 15): mutated and
//! truncated TGF, `.skel`, `.cg` and glTF-skin files go through `io::read_bytes`, and each accepted
//! skeleton through the far-node check, resampling by radius and branch extraction on a sphere.
//! None may panic; each input stays within a time and memory budget.

use cagelab_mesh::io::gltf::glb_container;
use cagelab_mesh::query::MeshQuery;
use cagelab_skeleton::{branches, cg, io, radius, skel, tgf, Skeleton};
use cagelab_testkit::budget::PeakAlloc;
use cagelab_testkit::fuzz::{mutate, Probe, Rng};
use glam::DVec3;
use std::time::Duration;

#[global_allocator]
static A: PeakAlloc = PeakAlloc;

/// A small rig inside the unit sphere (a root, a spine, two arms), with radii.
fn rig() -> Skeleton {
    Skeleton {
        nodes: vec![DVec3::ZERO, DVec3::new(0.0, 0.6, 0.0), DVec3::new(-0.5, 0.4, 0.0), DVec3::new(0.5, 0.4, 0.1), DVec3::new(0.0, -0.7, 0.0)],
        edges: vec![[0, 1], [1, 2], [1, 3], [0, 4]],
        radii: Some(vec![0.5, 0.3, 0.2, 0.2, 0.25]),
    }
}

/// The rig as a GLB skin (joint hierarchy and inverse bind matrices).
fn glb() -> Vec<u8> {
    let s = rig();
    let mut bin = Vec::new();
    for p in &s.nodes {
        let m = [1f32, 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., 0., -p.x as f32, -p.y as f32, -p.z as f32, 1.];
        m.iter().for_each(|x| bin.extend_from_slice(&x.to_le_bytes()));
    }
    let json = r#"{"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],
        "nodes":[{"children":[1,4]},{"translation":[0,0.6,0],"children":[2,3]},{"translation":[-0.5,-0.2,0]},
                 {"translation":[0.5,-0.2,0.1]},{"translation":[0,-0.7,0]}],
        "skins":[{"joints":[0,1,2,3,4],"inverseBindMatrices":0}],
        "accessors":[{"bufferView":0,"componentType":5126,"count":5,"type":"MAT4"}],
        "bufferViews":[{"buffer":0,"byteLength":320}],"buffers":[{"byteLength":320}]}"#;
    glb_container(json.as_bytes().to_vec(), bin)
}

/// Read, then the steps the app and the CLI run on an imported skeleton.
fn run(bytes: &[u8], name: &str, q: &MeshQuery) -> bool {
    let Ok(s) = io::read_bytes(bytes, name) else { return false };
    let diag = q.mesh().bbox_diagonal();
    if let Ok(r) = radius::resample_by_radius(&Skeleton { radii: None, ..s.clone() }, q, 0.5, diag / 400.0) {
        assert!(r.nodes.len() >= s.nodes.len());
        let _ = branches::branches(&r);
    }
    true
}

#[test]
fn skeleton_readers_and_resampling_survive_mutations() {
    let q = MeshQuery::new(&cagelab_testkit::icosphere(2));
    let s = rig();
    let samples: Vec<(&str, Vec<u8>)> = vec![
        ("a.tgf", tgf::write(&s).into_bytes()),
        ("a.skel", skel::write(&s).into_bytes()),
        ("a.cg", cg::write(&s).into_bytes()),
        ("a.glb", glb()),
    ];
    // 5 s and 64 MB + 64 bytes per input byte, per input (a debug build; release needs ~1/20).
    let mut p = Probe::new(Duration::from_secs(5), 64 << 20, 64);
    let mut rng = Rng(0x5CE1);
    for (name, bytes) in &samples {
        assert!(run(bytes, name, &q), "sample {name} reads");
        let before = p.accepted;
        for _ in 0..600 {
            let v = mutate(&mut rng, bytes);
            p.run(name, &v, |b| run(b, name, &q));
        }
        for cut in 0..bytes.len() {
            p.run(name, &bytes[..cut], |b| run(b, name, &q));
        }
        assert!(p.accepted > before, "{name}: some mutants stay valid");
    }
    println!("skeleton fuzz: {}", p.summary());
    assert!(p.problems.is_empty(), "problems:\n{}", p.problems.join("\n"));
}
