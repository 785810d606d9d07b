//! Hostile inputs (issue 15): small crafted files that made a reader or the step after it loop,
//! allocate or run far out of proportion to their size. Each runs in-process under a time and
//! memory budget far above what the fixed code needs (the figures are printed), so a regression
//! fails here instead of hanging the app.

#[path = "../../testkit/src/budget.rs"]
mod budget;

use base64::Engine as _;
use budget::{within, PeakAlloc};
use cagelab_mesh::{io, topology, DVec3, TriMesh};
use std::time::Duration;

#[global_allocator]
static A: PeakAlloc = PeakAlloc;

const MB: usize = 1 << 20;

fn secs(s: f64) -> Duration {
    Duration::from_secs_f64(s)
}

/// A PLY whose first element has no properties and `count` items, then a valid triangle.
fn ply_with_empty_element(count: &str) -> Vec<u8> {
    format!(
        "ply\nformat ascii 1.0\nelement junk {count}\nelement vertex 3\nproperty float x\nproperty float y\n\
         property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n\
         0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"
    )
    .into_bytes()
}

#[test]
fn ply_element_without_properties_costs_nothing_whatever_its_count() {
    // 4e9 items took 4.4 s (an empty loop per item); 2^64 - 1 never ended.
    for count in ["4000000000", "18446744073709551615"] {
        let bytes = ply_with_empty_element(count);
        let (m, c) = within(&format!("PLY junk element of {count}"), secs(0.5), MB, || io::read_bytes(&bytes, "a.ply"));
        let m = m.expect("the junk element holds no data, the mesh after it is valid");
        assert_eq!((m.num_vertices(), m.num_faces()), (3, 1));
        println!("PLY element of {count} empty items: {c}");
    }
    // The same for binary data: zero bytes per item.
    let mut b = ply_with_empty_element("18446744073709551615");
    let s = String::from_utf8(b.clone()).unwrap().replace("format ascii", "format binary_little_endian");
    let head = s.split_inclusive("end_header\n").next().unwrap().to_string();
    b = head.into_bytes();
    for v in [[0f32, 0., 0.], [1., 0., 0.], [0., 1., 0.]] {
        v.iter().for_each(|x| b.extend_from_slice(&x.to_le_bytes()));
    }
    b.push(3);
    [0i32, 1, 2].iter().for_each(|i| b.extend_from_slice(&i.to_le_bytes()));
    let (m, _) = within("binary PLY junk element", secs(0.5), MB, || io::read_bytes(&b, "a.ply"));
    assert_eq!(m.unwrap().num_faces(), 1);
}

/// Non-manifold vertices counted the slow, obvious way (every pair of faces around a vertex),
/// as an independent check on small meshes.
fn nonmanifold_vertices_naive(m: &TriMesh) -> usize {
    let mut bad = 0;
    for v in 0..m.num_vertices() as u32 {
        let fan: Vec<[u32; 3]> = m.triangles.iter().copied().filter(|t| t.contains(&v)).collect();
        if fan.len() <= 1 {
            continue;
        }
        let mut uf = cagelab_mesh::union_find::UnionFind::new(fan.len());
        for i in 0..fan.len() {
            for j in i + 1..fan.len() {
                if fan[i].iter().any(|&a| a != v && fan[j].contains(&a)) {
                    uf.union(i, j);
                }
            }
        }
        if (0..fan.len()).filter(|&i| uf.find(i) == i).count() > 1 {
            bad += 1;
        }
    }
    bad
}

/// A closed cone: apex 0, base centre 1, `n` rim vertices; 2n faces, the apex in n of them.
fn cone(n: u32, apex: DVec3) -> TriMesh {
    let mut p = vec![apex, DVec3::ZERO];
    for k in 0..n {
        let a = std::f64::consts::TAU * k as f64 / n as f64;
        p.push(DVec3::new(a.cos(), a.sin(), 0.0));
    }
    let mut t = Vec::new();
    for k in 0..n {
        let (a, b) = (2 + k, 2 + (k + 1) % n);
        t.push([0, a, b]);
        t.push([1, b, a]);
    }
    TriMesh::new(p, t)
}

#[test]
fn topology_is_linear_in_the_valence_of_a_vertex() {
    // A valid closed cone whose apex has 60k faces (took ~6 s: every pair of faces compared).
    let m = cone(60_000, DVec3::Z);
    let (t, c) = within("cone with a 60k-face apex", secs(2.0), 64 * MB, || topology::analyze(&m));
    assert!(t.closed && t.manifold && t.oriented, "{t:?}");
    assert_eq!((t.nonmanifold_vertices, t.genus), (0, Some(0)));
    println!("analyze, cone apex of valence 60000: {c}");
    // 100k copies of one triangle: every vertex has 100k faces, all one fan (through the shared edges).
    let m = TriMesh::new(vec![DVec3::ZERO, DVec3::X, DVec3::Y], vec![[0, 1, 2]; 100_000]);
    let (t, c) = within("100k copies of a triangle", secs(2.0), 64 * MB, || topology::analyze(&m));
    assert_eq!((t.nonmanifold_edges, t.nonmanifold_vertices), (3, 0));
    println!("analyze, 100k copies of one triangle: {c}");
    // One STL facet with 100k corners (fan-triangulated: corner 0 is in every triangle).
    let mut stl = String::from("solid big\nfacet normal 0 0 1\nouter loop\n");
    for k in 0..100_000 {
        let a = std::f64::consts::TAU * k as f64 / 100_000.0;
        stl.push_str(&format!("vertex {} {} 0\n", a.cos(), a.sin()));
    }
    stl.push_str("endloop\nendfacet\nendsolid big\n");
    let m = io::read_bytes(stl.as_bytes(), "big.stl").unwrap();
    let (t, c) = within("STL facet with 100k vertices", secs(2.0), 64 * MB, || topology::analyze(&m));
    assert_eq!((t.faces, t.boundary_edges, t.nonmanifold_vertices), (99_998, 100_000, 0));
    println!("analyze, one STL facet of 100k vertices: {c}");
}

