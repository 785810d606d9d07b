//! Wavefront OBJ: positions (`v`) and faces (`f`) only; polygons are fan-triangulated, every other
//! statement (vt, vn, g, o, usemtl, l, p, ...) is ignored. All objects / groups are merged.
//!
//! Hand-written (rather than `tobj`) so errors can name the line, and because the reader only
//! needs two statements.

use super::number;
use crate::{DVec3, MeshError, TriMesh};

const FMT: &str = "OBJ";

/// Read OBJ text into V: #V×3 positions, F: #F×3 triangles (1-based and negative indices resolved).
pub fn read(bytes: &[u8]) -> Result<TriMesh, MeshError> {
    let text = super::text(bytes, FMT)?;
    let text: &str = &text;
    let mut mesh = TriMesh::default();
    // Largest positive index seen and its line: forward references are tolerated, checked at the end.
    let mut max_ref: Option<(u64, usize)> = None;
    let mut poly: Vec<u32> = Vec::with_capacity(8);
    let mut w = Words::new(text);
    while !w.done() {
        let ln = w.line;
        match w.next() {
            Some("v") => {
                let mut c = [0.0f64; 3];
                for (k, slot) in c.iter_mut().enumerate() {
                    let tok = w.next().ok_or_else(|| {
                        MeshError::parse(FMT, format!("line {ln}: a vertex (v) needs 3 coordinates, found {k}"))
                    })?;
                    *slot = number(tok, FMT, ln, "a vertex coordinate (number)")?;
                }
                if mesh.positions.len() >= u32::MAX as usize {
                    return Err(MeshError::parse(FMT, format!("line {ln}: too many vertices")));
                }
                mesh.positions.push(DVec3::from_array(c));
            }
            Some("f") => {
                poly.clear();
                let nv = mesh.positions.len() as i64;
                while let Some(tok) = w.next() {
                    let vtok = tok.bytes().position(|b| b == b'/').map_or(tok, |k| &tok[..k]);
                    let i: i64 = match index(vtok) {
                        Some(i) => i,
                        None => number(vtok, FMT, ln, "a vertex index (integer) in the face")?,
                    };
                    let idx = if i > 0 {
                        i - 1
                    } else if i < 0 {
                        nv + i
                    } else {
                        return Err(MeshError::parse(
                            FMT,
                            format!("line {ln}: vertex index 0 (OBJ indices start at 1)"),
                        ));
                    };
                    if idx < 0 {
                        return Err(MeshError::parse(
                            FMT,
                            format!(
                                "line {ln}: relative index {i} points before the first vertex ({nv} defined so far)"
                            ),
                        ));
                    }
                    if idx >= u32::MAX as i64 {
                        return Err(MeshError::parse(FMT, format!("line {ln}: vertex index {i} is too large")));
                    }
                    if max_ref.is_none_or(|(m, _)| idx as u64 > m) {
                        max_ref = Some((idx as u64, ln));
                    }
                    poly.push(idx as u32);
                }
                if poly.len() < 3 {
                    return Err(MeshError::parse(
                        FMT,
                        format!("line {ln}: a face (f) needs at least 3 vertices, found {}", poly.len()),
                    ));
                }
                for k in 1..poly.len() - 1 {
                    mesh.triangles.push([poly[0], poly[k], poly[k + 1]]);
                }
            }
            _ => {}
        }
        w.next_line();
    }
    if let Some((m, ln)) = max_ref {
        if m >= mesh.positions.len() as u64 {
            return Err(MeshError::parse(
                FMT,
                format!(
                    "line {ln}: a face refers to vertex {} but the file has only {} vertices",
                    m + 1,
                    mesh.positions.len()
                ),
            ));
        }
    }
    Ok(mesh)
}

/// Fast path for a plain decimal index (`12`, `-3`); `None` sends odd text to the checked parser.
fn index(s: &str) -> Option<i64> {
    let (neg, digits) = match s.as_bytes() {
        [b'-', rest @ ..] => (true, rest),
        b => (false, b),
    };
    if digits.is_empty() || digits.len() > 12 {
        return None;
    }
    let mut v: i64 = 0;
    for &d in digits {
        if !d.is_ascii_digit() {
            return None;
        }
        v = v * 10 + (d - b'0') as i64;
    }
    Some(if neg { -v } else { v })
}

/// Whitespace-separated words of a text, one line at a time: `next` stops at the end of the
/// line or a `#` comment, `next_line` moves on. One pass over the bytes (cheaper than splitting
/// lines and words with searchers on every line).
struct Words<'a> {
    s: &'a str,
    pos: usize,
    /// Current line, from 1.
    line: usize,
}

impl<'a> Words<'a> {
    fn new(s: &'a str) -> Self {
        Words { s, pos: 0, line: 1 }
    }

    fn done(&self) -> bool {
        self.pos >= self.s.len()
    }

    /// Next word of the current line.
    fn next(&mut self) -> Option<&'a str> {
        let b = self.s.as_bytes();
        while self.pos < b.len() && matches!(b[self.pos], b' ' | b'\t' | b'\r' | b'\x0b' | b'\x0c') {
            self.pos += 1;
        }
        if self.pos == b.len() || matches!(b[self.pos], b'\n' | b'#') {
            return None;
        }
        let start = self.pos;
        while self.pos < b.len() && !b[self.pos].is_ascii_whitespace() && b[self.pos] != b'#' {
            self.pos += 1;
        }
        // Boundaries are ASCII bytes, so both ends are char boundaries.
        self.s.get(start..self.pos)
    }

    /// Skip the rest of the current line.
    fn next_line(&mut self) {
        let b = self.s.as_bytes();
        while self.pos < b.len() && b[self.pos] != b'\n' {
            self.pos += 1;
        }
        self.pos += 1;
        self.line += 1;
    }
}

/// Write positions and faces as OBJ text (1-based indices, shortest round-trip floats, so
/// reading it back gives bit-identical positions).
pub fn write(mesh: &TriMesh) -> String {
    use std::fmt::Write;
    let mut s = String::with_capacity(mesh.num_vertices() * 40 + mesh.num_faces() * 24);
    for p in &mesh.positions {
        let _ = writeln!(s, "v {:?} {:?} {:?}", p.x, p.y, p.z);
    }
    for t in &mesh.triangles {
        let _ = writeln!(s, "f {} {} {}", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    s
}
