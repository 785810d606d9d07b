//! The exported .glb: the Khronos validator finds 0 errors (when node + gltf-validator are installed),
//! and an independent re-read with the `gltf` crate gives back K morph targets whose base + delta is each
//! baked key, the keyframe times as the sampler input, and a weights curve that — evaluated with the
//! spec's formulas — moves every vertex exactly as `interp::sample` of the baked keys.

use cagelab_anim::bake::{bake, Weights};
use cagelab_anim::gltf_export::{write_glb, GlbCage, GlbScene};
use cagelab_anim::interp::{sample, Interpolation};
use cagelab_coords::{Cage, CoordsKind};
use cagelab_mesh::{io, TriMesh};
use glam::DVec3;
use std::path::{Path, PathBuf};
use std::process::Command;

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data");
const REPO: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

/// Octahedron inside a cube cage of quads (±1).
fn small() -> (TriMesh, Cage) {
    let s = 0.5;
    let p = vec![DVec3::X * s, -DVec3::X * s, DVec3::Y * s, -DVec3::Y * s, DVec3::Z * s, -DVec3::Z * s];
    let t = vec![[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]];
    let c: Vec<DVec3> = (0..8)
        .map(|i| DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64) * 2.0 - 1.0)
        .collect();
    let f = vec![vec![0, 2, 3, 1], vec![4, 5, 7, 6], vec![0, 1, 5, 4], vec![2, 6, 7, 3], vec![0, 4, 6, 2], vec![1, 3, 7, 5]];
    (TriMesh::new(p, t), Cage::new(c, f).unwrap())
}

fn small_poses(cage: &Cage) -> Vec<Vec<DVec3>> {
    let rest = cage.positions.clone();
    let mut a = rest.clone();
    a[7] += DVec3::new(0.4, 0.3, 0.2);
    let b: Vec<DVec3> = rest.iter().map(|p| DVec3::new(p.x * 1.2, p.y, p.z * 0.8 + 0.1 * p.x)).collect();
    vec![rest, a, b]
}

