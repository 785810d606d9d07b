//! The skeleton in the viewer: drawn through the character (x-ray), and the Skeleton edit tool
//! ([`cagelab_edit::skeleton_edit`]): the front end forwards pointer input in the Skeleton tool
//! here, reads the edited skeleton back after each change, and exports it. Coordinates are CSS px
//! in a w×h view, like the cage tools.

use super::Viewer;
use cagelab_edit::skeleton_edit::{Character, Item, Screen, SkeletonEdit, SubMode};
use cagelab_render::Camera;
use cagelab_skeleton::{bending, Skeleton};
use glam::{DVec2, DVec3};
use wasm_bindgen::prelude::*;

/// Pick tolerance, CSS px.
const PICK_PX: f64 = 8.0;

/// Skeleton tool state held by the viewer.
#[derive(Default)]
pub(super) struct SkelUi {
    pub edit: Option<SkeletonEdit>,
    /// "Draw skeleton" unticked.
    pub hidden: bool,
    /// The Skeleton tool is the active tool (valence-2 nodes are drawn in the Nodes sub-mode).
    pub tool: bool,
}

fn with_screen<R>(cam: &Camera, w: f32, h: f32, f: impl FnOnce(&Screen) -> R) -> R {
    let project = |p: DVec3| cam.project(p.as_vec3(), w, h).map(|(x, y, _)| DVec2::new(x as f64, y as f64));
    let ray = |q: DVec2| {
        let (o, d) = cam.ray(q.x as f32, q.y as f32, w, h);
        (o.as_dvec3(), d.as_dvec3())
    };
    f(&Screen { project: &project, ray: &ray, back: cam.back().as_dvec3() })
}

fn screen_of(cam: &Camera, p: Option<DVec3>, w: f32, h: f32) -> Vec<f32> {
    match p.and_then(|p| cam.project(p.as_vec3(), w, h)) {
        Some((x, y, _)) => vec![x, y],
        None => Vec::new(),
    }
}

