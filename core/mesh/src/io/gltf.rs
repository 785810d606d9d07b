//! glTF 2.0 (`.gltf` JSON with embedded data-URI buffers) and GLB (binary container).
//!
//! All triangle primitives of all meshes reachable from the default scene (or every scene, or
//! every mesh when there is no scene) are merged, with node world transforms applied. Strips and
//! fans are converted to triangles; points and lines are ignored. Non-indexed primitives get
//! implicit indices. Vertices split at uv / normal seams (glTF needs one index per attribute set)
//! are welded by exact position so the surface stays connected. Only self-contained files work
//! in the browser: external `.bin` URIs are refused.
//!
//! The `gltf` crate parses and validates the JSON; the GLB container and accessor data are read
//! here with explicit bounds checks so no malformed file can panic.

use base64::Engine as _;
use glam::{DMat4, DVec3};
use gltf::accessor::{DataType, Dimensions};
use gltf::mesh::Mode;

use crate::{MeshError, TriMesh};

const FMT: &str = "glTF";

fn err(msg: impl Into<String>) -> MeshError {
    MeshError::parse(FMT, msg)
}

/// Split a GLB container into its JSON chunk and optional BIN chunk (checked: magic, version,
/// declared length, chunk lengths and types).
fn split_glb(bytes: &[u8]) -> Result<(&[u8], Option<&[u8]>), MeshError> {
    let e = |m: String| MeshError::parse("GLB", m);
    let u32_at = |o: usize| bytes.get(o..o + 4).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]));
    if !bytes.starts_with(b"glTF") {
        return Err(e("the file does not start with the GLB magic 'glTF'".into()));
    }
    let (Some(version), Some(length)) = (u32_at(4), u32_at(8)) else {
        return Err(e(format!("the file is truncated: the 12-byte header is only {} bytes", bytes.len())));
    };
    if version != 2 {
        return Err(e(format!("GLB version {version} is not supported (only glTF 2.0)")));
    }
    let length = length as usize;
    if length > bytes.len() {
        return Err(e(format!(
            "the file is truncated: the header announces {length} bytes, the file has {}",
            bytes.len()
        )));
    }
    let body = &bytes[..length.max(12)];
    let mut pos = 12;
    let mut chunks: Vec<(&[u8], [u8; 4])> = Vec::new();
    while pos < body.len() {
        let (Some(len), Some(ty)) = (
            body.get(pos..pos + 4).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize),
            body.get(pos + 4..pos + 8),
        ) else {
            return Err(e(format!("chunk {} header is cut off at byte {pos}", chunks.len() + 1)));
        };
        let start = pos + 8;
        let Some(data) = start.checked_add(len).and_then(|end| body.get(start..end)) else {
            return Err(e(format!(
                "chunk {} announces {len} bytes but only {} remain (truncated or bad chunk length)",
                chunks.len() + 1,
                body.len() - start
            )));
        };
        chunks.push((data, [ty[0], ty[1], ty[2], ty[3]]));
        pos = start + len;
    }
    match chunks.first() {
        Some((json, [b'J', b'S', b'O', b'N'])) => {
            let bin = chunks.get(1).filter(|(_, ty)| ty == b"BIN\0").map(|(d, _)| *d);
            Ok((json, bin))
        }
        Some(_) => Err(e("the first chunk is not the JSON chunk".into())),
        None => Err(e("the file has no JSON chunk".into())),
    }
}

