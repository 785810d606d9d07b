#![allow(dead_code)]
//! Shared test helpers: a small deterministic RNG, random star-shaped cages, shared data paths.

use cagelab_coords::Cage;
use glam::DVec3;

pub struct Rng(u64);
impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed.wrapping_mul(0x9E3779B97F4A7C15) | 1)
    }
    pub fn next_u64(&mut self) -> u64 {
        // xorshift64*
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545F4914F6CDD1D)
    }
    /// Uniform in [0, 1).
    pub fn f(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.f()
    }
    pub fn unit(&mut self) -> DVec3 {
        loop {
            let v = DVec3::new(self.range(-1.0, 1.0), self.range(-1.0, 1.0), self.range(-1.0, 1.0));
            let l = v.length();
            if l > 0.1 && l <= 1.0 {
                return v / l;
            }
        }
    }
    pub fn below(&mut self, n: usize) -> usize {
        (self.f() * n as f64) as usize % n
    }
}

/// Icosahedron subdivided `level` times, projected on the unit sphere (outward CCW faces).
pub fn icosphere(level: usize) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let m = cagelab_testkit::icosphere(level as u32);
    (m.positions, m.triangles)
}

/// A random star-shaped cage (w.r.t. the origin): icosphere vertices with random radii in [0.5, 1.5].
pub fn star_cage(rng: &mut Rng, level: usize) -> Cage {
    let (v, f) = icosphere(level);
    let v: Vec<DVec3> = v.iter().map(|p| *p * rng.range(0.5, 1.5)).collect();
    Cage::new(v, f.iter().map(|t| t.to_vec()).collect()).unwrap()
}

/// Random points strictly inside a cage star-shaped w.r.t. the origin: a fraction < 1 of a random
/// surface point.
pub fn star_points(rng: &mut Rng, cage: &Cage, n: usize) -> Vec<DVec3> {
    (0..n)
        .map(|_| {
            let t = cage.triangles[rng.below(cage.triangles.len())];
            let (mut a, mut b) = (rng.f(), rng.f());
            if a + b > 1.0 {
                a = 1.0 - a;
                b = 1.0 - b;
            }
            let [p0, p1, p2] = t.map(|i| cage.positions[i as usize]);
            let s = p0 + (p1 - p0) * a + (p2 - p0) * b;
            s * rng.range(0.02, 0.98)
        })
        .collect()
}

pub fn shared(rel: &str) -> Option<std::path::PathBuf> {
    let p = std::path::PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/")).join(rel);
    if p.exists() {
        Some(p)
    } else {
        panic!("test data {rel} missing; the test data is part of the repo (data/)");
    }
}

/// Max over rows of |Σ_i w_i − 1| and |Σ_i w_i v_i − x| (first `nc` columns are vertex weights).
pub fn unity_and_precision(w: &[f64], cols: usize, cage_pos: &[DVec3], pts: &[DVec3]) -> (f64, f64) {
    let mut e1: f64 = 0.0;
    let mut e2: f64 = 0.0;
    for (r, x) in pts.iter().enumerate() {
        let row = &w[r * cols..r * cols + cage_pos.len()];
        let s: f64 = row.iter().sum();
        let p: DVec3 = row.iter().zip(cage_pos).map(|(w, v)| *v * *w).sum();
        assert!(row.iter().all(|w| w.is_finite()), "non-finite weight at row {r} (x = {x:?})");
        e1 = e1.max((s - 1.0).abs());
        e2 = e2.max((p - *x).length());
    }
    (e1, e2)
}

