//! The long mutation-fuzz run of issue 15 (ignored by default; minutes per reader):
//!
//! ```sh
//! FUZZ_READERS=obj,off,ply FUZZ_SECS=600 cargo test -p cagelab-cli --test fuzz_long -- --ignored --nocapture
//! ```
//!
//! Each reader gets FUZZ_SECS seconds of mutants (of its valid samples and of mutants it accepted,
//! kept as a small corpus) through the reader and the steps after it, each under a per-input
//! budget of 2 s and 64 MB + 64 bytes per input byte. The input being run is written to
//! `$FUZZ_DIR/<reader>.cur` first, so an abort (an allocation failure) leaves it behind.

use cagelab_anim::gltf_export::{write_glb, GlbScene};
use cagelab_anim::{anim_text, Animation, Interpolation};
use cagelab_coords::{weights_file, Cage, CoordsKind};
use cagelab_mesh::io::{self, ply::Encoding, Format};
use cagelab_mesh::query::MeshQuery;
use cagelab_mesh::{topology, DVec3, TriMesh};
use cagelab_skeleton::{branches, radius, Skeleton};
use cagelab_testkit::budget::PeakAlloc;
use cagelab_testkit::fuzz::{mutate, Probe, Rng};
use std::time::{Duration, Instant};

#[global_allocator]
static A: PeakAlloc = PeakAlloc;

fn octa() -> TriMesh {
    let p = vec![DVec3::X, -DVec3::X, DVec3::Y, -DVec3::Y, DVec3::Z, -DVec3::Z];
    TriMesh::new(p, vec![[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]])
}

fn rig() -> Skeleton {
    let n = vec![DVec3::ZERO, DVec3::new(0.0, 0.6, 0.0), DVec3::new(-0.5, 0.4, 0.0), DVec3::new(0.5, 0.4, 0.1)];
    Skeleton { nodes: n, edges: vec![[0, 1], [1, 2], [1, 3]], radii: Some(vec![0.5, 0.3, 0.2, 0.2]) }
}

fn cube() -> Cage {
    let (c, f) = cagelab_testkit::cube_cage();
    Cage::new(c, f).unwrap()
}

/// Mesh readers: read, topology, export to every format and back.
fn mesh(bytes: &[u8], name: &str) -> bool {
    let Ok(m) = io::read_bytes(bytes, name) else { return false };
    let t = topology::analyze(&m);
    assert_eq!(t.faces, m.num_faces());
    let fits_f32 = m.positions.iter().all(|p| p.abs().max_element() < f32::MAX as f64);
    for f in [Format::Obj, Format::Off, Format::Ply, Format::Stl, Format::Glb] {
        if fits_f32 || !matches!(f, Format::Stl | Format::Glb) {
            assert_eq!(io::read_format(&io::write_format(&m, f), f).expect("export reads back").num_faces(), m.num_faces());
        }
    }
    true
}

/// Skeleton readers: read, far check + resampling by radius on a sphere, branches.
fn skeleton(bytes: &[u8], name: &str, q: &MeshQuery) -> bool {
    let Ok(s) = cagelab_skeleton::io::read_bytes(bytes, name) else { return false };
    if let Ok(r) = radius::resample_by_radius(&Skeleton { radii: None, ..s }, q, 0.5, q.mesh().bbox_diagonal() / 400.0) {
        let _ = branches::branches(&r);
    }
    true
}

fn cage(bytes: &[u8], name: &str) -> bool {
    let Ok(c) = Cage::read_bytes(bytes, name) else { return false };
    let _ = c.check_closed();
    topology::analyze(&c.trimesh()).faces == c.num_triangles()
}

fn anim(bytes: &[u8], c: &Cage) -> bool {
    let Ok(t) = std::str::from_utf8(bytes) else { return false };
    let Ok(a) = anim_text::read(t, c.num_vertices()) else { return false };
    if let Ok(keys) = a.poses(&c.positions) {
        let s = GlbScene { name: "c".into(), mesh: c.trimesh(), keys, times: a.times.clone(), interpolation: Interpolation::CatmullRom, cage: None, normals: true };
        let _ = write_glb(&s);
    }
    true
}

