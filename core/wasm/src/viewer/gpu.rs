//! The viewer's GPU deformation path (WebGPU): after a bind the weights go to the GPU when they
//! fit its limits, and each pose only uploads the control list (cage vertices, plus s_j n'_j per
//! face for Green), or while dragging only the change of the few controls that moved; the compute
//! passes write positions and normals into the vertex buffer.
//! Otherwise (WebGL2, weights too large, or the `setForceCpuDeform` test hook) the CPU path of
//! `CageView::deformed_incremental` is used.

use std::cell::RefCell;
use wasm_bindgen::prelude::*;

use cagelab_edit::cage_view::GpuPose;
use super::Viewer;

thread_local! {
    /// Resolvers of `gpuIdle` promises, called when the submitted GPU work is done.
    static IDLE: RefCell<Vec<js_sys::Function>> = const { RefCell::new(Vec::new()) };
}

impl Viewer {
    /// Pick the deformation path for the current binding and upload the weights for the GPU one.
    pub(crate) fn sync_deform_path(&mut self) {
        self.gpu_deform = false;
        self.gpu.clear_gpu_deform();
        let Some(c) = self.cage.as_mut() else { return };
        c.invalidate();
        let Some((_, d)) = c.bound.as_ref() else { return };
        if self.force_cpu || !self.gpu.gpu_deform_fits(d.rows(), d.cols()) {
            return;
        }
        match self.gpu.set_gpu_deform_weights(d.rows(), d.cols(), d.data(), &self.triangles) {
            Ok(()) => self.gpu_deform = true,
            Err(e) => web_sys::console::warn_1(&JsValue::from_str(&format!("GPU deformation off: {e}"))),
        }
    }

    /// The GPU path of a re-deformation; false when the CPU path must do it.
    pub(crate) fn redeform_gpu(&mut self) -> bool {
        if !self.gpu_deform {
            return false;
        }
        let Some(c) = self.cage.as_mut() else { return false };
        let ok = match c.gpu_pose() {
            Some(Ok(GpuPose::Full(k))) => self.gpu.gpu_deform(&k),
            Some(Ok(GpuPose::Delta(ch))) => self.gpu.gpu_deform_delta(&ch),
            _ => false,
        };
        if !ok {
            c.invalidate(); // the next pose is a full product again
        }
        ok
    }
}

#[wasm_bindgen]
impl Viewer {
    /// How the character is deformed: "gpu", "cpu", or "" when no coordinates are bound.
    #[wasm_bindgen(js_name = deformPath)]
    pub fn deform_path(&self) -> String {
        match self.cage.as_ref().and_then(|c| c.bound.as_ref()) {
            None => String::new(),
            Some(_) if self.gpu_deform => "gpu".into(),
            Some(_) => "cpu".into(),
        }
    }

    /// Test hook: force the CPU deformation path (true) or let the viewer choose (false).
    #[wasm_bindgen(js_name = setForceCpuDeform)]
    pub fn set_force_cpu_deform(&mut self, on: bool) {
        self.force_cpu = on;
        self.sync_deform_path();
        self.redeform();
    }

    /// Benchmarks: re-pose with the current cage and run the GPU passes now, in their own
    /// submission (no draw). False on the CPU path.
    #[wasm_bindgen(js_name = gpuDeformNow)]
    pub fn gpu_deform_now(&mut self) -> bool {
        if let Some(c) = self.cage.as_mut() {
            c.invalidate(); // time the full product, not a (empty) delta
        }
        let ok = self.redeform_gpu();
        self.gpu.flush_gpu_deform();
        ok
    }

    /// Benchmarks: like `gpuDeformNow`, with GPU timestamps around the compute pass. Resolves to
    /// the pass's GPU time in ms, or undefined without the timestamp-query feature.
    #[wasm_bindgen(js_name = gpuDeformTimed)]
    pub fn gpu_deform_timed(&mut self) -> js_sys::Promise {
        let mut res: Option<js_sys::Function> = None;
        let p = js_sys::Promise::new(&mut |resolve, _| res = Some(resolve));
        if let Some(c) = self.cage.as_mut() {
            c.invalidate();
        }
        self.redeform_gpu();
        self.gpu.time_gpu_deform(move |ms| {
            if let Some(f) = res {
                let _ = f.call1(&JsValue::NULL, &ms.map(JsValue::from_f64).unwrap_or(JsValue::UNDEFINED));
            }
        });
        p
    }

    /// [maxStorageBufferBindingSize, maxBufferSize] of the device, bytes (what GPU deformation
    /// checks the weights against).
    #[wasm_bindgen(js_name = gpuStorageLimits)]
    pub fn gpu_storage_limits(&self) -> Vec<f64> {
        let (a, b) = self.gpu.storage_limits();
        vec![a as f64, b as f64]
    }

    /// A promise resolved when the GPU has finished the work submitted so far.
    #[wasm_bindgen(js_name = gpuIdle)]
    pub fn gpu_idle(&self) -> js_sys::Promise {
        let p = js_sys::Promise::new(&mut |resolve, _| IDLE.with(|w| w.borrow_mut().push(resolve)));
        // Callbacks come in submission order: each resolves the oldest waiter.
        self.gpu.on_gpu_idle(|| {
            let f = IDLE.with(|w| {
                let mut w = w.borrow_mut();
                (!w.is_empty()).then(|| w.remove(0))
            });
            if let Some(f) = f {
                let _ = f.call0(&JsValue::NULL);
            }
        });
        p
    }
}
