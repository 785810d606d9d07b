//! Object File Format (OFF, also COFF / NOFF / STOFF headers): ASCII only.
//!
//! Layout: header word, then `#V #F #E`, then #V vertex lines `x y z [extra]`, then #F face lines
//! `n i1 .. in [colour]` with 0-based indices. Comments (`#`) and blank lines are skipped; values
//! after the coordinates / indices on a line (normals, colours, uvs) are ignored.

use super::{lines, number};
use crate::{DVec3, MeshError, TriMesh};

const FMT: &str = "OFF";

/// Is `w` an OFF header word we read (`OFF` with optional `ST`, `C`, `N` prefixes)?
pub fn is_header_word(w: &str) -> bool {
    let Some(pre) = w.strip_suffix("OFF") else { return false };
    let pre = pre.strip_prefix("ST").unwrap_or(pre);
    let pre = pre.strip_prefix('C').unwrap_or(pre);
    let pre = pre.strip_prefix('N').unwrap_or(pre);
    let pre = pre.strip_prefix('4').unwrap_or(pre);
    pre.is_empty() || pre == "n"
}

/// Read OFF text into V: #V×3 positions, F: #F×3 triangles (polygons fan-triangulated).
pub fn read(bytes: &[u8]) -> Result<TriMesh, MeshError> {
    let text = super::text(bytes, FMT)?;
    let text: &str = &text;
    let mut it = lines(text, '#').filter(|(_, l)| !l.is_empty());
    let (hl, header) = it.next().ok_or_else(|| MeshError::Empty("the file has no content".into()))?;
    let mut words = header.split_ascii_whitespace();
    let word = words.next().unwrap_or("");
    if !is_header_word(word) {
        return Err(MeshError::parse(
            FMT,
            format!("line {hl}: expected the header 'OFF', found '{}'", super::clip(word)),
        ));
    }
    if word.contains('4') || word.ends_with("nOFF") {
        return Err(MeshError::parse(FMT, format!("line {hl}: '{word}' (not 3-D) OFF files are not supported")));
    }
    // Counts may follow the header word on the same line, or come on the next line.
    let mut count_toks: Vec<(usize, &str)> = words.map(|w| (hl, w)).collect();
    if count_toks.first().is_some_and(|(_, w)| w.eq_ignore_ascii_case("BINARY")) {
        return Err(MeshError::parse(FMT, "binary OFF files are not supported (save as ASCII OFF, PLY or OBJ)"));
    }
    if count_toks.is_empty() {
        let (l, line) = it.next().ok_or_else(|| truncated("before the vertex and face counts"))?;
        count_toks.extend(line.split_ascii_whitespace().map(|w| (l, w)));
    }
    if count_toks.len() < 2 {
        let l = count_toks.first().map_or(hl, |t| t.0);
        return Err(MeshError::parse(FMT, format!("line {l}: expected the counts '#vertices #faces #edges'")));
    }
    let nv: u64 = number(count_toks[0].1, FMT, count_toks[0].0, "the vertex count")?;
    let nf: u64 = number(count_toks[1].1, FMT, count_toks[1].0, "the face count")?;
    if nv > u32::MAX as u64 {
        return Err(MeshError::parse(
            FMT,
            format!("line {}: {nv} vertices is more than we can index", count_toks[0].0),
        ));
    }
    // Each vertex line needs at least 6 bytes, each face line 8: cap reservations by the file size.
    let mut mesh = TriMesh {
        positions: Vec::with_capacity((nv as usize).min(bytes.len() / 6)),
        triangles: Vec::with_capacity((nf as usize).min(bytes.len() / 8)),
    };
    for k in 0..nv {
        let (l, line) =
            it.next().ok_or_else(|| truncated(&format!("after {k} of the {nv} vertices the header announces")))?;
        let mut w = line.split_ascii_whitespace();
        let mut c = [0.0f64; 3];
        for (j, slot) in c.iter_mut().enumerate() {
            let tok = w.next().ok_or_else(|| {
                MeshError::parse(FMT, format!("line {l}: vertex {} needs 3 coordinates, found {j}", k + 1))
            })?;
            *slot = number(tok, FMT, l, "a vertex coordinate (number)")?;
        }
        mesh.positions.push(DVec3::from_array(c));
    }
    let mut poly: Vec<u32> = Vec::with_capacity(8);
    for k in 0..nf {
        let (l, line) =
            it.next().ok_or_else(|| truncated(&format!("after {k} of the {nf} faces the header announces")))?;
        let mut w = line.split_ascii_whitespace();
        let n: usize = number(w.next().unwrap_or(""), FMT, l, "the face's vertex count")?;
        if n < 3 {
            return Err(MeshError::parse(
                FMT,
                format!("line {l}: face {} has {n} vertices; at least 3 are needed", k + 1),
            ));
        }
        poly.clear();
        for j in 0..n {
            let tok = w.next().ok_or_else(|| {
                MeshError::parse(FMT, format!("line {l}: face {} announces {n} vertices but lists {j}", k + 1))
            })?;
            let i: u64 = number(tok, FMT, l, "a vertex index (0-based integer)")?;
            if i >= nv {
                return Err(MeshError::parse(
                    FMT,
                    format!("line {l}: face {} refers to vertex index {i} but there are only {nv} vertices (indices start at 0)", k + 1),
                ));
            }
            poly.push(i as u32);
        }
        // Anything after the indices (a colour) is ignored.
        for j in 1..n - 1 {
            mesh.triangles.push([poly[0], poly[j], poly[j + 1]]);
        }
    }
    Ok(mesh)
}

fn truncated(where_: &str) -> MeshError {
    MeshError::parse(FMT, format!("the file is truncated: it ends {where_}"))
}

/// Write positions and triangles as ASCII OFF (shortest round-trip floats: positions read back exactly).
pub fn write(mesh: &TriMesh) -> String {
    use std::fmt::Write;
    let mut s = String::with_capacity(mesh.num_vertices() * 40 + mesh.num_faces() * 24 + 32);
    let _ = writeln!(s, "OFF\n{} {} 0", mesh.num_vertices(), mesh.num_faces());
    for p in &mesh.positions {
        let _ = writeln!(s, "{:?} {:?} {:?}", p.x, p.y, p.z);
    }
    for t in &mesh.triangles {
        let _ = writeln!(s, "3 {} {} {}", t[0], t[1], t[2]);
    }
    s
}