/// Bytes of every buffer: the GLB BIN chunk or a base64 data URI.
fn buffers(doc: &gltf::Document, bin: Option<&[u8]>) -> Result<Vec<Vec<u8>>, MeshError> {
    let mut out = Vec::new();
    for b in doc.buffers() {
        let data = match b.source() {
            gltf::buffer::Source::Bin => bin
                .ok_or_else(|| err(format!("buffer {} refers to the GLB binary chunk, which is missing", b.index())))?
                .to_vec(),
            gltf::buffer::Source::Uri(uri) if uri.starts_with("data:") => {
                let (meta, payload) = uri.split_once(',').unwrap_or((uri, ""));
                if !meta.ends_with(";base64") {
                    return Err(err(format!("buffer {}: only base64 data URIs are supported", b.index())));
                }
                base64::engine::general_purpose::STANDARD
                    .decode(payload)
                    .map_err(|x| err(format!("buffer {}: the base64 data is corrupt ({x})", b.index())))?
            }
            gltf::buffer::Source::Uri(uri) => {
                return Err(err(format!(
                    "buffer {} is stored in the external file '{}', which a browser cannot open next to it; \
                     export as .glb, or as .gltf with embedded buffers",
                    b.index(),
                    super::clip(uri)
                )))
            }
        };
        if data.len() < b.length() {
            return Err(err(format!(
                "buffer {} is truncated: {} bytes declared, {} present",
                b.index(),
                b.length(),
                data.len()
            )));
        }
        out.push(data);
    }
    Ok(out)
}

/// Read one accessor as `dims` components per element converted to f64 (normalized integers
/// scaled to [0,1] / [-1,1]). Returns #count×dims values.
fn read_accessor(acc: &gltf::Accessor, bufs: &[Vec<u8>], dims: usize, what: &str) -> Result<Vec<f64>, MeshError> {
    let name = format!("accessor {} ({what})", acc.index());
    if acc.sparse().is_some() {
        return Err(err(format!("{name} is sparse, which is not supported")));
    }
    let count = acc.count();
    let Some(view) = acc.view() else {
        return Err(err(format!("{name} has no buffer view (no data)")));
    };
    let ty = acc.data_type();
    let csize = ty.size();
    let elem = csize * dims;
    let stride = view.stride().unwrap_or(elem);
    let buf = bufs.get(view.buffer().index()).ok_or_else(|| err(format!("{name}: missing buffer")))?;
    let view_start = view.offset();
    let view_end = view_start.checked_add(view.length()).filter(|&e| e <= buf.len());
    let start = view_start.checked_add(acc.offset());
    let need = count.checked_sub(1).map_or(Some(0), |c| c.checked_mul(stride).and_then(|x| x.checked_add(elem)));
    let ok = match (view_end, start, need) {
        (Some(ve), Some(s), Some(n)) => s.checked_add(n).is_some_and(|end| end <= ve),
        _ => false,
    };
    if !ok || stride < elem {
        return Err(err(format!("{name} reaches outside its buffer (truncated or bad offsets)")));
    }
    let data = &buf[start.unwrap_or(0)..];
    let norm = acc.normalized();
    let mut out = Vec::with_capacity(count * dims);
    for i in 0..count {
        for c in 0..dims {
            let o = i * stride + c * csize;
            let b = &data[o..o + csize];
            let v = match ty {
                DataType::I8 => {
                    let x = b[0] as i8 as f64;
                    if norm {
                        (x / 127.0).max(-1.0)
                    } else {
                        x
                    }
                }
                DataType::U8 => {
                    let x = b[0] as f64;
                    if norm {
                        x / 255.0
                    } else {
                        x
                    }
                }
                DataType::I16 => {
                    let x = i16::from_le_bytes([b[0], b[1]]) as f64;
                    if norm {
                        (x / 32767.0).max(-1.0)
                    } else {
                        x
                    }
                }
                DataType::U16 => {
                    let x = u16::from_le_bytes([b[0], b[1]]) as f64;
                    if norm {
                        x / 65535.0
                    } else {
                        x
                    }
                }
                DataType::U32 => u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f64,
                DataType::F32 => f32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f64,
            };
            out.push(v);
        }
    }
    Ok(out)
}

fn mat(m: [[f32; 4]; 4]) -> DMat4 {
    DMat4::from_cols_array_2d(&m.map(|c| c.map(|x| x as f64)))
}

