//! Malformed inputs: each gets a specific error (kind and message), never a panic.

use cagelab_mesh::io::{self, ply::Encoding, MAX_FILE_BYTES};
use cagelab_mesh::{DVec3, MeshError, TriMesh};

fn tet() -> TriMesh {
    TriMesh::new(vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z], vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
}

fn err(bytes: &[u8], name: &str) -> MeshError {
    match io::read_bytes(bytes, name) {
        Ok(m) => panic!("{name}: expected an error, got {} V / {} F", m.num_vertices(), m.num_faces()),
        Err(e) => e,
    }
}

/// Asserts a parse error of `format` whose message contains every one of `words`.
#[track_caller]
fn assert_parse(e: &MeshError, format: &str, words: &[&str]) {
    match e {
        MeshError::Parse { format: f, message } => {
            assert_eq!(*f, format, "{e}");
            for w in words {
                assert!(message.contains(w), "message lacks '{w}': {e}");
            }
        }
        other => panic!("expected a {format} parse error, got {other:?}"),
    }
}

/// Deterministic pseudo-random bytes (xorshift64*).
fn noise(n: usize, seed: u64) -> Vec<u8> {
    let mut s = seed | 1;
    (0..n)
        .map(|_| {
            s ^= s >> 12;
            s ^= s << 25;
            s ^= s >> 27;
            (s.wrapping_mul(0x2545F4914F6CDD1D) >> 56) as u8
        })
        .collect()
}

#[test]
fn empty_and_whitespace_files() {
    for name in ["x.obj", "x.off", "x.ply", "x.stl", "x.glb", "x"] {
        assert!(matches!(err(b"", name), MeshError::Empty(_)), "{name}");
        assert!(matches!(err(b"  \n\t\r\n  ", name), MeshError::Empty(_)), "{name}");
    }
    assert!(err(b"", "x.obj").to_string().contains("empty"));
}

#[test]
fn binary_garbage() {
    let g = noise(5000, 7);
    assert_eq!(err(&g, "garbage"), MeshError::UnknownFormat);
    assert!(err(&g, "garbage").to_string().contains("not OBJ, OFF, PLY, STL, glTF or GLB"));
    // With a text-format extension the reader says the content is binary, not text.
    assert_parse(&err(&g, "x.obj"), "OBJ", &["binary data"]);
    assert_parse(&err(&g, "x.off"), "OFF", &["binary data"]);
    assert_parse(&err(&g, "x.ply"), "PLY", &["first line must be 'ply'"]);
    assert_parse(&err(&g, "x.glb"), "GLB", &["magic"]);
    // Binary STL of the wrong length: the count in bytes 80..84 does not match the size.
    assert_parse(&err(&g, "x.stl"), "STL", &["truncated"]);
}

