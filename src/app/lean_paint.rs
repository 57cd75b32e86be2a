//! The lean painter: egui's main layer drawn by our own pipeline on CPU renderers.
//!
//! egui-wgpu 0.37's fragment shader carries a software-filtering path (for kittest's
//! reproducible snapshots) behind a uniform branch, and lavapipe runs both sides of it
//! for every pixel: a full-window panel costs ≈ 55 ms at 1600 × 1000, ten times what
//! the same triangles cost through a plain "texture × vertex colour" shader. So on a
//! CPU renderer, at the end of each frame, [`take_over`] moves the shapes of egui's
//! background layer (the panels: nearly every pixel of the window) into one paint
//! callback, tessellated by egui as usual and drawn by `shaders/lean_ui.wgsl` with the
//! same vertex layout, blending and sampler. Windows, menus and tooltips (higher
//! layers) stay with egui's painter and so stay on top.
//!
//! Paint callbacks inside the layer (the 3D view) are made with [`callback`]: when the
//! lean painter is on they are kept as [`Nested`] callbacks it prepares and paints
//! itself; on a frame it cannot take over (the font atlas is being resized, a mesh uses
//! another texture) they are handed back to egui-wgpu unchanged in effect.

use egui::epaint::{ClippedPrimitive, ClippedShape, PaintCallback, PaintCallbackInfo, Primitive};
use egui::{LayerId, Rect, Shape, TextureId};
use egui_wgpu::{CallbackResources, CallbackTrait, ScreenDescriptor};
use std::sync::Arc;

/// The GPU objects, kept in egui_wgpu's `callback_resources`.
pub struct LeanGpu {
    pipeline: wgpu::RenderPipeline,
    texture_layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    locals: wgpu::Buffer,
    locals_group: wgpu::BindGroup,
    vertices: GrowingBuffer,
    indices: GrowingBuffer,
    atlas_group: Option<wgpu::BindGroup>,
    /// This frame's vertex and index bytes (kept between frames: no allocation once warm).
    scratch: (Vec<u8>, Vec<u8>),
}

/// Size in bytes of one egui vertex as uploaded: position, uv (f32 × 4) and colour.
const VERTEX_BYTES: u64 = 20;

impl LeanGpu {
    /// Creates the pipeline for egui's target format and registers it with egui_wgpu.
    pub fn install(rs: &egui_wgpu::RenderState) {
        let gpu = LeanGpu::new(&rs.device, rs.target_format);
        rs.renderer.write().callback_resources.insert(gpu);
    }

    fn new(device: &wgpu::Device, target: wgpu::TextureFormat) -> LeanGpu {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor { label: Some("takt lean ui"), source: wgpu::ShaderSource::Wgsl(include_str!("../../shaders/lean_ui.wgsl").into()) });
        let locals_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("takt lean ui locals"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX,
                ty: wgpu::BindingType::Buffer { ty: wgpu::BufferBindingType::Uniform, has_dynamic_offset: false, min_binding_size: None },
                count: None,
            }],
        });
        let texture_layout = crate::render::gpu::texture_sampler_layout(device, "takt lean ui atlas");
        let layout =
            device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor { label: Some("takt lean ui"), bind_group_layouts: &[Some(&locals_layout), Some(&texture_layout)], immediate_size: 0 });
        // egui's blending: premultiplied colour, coverage accumulated in alpha.
        let blend = wgpu::BlendState {
            color: wgpu::BlendComponent { src_factor: wgpu::BlendFactor::One, dst_factor: wgpu::BlendFactor::OneMinusSrcAlpha, operation: wgpu::BlendOperation::Add },
            alpha: wgpu::BlendComponent { src_factor: wgpu::BlendFactor::OneMinusDstAlpha, dst_factor: wgpu::BlendFactor::One, operation: wgpu::BlendOperation::Add },
        };
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("takt lean ui"),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: VERTEX_BYTES,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &wgpu::vertex_attr_array![0 => Float32x2, 1 => Float32x2, 2 => Uint32],
                })],
            },
            primitive: wgpu::PrimitiveState { cull_mode: None, ..Default::default() },
            depth_stencil: None,
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some(if target.is_srgb() { "fs_linear" } else { "fs_gamma" }),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState { format: target, blend: Some(blend), write_mask: wgpu::ColorWrites::ALL })],
            }),
            multiview_mask: None,
            cache: None,
        });
        // The sampler egui-wgpu uses for the font atlas (TextureOptions::LINEAR).
        let sampler =
            device.create_sampler(&wgpu::SamplerDescriptor { label: Some("takt lean ui atlas"), mag_filter: wgpu::FilterMode::Linear, min_filter: wgpu::FilterMode::Linear, ..Default::default() });
        let locals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("takt lean ui locals"),
            size: 16,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let locals_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("takt lean ui locals"),
            layout: &locals_layout,
            entries: &[wgpu::BindGroupEntry { binding: 0, resource: locals.as_entire_binding() }],
        });
        LeanGpu {
            pipeline,
            texture_layout,
            sampler,
            locals,
            locals_group,
            vertices: GrowingBuffer::new(wgpu::BufferUsages::VERTEX),
            indices: GrowingBuffer::new(wgpu::BufferUsages::INDEX),
            atlas_group: None,
            scratch: (Vec::new(), Vec::new()),
        }
    }
}

