//! Format features, each on a small hand-written file whose expected mesh is known by construction.

use base64::Engine as _;
use cagelab_mesh::io::{self, Format};
use cagelab_mesh::{topology, DVec3, TriMesh};

/// Unit square as two triangles, the shape most hand-written files below encode.
fn square_positions() -> Vec<DVec3> {
    vec![DVec3::new(0., 0., 0.), DVec3::new(1., 0., 0.), DVec3::new(1., 1., 0.), DVec3::new(0., 1., 0.)]
}

fn read(bytes: &[u8], name: &str) -> TriMesh {
    io::read_bytes(bytes, name).unwrap_or_else(|e| panic!("{name}: {e}"))
}

// ---------- OBJ ----------

#[test]
fn obj_polygons_slashes_negative_indices_and_other_statements() {
    let src =
        "# comment\nmtllib a.mtl\no thing\nv 0 0 0\nv 1 0 0\nv 1 1 0 1.0\nv 0 1 0 0.5 0.5 0.5\nvt 0 0\nvn 0 0 1\n\
               g quad\nusemtl red\ns off\nf 1/1/1 2/1/1 3//1 4\nl 1 2\nf -4 -3 -2 # trailing comment\n";
    let m = read(src.as_bytes(), "a.obj");
    assert_eq!(m.positions, square_positions());
    // Quad fan (v0,vk,vk+1) then the relative-index triangle.
    assert_eq!(m.triangles, vec![[0, 1, 2], [0, 2, 3], [0, 1, 2]]);
}

#[test]
fn obj_crlf_and_bom() {
    let src = b"\xEF\xBB\xBFv 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3\r\n";
    let m = read(src, "crlf.obj");
    assert_eq!((m.num_vertices(), m.num_faces()), (3, 1));
}

