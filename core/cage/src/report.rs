//! The base-complex report: counts, symmetry, per-stage times, warnings (for the CLI's
//! `--report`, the app's panel, and the benchmark).

use crate::symmetry::Plane;

/// Figures of one [`crate::base_complex`] run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BaseReport {
    pub sides: usize,
    /// Control nodes = bending nodes used + leaves + added middles; one section each.
    pub control_nodes: usize,
    pub bending_nodes: usize,
    pub leaves: usize,
    pub middle_sections: usize,
    pub sections: usize,
    pub branches: usize,
    pub branching_nodes: usize,
    pub steiner_added: usize,
    pub steiner_removed: usize,
    pub vertices: usize,
    /// Polygons, and how many are triangles / quads / larger.
    pub faces: usize,
    pub triangles: usize,
    pub quads: usize,
    pub ngons: usize,
    /// Genus of the cage and the number of independent cycles of the skeleton (they must agree).
    pub genus: i64,
    pub skeleton_cycles: i64,
    pub components: usize,
    /// Seeds traced and how many reached the skin, over all sections.
    pub traces: usize,
    pub traces_reached: usize,
    /// The best reflection plane found (auto mode) and its error (mean distance / diag), and
    /// whether it was under the threshold and used.
    pub symmetry_plane: Option<Plane>,
    pub symmetry_error: Option<f64>,
    pub symmetry_used: bool,
    pub sections_paired: usize,
    pub sections_self_symmetric: usize,
    /// Largest distance between a vertex and its mirror's reflection / diag (0 when symmetric).
    pub symmetry_residual: f64,
    /// (stage, milliseconds); NaN where no clock exists (wasm: the caller times the call).
    pub stage_ms: Vec<(String, f64)>,
    pub warnings: Vec<String>,
}

impl BaseReport {
    /// JSON object text (no dependency; numbers as Rust prints them, NaN as null).
    pub fn to_json(&self) -> String {
        let num = |x: f64| if x.is_finite() { format!("{x}") } else { "null".into() };
        let esc = |s: &str| s.replace('\\', "\\\\").replace('"', "\\\"");
        let plane = match &self.symmetry_plane {
            Some(p) => format!(
                "{{\"normal\": [{}, {}, {}], \"offset\": {}}}",
                num(p.normal.x),
                num(p.normal.y),
                num(p.normal.z),
                num(p.offset)
            ),
            None => "null".into(),
        };
        let stages: Vec<String> = self.stage_ms.iter().map(|(s, t)| format!("\"{}\": {}", esc(s), num(*t))).collect();
        let warns: Vec<String> = self.warnings.iter().map(|w| format!("\"{}\"", esc(w))).collect();
        format!(
            "{{\n  \"stage\": \"base\",\n  \"sides\": {},\n  \"control_nodes\": {},\n  \"bending_nodes\": {},\n  \"leaves\": {},\n  \
             \"middle_sections\": {},\n  \"sections\": {},\n  \"branches\": {},\n  \"branching_nodes\": {},\n  \
             \"steiner_added\": {},\n  \"steiner_removed\": {},\n  \"vertices\": {},\n  \"faces\": {},\n  \"triangles\": {},\n  \
             \"quads\": {},\n  \"ngons\": {},\n  \"genus\": {},\n  \"skeleton_cycles\": {},\n  \"components\": {},\n  \
             \"traces\": {},\n  \"traces_reached\": {},\n  \"symmetry_plane\": {},\n  \"symmetry_error\": {},\n  \
             \"symmetry_used\": {},\n  \"sections_paired\": {},\n  \"sections_self_symmetric\": {},\n  \
             \"symmetry_residual\": {},\n  \"stage_ms\": {{{}}},\n  \"warnings\": [{}]\n}}\n",
            self.sides,
            self.control_nodes,
            self.bending_nodes,
            self.leaves,
            self.middle_sections,
            self.sections,
            self.branches,
            self.branching_nodes,
            self.steiner_added,
            self.steiner_removed,
            self.vertices,
            self.faces,
            self.triangles,
            self.quads,
            self.ngons,
            self.genus,
            self.skeleton_cycles,
            self.components,
            self.traces,
            self.traces_reached,
            plane,
            self.symmetry_error.map_or("null".into(), num),
            self.symmetry_used,
            self.sections_paired,
            self.sections_self_symmetric,
            num(self.symmetry_residual),
            stages.join(", "),
            warns.join(", ")
        )
    }
}

/// Milliseconds on a monotonic clock (native); NaN on wasm, where std has no clock.
pub fn now_ms() -> f64 {
    #[cfg(not(target_arch = "wasm32"))]
    {
        use std::sync::OnceLock;
        static T0: OnceLock<std::time::Instant> = OnceLock::new();
        T0.get_or_init(std::time::Instant::now).elapsed().as_secs_f64() * 1e3
    }
    #[cfg(target_arch = "wasm32")]
    {
        f64::NAN
    }
}