/// A GPU buffer rewritten every frame, reallocated (to the next power of two) when
/// the frame needs more.
struct GrowingBuffer {
    usage: wgpu::BufferUsages,
    buffer: Option<wgpu::Buffer>,
}

impl GrowingBuffer {
    fn new(usage: wgpu::BufferUsages) -> Self {
        GrowingBuffer { usage, buffer: None }
    }

    fn write(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, bytes: &[u8]) {
        let len = (bytes.len() as u64).max(16).next_multiple_of(wgpu::COPY_BUFFER_ALIGNMENT);
        if self.buffer.as_ref().is_none_or(|b| b.size() < len) {
            self.buffer = Some(device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("takt lean ui"),
                size: len.next_power_of_two(),
                usage: self.usage | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }));
        }
        if let Some(b) = &self.buffer {
            // write_buffer needs a length that is a multiple of 4: pad the tail.
            let whole = bytes.len() / 4 * 4;
            queue.write_buffer(b, 0, &bytes[..whole]);
            if whole < bytes.len() {
                let mut tail = [0u8; 4];
                tail[..bytes.len() - whole].copy_from_slice(&bytes[whole..]);
                queue.write_buffer(b, whole as u64, &tail);
            }
        }
    }
}

/// A paint callback inside the lean painter's layer (see [`callback`]).
pub struct Nested(Arc<dyn CallbackTrait>);

/// Hands a [`Nested`] callback to egui-wgpu on frames the lean painter skips.
struct Handback(Arc<dyn CallbackTrait>);

impl CallbackTrait for Handback {
    fn prepare(&self, device: &wgpu::Device, queue: &wgpu::Queue, screen: &ScreenDescriptor, encoder: &mut wgpu::CommandEncoder, resources: &mut CallbackResources) -> Vec<wgpu::CommandBuffer> {
        self.0.prepare(device, queue, screen, encoder, resources)
    }

    fn paint(&self, info: PaintCallbackInfo, pass: &mut wgpu::RenderPass<'static>, resources: &CallbackResources) {
        self.0.paint(info, pass, resources);
    }
}

/// A paint-callback shape for `rect`: an egui-wgpu callback, or with `lean` one the lean
/// painter paints in its place in the layer.
pub fn callback(rect: Rect, cb: impl CallbackTrait + 'static, lean: bool) -> Shape {
    if lean {
        Shape::Callback(PaintCallback { rect, callback: Arc::new(Nested(Arc::new(cb))) })
    } else {
        Shape::Callback(egui_wgpu::Callback::new_paint_callback(rect, cb))
    }
}

