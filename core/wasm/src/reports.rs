//! The cage reports as they cross to the front end, as tsify types (web/pkg/cagelab_web.d.ts):
//! the validity report (core/cage/src/validity_json.rs, the CLI's `--report` fields) and the base
//! complex report (core/cage/src/report.rs). `mirror!` writes each from one field list: the struct
//! and a `From` that takes the core type apart with no `..`, so a field renamed, retyped or added
//! in core/cage breaks this crate's build, and one renamed here breaks the front end's. None
//! crosses as null (`missing_as_null`).

use cagelab_cage::report::BaseReport as CoreBase;
use cagelab_cage::symmetry::Plane;
use cagelab_cage::validity_json::ValidityJson;
use serde::Serialize;
use tsify_next::Tsify;

/// `mirror! { Name from Core { field: Type, …, field: Type => conversion, … } }`: the tsify struct
/// and `From<Core>`; a field without `=> f` is moved as it is. Comments inside are `//`: doc
/// comments passed through macro_rules reach tsify as raw strings and show as `r"…"` in the d.ts.
macro_rules! mirror {
    ($(#[$m:meta])* $name:ident from $core:ident { $($(#[$fm:meta])* $f:ident: $t:ty $(=> $conv:expr)?),* $(,)? }) => {
        $(#[$m])*
        #[derive(Tsify, Serialize, Clone, Debug)]
        #[tsify(into_wasm_abi, missing_as_null)]
        pub struct $name {
            $($(#[$fm])* pub $f: $t),*
        }
        impl From<$core> for $name {
            fn from(c: $core) -> Self {
                let $core { $($f),* } = c;
                Self { $($f: mirror!(@conv $f $($conv)?)),* }
            }
        }
    };
    (@conv $f:ident) => { $f };
    (@conv $f:ident $conv:expr) => { ($conv)($f) };
}

mirror! {
    // Every figure of a validity report (offender lists capped at `lists_capped_at`, counts exact).
    ValidityReport from ValidityJson {
        valid: bool,
        // One line per failed condition (empty when valid).
        problems: Vec<String>,
        closed: bool,
        manifold: bool,
        oriented: bool,
        outward: bool,
        genus: Option<i64>,
        expected_genus: Option<i64>,
        components: usize,
        cage_vertices: usize,
        cage_polygons: usize,
        cage_triangles: usize,
        degenerate_triangles: Vec<u32>,
        self_intersecting_pairs: usize,
        // Cage triangle pairs (i < j) that meet.
        self_intersections: Vec<[u32; 2]>,
        self_intersecting_polygons: Vec<u32>,
        mesh_crossing_pairs: usize,
        triangles_crossing_mesh: Vec<u32>,
        polygons_crossing_mesh: Vec<u32>,
        vertices_outside: usize,
        // Mesh vertices outside the cage.
        outside: Vec<u32>,
        vertices_too_close: usize,
        // Mesh vertices inside but closer than the clearance.
        too_close: Vec<u32>,
        lists_capped_at: usize,
        // Required clearance (absolute) and the smallest mesh-vertex-to-cage distance (None: none found).
        clearance: f64,
        min_clearance: Option<f64>,
        // |volume(cage)| / |volume(mesh)| (None when not finite).
        volume_ratio: Option<f64>,
        // Cage-vertex-to-mesh distances / mesh diagonal.
        mean_distance: f64,
        max_distance: f64,
        symmetry_error: Option<f64>,
        mesh_diagonal: f64,
        mesh_vertices: usize,
        mesh_faces: usize,
    }
}

/// A reflection plane n·x = offset (n unit).
#[derive(Tsify, Serialize, Clone, Copy, Debug)]
pub struct PlaneValue {
    pub normal: [f64; 3],
    pub offset: f64,
}

mirror! {
    // Figures of one base complex run (the Cage generation panel's Generate).
    BaseReport from CoreBase {
        sides: usize,
        // Control nodes = bending nodes used + leaves + added middles; one section each.
        control_nodes: usize,
        bending_nodes: usize,
        leaves: usize,
        middle_sections: usize,
        sections: usize,
        branches: usize,
        branching_nodes: usize,
        steiner_added: usize,
        steiner_removed: usize,
        vertices: usize,
        faces: usize,
        triangles: usize,
        quads: usize,
        ngons: usize,
        genus: i64,
        skeleton_cycles: i64,
        components: usize,
        traces: usize,
        traces_reached: usize,
        // The best reflection plane found (auto mode), its error (mean distance / diag), whether used.
        symmetry_plane: Option<PlaneValue> => |p: Option<Plane>| p.map(|p| PlaneValue { normal: p.normal.to_array(), offset: p.offset }),
        symmetry_error: Option<f64>,
        symmetry_used: bool,
        sections_paired: usize,
        sections_self_symmetric: usize,
        symmetry_residual: f64,
        // (stage, milliseconds).
        stage_ms: Vec<(String, f64)>,
        warnings: Vec<String>,
    }
}
