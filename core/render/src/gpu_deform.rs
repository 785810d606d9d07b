//! The renderer's GPU-deformation API: [`Gpu`] methods over its [`GpuDeformer`]. Kept apart from
//! both so `gpu.rs` (which owns the deformer) and `deform_gpu.rs` (the compute passes) do not
//! import each other.

use crate::deform_gpu::{fits, GpuDeformer, Timing};
use crate::gpu::Gpu;

impl Gpu {
    /// Whether rows × cols weights can deform the current mesh on the GPU: WebGPU, the mesh has
    /// `rows` vertices, and every buffer fits the device limits (else the CPU path is used).
    pub fn gpu_deform_fits(&self, rows: usize, cols: usize) -> bool {
        self.backend == "WebGPU"
            && self.mesh.as_ref().is_some_and(|m| {
                m.vertices.size() == rows as u64 * 24
                    && m.triangle_count > 0
                    && fits(&self.device.limits(), rows, cols, m.triangle_count as usize / 3)
            })
    }

    /// Upload weights (column-major cols × rows f32) for GPU deformation of the current mesh
    /// (`triangles` #F×3, the mesh's). Check [`Gpu::gpu_deform_fits`] first.
    pub fn set_gpu_deform_weights(&mut self, rows: usize, cols: usize, wt: &[f32], triangles: &[u32]) -> Result<(), String> {
        if !self.gpu_deform_fits(rows, cols) {
            return Err("the weights do not fit GPU deformation on this device".into());
        }
        let m = self.mesh.as_ref().ok_or("no mesh")?;
        let d = self.deformer.get_or_insert_with(|| GpuDeformer::new(&self.device));
        d.bind(&self.device, &self.queue, rows, cols, wt, triangles, &m.vertices, &m.triangles)
    }

    /// Back to CPU deformation (or nothing bound).
    pub fn clear_gpu_deform(&mut self) {
        if let Some(d) = self.deformer.as_mut() {
            d.unbind();
        }
    }

    /// (rows, cols) of the weights bound for GPU deformation.
    pub fn gpu_deform_bound(&self) -> Option<(usize, usize)> {
        self.deformer.as_ref().and_then(|d| d.bound())
    }

    /// Pose the character on the GPU: `controls` #cols×4 f32. The passes run with the next
    /// frame. False when nothing is bound for GPU deformation.
    pub fn gpu_deform(&mut self, controls: &[f32]) -> bool {
        let (dev, q) = (&self.device, &self.queue);
        self.deformer.as_mut().is_some_and(|d| d.set_controls(dev, q, controls))
    }

    /// Pose by the change of a few controls (`changed`: column, new − old) on the GPU.
    pub fn gpu_deform_delta(&mut self, changed: &[(u32, [f32; 3])]) -> bool {
        let (dev, q) = (&self.device, &self.queue);
        self.deformer.as_mut().is_some_and(|d| d.set_delta(dev, q, changed))
    }

    /// Run a pending GPU deformation now in its own submission (benchmarks).
    pub fn flush_gpu_deform(&mut self) {
        let Some(d) = self.deformer.as_mut().filter(|d| d.is_pending()) else { return };
        let mut enc = self.device.create_command_encoder(&Default::default());
        d.encode(&mut enc, None);
        self.queue.submit([enc.finish()]);
    }

    /// Benchmarks: run a pending GPU deformation now with timestamps around its compute pass;
    /// `done` gets the pass's GPU time in ms, or None (no timestamp-query feature, nothing
    /// pending, or a previous read still in flight; the passes still run).
    pub fn time_gpu_deform(&mut self, done: impl FnOnce(Option<f64>) + 'static) {
        let has_ts = self.device.features().contains(wgpu::Features::TIMESTAMP_QUERY);
        let (device, queue) = (&self.device, &self.queue);
        let Some(d) = self.deformer.as_mut().filter(|d| d.is_pending()) else {
            done(None);
            return;
        };
        let mut enc = device.create_command_encoder(&Default::default());
        if !has_ts || d.timing.as_ref().is_some_and(|t| t.busy.get()) {
            d.encode(&mut enc, None);
            queue.submit([enc.finish()]);
            done(None);
            return;
        }
        let t = d.timing.take().unwrap_or_else(|| Timing::new(device));
        d.encode(
            &mut enc,
            Some(wgpu::ComputePassTimestampWrites {
                query_set: &t.set,
                beginning_of_pass_write_index: Some(0),
                end_of_pass_write_index: Some(1),
            }),
        );
        enc.resolve_query_set(&t.set, 0..2, &t.resolve, 0);
        enc.copy_buffer_to_buffer(&t.resolve, 0, &t.read, 0, 16);
        queue.submit([enc.finish()]);
        let period = queue.get_timestamp_period() as f64;
        let (read, busy) = (t.read.clone(), t.busy.clone());
        busy.set(true);
        t.read.map_async(wgpu::MapMode::Read, .., move |r| {
            let ms = r.ok().and_then(|_| {
                let v = read.get_mapped_range(..).ok()?;
                let ts: [u64; 2] = [u64::from_le_bytes(v[0..8].try_into().ok()?), u64::from_le_bytes(v[8..16].try_into().ok()?)];
                Some(ts[1].saturating_sub(ts[0]) as f64 * period / 1e6)
            });
            read.unmap();
            busy.set(false);
            done(ms);
        });
        d.timing = Some(t);
    }

    /// The device's (maxStorageBufferBindingSize, maxBufferSize) in bytes.
    pub fn storage_limits(&self) -> (u64, u64) {
        let l = self.device.limits();
        (l.max_storage_buffer_binding_size, l.max_buffer_size)
    }

    /// Call `f` when the GPU has finished everything submitted so far.
    pub fn on_gpu_idle(&self, f: impl FnOnce() + Send + 'static) {
        self.queue.on_submitted_work_done(f);
    }
}
