// splat.wgsl -- particle splat into the low-res per-phase buffers (talk, Episode 2: "render
// particles to a low-res offscreen buffer with a luminance texture"). Each instance is a quad of
// radius frame.splat_radius around the interpolated position with a smooth (1 - r^2)^2 kernel.
// Target 0 accumulates premultiplied colour and density (additive); target 1 (liquid only) keeps
// the last particle's fixed UV, heat and refraction strength (replace), a mosaic that moves with
// the fluid and drives the flow pattern and refraction.

struct VOut {
    @builtin(position) pos: vec4<f32>,
    @location(0) local: vec2<f32>,
    @location(1) color: vec4<f32>,
    @location(2) extra: vec4<f32>,
};

fn splat_vertex(corner: u32, prev: vec2<f32>, pos: vec2<f32>, color: vec4<f32>, extra: vec4<f32>,
                radius: f32) -> VOut {
    let c = vec2<f32>(f32(corner & 1u), f32(corner >> 1u)) * 2.0 - 1.0;
    let centre = mix(prev, pos, frame.alpha);
    var o: VOut;
    o.pos = vec4<f32>(world_to_ndc(centre + c * radius), 0.0, 1.0);
    o.local = c;
    o.color = color;
    o.extra = extra;
    return o;
}

@vertex
fn vs_main(@builtin(vertex_index) corner: u32, @location(0) prev: vec2<f32>,
           @location(1) pos: vec2<f32>, @location(2) color: vec4<f32>,
           @location(3) extra: vec4<f32>) -> VOut {
    return splat_vertex(corner, prev, pos, color, extra, frame.splat_radius);
}

// Gas is thin and wispy: bigger, softer splats.
@vertex
fn vs_gas(@builtin(vertex_index) corner: u32, @location(0) prev: vec2<f32>,
          @location(1) pos: vec2<f32>, @location(2) color: vec4<f32>,
          @location(3) extra: vec4<f32>) -> VOut {
    return splat_vertex(corner, prev, pos, color, extra, frame.splat_radius * 2.5);
}

fn kernel(local: vec2<f32>) -> f32 {
    let r2 = dot(local, local);
    let k = max(1.0 - r2, 0.0);
    return k * k;
}

struct LiquidOut {
    @location(0) density: vec4<f32>,
    @location(1) aux: vec4<f32>,
};

@fragment
fn fs_liquid(v: VOut) -> LiquidOut {
    let w = kernel(v.local);
    if (w <= 0.0) {
        discard;
    }
    var o: LiquidOut;
    o.density = vec4<f32>(v.color.rgb * w, w);
    o.aux = v.extra;
    return o;
}

@fragment
fn fs_density(v: VOut) -> @location(0) vec4<f32> {
    let w = kernel(v.local);
    if (w <= 0.0) {
        discard;
    }
    return vec4<f32>(v.color.rgb * w, w) * v.color.a;
}
