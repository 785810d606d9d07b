//! The wgpu side (wasm32 only): device, surface, pipelines and the buffers of what is drawn.
//! It draws exactly what it was last given; it keeps no model of its own.

use glam::Mat4;
use wgpu::util::DeviceExt;

use crate::style::{srgb_to_linear, Style};
use crate::Camera;

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Uniforms {
    view_proj: [[f32; 4]; 4],
    eye: [f32; 4],
    color: [f32; 4],
    wire: [f32; 4],
    params: [f32; 4],
    clip: [f32; 4],
    clip_on: [f32; 4],
}

/// One triangle mesh on the GPU: interleaved position+normal (6 f32), triangle and edge indices.
pub(crate) struct GpuMesh {
    pub(crate) vertices: wgpu::Buffer,
    pub(crate) triangles: wgpu::Buffer,
    pub(crate) triangle_count: u32,
    edges: wgpu::Buffer,
    edge_count: u32,
    /// One f32 per vertex (weight view).
    scalars: wgpu::Buffer,
}

pub struct Gpu {
    surface: wgpu::Surface<'static>,
    pub(crate) device: wgpu::Device,
    pub(crate) queue: wgpu::Queue,
    config: wgpu::SurfaceConfiguration,
    view_format: wgpu::TextureFormat,
    depth: wgpu::TextureView,
    mesh_pipeline: wgpu::RenderPipeline,
    mesh_blend_pipeline: wgpu::RenderPipeline,
    line_pipeline: wgpu::RenderPipeline,
    colored_line_pipeline: wgpu::RenderPipeline,
    xray_line_pipeline: wgpu::RenderPipeline,
    colored_tri_pipeline: wgpu::RenderPipeline,
    sphere_pipeline: wgpu::RenderPipeline,
    xray_sphere_pipeline: wgpu::RenderPipeline,
    sphere_mesh: (wgpu::Buffer, wgpu::Buffer, u32),
    uniforms: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    pub(crate) mesh: Option<GpuMesh>,
    /// Compute deformation (WebGPU only, created on first use).
    pub(crate) deformer: Option<crate::deform_gpu::GpuDeformer>,
    /// Coloured line overlays by layer (e.g. "cage", "skeleton").
    lines: Vec<(String, LineSet)>,
    /// Coloured, unlit triangle overlays by layer (e.g. the field slice).
    tris: Vec<(String, LineSet)>,
    /// Instanced sphere overlays by layer (e.g. "handles").
    spheres: Vec<(String, SphereSet)>,
    pub(crate) backend: &'static str,
}

/// Coloured lines: vertices #N×6 f32 (position, rgb), indices #E×2.
struct LineSet {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    count: u32,
    xray: bool,
}

/// Spheres: instances #S×8 f32 (centre xyz, radius, rgb, unused).
struct SphereSet {
    instances: wgpu::Buffer,
    count: u32,
    xray: bool,
}

/// Unit icosphere (one subdivision) as position+normal vertices and triangle indices.
fn icosphere() -> (Vec<f32>, Vec<u32>) {
    let t = (1.0 + 5f32.sqrt()) / 2.0;
    let mut v: Vec<glam::Vec3> = [
        [-1.0, t, 0.0], [1.0, t, 0.0], [-1.0, -t, 0.0], [1.0, -t, 0.0],
        [0.0, -1.0, t], [0.0, 1.0, t], [0.0, -1.0, -t], [0.0, 1.0, -t],
        [t, 0.0, -1.0], [t, 0.0, 1.0], [-t, 0.0, -1.0], [-t, 0.0, 1.0],
    ]
    .iter()
    .map(|p| glam::Vec3::from_array(*p).normalize())
    .collect();
    let base: [[u32; 3]; 20] = [
        [0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4], [11, 10, 2], [10, 7, 6],
        [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10],
        [8, 6, 7], [9, 8, 1],
    ];
    let mut tris = Vec::new();
    let mut mid = std::collections::HashMap::new();
    let mut midpoint = |a: u32, b: u32, v: &mut Vec<glam::Vec3>| -> u32 {
        *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
            v.push(((v[a as usize] + v[b as usize]) * 0.5).normalize());
            (v.len() - 1) as u32
        })
    };
    for [a, b, c] in base {
        let ab = midpoint(a, b, &mut v);
        let bc = midpoint(b, c, &mut v);
        let ca = midpoint(c, a, &mut v);
        tris.extend_from_slice(&[a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca]);
    }
    let verts = v.iter().flat_map(|p| [p.x, p.y, p.z, p.x, p.y, p.z]).collect();
    (verts, tris)
}

