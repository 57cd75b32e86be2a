//! The wgpu side: one pipeline per kind of primitive (lit meshes, transparent meshes,
//! lines, points), GPU buffers that are rewritten only when their content changes, an
//! offscreen [`RenderTarget`] (MSAA colour resolved into a sampleable texture, depth)
//! and a [`Blit`] that draws a rendered target into someone else's render pass (the
//! app's egui pass). Nothing here knows egui.

use super::camera::OrbitCamera;
use super::palette;
use super::primitives::Vertex;
use super::scene::{LineInstance, MeshInstance, MeshSource, PointInstance, Scene};
use bytemuck::{Pod, Zeroable};
use std::collections::HashMap;
use std::ops::Range;
use wgpu::util::DeviceExt;

/// Depth buffer format.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// The colour format of offscreen targets (PNG bytes come out as they are).
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct FrameUniform {
    view_proj: [[f32; 4]; 4],
    eye: [f32; 4],
    light: [f32; 4],
    viewport: [f32; 4],
}

fn shader_source(body: &str) -> String {
    format!("{}\n{}", include_str!("../../shaders/frame.wgsl"), body)
}

/// A colour (+ MSAA) and depth target to render into, with a single-sample texture that
/// holds the result (sampleable and copyable).
pub struct RenderTarget {
    /// Size in pixels.
    pub size: [u32; 2],
    /// MSAA sample count.
    pub samples: u32,
    /// The resolved colour texture.
    pub texture: wgpu::Texture,
    /// View of [`RenderTarget::texture`].
    pub view: wgpu::TextureView,
    /// The same texels without sRGB decoding (the stored, encoded bytes), for copying
    /// into non-sRGB targets; `None` on adapters without `DownlevelFlags::VIEW_FORMATS`
    /// (GL), where the blit encodes in its shader instead.
    raw_view: Option<wgpu::TextureView>,
    msaa: Option<wgpu::TextureView>,
    /// The depth buffer (copyable where single-sample, so a cached backdrop can be
    /// copied in).
    depth_texture: wgpu::Texture,
    depth: wgpu::TextureView,
    /// Unique per target, so a [`Blit`] knows when to rebind.
    id: u64,
}

impl RenderTarget {
    /// A target of `size` pixels (each at least 1) in `format` with `samples` MSAA.
    /// `view_formats`: the adapter can view a texture in a second format
    /// ([`supports_view_formats`]; GL cannot), which gives the blit its raw view.
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat, samples: u32, size: [u32; 2], view_formats: bool) -> RenderTarget {
        let size = [size[0].max(1), size[1].max(1)];
        let raw_format = format.remove_srgb_suffix();
        let reinterpret = raw_format != format && view_formats;
        let view_formats: &[wgpu::TextureFormat] = if reinterpret { &[raw_format] } else { &[] };
        let extent = wgpu::Extent3d { width: size[0], height: size[1], depth_or_array_layers: 1 };
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("takt target"),
            size: extent,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_SRC | wgpu::TextureUsages::COPY_DST,
            view_formats,
        });
        let msaa = (samples > 1).then(|| {
            device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some("takt msaa"),
                    size: extent,
                    mip_level_count: 1,
                    sample_count: samples,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                    view_formats: &[],
                })
                .create_view(&Default::default())
        });
        let copyable = if samples == 1 { wgpu::TextureUsages::COPY_SRC | wgpu::TextureUsages::COPY_DST } else { wgpu::TextureUsages::empty() };
        let depth_texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("takt depth"),
            size: extent,
            mip_level_count: 1,
            sample_count: samples,
            dimension: wgpu::TextureDimension::D2,
            format: DEPTH_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | copyable,
            view_formats: &[],
        });
        let depth = depth_texture.create_view(&Default::default());
        let view = texture.create_view(&Default::default());
        let raw_view = if raw_format == format {
            Some(texture.create_view(&Default::default()))
        } else {
            reinterpret.then(|| texture.create_view(&wgpu::TextureViewDescriptor { format: Some(raw_format), ..Default::default() }))
        };
        static NEXT_ID: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);
        let id = NEXT_ID.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        RenderTarget { size, samples, texture, view, raw_view, msaa, depth_texture, depth, id }
    }

    /// Records copying `from`'s colour and depth into this target (same size, both
    /// single-sample): a cached backdrop that [`Renderer::render_onto`] then draws over.
    /// False (nothing recorded) where the targets do not match.
    pub fn copy_from(&self, encoder: &mut wgpu::CommandEncoder, from: &RenderTarget) -> bool {
        if self.size != from.size || self.samples != 1 || from.samples != 1 {
            return false;
        }
        let extent = wgpu::Extent3d { width: self.size[0], height: self.size[1], depth_or_array_layers: 1 };
        for (src, dst) in [(&from.texture, &self.texture), (&from.depth_texture, &self.depth_texture)] {
            encoder.copy_texture_to_texture(src.as_image_copy(), dst.as_image_copy(), extent);
        }
        true
    }
}