#[test]
fn truncated_text_files() {
    assert_parse(&err(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2", "x.obj"), "OBJ", &["line 4", "at least 3 vertices"]);
    assert_parse(&err(b"v 0 0 0\nv 1 0 0\nv 0 1", "x.obj"), "OBJ", &["line 3", "3 coordinates"]);
    let off = io::off::write(&tet());
    let cut = &off[..off.find("3 0 2 1").unwrap()];
    assert_parse(&err(cut.as_bytes(), "x.off"), "OFF", &["truncated", "0 of the 4 faces"]);
    assert_parse(&err(b"OFF\n4 4 0\n0 0 0\n1 0 0\n", "x.off"), "OFF", &["truncated", "2 of the 4 vertices"]);
    assert_parse(&err(b"OFF\n", "x.off"), "OFF", &["truncated", "counts"]);
    let ply = io::ply::write(&tet(), Encoding::Ascii);
    assert_parse(&err(&ply[..ply.len() - 4], "x.ply"), "PLY", &["truncated", "face 4 of the 4"]);
    let header_only = &ply[..ply.windows(10).position(|w| w == b"end_header").unwrap()];
    assert_parse(&err(header_only, "x.ply"), "PLY", &["no 'end_header'"]);
    let stl = io::stl::write_ascii(&tet());
    assert_parse(&err(&stl.as_bytes()[..stl.len() / 2], "x.stl"), "STL", &["truncated"]);
}

#[test]
fn truncated_binary_files() {
    let m = tet();
    for enc in [Encoding::BinaryLittleEndian, Encoding::BinaryBigEndian] {
        let ply = io::ply::write(&m, enc);
        let data = ply.windows(11).position(|w| w == b"end_header\n").unwrap() + 11;
        // Cut inside the vertices, and inside the last face.
        assert_parse(&err(&ply[..data + 30], "x.ply"), "PLY", &["truncated", "vertex 2 of the 4"]);
        assert_parse(&err(&ply[..ply.len() - 1], "x.ply"), "PLY", &["truncated", "face 4 of the 4"]);
    }
    let stl = io::stl::write_binary(&m);
    assert_parse(&err(&stl[..stl.len() - 10], "x.stl"), "STL", &["truncated", "4 triangles"]);
    assert_parse(&err(&stl[..50], "x.stl"), "STL", &["truncated", "84 bytes"]);
    let glb = io::gltf::write_glb(&m);
    for cut in [6, 40, glb.len() - 1] {
        assert_parse(&err(&glb[..cut], "x.glb"), "GLB", &["truncated"]);
    }
}

#[test]
fn face_index_out_of_range() {
    assert_parse(
        &err(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n", "x.obj"),
        "OBJ",
        &["line 5", "vertex 9", "only 3 vertices"],
    );
    assert_parse(&err(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "x.obj"), "OBJ", &["line 4", "index 0"]);
    assert_parse(&err(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n", "x.obj"), "OBJ", &["line 4", "-4"]);
    assert_parse(
        &err(b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "x.off"),
        "OFF",
        &["line 6", "face 1", "vertex index 3", "only 3 vertices"],
    );
    let mut m = tet();
    m.triangles[2] = [0, 9, 2];
    for enc in [Encoding::Ascii, Encoding::BinaryLittleEndian] {
        let e = err(&io::ply::write(&m, enc), "x.ply");
        assert_eq!(e, MeshError::IndexOutOfRange { face: 2, index: 9, vertices: 4 });
        assert!(e.to_string().contains("Face 3 refers to vertex 10"), "{e}");
    }
    let mut glb = io::gltf::write_glb(&tet());
    let n = glb.len();
    glb[n - 4..].copy_from_slice(&7u32.to_le_bytes()); // last index
    assert_parse(&err(&glb, "x.glb"), "glTF", &["refers to vertex 7", "only 4 vertices"]);
}

#[test]
fn nan_and_inf_coordinates() {
    let nonfinite = |e: MeshError, v: usize| assert_eq!(e, MeshError::NonFinite { vertex: v }, "{e}");
    nonfinite(err(b"v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", "x.obj"), 1);
    nonfinite(err(b"v 0 0 0\nv 1 0 0\nv 0 -inf 0\nf 1 2 3\n", "x.obj"), 2);
    nonfinite(err(b"OFF\n3 1 0\n0 0 0\n1 0 Infinity\n0 1 0\n3 0 1 2\n", "x.off"), 1);
    let mut m = tet();
    m.positions[3].y = f64::NAN;
    for enc in [Encoding::Ascii, Encoding::BinaryLittleEndian, Encoding::BinaryBigEndian] {
        nonfinite(err(&io::ply::write(&m, enc), "x.ply"), 3);
    }
    let stl = io::stl::write_ascii(&m);
    assert!(stl.contains("NaN"));
    assert!(matches!(err(stl.as_bytes(), "x.stl"), MeshError::NonFinite { .. }));
    let mut m = tet();
    m.positions[1].x = f64::INFINITY;
    assert!(matches!(err(&io::stl::write_binary(&m), "x.stl"), MeshError::NonFinite { .. }));
    // GLB: overwrite the first vertex's x in the BIN chunk with NaN.
    let mut glb = io::gltf::write_glb(&tet());
    let bin = glb.windows(4).position(|w| w == b"BIN\0").unwrap() + 4;
    glb[bin..bin + 4].copy_from_slice(&f32::NAN.to_le_bytes());
    nonfinite(err(&glb, "x.glb"), 0);
    assert!(err(&glb, "x.glb").to_string().contains("not a finite number"));
}

#[test]
fn zero_faces() {
    let no_faces = |e: MeshError| assert_eq!(e, MeshError::Empty("no faces".into()));
    no_faces(err(b"v 0 0 0\nv 1 0 0\nv 0 1 0\n", "x.obj"));
    no_faces(err(b"OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", "x.off"));
    let verts_only = TriMesh::new(tet().positions, vec![]);
    no_faces(err(&io::ply::write(&verts_only, Encoding::Ascii), "x.ply"));
    no_faces(err(&io::ply::write(&verts_only, Encoding::BinaryLittleEndian), "x.ply"));
    assert!(matches!(err(&io::gltf::write_glb(&verts_only), "x.glb"), MeshError::Empty(_)));
    // Binary STL with 0 triangles has no vertices either.
    assert!(matches!(err(&io::stl::write_binary(&verts_only), "x.stl"), MeshError::Empty(_)));
    // Only points and lines in a glTF: nothing to draw.
    let json = r#"{"asset":{"version":"2.0"},"meshes":[{"primitives":[{"attributes":{"POSITION":0},"mode":0}]}],
        "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[0,0,0]}],
        "bufferViews":[{"buffer":0,"byteLength":36}],"buffers":[{"byteLength":36,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAA"}]}"#;
    let e = err(json.as_bytes(), "x.gltf");
    assert!(matches!(e, MeshError::Empty(_)), "{e:?}");
    assert!(err(b"OFF\n0 0 0\n", "x.off").to_string().contains("empty"));
}

#[test]
fn file_above_the_size_limit() {
    assert!(io::check_size(MAX_FILE_BYTES).is_ok());
    let e = io::check_size(300_000_000).unwrap_err();
    assert_eq!(e, MeshError::TooLarge { bytes: 300_000_000, limit: MAX_FILE_BYTES });
    assert!(e.to_string().contains("too large (300 MB"), "{e}");
    // read_path checks the size before reading: a sparse 300 MB file costs no disk or memory.
    let path = std::env::temp_dir().join(format!("cagelab-meshio-big-{}.obj", std::process::id()));
    let f = std::fs::File::create(&path).unwrap();
    f.set_len(300_000_000).unwrap();
    drop(f);
    let r = io::read_path(&path);
    let _ = std::fs::remove_file(&path);
    assert!(matches!(r, Err(MeshError::TooLarge { bytes: 300_000_000, .. })), "{r:?}");
}

#[test]
fn ply_header_errors() {
    let e = err(b"ply\nformat binary_middle_endian 1.0\nelement vertex 0\nend_header\n", "x.ply");
    assert_parse(&e, "PLY", &["line 2", "unknown format 'binary_middle_endian'"]);
    let e = err(b"ply\nformat ascii 2.0\nend_header\n", "x.ply");
    assert_parse(&e, "PLY", &["version 1.0"]);
    let e = err(b"ply\nelement vertex 1\nproperty float x\nend_header\n0\n", "x.ply");
    assert_parse(&e, "PLY", &["no 'format' line"]);
    let e = err(b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n", "x.ply");
    assert_parse(&e, "PLY", &["line 4", "unknown property type 'float128'"]);
    let e =
        err(b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n0 0\n", "x.ply");
    assert_parse(&e, "PLY", &["x, y or z"]);
    let e = err(
        b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 oops\n3 0 1 2\n",
        "x.ply",
    );
    assert_parse(&e, "PLY", &["line 12", "'oops'"]);
    // Huge announced counts with little data: a truncation error, not an allocation failure.
    let e = err(b"ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty double x\nproperty double y\nproperty double z\nend_header\n\0\0\0", "x.ply");
    assert_parse(&e, "PLY", &["truncated", "vertex 1 of the 4000000000"]);
}

#[test]
fn glb_container_errors() {
    let good = io::gltf::write_glb(&tet());
    let mut bad_magic = good.clone();
    bad_magic[..4].copy_from_slice(b"glTX");
    assert_parse(&err(&bad_magic, "x.glb"), "GLB", &["magic 'glTF'"]);
    let mut v1 = good.clone();
    v1[4..8].copy_from_slice(&1u32.to_le_bytes());
    assert_parse(&err(&v1, "x.glb"), "GLB", &["version 1"]);
    let mut long = good.clone();
    long[8..12].copy_from_slice(&(good.len() as u32 + 100).to_le_bytes());
    assert_parse(&err(&long, "x.glb"), "GLB", &["truncated", "announces"]);
    let mut json_len = good.clone();
    json_len[12..16].copy_from_slice(&100_000u32.to_le_bytes());
    assert_parse(&err(&json_len, "x.glb"), "GLB", &["chunk 1 announces 100000 bytes"]);
    let mut bin_len = good.clone();
    let b = good.windows(4).position(|w| w == b"BIN\0").unwrap();
    bin_len[b - 4..b].copy_from_slice(&(u32::MAX).to_le_bytes());
    assert_parse(&err(&bin_len, "x.glb"), "GLB", &["chunk 2 announces"]);
    let mut first_bin = good.clone();
    first_bin[16..20].copy_from_slice(b"BIN\0");
    assert_parse(&err(&first_bin, "x.glb"), "GLB", &["first chunk is not the JSON"]);
    let mut bad_json = good.clone();
    bad_json[20] = b'[';
    assert_parse(&err(&bad_json, "x.glb"), "glTF", &["JSON is invalid"]);
    // Valid JSON but an accessor reaching past its buffer.
    let json = r#"{"asset":{"version":"2.0"},"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],
        "accessors":[{"bufferView":0,"componentType":5126,"count":30,"type":"VEC3","min":[0,0,0],"max":[0,0,0]}],
        "bufferViews":[{"buffer":0,"byteLength":36}],"buffers":[{"byteLength":36,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAA"}]}"#;
    assert_parse(&err(json.as_bytes(), "x.gltf"), "glTF", &["accessor 0 (POSITION) reaches outside its buffer"]);
}

#[test]
fn stl_and_off_syntax_errors_name_the_line() {
    let e = err(b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 zero\n", "x.stl");
    assert_parse(&e, "STL", &["line 5", "'zero'"]);
    let e = err(
        b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\nendfacet\nendsolid\n",
        "x.stl",
    );
    assert_parse(&e, "STL", &["line 6", "needs 3 vertices"]);
    let e = err(b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n", "x.off");
    assert_parse(&e, "OFF", &["line 6", "announces 4 vertices but lists 3"]);
    let e = err(b"OFF\nthree 1 0\n", "x.off");
    assert_parse(&e, "OFF", &["line 2", "vertex count", "'three'"]);
}
