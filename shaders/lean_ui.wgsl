// egui's triangles for the lean painter (src/app/lean_paint.rs): the texture (font
// atlas) sampled once by the hardware filter and multiplied by the vertex colour, as
// egui's own shader does on its default path, without the branches it carries for
// software filtering (which a CPU renderer executes for every pixel).
struct Locals {
    screen_size: vec2<f32>,
    _pad: vec2<f32>,
};
@group(0) @binding(0) var<uniform> locals: Locals;
@group(1) @binding(0) var atlas: texture_2d<f32>;
@group(1) @binding(1) var atlas_sampler: sampler;

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
    // Premultiplied sRGB (gamma) colour, 0–1.
    @location(1) color: vec4<f32>,
};

@vertex
fn vs_main(@location(0) pos: vec2<f32>, @location(1) uv: vec2<f32>, @location(2) color: u32) -> VertexOut {
    var out: VertexOut;
    out.clip = vec4<f32>(2.0 * pos.x / locals.screen_size.x - 1.0, 1.0 - 2.0 * pos.y / locals.screen_size.y, 0.0, 1.0);
    out.uv = uv;
    out.color = vec4<f32>(f32(color & 255u), f32((color >> 8u) & 255u), f32((color >> 16u) & 255u), f32(color >> 24u)) / 255.0;
    return out;
}

fn linear_from_gamma(c: vec3<f32>) -> vec3<f32> {
    return select(pow((c + 0.055) / 1.055, vec3<f32>(2.4)), c / 12.92, c < vec3<f32>(0.04045));
}

@fragment
fn fs_gamma(in: VertexOut) -> @location(0) vec4<f32> {
    return in.color * textureSample(atlas, atlas_sampler, in.uv);
}

@fragment
fn fs_linear(in: VertexOut) -> @location(0) vec4<f32> {
    let c = in.color * textureSample(atlas, atlas_sampler, in.uv);
    return vec4<f32>(linear_from_gamma(c.rgb), c.a);
}