const DEPTH: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

fn depth_view(device: &wgpu::Device, w: u32, h: u32) -> wgpu::TextureView {
    device
        .create_texture(&wgpu::TextureDescriptor {
            label: Some("depth"),
            size: wgpu::Extent3d { width: w.max(1), height: h.max(1), depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: DEPTH,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            view_formats: &[],
        })
        .create_view(&Default::default())
}

impl Gpu {
    /// Create the renderer on `canvas` (w×h pixels). Tries WebGPU, falls back to WebGL2.
    pub async fn new(canvas: web_sys::HtmlCanvasElement, w: u32, h: u32) -> Result<Gpu, String> {
        let desc = wgpu::InstanceDescriptor {
            backends: wgpu::Backends::BROWSER_WEBGPU | wgpu::Backends::GL,
            ..wgpu::InstanceDescriptor::new_without_display_handle()
        };
        let instance = wgpu::util::new_instance_with_webgpu_detection(desc).await;
        let surface = instance
            .create_surface(wgpu::SurfaceTarget::Canvas(canvas))
            .map_err(|e| format!("could not create a drawing surface on the canvas: {e}"))?;
        let adapter = instance
            .request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                force_fallback_adapter: false,
                compatible_surface: Some(&surface),
                apply_limit_buckets: false,
            })
            .await
            .map_err(|e| format!("no WebGPU or WebGL2 adapter: {e}"))?;
        let backend = match adapter.get_info().backend {
            wgpu::Backend::BrowserWebGpu => "WebGPU",
            wgpu::Backend::Gl => "WebGL2",
            _ => "unknown",
        };
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("cagelab"),
                // Timestamps time the deformation passes in benchmarks (WebGPU, when offered).
                required_features: if backend == "WebGPU" {
                    adapter.features() & wgpu::Features::TIMESTAMP_QUERY
                } else {
                    wgpu::Features::empty()
                },
                // WebGPU: everything the adapter offers (storage buffers large enough for the
                // weights of GPU deformation); WebGL2: the downlevel limits.
                required_limits: if backend == "WebGPU" {
                    adapter.limits()
                } else {
                    wgpu::Limits::downlevel_webgl2_defaults().using_resolution(adapter.limits())
                },
                ..Default::default()
            })
            .await
            .map_err(|e| format!("could not open the GPU device: {e}"))?;
        let mut config = surface
            .get_default_config(&adapter, w.max(1), h.max(1))
            .ok_or("the canvas surface is not supported by this adapter")?;
        // Render through an sRGB view so lighting is done in linear space on every backend.
        let view_format = config.format.add_srgb_suffix();
        if view_format != config.format {
            config.view_formats.push(view_format);
        }
        config.alpha_mode = wgpu::CompositeAlphaMode::Opaque;
        surface.configure(&device, &config);

        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("mesh"),
            source: wgpu::ShaderSource::Wgsl(include_str!("shader.wgsl").into()),
        });
        let bgl = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("uniforms"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("uniforms"),
            size: std::mem::size_of::<Uniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("uniforms"),
            layout: &bgl,
            entries: &[wgpu::BindGroupEntry { binding: 0, resource: uniforms.as_entire_binding() }],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("mesh"),
            bind_group_layouts: &[Some(&bgl)],
            immediate_size: 0,
        });
        let attrs = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];
        let vbl = wgpu::VertexBufferLayout {
            array_stride: 24,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &attrs,
        };
        let scalar_attrs = wgpu::vertex_attr_array![2 => Float32];
        let scalar_layout =
            wgpu::VertexBufferLayout { array_stride: 4, step_mode: wgpu::VertexStepMode::Vertex, attributes: &scalar_attrs };
        let make = |label: &str,
                    vs: &str,
                    fs: &str,
                    topology: wgpu::PrimitiveTopology,
                    blend: Option<wgpu::BlendState>,
                    depth_write: bool,
                    depth_compare: wgpu::CompareFunction| {
            let with_scalars = vs == "vs_mesh";
            let buffers: Vec<Option<wgpu::VertexBufferLayout>> = if with_scalars {
                vec![Some(vbl.clone()), Some(scalar_layout.clone())]
            } else {
                vec![Some(vbl.clone())]
            };
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(&layout),
                vertex: wgpu::VertexState {
                    module: &shader,
                    entry_point: Some(vs),
                    compilation_options: Default::default(),
                    buffers: &buffers,
                },
                primitive: wgpu::PrimitiveState { topology, cull_mode: None, ..Default::default() },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH,
                    depth_write_enabled: Some(depth_write),
                    depth_compare: Some(depth_compare),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &shader,
                    entry_point: Some(fs),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format: view_format,
                        blend,
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let tri = wgpu::PrimitiveTopology::TriangleList;
        let lines = wgpu::PrimitiveTopology::LineList;
        let always = wgpu::CompareFunction::Always;
        let mesh_pipeline = make("mesh", "vs_mesh", "fs_mesh", tri, None, true, wgpu::CompareFunction::LessEqual);
        let mesh_blend_pipeline =
            make("mesh-see-through", "vs_mesh", "fs_mesh", tri, Some(wgpu::BlendState::ALPHA_BLENDING), false, wgpu::CompareFunction::LessEqual);
        let line_pipeline = make("wire", "vs_line", "fs_line", lines, None, true, wgpu::CompareFunction::LessEqual);
        let colored_line_pipeline = make("overlay-lines", "vs_colored", "fs_colored", lines, None, true, wgpu::CompareFunction::LessEqual);
        // X-ray overlays (the skeleton inside the character) ignore depth.
        let xray_line_pipeline = make("overlay-lines-xray", "vs_colored", "fs_colored", lines, None, false, always);
        let colored_tri_pipeline = make("overlay-tris", "vs_colored", "fs_colored", tri, None, true, wgpu::CompareFunction::LessEqual);
        let inst_attrs = wgpu::vertex_attr_array![2 => Float32x4, 3 => Float32x4];
        let make_spheres = |write: bool, compare: wgpu::CompareFunction| device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("spheres"),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &shader,
                entry_point: Some("vs_sphere"),
                compilation_options: Default::default(),
                buffers: &[
                    Some(vbl.clone()),
                    Some(wgpu::VertexBufferLayout {
                        array_stride: 32,
                        step_mode: wgpu::VertexStepMode::Instance,
                        attributes: &inst_attrs,
                    }),
                ],
            },
            primitive: wgpu::PrimitiveState { cull_mode: Some(wgpu::Face::Back), ..Default::default() },
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH,
                depth_write_enabled: Some(write),
                depth_compare: Some(compare),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &shader,
                entry_point: Some("fs_sphere"),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState { format: view_format, blend: None, write_mask: wgpu::ColorWrites::ALL })],
            }),
            multiview_mask: None,
            cache: None,
        });
        let sphere_pipeline = make_spheres(true, wgpu::CompareFunction::LessEqual);
        let xray_sphere_pipeline = make_spheres(false, always);
        let (sv, si) = icosphere();
        let sphere_mesh = (
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("sphere-v"),
                contents: bytemuck::cast_slice(&sv),
                usage: wgpu::BufferUsages::VERTEX,
            }),
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("sphere-i"),
                contents: bytemuck::cast_slice(&si),
                usage: wgpu::BufferUsages::INDEX,
            }),
            si.len() as u32,
        );
        let depth = depth_view(&device, config.width, config.height);
        Ok(Gpu {
            surface,
            device,
            queue,
            config,
            view_format,
            depth,
            mesh_pipeline,
            mesh_blend_pipeline,
            line_pipeline,
            colored_line_pipeline,
            xray_line_pipeline,
            colored_tri_pipeline,
            sphere_pipeline,
            xray_sphere_pipeline,
            sphere_mesh,
            uniforms,
            bind_group,
            mesh: None,
            deformer: None,
            lines: Vec::new(),
            tris: Vec::new(),
            spheres: Vec::new(),
            backend,
        })
    }

    /// "WebGPU" or "WebGL2".
    pub fn backend(&self) -> &'static str {
        self.backend
    }

    pub fn size(&self) -> (u32, u32) {
        (self.config.width, self.config.height)
    }

    /// Resize the drawing buffer (device pixels).
    pub fn resize(&mut self, w: u32, h: u32) {
        let (w, h) = (w.clamp(1, 8192), h.clamp(1, 8192));
        if (w, h) == self.size() {
            return;
        }
        self.config.width = w;
        self.config.height = h;
        self.surface.configure(&self.device, &self.config);
        self.depth = depth_view(&self.device, w, h);
    }

    /// Upload a mesh. `vertices`: #V×6 f32 (position, normal); `triangles`: #F×3; `edges`: #E×2.
    pub fn set_mesh(&mut self, vertices: &[f32], triangles: &[u32], edges: &[u32]) {
        let buf = |label, bytes: &[u8], usage| {
            self.device.create_buffer_init(&wgpu::util::BufferInitDescriptor { label: Some(label), contents: bytes, usage })
        };
        let v = wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST;
        let i = wgpu::BufferUsages::INDEX;
        // WebGPU: the compute deformation writes the vertex buffer and reads the triangles.
        let gpu_deform = if self.backend == "WebGPU" { wgpu::BufferUsages::STORAGE } else { wgpu::BufferUsages::empty() };
        let (v_mesh, i_mesh) = (v | gpu_deform, i | gpu_deform);
        if let Some(d) = self.deformer.as_mut() {
            d.unbind();
        }
        // Empty buffers are not allowed: pad with one element.
        let pad = |s: &[u32]| if s.is_empty() { vec![0u32; 2] } else { s.to_vec() };
        self.mesh = Some(GpuMesh {
            vertices: buf("vertices", bytemuck::cast_slice(if vertices.is_empty() { &[0f32; 6] } else { vertices }), v_mesh),
            triangles: buf("triangles", bytemuck::cast_slice(&pad(triangles)), i_mesh),
            triangle_count: triangles.len() as u32,
            edges: buf("edges", bytemuck::cast_slice(&pad(edges)), i),
            edge_count: edges.len() as u32,
            scalars: buf("scalars", bytemuck::cast_slice(&vec![0f32; (vertices.len() / 6).max(1)]), v),
        });
    }

    /// Replace vertex data in place (same vertex count), e.g. for a deformed pose.
    pub fn update_vertices(&mut self, vertices: &[f32]) {
        if let Some(m) = &self.mesh {
            if (vertices.len() * 4) as u64 == m.vertices.size() {
                if let Some(d) = self.deformer.as_mut() {
                    d.cancel_pending();
                }
                self.queue.write_buffer(&m.vertices, 0, bytemuck::cast_slice(vertices));
            }
        }
    }

    /// Set (or replace, or with empty data remove) the coloured line layer `name`.
    /// `vertices`: #N×6 f32 (x y z r g b, linear colour); `indices`: #E×2. Layers whose name
    /// starts with "xray" are drawn through the character (no depth test), after it.
    pub fn set_lines(&mut self, name: &str, vertices: &[f32], indices: &[u32]) {
        self.lines.retain(|(n, _)| n != name);
        if vertices.is_empty() || indices.is_empty() {
            return;
        }
        let set = LineSet {
            vertices: self.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("lines-v"),
                contents: bytemuck::cast_slice(vertices),
                usage: wgpu::BufferUsages::VERTEX,
            }),
            indices: self.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("lines-i"),
                contents: bytemuck::cast_slice(indices),
                usage: wgpu::BufferUsages::INDEX,
            }),
            count: indices.len() as u32,
            xray: name.starts_with("xray"),
        };
        self.lines.push((name.to_string(), set));
    }

    /// Set (or replace, or with empty data remove) the unlit coloured triangle layer `name`.
    /// `vertices`: #N×6 f32 (x y z r g b, linear colour); `indices`: #F×3.
    pub fn set_triangles(&mut self, name: &str, vertices: &[f32], indices: &[u32]) {
        self.tris.retain(|(n, _)| n != name);
        if vertices.is_empty() || indices.is_empty() {
            return;
        }
        let set = LineSet {
            vertices: self.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("tris-v"),
                contents: bytemuck::cast_slice(vertices),
                usage: wgpu::BufferUsages::VERTEX,
            }),
            indices: self.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("tris-i"),
                contents: bytemuck::cast_slice(indices),
                usage: wgpu::BufferUsages::INDEX,
            }),
            count: indices.len() as u32,
            xray: false,
        };
        self.tris.push((name.to_string(), set));
    }

    /// Set (or replace, or with empty data remove) the sphere layer `name`.
    /// `instances`: #S×8 f32 (centre xyz, radius, r g b linear, unused).
    pub fn set_spheres(&mut self, name: &str, instances: &[f32]) {
        self.spheres.retain(|(n, _)| n != name);
        if instances.len() < 8 {
            return;
        }
        let set = SphereSet {
            instances: self.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("spheres"),
                contents: bytemuck::cast_slice(instances),
                usage: wgpu::BufferUsages::VERTEX,
            }),
            count: (instances.len() / 8) as u32,
            xray: name.starts_with("xray"),
        };
        self.spheres.push((name.to_string(), set));
    }

    /// Per-vertex scalars for the weight view (#V f32; other lengths are ignored).
    pub fn set_scalars(&mut self, s: &[f32]) {
        if let Some(m) = &self.mesh {
            if (s.len() * 4) as u64 == m.scalars.size() {
                self.queue.write_buffer(&m.scalars, 0, bytemuck::cast_slice(s));
            }
        }
    }

    pub fn clear_mesh(&mut self) {
        self.mesh = None;
        if let Some(d) = self.deformer.as_mut() {
            d.unbind();
        }
    }

    /// Draw one frame.
    pub fn render(&mut self, camera: &Camera, style: &Style) -> Result<(), String> {
        let frame = match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t) | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                self.surface.configure(&self.device, &self.config);
                return Ok(());
            }
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => return Ok(()),
            _ => return Err("the GPU surface reported a validation error".into()),
        };
        let view = frame.texture.create_view(&wgpu::TextureViewDescriptor {
            format: Some(self.view_format),
            ..Default::default()
        });
        let (w, h) = self.size();
        let vp: Mat4 = camera.view_proj(w as f32 / h as f32);
        let lin = |c: [f32; 3]| c.map(srgb_to_linear);
        let [r, g, b] = lin(style.color);
        let [wr, wg, wb] = lin(style.wire_color);
        let eye = camera.eye();
        let u = Uniforms {
            view_proj: vp.to_cols_array_2d(),
            eye: [eye.x, eye.y, eye.z, 1.0],
            color: [r, g, b, style.opacity.clamp(0.05, 1.0)],
            wire: [wr, wg, wb, 1.0],
            params: [
                style.shading.code(),
                0.22,
                if style.weight_scale > 0.0 { 1.0 } else { 0.0 },
                style.weight_scale,
            ],
            clip: style.clip.unwrap_or([0.0; 4]),
            clip_on: [if style.clip.is_some() { 1.0 } else { 0.0 }, 0.0, 0.0, 0.0],
        };
        self.queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&u));
        let [br, bg, bb] = lin(style.background);
        let mut enc = self.device.create_command_encoder(&Default::default());
        if let Some(d) = self.deformer.as_mut() {
            d.encode(&mut enc, None);
        }
        {
            let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("main"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color { r: br as f64, g: bg as f64, b: bb as f64, a: 1.0 }),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &self.depth,
                    depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(1.0), store: wgpu::StoreOp::Store }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_bind_group(0, &self.bind_group, &[]);
            let see_through = style.opacity < 0.999;
            if let Some(m) = &self.mesh {
                pass.set_vertex_buffer(0, m.vertices.slice(..));
                if style.wireframe && m.edge_count > 0 {
                    pass.set_pipeline(&self.line_pipeline);
                    pass.set_index_buffer(m.edges.slice(..), wgpu::IndexFormat::Uint32);
                    pass.draw_indexed(0..m.edge_count, 0, 0..1);
                }
                if style.show_mesh && m.triangle_count > 0 && !see_through {
                    pass.set_pipeline(&self.mesh_pipeline);
                    pass.set_vertex_buffer(1, m.scalars.slice(..));
                    pass.set_index_buffer(m.triangles.slice(..), wgpu::IndexFormat::Uint32);
                    pass.draw_indexed(0..m.triangle_count, 0, 0..1);
                }
            }
            // Overlays after the opaque character, before a see-through one.
            for (_, t) in &self.tris {
                pass.set_pipeline(&self.colored_tri_pipeline);
                pass.set_vertex_buffer(0, t.vertices.slice(..));
                pass.set_index_buffer(t.indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..t.count, 0, 0..1);
            }
            for (_, l) in self.lines.iter().filter(|(_, l)| !l.xray) {
                pass.set_pipeline(&self.colored_line_pipeline);
                pass.set_vertex_buffer(0, l.vertices.slice(..));
                pass.set_index_buffer(l.indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..l.count, 0, 0..1);
            }
            for (_, sp) in self.spheres.iter().filter(|(_, s)| !s.xray) {
                pass.set_pipeline(&self.sphere_pipeline);
                pass.set_vertex_buffer(0, self.sphere_mesh.0.slice(..));
                pass.set_vertex_buffer(1, sp.instances.slice(..));
                pass.set_index_buffer(self.sphere_mesh.1.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..self.sphere_mesh.2, 0, 0..sp.count);
            }
            if let Some(m) = &self.mesh {
                if style.show_mesh && m.triangle_count > 0 && see_through {
                    pass.set_pipeline(&self.mesh_blend_pipeline);
                    pass.set_vertex_buffer(0, m.vertices.slice(..));
                    pass.set_vertex_buffer(1, m.scalars.slice(..));
                    pass.set_index_buffer(m.triangles.slice(..), wgpu::IndexFormat::Uint32);
                    pass.draw_indexed(0..m.triangle_count, 0, 0..1);
                }
            }
            for (_, l) in self.lines.iter().filter(|(_, l)| l.xray) {
                pass.set_pipeline(&self.xray_line_pipeline);
                pass.set_vertex_buffer(0, l.vertices.slice(..));
                pass.set_index_buffer(l.indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..l.count, 0, 0..1);
            }
            for (_, sp) in self.spheres.iter().filter(|(_, s)| s.xray) {
                pass.set_pipeline(&self.xray_sphere_pipeline);
                pass.set_vertex_buffer(0, self.sphere_mesh.0.slice(..));
                pass.set_vertex_buffer(1, sp.instances.slice(..));
                pass.set_index_buffer(self.sphere_mesh.1.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..self.sphere_mesh.2, 0, 0..sp.count);
            }
        }
        self.queue.submit([enc.finish()]);
        self.queue.present(frame);
        Ok(())
    }
}
