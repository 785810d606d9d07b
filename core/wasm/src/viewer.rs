//! The viewer: camera + renderer on the page's canvas. The front end forwards input to these
//! methods and asks for a frame when something changed; it never computes geometry itself.

use cagelab_coords::CoordsKind;
use cagelab_render::{gpu::Gpu, style, Camera, Shading, Style};
use glam::{DVec3, Vec3};
use wasm_bindgen::prelude::*;

use crate::cage_arg::CageArrays;
use cagelab_edit::cage_view::{interleave_with_normals, CageView};
use cagelab_edit::posing::{drag_rotation, drag_translation, SelectOp};

mod skel_bindings;
mod validity_bindings;

#[wasm_bindgen]
pub struct Viewer {
    pub(crate) gpu: Gpu,
    camera: Camera,
    style: Style,
    bbox: Option<(Vec3, Vec3)>,
    saved: Option<Camera>,
    /// The character as given (#V×6 rest vertices, #F×3 triangles), to re-shade deformed poses.
    rest_vertices: Vec<f32>,
    pub(crate) triangles: Vec<u32>,
    pub(crate) cage: Option<CageView>,
    /// Weight view on/off.
    show_weights: bool,
    /// Handle sphere radius as a fraction of the cage's bbox diagonal.
    handle_frac: f32,
    show_cage: bool,
    /// The Skeleton edit tool (see `skel_bindings`).
    skel_ui: skel_bindings::SkelUi,
    /// The GPU holds the bound weights and deforms (see viewer_gpu); `force_cpu` is a test hook.
    pub(crate) gpu_deform: bool,
    pub(crate) force_cpu: bool,
    /// The drawn slice's triangles (#N×6 vertices, #T×3 indices) and its axis, to tell a press on
    /// the slice inside the skin from one on the empty part of its plane.
    slice_tris: Option<(Vec<f32>, Vec<u32>, usize)>,
    /// The skeleton's drawn points bound to the cage, so it is drawn posed with the character.
    skel_pose: cagelab_edit::skeleton_pose::PointBinding,
    /// The current cage's validity offenders, drawn red (see `validity_bindings`).
    offenders: cagelab_edit::validity_view::Offenders,
    show_offenders: bool,
    /// The dots' sphere instances at rest, and their coordinates to draw them posed.
    offender_dots: Vec<f32>,
    offender_binding: cagelab_edit::skeleton_pose::PointBinding,
    /// Section polygons drawn by `setSectionPreview` (for tests and the panel).
    preview_sections: usize,
}

/// Create a viewer on `canvas` (drawing buffer w×h device pixels).
#[wasm_bindgen(js_name = createViewer)]
pub async fn create_viewer(canvas: web_sys::HtmlCanvasElement, w: u32, h: u32) -> Result<Viewer, JsError> {
    let gpu = Gpu::new(canvas, w, h).await.map_err(|e| JsError::new(&e))?;
    Ok(Viewer {
        gpu,
        camera: Camera::default(),
        style: Style::default(),
        bbox: None,
        saved: None,
        rest_vertices: Vec::new(),
        triangles: Vec::new(),
        cage: None,
        handle_frac: 0.005,
        show_cage: true,
        show_weights: false,
        skel_ui: Default::default(),
        gpu_deform: false,
        force_cpu: false,
        skel_pose: Default::default(),
        slice_tris: None,
        offenders: Default::default(),
        show_offenders: true,
        offender_dots: Vec::new(),
        offender_binding: Default::default(),
        preview_sections: 0,
    })
}

#[wasm_bindgen]
impl Viewer {
    /// "WebGPU" or "WebGL2".
    pub fn backend(&self) -> String {
        self.gpu.backend().to_string()
    }

    pub fn resize(&mut self, w: u32, h: u32) {
        self.gpu.resize(w, h);
    }