/// Moves this frame's background layer into one lean-painted callback. Returns false
/// (and leaves egui to paint the layer) when it cannot: no font atlas on the GPU yet,
/// or one of a different size (egui resizes it this frame), or a mesh with another
/// texture.
pub fn take_over(ctx: &egui::Context, rs: &egui_wgpu::RenderState) -> bool {
    let layer = LayerId::background();
    let shapes: Vec<ClippedShape> = ctx.graphics(|g| g.get(layer).map(|list| list.all_entries().cloned().collect()).unwrap_or_default());
    if shapes.is_empty() {
        return true;
    }
    let atlas = rs.renderer.read().texture(&TextureId::Managed(0)).and_then(|t| t.texture.clone());
    let atlas_size = ctx.fonts(|f| f.font_image_size());
    let usable = atlas.filter(|t| [t.width() as usize, t.height() as usize] == atlas_size);
    let ppp = ctx.pixels_per_point();
    let primitives = ctx.tessellate(shapes.clone(), ppp);
    let foreign = primitives.iter().any(|p| matches!(&p.primitive, Primitive::Mesh(m) if m.texture_id != TextureId::Managed(0)));
    let Some(atlas) = usable.filter(|_| !foreign) else {
        hand_back(ctx, layer);
        return false;
    };
    let screen = ctx.content_rect();
    ctx.graphics_mut(|g| {
        let list = g.entry(layer);
        let n = list.next_idx().0;
        for i in 0..n {
            list.reset_shape(egui::layers::ShapeIdx(i));
        }
        list.add(screen, callback(screen, LeanFrame { primitives: Arc::new(primitives), atlas, ppp }, false));
    });
    true
}

/// Turns the layer's [`Nested`] callbacks into egui-wgpu ones, for a frame egui paints.
fn hand_back(ctx: &egui::Context, layer: LayerId) {
    ctx.graphics_mut(|g| {
        let list = g.entry(layer);
        for i in 0..list.next_idx().0 {
            list.mutate_shape(egui::layers::ShapeIdx(i), |cs| {
                if let Shape::Callback(pc) = &cs.shape {
                    if let Some(nested) = pc.callback.downcast_ref::<Nested>() {
                        cs.shape = Shape::Callback(egui_wgpu::Callback::new_paint_callback(pc.rect, Handback(nested.0.clone())));
                    }
                }
            });
        }
    });
}

/// One frame of the lean-painted layer.
struct LeanFrame {
    primitives: Arc<Vec<ClippedPrimitive>>,
    atlas: wgpu::Texture,
    ppp: f32,
}

impl LeanFrame {
    fn nested(p: &ClippedPrimitive) -> Option<(&PaintCallback, &Nested)> {
        match &p.primitive {
            Primitive::Callback(pc) => pc.callback.downcast_ref::<Nested>().map(|n| (pc, n)),
            Primitive::Mesh(_) => None,
        }
    }
}

