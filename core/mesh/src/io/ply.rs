//! Stanford PLY: `ascii`, `binary_little_endian` and `binary_big_endian`.
//!
//! Reads `vertex` x/y/z (any scalar type) and the `face` list `vertex_indices` (or `vertex_index`,
//! any count / index types). Every other property and element is skipped — in binary by its size,
//! lists by their count. Hand-written: the format is small and no maintained crate fits.

use super::{clip, Tokens};
use crate::{DVec3, MeshError, TriMesh};

const FMT: &str = "PLY";

/// Data encoding after `end_header`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Encoding {
    Ascii,
    BinaryLittleEndian,
    BinaryBigEndian,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(s: &str) -> Option<Scalar> {
        Some(match s {
            "char" | "int8" => Scalar::I8,
            "uchar" | "uint8" => Scalar::U8,
            "short" | "int16" => Scalar::I16,
            "ushort" | "uint16" => Scalar::U16,
            "int" | "int32" => Scalar::I32,
            "uint" | "uint32" => Scalar::U32,
            "float" | "float32" => Scalar::F32,
            "double" | "float64" => Scalar::F64,
            _ => return None,
        })
    }
    fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }
    fn is_int(self) -> bool {
        !matches!(self, Scalar::F32 | Scalar::F64)
    }
}

#[derive(Debug)]
enum Property {
    Scalar(Scalar, String),
    List(Scalar, Scalar, String),
}

#[derive(Debug)]
struct Element {
    name: String,
    count: u64,
    props: Vec<Property>,
}

struct Header {
    encoding: Encoding,
    elements: Vec<Element>,
    /// Byte offset of the data (just after the `end_header` line).
    data_start: usize,
    /// Number of header lines (ASCII data line numbers continue from here).
    lines: usize,
}

fn err(msg: impl Into<String>) -> MeshError {
    MeshError::parse(FMT, msg)
}

fn parse_header(bytes: &[u8]) -> Result<Header, MeshError> {
    if !bytes.starts_with(b"ply") {
        return Err(err("the first line must be 'ply'"));
    }
    let mut pos = 0;
    let mut ln = 0;
    let mut encoding = None;
    let mut elements: Vec<Element> = Vec::new();
    loop {
        let Some(nl) = bytes[pos..].iter().position(|&b| b == b'\n') else {
            return Err(err("the header has no 'end_header' line (truncated or not a PLY file)"));
        };
        ln += 1;
        let raw = &bytes[pos..pos + nl];
        pos += nl + 1;
        let line = std::str::from_utf8(raw).map_err(|_| err(format!("header line {ln} is not text")))?.trim();
        let mut w = line.split_ascii_whitespace();
        let key = w.next().unwrap_or("");
        if ln == 1 {
            if key != "ply" {
                return Err(err("the first line must be 'ply'"));
            }
            continue;
        }
        match key {
            "" | "comment" | "obj_info" => {}
            "format" => {
                encoding = Some(match w.next() {
                    Some("ascii") => Encoding::Ascii,
                    Some("binary_little_endian") => Encoding::BinaryLittleEndian,
                    Some("binary_big_endian") => Encoding::BinaryBigEndian,
                    other => {
                        return Err(err(format!(
                            "line {ln}: unknown format '{}'; expected ascii, binary_little_endian or binary_big_endian",
                            clip(other.unwrap_or(""))
                        )))
                    }
                });
                if w.next() != Some("1.0") {
                    return Err(err(format!("line {ln}: only PLY version 1.0 is supported")));
                }
            }
            "element" => {
                let name = w.next().ok_or_else(|| err(format!("line {ln}: 'element' needs a name and a count")))?;
                let count = w
                    .next()
                    .and_then(|c| c.parse::<u64>().ok())
                    .ok_or_else(|| err(format!("line {ln}: element '{}' needs a count (integer)", clip(name))))?;
                elements.push(Element { name: name.to_string(), count, props: Vec::new() });
            }
            "property" => {
                let el =
                    elements.last_mut().ok_or_else(|| err(format!("line {ln}: 'property' before any 'element'")))?;
                let ty = w.next().unwrap_or("");
                let bad_type = |t: &str| err(format!("line {ln}: unknown property type '{}'", clip(t)));
                let prop = if ty == "list" {
                    let ct = w.next().unwrap_or("");
                    let it = w.next().unwrap_or("");
                    let c = Scalar::parse(ct).ok_or_else(|| bad_type(ct))?;
                    let i = Scalar::parse(it).ok_or_else(|| bad_type(it))?;
                    if !c.is_int() {
                        return Err(err(format!("line {ln}: a list count must have an integer type, not '{ct}'")));
                    }
                    Property::List(c, i, w.next().unwrap_or("").to_string())
                } else {
                    Property::Scalar(Scalar::parse(ty).ok_or_else(|| bad_type(ty))?, w.next().unwrap_or("").to_string())
                };
                el.props.push(prop);
            }
            "end_header" => break,
            other => return Err(err(format!("line {ln}: unexpected header keyword '{}'", clip(other)))),
        }
    }
    let encoding = encoding.ok_or_else(|| err("the header has no 'format' line"))?;
    Ok(Header { encoding, elements, data_start: pos, lines: ln })
}

