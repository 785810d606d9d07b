//! Skeleton edits as pure functions over plain values ([`cagelab_edit::skeleton_edit`]): the
//! app's skeleton document (store.skeleton.parsed) and an input in, the next document out. The
//! app keeps the document, its selection and the one undo history (web/src/app/skeleton.ts) and
//! gives the viewer what to draw. Pixels are CSS px of a w×h view.

use crate::camera::CameraValue;
use crate::results::ParsedSkeleton;
use cagelab_edit::skeleton_edit::{clear_bending, Character, Doc, Item, Press, Screen, SubMode, Target, Tool};
use cagelab_render::Camera;
use cagelab_skeleton::bending::{self, BendingNode, SuggestOptions};
use cagelab_skeleton::{branches, Skeleton};
use glam::{DVec2, DVec3};
use js_sys::{Float64Array, Uint32Array};
use serde::{Deserialize, Serialize};
use tsify_next::Tsify;
use wasm_bindgen::prelude::*;

/// Pick tolerance, CSS px.
const PICK_PX: f64 = 8.0;

#[wasm_bindgen(typescript_custom_section)]
const TS_TYPES: &'static str = r#"
/** A skeleton document as the app keeps it (store.skeleton.parsed): nodes #N×3, edges #E×2,
 * radii #N (or empty), bending #B×3 positions with bendingParams #B×2 (branch id, t = arc-length
 * fraction) in the same order, and the ids of the nodes outside the character. */
export interface SkeletonDoc {
  nodes: Float64Array;
  edges: Uint32Array;
  radii: Float64Array;
  bending: Float64Array;
  bendingParams: Float64Array;
  outsideNodes: Uint32Array;
}
"#;

#[wasm_bindgen]
extern "C" {
    #[wasm_bindgen(typescript_type = "SkeletonDoc")]
    pub type SkeletonDoc;
    #[wasm_bindgen(method, getter)]
    fn nodes(this: &SkeletonDoc) -> Float64Array;
    #[wasm_bindgen(method, getter)]
    fn edges(this: &SkeletonDoc) -> Uint32Array;
    #[wasm_bindgen(method, getter)]
    fn radii(this: &SkeletonDoc) -> Option<Float64Array>;
    #[wasm_bindgen(method, getter)]
    fn bending(this: &SkeletonDoc) -> Option<Float64Array>;
    #[wasm_bindgen(method, getter, js_name = bendingParams)]
    fn bending_params(this: &SkeletonDoc) -> Option<Float64Array>;
    #[wasm_bindgen(method, getter, js_name = outsideNodes)]
    fn outside_nodes(this: &SkeletonDoc) -> Option<Uint32Array>;
}

impl SkeletonDoc {
    /// The document these arrays describe (a clear message for bad counts or ids). Bending nodes
    /// whose (branch, t) does not fit are found again from their positions.
    pub fn to_doc(&self) -> Result<Doc, JsError> {
        let (nodes, edges) = (self.nodes().to_vec(), self.edges().to_vec());
        let radii = self.radii().map(|r| r.to_vec()).unwrap_or_default();
        let pos = self.bending().map(|r| r.to_vec()).unwrap_or_default();
        let params = self.bending_params().map(|r| r.to_vec()).unwrap_or_default();
        let n = nodes.len() / 3;
        if !nodes.len().is_multiple_of(3) || !edges.len().is_multiple_of(2) || !pos.len().is_multiple_of(3) || !(radii.is_empty() || radii.len() == n) {
            return Err(JsError::new("skeleton arrays do not match"));
        }
        let skel = Skeleton {
            nodes: nodes.chunks_exact(3).map(|p| DVec3::new(p[0], p[1], p[2])).collect(),
            edges: edges.chunks_exact(2).map(|e| [e[0], e[1]]).collect(),
            radii: (!radii.is_empty()).then_some(radii),
        };
        skel.validate().map_err(|e| JsError::new(&e.to_string()))?;
        let keep = params.len() * 3 == pos.len() * 2;
        let bn: Vec<BendingNode> = pos
            .chunks_exact(3)
            .enumerate()
            .map(|(i, p)| {
                let (branch, t) = if keep { (params[2 * i] as u32, params[2 * i + 1]) } else { (u32::MAX, f64::NAN) };
                BendingNode { branch, t, position: DVec3::new(p[0], p[1], p[2]) }
            })
            .collect();
        let mut outside = vec![false; n];
        for i in self.outside_nodes().map(|o| o.to_vec()).unwrap_or_default() {
            if let Some(f) = outside.get_mut(i as usize) {
                *f = true;
            }
        }
        Ok(Doc::new(skel, &bn, Some(outside), None))
    }
}

