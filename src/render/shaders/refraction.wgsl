// refraction.wgsl -- refraction from water and from magma heat (talk, Episode 2 "Refraction":
// "ping-pong between offscreen buffers (tex feedback processing)", "degree and direction depends
// on particles fixed UV"). fs_field builds the low-res offset field from the aux mosaic
// ((uv - 0.5) * refraction strength, plus a heat shimmer) and feeds back half of last frame's
// field; fs_apply displaces the picture behind the liquid by that field.

struct Params {
    // x: largest offset in target px, y: feedback weight, z: heat shimmer strength.
    amount: vec4<f32>,
};

@group(1) @binding(0) var<uniform> params: Params;
@group(1) @binding(1) var in_a: texture_2d<f32>;
@group(1) @binding(2) var in_b: texture_2d<f32>;
@group(1) @binding(3) var in_c: texture_2d<f32>;

// Field: in_a = liquid density (blurred), in_b = aux mosaic, in_c = last frame's field.
@fragment
fn fs_field(v: FsIn) -> @location(0) vec4<f32> {
    let texel = 1.0 / frame.low_size;
    var offset = vec2<f32>(0.0);
    var heat = 0.0;
    // A small footprint smooths the mosaic and lets heat haze reach just past the surface.
    for (var j = -1; j <= 1; j = j + 1) {
        for (var i = -1; i <= 1; i = i + 1) {
            let a = textureSampleLevel(in_b, lin, v.uv + vec2<f32>(f32(i), f32(j)) * texel * 1.5, 0.0);
            offset = offset + (a.rg - vec2<f32>(0.5)) * 2.0 * a.a * step(0.001, a.a);
            heat = max(heat, a.b * a.a);
        }
    }
    offset = offset / 9.0;
    let density = textureSampleLevel(in_a, lin, v.uv, 0.0).a;
    let cover = smoothstep(0.05, frame.surface, density);
    let world = view_uv_to_world(v.uv);
    let shimmer = vec2<f32>(sin(world.y * 0.35 + frame.time * 7.0), cos(world.x * 0.27 + frame.time * 5.0));
    var now = offset * cover + shimmer * heat * params.amount.z;
    let prev = textureSampleLevel(in_c, lin, v.uv, 0.0).xy;
    let k = params.amount.y * frame.history;
    now = mix(now, prev, k);
    return vec4<f32>(now, cover, 1.0);
}

// Apply: in_a = picture, in_b = field, in_c unused (bound to the field again).
@fragment
fn fs_apply(v: FsIn) -> @location(0) vec4<f32> {
    let f = textureSampleLevel(in_b, lin, v.uv, 0.0).xy;
    let uv = v.uv + f * params.amount.x / frame.target_size;
    return textureSampleLevel(in_a, lin, clamp(uv, vec2<f32>(0.0), vec2<f32>(1.0)), 0.0);
}
