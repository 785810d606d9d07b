//! Round trips: read a shared OBJ, write it in every format, read it back through `read_bytes`
//! (sniffing, with a neutral name) and compare with the original.

use cagelab_mesh::io::{self, ply::Encoding, Format};
use cagelab_mesh::{topology, DVec3, TriMesh};

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/meshes");

fn f32_round(p: DVec3) -> DVec3 {
    DVec3::new(p.x as f32 as f64, p.y as f32 as f64, p.z as f32 as f64)
}

/// Every format's writer, with whether it keeps f64 positions exactly, and whether it keeps
/// vertex order (STL stores loose triangles and is re-welded on reading).
type Writer = (&'static str, fn(&TriMesh) -> Vec<u8>, bool, bool);

fn writers() -> Vec<Writer> {
    vec![
        ("obj", |m| io::obj::write(m).into_bytes(), true, true),
        ("off", |m| io::off::write(m).into_bytes(), true, true),
        ("ply ascii", |m| io::ply::write(m, Encoding::Ascii), true, true),
        ("ply binary le", |m| io::ply::write(m, Encoding::BinaryLittleEndian), true, true),
        ("ply binary be", |m| io::ply::write(m, Encoding::BinaryBigEndian), true, true),
        ("stl ascii", |m| io::stl::write_ascii(m).into_bytes(), true, false),
        ("stl binary", io::stl::write_binary, false, false),
        ("glb", io::gltf::write_glb, false, true),
        ("gltf", |m| io::gltf::write_gltf(m).into_bytes(), false, true),
    ]
}

fn check_roundtrip(name: &str, m: &TriMesh) {
    for (fmt, write, exact, ordered) in writers() {
        let bytes = write(m);
        // A name without a known extension: the content alone must identify the format.
        let back = io::read_bytes(&bytes, "roundtrip.bin").unwrap_or_else(|e| panic!("{name} via {fmt}: {e}"));
        let expect = |p: DVec3| if exact { p } else { f32_round(p) };
        assert_eq!(back.num_faces(), m.num_faces(), "{name} via {fmt}: F");
        assert_eq!(back.num_vertices(), m.num_vertices(), "{name} via {fmt}: V (STL: after welding)");
        if ordered {
            assert_eq!(back.triangles, m.triangles, "{name} via {fmt}: triangles");
            for (i, (a, b)) in m.positions.iter().zip(&back.positions).enumerate() {
                assert_eq!(expect(*a), *b, "{name} via {fmt}: vertex {i}");
            }
        } else {
            // Same geometry triangle by triangle, and the weld restored the same topology.
            for f in 0..m.num_faces() {
                assert_eq!(m.tri(f).map(expect), back.tri(f), "{name} via {fmt}: face {f}");
            }
            let (ta, tb) = (topology::analyze(m), topology::analyze(&back));
            assert_eq!((ta.edges, ta.closed, ta.manifold, ta.genus), (tb.edges, tb.closed, tb.manifold, tb.genus));
        }
    }
}

#[test]
fn shared_meshes_round_trip_through_every_format() {
    for name in ["homer_simple", "knight", "spot", "armadillo"] {
        let path = format!("{DATA}/{name}.obj");
        if !std::path::Path::new(&path).exists() {
            panic!("test data missing: the test data is part of the repo (data/) {name}");
        }
        let m = io::read_path(&path).unwrap();
        check_roundtrip(name, &m);
    }
}

#[test]
fn write_format_matches_each_formats_own_name() {
    let m =
        io::read_bytes(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n", "t.obj").unwrap();
    for f in [Format::Obj, Format::Off, Format::Ply, Format::Stl, Format::Gltf, Format::Glb] {
        let bytes = io::write_format(&m, f);
        assert_eq!(io::sniff(&bytes), Some(f), "{f:?}");
        // The tet has exact f32 coordinates, so every format gives the same triangles back
        // (STL renumbers vertices when welding: compare corner positions face by face).
        let back = io::read_bytes(&bytes, "").unwrap();
        assert_eq!((back.num_vertices(), back.num_faces()), (4, 4), "{f:?}");
        for k in 0..4 {
            assert_eq!(back.tri(k), m.tri(k), "{f:?}: face {k}");
        }
    }
}

#[test]
fn awkward_values_round_trip() {
    // Tiny, huge, negative zero and subnormal coordinates must survive the text formats exactly.
    let m = TriMesh::new(
        vec![
            DVec3::new(0.1, -0.0, 1e-300),
            DVec3::new(1.0 / 3.0, 123456789.12345679, -5e-324),
            DVec3::new(-1e300, 2.5, 0.0),
            DVec3::new(7.0, 8.0, 9.0),
        ],
        vec![[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]],
    );
    for (fmt, write, exact, _) in writers() {
        if !exact {
            continue;
        }
        let back = io::read_bytes(&write(&m), "x").unwrap_or_else(|e| panic!("{fmt}: {e}"));
        assert_eq!(back.triangles.len(), 4, "{fmt}");
        for f in 0..4 {
            let (a, b) = (m.tri(f), back.tri(f));
            for k in 0..3 {
                assert_eq!(
                    a[k].to_array().map(f64::to_bits),
                    b[k].to_array().map(f64::to_bits),
                    "{fmt}: face {f} corner {k}"
                );
            }
        }
    }
}
