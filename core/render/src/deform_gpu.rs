//! Cage deformation on the GPU (WebGPU only; wasm32): the bound weights live in a storage buffer
//! (f32, column-major cols × rows, each column padded to a multiple of 4 rows), the per-pose control
//! list K (one vec4 per control, ≤ 4096 controls) is written to a uniform buffer each frame, and
//! two compute passes (`deform.wgsl`) write deformed positions and recomputed normals straight
//! into the character's vertex buffer, so nothing goes back to the CPU.

use crate::adjacency::vertex_faces;
use std::cell::Cell;
use std::rc::Rc;
use wgpu::util::DeviceExt;

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Params {
    rows: u32,
    cols: u32,
    quads: u32,
    stride_positions: u32,
    stride_normals: u32,
    _pad: [u32; 3],
}

/// Controls the uniform array in deform.wgsl holds (`MAX_CONTROLS`, 64 KiB of vec4).
pub const MAX_CONTROLS: usize = 4096;

fn entry(binding: u32, buffer: &wgpu::Buffer) -> wgpu::BindGroupEntry<'_> {
    wgpu::BindGroupEntry { binding, resource: buffer.as_entire_binding() }
}

/// Invocations per workgroup (must match `@workgroup_size` in deform.wgsl).
const WG: u32 = 64;

/// Bound weights and the bind groups on the current mesh's buffers.
struct Bound {
    rows: u32,
    cols: u32,
    /// The full-product parameters (a delta update writes its own count of controls).
    params: Params,
    params_buf: wgpu::Buffer,
    controls: wgpu::Buffer,
    /// Delta updates: column index of each changed control.
    columns: wgpu::Buffer,
    positions_bg: wgpu::BindGroup,
    delta_bg: wgpu::BindGroup,
    normals_bg: wgpu::BindGroup,
    /// 2D dispatch sizes of the positions pass (one invocation per 4 rows) and the normals pass.
    groups_positions: (u32, u32),
    groups_normals: (u32, u32),
    // Kept alive for the bind groups.
    _weights: wgpu::Buffer,
    _offsets: wgpu::Buffer,
    _faces: wgpu::Buffer,
}

