// foam.wgsl -- foam blobs where the particle step saw sudden changes in liquid speed and
// direction (talk, Episode 2: "SPU update job detects sudden changes ... notifies the PPU to add
// foam effects"). Drawn into the low-res liquid buffer; the blend multiplies by the buffer's
// density (dst alpha), so foam whitens liquid but never creates liquid where there is none.

struct VOut {
    @builtin(position) pos: vec4<f32>,
    @location(0) local: vec2<f32>,
    @location(1) strength: f32,
    @location(2) seed: vec2<f32>,
};

@vertex
fn vs_main(@builtin(vertex_index) corner: u32, @location(0) centre: vec2<f32>,
           @location(1) strength: vec2<f32>) -> VOut {
    let c = vec2<f32>(f32(corner & 1u), f32(corner >> 1u)) * 2.0 - 1.0;
    let radius = frame.splat_radius * (1.0 + 1.5 * strength.x);
    var o: VOut;
    o.pos = vec4<f32>(world_to_ndc(centre + c * radius), 0.0, 1.0);
    o.local = c;
    o.strength = strength.x * strength.y;
    o.seed = centre * 0.37;
    return o;
}

@fragment
fn fs_main(v: VOut) -> @location(0) vec4<f32> {
    let r2 = dot(v.local, v.local);
    if (r2 >= 1.0) {
        discard;
    }
    // Bubbly: a soft disc broken into noise cells that are fixed to the blob.
    let bubbles = 0.35 + 0.65 * smoothstep(0.3, 0.7, value_noise(v.local * 3.5 + v.seed));
    let w = (1.0 - r2) * bubbles * v.strength * 1.5;
    return vec4<f32>(vec3<f32>(w), 0.0);
}