/// Whether `adapter` can view a texture in a second format (`DownlevelFlags::VIEW_FORMATS`:
/// Vulkan, Metal and DX12 can; wgpu's GL backend cannot).
pub fn supports_view_formats(adapter: &wgpu::Adapter) -> bool {
    adapter.get_downlevel_capabilities().flags.contains(wgpu::DownlevelFlags::VIEW_FORMATS)
}

/// A GPU buffer of instances that is rewritten only when its bytes change.
#[derive(Default)]
struct InstanceBuffer {
    buffer: Option<wgpu::Buffer>,
    capacity: u64,
    count: u32,
    hash: u64,
    uploads: u64,
}

impl InstanceBuffer {
    fn update(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, bytes: &[u8], count: usize, label: &str) {
        let hash = content_hash(bytes);
        if self.buffer.is_some() && hash == self.hash && count as u32 == self.count {
            return;
        }
        let len = (bytes.len() as u64).max(16);
        if self.buffer.is_none() || self.capacity < len {
            let capacity = len.next_power_of_two();
            self.buffer =
                Some(device.create_buffer(&wgpu::BufferDescriptor { label: Some(label), size: capacity, usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST, mapped_at_creation: false }));
            self.capacity = capacity;
        }
        if !bytes.is_empty() {
            queue.write_buffer(self.buffer.as_ref().expect("created above"), 0, bytes);
        }
        self.count = count as u32;
        self.hash = hash;
        self.uploads += 1;
    }
}

