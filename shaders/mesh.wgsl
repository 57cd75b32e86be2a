// Lit, instanced triangle meshes: robots, tools, target cones, the floor, obstacles.
struct VertexIn {
    @location(0) pos: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) m0: vec4<f32>,
    @location(3) m1: vec4<f32>,
    @location(4) m2: vec4<f32>,
    @location(5) m3: vec4<f32>,
    @location(6) n0: vec4<f32>,
    @location(7) n1: vec4<f32>,
    @location(8) n2: vec4<f32>,
    @location(9) color: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    // One colour per instance: not interpolated.
    @location(2) @interpolate(flat) color: vec4<f32>,
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    let model = mat4x4<f32>(v.m0, v.m1, v.m2, v.m3);
    let world = model * vec4<f32>(v.pos, 1.0);
    let nmat = mat3x3<f32>(v.n0.xyz, v.n1.xyz, v.n2.xyz);
    var out: VertexOut;
    out.clip = frame.view_proj * world;
    out.world = world.xyz;
    out.normal = nmat * v.normal;
    out.color = v.color;
    return out;
}

@fragment
fn fs_main(in: VertexOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    var n = normalize(in.normal);
    // Two-sided: meshes from files do not always wind their triangles consistently.
    if (!front) {
        n = -n;
    }
    let to_eye = normalize(frame.eye.xyz - in.world);
    let l = frame.light.xyz;
    let sky = vec3<f32>(1.0, 1.0, 1.05);
    let ground = vec3<f32>(0.45, 0.43, 0.40);
    let hemi = mix(ground, sky, n.z * 0.5 + 0.5);
    let key = max(dot(n, l), 0.0);
    let head = max(dot(n, to_eye), 0.0);
    // x⁴⁰ as x³² · x⁸ by squaring: pow() is exp2(log2) per pixel on a CPU renderer.
    let x = max(dot(reflect(-l, n), to_eye), 0.0);
    let x2 = x * x;
    let x8 = x2 * x2 * x2 * x2;
    let x32 = x8 * x8 * x8 * x8;
    let spec = x32 * x8 * 0.18;
    let rgb = in.color.rgb * (0.32 * hemi + 0.50 * key + 0.28 * head) + vec3<f32>(spec);
    return vec4<f32>(rgb, in.color.a);
}
