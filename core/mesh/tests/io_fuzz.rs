//! Deterministic fuzz-style test: random byte strings and random mutations / truncations of
//! valid files of every format go through `read_bytes` and every reader, and each accepted mesh
//! through the steps after parsing (topology, export to every format and back); none may panic,
//! and each input must stay within a time and memory budget (issue 15).

#[path = "../../testkit/src/budget.rs"]
mod budget;
#[path = "../../testkit/src/fuzz.rs"]
mod fuzz;

use budget::PeakAlloc;
use fuzz::{mutate, Probe, Rng};
use std::time::Duration;

#[global_allocator]
static A: PeakAlloc = PeakAlloc;

use cagelab_mesh::io::{self, ply::Encoding, Format};
use cagelab_mesh::{topology, DVec3, TriMesh};

/// An octahedron: 6 vertices, 8 faces (small, closed).
fn octa() -> TriMesh {
    let p = vec![DVec3::X, -DVec3::X, DVec3::Y, -DVec3::Y, DVec3::Z, -DVec3::Z];
    let t = vec![[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]];
    TriMesh::new(p, t)
}

fn samples() -> Vec<(&'static str, Vec<u8>)> {
    let m = octa();
    vec![
        ("a.obj", io::obj::write(&m).into_bytes()),
        ("a.off", io::off::write(&m).into_bytes()),
        ("a.ply", io::ply::write(&m, Encoding::Ascii)),
        ("b.ply", io::ply::write(&m, Encoding::BinaryLittleEndian)),
        ("c.ply", io::ply::write(&m, Encoding::BinaryBigEndian)),
        ("a.stl", io::stl::write_ascii(&m).into_bytes()),
        ("b.stl", io::stl::write_binary(&m)),
        ("a.glb", io::gltf::write_glb(&m)),
        ("a.gltf", io::gltf::write_gltf(&m).into_bytes()),
    ]
}

const FORMATS: [Format; 6] = [Format::Obj, Format::Off, Format::Ply, Format::Stl, Format::Gltf, Format::Glb];

/// Feeds `bytes` to `read_bytes` and every reader; an accepted mesh goes on through topology and
/// an export to every format, read back. Returns whether `read_bytes` accepted it.
pub fn run(bytes: &[u8], name: &str) -> bool {
    let Ok(m) = io::read_bytes(bytes, name) else {
        for f in FORMATS {
            let _ = io::read_format(bytes, f);
        }
        return false;
    };
    for f in FORMATS {
        let _ = io::read_format(bytes, f);
    }
    let t = topology::analyze(&m);
    assert_eq!((t.vertices, t.faces), (m.num_vertices(), m.num_faces()));
    // STL and glTF store f32: coordinates beyond its range have no faithful export there.
    let fits_f32 = m.positions.iter().all(|p| p.abs().max_element() < f32::MAX as f64);
    for f in FORMATS {
        if !fits_f32 && matches!(f, Format::Stl | Format::Gltf | Format::Glb) {
            continue;
        }
        let out = io::write_format(&m, f);
        let back = io::read_format(&out, f).expect("an exported mesh reads back");
        assert_eq!(back.num_faces(), m.num_faces(), "{f:?} keeps every face");
    }
    true
}

/// The probe the fuzz tests use: 2 s and 64 MB + 64 bytes per input byte per input (debug
/// builds; the readers need well under a tenth of that).
fn probe() -> Probe {
    Probe::new(Duration::from_secs(2), 64 << 20, 64)
}

#[test]
fn no_input_panics() {
    let mut rng = Rng(0xC0FFEE);
    let mut p = probe();
    let samples = samples();
    for (name, s) in &samples {
        let m = io::read_bytes(s, name).unwrap_or_else(|e| panic!("sample {name} must be valid: {e}"));
        assert_eq!(m.num_faces(), 8, "{name}");
    }
    // Pure noise, of many lengths (including exactly binary-STL-sized ones).
    for k in 0..2000 {
        let len = if k % 10 == 0 { 84 + 50 * rng.below(4) } else { rng.below(600) };
        let mut v: Vec<u8> = (0..len).map(|_| rng.next() as u8).collect();
        // Sometimes prefix a magic so the binary readers get past their first check.
        match k % 5 {
            1 => v.splice(0..0, b"glTF\x02\0\0\0".iter().copied()).for_each(drop),
            2 => v.splice(0..0, b"ply\nformat binary_little_endian 1.0\n".iter().copied()).for_each(drop),
            3 => v.splice(0..0, b"OFF\n".iter().copied()).for_each(drop),
            _ => {}
        }
        if k % 5 == 1 && v.len() >= 12 {
            let l = v.len() as u32;
            v[8..12].copy_from_slice(&l.to_le_bytes());
        }
        p.run("noise", &v, |b| run(b, "noise"));
    }
    // Mutations and truncations of valid files.
    for (name, s) in &samples {
        let before = p.accepted;
        for _ in 0..1500 {
            let v = mutate(&mut rng, s);
            p.run(name, &v, |b| run(b, name));
        }
        let accepted = p.accepted - before;
        // Some mutations keep the file valid (a changed digit), most do not: both paths are hit.
        assert!(accepted > 0 && accepted < 1500, "{name}: {accepted} of 1500 mutants accepted");
        for cut in 0..s.len() {
            // No proper prefix of a file is a complete file, except where only trailing text is cut.
            p.run(name, &s[..cut], |b| run(b, name));
        }
    }
    println!("mesh fuzz: {}; each through read_bytes, all {} readers, topology and export", p.summary(), FORMATS.len());
    assert!(p.problems.is_empty(), "problems:\n{}", p.problems.join("\n"));
}
