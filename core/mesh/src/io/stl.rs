//! STL, ASCII and binary. STL stores loose triangles; vertices are welded by exact position
//! (bit-equal coordinates, with -0 = +0) so edges are shared and topology can be analysed.
//!
//! Binary vs ASCII: a binary file's 80-byte header may itself start with "solid", so the size
//! formula `84 + 50·count == length` decides first; otherwise text starting with `solid` is ASCII.

use super::{clip, Tokens, Welder};
use crate::{DVec3, MeshError, TriMesh};

const FMT: &str = "STL";

/// Does the length match a binary STL of the triangle count in bytes 80..84?
pub fn is_binary_size(bytes: &[u8]) -> bool {
    binary_count(bytes).is_some_and(|n| 84 + 50 * n == bytes.len() as u64)
}

fn binary_count(bytes: &[u8]) -> Option<u64> {
    let c = bytes.get(80..84)?;
    Some(u32::from_le_bytes([c[0], c[1], c[2], c[3]]) as u64)
}

/// Read STL (either encoding) into V: #V×3 welded positions, F: #F×3 triangles.
pub fn read(bytes: &[u8]) -> Result<TriMesh, MeshError> {
    let head = &bytes[..bytes.len().min(512)];
    let starts_solid = {
        let t = head.iter().position(|b| !b.is_ascii_whitespace()).map_or(&[][..], |i| &head[i..]);
        t.starts_with(b"solid")
    };
    // A binary header can start with "solid"; then the bytes after it are not text.
    let texty = !head.iter().any(|&b| super::is_binary_byte(b));
    if !is_binary_size(bytes) && starts_solid && texty {
        read_ascii(bytes)
    } else {
        read_binary(bytes)
    }
}

fn read_binary(bytes: &[u8]) -> Result<TriMesh, MeshError> {
    let Some(n) = binary_count(bytes) else {
        return Err(MeshError::parse(
            FMT,
            format!("the file is truncated: a binary STL needs at least 84 bytes, this one has {}", bytes.len()),
        ));
    };
    // Streaming exporters may leave the count at 0; then whole records after the header count.
    let body = bytes.len() as u64 - 84;
    let n = if n == 0 && body > 0 && body.is_multiple_of(50) { body / 50 } else { n };
    let need = 84 + 50 * n;
    if (bytes.len() as u64) < need {
        return Err(MeshError::parse(
            FMT,
            format!(
                "the file is truncated: the header announces {n} triangles ({need} bytes) but the file has {} bytes",
                bytes.len()
            ),
        ));
    }
    // Extra bytes after the last triangle (some exporters pad) are ignored.
    let mut w = Welder::new(n as usize);
    for rec in bytes[84..need as usize].chunks_exact(50) {
        let f = |o: usize| f32::from_le_bytes([rec[o], rec[o + 1], rec[o + 2], rec[o + 3]]) as f64;
        // Bytes 0..12 are the facet normal (ignored), then three corners, then 2 attribute bytes.
        let c = [0, 1, 2].map(|k| w.vertex([f(12 + 12 * k), f(16 + 12 * k), f(20 + 12 * k)]));
        w.mesh.triangles.push(c);
    }
    Ok(w.mesh)
}