#[wasm_bindgen]
impl Viewer {
    /// Show a skeleton through the character (x-ray): `nodes` #N×3, `edges` #E×2, `valences`
    /// #N (leaf = 1 green, branching ≥ 3 yellow), `bending` #B×3 bending nodes (magenta).
    #[wasm_bindgen(js_name = setSkeleton)]
    pub fn set_skeleton(&mut self, nodes: &[f64], edges: &[u32], valences: &[u32], bending: &[f64]) -> Result<(), JsError> {
        let n = nodes.len() / 3;
        if !nodes.len().is_multiple_of(3) || valences.len() != n || edges.iter().any(|&e| e as usize >= n) || !bending.len().is_multiple_of(3) {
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

    /// Start editing a skeleton: `nodes` #N×3, `edges` #E×2, `radii` #N (or empty), `bending`
    /// #B×3 bending node positions (re-addressed as (branch, t) on the nearest branch),
    /// `outside` ids of the nodes outside the character (from the worker). Keeps the character
    /// (rest pose) for the inside tests and radii of edited nodes, and draws.
    #[wasm_bindgen(js_name = skelLoad)]
    pub fn skel_load(&mut self, nodes: &[f64], edges: &[u32], radii: &[f64], bending: &[f64], outside: &[u32]) -> Result<(), JsError> {
        let n = nodes.len() / 3;
        if !nodes.len().is_multiple_of(3) || !edges.len().is_multiple_of(2) || !bending.len().is_multiple_of(3) || !(radii.is_empty() || radii.len() == n) {
            return Err(JsError::new("skeleton arrays do not match"));
        }
        let mut s = Skeleton::new(
            nodes.chunks_exact(3).map(|p| DVec3::new(p[0], p[1], p[2])).collect(),
            edges.chunks_exact(2).map(|e| [e[0], e[1]]).collect(),
        );
        if !radii.is_empty() {
            s.radii = Some(radii.to_vec());
        }
        s.validate().map_err(|e| JsError::new(&e.to_string()))?;
        let q = (!self.triangles.is_empty()).then(|| {
            let pos = self.rest_vertices.chunks_exact(6).map(|c| DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64)).collect();
            let tris = self.triangles.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect();
            Character::new(cagelab_mesh::TriMesh::new(pos, tris))
        });
        let mut flags = vec![false; n];
        for &i in outside {
            if let Some(f) = flags.get_mut(i as usize) {
                *f = true;
            }
        }
        let bn: Vec<DVec3> = bending.chunks_exact(3).map(|p| DVec3::new(p[0], p[1], p[2])).collect();
        let sub = self.skel_ui.edit.as_ref().map(|e| e.sub).unwrap_or_default();
        let mut e = SkeletonEdit::new(s, &bn, Some(flags), q);
        e.sub = sub;
        self.skel_ui.edit = Some(e);
        self.skel_redraw();
        Ok(())
    }

    /// Whether the skeleton is drawn posed (then the Skeleton tool does not edit it).
    #[wasm_bindgen(js_name = skelPosed)]
    pub fn skel_posed_js(&self) -> bool {
        self.skel_posed()
    }

    /// Draw the skeleton or not ("Draw skeleton").
    #[wasm_bindgen(js_name = skelSetShown)]
    pub fn skel_set_shown(&mut self, on: bool) {
        self.skel_ui.hidden = !on;
        self.skel_redraw();
    }

    /// The Skeleton tool on/off and its sub-mode ("bending" | "nodes").
    #[wasm_bindgen(js_name = skelSetTool)]
    pub fn skel_set_tool(&mut self, on: bool, sub: &str) {
        self.skel_ui.tool = on;
        if let Some(e) = self.skel_ui.edit.as_mut() {
            e.sub = if sub == "nodes" { SubMode::Nodes } else { SubMode::Bending };
            if !on {
                e.hover = None;
            }
        }
        self.skel_redraw();
    }

    /// Hover at (x, y): true when the highlight changed (redraw).
    #[wasm_bindgen(js_name = skelHover)]
    pub fn skel_hover(&mut self, x: f32, y: f32, w: f32, h: f32) -> bool {
        if self.skel_posed() {
            return false;
        }
        let Some(e) = self.skel_ui.edit.as_mut() else { return false };
        let changed = with_screen(&self.camera, w, h, |s| e.hover_at(s, DVec2::new(x as f64, y as f64), PICK_PX));
        if changed {
            self.skel_redraw();
        }
        changed
    }

    /// Left button down: "bending", "node", "curve", "none" (nothing under the cursor) or
    /// "posed" (the character is posed: the skeleton is drawn posed and cannot be edited).
    #[wasm_bindgen(js_name = skelDown)]
    pub fn skel_down(&mut self, x: f32, y: f32, w: f32, h: f32, ctrl: bool, alt: bool) -> String {
        if self.skel_ui.hidden {
            return "none".into();
        }
        if self.skel_posed() {
            return "posed".into();
        }
        let Some(e) = self.skel_ui.edit.as_mut() else { return "none".into() };
        with_screen(&self.camera, w, h, |s| e.down(s, DVec2::new(x as f64, y as f64), PICK_PX, ctrl, alt)).into()
    }

    /// Pointer moved with the button down: true when something moved (redraw).
    #[wasm_bindgen(js_name = skelDrag)]
    pub fn skel_drag(&mut self, x: f32, y: f32, w: f32, h: f32) -> bool {
        let Some(e) = self.skel_ui.edit.as_mut() else { return false };
        let changed = with_screen(&self.camera, w, h, |s| e.drag_to(s, DVec2::new(x as f64, y as f64)));
        if changed {
            self.skel_redraw();
        }
        changed
    }

    /// Button up: "added", "removed", "slid", "moved", "selected", "inserted" or "".
    #[wasm_bindgen(js_name = skelUp)]
    pub fn skel_up(&mut self) -> String {
        let Some(e) = self.skel_ui.edit.as_mut() else { return String::new() };
        let r = e.up();
        self.skel_redraw();
        r.into()
    }

    /// Delete the selected node, branch or bending node: what was deleted, or "".
    #[wasm_bindgen(js_name = skelDeleteSelected)]
    pub fn skel_delete_selected(&mut self) -> Result<String, JsError> {
        let Some(e) = self.skel_ui.edit.as_mut() else { return Ok(String::new()) };
        let r = e.delete_selected().map_err(|m| JsError::new(&m))?;
        self.skel_redraw();
        Ok(r.into())
    }

    /// Delete the branch of the selection (a selected branch, or the first branch through the
    /// selected node): true when one was deleted.
    #[wasm_bindgen(js_name = skelDeleteBranch)]
    pub fn skel_delete_branch(&mut self) -> Result<bool, JsError> {
        let Some(e) = self.skel_ui.edit.as_mut() else { return Ok(false) };
        let b = match e.selected {
            Some(Item::Branch(b)) => Some(b),
            Some(Item::Node(i)) => e.branches().iter().position(|b| b.nodes.contains(&i)).map(|b| b as u32),
            _ => None,
        };
        let Some(b) = b else { return Ok(false) };
        e.delete_branch(b).map_err(|m| JsError::new(&m))?;
        self.skel_redraw();
        Ok(true)
    }

    /// Replace the bending nodes by the thesis §4.2 suggestion (`smoothing`, `threshold` as in
    /// `bending::SuggestOptions`); one undo step. Returns the count.
    #[wasm_bindgen(js_name = skelSuggest)]
    pub fn skel_suggest(&mut self, smoothing: f64, threshold: f64) -> Result<usize, JsError> {
        let Some(e) = self.skel_ui.edit.as_mut() else { return Err(JsError::new("no skeleton")) };
        let opts = bending::SuggestOptions { smoothing, threshold, ..Default::default() };
        let k = e.suggest(&opts).map_err(|m| JsError::new(&m))?;
        self.skel_redraw();
        Ok(k)
    }

    #[wasm_bindgen(js_name = skelClearBending)]
    pub fn skel_clear_bending(&mut self) -> bool {
        let done = self.skel_ui.edit.as_mut().is_some_and(|e| e.clear_bending());
        self.skel_redraw();
        done
    }

    #[wasm_bindgen(js_name = skelUndo)]
    pub fn skel_undo(&mut self) -> bool {
        let done = self.skel_ui.edit.as_mut().is_some_and(|e| e.undo());
        self.skel_redraw();
        done
    }

    #[wasm_bindgen(js_name = skelRedo)]
    pub fn skel_redo(&mut self) -> bool {
        let done = self.skel_ui.edit.as_mut().is_some_and(|e| e.redo());
        self.skel_redraw();
        done
    }

    #[wasm_bindgen(js_name = skelCanUndo)]
    pub fn skel_can_undo(&self) -> bool {
        self.skel_ui.edit.as_ref().is_some_and(|e| e.can_undo())
    }

    #[wasm_bindgen(js_name = skelCanRedo)]
    pub fn skel_can_redo(&self) -> bool {
        self.skel_ui.edit.as_ref().is_some_and(|e| e.can_redo())
    }

    // ---- the edited skeleton, read back into the app state ----

    /// #N×3 node positions.
    #[wasm_bindgen(js_name = skelNodes)]
    pub fn skel_nodes(&self) -> Vec<f64> {
        self.skel_doc().map(|s| s.skel.nodes.iter().flat_map(|p| p.to_array()).collect()).unwrap_or_default()
    }
    /// #E×2 edges.
    #[wasm_bindgen(js_name = skelEdges)]
    pub fn skel_edges(&self) -> Vec<u32> {
        self.skel_doc().map(|s| s.skel.edges.iter().flatten().copied().collect()).unwrap_or_default()
    }
    /// #N radii (empty when unknown).
    #[wasm_bindgen(js_name = skelRadii)]
    pub fn skel_radii(&self) -> Vec<f64> {
        self.skel_doc().and_then(|s| s.skel.radii.clone()).unwrap_or_default()
    }
    /// #N valences.
    #[wasm_bindgen(js_name = skelValences)]
    pub fn skel_valences(&self) -> Vec<u32> {
        self.skel_doc().map(|s| s.skel.valences()).unwrap_or_default()
    }
    /// #B×3 bending node positions (sorted by branch, then t).
    #[wasm_bindgen(js_name = skelBending)]
    pub fn skel_bending(&self) -> Vec<f64> {
        self.skel_doc().map(|s| s.bending.iter().flat_map(|n| n.position.to_array()).collect()).unwrap_or_default()
    }
    /// #B×2 (branch id, t) of the bending nodes, same order as [`Viewer::skel_bending`].
    #[wasm_bindgen(js_name = skelBendingParams)]
    pub fn skel_bending_params(&self) -> Vec<f64> {
        self.skel_doc().map(|s| s.bending.iter().flat_map(|n| [n.branch as f64, n.t]).collect()).unwrap_or_default()
    }
    /// Ids of nodes outside the character.
    #[wasm_bindgen(js_name = skelOutside)]
    pub fn skel_outside(&self) -> Vec<u32> {
        self.skel_ui.edit.as_ref().map(|e| (0..e.outside().len() as u32).filter(|&i| e.outside()[i as usize]).collect()).unwrap_or_default()
    }
    /// Number of branches.
    #[wasm_bindgen(js_name = skelBranchCount)]
    pub fn skel_branch_count(&self) -> usize {
        self.skel_ui.edit.as_ref().map_or(0, |e| e.branches().len())
    }
    /// "node 12", "branch 3", "bending node 2" or "" (ids 0-based).
    #[wasm_bindgen(js_name = skelSelection)]
    pub fn skel_selection(&self) -> String {
        match self.skel_ui.edit.as_ref().and_then(|e| e.selected) {
            Some(Item::Node(i)) => format!("node {i}"),
            Some(Item::Branch(b)) => format!("branch {b}"),
            Some(Item::Bending(i)) => format!("bending node {i}"),
            None => String::new(),
        }
    }

    /// The edited skeleton as a file: `format` "skel" | "cg" | "tgf".
    #[wasm_bindgen(js_name = skelText)]
    pub fn skel_text(&self, format: &str) -> Result<String, JsError> {
        let d = self.skel_doc().ok_or_else(|| JsError::new("no skeleton"))?;
        cagelab_skeleton::io::write_str(&d.skel, &format!("skeleton.{format}")).map_err(|e| JsError::new(&e.to_string()))
    }

    /// Bending nodes, one per line: `branch_id t x y z` (as `cagelab bending`).
    #[wasm_bindgen(js_name = skelBendingText)]
    pub fn skel_bending_text(&self) -> String {
        self.skel_doc().map(|d| bending::write_txt(&d.bending)).unwrap_or_default()
    }

    // ---- screen positions (tests, hints) ----

    /// Screen [x, y] of node `i`, or empty.
    #[wasm_bindgen(js_name = skelNodeScreen)]
    pub fn skel_node_screen(&self, i: usize, w: f32, h: f32) -> Vec<f32> {
        screen_of(&self.camera, self.skel_doc().and_then(|d| d.skel.nodes.get(i).copied()), w, h)
    }
    /// Screen [x, y] of bending node `i`, or empty.
    #[wasm_bindgen(js_name = skelBendingScreen)]
    pub fn skel_bending_screen(&self, i: usize, w: f32, h: f32) -> Vec<f32> {
        screen_of(&self.camera, self.skel_doc().and_then(|d| d.bending.get(i).map(|n| n.position)), w, h)
    }
    /// Screen [x, y] of the point at fraction `t` of branch `b`, or empty.
    #[wasm_bindgen(js_name = skelBranchScreen)]
    pub fn skel_branch_screen(&self, b: usize, t: f64, w: f32, h: f32) -> Vec<f32> {
        let p = self.skel_ui.edit.as_ref().and_then(|e| e.branches().get(b).map(|br| br.point_at(&e.doc().skel, t)));
        screen_of(&self.camera, p, w, h)
    }
    /// Node ids of branch `b` in order along it (empty if none).
    #[wasm_bindgen(js_name = skelBranchNodes)]
    pub fn skel_branch_nodes(&self, b: usize) -> Vec<u32> {
        self.skel_ui.edit.as_ref().and_then(|e| e.branches().get(b).map(|br| br.nodes.clone())).unwrap_or_default()
    }
}

impl Viewer {
    fn skel_doc(&self) -> Option<&cagelab_edit::skeleton_edit::Doc> {
        self.skel_ui.edit.as_ref().map(|e| e.doc())
    }