    /// Show a mesh: `vertices` #V×6 (position, normal), `triangles` #F×3, `edges` #E×2,
    /// `bbox` [minx, miny, minz, maxx, maxy, maxz]. `frame`: re-centre the camera on it.
    #[wasm_bindgen(js_name = setMesh)]
    pub fn set_mesh(&mut self, vertices: &[f32], triangles: &[u32], edges: &[u32], bbox: &[f32], frame: bool) {
        self.gpu.set_mesh(vertices, triangles, edges);
        self.rest_vertices = vertices.to_vec();
        self.triangles = triangles.to_vec();
        // A new character invalidates any binding to the old one.
        if let Some(c) = self.cage.as_mut() {
            c.bound = None;
        }
        // The offenders' vertex indices were the old character's.
        self.clear_offenders();
        if bbox.len() == 6 {
            let b = (Vec3::new(bbox[0], bbox[1], bbox[2]), Vec3::new(bbox[3], bbox[4], bbox[5]));
            self.bbox = Some(b);
            if frame {
                self.camera.reset_view(b.0, b.1, self.aspect());
            }
        }
    }

    #[wasm_bindgen(js_name = clearMesh)]
    pub fn clear_mesh(&mut self) {
        self.gpu.clear_mesh();
        self.bbox = None;
        self.rest_vertices.clear();
        self.triangles.clear();
    }

    // ---- skeleton ----

    /// Show a skeleton through the character (x-ray): `nodes` #N×3, `edges` #E×2, `valences`
    /// #N (leaf = 1 green, branching ≥ 3 yellow), `bending` #B×3 bending nodes (magenta).
    #[wasm_bindgen(js_name = setSkeleton)]
    pub fn set_skeleton(&mut self, nodes: &[f64], edges: &[u32], valences: &[u32], bending: &[f64]) -> Result<(), JsError> {
        let n = nodes.len() / 3;
        if nodes.len() % 3 != 0 || valences.len() != n || edges.iter().any(|&e| e as usize >= n) || bending.len() % 3 != 0 {
            return Err(JsError::new("skeleton arrays do not match"));
        }
        let line = [0.98f32, 0.55, 0.05];
        let v: Vec<f32> = nodes.chunks_exact(3).flat_map(|p| [p[0] as f32, p[1] as f32, p[2] as f32, line[0], line[1], line[2]]).collect();
        self.gpu.set_lines("xray-skeleton", &v, edges);
        let diag = self.bbox.map_or(1.0, |(lo, hi)| (hi - lo).length());
        let r = diag * 0.004;
        let mut inst = Vec::new();
        for (i, p) in nodes.chunks_exact(3).enumerate() {
            let c = match valences[i] {
                1 => [0.05f32, 0.8, 0.1],
                0 | 2 => continue,
                _ => [0.95, 0.85, 0.05],
            };
            inst.extend_from_slice(&[p[0] as f32, p[1] as f32, p[2] as f32, r, c[0], c[1], c[2], 0.0]);
        }
        for p in bending.chunks_exact(3) {
            inst.extend_from_slice(&[p[0] as f32, p[1] as f32, p[2] as f32, r * 1.4, 0.9, 0.05, 0.8, 0.0]);
        }
        self.gpu.set_spheres("xray-skeleton-nodes", &inst);
        Ok(())
    }

    #[wasm_bindgen(js_name = clearSkeleton)]
    pub fn clear_skeleton(&mut self) {
        self.skel_ui.edit = None;
        self.skel_clear_layers();
    }

    // ---- field view ----

    /// Show a field slice (see `field_view::SliceView`) and cut the character away on the
    /// plane's positive side so the slice is visible.
    #[wasm_bindgen(js_name = setSlice)]
    pub fn set_slice(&mut self, tri_v: &[f32], tri_i: &[u32], iso_v: &[f32], iso_i: &[u32], plane: &[f32]) -> Result<(), JsError> {
        if plane.len() != 4 || tri_v.len() % 6 != 0 || iso_v.len() % 6 != 0 {
            return Err(JsError::new("slice arrays do not match"));
        }
        self.gpu.set_triangles("slice", tri_v, tri_i);
        self.gpu.set_lines("slice-iso", iso_v, iso_i);
        self.style.clip = Some([plane[0], plane[1], plane[2], plane[3]]);
        let axis = (0..3).max_by(|&a, &b| plane[a].abs().total_cmp(&plane[b].abs())).unwrap_or(2);
        self.slice_tris = Some((tri_v.to_vec(), tri_i.to_vec(), axis));
        Ok(())
    }

