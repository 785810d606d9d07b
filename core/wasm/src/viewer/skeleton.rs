//! The skeleton in the viewer: drawn through the character (x-ray), posed with it when the bound
//! cage is posed. The app gives the document to draw and how (selection, hover, sub-mode); edits
//! are the app's (core/wasm/src/skeleton_edit.rs), nothing is read back from here.

use super::Viewer;
use crate::skeleton_edit::{SkelItem, SkeletonDoc};
use cagelab_edit::skeleton_draw::{self, Look};
use cagelab_edit::skeleton_edit::Doc;
use serde::Deserialize;
use tsify_next::Tsify;
use wasm_bindgen::prelude::*;

/// What the viewer draws of the skeleton.
#[derive(Default)]
pub(super) struct SkelView {
    pub doc: Option<Doc>,
    pub look: Look,
    /// "Draw skeleton" unticked.
    pub hidden: bool,
}

/// How the app wants the skeleton drawn: its selection (cyan), the hover highlight (white), and
/// whether every node is drawn (the Skeleton tool in the Nodes sub-mode).
#[derive(Tsify, Deserialize, Clone, Copy, Debug)]
#[tsify(from_wasm_abi)]
#[serde(rename_all = "camelCase")]
pub struct SkelLook {
    pub selected: Option<SkelItem>,
    pub hover: Option<SkelItem>,
    pub all_nodes: bool,
}

#[wasm_bindgen]
impl Viewer {
    /// Draw skeleton `doc` (undefined: none) as `look` says.
    #[wasm_bindgen(js_name = drawSkeleton)]
    pub fn draw_skeleton(&mut self, doc: Option<SkeletonDoc>, look: SkelLook) -> Result<(), JsError> {
        self.skel.doc = doc.map(|d| d.to_doc()).transpose()?;
        self.skel.look = Look { selected: look.selected.map(Into::into), hover: look.hover.map(Into::into), all_nodes: look.all_nodes };
        self.skel_redraw();
        Ok(())
    }

    /// Draw the skeleton or not ("Draw skeleton").
    #[wasm_bindgen(js_name = setShowSkeleton)]
    pub fn set_show_skeleton(&mut self, on: bool) {
        self.skel.hidden = !on;
        self.skel_redraw();
    }
}

impl Viewer {
    pub(super) fn skel_clear_layers(&mut self) {
        self.gpu.set_lines("xray-skeleton", &[], &[]);
        self.gpu.set_spheres("xray-skeleton-nodes", &[]);
        self.gpu.set_spheres("xray-skeleton-hl", &[]);
    }

    /// Redraw the skeleton after the cage pose or binding changed (it is drawn posed).
    pub(super) fn skel_follow_pose(&mut self) {
        if self.skel.doc.is_some() {
            self.skel_redraw();
        }
    }

    /// Draw the document (x-ray layers; highlight last so it is on top).
    pub(super) fn skel_redraw(&mut self) {
        let Some(d) = self.skel.doc.as_ref().filter(|_| !self.skel.hidden) else {
            self.skel_clear_layers();
            return;
        };
        let diag = self.bbox.map_or(1.0, |(lo, hi)| (hi - lo).length());
        let r = diag * 0.004;
        let look = &self.skel.look;
        let (mut v, i) = skeleton_draw::line_buffers(d, &d.branches(), look);
        let mut inst = skeleton_draw::sphere_instances(d, r, look);
        let mut hl = skeleton_draw::highlight_instances(d, r, look);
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
