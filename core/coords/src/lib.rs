//! Cage-based deformation for CageLab (thesis ch. 5): cages, Mean Value and Green coordinates,
//! deformation, weight files, enclosure checks.
//!
//! * [`cage`] — a cage as loaded (polygons, for drawing/saving) plus its fan triangulation (for computing).
//! * [`mvc`] — Mean Value Coordinates (Ju, Schaefer, Warren 2005): `mvc_reference` (scalar baseline) and
//!   the optimised `mvc` / `mvc_rows` (blocked, autovectorised; row ranges for a worker pool).
//! * [`green`] — Green Coordinates (Lipman, Levin, Cohen-Or 2008): φ per cage vertex, ψ per cage face
//!   (`green_reference`: the paper's algorithm, scalar; `green` / `green_rows`: closed forms, f64x2).
//! * [`qmvc`] — Mean Value Coordinates for quad + triangle cages (Thiery, Memari, Boubekeur 2018),
//!   quads as bilinear patches.
//! * [`harmonic`] — Harmonic Coordinates (Joshi et al. 2007) on the guiding field's embedded-boundary grid.
//! * [`gpu_tables`] — flat f32 tables of a cage for the WebGPU compute-shader bind (MVC, Green).
//! * [`layout`] — weight matrices row-major f64 (the core's) or column-major f32 (the viewer's).
//! * [`deform`] — deformed points from weights and a deformed cage (f64, and a fast f32 path).
//! * [`weights_file`] — the CageLab text format for weights.
//! * [`enclosure`] — how many character vertices lie outside the cage.
//!
//! Build the wasm module with `RUSTFLAGS="-C target-feature=+simd128"` so the MVC and Green kernels use
//! f64x2 (for MVC 4× over the scalar reference in wasm instead of ~2.7×).
//!
//! Weight matrices are row-major `Vec<f64>`: one row per point, one column per cage vertex
//! (Green: #C φ columns then #F ψ columns; MVC, QMVC, harmonic: #C columns).

pub mod cage;
pub mod deform;
pub mod enclosure;
pub mod error;
pub mod gpu_tables;
pub mod green;
pub mod harmonic;
mod lanes;
pub mod layout;
pub mod mvc;
pub mod qmvc;
mod rows;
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
    /// Mean Value Coordinates with quads as bilinear patches: #C columns.
    Qmvc,
    /// Harmonic coordinates: #C columns.
    Harmonic,
}

impl CoordsKind {
    /// Every kind, in menu order.
    pub const ALL: [CoordsKind; 4] = [CoordsKind::Mvc, CoordsKind::Green, CoordsKind::Qmvc, CoordsKind::Harmonic];

    /// Parse `mvc` / `green` / `qmvc` / `harmonic` (case-insensitive).
    pub fn parse(s: &str) -> Option<CoordsKind> {
        match s.to_ascii_lowercase().as_str() {
            "mvc" | "mean-value" => Some(CoordsKind::Mvc),
            "green" | "gc" => Some(CoordsKind::Green),
            "qmvc" => Some(CoordsKind::Qmvc),
            "harmonic" | "hc" => Some(CoordsKind::Harmonic),
            _ => None,
        }
    }
    /// The lowercase name `parse` accepts.
    pub fn id(self) -> &'static str {
        match self {
            CoordsKind::Mvc => "mvc",
            CoordsKind::Green => "green",
            CoordsKind::Qmvc => "qmvc",
            CoordsKind::Harmonic => "harmonic",
        }
    }
    /// Columns of the weight matrix for a cage with `nv` vertices and `nf` triangles.
    pub fn columns(self, nv: usize, nf: usize) -> usize {
        match self {
            CoordsKind::Mvc | CoordsKind::Qmvc | CoordsKind::Harmonic => nv,
            CoordsKind::Green => nv + nf,
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            CoordsKind::Mvc => "MVC",
            CoordsKind::Green => "Green",
            CoordsKind::Qmvc => "QMVC",
            CoordsKind::Harmonic => "Harmonic",
        }
    }
}

/// Weights of `kind` for the rows `rows` of `points` (P: #P×3): #rows × `kind.columns(..)` row-major.
/// (Harmonic coordinates solve on the whole cage for any row range: split them by columns, not rows.)
pub fn bind_rows(
    kind: CoordsKind,
    cage: &Cage,
    points: &[DVec3],
    rows: std::ops::Range<usize>,
    progress: &mut dyn FnMut(f64),
) -> Result<Vec<f64>, CoordsError> {
    match kind {
        CoordsKind::Mvc => mvc::mvc_rows(cage, points, rows, progress),
        CoordsKind::Green => green::green_rows(cage, points, rows, progress),
        CoordsKind::Qmvc => qmvc::qmvc_rows(cage, points, rows, progress),
        CoordsKind::Harmonic => {
            rows::check_rows(points.len(), &rows)?;
            harmonic::harmonic(cage, &points[rows], progress)
        }
    }
}

/// Weights of `kind` for all `points`: #P × `kind.columns(..)` row-major.
pub fn bind(kind: CoordsKind, cage: &Cage, points: &[DVec3], progress: &mut dyn FnMut(f64)) -> Result<Vec<f64>, CoordsError> {
    bind_rows(kind, cage, points, 0..points.len(), progress)
}

/// Weights of `kind` for the rows `rows` of `points`, column-major f32 (cols × #rows), the layout the
/// viewer deforms with: written a tile of rows at a time (no f64 matrix is held, except for harmonic
/// coordinates, which solve for every row at once).
pub fn bind_rows_columns(
    kind: CoordsKind,
    cage: &Cage,
    points: &[DVec3],
    rows: std::ops::Range<usize>,
    progress: &mut dyn FnMut(f64),
) -> Result<Vec<f32>, CoordsError> {
    rows::check_rows(points.len(), &rows)?;
    let n = rows.len();
    let cols = kind.columns(cage.num_vertices(), cage.num_triangles());
    let mut wt = vec![0f32; n * cols];
    let out = layout::Out::Columns(&mut wt);
    match kind {
        CoordsKind::Mvc => mvc::mvc_into(cage, points, rows, out, progress)?,
        CoordsKind::Green => green::green_into(cage, points, rows, out, progress)?,
        CoordsKind::Qmvc => qmvc::qmvc_into(cage, points, rows, out, progress)?,
        CoordsKind::Harmonic => return Ok(layout::to_columns_f32(&bind_rows(kind, cage, points, rows, progress)?, n, cols)),
    }
    Ok(wt)
}
