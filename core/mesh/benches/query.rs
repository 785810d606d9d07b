//! Spatial query speed on the armadillo (52k faces): BVH build, 100k closest points (uniform in
//! the bbox and near the surface), 100k `closest_point_within`, 100k fast winding numbers
//! (and the O(F) exact sum on 100 points for comparison), 100k rays.
//!
//! `cargo bench -p cagelab-mesh --bench query`

use cagelab_mesh::query::{naive, MeshQuery};
use cagelab_mesh::{io, DVec3, TriMesh};
use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};

const N: usize = 100_000;

fn load() -> Option<TriMesh> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/meshes/armadillo.obj");
    if !std::path::Path::new(path).exists() {
        panic!("test data missing ({path}); the test data is part of the repo (data/)");
    }
    Some(io::read_path(path).expect("armadillo reads"))
}

struct Rng(u64);
impl Rng {
    fn f(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn v(&mut self) -> DVec3 {
        DVec3::new(self.f(), self.f(), self.f())
    }
}

fn bench(c: &mut Criterion) {
    let Some(m) = load() else { return };
    let (lo, hi) = m.bbox();
    let e = hi - lo;
    let diag = e.length();
    let mut rng = Rng(0x853c49e6748fea9b);
    let uniform: Vec<DVec3> = (0..N).map(|_| lo - 0.1 * e + 1.2 * e * rng.v()).collect();
    let near: Vec<DVec3> = (0..N)
        .map(|_| {
            let f = (rng.f() * m.num_faces() as f64) as usize % m.num_faces();
            let [a, b, c] = m.tri(f);
            (a + b + c) / 3.0 + (rng.v() * 2.0 - 1.0) * 0.01 * diag
        })
        .collect();
    let dirs: Vec<DVec3> = (0..N).map(|_| (rng.v() * 2.0 - 1.0).normalize_or(DVec3::X)).collect();

    let mut g = c.benchmark_group("armadillo");
    g.sample_size(10);
    g.bench_function("build BVH", |b| b.iter(|| MeshQuery::new(black_box(&m))));
    g.bench_function("build BVH + winding data", |b| {
        b.iter(|| {
            let q = MeshQuery::new(black_box(&m));
            q.prepare_winding();
            q
        })
    });
    let q = MeshQuery::new(&m);
    q.prepare_winding();
    g.throughput(Throughput::Elements(N as u64));
    g.bench_function("closest_point 100k uniform", |b| {
        b.iter(|| uniform.iter().map(|&p| q.distance(p)).sum::<f64>())
    });
    g.bench_function("closest_point 100k near surface", |b| {
        b.iter(|| near.iter().map(|&p| q.distance(p)).sum::<f64>())
    });
    g.bench_function("closest_point_within(1% diag) 100k uniform", |b| {
        b.iter(|| uniform.iter().filter(|&&p| q.closest_point_within(p, 0.01 * diag).is_some()).count())
    });
    g.bench_function("winding_number 100k uniform (beta 2)", |b| {
        b.iter(|| q.winding_numbers(&uniform).iter().sum::<f64>())
    });
    g.bench_function("winding_number 100k near surface (beta 2)", |b| {
        b.iter(|| q.winding_numbers(&near).iter().sum::<f64>())
    });
    let q3 = MeshQuery::new(&m).with_beta(3.0);
    q3.prepare_winding();
    g.bench_function("winding_number 100k uniform (beta 3)", |b| {
        b.iter(|| q3.winding_numbers(&uniform).iter().sum::<f64>())
    });
    g.bench_function("ray_hit 100k uniform", |b| {
        b.iter(|| uniform.iter().zip(&dirs).filter(|(&o, &d)| q.ray_hit(o, d, f64::INFINITY).is_some()).count())
    });
    g.throughput(Throughput::Elements(100));
    g.bench_function("winding_number 100 fast", |b| {
        b.iter(|| uniform[..100].iter().map(|&p| q.winding_number(p)).sum::<f64>())
    });
    g.bench_function("winding_number 100 naive", |b| {
        b.iter(|| uniform[..100].iter().map(|&p| naive::winding_number(&m, p)).sum::<f64>())
    });
    g.bench_function("closest_point 100 naive", |b| {
        b.iter(|| uniform[..100].iter().map(|&p| naive::closest_point(&m, p).distance).sum::<f64>())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
