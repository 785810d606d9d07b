//! A deformation cage: the polygons as loaded (drawn and saved unchanged) and their fan
//! triangulation (v0, vk, vk+1), on which the coordinates are computed.
//!
//! OBJ, OFF and ASCII PLY are read here polygon-preserving; other inputs (binary PLY, STL, glTF)
//! go through `cagelab_mesh::io` and keep its triangles as polygons.

use crate::CoordsError;
use cagelab_mesh::{topology, DVec3, TriMesh};

/// A cage. Invariants (checked by [`Cage::new`]): every polygon has ≥ 3 valid, finite vertices.
///
/// * `positions`: #C×3 cage vertex positions (the handles).
/// * `polygons`: the faces as loaded (for drawing and saving).
/// * `triangles`: #F×3 fan triangulation of `polygons`, in polygon order (for computing).
/// * `triangle_polygon`: #F, the polygon each triangle comes from.
#[derive(Clone, Debug, PartialEq)]
pub struct Cage {
    pub positions: Vec<DVec3>,
    pub polygons: Vec<Vec<u32>>,
    pub triangles: Vec<[u32; 3]>,
    pub triangle_polygon: Vec<u32>,
}

impl Cage {
    /// Build a cage from positions (#C×3) and polygons (each ≥ 3 indices). Errors on bad indices,
    /// non-finite coordinates, or an empty cage.
    pub fn new(positions: Vec<DVec3>, polygons: Vec<Vec<u32>>) -> Result<Cage, CoordsError> {
        if positions.is_empty() {
            return Err(CoordsError::CageFile("the cage has no vertices".into()));
        }
        if polygons.is_empty() {
            return Err(CoordsError::CageFile("the cage has no faces".into()));
        }
        if let Some(i) = positions.iter().position(|p| !p.is_finite()) {
            return Err(CoordsError::CageFile(format!("vertex {} has a coordinate that is not a finite number", i + 1)));
        }
        let n = positions.len();
        let mut triangles = Vec::new();
        let mut triangle_polygon = Vec::new();
        for (f, poly) in polygons.iter().enumerate() {
            if poly.len() < 3 {
                return Err(CoordsError::CageFile(format!("face {} has only {} vertices", f + 1, poly.len())));
            }
            if let Some(&i) = poly.iter().find(|&&i| i as usize >= n) {
                return Err(CoordsError::CageFile(format!(
                    "face {} refers to vertex {} but the cage has only {n} vertices",
                    f + 1,
                    i as u64 + 1
                )));
            }
            for k in 1..poly.len() - 1 {
                triangles.push([poly[0], poly[k], poly[k + 1]]);
                triangle_polygon.push(f as u32);
            }
        }
        Ok(Cage { positions, polygons, triangles, triangle_polygon })
    }

    /// A cage from flat arrays, as the browser holds it: `positions` #C×3, polygon `sizes` #P and
    /// `indices` (#Σsizes, polygon after polygon). Errors (clear messages) on bad counts.
    pub fn from_flat(positions: &[f64], sizes: &[u32], indices: &[u32]) -> Result<Cage, CoordsError> {
        if !positions.len().is_multiple_of(3) {
            return Err(CoordsError::Invalid("cage positions must come in triples".into()));
        }
        let total: u64 = sizes.iter().map(|&s| s as u64).sum();
        if total != indices.len() as u64 {
            return Err(CoordsError::CountMismatch { what: "cage polygon indices".into(), expected: total as usize, found: indices.len() });
        }
        let pos: Vec<DVec3> = positions.chunks_exact(3).map(|c| DVec3::new(c[0], c[1], c[2])).collect();
        let mut polys = Vec::with_capacity(sizes.len());
        let mut k = 0;
        for &s in sizes {
            polys.push(indices[k..k + s as usize].to_vec());
            k += s as usize;
        }
        Cage::new(pos, polys)
    }

    /// The flat arrays of [`Cage::from_flat`]: positions #C×3, polygon sizes #P, indices.
    pub fn to_flat(&self) -> (Vec<f64>, Vec<u32>, Vec<u32>) {
        let pos = self.positions.iter().flat_map(|p| p.to_array()).collect();
        let sizes = self.polygons.iter().map(|p| p.len() as u32).collect();
        let idx = self.polygons.iter().flatten().copied().collect();
        (pos, sizes, idx)
    }

    /// A cage whose polygons are the triangles of `mesh`.
    pub fn from_trimesh(mesh: &TriMesh) -> Result<Cage, CoordsError> {
        Cage::new(mesh.positions.clone(), mesh.triangles.iter().map(|t| t.to_vec()).collect())
    }

