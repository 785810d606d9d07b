//! Shapes for tests, shared by the crates' test suites (a dev-dependency only; nothing here is
//! part of the app). Each builder returns a closed, outward-oriented [`TriMesh`].

pub mod polycube;

pub use polycube::{even, polycube};