/// FNV-1a over 8-byte words: cheap enough to run on every frame's instance data.
fn content_hash(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325 ^ bytes.len() as u64;
    let mut words = bytes.chunks_exact(8);
    for w in &mut words {
        h = (h ^ u64::from_le_bytes(w.try_into().expect("8 bytes"))).wrapping_mul(0x0000_0100_0000_01b3);
    }
    for &b in words.remainder() {
        h = (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

struct GpuMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
    /// A closed surface wound outward: drawn with back faces culled.
    closed: bool,
    /// Keeps a loaded mesh alive so its address (the cache key) is not reused.
    _source: MeshSource,
    last_used: u64,
}

/// Instances of one mesh kind, grouped by mesh for instanced draws.
#[derive(Default)]
struct MeshLayer {
    instances: InstanceBuffer,
    /// (mesh key, instances, mirrored): a mirroring model matrix turns the winding
    /// round, so those instances are drawn two-sided.
    draws: Vec<(usize, Range<u32>, bool)>,
    sorted: Vec<MeshInstance>,
}

/// Whether `m` mirrors (a negative determinant: the model matrix is affine, so that of
/// its linear part).
fn mirrors(m: &MeshInstance) -> bool {
    glam::Mat4::from_cols_array_2d(&m.model).determinant() < 0.0
}

impl MeshLayer {
    fn update(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, scene: &Scene, items: &[(u32, MeshInstance)], label: &str) {
        self.sorted.clear();
        self.draws.clear();
        let mut order: Vec<(u32, bool, usize)> = items.iter().enumerate().map(|(i, (m, inst))| (*m, mirrors(inst), i)).collect();
        order.sort_unstable();
        let mut start = 0u32;
        for (k, &(mesh, mirrored, i)) in order.iter().enumerate() {
            self.sorted.push(items[i].1);
            let last = order.get(k + 1).is_none_or(|n| (n.0, n.1) != (mesh, mirrored));
            if last {
                let end = (k + 1) as u32;
                self.draws.push((scene.meshes[mesh as usize].key(), start..end, mirrored));
                start = end;
            }
        }
        self.instances.update(device, queue, bytemuck::cast_slice(&self.sorted), self.sorted.len(), label);
    }
}

/// Draws [`Scene`]s with an [`OrbitCamera`] into [`RenderTarget`]s of one colour format
/// and sample count.
pub struct Renderer {
    format: wgpu::TextureFormat,
    samples: u32,
    frame: wgpu::Buffer,
    frame_group: wgpu::BindGroup,
    solid_pipeline: wgpu::RenderPipeline,
    /// Opaque closed meshes: back faces culled (a CPU renderer then rasterises and
    /// shades about half the triangles).
    closed_pipeline: wgpu::RenderPipeline,
    glass_pipeline: wgpu::RenderPipeline,
    line_pipeline: wgpu::RenderPipeline,
    point_pipeline: wgpu::RenderPipeline,
    meshes: HashMap<usize, GpuMesh>,
    solid: MeshLayer,
    glass: MeshLayer,
    lines: InstanceBuffer,
    points: InstanceBuffer,
    frames: u64,
}

const MESH_ATTRIBUTES: [wgpu::VertexAttribute; 2] = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];
const INSTANCE_ATTRIBUTES: [wgpu::VertexAttribute; 8] = wgpu::vertex_attr_array![
    2 => Float32x4, 3 => Float32x4, 4 => Float32x4, 5 => Float32x4,
    6 => Float32x4, 7 => Float32x4, 8 => Float32x4, 9 => Float32x4
];
const LINE_ATTRIBUTES: [wgpu::VertexAttribute; 3] = wgpu::vertex_attr_array![0 => Float32x4, 1 => Float32x4, 2 => Float32x4];
const POINT_ATTRIBUTES: [wgpu::VertexAttribute; 2] = wgpu::vertex_attr_array![0 => Float32x4, 1 => Float32x4];

/// How a pipeline blends and writes depth, and which faces it draws.
#[derive(Clone, Copy)]
enum Blending {
    Opaque { cull: bool },
    Transparent { depth_write: bool },
}

impl Renderer {
    /// Pipelines for targets of `format` with `samples` MSAA (1 for none).
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat, samples: u32) -> Renderer {
        let frame = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("takt frame"),
            size: std::mem::size_of::<FrameUniform>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("takt frame"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer { ty: wgpu::BufferBindingType::Uniform, has_dynamic_offset: false, min_binding_size: None },
                count: None,
            }],
        });
        let frame_group =
            device.create_bind_group(&wgpu::BindGroupDescriptor { label: Some("takt frame"), layout: &layout, entries: &[wgpu::BindGroupEntry { binding: 0, resource: frame.as_entire_binding() }] });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor { label: Some("takt"), bind_group_layouts: &[Some(&layout)], immediate_size: 0 });
        let module = |label: &str, body: &str| device.create_shader_module(wgpu::ShaderModuleDescriptor { label: Some(label), source: wgpu::ShaderSource::Wgsl(shader_source(body).into()) });
        let mesh = module("takt mesh", include_str!("../../shaders/mesh.wgsl"));
        let line = module("takt line", include_str!("../../shaders/line.wgsl"));
        let point = module("takt point", include_str!("../../shaders/point.wgsl"));
        let layout_of = |stride: usize, step_mode, attributes| Some(wgpu::VertexBufferLayout { array_stride: stride as u64, step_mode, attributes });
        let mesh_buffers = [
            layout_of(std::mem::size_of::<Vertex>(), wgpu::VertexStepMode::Vertex, &MESH_ATTRIBUTES[..]),
            layout_of(std::mem::size_of::<MeshInstance>(), wgpu::VertexStepMode::Instance, &INSTANCE_ATTRIBUTES[..]),
        ];
        let line_buffers = [layout_of(std::mem::size_of::<LineInstance>(), wgpu::VertexStepMode::Instance, &LINE_ATTRIBUTES[..])];
        let point_buffers = [layout_of(std::mem::size_of::<PointInstance>(), wgpu::VertexStepMode::Instance, &POINT_ATTRIBUTES[..])];
        let make = |label: &str, module: &wgpu::ShaderModule, buffers: &[Option<wgpu::VertexBufferLayout>], blending: Blending| {
            let (blend, depth_write, cull) = match blending {
                Blending::Opaque { cull } => (None, true, cull),
                Blending::Transparent { depth_write } => (Some(wgpu::BlendState::ALPHA_BLENDING), depth_write, false),
            };
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(&pipeline_layout),
                vertex: wgpu::VertexState { module, entry_point: Some("vs_main"), compilation_options: Default::default(), buffers },
                primitive: wgpu::PrimitiveState { topology: wgpu::PrimitiveTopology::TriangleList, cull_mode: cull.then_some(wgpu::Face::Back), ..Default::default() },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(depth_write),
                    depth_compare: Some(wgpu::CompareFunction::LessEqual),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: wgpu::MultisampleState { count: samples, mask: !0, alpha_to_coverage_enabled: false },
                fragment: Some(wgpu::FragmentState {
                    module,
                    entry_point: Some("fs_main"),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState { format, blend, write_mask: wgpu::ColorWrites::ALL })],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        Renderer {
            format,
            samples,
            solid_pipeline: make("takt solid", &mesh, &mesh_buffers, Blending::Opaque { cull: false }),
            closed_pipeline: make("takt solid closed", &mesh, &mesh_buffers, Blending::Opaque { cull: true }),
            glass_pipeline: make("takt glass", &mesh, &mesh_buffers, Blending::Transparent { depth_write: false }),
            line_pipeline: make("takt lines", &line, &line_buffers, Blending::Transparent { depth_write: true }),
            point_pipeline: make("takt points", &point, &point_buffers, Blending::Transparent { depth_write: true }),
            frame,
            frame_group,
            meshes: HashMap::new(),
            solid: MeshLayer::default(),
            glass: MeshLayer::default(),
            lines: InstanceBuffer::default(),
            points: InstanceBuffer::default(),
            frames: 0,
        }
    }

    /// The colour format it renders to.
    pub fn format(&self) -> wgpu::TextureFormat {
        self.format
    }

    /// Its MSAA sample count.
    pub fn samples(&self) -> u32 {
        self.samples
    }

    /// How many instance uploads have happened (each layer counts once per upload);
    /// unchanged content between frames uploads nothing.
    pub fn uploads(&self) -> u64 {
        self.solid.instances.uploads + self.glass.instances.uploads + self.lines.uploads + self.points.uploads
    }

    /// Uploads what changed in `scene` and sets the camera for a target of `size` pixels.
    pub fn prepare(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, scene: &Scene, camera: &OrbitCamera, size: [u32; 2]) {
        self.frames += 1;
        for source in &scene.meshes {
            let key = source.key();
            if let Some(m) = self.meshes.get_mut(&key) {
                m.last_used = self.frames;
                continue;
            }
            let data = source.mesh_data();
            let vertices =
                device.create_buffer_init(&wgpu::util::BufferInitDescriptor { label: Some("takt mesh vertices"), contents: bytemuck::cast_slice(&data.vertices), usage: wgpu::BufferUsages::VERTEX });
            let indices =
                device.create_buffer_init(&wgpu::util::BufferInitDescriptor { label: Some("takt mesh indices"), contents: bytemuck::cast_slice(&data.indices), usage: wgpu::BufferUsages::INDEX });
            let closed = data.facing == crate::robot::Facing::Outward;
            self.meshes.insert(key, GpuMesh { vertices, indices, index_count: data.indices.len() as u32, closed, _source: source.clone(), last_used: self.frames });
        }
        // Meshes of a cell that was closed or edited away are dropped after a while.
        if self.meshes.len() > 64 {
            let now = self.frames;
            self.meshes.retain(|_, m| now - m.last_used < 120);
        }
        self.solid.update(device, queue, scene, &scene.solid, "takt solid instances");
        self.glass.update(device, queue, scene, &scene.glass, "takt glass instances");
        self.lines.update(device, queue, bytemuck::cast_slice(&scene.lines), scene.lines.len(), "takt lines");
        self.points.update(device, queue, bytemuck::cast_slice(&scene.points), scene.points.len(), "takt points");

        let (w, h) = (size[0].max(1) as f32, size[1].max(1) as f32);
        let eye = camera.eye();
        // Key light from above, over the viewer's right shoulder.
        let light = (camera.back() + glam::Vec3::new(0.3, -0.2, 1.4)).normalize();
        let uniform = FrameUniform { view_proj: camera.view_proj(w / h).to_cols_array_2d(), eye: eye.extend(1.0).to_array(), light: light.extend(0.0).to_array(), viewport: [w, h, 1.0 / w, 1.0 / h] };
        queue.write_buffer(&self.frame, 0, bytemuck::bytes_of(&uniform));
    }

    /// Renders the prepared scene into `target`, clearing it to the background colour.
    pub fn render(&self, encoder: &mut wgpu::CommandEncoder, target: &RenderTarget) {
        self.render_pass(encoder, target, true, false);
    }

    /// As [`Renderer::render`], keeping the depth buffer too: a backdrop to copy into
    /// other targets with [`RenderTarget::copy_from`] (single-sample targets only).
    pub fn render_backdrop(&self, encoder: &mut wgpu::CommandEncoder, target: &RenderTarget) {
        self.render_pass(encoder, target, true, true);
    }

    /// Renders the prepared scene over what `target` holds (colour and depth), e.g. a
    /// backdrop copied in with [`RenderTarget::copy_from`].
    pub fn render_onto(&self, encoder: &mut wgpu::CommandEncoder, target: &RenderTarget) {
        self.render_pass(encoder, target, false, false);
    }

    fn render_pass(&self, encoder: &mut wgpu::CommandEncoder, target: &RenderTarget, clear: bool, keep_depth: bool) {
        let bg = palette::BACKGROUND;
        let (color_load, depth_load) = match clear {
            true => (wgpu::LoadOp::Clear(wgpu::Color { r: bg[0] as f64, g: bg[1] as f64, b: bg[2] as f64, a: 1.0 }), wgpu::LoadOp::Clear(1.0)),
            false => (wgpu::LoadOp::Load, wgpu::LoadOp::Load),
        };
        let (view, resolve) = match &target.msaa {
            Some(msaa) => (msaa, Some(&target.view)),
            None => (&target.view, None),
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("takt scene"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment { view, depth_slice: None, resolve_target: resolve, ops: wgpu::Operations { load: color_load, store: wgpu::StoreOp::Store } })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &target.depth,
                depth_ops: Some(wgpu::Operations { load: depth_load, store: if keep_depth { wgpu::StoreOp::Store } else { wgpu::StoreOp::Discard } }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        self.paint(&mut pass);
    }

    /// Records the draws into an open pass whose attachments match this renderer's
    /// format, sample count and [`DEPTH_FORMAT`].
    pub fn paint(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_bind_group(0, &self.frame_group, &[]);
        self.draw_meshes(pass, &self.solid_pipeline, Some(&self.closed_pipeline), &self.solid);
        for (pipeline, buf) in [(&self.line_pipeline, &self.lines), (&self.point_pipeline, &self.points)] {
            if let (Some(b), true) = (&buf.buffer, buf.count > 0) {
                pass.set_pipeline(pipeline);
                pass.set_vertex_buffer(0, b.slice(..));
                pass.draw(0..6, 0..buf.count);
            }
        }
        self.draw_meshes(pass, &self.glass_pipeline, None, &self.glass);
    }

    /// Draws `layer`'s instances: closed meshes with `closed` where given (back faces
    /// culled), everything else with `two_sided`.
    fn draw_meshes(&self, pass: &mut wgpu::RenderPass<'_>, two_sided: &wgpu::RenderPipeline, closed: Option<&wgpu::RenderPipeline>, layer: &MeshLayer) {
        let Some(instances) = &layer.instances.buffer else { return };
        if layer.draws.is_empty() {
            return;
        }
        pass.set_vertex_buffer(1, instances.slice(..));
        for (key, range, mirrored) in &layer.draws {
            let Some(mesh) = self.meshes.get(key) else { continue };
            pass.set_pipeline(match closed {
                Some(p) if mesh.closed && !mirrored => p,
                _ => two_sided,
            });
            pass.set_vertex_buffer(0, mesh.vertices.slice(..));
            pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..mesh.index_count, 0, range.clone());
        }
    }
}

