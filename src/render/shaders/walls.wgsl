// walls.wgsl -- cave walls from the level's wall bitmap with a procedural rock texture from
// world position (talk, Episode 2 renders the fluid over the level; Episode 3's distance field
// picture -- bright inside walls, 0.5 on the boundary -- is what the bilinear mask reproduces:
// wall texels are 1, free 0, so the 0.5 level is exactly the pixel boundary, even for 1 px walls).

struct Params {
    unused: vec4<f32>,
};

@group(1) @binding(0) var<uniform> params: Params;
@group(1) @binding(1) var mask: texture_2d<f32>;

fn wall_at(world: vec2<f32>) -> f32 {
    let uv = world / frame.map_size;
    // Outside the map counts as wall (levels are closed caves).
    if (any(uv < vec2<f32>(0.0)) || any(uv > vec2<f32>(1.0))) {
        return 1.0;
    }
    return textureSampleLevel(mask, lin, uv, 0.0).r;
}

/// What kind of wall is nearest: 0 rock, 0.5 soft rock, 1 a gate (the nearest texel's).
fn wall_kind(world: vec2<f32>) -> f32 {
    let dims = vec2<i32>(textureDimensions(mask));
    let texel = clamp(vec2<i32>(floor(world / frame.map_size * vec2<f32>(dims))), vec2<i32>(0), dims - 1);
    return textureLoad(mask, texel, 0).g;
}

@fragment
fn fs_main(v: FsIn) -> @location(0) vec4<f32> {
    let world = view_uv_to_world(v.uv);
    let m = wall_at(world);
    let aa = max(fwidth(m), 1e-3);
    let cover = smoothstep(0.5 - aa, 0.5 + aa, m);

    // Background: deep cave blue with faint large-scale mottling.
    let bg = vec3<f32>(0.035, 0.05, 0.075) + vec3<f32>(0.02, 0.03, 0.04) * fbm(world * 0.015);

    // Rock: two noise scales for strata and grain.
    let strata = fbm(vec2<f32>(world.x * 0.02, world.y * 0.07));
    let grain = fbm(world * 0.45);
    var rock = mix(vec3<f32>(0.18, 0.13, 0.10), vec3<f32>(0.48, 0.40, 0.32), smoothstep(0.25, 0.75, strata));
    rock = rock * (0.6 + 0.8 * grain);
    // Lit rim: the mask gradient is the wall normal; light comes from the top left.
    let e = 2.0;
    let gx = wall_at(world + vec2<f32>(e, 0.0)) - wall_at(world - vec2<f32>(e, 0.0));
    let gy = wall_at(world + vec2<f32>(0.0, e)) - wall_at(world - vec2<f32>(0.0, e));
    let lit = clamp(dot(vec2<f32>(gx, gy), vec2<f32>(0.7, 0.7)), -1.0, 1.0);
    rock = rock * (1.0 + 0.45 * lit);
    // Soft rock (kind 0.5) is paler and cracked; a gate (kind 1) is banded steel.
    let kind = wall_kind(world);
    let cracks = smoothstep(0.06, 0.0, abs(fbm(world * 0.12) - 0.5));
    let soft = vec3<f32>(0.62, 0.50, 0.36) * (0.75 + 0.4 * grain) * (1.0 - 0.55 * cracks) * (1.0 + 0.45 * lit);
    let bands = step(0.5, fract(world.y * 0.08));
    let gate = mix(vec3<f32>(0.30, 0.36, 0.44), vec3<f32>(0.42, 0.50, 0.60), bands) * (1.0 + 0.45 * lit);
    rock = mix(rock, soft, smoothstep(0.25, 0.5, kind) * (1.0 - smoothstep(0.5, 0.75, kind)));
    rock = mix(rock, gate, smoothstep(0.75, 1.0, kind));
    return vec4<f32>(mix(bg, rock, cover), 1.0);
}