#[test]
fn latin1_names_and_comments_are_fine() {
    // "# Körper" and "o Würfel" in ISO-8859-1 (not UTF-8), as older exporters write them.
    let src = b"# K\xF6rper\no W\xFCrfel\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    assert_eq!(read(src, "latin1.obj").num_faces(), 1);
    let stl = b"solid K\xF6rper\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid\n";
    assert_eq!(read(stl, "latin1.stl").num_faces(), 1);
    // DOS end-of-file mark after the data.
    assert_eq!(read(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n\x1a", "dos.obj").num_faces(), 1);
}

// ---------- OFF ----------

#[test]
fn off_variants_comments_and_colours() {
    let expect_tris = vec![[0, 1, 2], [0, 2, 3]];
    let files = [
        // plain, counts on the next line, a quad
        "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n",
        // counts on the header line, comments, blank lines, face colour after the indices
        "# made by hand\nOFF 4 1 0 # counts\n\n0 0 0\n1 0 0 # v1\n1 1 0\n0 1 0\n4 0 1 2 3 255 0 0\n",
        // COFF: vertex colours after xyz; two triangles with RGBA face colours
        "COFF\n4 2 5\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n1 1 0 0 0 255 255\n0 1 0 9 9 9 255\n3 0 1 2 1 0 0 1\n3 0 2 3 0 1 0 1\n",
        // NOFF: normals after xyz
        "NOFF\n4 2 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n1 1 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n3 0 2 3\n",
    ];
    for (k, f) in files.iter().enumerate() {
        let m = read(f.as_bytes(), "x.off");
        assert_eq!(m.positions, square_positions(), "file {k}");
        assert_eq!(m.triangles, expect_tris, "file {k}");
    }
}

#[test]
fn off_unsupported_variants_say_so() {
    let e = io::read_bytes(b"OFF BINARY\n", "x.off").unwrap_err().to_string();
    assert!(e.contains("binary OFF"), "{e}");
    let e = io::read_bytes(b"4OFF\n1 0 0\n0 0 0 1\n", "x.off").unwrap_err().to_string();
    assert!(e.contains("not 3-D"), "{e}");
}

// ---------- PLY ----------

/// Builds a binary PLY of the unit square with odd types and extra data to skip.
fn ply_binary(big: bool) -> Vec<u8> {
    let fmt = if big { "binary_big_endian" } else { "binary_little_endian" };
    let header = format!(
        "ply\nformat {fmt} 1.0\ncomment odd types\nobj_info test\nelement vertex 4\nproperty uchar flag\nproperty double x\n\
         property float y\nproperty list uchar ushort junk\nproperty short z\nproperty float confidence\n\
         element material 2\nproperty list int float coeffs\nproperty uchar r\n\
         element face 2\nproperty int id\nproperty list uint uint vertex_index\nproperty list uchar float texcoord\nend_header\n"
    );
    let mut out = header.into_bytes();
    let put = |out: &mut Vec<u8>, le: &[u8], be: Vec<u8>| out.extend_from_slice(if big { &be } else { le });
    for p in square_positions() {
        out.push(7); // flag
        put(&mut out, &p.x.to_le_bytes(), p.x.to_be_bytes().to_vec());
        put(&mut out, &(p.y as f32).to_le_bytes(), (p.y as f32).to_be_bytes().to_vec());
        out.push(2); // junk list: 2 ushorts
        put(&mut out, &[1, 0, 2, 0], vec![0, 1, 0, 2]);
        put(&mut out, &(p.z as i16).to_le_bytes(), (p.z as i16).to_be_bytes().to_vec());
        put(&mut out, &0.5f32.to_le_bytes(), 0.5f32.to_be_bytes().to_vec());
    }
    for _ in 0..2 {
        put(&mut out, &3i32.to_le_bytes(), 3i32.to_be_bytes().to_vec());
        for c in [0.1f32, 0.2, 0.3] {
            put(&mut out, &c.to_le_bytes(), c.to_be_bytes().to_vec());
        }
        out.push(200);
    }
    for (id, t) in [[0u32, 1, 2], [0, 2, 3]].iter().enumerate() {
        put(&mut out, &(id as i32).to_le_bytes(), (id as i32).to_be_bytes().to_vec());
        put(&mut out, &3u32.to_le_bytes(), 3u32.to_be_bytes().to_vec());
        for &i in t {
            put(&mut out, &i.to_le_bytes(), i.to_be_bytes().to_vec());
        }
        out.push(2);
        put(&mut out, &[0; 8], vec![0; 8]);
    }
    out
}

#[test]
fn ply_binary_both_endians_skip_extra_properties_and_elements() {
    for big in [false, true] {
        let m = read(&ply_binary(big), "x.ply");
        assert_eq!(m.positions, square_positions(), "big={big}");
        assert_eq!(m.triangles, vec![[0, 1, 2], [0, 2, 3]], "big={big}");
    }
}

#[test]
fn ply_ascii_with_int_coordinates_extra_elements_and_polygons() {
    let src = "ply\r\nformat ascii 1.0\r\ncomment crlf header\r\nelement vertex 4\r\nproperty int x\r\nproperty int y\r\n\
               property int z\r\nproperty uchar red\r\nelement edge 1\r\nproperty int vertex1\r\nproperty int vertex2\r\n\
               element face 1\r\nproperty list uchar int vertex_indices\r\nend_header\r\n\
               0 0 0 255\r\n1 0 0 255\r\n1 1 0 255\r\n0 1 0 255\r\n0 1\r\n4 0 1 2 3\r\n";
    let m = read(src.as_bytes(), "x.ply");
    assert_eq!(m.positions, square_positions());
    assert_eq!(m.triangles, vec![[0, 1, 2], [0, 2, 3]]);
}

// ---------- STL ----------

fn stl_binary(header: &[u8], tris: &[[DVec3; 3]]) -> Vec<u8> {
    let mut out = vec![b' '; 80];
    out[..header.len()].copy_from_slice(header);
    out.extend_from_slice(&(tris.len() as u32).to_le_bytes());
    for t in tris {
        out.extend_from_slice(&[0u8; 12]);
        for p in t {
            for c in p.to_array() {
                out.extend_from_slice(&(c as f32).to_le_bytes());
            }
        }
        out.extend_from_slice(&[0, 0]);
    }
    out
}

fn tet() -> TriMesh {
    TriMesh::new(vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z], vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
}

#[test]
fn stl_binary_header_starting_with_solid_is_binary_and_welded() {
    let m = tet();
    let tris: Vec<_> = (0..4).map(|f| m.tri(f)).collect();
    let bytes = stl_binary(b"solid exported by a tool that writes 'solid' in binary headers", &tris);
    for name in ["t.stl", "t.unknown", "t.obj"] {
        let back = read(&bytes, name);
        assert_eq!((back.num_vertices(), back.num_faces()), (4, 4), "{name}: welded to 4 vertices");
        let t = topology::analyze(&back);
        assert!(t.closed && t.manifold && t.oriented && t.genus == Some(0), "{name}: {t:?}");
        assert!((back.signed_volume() - 1.0 / 6.0).abs() < 1e-12);
    }
}

#[test]
fn stl_binary_with_unpatched_zero_count_uses_the_records_present() {
    let mut bytes = io::stl::write_binary(&tet());
    bytes[80..84].copy_from_slice(&0u32.to_le_bytes());
    let m = read(&bytes, "zero-count.stl");
    assert_eq!((m.num_vertices(), m.num_faces()), (4, 4));
}

#[test]
fn weld_exact_merges_bit_equal_positions_only() {
    let m = TriMesh::new(
        vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::new(-0.0, 0.0, 0.0), DVec3::X, DVec3::new(1e-300, 0.0, 0.0)],
        vec![[0, 1, 2], [3, 2, 4], [5, 1, 2]],
    );
    let w = io::weld_exact(&m);
    // -0 welds with +0 and the repeated X welds; 1e-300 is a different position and stays.
    assert_eq!(w.positions, vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::new(1e-300, 0.0, 0.0)]);
    assert_eq!(w.triangles, vec![[0, 1, 2], [0, 2, 1], [3, 1, 2]]);
}

