//! Parse benchmarks: `cargo bench -p cagelab-mesh --bench parse`.
//! * armadillo (26k V / 52k F) OBJ from the shared data, through `read_path` (disk + parse + validate);
//! * the same mesh written in memory as binary PLY, binary STL and GLB, through `read_bytes`;
//! * a synthetic 200k-face OBJ (torus grid) built in memory, through `read_bytes`.

use cagelab_mesh::io::{self, Format};
use cagelab_mesh::{DVec3, TriMesh};
use criterion::{criterion_group, criterion_main, Criterion};

/// A (u,v) grid on a torus: `n`×`m` quads = 2·n·m triangles, closed genus 1.
fn torus(n: usize, m: usize) -> TriMesh {
    let mut positions = Vec::with_capacity(n * m);
    for i in 0..n {
        for j in 0..m {
            let (u, v) = (i as f64 / n as f64 * std::f64::consts::TAU, j as f64 / m as f64 * std::f64::consts::TAU);
            positions.push(DVec3::new((2.0 + v.cos()) * u.cos(), (2.0 + v.cos()) * u.sin(), v.sin()));
        }
    }
    let id = |i: usize, j: usize| ((i % n) * m + (j % m)) as u32;
    let mut triangles = Vec::with_capacity(2 * n * m);
    for i in 0..n {
        for j in 0..m {
            triangles.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            triangles.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    TriMesh::new(positions, triangles)
}

fn bench(c: &mut Criterion) {
    let arm = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/meshes/armadillo.obj");
    let mut g = c.benchmark_group("parse");
    g.sample_size(20);
    if std::path::Path::new(arm).exists() {
        g.bench_function("read_path armadillo.obj (52k F)", |b| b.iter(|| io::read_path(arm).unwrap()));
        let m = io::read_path(arm).unwrap();
        for (label, f) in [("ply binary", Format::Ply), ("stl binary", Format::Stl), ("glb", Format::Glb)] {
            let bytes = io::write_format(&m, f);
            g.bench_function(format!("read_bytes armadillo {label} (52k F)"), |b| {
                b.iter(|| io::read_bytes(&bytes, "x").unwrap())
            });
        }
    } else {
        panic!("test data missing: the test data is part of the repo (data/) armadillo");
    }
    let t = torus(400, 250);
    assert_eq!(t.num_faces(), 200_000);
    let obj = io::obj::write(&t);
    g.bench_function("read_bytes synthetic OBJ (200k F)", |b| {
        b.iter(|| io::read_bytes(obj.as_bytes(), "torus.obj").unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
