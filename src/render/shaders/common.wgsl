// common.wgsl -- prepended to every render-graph shader (see render::graph::shader_module).
// Frame uniforms shared by all passes, the fullscreen-triangle vertex stage, the world <-> screen
// mapping and small noise helpers. World units are wall-map pixels, x right, y down.

struct Frame {
    view_min: vec2<f32>,
    view_size: vec2<f32>,
    prev_view_min: vec2<f32>,
    map_size: vec2<f32>,
    target_size: vec2<f32>,
    low_size: vec2<f32>,
    alpha: f32,
    time: f32,
    splat_radius: f32,
    output_srgb: f32,
    surface: f32,
    tint: f32,
    lag_decay: f32,
    ui_scale: f32,
    history: f32,
    pad0: f32,
    pad1: f32,
    pad2: f32,
};

@group(0) @binding(0) var<uniform> frame: Frame;
@group(0) @binding(1) var lin: sampler;

struct FsIn {
    @builtin(position) pos: vec4<f32>,
    // 0..1 across the target, origin top-left (matches texture coordinates).
    @location(0) uv: vec2<f32>,
};

// One triangle covering the target; no vertex buffer.
@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> FsIn {
    let xy = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    var o: FsIn;
    o.pos = vec4<f32>(xy.x * 2.0 - 1.0, 1.0 - xy.y * 2.0, 0.0, 1.0);
    o.uv = xy;
    return o;
}

fn view_uv_to_world(uv: vec2<f32>) -> vec2<f32> {
    return frame.view_min + uv * frame.view_size;
}

fn world_to_ndc(p: vec2<f32>) -> vec2<f32> {
    let t = (p - frame.view_min) / frame.view_size;
    return vec2<f32>(t.x * 2.0 - 1.0, 1.0 - t.y * 2.0);
}

// The view's world px per target px (zoom).
fn world_per_px() -> f32 {
    return frame.view_size.x / frame.target_size.x;
}

fn hash21(p: vec2<f32>) -> f32 {
    var q = fract(p * vec2<f32>(123.34, 456.21));
    q = q + dot(q, q + 45.32);
    return fract(q.x * q.y);
}

fn value_noise(p: vec2<f32>) -> f32 {
    let i = floor(p);
    let f = fract(p);
    let u = f * f * (3.0 - 2.0 * f);
    let a = hash21(i);
    let b = hash21(i + vec2<f32>(1.0, 0.0));
    let c = hash21(i + vec2<f32>(0.0, 1.0));
    let d = hash21(i + vec2<f32>(1.0, 1.0));
    return mix(mix(a, b, u.x), mix(c, d, u.x), u.y);
}

fn fbm(p: vec2<f32>) -> f32 {
    var s = 0.0;
    var amp = 0.5;
    var q = p;
    for (var k = 0; k < 4; k = k + 1) {
        s = s + amp * value_noise(q);
        q = q * 2.03 + vec2<f32>(17.1, 9.7);
        amp = amp * 0.5;
    }
    return s;
}

// Output colours are sRGB-encoded; on an *Srgb target the hardware encodes again, so decode first.
fn encode_output(c: vec4<f32>) -> vec4<f32> {
    if (frame.output_srgb > 0.5) {
        let lo = c.rgb / 12.92;
        let hi = pow((c.rgb + 0.055) / 1.055, vec3<f32>(2.4));
        return vec4<f32>(select(hi, lo, c.rgb <= vec3<f32>(0.04045)), c.a);
    }
    return c;
}