pub struct GpuDeformer {
    positions: wgpu::ComputePipeline,
    delta: wgpu::ComputePipeline,
    normals: wgpu::ComputePipeline,
    bound: Option<Bound>,
    /// What runs before the next draw: nothing, a full product, or a delta update.
    pending: Pending,
    /// Timestamp queries around the passes (benchmarks), created on first use.
    pub(crate) timing: Option<Timing>,
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Pending {
    None,
    Full,
    Delta,
}

/// Two timestamps, resolved and copied to a mappable buffer; `busy` while a read is in flight.
pub(crate) struct Timing {
    pub(crate) set: wgpu::QuerySet,
    pub(crate) resolve: wgpu::Buffer,
    pub(crate) read: wgpu::Buffer,
    pub(crate) busy: Rc<Cell<bool>>,
}

impl Timing {
    pub(crate) fn new(device: &wgpu::Device) -> Timing {
        let buf = |label, usage| device.create_buffer(&wgpu::BufferDescriptor { label: Some(label), size: 16, usage, mapped_at_creation: false });
        Timing {
            set: device.create_query_set(&wgpu::QuerySetDescriptor { label: Some("deform-time"), ty: wgpu::QueryType::Timestamp, count: 2 }),
            resolve: buf("deform-time-resolve", wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC),
            read: buf("deform-time-read", wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST),
            busy: Rc::new(Cell::new(false)),
        }
    }
}

/// Whether a rows × cols f32 weight matrix (and the rest) fits the device's buffer limits.
pub fn fits(limits: &wgpu::Limits, rows: usize, cols: usize, triangles: usize) -> bool {
    let bind = limits.max_storage_buffer_binding_size;
    let buf = limits.max_buffer_size;
    let w = rows.div_ceil(4) as u64 * 4 * cols as u64 * 4;
    let v = rows as u64 * 24;
    let max = bind.min(buf);
    rows > 0
        && cols > 0
        && limits.max_storage_buffers_per_shader_stage >= 4
        && limits.max_compute_invocations_per_workgroup >= WG
        && limits.max_compute_workgroup_size_x >= WG
        && cols <= MAX_CONTROLS
        && limits.max_uniform_buffer_binding_size >= (MAX_CONTROLS * 16) as u64
        && w <= max
        && v <= max
        && (cols as u64 * 16) <= max
        && (triangles as u64 * 12) <= max
}

impl GpuDeformer {
    pub fn new(device: &wgpu::Device) -> GpuDeformer {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("deform"),
            source: wgpu::ShaderSource::Wgsl(include_str!("deform.wgsl").into()),
        });
        let make = |entry: &str| {
            device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(entry),
                layout: None,
                module: &module,
                entry_point: Some(entry),
                compilation_options: Default::default(),
                cache: None,
            })
        };
        GpuDeformer {
            positions: make("cs_positions"),
            delta: make("cs_delta"),
            normals: make("cs_normals"),
            bound: None,
            pending: Pending::None,
            timing: None,
        }
    }

    /// Upload weights `wt` (column-major cols × rows f32) for the mesh whose interleaved vertex
    /// buffer (#rows×6 f32, STORAGE usage) and triangle buffer (#F×3 u32, STORAGE usage) are given.
    #[allow(clippy::too_many_arguments)]
    pub fn bind(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        rows: usize,
        cols: usize,
        wt: &[f32],
        triangles: &[u32],
        vertex_buffer: &wgpu::Buffer,
        triangle_buffer: &wgpu::Buffer,
    ) -> Result<(), String> {
        self.bound = None;
        self.pending = Pending::None;
        if wt.len() != rows * cols || vertex_buffer.size() != rows as u64 * 24 || triangles.is_empty() {
            return Err("the weights do not match the mesh on the GPU".into());
        }
        // Each column padded to a multiple of 4 rows (zeros: buffers start zeroed), one write per column.
        let rows4 = rows.div_ceil(4) * 4;
        let weights = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("deform-weights"),
            size: (rows4 * cols * 4) as u64,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        if rows4 == rows {
            queue.write_buffer(&weights, 0, bytemuck::cast_slice(wt));
        } else {
            for (c, col) in wt.chunks_exact(rows).enumerate() {
                queue.write_buffer(&weights, (c * rows4 * 4) as u64, bytemuck::cast_slice(col));
            }
        }
        let controls = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("deform-controls"),
            size: (MAX_CONTROLS * 16) as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let (off, faces) = vertex_faces(rows, triangles);
        let init = |label, data: &[u32]| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: bytemuck::cast_slice(if data.is_empty() { &[0u32] } else { data }),
                usage: wgpu::BufferUsages::STORAGE,
            })
        };
        let offsets = init("deform-offsets", &off);
        let faces = init("deform-faces", &faces);
        let max = device.limits().max_compute_workgroups_per_dimension.max(1);
        let grid = |n: u32| {
            let groups = n.div_ceil(WG).max(1);
            let gx = groups.min(max);
            (gx, groups.div_ceil(gx))
        };
        let quads = (rows4 / 4) as u32;
        let (gp, gn) = (grid(quads), grid(rows as u32));
        let p = Params {
            rows: rows as u32,
            cols: cols as u32,
            quads,
            stride_positions: gp.0 * WG,
            stride_normals: gn.0 * WG,
            _pad: [0; 3],
        };
        let params = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("deform-params"),
            contents: bytemuck::bytes_of(&p),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        let columns = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("deform-delta-columns"),
            size: (MAX_CONTROLS * 4) as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let delta_bg = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("deform-delta"),
            layout: &self.delta.get_bind_group_layout(0),
            entries: &[entry(0, &params), entry(1, &weights), entry(2, &controls), entry(3, vertex_buffer), entry(7, &columns)],
        });
        let positions_bg = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("deform-positions"),
            layout: &self.positions.get_bind_group_layout(0),
            entries: &[entry(0, &params), entry(1, &weights), entry(2, &controls), entry(3, vertex_buffer)],
        });
        let normals_bg = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("deform-normals"),
            layout: &self.normals.get_bind_group_layout(0),
            entries: &[entry(0, &params), entry(3, vertex_buffer), entry(4, triangle_buffer), entry(5, &offsets), entry(6, &faces)],
        });
        self.bound = Some(Bound {
            rows: rows as u32,
            cols: cols as u32,
            params: p,
            params_buf: params,
            controls,
            columns,
            positions_bg,
            delta_bg,
            normals_bg,
            groups_positions: gp,
            groups_normals: gn,
            _weights: weights,
            _offsets: offsets,
            _faces: faces,
        });
        Ok(())
    }

    /// Forget the weights (mesh replaced, binding cleared, or the CPU path takes over).
    pub fn unbind(&mut self) {
        self.bound = None;
        self.pending = Pending::None;
    }

    /// (rows, cols) of the bound weights.
    pub fn bound(&self) -> Option<(usize, usize)> {
        self.bound.as_ref().map(|b| (b.rows as usize, b.cols as usize))
    }

    /// Submit what is pending now, so its inputs can be overwritten.
    fn submit_pending(&mut self, device: &wgpu::Device, queue: &wgpu::Queue) {
        if self.pending != Pending::None {
            let mut enc = device.create_command_encoder(&Default::default());
            self.encode(&mut enc, None);
            queue.submit([enc.finish()]);
        }
    }

    /// New pose: `controls` #cols×4 f32 (x y z, unused), a full product. False when unbound or
    /// the size differs.
    pub fn set_controls(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, controls: &[f32]) -> bool {
        if self.bound.as_ref().is_none_or(|b| controls.len() != b.cols as usize * 4) {
            return false;
        }
        self.submit_pending(device, queue);
        let Some(b) = &self.bound else { return false };
        queue.write_buffer(&b.params_buf, 0, bytemuck::bytes_of(&b.params));
        queue.write_buffer(&b.controls, 0, bytemuck::cast_slice(controls));
        self.pending = Pending::Full;
        true
    }

    /// A pose that changes only a few controls: `changed` (column, new − old), added to the
    /// current positions. False when unbound or a column is out of range (then pose in full).
    pub fn set_delta(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, changed: &[(u32, [f32; 3])]) -> bool {
        let Some(cols) = self.bound.as_ref().map(|b| b.cols) else { return false };
        if changed.len() > MAX_CONTROLS || changed.iter().any(|(c, _)| *c >= cols) {
            return false;
        }
        if changed.is_empty() {
            return true;
        }
        self.submit_pending(device, queue);
        let Some(b) = &self.bound else { return false };
        let k: Vec<f32> = changed.iter().flat_map(|(_, d)| [d[0], d[1], d[2], 0.0]).collect();
        let idx: Vec<u32> = changed.iter().map(|(c, _)| *c).collect();
        let p = Params { cols: changed.len() as u32, ..b.params };
        queue.write_buffer(&b.params_buf, 0, bytemuck::bytes_of(&p));
        queue.write_buffer(&b.controls, 0, bytemuck::cast_slice(&k));
        queue.write_buffer(&b.columns, 0, bytemuck::cast_slice(&idx));
        self.pending = Pending::Delta;
        true
    }

    /// Don't run the pending passes (the vertex buffer was overwritten from the CPU).
    pub fn cancel_pending(&mut self) {
        self.pending = Pending::None;
    }

    /// Record the two passes if a pose is pending (before the frame's render pass).
    pub fn encode(&mut self, enc: &mut wgpu::CommandEncoder, timestamps: Option<wgpu::ComputePassTimestampWrites<'_>>) {
        let Some(b) = self.bound.as_ref().filter(|_| self.pending != Pending::None) else { return };
        let delta = self.pending == Pending::Delta;
        self.pending = Pending::None;
        let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some("deform"), timestamp_writes: timestamps });
        if delta {
            pass.set_pipeline(&self.delta);
            pass.set_bind_group(0, &b.delta_bg, &[]);
        } else {
            pass.set_pipeline(&self.positions);
            pass.set_bind_group(0, &b.positions_bg, &[]);
        }
        pass.dispatch_workgroups(b.groups_positions.0, b.groups_positions.1, 1);
        // WebGPU orders dispatches in a pass: the normals see every deformed position.
        pass.set_pipeline(&self.normals);
        pass.set_bind_group(0, &b.normals_bg, &[]);
        pass.dispatch_workgroups(b.groups_normals.0, b.groups_normals.1, 1);
    }

    pub fn is_pending(&self) -> bool {
        self.pending != Pending::None
    }
}
