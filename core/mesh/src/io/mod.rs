//! Mesh file formats: read any supported format from bytes, choosing by content (sniffing) and,
//! when the content does not say, by the file name's extension.
//!
//! Every reader returns a [`TriMesh`] (polygons fan-triangulated) or a [`MeshError`] saying what is
//! wrong and where (line, element). [`read_bytes`] also validates the result (finite coordinates,
//! indices in range, at least one face). Writers sit beside the readers (`obj::write`, `off::write`,
//! `ply::write`, `stl::write_binary`, `gltf::write_glb`); they exist for round trips and exports.

pub mod gltf;
pub mod obj;
pub mod off;
pub mod ply;
pub mod stl;

use std::borrow::Cow;
use std::collections::HashMap;

use crate::{DVec3, MeshError, TriMesh};

/// Largest file we try to read (bytes). Larger files get [`MeshError::TooLarge`] before parsing.
pub const MAX_FILE_BYTES: u64 = 256 * 1024 * 1024;

/// The formats we read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Obj,
    Off,
    Ply,
    Stl,
    Gltf,
    Glb,
}

impl Format {
    /// Format named by a file name's extension (case-insensitive), if any.
    pub fn from_name(name: &str) -> Option<Format> {
        let (_, ext) = name.rsplit_once('.')?;
        Some(match ext.to_ascii_lowercase().as_str() {
            "obj" => Format::Obj,
            "off" => Format::Off,
            "ply" => Format::Ply,
            "stl" => Format::Stl,
            "gltf" => Format::Gltf,
            "glb" => Format::Glb,
            _ => return None,
        })
    }

    pub fn name(self) -> &'static str {
        match self {
            Format::Obj => "OBJ",
            Format::Off => "OFF",
            Format::Ply => "PLY",
            Format::Stl => "STL",
            Format::Gltf => "glTF",
            Format::Glb => "GLB",
        }
    }
}

/// Guess the format from the content (looks at the first 4 KiB and, for binary STL, the length).
pub fn sniff(bytes: &[u8]) -> Option<Format> {
    let head = &bytes[..bytes.len().min(4096)];
    if head.starts_with(b"glTF") {
        return Some(Format::Glb);
    }
    if head.starts_with(b"ply") && matches!(head.get(3), Some(b'\n' | b'\r')) {
        return Some(Format::Ply);
    }
    // Binary STL: 80-byte header (which may itself start with "solid"), u32 count, 50 bytes per triangle.
    if stl::is_binary_size(bytes) {
        return Some(Format::Stl);
    }
    let text = String::from_utf8_lossy(head);
    let text = text.trim_start_matches('\u{feff}');
    // First meaningful line (OFF and OBJ allow '#' comments before the header).
    let first = text.lines().map(str::trim).find(|l| !l.is_empty() && !l.starts_with('#')).unwrap_or("");
    let first_word = first.split_ascii_whitespace().next().unwrap_or("");
    if off::is_header_word(first_word) {
        return Some(Format::Off);
    }
    if first_word == "solid" {
        return Some(Format::Stl);
    }
    if text.trim_start().starts_with('{') {
        return Some(Format::Gltf);
    }
    // OBJ: a vertex or face line among the first lines.
    let looks_obj = text.lines().take(400).any(|l| {
        let mut w = l.split_ascii_whitespace();
        matches!(w.next(), Some("v" | "f")) && w.next().is_some()
    });
    if looks_obj {
        return Some(Format::Obj);
    }
    None
}

/// Check a file length against [`MAX_FILE_BYTES`] (separate so callers can check before reading).
pub fn check_size(len: u64) -> Result<(), MeshError> {
    if len > MAX_FILE_BYTES {
        return Err(MeshError::TooLarge { bytes: len, limit: MAX_FILE_BYTES });
    }
    Ok(())
}

/// Read a mesh from `bytes`; `name` is the file name. The content decides the format when it is
/// recognisable (so a wrong extension does not matter); otherwise the extension does.
/// The result is validated ([`TriMesh::validate`]).
pub fn read_bytes(bytes: &[u8], name: &str) -> Result<TriMesh, MeshError> {
    check_size(bytes.len() as u64)?;
    if bytes.iter().all(|b| b.is_ascii_whitespace()) {
        return Err(MeshError::Empty("the file has no content".into()));
    }
    let format = format_of(bytes, name).ok_or(MeshError::UnknownFormat)?;
    let mesh = read_format(bytes, format)?;
    mesh.validate()?;
    Ok(mesh)
}

