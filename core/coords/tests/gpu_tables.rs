//! The WebGPU bind's cage tables: the normalised frame and every per-face constant recomputed from
//! the cage itself (the shader's agreement with the CPU weights is checked in e2e/gpu-bind.spec.ts).

use cagelab_coords::gpu_tables::{gpu_tables, FACE_FLOATS};
use cagelab_coords::Cage;
use glam::DVec3;

fn data(name: &str) -> Cage {
    Cage::read_path(format!("{}/../../data/cages/{name}", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

#[test]
fn tables_hold_the_normalised_cage_and_its_face_constants() {
    for name in ["beast_cage.obj", "ogre_cage.obj", "beast_cage_poly.obj"] {
        let cage = data(name);
        let t = gpu_tables(&cage).unwrap();
        let (nv, nf) = (cage.num_vertices(), cage.num_triangles());
        assert_eq!((t.vertices.len(), t.triangles.len(), t.faces.len()), (8 * nv, 4 * nf, FACE_FLOATS * nf), "{name}");
        // hi + lo: the normalised position to ~1e-14.
        let v: Vec<DVec3> = t
            .vertices
            .chunks(8)
            .map(|c| DVec3::new(c[0] as f64 + c[4] as f64, c[1] as f64 + c[5] as f64, c[2] as f64 + c[6] as f64))
            .collect();
        // The frame: centred bounding box of unit diagonal, and back to the cage's units.
        let (lo, hi) = v.iter().fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(a, b), &p| (a.min(p), b.max(p)));
        assert!(((hi - lo).length() - 1.0).abs() < 1e-6 && (hi + lo).length() < 1e-6, "{name}: {lo:?} {hi:?}");
        for (p, q) in v.iter().zip(&cage.positions) {
            assert!((*p * t.diag + t.centre - *q).length() < 1e-13 * t.diag, "{name}");
        }
        let outward = cage.outward_triangles();
        for (f, tri) in t.triangles.chunks(4).enumerate() {
            assert_eq!([tri[0], tri[1], tri[2]], outward[f], "{name}: face {f}");
            let p = [0, 1, 2].map(|k| v[tri[k] as usize]);
            let c = &t.faces[f * FACE_FLOATS..(f + 1) * FACE_FLOATS];
            let g = |i: usize| DVec3::new(c[i] as f64, c[i + 1] as f64, c[i + 2] as f64);
            let cr = (p[1] - p[0]).cross(p[2] - p[0]);
            let tol = 1e-5;
            assert!((g(0) - cr.normalize()).length() < tol, "{name}: face {f} normal");
            assert!((c[3] as f64 - cr.length()).abs() < tol * cr.length().max(1e-3), "{name}: face {f} 2A");
            let centroid = (p[0] + p[1] + p[2]) / 3.0;
            for l in 0..3 {
                let (a, b) = (p[l], p[(l + 1) % 3]);
                let m = g(4 + 4 * l);
                assert!((c[7 + 4 * l] as f64 - (b - a).length()).abs() < tol, "{name}: face {f} edge {l} length");
                assert!((m.length() - 1.0).abs() < tol && m.dot(b - a).abs() < tol && m.dot(g(0)).abs() < tol);
                assert!(m.dot(a - centroid) > 0.0, "{name}: face {f} edge {l}: m does not point out of the face");
                // lb_k = ℓ_{k+1} / 2A.
                let lb = c[16 + l] as f64;
                let want = (p[(l + 2) % 3] - p[(l + 1) % 3]).length() / cr.length();
                assert!((lb - want).abs() < tol * want, "{name}: face {f} lb {l}: {lb} vs {want}");
            }
        }
    }
}

#[test]
fn an_open_cage_is_refused() {
    let cage = Cage::new(vec![DVec3::ZERO, DVec3::X, DVec3::Y], vec![vec![0, 1, 2]]).unwrap();
    let e = gpu_tables(&cage).err().expect("an open cage has no tables").to_string();
    assert!(e.contains("open"), "{e}");
}