    /// Read a cage from file bytes; `name` is the file name (its extension picks the format,
    /// otherwise the content is sniffed). OBJ/OFF/ASCII PLY keep their polygons.
    pub fn read_bytes(bytes: &[u8], name: &str) -> Result<Cage, CoordsError> {
        use cagelab_mesh::io::{sniff, Format};
        let format = Format::from_name(name).or_else(|| sniff(bytes));
        let is_ascii_ply = bytes.starts_with(b"ply") && {
            let head = String::from_utf8_lossy(&bytes[..bytes.len().min(512)]);
            head.lines().any(|l| l.trim() == "format ascii 1.0")
        };
        match format {
            Some(Format::Obj) if !bytes.starts_with(b"ply") => read_obj(&text(bytes)?),
            Some(Format::Off) => read_off(&text(bytes)?),
            _ if is_ascii_ply => read_ply_ascii(&text(bytes)?),
            _ => Cage::from_trimesh(&cagelab_mesh::io::read_bytes(bytes, name)?),
        }
    }

    /// Read a cage file from disk (native only).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn read_path(path: impl AsRef<std::path::Path>) -> Result<Cage, CoordsError> {
        let path = path.as_ref();
        let bytes = std::fs::read(path).map_err(|e| CoordsError::CageFile(format!("{}: {e}", path.display())))?;
        Cage::read_bytes(&bytes, &path.to_string_lossy())
    }

    pub fn num_vertices(&self) -> usize {
        self.positions.len()
    }
    /// Number of triangles (the ψ columns of Green coordinates).
    pub fn num_triangles(&self) -> usize {
        self.triangles.len()
    }

    /// The triangulated cage as a mesh (for queries, topology, drawing).
    pub fn trimesh(&self) -> TriMesh {
        TriMesh::new(self.positions.clone(), self.triangles.clone())
    }

    /// Same connectivity with other vertex positions (a posed cage). Errors if the count differs.
    pub fn with_positions(&self, positions: Vec<DVec3>) -> Result<Cage, CoordsError> {
        if positions.len() != self.positions.len() {
            return Err(CoordsError::CountMismatch {
                what: "cage vertices (the deformed cage must have the rest cage's vertices, in the same order)".into(),
                expected: self.positions.len(),
                found: positions.len(),
            });
        }
        if let Some(i) = positions.iter().position(|p| !p.is_finite()) {
            return Err(CoordsError::Invalid(format!("Cage vertex {} is not a finite number", i + 1)));
        }
        Ok(Cage { positions, ..self.clone() })
    }

    /// Length of the bounding-box diagonal (the scale for tolerances and handle sizes).
    pub fn bbox_diagonal(&self) -> f64 {
        self.trimesh().bbox_diagonal()
    }

    /// Signed volume of the triangulated cage (positive when faces point outward).
    pub fn signed_volume(&self) -> f64 {
        self.trimesh().signed_volume()
    }

    /// Checks what MVC and Green coordinates need: closed, manifold, consistently oriented,
    /// no degenerate triangle. The message says what is wrong.
    pub fn check_closed(&self) -> Result<(), CoordsError> {
        let t = topology::analyze(&self.trimesh());
        if t.boundary_edges > 0 {
            return Err(CoordsError::CageTopology(format!(
                "it is open ({} boundary edges); MVC and Green coordinates need a closed cage",
                t.boundary_edges
            )));
        }
        if !t.manifold {
            return Err(CoordsError::CageTopology(format!(
                "it is not manifold ({} edges with more than two faces, {} pinched vertices)",
                t.nonmanifold_edges, t.nonmanifold_vertices
            )));
        }
        if !t.oriented {
            return Err(CoordsError::CageTopology(format!(
                "its faces are not consistently oriented ({} edges disagree)",
                t.misoriented_edges
            )));
        }
        if t.degenerate_faces > 0 {
            return Err(CoordsError::CageTopology(format!(
                "it has {} degenerate (zero-area) triangles",
                t.degenerate_faces
            )));
        }
        Ok(())
    }

    /// Triangles oriented outward (flipped when the cage's signed volume is negative), which is
    /// the orientation the coordinates are defined for. Same order as `triangles`.
    pub fn outward_triangles(&self) -> Vec<[u32; 3]> {
        if self.signed_volume() < 0.0 {
            self.triangles.iter().map(|&[a, b, c]| [a, c, b]).collect()
        } else {
            self.triangles.clone()
        }
    }

    /// ASCII PLY with the original polygons (shortest round-trip doubles).
    pub fn to_ply(&self) -> String {
        use std::fmt::Write;
        let mut s = format!(
            "ply\nformat ascii 1.0\ncomment CageLab Web cage\nelement vertex {}\nproperty double x\nproperty double y\nproperty double z\nelement face {}\nproperty list uchar int vertex_indices\nend_header\n",
            self.num_vertices(),
            self.polygons.len()
        );
        for p in &self.positions {
            let _ = writeln!(s, "{:?} {:?} {:?}", p.x, p.y, p.z);
        }
        for poly in &self.polygons {
            let _ = write!(s, "{}", poly.len());
            for i in poly {
                let _ = write!(s, " {i}");
            }
            s.push('\n');
        }
        s
    }

    /// OBJ text with the original polygons (1-based, shortest round-trip floats).
    pub fn to_obj(&self) -> String {
        use std::fmt::Write;
        let mut s = String::new();
        for p in &self.positions {
            let _ = writeln!(s, "v {:?} {:?} {:?}", p.x, p.y, p.z);
        }
        for poly in &self.polygons {
            s.push('f');
            for &i in poly {
                let _ = write!(s, " {}", i + 1);
            }
            s.push('\n');
        }
        s
    }

    /// OFF text with the original polygons.
    pub fn to_off(&self) -> String {
        use std::fmt::Write;
        let mut s = format!("OFF\n{} {} 0\n", self.positions.len(), self.polygons.len());
        for p in &self.positions {
            let _ = writeln!(s, "{:?} {:?} {:?}", p.x, p.y, p.z);
        }
        for poly in &self.polygons {
            let _ = write!(s, "{}", poly.len());
            for &i in poly {
                let _ = write!(s, " {i}");
            }
            s.push('\n');
        }
        s
    }
}