/// A temp folder per test (tests run in parallel and each removes its own).
fn out_dir(test: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("cagelab-anim-glb-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs scripts/validate-gltf.mjs; asserts 0 errors. Skips (printing why) without node or the package.
fn validate(path: &Path) {
    let repo = Path::new(REPO);
    if !repo.join("node_modules/gltf-validator").exists() {
        println!("skip glTF validator: node_modules/gltf-validator is not installed (npm install)");
        return;
    }
    let out = match Command::new("node").arg("scripts/validate-gltf.mjs").arg(path).current_dir(repo).output() {
        Ok(o) => o,
        Err(e) => {
            println!("skip glTF validator: cannot run node ({e})");
            return;
        }
    };
    let text = String::from_utf8_lossy(&out.stdout);
    println!("{text}{}", String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "validator: {text}");
    assert!(text.contains(": 0 errors,"), "{text}");
}

/// Re-read with the gltf crate and check it against the scene.
fn check_structure(bytes: &[u8], scene: &GlbScene) {
    let g = gltf::Gltf::from_slice(bytes).expect("gltf crate reads the glb");
    let blob = g.blob.as_deref().expect("BIN chunk");
    let k = scene.times.len();
    assert_eq!(g.meshes().count(), 1 + scene.cage.is_some() as usize);
    let mut expected: Vec<(&[DVec3], &Vec<Vec<DVec3>>)> = vec![(&scene.mesh.positions, &scene.keys)];
    if let Some(c) = &scene.cage {
        expected.push((&c.rest.positions, &c.keys));
    }
    for (mesh, (rest, keys)) in g.meshes().zip(&expected) {
        for prim in mesh.primitives() {
            let r = prim.reader(|_| Some(blob));
            let base: Vec<[f32; 3]> = r.read_positions().unwrap().collect();
            assert_eq!(base.len(), rest.len());
            let targets: Vec<_> = r.read_morph_targets().collect();
            assert_eq!(targets.len(), k, "one morph target per keyframe");
            for (key, (pos, normals, _)) in targets.into_iter().enumerate() {
                assert_eq!(normals.is_some(), scene.normals && mesh.index() == 0);
                for (i, d) in pos.unwrap().enumerate() {
                    let p = DVec3::new((base[i][0] + d[0]) as f64, (base[i][1] + d[1]) as f64, (base[i][2] + d[2]) as f64);
                    assert!((p - keys[key][i]).length() < 1e-5, "mesh {} key {key} vertex {i}", mesh.index());
                }
            }
        }
        assert_eq!(mesh.weights().map(|w| w.len()), Some(k));
    }
    let anim = g.animations().next().expect("one animation");
    let channels: Vec<_> = anim.channels().collect();
    assert_eq!(channels.len(), expected.len());
    for (ch, (rest, keys)) in channels.iter().zip(&expected) {
        assert_eq!(ch.target().property(), gltf::animation::Property::MorphTargetWeights);
        let r = ch.reader(|_| Some(blob));
        let input: Vec<f32> = r.read_inputs().unwrap().collect();
        assert_eq!(input, scene.times.iter().map(|&t| t as f32).collect::<Vec<_>>());
        let out: Vec<f32> = match r.read_outputs().unwrap() {
            gltf::animation::util::ReadOutputs::MorphTargetWeights(w) => w.into_f32().collect(),
            _ => panic!("weights output"),
        };
        let cubic = ch.sampler().interpolation() == gltf::animation::Interpolation::CubicSpline;
        assert_eq!(cubic, scene.interpolation == Interpolation::CatmullRom && k > 1);
        assert_eq!(out.len(), if cubic { 3 * k * k } else { k * k });
        // Play it as the spec says and compare the vertex positions with the app's interpolation.
        let (t0, t1) = (scene.times[0], scene.times[k - 1]);
        for s in 0..=40 {
            let t = t0 - 0.2 + (t1 - t0 + 0.4) * s as f64 / 40.0;
            let w = gltf_weights(&input, &out, k, cubic, t as f32);
            let want = sample(&scene.times, keys, t, scene.interpolation).unwrap();
            for (i, q) in want.iter().enumerate().step_by(97) {
                // The mesh at weights w, as a glTF player morphs it: rest + Σ w_j (key_j − rest).
                let p = (0..k).fold(rest[i], |acc, j| acc + (keys[j][i] - rest[i]) * w[j] as f64);
                assert!((p - *q).length() < 1e-4 * (1.0 + q.length()), "t = {t}, vertex {i}: {p} vs {q}");
            }
        }
    }
}

/// glTF 2.0 sampler evaluation (spec: animation samplers; Appendix C for CUBICSPLINE), clamped.
fn gltf_weights(input: &[f32], out: &[f32], k: usize, cubic: bool, t: f32) -> Vec<f32> {
    let value = |key: usize| -> &[f32] {
        if cubic { &out[(3 * key + 1) * k..(3 * key + 2) * k] } else { &out[key * k..(key + 1) * k] }
    };
    if t <= input[0] {
        return value(0).to_vec();
    }
    if t >= input[input.len() - 1] {
        return value(input.len() - 1).to_vec();
    }
    let i = input.iter().rposition(|&x| x <= t).unwrap();
    let td = input[i + 1] - input[i];
    let u = (t - input[i]) / td;
    if !cubic {
        return value(i).iter().zip(value(i + 1)).map(|(a, b)| a * (1.0 - u) + b * u).collect();
    }
    let b_out = &out[(3 * i + 2) * k..(3 * i + 3) * k];
    let a_in = &out[(3 * (i + 1)) * k..(3 * (i + 1) + 1) * k];
    let (u2, u3) = (u * u, u * u * u);
    (0..k)
        .map(|j| {
            (2.0 * u3 - 3.0 * u2 + 1.0) * value(i)[j]
                + td * (u3 - 2.0 * u2 + u) * b_out[j]
                + (-2.0 * u3 + 3.0 * u2) * value(i + 1)[j]
                + td * (u3 - u2) * a_in[j]
        })
        .collect()
}

fn export_all(name: &str, mesh: TriMesh, cage: Cage, keys: Vec<Vec<DVec3>>, cage_keys: Vec<Vec<DVec3>>, times: Vec<f64>) {
    let dir = out_dir(name);
    for interp in [Interpolation::Linear, Interpolation::CatmullRom] {
        for with_cage in [false, true] {
            let scene = GlbScene {
                name: name.into(),
                mesh: mesh.clone(),
                keys: keys.clone(),
                times: times.clone(),
                interpolation: interp,
                cage: with_cage.then(|| GlbCage { rest: cage.clone(), keys: cage_keys.clone() }),
                normals: !with_cage || interp == Interpolation::Linear,
            };
            let bytes = write_glb(&scene).unwrap();
            assert_eq!(bytes.len() % 4, 0);
            let path = dir.join(format!("{name}_{}_{}.glb", if interp == Interpolation::Linear { "linear" } else { "smooth" }, if with_cage { "cage" } else { "nocage" }));
            std::fs::write(&path, &bytes).unwrap();
            check_structure(&bytes, &scene);
            validate(&path);
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn small_mesh_cube_cage_three_keys() {
    let (mesh, cage) = small();
    let poses = small_poses(&cage);
    // Green: the baked keys are not linear in the cage; the glTF curve still equals sample() of the keys.
    let keys = bake(&mesh.positions, &cage, Some(CoordsKind::Green), Weights::Compute, &poses, &mut |_| {}).unwrap();
    export_all("octahedron", mesh, cage, keys, poses, vec![0.0, 0.4, 1.5]);
}

#[test]
fn beast_three_keys_mvc() {
    let mesh_path = format!("{DATA}/meshes/beast.obj");
    if !Path::new(&mesh_path).exists() {
        panic!("test data missing at {DATA}");
    }
    let mesh = io::read_path(&mesh_path).unwrap();
    let cage = Cage::read_path(format!("{DATA}/cages/beast_cage_poly.obj")).unwrap();
    let posed = Cage::read_path(format!("{DATA}/cages/beast_cage_deformed_poly.obj")).unwrap();
    let rest = cage.positions.clone();
    let half: Vec<DVec3> = rest.iter().zip(&posed.positions).map(|(a, b)| a.lerp(*b, 0.5)).collect();
    let poses = vec![rest, half, posed.positions.clone()];
    let keys = bake(&mesh.positions, &cage, Some(CoordsKind::Mvc), Weights::Compute, &poses, &mut |_| {}).unwrap();
    export_all("beast", mesh, cage, keys, poses, vec![0.0, 0.75, 2.0]);
}

#[test]
fn refusals() {
    let (mesh, cage) = small();
    let poses = small_poses(&cage);
    let scene = |times: Vec<f64>, keys: Vec<Vec<DVec3>>| GlbScene {
        name: "x".into(),
        mesh: mesh.clone(),
        keys,
        times,
        interpolation: Interpolation::CatmullRom,
        cage: None,
        normals: true,
    };
    let k = vec![mesh.positions.clone(); 3];
    assert!(write_glb(&scene(vec![], vec![])).is_err());
    assert!(write_glb(&scene(vec![0.0, 1.0], k.clone())).unwrap_err().to_string().contains("3 character poses for 2 keyframes"));
    assert!(write_glb(&scene(vec![0.0, 1.0, 1.0 + 1e-12], k.clone())).unwrap_err().to_string().contains("too close"));
    let mut short = k.clone();
    short[1].pop();
    assert!(write_glb(&scene(vec![0.0, 1.0, 2.0], short)).is_err());
    // One key: valid file (LINEAR sampler, CUBICSPLINE needs two keys).
    let one = scene(vec![0.5], vec![mesh.positions.clone()]);
    let bytes = write_glb(&one).unwrap();
    check_structure(&bytes, &one);
    let dir = out_dir("one_key");
    let p = dir.join("one_key.glb");
    std::fs::write(&p, &bytes).unwrap();
    validate(&p);
    let _ = poses;
    let _ = std::fs::remove_dir_all(&dir);
}