impl From<&Doc> for ParsedSkeleton {
    fn from(d: &Doc) -> ParsedSkeleton {
        let s = &d.skel;
        let nodes: Vec<f64> = s.nodes.iter().flat_map(|p| p.to_array()).collect();
        let edges: Vec<u32> = s.edges.iter().flatten().copied().collect();
        let (leaves, branching) = branches::node_kinds(s);
        let outside: Vec<u32> = (0..d.outside.len() as u32).filter(|&i| d.outside[i as usize]).collect();
        let b: Vec<f64> = d.bending.iter().flat_map(|n| n.position.to_array()).collect();
        let bp: Vec<f64> = d.bending.iter().flat_map(|n| [n.branch as f64, n.t]).collect();
        ParsedSkeleton {
            nodes: Float64Array::from(&nodes[..]),
            edges: Uint32Array::from(&edges[..]),
            radii: Float64Array::from(&s.radii.clone().unwrap_or_default()[..]),
            valences: Uint32Array::from(&s.valences()[..]),
            leaves: leaves as u32,
            branching: branching as u32,
            branches: d.branches().len() as u32,
            bending: Float64Array::from(&b[..]),
            bending_params: Float64Array::from(&bp[..]),
            outside: outside.len() as u32,
            outside_nodes: Uint32Array::from(&outside[..]),
        }
    }
}

/// A node, a branch or a bending node of the document (ids 0-based).
#[derive(Tsify, Serialize, Deserialize, Clone, Copy, Debug, PartialEq)]
#[tsify(into_wasm_abi, from_wasm_abi)]
#[serde(tag = "kind", rename_all = "camelCase")]
pub enum SkelItem {
    Node { index: u32 },
    Branch { index: u32 },
    Bending { index: u32 },
}

impl From<SkelItem> for Item {
    fn from(s: SkelItem) -> Item {
        match s {
            SkelItem::Node { index } => Item::Node(index),
            SkelItem::Branch { index } => Item::Branch(index),
            SkelItem::Bending { index } => Item::Bending(index as usize),
        }
    }
}

impl From<Item> for SkelItem {
    fn from(i: Item) -> SkelItem {
        match i {
            Item::Node(index) => SkelItem::Node { index },
            Item::Branch(index) => SkelItem::Branch { index },
            Item::Bending(i) => SkelItem::Bending { index: i as u32 },
        }
    }
}

/// The Skeleton tool's sub-mode and the app's selection.
#[derive(Tsify, Deserialize, Clone, Copy, Debug)]
#[tsify(from_wasm_abi)]
pub struct SkelMode {
    pub sub: SkelSub,
    pub selected: Option<SkelItem>,
}

/// The Skeleton tool's sub-mode: "bending" (clicks add / remove bending nodes) or "nodes"
/// (clicks select nodes and branches).
#[derive(Tsify, Serialize, Deserialize, Clone, Copy, Debug, PartialEq, Eq)]
#[serde(rename_all = "camelCase")]
pub enum SkelSub {
    Bending,
    Nodes,
}

impl SkelMode {
    fn selected(&self) -> Option<Item> {
        self.selected.map(Item::from)
    }
}

/// A pointer event in a w×h view; Ctrl / Alt held.
#[derive(Tsify, Deserialize, Clone, Copy, Debug)]
#[tsify(from_wasm_abi)]
pub struct SkelPointer {
    pub x: f64,
    pub y: f64,
    pub w: f32,
    pub h: f32,
    pub ctrl: bool,
    pub alt: bool,
}

/// What a release, a drag step or a delete did: the selection after it and, in words, what
/// happened ("" nothing).
#[derive(Tsify, Serialize, Clone, Debug)]
#[tsify(into_wasm_abi)]
pub struct SkelChange {
    pub selected: Option<SkelItem>,
    pub what: String,
}

/// An edit's result: the next document (None: unchanged) and the change.
#[wasm_bindgen(getter_with_clone)]
pub struct SkeletonEdited {
    #[wasm_bindgen(readonly)]
    pub doc: Option<ParsedSkeleton>,
    #[wasm_bindgen(readonly)]
    pub change: SkelChange,
}

fn edited(doc: Option<&Doc>, selected: Option<Item>, what: &str) -> SkeletonEdited {
    SkeletonEdited { doc: doc.map(ParsedSkeleton::from), change: SkelChange { selected: selected.map(SkelItem::from), what: what.into() } }
}

/// A press of the left button on the skeleton, until release (opaque to the app).
#[wasm_bindgen]
pub struct SkelPress(Press);

#[wasm_bindgen]
impl SkelPress {
    /// "bending", "node" or "curve": what was pressed.
    #[wasm_bindgen(getter)]
    pub fn kind(&self) -> String {
        match self.0.target {
            Target::Bending(_) => "bending",
            Target::Node(_) => "node",
            Target::Curve { .. } => "curve",
        }
        .into()
    }
    /// The press has become a drag (the app records the document at the press as one undo step).
    #[wasm_bindgen(getter)]
    pub fn moved(&self) -> bool {
        self.0.moved
    }
}

