//! Quadric decimation: the proxy has at most the target face count, stays a closed, oriented
//! 2-manifold of the same genus, and stays close to the original (Hausdorff-type distances
//! measured both ways with the BVH).

mod common;

use cagelab_cage::pipeline::{auto_cage, AutoOptions};
use cagelab_cage::proxy::decimate;
use cagelab_mesh::query::MeshQuery;
use cagelab_mesh::topology;
use cagelab_mesh::DVec3;

fn data(rel: &str) -> String {
    format!("{}/../../data/{rel}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn decimated_meshes_keep_topology_and_shape() {
    for (name, target) in [("beast", 10_000), ("armadillo", 5_000), ("cow", 5_000), ("elephant", 3000)] {
        let mesh = cagelab_mesh::io::read_path(data(&format!("meshes/{name}.obj"))).unwrap();
        let t0 = std::time::Instant::now();
        let p = decimate(&mesh, target);
        let secs = t0.elapsed().as_secs_f64();
        let (a, b) = (topology::analyze(&mesh), topology::analyze(&p));
        assert!(p.num_faces() <= target, "{name}: {} faces", p.num_faces());
        assert!(p.num_faces() > target * 9 / 10, "{name}: stopped early at {}", p.num_faces());
        assert!(b.closed && b.manifold && b.oriented, "{name}: {b:?}");
        assert_eq!(a.genus, b.genus, "{name}");
        assert_eq!(b.degenerate_faces, 0);
        let diag = mesh.bbox_diagonal();
        let (qm, qp) = (MeshQuery::new(&mesh), MeshQuery::new(&p));
        let d1 = p.positions.iter().map(|&x| qm.distance(x)).fold(0.0, f64::max) / diag;
        let d2 = mesh.positions.iter().map(|&x| qp.distance(x)).fold(0.0, f64::max) / diag;
        let vol = p.signed_volume() / mesh.signed_volume();
        println!("{name}: {} → {} faces in {secs:.2} s, max distance {d1:.4} / {d2:.4} of the diagonal, volume ×{vol:.4}", mesh.num_faces(), p.num_faces());
        assert!(d1 < 0.01 && d2 < 0.03, "{name}: {d1} {d2}");
        assert!((vol - 1.0).abs() < 0.02, "{name}: volume ×{vol}");
    }
    // Below the target: unchanged.
    let m = cagelab_testkit::icosphere(2);
    assert_eq!(decimate(&m, 10_000), m);
}

/// Above the proxy threshold the skeleton, field and base complex come from the proxy, but the
/// cage is inflated against and checked on the FULL mesh: the report counts the full mesh's
/// vertices and faces, and an independent brute-force winding number (plain solid-angle sums
/// over the cage's triangles) finds every full-mesh vertex inside.
#[test]
fn proxy_cage_is_checked_against_the_full_mesh() {
    // horse subdivided once (midpoint: the same surface, 4 × 4,796 faces), proxy at 8,000 faces
    let mesh = cagelab_testkit::subdivide(&common::load("horse"));
    let opts = AutoOptions { proxy_faces: 8000, ..Default::default() };
    let a = auto_cage(&mesh, &opts, &mut |_, _| {}, &|| false).unwrap();
    let proxy = a.proxy_faces.expect("a mesh above the threshold goes through the proxy");
    assert!(proxy <= 8000, "proxy of {proxy} faces");
    let r = &a.report;
    assert_eq!((r.mesh_vertices, r.mesh_faces), (mesh.num_vertices(), mesh.num_faces()));
    assert!(r.valid, "{:?}", r.problems);
    let tris: Vec<[DVec3; 3]> =
        a.cage.triangles.iter().map(|t| t.map(|i| a.cage.positions[i as usize])).collect();
    let outside = mesh.positions.iter().filter(|&&p| common::winding(&tris, p) <= 0.5).count();
    assert_eq!(outside, 0, "full-mesh vertices outside the proxy-built cage");
    println!(
        "horse ×4: {} faces, proxy {proxy}, cage {} vertices, volume ratio {:.3}, path {}",
        mesh.num_faces(),
        a.cage.num_vertices(),
        r.volume_ratio,
        a.path.describe()
    );
}