#[test]
fn nonmanifold_vertex_count_matches_the_pairwise_definition() {
    // Two cones sharing their apex (a bow tie at vertex 0): exactly one non-manifold vertex.
    let a = cone(12, DVec3::Z);
    let b = cone(9, DVec3::Z);
    let mut m = a.clone();
    let off = m.positions.len() as u32;
    m.positions.extend(b.positions[1..].iter().map(|p| DVec3::new(p.x, p.y, 2.0 - p.z)));
    let map = |i: u32| if i == 0 { 0 } else { off + i - 1 };
    m.triangles.extend(b.triangles.iter().map(|t| [map(t[0]), map(t[2]), map(t[1])]));
    assert_eq!(topology::analyze(&m).nonmanifold_vertices, 1);
    assert_eq!(nonmanifold_vertices_naive(&m), 1);
    // Random small soups, with repeated and degenerate faces: the fast count equals the definition.
    let mut s = 0x1234_5678_9abc_def0u64;
    let mut next = |n: u32| {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s % n as u64) as u32
    };
    for _ in 0..300 {
        let nv = 3 + next(9);
        let nf = 1 + next(20);
        let p = (0..nv).map(|i| DVec3::new(i as f64, (i * i) as f64, (i % 3) as f64)).collect();
        let t = (0..nf).map(|_| [next(nv), next(nv), next(nv)]).collect();
        let m = TriMesh::new(p, t);
        assert_eq!(topology::analyze(&m).nonmanifold_vertices, nonmanifold_vertices_naive(&m), "{:?}", m.triangles);
    }
}

/// A `.gltf` whose one mesh is a strip of `nv` vertices, under a chain of `levels` nodes where
/// each node lists the next twice as a child: the mesh is instanced 2^levels times.
fn gltf_doubling_chain(nv: usize, levels: usize) -> Vec<u8> {
    let mut bin = Vec::new();
    for i in 0..nv {
        for c in [i as f32, (i % 2) as f32, 0.0] {
            bin.extend_from_slice(&c.to_le_bytes());
        }
    }
    let nt = nv - 2;
    for i in 0..nt as u32 {
        for k in [i, i + 1, i + 2] {
            bin.extend_from_slice(&k.to_le_bytes());
        }
    }
    let uri = base64::engine::general_purpose::STANDARD.encode(&bin);
    let mut nodes: Vec<String> = (0..levels).map(|i| format!(r#"{{"children":[{0},{0}]}}"#, i + 1)).collect();
    nodes.push(r#"{"mesh":0}"#.into());
    format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{}],
        "meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"indices":1}}]}}],
        "accessors":[{{"bufferView":0,"componentType":5126,"count":{nv},"type":"VEC3","min":[0,0,0],"max":[{},1,0]}},
                     {{"bufferView":1,"componentType":5125,"count":{},"type":"SCALAR"}}],
        "bufferViews":[{{"buffer":0,"byteOffset":0,"byteLength":{}}},{{"buffer":0,"byteOffset":{},"byteLength":{}}}],
        "buffers":[{{"byteLength":{},"uri":"data:application/octet-stream;base64,{uri}"}}]}}"#,
        nodes.join(","),
        nv - 1,
        3 * nt,
        12 * nv,
        12 * nv,
        12 * nt,
        bin.len()
    )
    .into_bytes()
}

#[test]
fn gltf_instancing_is_bounded_by_the_vertices_it_makes() {
    // 5000 vertices instanced 2^11 times = 10M vertices (over 1 GB before the bound); 2^19 times
    // (the fuzzed case: 4.7 GB from a 48 KB file).
    for levels in [11, 19] {
        let g = gltf_doubling_chain(5000, levels);
        let (r, c) = within(&format!("glTF instanced 2^{levels} times"), secs(2.0), 32 * MB, || io::read_bytes(&g, "a.gltf"));
        let e = r.expect_err("too many instanced vertices").to_string();
        assert!(e.contains("instanc"), "{e}");
        println!("glTF, {} KB, mesh instanced 2^{levels} times: {c}: {e}", g.len() / 1024);
    }
    // Instancing within the bound still works: 2^4 copies of the strip, welded into one.
    let g = gltf_doubling_chain(50, 4);
    let m = io::read_bytes(&g, "a.gltf").unwrap();
    assert_eq!((m.num_vertices(), m.num_faces()), (50, 16 * 48));
}

#[test]
fn gltf_node_listing_itself_many_times_is_bounded() {
    // Node 0 lists itself 20,000 times: each visit pushed 20,000 entries until the depth limit
    // (256 levels: 5M entries, about 0.8 GB); the visit limit did not see them.
    let kids = vec!["0"; 20_000].join(",");
    let g = format!(r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{{"children":[{kids}]}}]}}"#);
    let (r, c) = within("glTF self-listing node", secs(2.0), 64 * MB, || io::read_bytes(g.as_bytes(), "a.gltf"));
    let e = r.expect_err("the node graph is refused").to_string();
    assert!(e.contains("node"), "{e}");
    println!("glTF, a node listing itself 20000 times: {c}: {e}");
}