/// The format [`read_bytes`] uses: the sniffed one, else the one the extension names.
pub fn format_of(bytes: &[u8], name: &str) -> Option<Format> {
    sniff(bytes).or_else(|| Format::from_name(name))
}

/// Read `bytes` as the given format (no sniffing). The result is not yet validated.
pub fn read_format(bytes: &[u8], format: Format) -> Result<TriMesh, MeshError> {
    match format {
        Format::Obj => obj::read(bytes),
        Format::Off => off::read(bytes),
        Format::Ply => ply::read(bytes),
        Format::Stl => stl::read(bytes),
        Format::Gltf | Format::Glb => gltf::read(bytes),
    }
}

/// Write `mesh` (V: #V×3, F: #F×3) in `format`: PLY as binary little-endian (f64), STL as binary
/// (f32), glTF with its buffer embedded; OBJ / OFF text keeps f64 positions exactly.
pub fn write_format(mesh: &TriMesh, format: Format) -> Vec<u8> {
    match format {
        Format::Obj => obj::write(mesh).into_bytes(),
        Format::Off => off::write(mesh).into_bytes(),
        Format::Ply => ply::write(mesh, ply::Encoding::BinaryLittleEndian),
        Format::Stl => stl::write_binary(mesh),
        Format::Gltf => gltf::write_gltf(mesh).into_bytes(),
        Format::Glb => gltf::write_glb(mesh),
    }
}

/// Read a mesh file from disk (native only; the CLI, tests and benches use it).
#[cfg(not(target_arch = "wasm32"))]
pub fn read_path(path: impl AsRef<std::path::Path>) -> Result<TriMesh, MeshError> {
    let path = path.as_ref();
    let meta = std::fs::metadata(path).map_err(|e| MeshError::Io(format!("{}: {e}", path.display())))?;
    check_size(meta.len())?;
    let bytes = std::fs::read(path).map_err(|e| MeshError::Io(format!("{}: {e}", path.display())))?;
    read_bytes(&bytes, &path.to_string_lossy())
}

/// Merge vertices with bit-identical positions (-0 = +0). STL and glTF store corners per
/// triangle or split vertices at uv / normal seams; welding restores the shared edges topology needs.
///
/// * `mesh`: V: #V×3, F: #F×3. Returns V': #V'×3 (first occurrences, in order), F remapped (#F×3).
pub fn weld_exact(mesh: &TriMesh) -> TriMesh {
    let mut w = Welder::new(mesh.num_faces());
    let ids: Vec<u32> = mesh.positions.iter().map(|p| w.vertex(p.to_array())).collect();
    w.mesh.triangles = mesh.triangles.iter().map(|t| t.map(|i| ids.get(i as usize).copied().unwrap_or(i))).collect();
    w.mesh
}

/// Builds a mesh whose vertices are welded by exact position.
pub(crate) struct Welder {
    map: HashMap<[u64; 3], u32>,
    pub mesh: TriMesh,
}

impl Welder {
    pub fn new(tris: usize) -> Self {
        Welder {
            map: HashMap::with_capacity(tris / 2 + 4),
            mesh: TriMesh { positions: Vec::with_capacity(tris / 2 + 4), triangles: Vec::with_capacity(tris) },
        }
    }

    /// Index of the vertex at `p`, added if new.
    pub fn vertex(&mut self, p: [f64; 3]) -> u32 {
        // +0.0 turns -0.0 into +0.0 so both weld together.
        let key = p.map(|c| (c + 0.0).to_bits());
        let positions = &mut self.mesh.positions;
        *self.map.entry(key).or_insert_with(|| {
            positions.push(DVec3::from_array(p));
            (positions.len() - 1) as u32
        })
    }

