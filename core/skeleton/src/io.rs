//! Skeleton files by name: `.tgf`, `.skel`, `.cg`, `.gltf`/`.glb` (skin joints).
//! Unknown extensions are sniffed from the content.

use crate::{cg, gltf_skin, skel, tgf, Skeleton, SkeletonError};

/// Skeleton file formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Tgf,
    Skel,
    Cg,
    Gltf,
}

impl Format {
    /// The format named by a file name's extension, if any.
    pub fn from_name(name: &str) -> Option<Format> {
        let ext = name.rsplit_once('.').map(|(_, e)| e.to_ascii_lowercase())?;
        match ext.as_str() {
            "tgf" => Some(Format::Tgf),
            "skel" => Some(Format::Skel),
            "cg" => Some(Format::Cg),
            "gltf" | "glb" => Some(Format::Gltf),
            _ => None,
        }
    }

    /// Guess from content: glTF magic/JSON, the `.skel` header, the `.cg` header, else TGF.
    pub fn sniff(bytes: &[u8]) -> Format {
        let head = String::from_utf8_lossy(&bytes[..bytes.len().min(256)]);
        let t = head.trim_start();
        if bytes.starts_with(b"glTF") || (t.starts_with('{') && head.contains("\"asset\"")) {
            Format::Gltf
        } else if t.starts_with("ID ") {
            Format::Skel
        } else if t.starts_with("# D:") || t.starts_with("v ") {
            Format::Cg
        } else {
            Format::Tgf
        }
    }
}

/// Read a skeleton from text; `name` (a file name) picks the format by extension.
pub fn read_str(text: &str, name: &str) -> Result<Skeleton, SkeletonError> {
    read_bytes(text.as_bytes(), name)
}

/// Read a skeleton from file bytes; `name` picks the format by extension, else content is sniffed.
pub fn read_bytes(bytes: &[u8], name: &str) -> Result<Skeleton, SkeletonError> {
    let fmt = Format::from_name(name).unwrap_or_else(|| Format::sniff(bytes));
    if fmt == Format::Gltf {
        return gltf_skin::read(bytes);
    }
    let text = std::str::from_utf8(bytes)
        .map_err(|_| SkeletonError::Invalid(format!("`{name}` is not a text file (TGF, .skel and .cg are plain text)")))?;
    match fmt {
        Format::Tgf => tgf::read(text),
        Format::Skel => skel::read(text),
        Format::Cg => cg::read(text),
        Format::Gltf => unreachable!(),
    }
}

/// Serialise to the format named by `name`'s extension (`.tgf`, `.skel`, `.cg`).
pub fn write_str(s: &Skeleton, name: &str) -> Result<String, SkeletonError> {
    match Format::from_name(name) {
        Some(Format::Tgf) => Ok(tgf::write(s)),
        Some(Format::Skel) => Ok(skel::write(s)),
        Some(Format::Cg) => Ok(cg::write(s)),
        _ => Err(SkeletonError::Invalid(format!("cannot write `{name}`: use a .tgf, .skel or .cg file name"))),
    }
}

/// Read a skeleton file from disk (native only).
#[cfg(not(target_arch = "wasm32"))]
pub fn read_path(path: impl AsRef<std::path::Path>) -> Result<Skeleton, SkeletonError> {
    let path = path.as_ref();
    let bytes = std::fs::read(path)
        .map_err(|e| SkeletonError::Invalid(format!("cannot read `{}`: {e}", path.display())))?;
    read_bytes(&bytes, &path.to_string_lossy())
}

/// Write a skeleton file; the extension picks the format (native only).
#[cfg(not(target_arch = "wasm32"))]
pub fn write_path(s: &Skeleton, path: impl AsRef<std::path::Path>) -> Result<(), SkeletonError> {
    let path = path.as_ref();
    let text = write_str(s, &path.to_string_lossy())?;
    std::fs::write(path, text).map_err(|e| SkeletonError::Invalid(format!("cannot write `{}`: {e}", path.display())))
}
