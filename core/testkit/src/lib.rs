//! Shapes for tests, shared by the crates' test suites (a dev-dependency only; nothing here is
//! part of the app). Each builder returns a closed, outward-oriented [`TriMesh`].

pub mod icosphere;
pub mod polycube;
pub mod shapes;

pub use icosphere::{icosphere, subdivide};
pub use polycube::{even, polycube};
pub use shapes::{cylinder, torus};
