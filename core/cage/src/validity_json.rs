//! The validity report as it is written out: the CLI's `--report` JSON and the app's report
//! (core/wasm/src/cage_valid.rs takes its fields from this struct, so a renamed field breaks the
//! front end's build). Offender lists are cut at [`JSON_LIST_CAP`]; their counts are exact.

use crate::validity::{ValidityReport, JSON_LIST_CAP};
use serde::Serialize;

/// Every figure of a [`ValidityReport`], serialisable; non-finite figures are None.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ValidityJson {
    pub valid: bool,
    pub problems: Vec<String>,
    pub closed: bool,
    pub manifold: bool,
    pub oriented: bool,
    pub outward: bool,
    pub genus: Option<i64>,
    pub expected_genus: Option<i64>,
    pub components: usize,
    pub cage_vertices: usize,
    pub cage_polygons: usize,
    pub cage_triangles: usize,
    pub degenerate_triangles: Vec<u32>,
    pub self_intersecting_pairs: usize,
    pub self_intersections: Vec<[u32; 2]>,
    pub self_intersecting_polygons: Vec<u32>,
    pub mesh_crossing_pairs: usize,
    pub triangles_crossing_mesh: Vec<u32>,
    pub polygons_crossing_mesh: Vec<u32>,
    pub vertices_outside: usize,
    pub outside: Vec<u32>,
    pub vertices_too_close: usize,
    pub too_close: Vec<u32>,
    pub lists_capped_at: usize,
    pub clearance: f64,
    pub min_clearance: Option<f64>,
    pub volume_ratio: Option<f64>,
    pub mean_distance: f64,
    pub max_distance: f64,
    pub symmetry_error: Option<f64>,
    pub mesh_diagonal: f64,
    pub mesh_vertices: usize,
    pub mesh_faces: usize,
}

impl ValidityReport {
    /// The report as written out (offender lists capped).
    pub fn json(&self) -> ValidityJson {
        fn cap<T: Clone>(l: &[T]) -> Vec<T> {
            l[..l.len().min(JSON_LIST_CAP)].to_vec()
        }
        let finite = |x: f64| x.is_finite().then_some(x);
        ValidityJson {
            valid: self.valid,
            problems: self.problems.clone(),
            closed: self.closed,
            manifold: self.manifold,
            oriented: self.oriented,
            outward: self.outward,
            genus: self.genus,
            expected_genus: self.expected_genus,
            components: self.components,
            cage_vertices: self.cage_vertices,
            cage_polygons: self.cage_polygons,
            cage_triangles: self.cage_triangles,
            degenerate_triangles: cap(&self.degenerate_triangles),
            self_intersecting_pairs: self.self_intersections.len(),
            self_intersections: cap(&self.self_intersections),
            self_intersecting_polygons: cap(&self.self_intersecting_polygons),
            mesh_crossing_pairs: self.mesh_crossing_pairs,
            triangles_crossing_mesh: cap(&self.triangles_crossing_mesh),
            polygons_crossing_mesh: cap(&self.polygons_crossing_mesh),
            vertices_outside: self.outside.len(),
            outside: cap(&self.outside),
            vertices_too_close: self.too_close.len(),
            too_close: cap(&self.too_close),
            lists_capped_at: JSON_LIST_CAP,
            clearance: self.clearance,
            min_clearance: finite(self.min_clearance),
            volume_ratio: finite(self.volume_ratio),
            mean_distance: self.mean_distance,
            max_distance: self.max_distance,
            symmetry_error: self.symmetry_error,
            mesh_diagonal: self.mesh_diagonal,
            mesh_vertices: self.mesh_vertices,
            mesh_faces: self.mesh_faces,
        }
    }

    /// Every figure as a JSON value, for the CLI report.
    pub fn to_json(&self) -> serde_json::Value {
        // Plain fields only (no map with non-string keys), so serialising cannot fail.
        serde_json::to_value(self.json()).expect("a validity report serialises")
    }
}