/// Where the reader takes values from: ASCII tokens or binary with an endianness.
enum Source<'a> {
    Text(Tokens<'a>),
    Bin { data: &'a [u8], pos: usize, big: bool },
}

impl Source<'_> {
    /// Next value converted to f64 (all PLY scalar types fit exactly). `Ok(None)` = end of data.
    fn value(&mut self, ty: Scalar) -> Result<Option<f64>, MeshError> {
        match self {
            Source::Text(t) => {
                let Some(tok) = t.next() else { return Ok(None) };
                let v = if ty.is_int() { tok.parse::<i64>().map(|i| i as f64).ok() } else { tok.parse::<f64>().ok() };
                v.map(Some).ok_or_else(|| {
                    let kind = if ty.is_int() { "an integer" } else { "a number" };
                    err(format!("line {}: expected {kind}, found '{}'", t.line, clip(tok)))
                })
            }
            Source::Bin { data, pos, big } => {
                let n = ty.size();
                let Some(b) = data.get(*pos..*pos + n) else { return Ok(None) };
                *pos += n;
                let mut a = [0u8; 8];
                a[..n].copy_from_slice(b);
                if *big {
                    a[..n].reverse();
                }
                Ok(Some(match ty {
                    Scalar::I8 => a[0] as i8 as f64,
                    Scalar::U8 => a[0] as f64,
                    Scalar::I16 => i16::from_le_bytes([a[0], a[1]]) as f64,
                    Scalar::U16 => u16::from_le_bytes([a[0], a[1]]) as f64,
                    Scalar::I32 => i32::from_le_bytes([a[0], a[1], a[2], a[3]]) as f64,
                    Scalar::U32 => u32::from_le_bytes([a[0], a[1], a[2], a[3]]) as f64,
                    Scalar::F32 => f32::from_le_bytes([a[0], a[1], a[2], a[3]]) as f64,
                    Scalar::F64 => f64::from_le_bytes(a),
                }))
            }
        }
    }

    /// Skip `n` values of type `ty` (binary: by size, without decoding).
    fn skip(&mut self, ty: Scalar, n: usize) -> Result<bool, MeshError> {
        if let Source::Bin { data, pos, .. } = self {
            let end = pos.saturating_add(n.saturating_mul(ty.size()));
            if end > data.len() {
                return Ok(false);
            }
            *pos = end;
            return Ok(true);
        }
        for _ in 0..n {
            if self.value(ty)?.is_none() {
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// Smallest number of bytes one item of `el` takes, to bound what a count can claim.
    fn min_item_bytes(&self, el: &Element) -> usize {
        let per: usize = el
            .props
            .iter()
            .map(|p| match (self, p) {
                (Source::Text(_), _) => 2,
                (_, Property::Scalar(t, _)) => t.size(),
                (_, Property::List(c, _, _)) => c.size(),
            })
            .sum();
        per.max(1)
    }
}

/// Read PLY bytes into V: #V×3 positions, F: #F×3 triangles (polygons fan-triangulated).
pub fn read(bytes: &[u8]) -> Result<TriMesh, MeshError> {
    let h = parse_header(bytes)?;
    let data = &bytes[h.data_start..];
    let text = match h.encoding {
        Encoding::Ascii => super::text(data, FMT)?,
        _ => Default::default(),
    };
    let mut src = match h.encoding {
        Encoding::Ascii => Source::Text(Tokens::new(&text, h.lines + 1)),
        Encoding::BinaryLittleEndian => Source::Bin { data, pos: 0, big: false },
        Encoding::BinaryBigEndian => Source::Bin { data, pos: 0, big: true },
    };
    let mut mesh = TriMesh::default();
    let mut have_vertices = false;
    let mut poly: Vec<u32> = Vec::with_capacity(8);
    for el in &h.elements {
        let truncated = |i: u64| {
            err(format!(
                "the file is truncated: the data ends in {} {} of the {} the header announces",
                el.name,
                i + 1,
                el.count
            ))
        };
        let cap = (el.count as usize).min(data.len() / src.min_item_bytes(el));
        let is_vertex = el.name == "vertex" && !have_vertices;
        let is_face = el.name == "face" && mesh.triangles.is_empty();
        // Which property feeds x, y, z (vertex) or the index list (face).
        let mut xyz = [usize::MAX; 3];
        let mut list = usize::MAX;
        for (k, p) in el.props.iter().enumerate() {
            match p {
                Property::Scalar(_, n) if is_vertex && n == "x" => xyz[0] = k,
                Property::Scalar(_, n) if is_vertex && n == "y" => xyz[1] = k,
                Property::Scalar(_, n) if is_vertex && n == "z" => xyz[2] = k,
                Property::List(_, _, n) if is_face && (n == "vertex_indices" || n == "vertex_index") => list = k,
                _ => {}
            }
        }
        if is_vertex {
            if xyz.contains(&usize::MAX) {
                return Err(err("the vertex element lacks an x, y or z property"));
            }
            if el.count > u32::MAX as u64 {
                return Err(err(format!("{} vertices is more than we can index", el.count)));
            }
            mesh.positions.reserve(cap);
            have_vertices = true;
        }
        if is_face {
            if list == usize::MAX {
                return Err(err("the face element has no 'vertex_indices' list property"));
            }
            mesh.triangles.reserve(cap);
        }
        // Items without properties hold no data: a huge count of them would only spin the loop.
        if el.props.is_empty() {
            continue;
        }
        for i in 0..el.count {
            let mut p = [0.0f64; 3];
            for (k, prop) in el.props.iter().enumerate() {
                match prop {
                    Property::Scalar(t, _) => {
                        if is_vertex && xyz.contains(&k) {
                            let v = src.value(*t)?.ok_or_else(|| truncated(i))?;
                            p[xyz.iter().position(|&j| j == k).unwrap_or(0)] = v;
                        } else if !src.skip(*t, 1)? {
                            return Err(truncated(i));
                        }
                    }
                    Property::List(ct, it, _) => {
                        let n = src.value(*ct)?.ok_or_else(|| truncated(i))?;
                        if n < 0.0 {
                            return Err(err(format!("{} {}: negative list length {n}", el.name, i + 1)));
                        }
                        let n = n as usize;
                        if k != list {
                            if !src.skip(*it, n)? {
                                return Err(truncated(i));
                            }
                            continue;
                        }
                        if n < 3 {
                            return Err(err(format!("face {}: has {n} vertices; at least 3 are needed", i + 1)));
                        }
                        poly.clear();
                        for _ in 0..n {
                            let v = src.value(*it)?.ok_or_else(|| truncated(i))?;
                            if v < 0.0 || v.fract() != 0.0 || v >= u32::MAX as f64 {
                                return Err(err(format!("face {}: '{v}' is not a valid vertex index", i + 1)));
                            }
                            poly.push(v as u32);
                        }
                        for j in 1..n - 1 {
                            mesh.triangles.push([poly[0], poly[j], poly[j + 1]]);
                        }
                    }
                }
            }
            if is_vertex {
                mesh.positions.push(DVec3::from_array(p));
            }
        }
    }
    if !have_vertices {
        return Err(MeshError::Empty("the PLY file has no 'vertex' element".into()));
    }
    Ok(mesh)
}

/// Write V: #V×3 positions (as `double`, so every encoding round-trips exactly) and F: #F×3
/// triangles (`list uchar int vertex_indices`) as PLY in the given encoding.
pub fn write(mesh: &TriMesh, encoding: Encoding) -> Vec<u8> {
    use std::fmt::Write;
    let fmt = match encoding {
        Encoding::Ascii => "ascii",
        Encoding::BinaryLittleEndian => "binary_little_endian",
        Encoding::BinaryBigEndian => "binary_big_endian",
    };
    let mut s = String::new();
    let _ = write!(
        s,
        "ply\nformat {fmt} 1.0\ncomment written by CageLab\nelement vertex {}\nproperty double x\nproperty double y\nproperty double z\nelement face {}\nproperty list uchar int vertex_indices\nend_header\n",
        mesh.num_vertices(),
        mesh.num_faces()
    );
    if encoding == Encoding::Ascii {
        for p in &mesh.positions {
            let _ = writeln!(s, "{:?} {:?} {:?}", p.x, p.y, p.z);
        }
        for t in &mesh.triangles {
            let _ = writeln!(s, "3 {} {} {}", t[0], t[1], t[2]);
        }
        return s.into_bytes();
    }
    let big = encoding == Encoding::BinaryBigEndian;
    let mut out = s.into_bytes();
    out.reserve(mesh.num_vertices() * 24 + mesh.num_faces() * 13);
    for p in &mesh.positions {
        for c in p.to_array() {
            out.extend_from_slice(&if big { c.to_be_bytes() } else { c.to_le_bytes() });
        }
    }
    for t in &mesh.triangles {
        out.push(3);
        for &i in t {
            let i = i as i32;
            out.extend_from_slice(&if big { i.to_be_bytes() } else { i.to_le_bytes() });
        }
    }
    out
}