/// A bind group layout of a filterable 2D texture (binding 0) and a filtering sampler
/// (binding 1), both for the fragment stage.
pub fn texture_sampler_layout(device: &wgpu::Device, label: &str) -> wgpu::BindGroupLayout {
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some(label),
        entries: &[
            wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Texture { sample_type: wgpu::TextureSampleType::Float { filterable: true }, view_dimension: wgpu::TextureViewDimension::D2, multisampled: false },
                count: None,
            },
            wgpu::BindGroupLayoutEntry { binding: 1, visibility: wgpu::ShaderStages::FRAGMENT, ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering), count: None },
        ],
    })
}

/// Draws a [`RenderTarget`]'s texture over the current viewport of another pass (one
/// fullscreen triangle), texel for texel; the bytes land unchanged whether or not
/// that pass's target is sRGB.
pub struct Blit {
    /// Texel for texel (the source is the viewport's size).
    copy: wgpu::RenderPipeline,
    /// Bilinear magnification (a smaller draft).
    scale: wgpu::RenderPipeline,
    /// Sampled and sRGB-encoded in the shader (sources with no raw view).
    encode: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    /// Whether the pass's target encodes sRGB itself (then the source is read decoded).
    srgb_target: bool,
    /// The bound source: its bind group and target id.
    group: Option<(wgpu::BindGroup, u64)>,
    /// The source is read decoded and must be encoded to sRGB by the shader.
    encoding: bool,
}