fn read_ascii(bytes: &[u8]) -> Result<TriMesh, MeshError> {
    let text = super::text(bytes, FMT)?;
    let text: &str = &text;
    let mut t = Tokens::new(text, 1);
    let mut w = Welder::new(text.len() / 250);
    let mut corners: Vec<[f64; 3]> = Vec::with_capacity(4);
    let trunc = |what: &str| MeshError::parse(FMT, format!("the file is truncated: it ends {what}"));
    let expect = |t: &mut Tokens, word: &str| -> Result<(), MeshError> {
        match t.next() {
            Some(x) if x.eq_ignore_ascii_case(word) => Ok(()),
            Some(x) => Err(unexpected(t, &format!("'{word}'"), x)),
            None => Err(trunc(&format!("where '{word}' was expected"))),
        }
    };
    expect(&mut t, "solid")?;
    t.skip_line(); // the solid's name
    loop {
        match t.next() {
            None => return Err(trunc("before 'endsolid'")),
            Some(x) if x.eq_ignore_ascii_case("endsolid") => {
                t.skip_line();
                match t.next() {
                    None => break,
                    // Several solids in one file are merged.
                    Some(x) if x.eq_ignore_ascii_case("solid") => t.skip_line(),
                    Some(x) => return Err(unexpected(&t, "'solid' or the end of the file after 'endsolid'", x)),
                }
            }
            Some(x) if x.eq_ignore_ascii_case("facet") => {
                // "normal nx ny nz" (ignored) up to "outer loop".
                loop {
                    match t.next() {
                        None => return Err(trunc("inside a facet")),
                        Some(y) if y.eq_ignore_ascii_case("outer") => break,
                        Some(_) => {}
                    }
                }
                expect(&mut t, "loop")?;
                corners.clear();
                loop {
                    match t.next() {
                        None => return Err(trunc("inside a facet")),
                        Some(y) if y.eq_ignore_ascii_case("endloop") => break,
                        Some(y) if y.eq_ignore_ascii_case("vertex") => {
                            let mut c = [0.0; 3];
                            for slot in &mut c {
                                let tok = t.next().ok_or_else(|| trunc("inside a vertex"))?;
                                *slot = tok.parse().map_err(|_| unexpected(&t, "a vertex coordinate (number)", tok))?;
                            }
                            corners.push(c);
                        }
                        Some(y) => return Err(unexpected(&t, "'vertex' or 'endloop'", y)),
                    }
                }
                if corners.len() < 3 {
                    return Err(MeshError::parse(
                        FMT,
                        format!("line {}: a facet needs 3 vertices, found {}", t.line, corners.len()),
                    ));
                }
                expect(&mut t, "endfacet")?;
                w.polygon(&corners);
            }
            Some(x) => return Err(unexpected(&t, "'facet' or 'endsolid'", x)),
        }
    }
    Ok(w.mesh)
}

/// Error for an unexpected token; a token cut off by the end of the file means truncation.
fn unexpected(t: &Tokens, expected: &str, found: &str) -> MeshError {
    if t.at_end() {
        MeshError::parse(
            FMT,
            format!("the file is truncated: it ends in the middle of '{}' on line {}", clip(found), t.line),
        )
    } else {
        MeshError::parse(FMT, format!("line {}: expected {expected}, found '{}'", t.line, clip(found)))
    }
}

fn face_normal(m: &TriMesh, t: &[u32; 3]) -> DVec3 {
    let [a, b, c] = t.map(|i| m.positions[i as usize]);
    (b - a).cross(c - a).normalize_or_zero()
}

/// Write V/F as binary STL (f32 coordinates, unit facet normals, zero attribute bytes).
/// The header does not start with "solid", so other readers do not mistake it for ASCII.
pub fn write_binary(mesh: &TriMesh) -> Vec<u8> {
    let mut out = Vec::with_capacity(84 + 50 * mesh.num_faces());
    let mut header = [b' '; 80];
    header[..21].copy_from_slice(b"binary STL by CageLab");
    out.extend_from_slice(&header);
    out.extend_from_slice(&(mesh.num_faces() as u32).to_le_bytes());
    for t in &mesh.triangles {
        let n = face_normal(mesh, t);
        let corners = t.map(|i| mesh.positions[i as usize]);
        for v in std::iter::once(n).chain(corners) {
            for c in v.to_array() {
                out.extend_from_slice(&(c as f32).to_le_bytes());
            }
        }
        out.extend_from_slice(&[0, 0]);
    }
    out
}

/// Write V/F as ASCII STL (shortest round-trip f64 text, so positions read back exactly).
pub fn write_ascii(mesh: &TriMesh) -> String {
    use std::fmt::Write;
    let mut s = String::from("solid cagelab\n");
    for t in &mesh.triangles {
        let n = face_normal(mesh, t);
        let _ = writeln!(s, "facet normal {:?} {:?} {:?}\n outer loop", n.x, n.y, n.z);
        for i in t {
            let p = mesh.positions[*i as usize];
            let _ = writeln!(s, "  vertex {:?} {:?} {:?}", p.x, p.y, p.z);
        }
        let _ = writeln!(s, " endloop\nendfacet");
    }
    s.push_str("endsolid cagelab\n");
    s
}