/// Integrates over every cage triangle with the Dunavant degree-5 7-point rule on an m×m regular split:
/// calls `f(face, [b0,b1,b2] barycentric, point, unit normal, weight·area)` for each sample.
pub fn surface_quadrature(cage: &Cage, m: usize, mut f: impl FnMut(usize, [f64; 3], DVec3, DVec3, f64)) {
    const R: [(f64, f64, f64, f64); 7] = [
        (1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0, 0.225),
        (0.059715871789770, 0.470142064105115, 0.470142064105115, 0.132394152788506),
        (0.470142064105115, 0.059715871789770, 0.470142064105115, 0.132394152788506),
        (0.470142064105115, 0.470142064105115, 0.059715871789770, 0.132394152788506),
        (0.797426985353087, 0.101286507323456, 0.101286507323456, 0.125939180544827),
        (0.101286507323456, 0.797426985353087, 0.101286507323456, 0.125939180544827),
        (0.101286507323456, 0.101286507323456, 0.797426985353087, 0.125939180544827),
    ];
    for (fi, t) in cage.triangles.iter().enumerate() {
        let [a, b, c] = t.map(|i| cage.positions[i as usize]);
        let n2 = (b - a).cross(c - a);
        let sub_area = n2.length() / 2.0 / (m * m) as f64;
        let nrm = n2.normalize();
        let h = 1.0 / m as f64;
        let mut tri = |q: [(f64, f64); 3]| {
            for &(r0, r1, r2, wt) in &R {
                let s = r0 * q[0].0 + r1 * q[1].0 + r2 * q[2].0;
                let tt = r0 * q[0].1 + r1 * q[1].1 + r2 * q[2].1;
                let p = a + (b - a) * s + (c - a) * tt;
                f(fi, [1.0 - s - tt, s, tt], p, nrm, wt * sub_area);
            }
        };
        for i in 0..m {
            for j in 0..m - i {
                let (s, tt) = (i as f64 * h, j as f64 * h);
                tri([(s, tt), (s + h, tt), (s, tt + h)]);
                if i + j + 1 < m {
                    tri([(s + h, tt), (s + h, tt + h), (s, tt + h)]);
                }
            }
        }
    }
}

/// Points exactly on a random triangle of `cage`: [inside the face, on its first edge, its third corner].
pub fn points_on_cage(rng: &mut Rng, cage: &Cage) -> [DVec3; 3] {
    let t = cage.triangles[rng.below(cage.triangles.len())];
    let [p0, p1, p2] = t.map(|i| cage.positions[i as usize]);
    let (mut a, mut b) = (rng.f(), rng.f());
    if a + b > 1.0 {
        a = 1.0 - a;
        b = 1.0 - b;
    }
    let face = p0 + (p1 - p0) * a + (p2 - p0) * b;
    [face, p0 + (p1 - p0) * rng.f(), p2]
}

pub fn octahedron() -> Cage {
    Cage::new(
        vec![DVec3::X, -DVec3::X, DVec3::Y, -DVec3::Y, DVec3::Z, -DVec3::Z],
        vec![vec![0, 2, 4], vec![2, 1, 4], vec![1, 3, 4], vec![3, 0, 4], vec![2, 0, 5], vec![1, 2, 5], vec![3, 1, 5], vec![0, 3, 5]],
    )
    .unwrap()
}

pub fn tetrahedron() -> Cage {
    Cage::new(
        vec![DVec3::new(0.1, -0.2, 0.0), DVec3::new(1.3, 0.1, 0.05), DVec3::new(0.2, 1.1, -0.1), DVec3::new(0.3, 0.2, 1.2)],
        vec![vec![0, 2, 1], vec![0, 1, 3], vec![0, 3, 2], vec![1, 2, 3]],
    )
    .unwrap()
}

/// A random rotation (unit quaternion from 4 normals-ish).
pub fn random_rotation(rng: &mut Rng) -> glam::DMat3 {
    let q = glam::DQuat::from_xyzw(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)).normalize();
    glam::DMat3::from_quat(q)
}

/// A cube [−1,1]³ of six quads (outward), corners moved by up to `jitter` so the quads are not planar.
pub fn quad_cube(rng: &mut Rng, jitter: f64) -> Cage {
    let mut v = Vec::new();
    for k in 0..8 {
        let c = DVec3::new(if k & 1 != 0 { 1.0 } else { -1.0 }, if k & 2 != 0 { 1.0 } else { -1.0 }, if k & 4 != 0 { 1.0 } else { -1.0 });
        v.push(c + DVec3::new(rng.range(-jitter, jitter), rng.range(-jitter, jitter), rng.range(-jitter, jitter)));
    }
    let f = vec![vec![0, 2, 3, 1], vec![4, 5, 7, 6], vec![0, 1, 5, 4], vec![2, 6, 7, 3], vec![0, 4, 6, 2], vec![1, 3, 7, 5]];
    let cage = Cage::new(v, f).unwrap();
    assert!(cage.signed_volume() > 0.0);
    cage
}
