//! Deterministic fuzz-style test: random byte strings and random mutations / truncations of
//! valid files of every format go through `read_bytes` and every reader; none may panic.

use std::panic::{catch_unwind, AssertUnwindSafe};

use cagelab_mesh::io::{self, ply::Encoding, Format};
use cagelab_mesh::{DVec3, TriMesh};

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        // splitmix64
        self.0 = self.0.wrapping_add(0x9E3779B97F4A7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58476D1CE4E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D049BB133111EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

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

fn mutate(rng: &mut Rng, src: &[u8]) -> Vec<u8> {
    let mut v = src.to_vec();
    let rounds = 1 + rng.below(4);
    for _ in 0..rounds {
        let n = v.len();
        match rng.below(7) {
            0 => v.truncate(rng.below(n + 1)),
            1 if n > 0 => {
                let i = rng.below(n);
                v[i] = rng.next() as u8;
            }
            2 if n > 0 => {
                let i = rng.below(n);
                v[i] ^= 1 << rng.below(8);
            }
            3 => {
                let i = rng.below(n + 1);
                let ins: Vec<u8> = (0..1 + rng.below(8)).map(|_| rng.next() as u8).collect();
                v.splice(i..i, ins);
            }
            4 if n > 0 => {
                let i = rng.below(n);
                let j = (i + 1 + rng.below(16)).min(n);
                v.drain(i..j);
            }
            // Overwrite a 4-byte word (counts, lengths, offsets in binary formats).
            5 if n >= 4 => {
                let i = rng.below(n - 3);
                let w = match rng.below(4) {
                    0 => 0u32,
                    1 => u32::MAX,
                    2 => rng.next() as u32 % 1000,
                    _ => rng.next() as u32,
                };
                v[i..i + 4].copy_from_slice(&w.to_le_bytes());
            }
            // Replace a digit run with a large or odd number (text counts and indices).
            _ => {
                let digits: Vec<usize> = (0..n).filter(|&i| v[i].is_ascii_digit()).collect();
                if !digits.is_empty() {
                    let i = digits[rng.below(digits.len())];
                    let rep: &[u8] =
                        [&b"4294967296"[..], b"99999999999999999999", b"-1", b"nan", b"1e999", b"0"][rng.below(6)];
                    v.splice(i..i + 1, rep.iter().copied());
                }
            }
        }
    }
    v
}

const FORMATS: [Format; 6] = [Format::Obj, Format::Off, Format::Ply, Format::Stl, Format::Gltf, Format::Glb];

/// Feeds `bytes` to `read_bytes` and every reader; returns whether `read_bytes` accepted it.
fn run(bytes: &[u8], name: &str, failures: &mut Vec<String>) -> bool {
    let mut ok = false;
    let r = catch_unwind(AssertUnwindSafe(|| {
        ok = io::read_bytes(bytes, name).is_ok();
        for f in FORMATS {
            let _ = io::read_format(bytes, f);
        }
    }));
    if r.is_err() && failures.len() < 20 {
        failures.push(format!(
            "{name}: {} bytes, starts {:?}",
            bytes.len(),
            String::from_utf8_lossy(&bytes[..bytes.len().min(120)])
        ));
    }
    ok
}

#[test]
fn no_input_panics() {
    let mut rng = Rng(0xC0FFEE);
    let mut failures = Vec::new();
    let mut runs = 0usize;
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
        runs += 1;
        run(&v, "noise", &mut failures);
    }
    // Mutations and truncations of valid files.
    for (name, s) in &samples {
        let mut accepted = 0;
        for _ in 0..1500 {
            let v = mutate(&mut rng, s);
            accepted += run(&v, name, &mut failures) as usize;
            runs += 1;
        }
        // Some mutations keep the file valid (a changed digit), most do not: both paths are hit.
        assert!(accepted > 0 && accepted < 1500, "{name}: {accepted} of 1500 mutants accepted");
        for cut in 0..s.len() {
            // No proper prefix of a file is a complete file, except where only trailing text is cut.
            runs += 1;
            run(&s[..cut], name, &mut failures);
        }
    }
    println!("{runs} inputs, each through read_bytes and all {} readers", FORMATS.len());
    assert!(failures.is_empty(), "readers panicked on:\n{}", failures.join("\n"));
}
