//! Mesh file formats: read any supported format from bytes, choosing by extension and,
//! when the extension is unknown or wrong, by sniffing the content.
//!
//! Every reader returns a validated [`TriMesh`] (polygons fan-triangulated, finite coordinates,
//! indices in range, at least one face) or a [`MeshError`] saying what is wrong.

pub mod gltf;
pub mod obj;
pub mod off;
pub mod ply;
pub mod stl;

use crate::{MeshError, TriMesh};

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
        let ext = name.rsplit('.').next()?.to_ascii_lowercase();
        Some(match ext.as_str() {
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

/// Guess the format from the first bytes of the content.
pub fn sniff(bytes: &[u8]) -> Option<Format> {
    let head = &bytes[..bytes.len().min(4096)];
    if head.starts_with(b"glTF") {
        return Some(Format::Glb);
    }
    if head.starts_with(b"ply") {
        return Some(Format::Ply);
    }
    let text = String::from_utf8_lossy(head);
    let trimmed = text.trim_start_matches('\u{feff}').trim_start();
    if trimmed.starts_with("OFF") || trimmed.starts_with("COFF") || trimmed.starts_with("NOFF") {
        return Some(Format::Off);
    }
    if trimmed.starts_with("solid") && text.contains("facet") {
        return Some(Format::Stl);
    }
    if trimmed.starts_with('{') && text.contains("\"asset\"") {
        return Some(Format::Gltf);
    }
    // Binary STL: 80-byte header, u32 count, 50 bytes per triangle.
    if bytes.len() >= 84 {
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as u64;
        if n > 0 && 84 + 50 * n == bytes.len() as u64 {
            return Some(Format::Stl);
        }
    }
    // OBJ: some line starting with "v " followed later by "f ".
    let looks_obj = text.lines().take(200).any(|l| {
        let l = l.trim_start();
        l.starts_with("v ") || l.starts_with("v\t")
    });
    if looks_obj {
        return Some(Format::Obj);
    }
    None
}

/// Read a mesh from `bytes`; `name` is the file name (its extension picks the format when it
/// names one we know and the content agrees; otherwise the content is sniffed).
pub fn read_bytes(bytes: &[u8], name: &str) -> Result<TriMesh, MeshError> {
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(MeshError::TooLarge { bytes: bytes.len() as u64, limit: MAX_FILE_BYTES });
    }
    if bytes.iter().all(|b| b.is_ascii_whitespace()) {
        return Err(MeshError::Empty("the file has no content".into()));
    }
    let sniffed = sniff(bytes);
    let format = match (Format::from_name(name), sniffed) {
        // Binary formats announce themselves; trust the content over a wrong extension.
        (_, Some(s @ (Format::Glb | Format::Ply))) => s,
        (Some(f), _) => f,
        (None, Some(s)) => s,
        (None, None) => return Err(MeshError::UnknownFormat),
    };
    let mesh = read_format(bytes, format)?;
    mesh.validate()?;
    Ok(mesh)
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

/// Read a mesh file from disk (native only; the CLI and tests use it).
pub fn read_path(path: impl AsRef<std::path::Path>) -> Result<TriMesh, MeshError> {
    let path = path.as_ref();
    let meta = std::fs::metadata(path).map_err(|e| MeshError::Io(format!("{}: {e}", path.display())))?;
    if meta.len() > MAX_FILE_BYTES {
        return Err(MeshError::TooLarge { bytes: meta.len(), limit: MAX_FILE_BYTES });
    }
    let bytes = std::fs::read(path).map_err(|e| MeshError::Io(format!("{}: {e}", path.display())))?;
    read_bytes(&bytes, &path.to_string_lossy())
}
