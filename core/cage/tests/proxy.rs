//! Quadric decimation: the proxy has at most the target face count, stays a closed, oriented
//! 2-manifold of the same genus, and stays close to the original (Hausdorff-type distances
//! measured both ways with the BVH).

use cagelab_cage::proxy::decimate;
use cagelab_mesh::query::MeshQuery;
use cagelab_mesh::topology;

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