impl CallbackTrait for LeanFrame {
    fn prepare(&self, device: &wgpu::Device, queue: &wgpu::Queue, screen: &ScreenDescriptor, encoder: &mut wgpu::CommandEncoder, resources: &mut CallbackResources) -> Vec<wgpu::CommandBuffer> {
        let mut commands = Vec::new();
        for p in self.primitives.iter() {
            if let Some((_, n)) = Self::nested(p) {
                commands.extend(n.0.prepare(device, queue, screen, encoder, resources));
            }
        }
        let Some(gpu) = resources.get_mut::<LeanGpu>() else { return commands };
        let (vertices, indices) = &mut gpu.scratch;
        vertices.clear();
        indices.clear();
        for p in self.primitives.iter() {
            if let Primitive::Mesh(m) = &p.primitive {
                for v in &m.vertices {
                    vertices.extend_from_slice(&v.pos.x.to_ne_bytes());
                    vertices.extend_from_slice(&v.pos.y.to_ne_bytes());
                    vertices.extend_from_slice(&v.uv.x.to_ne_bytes());
                    vertices.extend_from_slice(&v.uv.y.to_ne_bytes());
                    vertices.extend_from_slice(&v.color.to_array());
                }
                for i in &m.indices {
                    indices.extend_from_slice(&i.to_ne_bytes());
                }
            }
        }
        gpu.vertices.write(device, queue, vertices);
        gpu.indices.write(device, queue, indices);
        let size = [screen.size_in_pixels[0] as f32 / self.ppp, screen.size_in_pixels[1] as f32 / self.ppp, 0.0, 0.0];
        queue.write_buffer(&gpu.locals, 0, &size.iter().flat_map(|f| f.to_ne_bytes()).collect::<Vec<u8>>());
        let view = self.atlas.create_view(&Default::default());
        gpu.atlas_group = Some(device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("takt lean ui atlas"),
            layout: &gpu.texture_layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: wgpu::BindingResource::TextureView(&view) },
                wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::Sampler(&gpu.sampler) },
            ],
        }));
        commands
    }

    fn paint(&self, info: PaintCallbackInfo, pass: &mut wgpu::RenderPass<'static>, resources: &CallbackResources) {
        let Some(gpu) = resources.get::<LeanGpu>() else { return };
        let (Some(vb), Some(ib), Some(atlas)) = (&gpu.vertices.buffer, &gpu.indices.buffer, &gpu.atlas_group) else { return };
        let [w, h] = info.screen_size_px;
        let full_viewport = |pass: &mut wgpu::RenderPass<'static>| pass.set_viewport(0.0, 0.0, w as f32, h as f32, 0.0, 1.0);
        let bind = |pass: &mut wgpu::RenderPass<'static>| {
            pass.set_pipeline(&gpu.pipeline);
            pass.set_bind_group(0, &gpu.locals_group, &[]);
            pass.set_bind_group(1, atlas, &[]);
            pass.set_vertex_buffer(0, vb.slice(..));
            pass.set_index_buffer(ib.slice(..), wgpu::IndexFormat::Uint32);
        };
        full_viewport(pass);
        bind(pass);
        let (mut first_vertex, mut first_index) = (0i32, 0u32);
        for p in self.primitives.iter() {
            let clip = pixel_rect(p.clip_rect, self.ppp, [w, h]);
            match &p.primitive {
                Primitive::Mesh(m) => {
                    let count = m.indices.len() as u32;
                    if let Some([x, y, cw, ch]) = clip {
                        pass.set_scissor_rect(x, y, cw, ch);
                        pass.draw_indexed(first_index..first_index + count, first_vertex, 0..1);
                    }
                    first_vertex += m.vertices.len() as i32;
                    first_index += count;
                }
                Primitive::Callback(pc) => {
                    let Some((_, n)) = Self::nested(p) else { continue };
                    let Some([x, y, cw, ch]) = clip else { continue };
                    let nested_info = PaintCallbackInfo { viewport: pc.rect, clip_rect: p.clip_rect, pixels_per_point: self.ppp, screen_size_px: [w, h] };
                    // The viewport egui-wgpu would give the callback (its rounding).
                    let v = nested_info.viewport_in_pixels();
                    if v.width_px <= 0 || v.height_px <= 0 {
                        continue;
                    }
                    pass.set_scissor_rect(x, y, cw, ch);
                    pass.set_viewport(v.left_px as f32, v.top_px as f32, v.width_px as f32, v.height_px as f32, 0.0, 1.0);
                    n.0.paint(nested_info, pass, resources);
                    full_viewport(pass);
                    bind(pass);
                }
            }
        }
        pass.set_scissor_rect(0, 0, w, h);
    }
}

/// `rect` (points) in whole pixels clamped to the target, as x, y, width, height; None
/// when nothing of it is on the target.
fn pixel_rect(rect: Rect, ppp: f32, [w, h]: [u32; 2]) -> Option<[u32; 4]> {
    let px = |v: f32, max: u32| ((v * ppp).round().max(0.0) as u32).min(max);
    let (x0, y0) = (px(rect.min.x, w), px(rect.min.y, h));
    let (x1, y1) = (px(rect.max.x, w).max(x0), px(rect.max.y, h).max(y0));
    (x1 > x0 && y1 > y0).then_some([x0, y0, x1 - x0, y1 - y0])
}

#[cfg(test)]
mod tests {
    use super::*;
    use egui::pos2;

    #[test]
    fn pixel_rects_are_clamped_and_empty_ones_dropped() {
        let r = Rect::from_min_max(pos2(-5.0, 10.0), pos2(50.0, 2000.0));
        assert_eq!(pixel_rect(r, 2.0, [80, 600]), Some([0, 20, 80, 580]));
        assert_eq!(pixel_rect(Rect::from_min_max(pos2(100.0, 0.0), pos2(120.0, 5.0)), 1.0, [80, 600]), None);
        assert_eq!(pixel_rect(Rect::from_min_max(pos2(10.0, 10.0), pos2(10.2, 30.0)), 1.0, [80, 600]), None);
    }
}
