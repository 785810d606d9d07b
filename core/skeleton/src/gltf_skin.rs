//! Joints of a glTF skin → skeleton tree (issue 6). Each joint is a node; its parent joint is the
//! nearest ancestor node that is also a joint of the skin. Positions are the bind pose: from the
//! inverse bind matrices when the GLB carries them (joint world = IBM⁻¹), else from the node
//! world transforms of the scene hierarchy. Only embedded data (GLB binary chunk) is read:
//! there is no file system in the browser worker.

use crate::{Skeleton, SkeletonError};
use glam::{DMat4, DVec3};

fn err(m: impl Into<String>) -> SkeletonError {
    SkeletonError::Invalid(m.into())
}

fn mat(m: [[f32; 4]; 4]) -> DMat4 {
    DMat4::from_cols_array_2d(&m.map(|c| c.map(|v| v as f64)))
}

/// Read the first skin of a glTF (JSON) or GLB file: #J joints as nodes, edges `[parent, child]`.
pub fn read(bytes: &[u8]) -> Result<Skeleton, SkeletonError> {
    read_skin(bytes, 0)
}

/// Read skin number `skin` (0-based) of a glTF/GLB file.
pub fn read_skin(bytes: &[u8], skin: usize) -> Result<Skeleton, SkeletonError> {
    // gltf 1.4 subtracts 12 from the GLB header's length unchecked (a panic in checked builds).
    if bytes.starts_with(b"glTF") {
        let len = bytes.get(8..12).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize);
        if !len.is_some_and(|l| (12..=bytes.len()).contains(&l)) {
            return Err(err("not a readable GLB file (its header's length is wrong: truncated or damaged)"));
        }
    }
    let g = gltf::Gltf::from_slice(bytes).map_err(|e| err(format!("not a readable glTF/GLB file ({e})")))?;
    let doc = &g.document;
    let nskins = doc.skins().len();
    let sk = doc
        .skins()
        .nth(skin)
        .ok_or_else(|| err(if nskins == 0 { "the glTF file has no skin (no joints)".to_string() } else { format!("skin {skin} does not exist (the file has {nskins})") }))?;
    let n_nodes = doc.nodes().len();
    let mut parent = vec![usize::MAX; n_nodes];
    let mut local = vec![DMat4::IDENTITY; n_nodes];
    for node in doc.nodes() {
        local[node.index()] = mat(node.transform().matrix());
        for c in node.children() {
            if parent[c.index()] != usize::MAX {
                return Err(err(format!("node {} has two parents in the glTF hierarchy", c.index())));
            }
            parent[c.index()] = node.index();
        }
    }
    let world = |mut n: usize| -> Result<DMat4, SkeletonError> {
        let mut m = DMat4::IDENTITY;
        let mut steps = 0;
        while n != usize::MAX {
            m = local[n] * m;
            n = parent[n];
            steps += 1;
            if steps > n_nodes {
                return Err(err("the glTF node hierarchy has a cycle"));
            }
        }
        Ok(m)
    };
    let joints: Vec<usize> = sk.joints().map(|j| j.index()).collect();
    if joints.is_empty() {
        return Err(err("the glTF skin has no joints"));
    }
    let slot: std::collections::HashMap<usize, u32> = joints.iter().enumerate().map(|(i, &n)| (n, i as u32)).collect();
    if slot.len() != joints.len() {
        return Err(err("the glTF skin lists a joint twice"));
    }
    let blob = g.blob.as_deref();
    let reader = sk.reader(|b| match b.source() {
        gltf::buffer::Source::Bin => blob,
        gltf::buffer::Source::Uri(_) => None,
    });
    let ibm: Option<Vec<DMat4>> = reader.read_inverse_bind_matrices().map(|it| it.map(mat).collect());
    let mut nodes = Vec::with_capacity(joints.len());
    for (i, &n) in joints.iter().enumerate() {
        let p = match ibm.as_ref().and_then(|m| m.get(i)) {
            Some(m) if m.determinant().abs() > 1e-300 => m.inverse().transform_point3(DVec3::ZERO),
            _ => world(n)?.transform_point3(DVec3::ZERO),
        };
        if !p.is_finite() {
            return Err(err(format!("joint {} has a non-finite bind position", i + 1)));
        }
        nodes.push(p);
    }
    let mut edges = Vec::new();
    for (i, &n) in joints.iter().enumerate() {
        let mut a = parent[n];
        let mut steps = 0;
        while a != usize::MAX && !slot.contains_key(&a) {
            a = parent[a];
            steps += 1;
            if steps > n_nodes {
                return Err(err("the glTF node hierarchy has a cycle"));
            }
        }
        if a != usize::MAX {
            edges.push([slot[&a], i as u32]);
        }
    }
    let s = Skeleton::new(nodes, edges);
    s.validate()?;
    Ok(s)
}
