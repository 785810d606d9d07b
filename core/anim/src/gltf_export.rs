//! A `.glb` of the animation: the character (and optionally the cage) with one morph target per
//! keyframe and a weights animation that plays the keys in time.
//!
//! Layout (glTF 2.0, one binary buffer):
//! * mesh 0 "character": rest POSITION (+ smooth NORMAL), u32 indices, K morph targets (POSITION
//!   deltas key − rest, + NORMAL deltas), `weights` = 0 (a viewer that does not play shows the rest
//!   pose), `extras.targetNames` = "key k (t s)";
//! * mesh 1 "cage" (optional): translucent triangles (the fan triangulation, alpha blend, double-sided)
//!   plus a LINES primitive of the polygon edges (a wire drawing that keeps the polygons), both
//!   sharing the same POSITION and morph target accessors;
//! * one animation, one `weights` channel per mesh. Key k's value is e_k (one-hot), so at a key the
//!   mesh is exactly that key's pose. Linear → LINEAR. Catmull-Rom → CUBICSPLINE with the tangents
//!   of [`crate::interp`]: weight tangent m_k = (e_{k+1} − e_{k−1}) / (t_{k+1} − t_{k−1}) (one-sided at
//!   the ends), stored per second — the spec's player multiplies it by t_{k+1} − t_k. Positions are
//!   linear in the weights, so the glTF curve of every vertex equals [`crate::interp::sample`] applied to
//!   the baked key positions (for MVC that is also the app's curve: deforming is linear in the cage;
//!   for Green it agrees at the keys only, the app deforms the interpolated cage).
//!
//! One bufferView per accessor (tightly packed, no byteStride needed), every view 4-byte aligned,
//! min/max on every POSITION accessor (targets too) and on the animation input. A key at the rest pose
//! still stores its zero deltas: the spec allows a view-less (all-zero) accessor, but the `gltf` crate
//! (used by `cagelab_mesh` to read .glb back) refuses one.

use crate::interp::tangent_coefficients;
use crate::{AnimError, Interpolation};
use cagelab_coords::Cage;
use cagelab_mesh::io::gltf::glb_container;
use cagelab_mesh::TriMesh;
use glam::DVec3;
use serde_json::{json, Value};

/// The cage as it goes into the file: rest cage and its K poses (K × #C).
pub struct GlbCage {
    pub rest: Cage,
    pub keys: Vec<Vec<DVec3>>,
}

/// What [`write_glb`] exports.
pub struct GlbScene {
    /// Name of the scene, the character node and its mesh.
    pub name: String,
    /// Rest character (#V positions, #F triangles).
    pub mesh: TriMesh,
    /// K × #V deformed character positions, one per keyframe.
    pub keys: Vec<Vec<DVec3>>,
    /// K keyframe times (s), strictly increasing.
    pub times: Vec<f64>,
    pub interpolation: Interpolation,
    pub cage: Option<GlbCage>,
    /// Smooth vertex normals (and their per-key deltas) for the character; without them viewers draw flat.
    pub normals: bool,
}

/// Most keyframes [`write_glb`] exports. The one-hot weights animation is K × K floats (3 K × K
/// for CUBICSPLINE): 1024 keys give 4 (12) MB; 40,000 keys would need 6.4 GB. Bounded rather than
/// written sparsely, because viewers expand a sparse accessor to K × K anyway, and no glTF viewer
/// blends thousands of morph targets.
pub const MAX_KEYS: usize = 1024;

