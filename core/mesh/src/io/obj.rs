//! Wavefront OBJ through `tobj`: positions and faces only; polygons are fan-triangulated.

use crate::{DVec3, MeshError, TriMesh};

/// Read OBJ text. All objects / groups are merged into one mesh.
pub fn read(bytes: &[u8]) -> Result<TriMesh, MeshError> {
    let opts = tobj::LoadOptions { triangulate: true, single_index: false, ignore_lines: true, ignore_points: true };
    let mut reader = std::io::BufReader::new(bytes);
    let (models, _) = tobj::load_obj_buf(&mut reader, &opts, |_| Err(tobj::LoadError::OpenFileFailed))
        .map_err(|e| MeshError::parse("OBJ", obj_error(e)))?;
    let mut mesh = TriMesh::default();
    for m in models {
        let base = mesh.positions.len() as u32;
        let p = &m.mesh.positions;
        mesh.positions.extend(p.chunks_exact(3).map(|c| DVec3::new(c[0], c[1], c[2])));
        mesh.triangles.extend(m.mesh.indices.chunks_exact(3).map(|t| [t[0] + base, t[1] + base, t[2] + base]));
    }
    Ok(mesh)
}

fn obj_error(e: tobj::LoadError) -> String {
    use tobj::LoadError::*;
    match e {
        PositionParseError => "a vertex line (v) has a coordinate that is not a number".into(),
        FaceParseError => "a face line (f) is malformed".into(),
        FaceVertexOutOfBounds => "a face refers to a vertex that does not exist".into(),
        FaceTexCoordOutOfBounds | FaceNormalOutOfBounds => "a face refers to a missing uv or normal".into(),
        ReadError => "the text could not be read (not UTF-8 text?)".into(),
        other => format!("{other}"),
    }
}

/// Write positions and faces as OBJ text (1-based indices, shortest round-trip floats).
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