    #[wasm_bindgen(js_name = clearSlice)]
    pub fn clear_slice(&mut self) {
        self.gpu.set_triangles("slice", &[], &[]);
        self.gpu.set_lines("slice-iso", &[], &[]);
        self.gpu.set_lines("xray-trace", &[], &[]);
        self.gpu.set_spheres("xray-trace-beads", &[]);
        self.style.clip = None;
        self.slice_tris = None;
    }

    /// Show an integral line (`path` #P×3) through the skin.
    #[wasm_bindgen(js_name = setTrace)]
    pub fn set_trace(&mut self, path: &[f64]) {
        let n = path.len() / 3;
        let v: Vec<f32> = path.chunks_exact(3).flat_map(|p| [p[0] as f32, p[1] as f32, p[2] as f32, 1.0, 0.1, 0.1]).collect();
        let idx: Vec<u32> = (1..n as u32).flat_map(|i| [i - 1, i]).collect();
        self.gpu.set_lines("xray-trace", &v, &idx);
        // A 1 px line a few pixels long is easy to miss: beads along it, seed and end marked.
        let pts: Vec<DVec3> = path.chunks_exact(3).map(|p| DVec3::new(p[0], p[1], p[2])).collect();
        let diag = self.bbox.map_or(1.0, |(lo, hi)| (hi - lo).length()) as f64;
        self.gpu.set_spheres("xray-trace-beads", &cagelab_edit::field_view::trace_beads(&pts, diag * 0.003, 400));
    }

    /// Show section polygons through the skin (the Cage generation preview): `points` #S·n×3,
    /// section by section; `is_bending` #S (1: at a bending node, drawn magenta; else cyan).
    #[wasm_bindgen(js_name = setSectionPreview)]
    pub fn set_section_preview(&mut self, points: &[f64], sides: usize, is_bending: &[u32]) -> Result<(), JsError> {
        let s = is_bending.len();
        if sides < 3 || points.len() != s * sides * 3 {
            return Err(JsError::new("section arrays do not match"));
        }
        let mut v = Vec::with_capacity(points.len() * 2);
        for (k, p) in points.chunks_exact(3).enumerate() {
            let c = if is_bending[k / sides] == 1 { [0.95f32, 0.2, 0.85] } else { [0.1, 0.85, 0.95] };
            v.extend_from_slice(&[p[0] as f32, p[1] as f32, p[2] as f32, c[0], c[1], c[2]]);
        }
        let n = sides as u32;
        let idx: Vec<u32> = (0..s as u32).flat_map(|j| (0..n).flat_map(move |k| [j * n + k, j * n + (k + 1) % n])).collect();
        self.gpu.set_lines("xray-sections", &v, &idx);
        let diag = self.bbox.map_or(1.0, |(lo, hi)| (hi - lo).length());
        let inst: Vec<f32> = v.chunks_exact(6).flat_map(|q| [q[0], q[1], q[2], diag * 0.002, q[3], q[4], q[5], 0.0]).collect();
        self.gpu.set_spheres("xray-sections-vertices", &inst);
        self.preview_sections = s;
        Ok(())
    }

    #[wasm_bindgen(js_name = clearSectionPreview)]
    pub fn clear_section_preview(&mut self) {
        self.gpu.set_lines("xray-sections", &[], &[]);
        self.gpu.set_spheres("xray-sections-vertices", &[]);
        self.preview_sections = 0;
    }