#[test]
fn stl_ascii_weld_negative_zero_and_multiple_solids() {
    let src = "solid a\nfacet normal 0 0 -1\nouter loop\nvertex 0 0 0\nvertex 0 1 0\nvertex 1 0 0\nendloop\nendfacet\n\
               facet normal 0 -1 0\n outer loop\n  vertex -0 0 0\n  vertex 1 0 0\n  vertex 0 0 1\n endloop\nendfacet\nendsolid a\n\
               solid b\nFACET NORMAL 0 0 0\nOUTER LOOP\nVERTEX 0 0 -0.0\nVERTEX 0 0 1\nVERTEX 0 1 0\nENDLOOP\nENDFACET\n\
               facet normal 1 1 1\nouter loop\nvertex 1 0 0\nvertex 0 1 0\nvertex 0 0 1\nendloop\nendfacet\nendsolid b\n";
    let m = read(src.as_bytes(), "x.stl");
    assert_eq!((m.num_vertices(), m.num_faces()), (4, 4));
    let t = topology::analyze(&m);
    assert!(t.closed && t.oriented, "{t:?}");
}

// ---------- glTF / GLB ----------

/// A GLB container around `json` and `bin` (padded as the spec requires).
fn glb(json: &str, bin: &[u8]) -> Vec<u8> {
    let mut j = json.as_bytes().to_vec();
    while !j.len().is_multiple_of(4) {
        j.push(b' ');
    }
    let mut b = bin.to_vec();
    while !b.len().is_multiple_of(4) {
        b.push(0);
    }
    let total = 12 + 8 + j.len() + if b.is_empty() { 0 } else { 8 + b.len() };
    let mut out = b"glTF".to_vec();
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(j.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&j);
    if !b.is_empty() {
        out.extend_from_slice(&(b.len() as u32).to_le_bytes());
        out.extend_from_slice(b"BIN\0");
        out.extend_from_slice(&b);
    }
    out
}

