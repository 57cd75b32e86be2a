// Draws a rendered texture over the current viewport (the app's 3D view inside egui's
// render pass). Texels are fetched, not filtered: the source is bound through a view
// whose sRGB-ness matches the target's, so bytes arrive unchanged (no per-pixel sRGB
// decode/encode, which a CPU renderer pays dearly for). A smaller source (a draft at
// half resolution while the view changes) is magnified with bilinear filtering of the
// stored values by `fs_scale`.
@group(0) @binding(0) var src: texture_2d<f32>;
@group(0) @binding(1) var src_sampler: sampler;

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
};

@vertex
fn vs_main(@builtin(vertex_index) vi: u32) -> VertexOut {
    // One triangle that covers the viewport.
    let x = f32((vi << 1u) & 2u);
    let y = f32(vi & 2u);
    var out: VertexOut;
    out.clip = vec4<f32>(x * 2.0 - 1.0, 1.0 - y * 2.0, 0.0, 1.0);
    out.uv = vec2<f32>(x, y);
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let size = vec2<i32>(textureDimensions(src));
    let texel = clamp(vec2<i32>(floor(in.uv * vec2<f32>(size))), vec2<i32>(0), size - vec2<i32>(1));
    return textureLoad(src, texel, 0);
}

@fragment
fn fs_scale(in: VertexOut) -> @location(0) vec4<f32> {
    return textureSample(src, src_sampler, in.uv);
}

// For adapters that cannot view a texture in another format (WebGL-class GL without
// VIEW_FORMATS): the source is read decoded and encoded to sRGB here, per pixel.
fn encode(c: f32) -> f32 {
    if c <= 0.0031308 {
        return c * 12.92;
    }
    return 1.055 * pow(c, 1.0 / 2.4) - 0.055;
}

@fragment
fn fs_encode(in: VertexOut) -> @location(0) vec4<f32> {
    let c = textureSample(src, src_sampler, in.uv);
    return vec4<f32>(encode(c.r), encode(c.g), encode(c.b), c.a);
}