    /// Number of section polygons drawn by `setSectionPreview`.
    #[wasm_bindgen(js_name = sectionPreviewCount)]
    pub fn section_preview_count(&self) -> usize {
        self.preview_sections
    }

    /// Like `slicePoint`, but only where the slice is drawn (inside the skin): empty elsewhere.
    #[wasm_bindgen(js_name = sliceHit)]
    pub fn slice_hit(&self, x: f32, y: f32, w: f32, h: f32) -> Vec<f64> {
        let p = self.slice_point(x, y, w, h);
        match (&self.slice_tris, p.as_slice()) {
            (Some((tv, ti, axis)), [a, b, c]) if cagelab_edit::field_view::slice_contains(tv, ti, *axis, DVec3::new(*a, *b, *c)) => p,
            _ => Vec::new(),
        }
    }

    /// Where the view ray through (x, y) CSS px of a w×h view meets the slice plane
    /// ([x, y, z], or empty when there is no slice or the ray is parallel to it).
    #[wasm_bindgen(js_name = slicePoint)]
    pub fn slice_point(&self, x: f32, y: f32, w: f32, h: f32) -> Vec<f64> {
        let Some([nx, ny, nz, d]) = self.style.clip else { return Vec::new() };
        let n = Vec3::new(nx, ny, nz);
        let (o, dir) = self.camera.ray(x, y, w, h);
        let den = n.dot(dir);
        if den.abs() < 1e-9 {
            return Vec::new();
        }
        let t = (d - n.dot(o)) / den;
        if t <= 0.0 {
            return Vec::new();
        }
        let p = o + dir * t;
        vec![p.x as f64, p.y as f64, p.z as f64]
    }

    // ---- cage ----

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

