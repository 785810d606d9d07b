//! Shapes for tests, shared by the crates' test suites (a dev-dependency only; nothing here is
//! part of the app). Each builder returns a closed, outward-oriented [`TriMesh`].

pub mod icosphere;
pub mod polycube;
pub mod shapes;
pub mod tips;

pub use icosphere::{icosphere, subdivide};
pub use polycube::{even, polycube};

pub mod budget;
pub mod fuzz;

/// The unit cube [0, 1]³ as a cage of six quads: #8 positions and polygons (outward).
pub fn cube_cage() -> (Vec<glam::DVec3>, Vec<Vec<u32>>) {
    let c = (0..8).map(|i| glam::DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64)).collect();
    let f = vec![vec![0, 2, 3, 1], vec![4, 5, 7, 6], vec![0, 1, 5, 4], vec![2, 6, 7, 3], vec![0, 4, 6, 2], vec![1, 3, 7, 5]];
    (c, f)
}
pub use shapes::{cylinder, torus};
