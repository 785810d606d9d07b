//! glTF skin joints → skeleton tree, positions from node world transforms.

use cagelab_skeleton::{gltf_skin, io, tree};
use glam::DVec3;

// root (not a joint) translated by (0,1,0) → hip (joint) → knee (+0,-1,0 after a 90° turn about z)
// → foot; a second chain hip → spine. Joint order in the skin: knee, hip, foot, spine.
const GLTF: &str = r#"{
  "asset": {"version": "2.0"},
  "scenes": [{"nodes": [0]}], "scene": 0,
  "nodes": [
    {"name": "root", "translation": [0, 1, 0], "children": [1]},
    {"name": "hip", "translation": [1, 0, 0], "children": [2, 4]},
    {"name": "knee", "rotation": [0, 0, 0.7071067811865476, 0.7071067811865476], "translation": [0, -1, 0], "children": [3]},
    {"name": "foot", "translation": [0, -1, 0]},
    {"name": "spine", "translation": [0, 2, 0]}
  ],
  "skins": [{"joints": [2, 1, 3, 4]}]
}"#;

#[test]
fn joints_hierarchy_and_bind_positions() {
    let s = io::read_str(GLTF, "rig.gltf").unwrap();
    let close = |a: DVec3, b: DVec3| (a - b).length() < 1e-6;
    // hip at root·(1,0,0) = (1,1,0); knee (1,0,0); foot: knee rotated 90° about z, so local
    // (0,-1,0) maps to (1,0,0): foot at (2,0,0); spine (1,3,0)
    assert!(close(s.nodes[0], DVec3::new(1.0, 0.0, 0.0)), "{:?}", s.nodes);
    assert!(close(s.nodes[1], DVec3::new(1.0, 1.0, 0.0)));
    assert!(close(s.nodes[2], DVec3::new(2.0, 0.0, 0.0)), "{:?}", s.nodes[2]);
    assert!(close(s.nodes[3], DVec3::new(1.0, 3.0, 0.0)));
    let mut e = s.edges.clone();
    e.sort();
    assert_eq!(e, vec![[0, 2], [1, 0], [1, 3]]);
    tree::check_tree(&s).unwrap();
}

#[test]
fn bad_gltf_gives_clear_errors() {
    let no_skin = r#"{"asset": {"version": "2.0"}, "nodes": [{}]}"#;
    assert!(gltf_skin::read(no_skin.as_bytes()).unwrap_err().to_string().contains("no skin"));
    assert!(gltf_skin::read(b"not json").unwrap_err().to_string().contains("glTF"));
}

#[test]
fn cycles_where_a_tree_is_required() {
    let s = cagelab_skeleton::tgf::read("1 0 0 0\n2 1 0 0\n3 0 1 0\n#\n1 2\n2 3\n3 1\n#\n").unwrap();
    let e = tree::check_tree(&s).unwrap_err().to_string();
    assert!(e.contains("cycle"), "{e}");
    let two = cagelab_skeleton::tgf::read("1 0 0 0\n2 1 0 0\n3 0 1 0\n#\n1 2\n#\n").unwrap();
    assert!(tree::check_tree(&two).unwrap_err().to_string().contains("not connected"));
    let dup = cagelab_skeleton::tgf::read("1 0 0 0\n2 1 0 0\n#\n1 2\n2 1\n#\n").unwrap();
    assert!(tree::check_tree(&dup).unwrap_err().to_string().contains("cycle"));
    // every shared rig is a tree rooted at joint 1
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/skeletons");
    for name in ["animal", "arm", "cheburashka", "cow", "elephant"] {
        if let Ok(s) = io::read_path(format!("{dir}/{name}.tgf")) {
            let p = tree::parents(&s, 0).unwrap();
            assert_eq!(p.iter().filter(|x| x.is_none()).count(), 1);
        }
    }
}

/// A GLB whose skin has inverse bind matrices: bind positions come from them, not from the
/// (posed) node transforms.
#[test]
fn glb_inverse_bind_matrices_give_the_bind_pose() {
    let binds = [DVec3::new(1.0, 2.0, 3.0), DVec3::new(1.0, 5.0, 3.0)];
    let mut bin = Vec::new();
    for b in binds {
        let m = glam::Mat4::from_translation(-b.as_vec3());
        for v in m.to_cols_array() {
            bin.extend_from_slice(&v.to_le_bytes());
        }
    }
    let json = format!(
        r#"{{"asset":{{"version":"2.0"}},"buffers":[{{"byteLength":{n}}}],
        "bufferViews":[{{"buffer":0,"byteLength":{n}}}],
        "accessors":[{{"bufferView":0,"componentType":5126,"count":2,"type":"MAT4"}}],
        "nodes":[{{"translation":[0,0,0],"children":[1]}},{{"translation":[0,0,7]}}],
        "skins":[{{"joints":[0,1],"inverseBindMatrices":0}}]}}"#,
        n = bin.len()
    );
    let mut j = json.into_bytes();
    while j.len() % 4 != 0 {
        j.push(b' ');
    }
    let total = 12 + 8 + j.len() + 8 + bin.len();
    let mut glb = Vec::new();
    glb.extend_from_slice(b"glTF");
    glb.extend_from_slice(&2u32.to_le_bytes());
    glb.extend_from_slice(&(total as u32).to_le_bytes());
    glb.extend_from_slice(&(j.len() as u32).to_le_bytes());
    glb.extend_from_slice(&0x4E4F_534Au32.to_le_bytes());
    glb.extend_from_slice(&j);
    glb.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    glb.extend_from_slice(&0x004E_4942u32.to_le_bytes());
    glb.extend_from_slice(&bin);
    let s = io::read_bytes(&glb, "rig.glb").unwrap();
    assert_eq!(s.edges, vec![[0, 1]]);
    for (p, b) in s.nodes.iter().zip(binds) {
        assert!((*p - b).length() < 1e-5, "{p} vs {b}");
    }
    // sniffed without an extension
    assert_eq!(io::read_bytes(&glb, "noext").unwrap().nodes.len(), 2);
}