    pub(super) fn skel_clear_layers(&mut self) {
        self.gpu.set_lines("xray-skeleton", &[], &[]);
        self.gpu.set_spheres("xray-skeleton-nodes", &[]);
        self.gpu.set_spheres("xray-skeleton-hl", &[]);
    }

    /// Draw the edited skeleton (x-ray layers; highlight last so it is on top).
    /// Redraw the skeleton after the cage pose or binding changed (it is drawn posed).
    pub(super) fn skel_follow_pose(&mut self) {
        if self.skel_ui.edit.is_some() {
            self.skel_redraw();
        }
    }

    /// The skeleton is drawn posed (bound cage away from its rest pose): edits, which work on the
    /// rest skeleton, wait until the pose is reset.
    pub(super) fn skel_posed(&self) -> bool {
        self.cage.as_ref().is_some_and(|c| c.bound.is_some() && c.pose.current != c.cage.positions)
    }

    pub(super) fn skel_redraw(&mut self) {
        let Some(e) = self.skel_ui.edit.as_ref().filter(|_| !self.skel_ui.hidden) else {
            self.skel_clear_layers();
            return;
        };
        let diag = self.bbox.map_or(1.0, |(lo, hi)| (hi - lo).length());
        let r = diag * 0.004;
        let (mut v, i) = e.line_buffers();
        let mut inst = e.sphere_instances(r, self.skel_ui.tool);
        let mut hl = e.highlight_instances(r);
        // Posed character: the skeleton follows with the same coordinates (an open cage has none:
        // then it stays at rest, like the character).
        if let Some((c, kind)) = self.cage.as_ref().and_then(|c| Some((c, c.bound.as_ref()?.0))).filter(|(c, _)| c.pose.current != c.cage.positions) {
            let _ = self.skel_pose.pose_buffers(kind, &c.cage, &c.pose.current, &mut [(&mut v, 6), (&mut inst, 8), (&mut hl, 8)]);
        }
        self.gpu.set_lines("xray-skeleton", &v, &i);
        self.gpu.set_spheres("xray-skeleton-nodes", &inst);
        self.gpu.set_spheres("xray-skeleton-hl", &hl);
    }
}