#[test]
#[ignore]
fn fuzz_long() {
    let secs: f64 = std::env::var("FUZZ_SECS").ok().and_then(|s| s.parse().ok()).unwrap_or(10.0);
    let dir = std::env::var("FUZZ_DIR").unwrap_or_else(|_| std::env::temp_dir().to_string_lossy().into_owned());
    let readers = std::env::var("FUZZ_READERS").unwrap_or_else(|_| "obj,off,ply,stl,gltf,tgf,skel,cg,skin,cage,anim,weights".into());
    let q = MeshQuery::new(&cagelab_testkit::icosphere(2));
    let (m, s, c) = (octa(), rig(), cube());
    let keys: Vec<Vec<DVec3>> = (0..3).map(|k| vec![DVec3::new(0.1 * k as f64, 0.0, 0.0); 8]).collect();
    let anim_text_sample = anim_text::write(&Animation::new(vec![0.0, 1.0, 2.5], keys).unwrap());
    let mut total_problems = Vec::new();
    for reader in readers.split(',') {
        let (samples, name): (Vec<Vec<u8>>, &str) = match reader {
            "obj" => (vec![io::obj::write(&m).into_bytes()], "a.obj"),
            "off" => (vec![io::off::write(&m).into_bytes()], "a.off"),
            "ply" => (vec![io::ply::write(&m, Encoding::Ascii), io::ply::write(&m, Encoding::BinaryLittleEndian), io::ply::write(&m, Encoding::BinaryBigEndian)], "a.ply"),
            "stl" => (vec![io::stl::write_ascii(&m).into_bytes(), io::stl::write_binary(&m)], "a.stl"),
            "gltf" => (vec![io::gltf::write_glb(&m), io::gltf::write_gltf(&m).into_bytes()], "a.glb"),
            "tgf" => (vec![cagelab_skeleton::tgf::write(&s).into_bytes()], "a.tgf"),
            "skel" => (vec![cagelab_skeleton::skel::write(&s).into_bytes()], "a.skel"),
            "cg" => (vec![cagelab_skeleton::cg::write(&s).into_bytes()], "a.cg"),
            "skin" => (vec![skin_glb(&s)], "a.glb"),
            "cage" => (vec![c.to_obj().into_bytes(), c.to_off().into_bytes(), c.to_ply().into_bytes()], "c"),
            "anim" => (vec![anim_text_sample.clone().into_bytes()], "anim.txt"),
            "weights" => (vec![weights_file::write(&[0.125; 24], 8).into_bytes()], "w.txt"),
            other => panic!("unknown reader {other}"),
        };
        let run = |b: &[u8]| -> bool {
            match reader {
                "tgf" | "skel" | "cg" | "skin" => skeleton(b, name, &q),
                "cage" => ["c.obj", "c.off", "c.ply"].iter().any(|n| cage(b, n)),
                "anim" => anim(b, &c),
                "weights" => std::str::from_utf8(b).is_ok_and(|t| weights_file::read(t, 3, 8, CoordsKind::Mvc).is_ok()),
                _ => mesh(b, name),
            }
        };
        let mut p = Probe::new(Duration::from_secs(2), 64 << 20, 64);
        let mut rng = Rng(0xF0220 ^ reader.len() as u64 ^ (reader.as_bytes()[0] as u64) << 8);
        let mut corpus = samples.clone();
        let cur = format!("{dir}/{reader}.cur");
        let t0 = Instant::now();
        while t0.elapsed().as_secs_f64() < secs {
            let base = &corpus[rng.below(corpus.len())];
            let v = mutate(&mut rng, base);
            if p.inputs % 64 == 0 || v.len() > 4096 {
                let _ = std::fs::write(&cur, &v);
            }
            let before = p.accepted;
            p.run(reader, &v, run);
            if p.accepted > before && v.len() < 64 << 10 {
                if corpus.len() < 64 {
                    corpus.push(v);
                } else {
                    let i = samples.len() + rng.below(64 - samples.len());
                    corpus[i] = v;
                }
            }
        }
        println!("fuzz {reader}: {:.0} s, {}", t0.elapsed().as_secs_f64(), p.summary());
        for x in &p.problems {
            println!("  {x}");
        }
        total_problems.extend(p.problems);
    }
    assert!(total_problems.is_empty(), "{} problems", total_problems.len());
}

/// The rig as a GLB skin.
fn skin_glb(s: &Skeleton) -> Vec<u8> {
    let mut bin = Vec::new();
    for p in &s.nodes {
        let m = [1f32, 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., 0., -p.x as f32, -p.y as f32, -p.z as f32, 1.];
        m.iter().for_each(|x| bin.extend_from_slice(&x.to_le_bytes()));
    }
    let json = r#"{"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],
        "nodes":[{"children":[1]},{"translation":[0,0.6,0],"children":[2,3]},{"translation":[-0.5,-0.2,0]},{"translation":[0.5,-0.2,0.1]}],
        "skins":[{"joints":[0,1,2,3],"inverseBindMatrices":0}],
        "accessors":[{"bufferView":0,"componentType":5126,"count":4,"type":"MAT4"}],
        "bufferViews":[{"buffer":0,"byteLength":256}],"buffers":[{"byteLength":256}]}"#;
    io::gltf::glb_container(json.as_bytes().to_vec(), bin)
}