/// The `.glb` bytes. Errors on empty input, mismatched counts, non-finite positions, or times that
/// are not strictly increasing once stored as f32 (glTF's time type).
pub fn write_glb(scene: &GlbScene) -> Result<Vec<u8>, AnimError> {
    let k = scene.times.len();
    if k == 0 {
        return Err(AnimError::invalid("the animation has no keyframes"));
    }
    if k > MAX_KEYS {
        return Err(AnimError::invalid(format!(
            "the animation has {k} keyframes; a glTF export holds at most {MAX_KEYS} (one morph target per key, \
             and the weights animation stores keys × keys numbers); export per-key frames instead"
        )));
    }
    let times32: Vec<f32> = scene.times.iter().map(|&t| t as f32).collect();
    if let Some(i) = times32.iter().position(|t| !t.is_finite() || *t < 0.0) {
        return Err(AnimError::invalid(format!("keyframe {i} has a time that is not a finite number ≥ 0")));
    }
    if let Some(i) = times32.windows(2).position(|w| w[1] <= w[0]) {
        return Err(AnimError::invalid(format!(
            "keyframes {i} and {} are too close in time for glTF ({} s and {} s)",
            i + 1,
            scene.times[i],
            scene.times[i + 1]
        )));
    }
    if scene.mesh.triangles.is_empty() {
        return Err(AnimError::invalid("the character has no triangles"));
    }
    check_keys("character", &scene.keys, k, scene.mesh.num_vertices())?;
    scene.mesh.validate()?;
    let mut b = Builder::default();
    let mut meshes = Vec::new();
    let mut nodes = Vec::new();
    let target_names: Vec<String> =
        scene.times.iter().enumerate().map(|(i, t)| format!("key {i} ({t} s)")).collect();

    // Character.
    let tris: Vec<u32> = scene.mesh.triangles.iter().flatten().copied().collect();
    let prim = b.morph_primitive(&scene.mesh.positions, &scene.keys, scene.normals.then_some(&scene.mesh.triangles))?;
    let idx = b.indices(&tris);
    meshes.push(json!({
        "name": scene.name,
        "primitives": [{ "attributes": prim.attributes, "indices": idx, "mode": 4, "material": 0, "targets": prim.targets }],
        "weights": vec![0.0; k],
        "extras": { "targetNames": target_names },
    }));
    nodes.push(json!({ "name": scene.name, "mesh": 0 }));

    // Cage.
    if let Some(cage) = &scene.cage {
        check_keys("cage", &cage.keys, k, cage.rest.num_vertices())?;
        let prim = b.morph_primitive(&cage.rest.positions, &cage.keys, None)?;
        let tris: Vec<u32> = cage.rest.triangles.iter().flatten().copied().collect();
        let tri_idx = b.indices(&tris);
        let edges = polygon_edges(&cage.rest.polygons);
        let line_idx = b.indices(&edges);
        meshes.push(json!({
            "name": "cage",
            "primitives": [
                { "attributes": prim.attributes, "indices": tri_idx, "mode": 4, "material": 1, "targets": prim.targets },
                { "attributes": prim.attributes, "indices": line_idx, "mode": 1, "material": 2, "targets": prim.targets },
            ],
            "weights": vec![0.0; k],
            "extras": { "targetNames": target_names },
        }));
        nodes.push(json!({ "name": "cage", "mesh": 1 }));
    }

    // Animation: input = times, output = one-hot weights (with tangents for CUBICSPLINE).
    let (lo, hi) = (times32[0], times32[k - 1]);
    let input = b.accessor_f32(&times32, "SCALAR", None, Some((json!([lo as f64]), json!([hi as f64]))));
    let cubic = scene.interpolation == Interpolation::CatmullRom && k >= 2;
    let mut out = Vec::with_capacity(if cubic { 3 * k * k } else { k * k });
    for key in 0..k {
        let mut e = vec![0f32; k];
        e[key] = 1.0;
        if cubic {
            let mut m = vec![0f32; k];
            for (j, c) in tangent_coefficients(&scene.times, key) {
                m[j] += c as f32;
            }
            out.extend_from_slice(&m); // in-tangent
            out.extend_from_slice(&e);
            out.extend_from_slice(&m); // out-tangent (C1: the same)
        } else {
            out.extend_from_slice(&e);
        }
    }
    let output = b.accessor_f32(&out, "SCALAR", None, None);
    let interp = if cubic { "CUBICSPLINE" } else { "LINEAR" };
    let samplers: Vec<Value> = nodes.iter().map(|_| json!({ "input": input, "output": output, "interpolation": interp })).collect();
    let channels: Vec<Value> =
        (0..nodes.len()).map(|n| json!({ "sampler": n, "target": { "node": n, "path": "weights" } })).collect();

    let mut materials = vec![json!(
        { "name": "character", "pbrMetallicRoughness": { "baseColorFactor": [0.8, 0.78, 0.74, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.7 } }
    )];
    if scene.cage.is_some() {
        materials.push(json!({ "name": "cage", "alphaMode": "BLEND", "doubleSided": true,
            "pbrMetallicRoughness": { "baseColorFactor": [0.25, 0.55, 1.0, 0.18], "metallicFactor": 0.0, "roughnessFactor": 1.0 } }));
        materials.push(json!({ "name": "cage edges",
            "pbrMetallicRoughness": { "baseColorFactor": [0.1, 0.3, 0.9, 1.0], "metallicFactor": 0.0, "roughnessFactor": 1.0 } }));
    }
    let node_ids: Vec<usize> = (0..nodes.len()).collect();
    let doc = json!({
        "asset": { "version": "2.0", "generator": "CageLab Web" },
        "scene": 0,
        "scenes": [{ "name": scene.name, "nodes": node_ids }],
        "nodes": nodes,
        "meshes": meshes,
        "materials": materials,
        "animations": [{ "name": format!("{} ({})", scene.name, scene.interpolation.name()), "samplers": samplers, "channels": channels }],
        "accessors": b.accessors,
        "bufferViews": b.views,
        "buffers": [{ "byteLength": b.data.len() }],
    });
    Ok(glb_container(doc.to_string().into_bytes(), b.data))
}

fn check_keys(what: &str, keys: &[Vec<DVec3>], k: usize, n: usize) -> Result<(), AnimError> {
    if keys.len() != k {
        return Err(AnimError::invalid(format!("{} {what} poses for {k} keyframes", keys.len())));
    }
    for (i, p) in keys.iter().enumerate() {
        if p.len() != n {
            return Err(AnimError::invalid(format!("the {what} pose of keyframe {i} has {} vertices but the {what} has {n}", p.len())));
        }
        if p.iter().any(|v| !v.is_finite()) {
            return Err(AnimError::invalid(format!("the {what} pose of keyframe {i} has a coordinate that is not a finite number")));
        }
    }
    Ok(())
}

/// The unique undirected edges of the polygons, flat pairs (#E×2).
fn polygon_edges(polys: &[Vec<u32>]) -> Vec<u32> {
    let mut e: Vec<(u32, u32)> = polys
        .iter()
        .flat_map(|p| (0..p.len()).map(move |i| (p[i], p[(i + 1) % p.len()])))
        .filter(|(a, b)| a != b)
        .map(|(a, b)| (a.min(b), a.max(b)))
        .collect();
    e.sort_unstable();
    e.dedup();
    e.into_iter().flat_map(|(a, b)| [a, b]).collect()
}

const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;

#[derive(Default)]
struct Builder {
    data: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
}

struct Prim {
    attributes: Value,
    targets: Value,
}

impl Builder {
    fn view(&mut self, bytes: impl Iterator<Item = [u8; 4]>, target: Option<u32>) -> usize {
        while !self.data.len().is_multiple_of(4) {
            self.data.push(0);
        }
        let start = self.data.len();
        for b in bytes {
            self.data.extend_from_slice(&b);
        }
        let mut v = json!({ "buffer": 0, "byteOffset": start, "byteLength": self.data.len() - start });
        if let Some(t) = target {
            v["target"] = json!(t);
        }
        self.views.push(v);
        self.views.len() - 1
    }

    fn accessor_f32(&mut self, data: &[f32], ty: &str, target: Option<u32>, min_max: Option<(Value, Value)>) -> usize {
        let per = if ty == "VEC3" { 3 } else { 1 };
        let view = self.view(data.iter().map(|x| x.to_le_bytes()), target);
        let mut a = json!({ "bufferView": view, "componentType": 5126, "count": data.len() / per, "type": ty });
        if let Some((lo, hi)) = min_max {
            a["min"] = lo;
            a["max"] = hi;
        }
        self.accessors.push(a);
        self.accessors.len() - 1
    }

    /// VEC3 float with min/max taken from the stored f32 values (written as the exact f64 of each f32).
    fn vec3(&mut self, v: &[[f32; 3]]) -> usize {
        let mut lo = [f32::INFINITY; 3];
        let mut hi = [f32::NEG_INFINITY; 3];
        for p in v {
            for i in 0..3 {
                lo[i] = lo[i].min(p[i]);
                hi[i] = hi[i].max(p[i]);
            }
        }
        let flat: Vec<f32> = v.iter().flatten().copied().collect();
        let mm = |a: [f32; 3]| json!(a.map(|x| x as f64));
        self.accessor_f32(&flat, "VEC3", Some(ARRAY_BUFFER), Some((mm(lo), mm(hi))))
    }

    fn indices(&mut self, idx: &[u32]) -> usize {
        let view = self.view(idx.iter().map(|i| i.to_le_bytes()), Some(ELEMENT_ARRAY_BUFFER));
        self.accessors.push(json!({ "bufferView": view, "componentType": 5125, "count": idx.len(), "type": "SCALAR" }));
        self.accessors.len() - 1
    }

    /// Rest POSITION (+ NORMAL when `normals_of` gives the triangles) and one target per key:
    /// delta = key − rest as stored (so rest_f32 + delta_f32 is the key to f32 precision).
    fn morph_primitive(&mut self, rest: &[DVec3], keys: &[Vec<DVec3>], normals_of: Option<&Vec<[u32; 3]>>) -> Result<Prim, AnimError> {
        let base: Vec<[f32; 3]> = rest.iter().map(|p| p.as_vec3().to_array()).collect();
        let pos = self.vec3(&base);
        let normals = |p: &[DVec3], tris: &Vec<[u32; 3]>| -> Vec<[f32; 3]> {
            TriMesh::new(p.to_vec(), tris.clone())
                .vertex_normals()
                .iter()
                .map(|n| if *n == DVec3::ZERO { [0.0, 1.0, 0.0] } else { n.as_vec3().normalize().to_array() })
                .collect()
        };
        let base_n = normals_of.map(|t| normals(rest, t));
        let mut attributes = json!({ "POSITION": pos });
        if let Some(n) = &base_n {
            attributes["NORMAL"] = json!(self.accessor_f32(&n.iter().flatten().copied().collect::<Vec<_>>(), "VEC3", Some(ARRAY_BUFFER), None));
        }
        let mut targets = Vec::with_capacity(keys.len());
        for key in keys {
            let d: Vec<[f32; 3]> = key
                .iter()
                .zip(&base)
                .map(|(p, b)| [(p.x - b[0] as f64) as f32, (p.y - b[1] as f64) as f32, (p.z - b[2] as f64) as f32])
                .collect();
            let mut t = json!({ "POSITION": self.vec3(&d) });
            if let (Some(tris), Some(bn)) = (normals_of, &base_n) {
                let n = normals(key, tris);
                let dn: Vec<f32> = n.iter().zip(bn).flat_map(|(a, b)| [a[0] - b[0], a[1] - b[1], a[2] - b[2]]).collect();
                t["NORMAL"] = json!(self.accessor_f32(&dn, "VEC3", Some(ARRAY_BUFFER), None));
            }
            targets.push(t);
        }
        Ok(Prim { attributes, targets: Value::Array(targets) })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edges_are_unique_and_keep_polygons() {
        // Two quads sharing an edge: 7 unique edges, no diagonals.
        let e = polygon_edges(&[vec![0, 1, 2, 3], vec![1, 4, 5, 2]]);
        assert_eq!(e.len(), 14);
        assert!(!e.chunks(2).any(|p| p == [0, 2] || p == [1, 3]));
    }

    #[test]
    fn chunks_are_aligned() {
        let g = glb_container(b"{}".to_vec(), vec![1, 2, 3, 4, 5]);
        assert_eq!(g.len() % 4, 0);
        assert_eq!(u32::from_le_bytes(g[8..12].try_into().unwrap()) as usize, g.len());
        assert_eq!(u32::from_le_bytes(g[12..16].try_into().unwrap()), 4);
    }
}