/// Binary data: 4 square corners (f32), then u16 indices 0 1 2 0 2 3.
fn square_bin() -> Vec<u8> {
    let mut b = Vec::new();
    for p in square_positions() {
        for c in p.to_array() {
            b.extend_from_slice(&(c as f32).to_le_bytes());
        }
    }
    for i in [0u16, 1, 2, 0, 2, 3] {
        b.extend_from_slice(&i.to_le_bytes());
    }
    b
}

/// glTF JSON with the square as mesh 0 (indexed triangles, `mode`) and mesh 1 (non-indexed
/// first-3-vertices triangle), `nodes` and `scenes` spliced in, buffer 0 given by `buffer`.
fn square_json(mode: u32, nodes: &str, scenes: &str, buffer: &str) -> String {
    format!(
        r#"{{"asset":{{"version":"2.0"}},{scenes}"nodes":{nodes},
        "meshes":[{{"name":"sq","primitives":[{{"attributes":{{"POSITION":0}},"indices":1,"mode":{mode}}}]}},
                  {{"primitives":[{{"attributes":{{"POSITION":2}}}},{{"attributes":{{"POSITION":0}},"mode":1}}]}}],
        "accessors":[{{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}},
                     {{"bufferView":1,"componentType":5123,"count":6,"type":"SCALAR"}},
                     {{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}}],
        "bufferViews":[{{"buffer":0,"byteOffset":0,"byteLength":48}},{{"buffer":0,"byteOffset":48,"byteLength":12}}],
        "buffers":[{buffer}]}}"#
    )
}

#[test]
fn glb_merges_primitives_with_node_transforms() {
    // Scene: node 0 (square, translated) ; node 1 scaled ×2 with child node 2 (translated (1,0,0),
    // non-indexed triangle mesh; its lines primitive is ignored); node 3 outside the scene.
    let nodes = r#"[{"mesh":0,"translation":[10,20,30]},{"scale":[2,2,2],"children":[2]},
                    {"mesh":1,"translation":[1,0,0]},{"mesh":0}]"#;
    let json = square_json(4, nodes, r#""scene":0,"scenes":[{"nodes":[0,1]}],"#, r#"{"byteLength":60}"#);
    let m = read(&glb(&json, &square_bin()), "x.glb");
    let sq = square_positions();
    let mut expect: Vec<DVec3> = sq.iter().map(|p| *p + DVec3::new(10., 20., 30.)).collect();
    expect.extend(sq[..3].iter().map(|p| 2.0 * (*p + DVec3::X)));
    let mut got = m.positions.clone();
    let key = |p: &DVec3| (p.x.to_bits(), p.y.to_bits(), p.z.to_bits());
    got.sort_by_key(key);
    expect.sort_by_key(key);
    assert_eq!(got, expect);
    assert_eq!(m.num_faces(), 3, "2 square triangles + 1 implicit-index triangle");
    // Each face keeps its corner positions (translation/scale do not flip orientation).
    for f in 0..3 {
        let [a, b, c] = m.tri(f);
        assert!((b - a).cross(c - a).z > 0.0, "face {f} still faces +z");
    }
}