fn text(bytes: &[u8]) -> Result<String, CoordsError> {
    String::from_utf8(bytes.to_vec())
        .map(|s| s.trim_start_matches('\u{feff}').to_string())
        .map_err(|_| CoordsError::CageFile("the file is not UTF-8 text".into()))
}

fn num(tok: Option<&str>, line: usize, what: &str) -> Result<f64, CoordsError> {
    let t = tok.ok_or_else(|| CoordsError::CageFile(format!("line {line}: missing {what}")))?;
    t.parse::<f64>().map_err(|_| CoordsError::CageFile(format!("line {line}: `{t}` is not a number ({what})")))
}

/// Polygon-preserving OBJ reader: `v` and `f` lines (with `i/t/n` corners and negative indices).
pub fn read_obj(src: &str) -> Result<Cage, CoordsError> {
    let mut pos = Vec::new();
    let mut polys = Vec::new();
    for (ln, line) in src.lines().enumerate() {
        let ln = ln + 1;
        let line = line.split('#').next().unwrap_or("");
        let mut it = line.split_whitespace();
        match it.next() {
            Some("v") => {
                let x = num(it.next(), ln, "x")?;
                let y = num(it.next(), ln, "y")?;
                let z = num(it.next(), ln, "z")?;
                pos.push(DVec3::new(x, y, z));
            }
            Some("f") => {
                let mut poly = Vec::new();
                for tok in it {
                    let first = tok.split('/').next().unwrap_or("");
                    let i: i64 = first.parse().map_err(|_| {
                        CoordsError::CageFile(format!("line {ln}: `{tok}` is not a vertex index"))
                    })?;
                    let idx = if i > 0 { i - 1 } else { pos.len() as i64 + i };
                    if i == 0 || idx < 0 || idx >= pos.len() as i64 {
                        return Err(CoordsError::CageFile(format!(
                            "line {ln}: face refers to vertex {i}, which does not exist (yet)"
                        )));
                    }
                    poly.push(idx as u32);
                }
                polys.push(poly);
            }
            _ => {}
        }
    }
    Cage::new(pos, polys)
}

/// Tokens of a text format without `#` comments, with their line numbers.
fn tokens(src: &str) -> Vec<(usize, &str)> {
    src.lines()
        .enumerate()
        .flat_map(|(i, l)| l.split('#').next().unwrap_or("").split_whitespace().map(move |t| (i + 1, t)))
        .collect()
}