/// Append one primitive's triangles, transformed by `world`.
fn add_primitive(
    mesh: &mut TriMesh,
    prim: &gltf::Primitive,
    world: DMat4,
    bufs: &[Vec<u8>],
    label: &str,
) -> Result<(), MeshError> {
    let mode = prim.mode();
    if !matches!(mode, Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan) {
        return Ok(()); // points and lines have no surface
    }
    let Some(pos) = prim.get(&gltf::Semantic::Positions) else {
        return Err(err(format!("{label} has no POSITION attribute")));
    };
    if pos.dimensions() != Dimensions::Vec3 {
        return Err(err(format!("{label}: POSITION must be VEC3")));
    }
    let p = read_accessor(&pos, bufs, 3, "POSITION")?;
    let nv = p.len() / 3;
    let idx: Vec<u64> = match prim.indices() {
        Some(a) => {
            if a.dimensions() != Dimensions::Scalar || matches!(a.data_type(), DataType::F32) {
                return Err(err(format!("{label}: indices must be unsigned integer scalars")));
            }
            read_accessor(&a, bufs, 1, "indices")?.into_iter().map(|x| x as u64).collect()
        }
        None => (0..nv as u64).collect(),
    };
    if let Some(&bad) = idx.iter().find(|&&i| i >= nv as u64) {
        return Err(err(format!("{label} refers to vertex {bad} but has only {nv} vertices")));
    }
    let base = mesh.positions.len() as u64;
    if base + nv as u64 > u32::MAX as u64 {
        return Err(err("too many vertices"));
    }
    mesh.positions.extend(p.chunks_exact(3).map(|c| world.transform_point3(DVec3::new(c[0], c[1], c[2]))));
    // A mirroring transform reverses the winding (glTF spec 3.7.4); flip back to keep outward faces.
    let flip = world.determinant() < 0.0;
    let mut push = |a: u64, b: u64, c: u64| {
        let t = [a, b, c].map(|i| (base + i) as u32);
        mesh.triangles.push(if flip { [t[0], t[2], t[1]] } else { t });
    };
    let n = idx.len();
    // Strips and fans use repeated indices to restart; those zero-area triangles are dropped.
    let mut push_nondegenerate = |a: u64, b: u64, c: u64| {
        if a != b && b != c && a != c {
            push(a, b, c)
        }
    };
    match mode {
        Mode::Triangles => idx.chunks_exact(3).for_each(|t| push(t[0], t[1], t[2])),
        Mode::TriangleStrip => (0..n.saturating_sub(2)).for_each(|i| {
            if i % 2 == 0 {
                push_nondegenerate(idx[i], idx[i + 1], idx[i + 2])
            } else {
                push_nondegenerate(idx[i + 1], idx[i], idx[i + 2])
            }
        }),
        _ => (1..n.saturating_sub(1)).for_each(|i| push_nondegenerate(idx[0], idx[i], idx[i + 1])),
    }
    Ok(())
}

/// Checks `gltf` validation itself relies on: its primitive hook indexes `accessors` with
/// the POSITION index unchecked (gltf-json 1.4), which would panic on a bad index.
/// Also drops required extensions that do not change geometry (materials, textures, lights,
/// quantized attributes, which [`read_accessor`] decodes) and refuses the others by name.
fn precheck(root: &mut gltf::json::Root) -> Result<(), MeshError> {
    let harmless = ["KHR_materials_", "KHR_texture_", "KHR_lights_", "EXT_texture_", "KHR_mesh_quantization"];
    root.extensions_required.retain(|e| !harmless.iter().any(|h| e.starts_with(h)));
    if let Some(e) = root.extensions_required.first() {
        return Err(err(format!(
            "the file needs the glTF extension '{}', which is not supported (export without compression)",
            super::clip(e)
        )));
    }
    let n = root.accessors.len();
    for (mi, m) in root.meshes.iter().enumerate() {
        for (pi, p) in m.primitives.iter().enumerate() {
            let targets = p.targets.iter().flatten().flat_map(|t| [t.positions, t.normals, t.tangents]).flatten();
            let mut all = p.attributes.values().copied().chain(p.indices).chain(targets);
            if let Some(bad) = all.find(|a| a.value() >= n) {
                return Err(err(format!(
                    "mesh {mi} primitive {pi} uses accessor {} but the file has {n} accessors",
                    bad.value()
                )));
            }
        }
    }
    Ok(())
}