impl Blit {
    /// A blit into passes whose colour target is `target_format` (single-sample).
    pub fn new(device: &wgpu::Device, target_format: wgpu::TextureFormat) -> Blit {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor { label: Some("takt blit"), source: wgpu::ShaderSource::Wgsl(include_str!("../../shaders/blit.wgsl").into()) });
        let layout = texture_sampler_layout(device, "takt blit");
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor { label: Some("takt blit"), bind_group_layouts: &[Some(&layout)], immediate_size: 0 });
        let pipeline = |entry: &str| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("takt blit"),
                layout: Some(&pipeline_layout),
                vertex: wgpu::VertexState { module: &module, entry_point: Some("vs_main"), compilation_options: Default::default(), buffers: &[] },
                primitive: Default::default(),
                depth_stencil: None,
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some(entry),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState { format: target_format, blend: None, write_mask: wgpu::ColorWrites::ALL })],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor { label: Some("takt blit"), mag_filter: wgpu::FilterMode::Linear, min_filter: wgpu::FilterMode::Linear, ..Default::default() });
        Blit { copy: pipeline("fs_main"), scale: pipeline("fs_scale"), encode: pipeline("fs_encode"), layout, sampler, srgb_target: target_format.is_srgb(), group: None, encoding: false }
    }

    /// Binds `target` as the source (call after creating or resizing the target).
    pub fn set_source(&mut self, device: &wgpu::Device, target: &RenderTarget) {
        let id = target.id;
        if self.group.as_ref().is_some_and(|(_, g)| *g == id) {
            return;
        }
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("takt blit"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(match (&target.raw_view, self.srgb_target) {
                        (Some(raw), false) => raw,
                        _ => &target.view,
                    }),
                },
                wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::Sampler(&self.sampler) },
            ],
        });
        self.group = Some((group, id));
        self.encoding = !self.srgb_target && target.raw_view.is_none();
    }

    /// Draws the source over the pass's current viewport: texel for texel, or with
    /// `magnify` (a source smaller than the viewport) bilinearly filtered.
    pub fn paint(&self, pass: &mut wgpu::RenderPass<'_>, magnify: bool) {
        if let Some((group, _)) = &self.group {
            pass.set_pipeline(match (self.encoding, magnify) {
                (true, _) => &self.encode,
                (false, true) => &self.scale,
                (false, false) => &self.copy,
            });
            pass.set_bind_group(0, group, &[]);
            pass.draw(0..3, 0..1);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layouts_match_the_shaders() {
        assert_eq!(std::mem::size_of::<MeshInstance>(), 8 * 16);
        assert_eq!(std::mem::size_of::<LineInstance>(), 3 * 16);
        assert_eq!(std::mem::size_of::<PointInstance>(), 2 * 16);
        assert_eq!(std::mem::size_of::<Vertex>(), 24);
    }

    #[test]
    fn mirrored_instances_are_told_apart() {
        let turned = glam::Mat4::from_scale_rotation_translation(glam::Vec3::new(2.0, 1.0, 0.5), glam::Quat::from_rotation_z(2.0), glam::Vec3::new(3.0, -1.0, 2.0));
        assert!(!mirrors(&MeshInstance::new(turned, [1.0; 4])));
        assert!(mirrors(&MeshInstance::new(turned * glam::Mat4::from_scale(glam::Vec3::new(1.0, -1.0, 1.0)), [1.0; 4])));
    }

    #[test]
    fn hash_sees_every_byte() {
        let a = vec![0u8; 37];
        let mut b = a.clone();
        b[36] = 1;
        assert_ne!(content_hash(&a), content_hash(&b));
        assert_ne!(content_hash(&a[..36]), content_hash(&a));
    }
}
