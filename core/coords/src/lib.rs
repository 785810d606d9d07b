//! Cage-based deformation for CageLab (thesis ch. 5): cages, Mean Value and Green coordinates,
//! deformation, weight files, enclosure checks.
//!
//! * [`cage`] — a cage as loaded (polygons, for drawing/saving) plus its fan triangulation (for computing).
//! * [`mvc`] — Mean Value Coordinates (Ju, Schaefer, Warren 2005): `mvc_reference` (scalar baseline) and
//!   the optimised `mvc` / `mvc_rows` (blocked, autovectorised; row ranges for a worker pool).
//! * [`green`] — Green Coordinates (Lipman, Levin, Cohen-Or 2008): φ per cage vertex, ψ per cage face.
//! * [`deform`] — deformed points from weights and a deformed cage (f64, and a fast f32 path).
//! * [`weights_file`] — the CageLab text format for weights.
//! * [`enclosure`] — how many character vertices lie outside the cage.
//!
//! Build the wasm module with `RUSTFLAGS="-C target-feature=+simd128"` so the MVC kernel uses f64x2
//! (4× over the scalar reference in wasm instead of ~2.7×).
//!
//! Weight matrices are row-major `Vec<f64>`: one row per point, one column per cage vertex
//! (Green: #C φ columns then #F ψ columns).

pub mod cage;
pub mod deform;
pub mod enclosure;
pub mod error;
pub mod green;
mod lanes;
pub mod mvc;
pub mod weights_file;

pub use cage::Cage;
pub use error::CoordsError;
pub use glam::DVec3;

/// Which coordinates a weight matrix holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CoordsKind {
    /// Mean Value Coordinates: #C columns.
    Mvc,
    /// Green Coordinates: #C φ columns then #F ψ columns.
    Green,
}

impl CoordsKind {
    /// Parse `mvc` / `green` (case-insensitive).
    pub fn parse(s: &str) -> Option<CoordsKind> {
        match s.to_ascii_lowercase().as_str() {
            "mvc" | "mean-value" => Some(CoordsKind::Mvc),
            "green" | "gc" => Some(CoordsKind::Green),
            _ => None,
        }
    }
    /// Columns of the weight matrix for a cage with `nv` vertices and `nf` triangles.
    pub fn columns(self, nv: usize, nf: usize) -> usize {
        match self {
            CoordsKind::Mvc => nv,
            CoordsKind::Green => nv + nf,
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            CoordsKind::Mvc => "MVC",
            CoordsKind::Green => "Green",
        }
    }
}