/// Read glTF JSON or GLB bytes into V: #V×3 positions (world space), F: #F×3 triangles.
pub fn read(bytes: &[u8]) -> Result<TriMesh, MeshError> {
    // JSON starts with '{' (maybe after a BOM / whitespace); anything else must be a GLB container.
    let text = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    let is_json = text.iter().find(|b| !b.is_ascii_whitespace()) == Some(&b'{');
    let (json, bin) = if is_json { (text, None) } else { split_glb(bytes)? };
    let mut root = gltf::json::Root::from_slice(json).map_err(|e| err(format!("the JSON is invalid: {e}")))?;
    precheck(&mut root)?;
    let doc = gltf::Document::from_json(root).map_err(|e| err(format!("the document is invalid: {e}")))?;
    let bufs = buffers(&doc, bin)?;
    let mut mesh = TriMesh::default();
    let label = |m: &gltf::Mesh, p: &gltf::Primitive| {
        format!("mesh {} ('{}') primitive {}", m.index(), m.name().unwrap_or(""), p.index())
    };
    let roots: Vec<gltf::Node> = match doc.default_scene() {
        Some(s) => s.nodes().collect(),
        None => doc.scenes().flat_map(|s| s.nodes()).collect(),
    };
    // (vertices, triangle corners) of the primitives added so far.
    let mut made = (0usize, 0usize);
    if doc.scenes().len() == 0 {
        // No scene at all: take every mesh once, untransformed.
        for m in doc.meshes() {
            for p in m.primitives() {
                charge(&p, &mut made)?;
                add_primitive(&mut mesh, &p, DMat4::IDENTITY, &bufs, &label(&m, &p))?;
            }
        }
        return Ok(super::weld_exact(&mesh));
    }
    // Depth-first walk with an explicit stack, first collecting the mesh instances: limits on depth
    // and on node instances (counted when pushed, so a node listing a child many times cannot grow
    // the stack) stop cyclic or exponentially shared node graphs, and the instanced geometry is
    // counted and bounded before any of it is read.
    let mut stack: Vec<(gltf::Node, DMat4, usize)> = roots.into_iter().map(|n| (n, DMat4::IDENTITY, 0)).collect();
    let mut instances = stack.len();
    let mut meshes: Vec<(gltf::Mesh, DMat4)> = Vec::new();
    while let Some((node, parent, depth)) = stack.pop() {
        if depth > MAX_DEPTH {
            return Err(err(format!("the node hierarchy is cyclic or deeper than {MAX_DEPTH} levels")));
        }
        let world = parent * mat(node.transform().matrix());
        if let Some(m) = node.mesh() {
            for p in m.primitives() {
                charge(&p, &mut made)?;
            }
            meshes.push((m, world));
        }
        instances += node.children().len();
        if instances > MAX_NODE_INSTANCES {
            return Err(err(format!(
                "the node hierarchy is cyclic or instances nodes more than {MAX_NODE_INSTANCES} times \
                 (a bound on instanced geometry)"
            )));
        }
        stack.extend(node.children().map(|c| (c, world, depth + 1)));
    }
    for (m, world) in meshes {
        for p in m.primitives() {
            add_primitive(&mut mesh, &p, world, &bufs, &label(&m, &p))?;
        }
    }
    Ok(super::weld_exact(&mesh))
}

/// Count primitive `p` into `made` (vertices, corners) before it is read; errors past the bound.
/// Counts come from the accessors, so nothing is allocated for a primitive that would not fit.
fn charge(p: &gltf::Primitive, made: &mut (usize, usize)) -> Result<(), MeshError> {
    if !matches!(p.mode(), Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan) {
        return Ok(()); // not read
    }
    made.0 = made.0.saturating_add(p.get(&gltf::Semantic::Positions).map_or(0, |a| a.count()));
    made.1 = made.1.saturating_add(p.indices().map_or(0, |a| a.count()));
    if made.0 > MAX_INSTANCED_VERTICES || made.1 > 3 * MAX_INSTANCED_VERTICES {
        return Err(err(format!(
            "the meshes, with every instance the node graph makes of them, come to more than \
             {MAX_INSTANCED_VERTICES} vertices or {} triangle corners in all (the instanced vertex limit)",
            3 * MAX_INSTANCED_VERTICES
        )));
    }
    Ok(())
}