/// Polygon-preserving OFF reader (OFF / COFF / NOFF headers; extra per-vertex and per-face values ignored).
pub fn read_off(src: &str) -> Result<Cage, CoordsError> {
    let toks = tokens(src);
    match toks.first() {
        Some((_, h)) if h.ends_with("OFF") => {}
        _ => return Err(CoordsError::CageFile("the OFF header is missing".into())),
    }
    let mut k = 1;
    let count = |k: &mut usize, what: &str| -> Result<usize, CoordsError> {
        let (l, t) = *toks.get(*k).ok_or_else(|| CoordsError::CageFile(format!("the file ends before the {what}")))?;
        *k += 1;
        t.parse::<usize>().map_err(|_| CoordsError::CageFile(format!("line {l}: `{t}` is not a count ({what})")))
    };
    // Skip the rest of the line of token k-1.
    let skip_line = |k: &mut usize| {
        while *k < toks.len() && toks[*k].0 == toks[*k - 1].0 {
            *k += 1;
        }
    };
    let nv = count(&mut k, "vertex count")?;
    let nf = count(&mut k, "face count")?;
    let _ne = count(&mut k, "edge count")?;
    // Counts come from the file: reserve no more than its tokens can hold (3 per vertex, 1 per face).
    let mut pos = Vec::with_capacity(nv.min(toks.len() / 3));
    for i in 0..nv {
        let mut c = [0.0; 3];
        for (a, v) in c.iter_mut().enumerate() {
            let (l, t) = *toks.get(k).ok_or_else(|| CoordsError::CageFile(format!("the file ends inside vertex {}", i + 1)))?;
            *v = num(Some(t), l, ["x", "y", "z"][a])?;
            k += 1;
        }
        pos.push(DVec3::from_array(c));
        skip_line(&mut k);
    }
    let mut polys = Vec::with_capacity(nf.min(toks.len().saturating_sub(k)));
    for f in 0..nf {
        let n = count(&mut k, &format!("size of face {}", f + 1))?;
        let mut poly = Vec::with_capacity(n.min(64));
        for _ in 0..n {
            let i = count(&mut k, &format!("vertex index of face {}", f + 1))?;
            poly.push(i.min(u32::MAX as usize) as u32);
        }
        skip_line(&mut k);
        polys.push(poly);
    }
    Cage::new(pos, polys)
}

/// A PLY header element: name, count, properties (name, is_list).
type PlyElement = (String, usize, Vec<(String, bool)>);

/// Polygon-preserving ASCII PLY reader: `vertex` (x, y, z properties) and `face`
/// (`vertex_indices` / `vertex_index` list) elements; other elements are skipped.
pub fn read_ply_ascii(src: &str) -> Result<Cage, CoordsError> {
    let err = |m: String| CoordsError::CageFile(m);
    let mut lines = src.lines().enumerate();
    let mut elems: Vec<PlyElement> = Vec::new();
    for (_, line) in lines.by_ref() {
        let t: Vec<&str> = line.split_whitespace().collect();
        match t.first().copied() {
            Some("end_header") => break,
            Some("element") if t.len() >= 3 => {
                let n = t[2].parse().map_err(|_| err(format!("bad element count `{}`", t[2])))?;
                elems.push((t[1].to_string(), n, Vec::new()));
            }
            Some("property") if t.len() >= 3 => {
                let e = elems.last_mut().ok_or_else(|| err("property before any element".into()))?;
                let is_list = t[1] == "list";
                e.2.push((t[t.len() - 1].to_string(), is_list));
            }
            _ => {}
        }
    }
    let mut pos = Vec::new();
    let mut polys = Vec::new();
    for (name, count, props) in &elems {
        for _ in 0..*count {
            let (ln, line) = lines.next().ok_or_else(|| err(format!("the file ends inside the `{name}` element")))?;
            let ln = ln + 1;
            let mut it = line.split_whitespace();
            let mut xyz = [0.0; 3];
            let mut poly = Vec::new();
            for (pname, is_list) in props {
                if *is_list {
                    let n: usize = it
                        .next()
                        .and_then(|t| t.parse().ok())
                        .ok_or_else(|| err(format!("line {ln}: bad list size")))?;
                    for _ in 0..n {
                        let v: f64 = num(it.next(), ln, pname)?;
                        if name == "face" && (pname == "vertex_indices" || pname == "vertex_index") {
                            if v < 0.0 || v.fract() != 0.0 {
                                return Err(err(format!("line {ln}: `{v}` is not a vertex index")));
                            }
                            poly.push(v.min(u32::MAX as f64) as u32);
                        }
                    }
                } else {
                    let v = num(it.next(), ln, pname)?;
                    if name == "vertex" {
                        match pname.as_str() {
                            "x" => xyz[0] = v,
                            "y" => xyz[1] = v,
                            "z" => xyz[2] = v,
                            _ => {}
                        }
                    }
                }
            }
            if name == "vertex" {
                pos.push(DVec3::from_array(xyz));
            } else if name == "face" {
                polys.push(poly);
            }
        }
    }
    Cage::new(pos, polys)
}