    /// Add a polygon given by its corner positions, fan-triangulated.
    pub fn polygon(&mut self, corners: &[[f64; 3]]) {
        let ids: Vec<u32> = corners.iter().map(|&c| self.vertex(c)).collect();
        for k in 1..ids.len().saturating_sub(1) {
            self.mesh.triangles.push([ids[0], ids[k], ids[k + 1]]);
        }
    }
}

/// The bytes as text (BOM removed), or a parse error naming the first line with binary data.
///
/// Control bytes other than whitespace (and DOS's end-of-file mark 0x1A) mean binary content.
/// Text that is not UTF-8 (Latin-1 names and comments are common) is converted lossily: only
/// numbers and keywords matter, and a garbled number still gets a line-numbered parse error.
pub(crate) fn text<'a>(bytes: &'a [u8], format: &'static str) -> Result<Cow<'a, str>, MeshError> {
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    // Branch-free per chunk so the scan vectorises; the position is searched only on failure.
    if bytes.chunks(256).any(|c| c.iter().fold(false, |acc, &b| acc | is_binary_byte(b))) {
        let bad = bytes.iter().position(|&b| is_binary_byte(b)).unwrap_or(0);
        let line = 1 + bytes[..bad].iter().filter(|&&b| b == b'\n').count();
        return Err(MeshError::parse(
            format,
            format!("line {line} contains binary data (byte 0x{:02X}); expected {format} text", bytes[bad]),
        ));
    }
    Ok(String::from_utf8_lossy(bytes))
}

/// A control byte that text files do not contain (whitespace and 0x1A, DOS's end-of-file mark, are allowed).
pub(crate) fn is_binary_byte(b: u8) -> bool {
    b < 0x09 || ((0x0E..0x20).contains(&b) && b != 0x1A)
}

/// Lines of `text` numbered from 1, with `\r` and anything after `comment` removed, trimmed.
pub(crate) fn lines(text: &str, comment: char) -> impl Iterator<Item = (usize, &str)> {
    text.split('\n').enumerate().map(move |(i, l)| {
        let l = match l.find(comment) {
            Some(c) => &l[..c],
            None => l,
        };
        (i + 1, l.trim())
    })
}

/// Parse one number of a text format, with a message naming the line and what was expected.
pub(crate) fn number<T: std::str::FromStr>(
    tok: &str,
    format: &'static str,
    line: usize,
    what: &str,
) -> Result<T, MeshError> {
    tok.parse::<T>()
        .map_err(|_| MeshError::parse(format, format!("line {line}: expected {what}, found '{}'", clip(tok))))
}

/// A token shortened for messages (garbage can be long).
pub(crate) fn clip(tok: &str) -> String {
    if tok.chars().count() > 40 {
        format!("{}…", tok.chars().take(40).collect::<String>())
    } else {
        tok.to_string()
    }
}

/// Whitespace-separated tokens of a text, tracking line numbers (for PLY ascii and STL ascii).
pub(crate) struct Tokens<'a> {
    s: &'a [u8],
    pos: usize,
    /// Line (1-based) of the token returned last.
    pub line: usize,
}

impl<'a> Tokens<'a> {
    pub fn new(s: &'a str, first_line: usize) -> Self {
        Tokens { s: s.as_bytes(), pos: 0, line: first_line }
    }

    /// Next token, or `None` at the end.
    pub fn next(&mut self) -> Option<&'a str> {
        let s = self.s;
        while self.pos < s.len() && s[self.pos].is_ascii_whitespace() {
            if s[self.pos] == b'\n' {
                self.line += 1;
            }
            self.pos += 1;
        }
        if self.pos == s.len() {
            return None;
        }
        let start = self.pos;
        while self.pos < s.len() && !s[self.pos].is_ascii_whitespace() {
            self.pos += 1;
        }
        // Token boundaries are ASCII whitespace, so this slice is valid UTF-8.
        std::str::from_utf8(&s[start..self.pos]).ok()
    }

    /// Did the last token run into the end of the text (so a bad token may be a cut-off one)?
    pub fn at_end(&self) -> bool {
        self.pos >= self.s.len()
    }

    /// Skip the rest of the current line (e.g. a solid's name).
    pub fn skip_line(&mut self) {
        while self.pos < self.s.len() && self.s[self.pos] != b'\n' {
            self.pos += 1;
        }
    }
}