#[test]
fn gltf_strips_fans_mirroring_and_data_uri() {
    let b64 = base64::engine::general_purpose::STANDARD.encode(square_bin());
    let buffer = format!(r#"{{"byteLength":60,"uri":"data:application/octet-stream;base64,{b64}"}}"#);
    // Fan over 0 1 2 0 2 3: (0,1,2) (0,2,0) (0,0,2) (0,2,3); the two restart triangles are dropped.
    let json = square_json(6, r#"[{"mesh":0}]"#, r#""scenes":[{"nodes":[0]}],"#, &buffer);
    let m = read(json.as_bytes(), "x.gltf");
    assert_eq!(m.triangles, vec![[0, 1, 2], [0, 2, 3]]);
    // Strip over 0 1 2 0 2 3: (0,1,2), odd (2,1,0), (2,0,2) dropped, odd (2,0,3).
    let json = square_json(5, r#"[{"mesh":0}]"#, r#""scenes":[{"nodes":[0]}],"#, &buffer);
    let m = read(json.as_bytes(), "x.gltf");
    assert_eq!(m.triangles, vec![[0, 1, 2], [2, 1, 0], [2, 0, 3]]);
    // A mirroring node (scale -1 in x) reverses winding; the reader flips it back so the
    // normal of the mirrored square still points the same way relative to the mirrored space.
    let json = square_json(4, r#"[{"mesh":0,"scale":[-1,1,1]}]"#, r#""scenes":[{"nodes":[0]}],"#, &buffer);
    let m = read(json.as_bytes(), "x.gltf");
    assert_eq!(m.positions[1], DVec3::new(-1., 0., 0.));
    assert_eq!(m.triangles, vec![[0, 2, 1], [0, 3, 2]]);
    let [a, b, c] = m.tri(0);
    assert!((b - a).cross(c - a).z > 0.0, "mirrored face keeps facing +z");
}

#[test]
fn glb_seam_split_vertices_are_welded() {
    // A tetrahedron exported as 2 primitives (as a material split would), each with its own
    // copy of the corners, plus one extra duplicated corner (a uv seam) in the first.
    let tet = tet();
    let mut bin = Vec::new();
    let corners = |tris: &[usize]| -> Vec<DVec3> { tris.iter().flat_map(|&f| tet.tri(f)).collect() };
    let (a, b) = (corners(&[0, 1]), corners(&[2, 3]));
    for p in a.iter().chain(&b) {
        for c in p.to_array() {
            bin.extend_from_slice(&(c as f32).to_le_bytes());
        }
    }
    let json = r#"{"asset":{"version":"2.0"},"meshes":[{"primitives":[{"attributes":{"POSITION":0}},{"attributes":{"POSITION":1}}]}],
        "nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}],
        "accessors":[{"bufferView":0,"componentType":5126,"count":6,"type":"VEC3","min":[0,0,0],"max":[1,1,1]},
                     {"bufferView":0,"byteOffset":72,"componentType":5126,"count":6,"type":"VEC3","min":[0,0,0],"max":[1,1,1]}],
        "bufferViews":[{"buffer":0,"byteLength":144}],"buffers":[{"byteLength":144}]}"#;
    let m = read(&glb(json, &bin), "split.glb");
    assert_eq!((m.num_vertices(), m.num_faces()), (4, 4));
    let t = topology::analyze(&m);
    assert!(t.closed && t.manifold && t.oriented && t.components == 1, "{t:?}");
}

#[test]
fn gltf_without_scenes_takes_every_mesh() {
    let json = square_json(4, "[]", "", r#"{"byteLength":60}"#);
    let m = read(&glb(&json, &square_bin()), "x.glb");
    assert_eq!(m.num_faces(), 3);
}

#[test]
fn gltf_external_buffer_gets_a_clear_message() {
    let json =
        square_json(4, r#"[{"mesh":0}]"#, r#""scenes":[{"nodes":[0]}],"#, r#"{"byteLength":60,"uri":"scene.bin"}"#);
    let e = io::read_bytes(json.as_bytes(), "x.gltf").unwrap_err().to_string();
    assert!(e.contains("external file 'scene.bin'") && e.contains(".glb"), "{e}");
}

#[test]
fn gltf_required_extensions() {
    let base = square_json(4, r#"[{"mesh":0}]"#, r#""scenes":[{"nodes":[0]}],"#, r#"{"byteLength":60}"#);
    // A material extension does not change the geometry: the file loads.
    let with =
        |ext: &str| base.replacen('{', &format!(r#"{{"extensionsUsed":["{ext}"],"extensionsRequired":["{ext}"],"#), 1);
    let m = read(&glb(&with("KHR_materials_unlit"), &square_bin()), "x.glb");
    assert_eq!(m.num_faces(), 2);
    // Compressed geometry cannot be read: say which extension.
    let e = io::read_bytes(&glb(&with("KHR_draco_mesh_compression"), &square_bin()), "x.glb").unwrap_err().to_string();
    assert!(e.contains("extension 'KHR_draco_mesh_compression'"), "{e}");
}

#[test]
fn gltf_quantized_positions() {
    // KHR_mesh_quantization: normalized u16 positions (65535 → 1.0), non-indexed.
    let mut bin = Vec::new();
    for p in [[0u16, 0, 0], [65535, 0, 0], [0, 65535, 0]] {
        for c in p {
            bin.extend_from_slice(&c.to_le_bytes());
        }
    }
    let json = r#"{"asset":{"version":"2.0"},"extensionsUsed":["KHR_mesh_quantization"],"extensionsRequired":["KHR_mesh_quantization"],
        "meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],
        "accessors":[{"bufferView":0,"componentType":5123,"normalized":true,"count":3,"type":"VEC3","min":[0,0,0],"max":[65535,65535,0]}],
        "bufferViews":[{"buffer":0,"byteLength":18}],"buffers":[{"byteLength":18}]}"#;
    let m = read(&glb(json, &bin), "q.glb");
    assert_eq!(m.positions, vec![DVec3::ZERO, DVec3::X, DVec3::Y]);
}

// ---------- sniffing ----------

#[test]
fn wrong_or_missing_extension_is_sniffed() {
    let m = tet();
    let cases: Vec<(Vec<u8>, Format)> = vec![
        (io::obj::write(&m).into_bytes(), Format::Obj),
        (io::off::write(&m).into_bytes(), Format::Off),
        (io::ply::write(&m, io::ply::Encoding::Ascii), Format::Ply),
        (io::ply::write(&m, io::ply::Encoding::BinaryBigEndian), Format::Ply),
        (io::stl::write_ascii(&m).into_bytes(), Format::Stl),
        (io::stl::write_binary(&m), Format::Stl),
        (io::gltf::write_glb(&m), Format::Glb),
        (b"# comment first\nOFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n".to_vec(), Format::Off),
    ];
    for (bytes, fmt) in &cases {
        assert_eq!(io::sniff(bytes), Some(*fmt));
        for name in ["mesh", "mesh.txt", "mesh.obj", "mesh.stl", "mesh.ply", "mesh.glb"] {
            let back = io::read_bytes(bytes, name).unwrap_or_else(|e| panic!("{fmt:?} as {name}: {e}"));
            assert!(back.num_faces() >= 1, "{fmt:?} as {name}");
        }
    }
}

// ---------- open / non-manifold meshes load ----------

#[test]
fn open_and_non_manifold_meshes_load_with_flags() {
    // Open: one triangle.
    let m = read(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "open.obj");
    let t = topology::analyze(&m);
    assert!(!t.closed && t.boundary_edges == 3, "{t:?}");
    // Non-manifold: three triangles on one edge (a "book"), in OFF.
    let src = "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n";
    let m = read(src.as_bytes(), "book.off");
    let t = topology::analyze(&m);
    assert!(!t.manifold && t.nonmanifold_edges == 1, "{t:?}");
    assert!(!t.warnings().is_empty());
    // Inconsistent orientation: the tet with one face flipped, in PLY.
    let mut flipped = tet();
    flipped.triangles[3] = [1, 3, 2];
    let m = read(&io::ply::write(&flipped, io::ply::Encoding::Ascii), "flip.ply");
    let t = topology::analyze(&m);
    assert!(t.closed && !t.oriented, "{t:?}");
}
