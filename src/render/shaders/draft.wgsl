// draft.wgsl -- the editor's quick look: the walls flat from the wall bitmap (no noise, no rim
// light) and each particle a square of its material's colour, straight into the output.

struct Params {
    unused: vec4<f32>,
};

@group(1) @binding(0) var<uniform> params: Params;
@group(1) @binding(1) var mask: texture_2d<f32>;

@fragment
fn fs_walls(v: FsIn) -> @location(0) vec4<f32> {
    let world = view_uv_to_world(v.uv);
    let dims = vec2<i32>(textureDimensions(mask));
    let texel = vec2<i32>(floor(world / frame.map_size * vec2<f32>(dims)));
    // Outside the map counts as rock (levels are closed caves).
    var m = vec4<f32>(1.0, 0.0, 0.0, 0.0);
    if (all(texel >= vec2<i32>(0)) && all(texel < dims)) {
        m = textureLoad(mask, texel, 0);
    }
    let bg = vec3<f32>(0.04, 0.06, 0.09);
    // Kind (green): 0 rock, 0.5 soft rock, 1 a gate.
    let rock = select(vec3<f32>(0.36, 0.29, 0.23), vec3<f32>(0.60, 0.49, 0.36), m.g > 0.25);
    let wall = select(rock, vec3<f32>(0.38, 0.45, 0.55), m.g > 0.75);
    return encode_output(vec4<f32>(select(bg, wall, m.r > 0.5), 1.0));
}

struct DraftOut {
    @builtin(position) pos: vec4<f32>,
    @location(0) color: vec4<f32>,
};

// A corner of a particle's square, placed on the CPU (one triangle list: a software adapter
// draws that about twice as fast as instanced quads).
@vertex
fn vs_corner(@location(0) pos: vec2<f32>, @location(1) color: vec4<f32>) -> DraftOut {
    var o: DraftOut;
    o.pos = vec4<f32>(world_to_ndc(pos), 0.0, 1.0);
    o.color = color;
    return o;
}

@fragment
fn fs_particle(v: DraftOut) -> @location(0) vec4<f32> {
    return encode_output(v.color);
}
