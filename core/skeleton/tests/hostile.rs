//! Hostile skeleton files (issue 15): counts that overflowed, and joints so far away that
//! resampling the bones into pieces allocated gigabytes. Each runs under a time and memory budget
//! far above what the fixed code needs; the figures are printed.

use cagelab_mesh::io::gltf::glb_container;
use cagelab_mesh::query::MeshQuery;
use cagelab_skeleton::{io, radius, skel};
use cagelab_testkit::budget::{within, PeakAlloc};
use std::time::Duration;

#[global_allocator]
static A: PeakAlloc = PeakAlloc;

const MB: usize = 1 << 20;

#[test]
fn skel_neighbour_count_near_2_64_is_an_error() {
    // `6 + k` overflowed and `Vec::with_capacity(k)` panicked ("capacity overflow").
    for k in ["18446744073709551615", "18446744073709551610", "9223372036854775807"] {
        let text = format!("ID Cx Cy Cz RADIUS #NEIGHBORS NEIGHBORS_LIST\n2\n0 0 0 0 0.5 {k} 1\n1 1 0 0 0.25 1 0\n");
        let (r, c) = within("skel count", Duration::from_millis(200), MB, || std::panic::catch_unwind(|| skel::read(&text)));
        let e = r.expect("no panic").expect_err("the count does not fit the line").to_string();
        assert!(e.contains("neighbours") && e.contains("line 3"), "{e}");
        println!(".skel neighbour count {k}: {c}: {e}");
    }
}

/// A unit sphere (diagonal 2√3 ≈ 3.46) and its query.
fn sphere() -> MeshQuery {
    MeshQuery::new(&cagelab_testkit::icosphere(2))
}

/// Resample `file` against the sphere under a budget; returns the error message.
fn far_error(file: &[u8], name: &str) -> String {
    let q = sphere();
    let s = io::read_bytes(file, name).expect("the file itself is well formed");
    let diag = q.mesh().bbox_diagonal();
    let (r, c) = within(&format!("resample {name}"), Duration::from_secs(2), 16 * MB, || {
        radius::resample_by_radius(&s, &q, 0.5, diag / 400.0)
    });
    let e = r.expect_err("a joint far outside the character is refused").to_string();
    assert!(e.contains("far outside the character"), "{e}");
    println!("{name}: {c}: {e}");
    e
}

#[test]
fn far_joint_is_refused_before_resampling() {
    // One joint 1e6 away: 1e6 / (diag / 400) ≈ 1.2e8 pieces (gigabytes) before the check.
    let e = far_error(b"1 0 0 0\n2 1000000 0 0\n#\n1 2\n#\n", "far.tgf");
    assert!(e.contains("node 2"), "{e}");
    far_error(b"# D:3 NV:2 NE:1\nv 0 0 0\nv 0 -3e9 0\ne 1 2\n", "far.cg");
    // A joint just outside the skin (rig tips often are) is fine.
    let q = sphere();
    let s = io::read_bytes(b"1 0 0 0\n2 1.3 0 0\n#\n1 2\n#\n", "near.tgf").unwrap();
    let r = radius::resample_by_radius(&s, &q, 0.5, q.mesh().bbox_diagonal() / 400.0).unwrap();
    assert!(r.nodes.len() > 2 && r.radii.is_some());
}

#[test]
fn gltf_skin_with_a_tiny_inverse_bind_scale_is_refused() {
    // Joint 2's inverse bind matrix scales by 4e-42 (translation 1): its bind position is -2.5e41.
    let mut bin = Vec::new();
    let id = [1f32, 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1.];
    let s = 4e-42f32;
    let tiny = [s, 0., 0., 0., 0., s, 0., 0., 0., 0., s, 0., 1., 0., 0., 1.];
    for x in id.iter().chain(&tiny) {
        bin.extend_from_slice(&x.to_le_bytes());
    }
    let json = r#"{"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],
        "nodes":[{"name":"root","children":[1]},{"name":"tip","translation":[0,1,0]}],
        "skins":[{"joints":[0,1],"inverseBindMatrices":0}],
        "accessors":[{"bufferView":0,"componentType":5126,"count":2,"type":"MAT4"}],
        "bufferViews":[{"buffer":0,"byteLength":128}],"buffers":[{"byteLength":128}]}"#;
    let glb = glb_container(json.as_bytes().to_vec(), bin);
    let s = io::read_bytes(&glb, "rig.glb").unwrap();
    assert!(s.nodes[1].x < -1e40, "{:?}", s.nodes);
    far_error(&glb, "rig.glb");
}

#[test]
fn glb_with_a_header_length_below_12_is_an_error() {
    // gltf 1.4 computed `length - 12` unchecked: "attempt to subtract with overflow" (found by fuzz.rs).
    let mut glb = glb_container(br#"{"asset":{"version":"2.0"}}"#.to_vec(), Vec::new());
    glb[8..12].copy_from_slice(&4u32.to_le_bytes());
    let r = std::panic::catch_unwind(|| io::read_bytes(&glb, "rig.glb"));
    let e = r.expect("no panic").expect_err("bad header").to_string();
    assert!(e.contains("GLB") && e.contains("length"), "{e}");
}