/// The character the edits test nodes against (inside, radius): the rest mesh, #V×3 positions and
/// #F×3 triangles (empty: no tests). Built once per character.
#[wasm_bindgen]
pub struct SkeletonCharacter(Option<Character>);

#[wasm_bindgen]
impl SkeletonCharacter {
    #[wasm_bindgen(constructor)]
    pub fn new(positions: &[f64], triangles: &[u32]) -> SkeletonCharacter {
        let n = positions.len() / 3;
        if positions.is_empty() || triangles.is_empty() || !triangles.len().is_multiple_of(3) || triangles.iter().any(|&t| t as usize >= n) {
            return SkeletonCharacter(None);
        }
        let pos = positions.chunks_exact(3).map(|c| DVec3::new(c[0], c[1], c[2])).collect();
        let tris = triangles.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect();
        SkeletonCharacter(Some(Character::new(cagelab_mesh::TriMesh::new(pos, tris))))
    }
}

fn tool<'a>(ch: Option<&'a SkeletonCharacter>, mode: &SkelMode) -> Tool<'a> {
    let sub = if mode.sub == SkelSub::Nodes { SubMode::Nodes } else { SubMode::Bending };
    Tool { character: ch.and_then(|c| c.0.as_ref()), sub }
}

/// Run `f` with the camera as the edit tool sees it in a w×h view.
fn with_screen<R>(cam: &Camera, w: f32, h: f32, f: impl FnOnce(&Screen) -> R) -> R {
    let project = |p: DVec3| cam.project(p.as_vec3(), w, h).map(|(x, y, _)| DVec2::new(x as f64, y as f64));
    let ray = |q: DVec2| {
        let (o, d) = cam.ray(q.x as f32, q.y as f32, w, h);
        (o.as_dvec3(), d.as_dvec3())
    };
    f(&Screen { project: &project, ray: &ray, back: cam.back().as_dvec3() })
}

/// Left button down: the press, or undefined (nothing under the cursor: the app orbits).
#[wasm_bindgen(js_name = skelPress)]
pub fn skel_press(camera: CameraValue, doc: &SkeletonDoc, mode: SkelMode, at: SkelPointer) -> Result<Option<SkelPress>, JsError> {
    let d = doc.to_doc()?;
    let cam = Camera::from(camera);
    Ok(with_screen(&cam, at.w, at.h, |s| tool(None, &mode).press(&d, s, DVec2::new(at.x, at.y), PICK_PX, at.ctrl, at.alt)).map(SkelPress))
}

/// The hover highlight under the pointer (selected: the item, or null).
#[wasm_bindgen(js_name = skelHover)]
pub fn skel_hover(camera: CameraValue, doc: &SkeletonDoc, mode: SkelMode, at: SkelPointer) -> Result<SkelChange, JsError> {
    let d = doc.to_doc()?;
    let cam = Camera::from(camera);
    let h = with_screen(&cam, at.w, at.h, |s| tool(None, &mode).hover(&d, s, DVec2::new(at.x, at.y), PICK_PX));
    Ok(SkelChange { selected: h.map(SkelItem::from), what: String::new() })
}

/// A drag step: `start` (the document at the press) after the whole drag so far.
#[wasm_bindgen(js_name = skelDrag)]
pub fn skel_drag(ch: &SkeletonCharacter, camera: CameraValue, start: &SkeletonDoc, press: &mut SkelPress, mode: SkelMode, at: SkelPointer) -> Result<SkeletonEdited, JsError> {
    let d = start.to_doc()?;
    let cam = Camera::from(camera);
    let r = with_screen(&cam, at.w, at.h, |s| tool(Some(ch), &mode).drag(&d, &mut press.0, s, DVec2::new(at.x, at.y), mode.selected()));
    Ok(edited(r.doc.as_ref(), r.selected, if r.doc.is_some() { "dragged" } else { "" }))
}

/// Button up over `doc` (the last drag step's document, if it was a drag): "added", "removed",
/// "slid", "moved", "selected", "inserted" or "".
#[wasm_bindgen(js_name = skelRelease)]
pub fn skel_release(ch: &SkeletonCharacter, doc: &SkeletonDoc, press: &SkelPress, mode: SkelMode) -> Result<SkeletonEdited, JsError> {
    let d = doc.to_doc()?;
    let r = tool(Some(ch), &mode).release(&d, &press.0, mode.selected());
    Ok(edited(r.doc.as_ref(), r.selected, r.what))
}

