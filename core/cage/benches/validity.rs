//! Validity report timings (prints figures; native, single thread): the shared beast cage
//! (300 triangles) on the beast (56,772 faces), goal ≤ 100 ms. The mesh's BVH is built once per
//! mesh (the app keeps it), so the report time excludes it; it is printed separately.
//! `cargo bench -p cagelab-cage --bench validity`. Best of several runs (the machine may be shared).

use cagelab_cage::validity::{check, ValidityOptions};
use cagelab_cage::Cage;
use cagelab_mesh::query::MeshQuery;
use std::time::Instant;

fn best<T>(runs: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut best = f64::INFINITY;
    let mut out = None;
    for _ in 0..runs {
        let t = Instant::now();
        let r = f();
        best = best.min(t.elapsed().as_secs_f64() * 1e3);
        out = Some(r);
    }
    (best, out.unwrap())
}

fn main() {
    let data = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/");
    for name in ["beast", "ogre"] {
        let mesh = cagelab_mesh::io::read_path(format!("{data}meshes/{name}.obj")).expect("test data is in the repo (data/)");
        let cage = Cage::read_path(format!("{data}cages/{name}_cage.obj")).unwrap();
        let (t_bvh, q) = best(3, || {
            let q = MeshQuery::new(&mesh);
            q.prepare_winding();
            q
        });
        let (t, r) = best(7, || check(&cage, &q, &ValidityOptions::default()));
        // Parts: self-intersections (cage BVH), cage/mesh contacts (mesh BVH), winding + distance.
        let (t_self, _) = best(7, || cagelab_cage::validity::self_intersections(&cage, None));
        let (t_cross, _) = best(7, || cagelab_cage::validity::mesh_crossings(&cage, &q, None));
        let cq = MeshQuery::new(&cage.trimesh());
        let (t_wn, _) = best(7, || cagelab_cage::validity::winding_numbers(&cage, &cq, &mesh.positions));
        println!("  parts: self {t_self:.1} ms, crossings {t_cross:.1} ms, winding numbers {t_wn:.1} ms");
        println!(
            "{name}: cage {} triangles, mesh {} faces: report {t:.1} ms (mesh BVH {t_bvh:.1} ms, once per mesh); {}",
            cage.num_triangles(),
            mesh.num_faces(),
            if r.valid { "VALID" } else { "INVALID" }
        );
    }
}
