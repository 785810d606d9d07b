//! Wavefront OBJ: positions (`v`) and faces (`f`) only; polygons are fan-triangulated, every other
//! statement (vt, vn, g, o, usemtl, l, p, ...) is ignored. All objects / groups are merged.
//!
//! Hand-written (rather than `tobj`) so errors can name the line, and because the reader only
//! needs two statements.

use super::{lines, number};
use crate::{DVec3, MeshError, TriMesh};

const FMT: &str = "OBJ";

/// Read OBJ text into V: #V×3 positions, F: #F×3 triangles (1-based and negative indices resolved).
pub fn read(bytes: &[u8]) -> Result<TriMesh, MeshError> {
    let text = super::text(bytes, FMT)?;
    let mut mesh = TriMesh::default();
    // Largest positive index seen and its line: forward references are tolerated, checked at the end.
    let mut max_ref: Option<(u64, usize)> = None;
    let mut poly: Vec<u32> = Vec::with_capacity(8);
    for (ln, line) in lines(text, '#') {
        let mut w = line.split_ascii_whitespace();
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
                for tok in w {
                    let vtok = tok.split('/').next().unwrap_or("");
                    let i: i64 = number(vtok, FMT, ln, "a vertex index (integer) in the face")?;
                    let idx = if i > 0 {
                        i - 1
                    } else if i < 0 {
                        nv + i
                    } else {
                        return Err(MeshError::parse(FMT, format!("line {ln}: vertex index 0 (OBJ indices start at 1)")));
                    };
                    if idx < 0 {
                        return Err(MeshError::parse(
                            FMT,
                            format!("line {ln}: relative index {i} points before the first vertex ({nv} defined so far)"),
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
    }
    if let Some((m, ln)) = max_ref {
        if m >= mesh.positions.len() as u64 {
            return Err(MeshError::parse(
                FMT,
                format!("line {ln}: a face refers to vertex {} but the file has only {} vertices", m + 1, mesh.positions.len()),
            ));
        }
    }
    Ok(mesh)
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
