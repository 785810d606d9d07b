//! Helpers shared by the query test suites: shared-mesh loading and a small deterministic RNG.
#![allow(dead_code)] // each test binary uses a subset

use cagelab_mesh::{io, DVec3, TriMesh};

/// A shared mesh from `data/meshes` (in the repo); a missing file fails the test.
pub fn load(name: &str) -> Option<TriMesh> {
    let path = format!("{}/../../data/meshes/{name}.obj", env!("CARGO_MANIFEST_DIR"));
    if !std::path::Path::new(&path).exists() {
        panic!("test data missing ({path}); the test data is part of the repo (data/)");
    }
    Some(io::read_path(&path).expect("shared mesh reads"))
}

/// xorshift64: deterministic, seedable, no dependency.
pub struct Rng(pub u64);
impl Rng {
    /// Uniform in [0, 1).
    pub fn f(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in the unit cube [0, 1)³.
    pub fn v(&mut self) -> DVec3 {
        DVec3::new(self.f(), self.f(), self.f())
    }
    /// Uniform unit direction (rejection sampling in the ball).
    pub fn dir(&mut self) -> DVec3 {
        loop {
            let d = self.v() * 2.0 - 1.0;
            if d.length_squared() > 1e-4 && d.length_squared() <= 1.0 {
                return d.normalize();
            }
        }
    }
}