    #[wasm_bindgen(js_name = hasCage)]
    pub fn has_cage(&self) -> bool {
        self.cage.is_some()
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

    /// The active coordinates: "mvc", "green", "qmvc", "harmonic" or "" (none).
    #[wasm_bindgen(js_name = boundKind)]
    pub fn bound_kind(&self) -> String {
        match self.cage.as_ref().and_then(|c| c.bound.as_ref()) {
            Some((kind, _)) => kind.id().into(),
            None => String::new(),
        }
    }

    /// Rest cage positions (#C×3), e.g. to bind in the worker.
    #[wasm_bindgen(js_name = cageRestPositions)]
    pub fn cage_rest_positions(&self) -> Vec<f64> {
        self.cage.as_ref().map(|c| c.cage.positions.iter().flat_map(|p| p.to_array()).collect()).unwrap_or_default()
    }

    /// Posed cage positions (#C×3).
    #[wasm_bindgen(js_name = cagePositions)]
    pub fn cage_positions(&self) -> Vec<f64> {
        self.cage.as_ref().map(|c| c.pose.current.iter().flat_map(|p| p.to_array()).collect()).unwrap_or_default()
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

    #[wasm_bindgen(js_name = setLocked)]
    pub fn set_locked(&mut self, on: bool) {
        if let Some(c) = self.cage.as_mut() {
            c.pose.locked = on;
        }
    }

    /// Click: select (op "add") or deselect ("remove") the handle under (x, y) CSS px in a
    /// w×h view. Returns whether a handle was hit.
    #[wasm_bindgen(js_name = pickHandle)]
    pub fn pick_handle(&mut self, x: f32, y: f32, w: f32, h: f32, op: &str) -> bool {
        let Some(c) = self.cage.as_mut() else { return false };
        let r = 10.0;
        match c.pose.pick(&self.camera, w, h, x, y, r) {
            Some(i) => {
                c.pose.selected[i] = op != "remove";
                self.update_cage_overlay();
                true
            }
            None => false,
        }
    }

    /// Rubber band: apply op to handles inside the rectangle; hidden ones (behind the character)
    /// only when `include_hidden`. Returns the number changed.
    #[wasm_bindgen(js_name = selectRect)]
    pub fn select_rect(&mut self, x0: f32, y0: f32, x1: f32, y1: f32, w: f32, h: f32, op: &str, include_hidden: bool) -> usize {
        let op = if op == "remove" { SelectOp::Remove } else { SelectOp::Add };
        let occluder = (!include_hidden && !self.triangles.is_empty()).then(|| self.current_character_query());
        let eye = self.camera.eye().as_dvec3();
        let Some(c) = self.cage.as_mut() else { return 0 };
        let current = c.pose.current.clone();
        let n = c.pose.select_rect(&self.camera, w, h, [x0, y0, x1, y1], op, |i| match &occluder {
            None => true,
            Some(q) => {
                let d = current[i] - eye;
                // Visible when nothing of the character lies between the eye and the handle.
                q.ray_hit(eye, d, 0.999).is_none()
            }
        });
        self.update_cage_overlay();
        n
    }

    /// Screen position [x, y] (CSS px in a w×h view) of the point (x, y, z), or empty when it is
    /// behind the camera.
    #[wasm_bindgen(js_name = projectPoint)]
    pub fn project_point(&self, x: f64, y: f64, z: f64, w: f32, h: f32) -> Vec<f32> {
        match self.camera.project(glam::Vec3::new(x as f32, y as f32, z as f32), w, h) {
            Some((sx, sy, _)) => vec![sx, sy],
            None => Vec::new(),
        }
    }

    /// Screen position [x, y] (CSS px in a w×h view) of handle `i`, or empty when off-screen.
    #[wasm_bindgen(js_name = handleScreen)]
    pub fn handle_screen(&self, i: usize, w: f32, h: f32) -> Vec<f32> {
        let Some(p) = self.cage.as_ref().and_then(|c| c.pose.current.get(i)) else { return Vec::new() };
        match self.camera.project(p.as_vec3(), w, h) {
            Some((x, y, _)) => vec![x, y],
            None => Vec::new(),
        }
    }

    /// Mirror another view's pose: set the posed cage positions (#C×3) without an undo step.
    /// Ignored when the vertex count differs.
    #[wasm_bindgen(js_name = mirrorPose)]
    pub fn mirror_pose(&mut self, positions: &[f64]) {
        let Some(c) = self.cage.as_mut() else { return };
        if positions.len() != c.pose.current.len() * 3 {
            return;
        }
        c.pose.current = positions.chunks_exact(3).map(|p| DVec3::new(p[0], p[1], p[2])).collect();
        c.invalidate();
        self.after_edit();
    }

    /// Selection flags (#C, 1 = selected).
    pub fn selection(&self) -> Vec<u8> {
        self.cage.as_ref().map(|c| c.pose.selected.iter().map(|s| *s as u8).collect()).unwrap_or_default()
    }

    /// Set the selection flags (#C); ignored when the count differs.
    #[wasm_bindgen(js_name = setSelection)]
    pub fn set_selection(&mut self, flags: &[u8]) {
        if let Some(c) = self.cage.as_mut() {
            if flags.len() == c.pose.selected.len() {
                c.pose.selected = flags.iter().map(|f| *f != 0).collect();
            }
        }
        self.update_cage_overlay();
    }

    #[wasm_bindgen(js_name = selectAll)]
    pub fn select_all(&mut self, on: bool) {
        if let Some(c) = self.cage.as_mut() {
            c.pose.selected.iter_mut().for_each(|s| *s = on);
        }
        self.update_cage_overlay();
    }

    #[wasm_bindgen(js_name = selectedCount)]
    pub fn selected_count(&self) -> usize {
        self.cage.as_ref().map_or(0, |c| c.pose.selected.iter().filter(|s| **s).count())
    }

    /// Start a drag / wheel / nudge edit (one undo step). False when locked or nothing selected.
    #[wasm_bindgen(js_name = beginEdit)]
    pub fn begin_edit(&mut self) -> bool {
        self.cage.as_mut().is_some_and(|c| c.pose.begin_edit())
    }

    /// Right drag in deform mode: translate the selection. `axis`: -1 free, 0/1/2 = camera x/y/z.
    #[wasm_bindgen(js_name = dragTranslate)]
    pub fn drag_translate(&mut self, dx: f32, dy: f32, h: f32, axis: i32) {
        let Some(c) = self.cage.as_mut() else { return };
        let Some(at) = c.pose.barycentre() else { return };
        let d = drag_translation(&self.camera, h, at, dx, dy, (axis >= 0).then_some(axis as usize));
        c.pose.translate(d);
        self.after_edit();
    }

    /// Left drag in deform mode: rotate the selection about its barycentre.
    #[wasm_bindgen(js_name = dragRotate)]
    pub fn drag_rotate(&mut self, dx: f32, dy: f32, axis: i32) {
        let Some(c) = self.cage.as_mut() else { return };
        let (ax, angle) = drag_rotation(&self.camera, dx, dy, (axis >= 0).then_some(axis as usize));
        c.pose.rotate(ax, angle);
        self.after_edit();
    }

    /// Wheel in deform mode: scale the selection about its centroid by 1.05^steps.
    #[wasm_bindgen(js_name = scaleSelection)]
    pub fn scale_selection(&mut self, steps: f32) {
        let Some(c) = self.cage.as_mut() else { return };
        c.pose.scale(1.05f64.powf(steps as f64));
        self.after_edit();
    }

    /// Exact move of the selection by (dx, dy, dz) in world units (one undo step).
    pub fn nudge(&mut self, dx: f64, dy: f64, dz: f64) -> bool {
        if !self.begin_edit() {
            return false;
        }
        if let Some(c) = self.cage.as_mut() {
            c.pose.translate(DVec3::new(dx, dy, dz));
        }
        self.after_edit();
        true
    }

    pub fn undo(&mut self) -> bool {
        let done = self.cage.as_mut().is_some_and(|c| {
            c.invalidate();
            c.pose.undo()
        });
        if done {
            self.after_edit();
        }
        done
    }

    pub fn redo(&mut self) -> bool {
        let done = self.cage.as_mut().is_some_and(|c| {
            c.invalidate();
            c.pose.redo()
        });
        if done {
            self.after_edit();
        }
        done
    }

    #[wasm_bindgen(js_name = resetPose)]
    pub fn reset_pose(&mut self) {
        if let Some(c) = self.cage.as_mut() {
            c.invalidate();
            c.pose.reset();
        }
        self.after_edit();
    }

    /// Draw one frame.
    pub fn render(&mut self) -> Result<(), JsError> {
        self.gpu.render(&self.camera, &self.style).map_err(|e| JsError::new(&e))
    }

    // ---- style ----
    #[wasm_bindgen(js_name = setShading)]
    pub fn set_shading(&mut self, name: &str) -> Result<(), JsError> {
        self.style.shading = Shading::from_name(name).ok_or_else(|| JsError::new("unknown shading"))?;
        Ok(())
    }
    #[wasm_bindgen(js_name = setWireframe)]
    pub fn set_wireframe(&mut self, on: bool) {
        self.style.wireframe = on;
    }
    #[wasm_bindgen(js_name = setShowMesh)]
    pub fn set_show_mesh(&mut self, on: bool) {
        self.style.show_mesh = on;
    }
    #[wasm_bindgen(js_name = setOpacity)]
    pub fn set_opacity(&mut self, a: f32) {
        self.style.opacity = a.clamp(0.05, 1.0);
    }
    /// `#rrggbb`.
    #[wasm_bindgen(js_name = setColor)]
    pub fn set_color(&mut self, hex: &str) -> Result<(), JsError> {
        self.style.color = style::parse_hex_color(hex).ok_or_else(|| JsError::new("colour must be #rrggbb"))?;
        Ok(())
    }

    // ---- camera ----
    /// Left drag: orbit by (dx, dy) CSS pixels.
    pub fn orbit(&mut self, dx: f32, dy: f32) {
        self.camera.orbit(dx, dy);
    }
    /// Right drag: pan by (dx, dy) CSS pixels in a viewport `height` CSS pixels tall.
    pub fn pan(&mut self, dx: f32, dy: f32, height: f32) {
        self.camera.pan(dx, dy, height);
    }
    /// Wheel: `steps` notches (positive = in) toward the cursor at (x, y) CSS px in a w×h view.
    #[wasm_bindgen(js_name = zoomAt)]
    pub fn zoom_at(&mut self, steps: f32, x: f32, y: f32, w: f32, h: f32) {
        let ndc_x = 2.0 * x / w.max(1.0) - 1.0;
        let ndc_y = 1.0 - 2.0 * y / h.max(1.0);
        self.camera.zoom_at(steps, ndc_x, ndc_y, w / h.max(1.0));
    }
    /// Frame the current mesh (keeps the viewing direction).
    pub fn frame(&mut self) {
        if let Some((lo, hi)) = self.bbox {
            self.camera.frame(lo, hi, self.aspect());
        }
    }
    /// Front view, framed.
    /// Move back (same target and angles) until the character fits this view: a camera made
    /// on a wider screen (share link) opened on a narrow one.
    #[wasm_bindgen(js_name = keepInView)]
    pub fn keep_in_view(&mut self) {
        if let Some((lo, hi)) = self.bbox {
            let a = self.aspect();
            self.camera.keep_in_view(lo, hi, a);
        }
    }

    #[wasm_bindgen(js_name = resetView)]
    pub fn reset_view(&mut self) {
        if let Some((lo, hi)) = self.bbox {
            self.camera.reset_view(lo, hi, self.aspect());
        }
    }
    #[wasm_bindgen(js_name = cameraText)]
    pub fn camera_text(&self) -> String {
        self.camera.to_text()
    }
    /// Set the camera from [`Viewer::camera_text`] output; errors leave the camera unchanged.
    #[wasm_bindgen(js_name = setCameraText)]
    pub fn set_camera_text(&mut self, text: &str) -> Result<(), JsError> {
        self.camera = Camera::from_text(text).map_err(|e| JsError::new(&e))?;
        Ok(())
    }
    #[wasm_bindgen(js_name = saveCamera)]
    pub fn save_camera(&mut self) {
        self.saved = Some(self.camera.clone());
    }
    /// Restore the saved camera; false when none was saved.
    #[wasm_bindgen(js_name = restoreCamera)]
    pub fn restore_camera(&mut self) -> bool {
        match &self.saved {
            Some(c) => {
                self.camera = c.clone();
                true
            }
            None => false,
        }
    }
}

impl Viewer {
    fn aspect(&self) -> f32 {
        let (w, h) = self.gpu.size();
        w as f32 / h.max(1) as f32
    }

    /// Per-vertex sum of the selected handles' columns (Green: φ columns), or None when unbound.
    fn weight_values(&self) -> Option<Vec<f32>> {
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

    fn update_weight_view(&mut self) {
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

    fn update_cage_overlay(&mut self) {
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

    /// After any pose change: redraw the cage and re-deform the character.
    fn after_edit(&mut self) {
        self.update_cage_overlay();
        self.redeform();
        self.skel_follow_pose();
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

    fn show_rest_character(&mut self) {
        if !self.rest_vertices.is_empty() {
            self.gpu.update_vertices(&self.rest_vertices);
        }
    }

    /// A spatial query on the character as currently drawn (for occlusion tests).
    fn current_character_query(&self) -> cagelab_mesh::query::MeshQuery {
        let pos: Vec<DVec3> = match self.cage.as_ref().and_then(|c| c.deformed()) {
            Some(Ok(p)) => p.chunks_exact(3).map(|c| DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64)).collect(),
            _ => self.rest_vertices.chunks_exact(6).map(|c| DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64)).collect(),
        };
        let tris = self.triangles.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect();
        cagelab_mesh::query::MeshQuery::new(&cagelab_mesh::TriMesh::new(pos, tris))
    }
}