/// The bending nodes replaced by the thesis §4.2 suggestion (`smoothing`, `threshold` as in
/// `bending::SuggestOptions`).
#[wasm_bindgen(js_name = skelSuggest)]
pub fn skel_suggest(ch: &SkeletonCharacter, doc: &SkeletonDoc, smoothing: f64, threshold: f64) -> Result<ParsedSkeleton, JsError> {
    let d = doc.to_doc()?;
    let opts = SuggestOptions { smoothing, threshold, ..Default::default() };
    let t = Tool { character: ch.0.as_ref(), sub: SubMode::Bending };
    Ok(ParsedSkeleton::from(&t.suggest(&d, &opts).map_err(|m| JsError::new(&m))?))
}

/// Every bending node removed; undefined when there are none.
#[wasm_bindgen(js_name = skelClearBending)]
pub fn skel_clear_bending(doc: &SkeletonDoc) -> Result<Option<ParsedSkeleton>, JsError> {
    Ok(clear_bending(&doc.to_doc()?).as_ref().map(ParsedSkeleton::from))
}

/// The selection deleted (what: "node", "branch", "bending node"; "" when nothing is selected).
#[wasm_bindgen(js_name = skelDeleteSelected)]
pub fn skel_delete_selected(ch: &SkeletonCharacter, doc: &SkeletonDoc, mode: SkelMode) -> Result<SkeletonEdited, JsError> {
    let d = doc.to_doc()?;
    let r = tool(Some(ch), &mode).delete_selected(&d, mode.selected()).map_err(|m| JsError::new(&m))?;
    Ok(match r {
        Some((d, what)) => edited(Some(&d), None, what),
        None => edited(None, mode.selected(), ""),
    })
}

/// The branch of the selection deleted (a selected branch, or the first one through the selected
/// node); undefined when the selection has none.
#[wasm_bindgen(js_name = skelDeleteBranch)]
pub fn skel_delete_branch(ch: &SkeletonCharacter, doc: &SkeletonDoc, mode: SkelMode) -> Result<Option<ParsedSkeleton>, JsError> {
    let d = doc.to_doc()?;
    let r = tool(Some(ch), &mode).delete_branch_of(&d, mode.selected()).map_err(|m| JsError::new(&m))?;
    Ok(r.as_ref().map(ParsedSkeleton::from))
}

/// Bending nodes, one per line: `branch_id t x y z` (as `cagelab bending`).
#[wasm_bindgen(js_name = skelBendingText)]
pub fn skel_bending_text(doc: &SkeletonDoc) -> Result<String, JsError> {
    Ok(bending::write_txt(&doc.to_doc()?.bending))
}

/// A point of the document: node `index`, bending node `index`, or the point at fraction `t` of
/// branch `index`.
#[derive(Tsify, Deserialize, Clone, Copy, Debug)]
#[tsify(from_wasm_abi)]
#[serde(tag = "kind", rename_all = "camelCase")]
pub enum SkelPoint {
    Node { index: u32 },
    Bending { index: u32 },
    Branch { index: u32, t: f64 },
}

/// Screen [x, y] of `at` seen with `camera` in a w×h view, or empty (no such point, or behind
/// the eye). For tests and hints.
#[wasm_bindgen(js_name = skelScreen)]
pub fn skel_screen(camera: CameraValue, doc: &SkeletonDoc, at: SkelPoint, w: f32, h: f32) -> Result<Vec<f32>, JsError> {
    let d = doc.to_doc()?;
    let p = match at {
        SkelPoint::Node { index } => d.skel.nodes.get(index as usize).copied(),
        SkelPoint::Bending { index } => d.bending.get(index as usize).map(|n| n.position),
        SkelPoint::Branch { index, t } => d.branches().get(index as usize).map(|b| b.point_at(&d.skel, t)),
    };
    let cam = Camera::from(camera);
    Ok(match p.and_then(|p| cam.project(p.as_vec3(), w, h)) {
        Some((x, y, _)) => vec![x, y],
        None => Vec::new(),
    })
}

/// Node ids of branch `b` in order along it (empty if none).
#[wasm_bindgen(js_name = skelBranchNodes)]
pub fn skel_branch_nodes(doc: &SkeletonDoc, b: usize) -> Result<Vec<u32>, JsError> {
    Ok(doc.to_doc()?.branches().get(b).map(|br| br.nodes.clone()).unwrap_or_default())
}

/// `doc` as the app keeps it: bending nodes sorted and re-addressed where their (branch, t) does
/// not fit, counts and branches measured (a loaded or restored skeleton).
#[wasm_bindgen(js_name = skelDoc)]
pub fn skel_doc(doc: &SkeletonDoc) -> Result<ParsedSkeleton, JsError> {
    Ok(ParsedSkeleton::from(&doc.to_doc()?))
}