/// Deepest node hierarchy walked.
const MAX_DEPTH: usize = 256;
/// Most node instances (a node reached through k paths counts k times).
const MAX_NODE_INSTANCES: usize = 100_000;
/// Most vertices all mesh instances together may make (8.4M: about what the 256 MB file limit holds).
pub const MAX_INSTANCED_VERTICES: usize = 1 << 23;

/// Write V/F as a minimal GLB: one scene, one node, one mesh with f32 POSITION (with the
/// min/max the spec requires) and u32 indices.
pub fn write_glb(mesh: &TriMesh) -> Vec<u8> {
    let (json, bin) = document(mesh, false);
    glb_container(json.into_bytes(), bin)
}

/// The GLB container around a glTF JSON document and its binary buffer: 12-byte header, JSON
/// chunk padded with spaces and BIN chunk padded with zeros to 4 bytes, as the spec requires.
pub fn glb_container(mut json: Vec<u8>, mut bin: Vec<u8>) -> Vec<u8> {
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(json.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&json);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin);
    out
}

/// Write V/F as a self-contained `.gltf` (JSON, the buffer embedded as a base64 data URI);
/// same content as [`write_glb`].
pub fn write_gltf(mesh: &TriMesh) -> String {
    document(mesh, true).0
}

/// The glTF JSON and its binary buffer (embedded in the JSON as a data URI when `embed`).
fn document(mesh: &TriMesh, embed: bool) -> (String, Vec<u8>) {
    let nv = mesh.num_vertices();
    let nf = mesh.num_faces();
    let mut bin = Vec::with_capacity(12 * nv + 12 * nf);
    let (mut lo, mut hi) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
    for p in &mesh.positions {
        for (k, c) in p.to_array().into_iter().enumerate() {
            let c = c as f32;
            lo[k] = lo[k].min(c);
            hi[k] = hi[k].max(c);
            bin.extend_from_slice(&c.to_le_bytes());
        }
    }
    if nv == 0 {
        (lo, hi) = ([0.0; 3], [0.0; 3]);
    }
    for t in &mesh.triangles {
        for i in t {
            bin.extend_from_slice(&i.to_le_bytes());
        }
    }
    // glTF forbids empty accessors and views: a mesh without faces becomes a points primitive.
    let (prim, index_acc, index_view) = if nf == 0 {
        (r#"{"attributes":{"POSITION":0},"mode":0}"#.to_string(), String::new(), String::new())
    } else {
        (
            r#"{"attributes":{"POSITION":0},"indices":1,"mode":4}"#.to_string(),
            format!(r#",{{"bufferView":1,"componentType":5125,"count":{},"type":"SCALAR"}}"#, 3 * nf),
            format!(r#",{{"buffer":0,"byteOffset":{},"byteLength":{},"target":34963}}"#, 12 * nv, 12 * nf),
        )
    };
    let json = format!(
        concat!(
            r#"{{"asset":{{"version":"2.0","generator":"CageLab"}},"scene":0,"scenes":[{{"nodes":[0]}}],"#,
            r#""nodes":[{{"mesh":0}}],"meshes":[{{"primitives":[{prim}]}}],"#,
            r#""accessors":[{{"bufferView":0,"componentType":5126,"count":{nv},"type":"VEC3","min":[{},{},{}],"max":[{},{},{}]}}{ia}],"#,
            r#""bufferViews":[{{"buffer":0,"byteOffset":0,"byteLength":{pl},"target":34962}}{iv}],"#,
            r#""buffers":[{{"byteLength":{bl}{uri}}}]}}"#
        ),
        lo[0],
        lo[1],
        lo[2],
        hi[0],
        hi[1],
        hi[2],
        prim = prim,
        nv = nv,
        ia = index_acc,
        pl = 12 * nv,
        iv = index_view,
        bl = bin.len(),
        uri = if embed {
            format!(
                r#","uri":"data:application/octet-stream;base64,{}""#,
                base64::engine::general_purpose::STANDARD.encode(&bin)
            )
        } else {
            String::new()
        },
    );
    (json, bin)
}
