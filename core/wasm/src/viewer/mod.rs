//! The viewer: camera + renderer on the page's canvas. The front end forwards input to these
//! methods and asks for a frame when something changed; it never computes geometry itself.
//! One file per concept, each with its own `impl Viewer`: this one holds the struct, the
//! character and the drawing style; [`camera`], [`cage`] (cage and weights), [`pose`]
//! (selection and posing), [`field`] (slice and traces), [`skeleton`] (drawing the app's
//! skeleton) and [`gpu`] (the GPU deformation path).

use cagelab_render::{gpu::Gpu, style, Camera, Shading, Style};
use glam::{DVec3, Vec3};
use wasm_bindgen::prelude::*;

use cagelab_edit::cage_view::CageView;

mod cage;
mod camera;
mod field;
mod gpu;
mod pose;
mod skeleton;
mod validity_bindings;

#[wasm_bindgen]
pub struct Viewer {
    pub(crate) gpu: Gpu,
    camera: Camera,
    style: Style,
    bbox: Option<(Vec3, Vec3)>,
    /// The character as given (#V×6 rest vertices, #F×3 triangles), to re-shade deformed poses.
    rest_vertices: Vec<f32>,
    pub(crate) triangles: Vec<u32>,
    pub(crate) cage: Option<CageView>,
    /// Weight view on/off.
    show_weights: bool,
    /// Handle sphere radius as a fraction of the cage's bbox diagonal.
    handle_frac: f32,
    show_cage: bool,
    /// The skeleton the app gave to draw (see `skeleton`).
    skel: skeleton::SkelView,
    /// The GPU holds the bound weights and deforms (see `gpu`); `force_cpu` is a test hook.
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
        rest_vertices: Vec::new(),
        triangles: Vec::new(),
        cage: None,
        handle_frac: 0.005,
        show_cage: true,
        show_weights: false,
        skel: Default::default(),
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
    /// `bbox` [minx, miny, minz, maxx, maxy, maxz]. The camera is the app's (see `setCamera`).
    #[wasm_bindgen(js_name = setMesh)]
    pub fn set_mesh(&mut self, vertices: &[f32], triangles: &[u32], edges: &[u32], bbox: &[f32]) {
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
            self.bbox = Some((Vec3::new(bbox[0], bbox[1], bbox[2]), Vec3::new(bbox[3], bbox[4], bbox[5])));
        }
    }

    #[wasm_bindgen(js_name = clearMesh)]
    pub fn clear_mesh(&mut self) {
        self.gpu.clear_mesh();
        self.bbox = None;
        self.rest_vertices.clear();
        self.triangles.clear();
    }

    /// Draw one frame.
    pub fn render(&mut self) -> Result<(), JsError> {
        self.gpu.render(&self.camera, &self.style).map_err(|e| JsError::new(&e))
    }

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
}

impl Viewer {
    pub(super) fn show_rest_character(&mut self) {
        if !self.rest_vertices.is_empty() {
            self.gpu.update_vertices(&self.rest_vertices);
        }
    }

    /// A spatial query on the character as currently drawn (for occlusion tests).
    pub(super) fn current_character_query(&self) -> cagelab_mesh::query::MeshQuery {
        let pos: Vec<DVec3> = match self.cage.as_ref().and_then(|c| c.deformed()) {
            Some(Ok(p)) => p.chunks_exact(3).map(|c| DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64)).collect(),
            _ => self.rest_vertices.chunks_exact(6).map(|c| DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64)).collect(),
        };
        let tris = self.triangles.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect();
        cagelab_mesh::query::MeshQuery::new(&cagelab_mesh::TriMesh::new(pos, tris))
    }
}
