//! The viewer's cage: the cage shown (rest and posed), the weights the character is deformed with,
//! the weight view and the cage overlay (lines and handle spheres).

use super::Viewer;
use crate::cage_arg::CageArrays;
use cagelab_coords::CoordsKind;
use cagelab_edit::cage_view::{interleave_with_normals, CageView};
use wasm_bindgen::prelude::*;

#[wasm_bindgen]
impl Viewer {
    /// Show a cage (its rest positions, polygon sizes and indices). Replaces any previous cage (and
    /// its binding). Errors leave the previous cage.
    #[wasm_bindgen(js_name = setCage)]
    pub fn set_cage(&mut self, cage: &CageArrays) -> Result<(), JsError> {
        let cage = cage.to_cage()?;
        self.cage = Some(CageView::new(cage));
        // No highlight until the panel gives the new cage's report.
        self.clear_offenders();
        self.update_cage_overlay();
        Ok(())
    }

    #[wasm_bindgen(js_name = clearCage)]
    pub fn clear_cage(&mut self) {
        self.cage = None;
        self.clear_offenders();
        self.update_cage_overlay();
        self.show_rest_character();
        self.skel_follow_pose();
    }

    /// Bind weights (`kind` "mvc" | "green"; `wt` column-major cols × rows f32).
    #[wasm_bindgen(js_name = setWeights)]
    pub fn set_weights(&mut self, kind: &str, rows: usize, cols: usize, wt: Vec<f32>) -> Result<(), JsError> {
        let kind = CoordsKind::parse(kind).ok_or_else(|| JsError::new("unknown coordinates"))?;
        let nv = self.rest_vertices.len() / 6;
        let c = self.cage.as_mut().ok_or_else(|| JsError::new("no cage is loaded"))?;
        c.bind(kind, rows, cols, wt, nv).map_err(|e| JsError::new(&e))?;
        self.sync_deform_path();
        self.redeform();
        self.update_weight_view();
        self.skel_follow_pose();
        self.update_offender_pose();
        Ok(())
    }

    /// "No coords": the cage can be edited without deforming the character.
    #[wasm_bindgen(js_name = clearWeights)]
    pub fn clear_weights(&mut self) {
        if let Some(c) = self.cage.as_mut() {
            c.bound = None;
        }
        self.show_rest_character();
        self.update_weight_view();
        self.skel_follow_pose();
        self.update_offender_pose();
    }

    /// Rest cage positions (#C×3), e.g. to bind in the worker.
    #[wasm_bindgen(js_name = cageRestPositions)]
    pub fn cage_rest_positions(&self) -> Vec<f64> {
        self.cage.as_ref().map(|c| c.cage.positions.iter().flat_map(|p| p.to_array()).collect()).unwrap_or_default()
    }

    /// Make the posed cage the rest cage (Rebind after editing with no coordinates).
    #[wasm_bindgen(js_name = rebaseCage)]
    pub fn rebase_cage(&mut self) -> Result<(), JsError> {
        if let Some(c) = self.cage.as_mut() {
            c.rebase().map_err(|e| JsError::new(&e))?;
        }
        self.show_rest_character();
        self.skel_follow_pose();
        Ok(())
    }

    /// Colour the character by the summed weight of the selected handles (active coordinates).
    #[wasm_bindgen(js_name = setShowWeights)]
    pub fn set_show_weights(&mut self, on: bool) {
        self.show_weights = on;
        self.update_weight_view();
    }

    /// [min, max] of the weight view's values (empty when the view is off or unbound).
    #[wasm_bindgen(js_name = weightRange)]
    pub fn weight_range(&self) -> Vec<f32> {
        match self.weight_values() {
            Some(v) if self.show_weights => {
                let lo = v.iter().copied().fold(f32::INFINITY, f32::min);
                let hi = v.iter().copied().fold(f32::NEG_INFINITY, f32::max);
                vec![lo, hi]
            }
            _ => Vec::new(),
        }
    }

    #[wasm_bindgen(js_name = setHandleSize)]
    pub fn set_handle_size(&mut self, frac: f32) {
        self.handle_frac = frac.clamp(0.0005, 0.1);
        self.update_cage_overlay();
    }

    #[wasm_bindgen(js_name = setShowCage)]
    pub fn set_show_cage(&mut self, on: bool) {
        self.show_cage = on;
        self.update_cage_overlay();
        self.update_offender_layers();
    }
}

impl Viewer {
    /// Per-vertex sum of the selected handles' columns (Green: φ columns), or None when unbound.
    pub(super) fn weight_values(&self) -> Option<Vec<f32>> {
        let c = self.cage.as_ref()?;
        let (_, d) = c.bound.as_ref()?;
        let mut v = vec![0f32; d.rows()];
        for (i, &s) in c.pose.selected.iter().enumerate() {
            if s {
                for (a, w) in v.iter_mut().zip(d.column(i)) {
                    *a += *w;
                }
            }
        }
        Some(v)
    }

    pub(super) fn update_weight_view(&mut self) {
        // Only when shown: with many handles selected the sum costs #V × selected per edit.
        match self.show_weights.then(|| self.weight_values()).flatten() {
            Some(v) => {
                let m = v.iter().fold(0f32, |m, x| m.max(x.abs()));
                self.gpu.set_scalars(&v);
                self.style.weight_scale = if m > 0.0 { 1.0 / m } else { 1.0 };
            }
            None => self.style.weight_scale = 0.0,
        }
    }

    pub(super) fn update_cage_overlay(&mut self) {
        self.update_weight_view();
        match (&self.cage, self.show_cage) {
            (Some(c), true) => {
                let r = (c.bbox_diagonal() as f32 * self.handle_frac).max(1e-9);
                self.gpu.set_lines("cage", &c.line_vertices(), &c.edges);
                self.gpu.set_spheres("handles", &c.sphere_instances(r));
            }
            _ => {
                self.gpu.set_lines("cage", &[], &[]);
                self.gpu.set_spheres("handles", &[]);
            }
        }
        self.update_offender_pose();
    }

    pub(crate) fn redeform(&mut self) {
        if self.redeform_gpu() {
            return;
        }
        let Some(c) = self.cage.as_mut() else { return };
        if let Some(Ok(pos)) = c.deformed_incremental() {
            let v = interleave_with_normals(pos, &self.triangles);
            self.gpu.update_vertices(&v);
        }
    }
}
