// flow.wgsl -- flow pattern (talk, Episode 2 "Depicting movement"): each particle's fixed random
// UV was splatted as RG into the aux mosaic; where RG is near (0.5, 0.5) the liquid gets a
// different, lighter colour, so the spots travel with the fluid and show its flow.

struct Params {
    // x: inner radius of the spot in UV space, y: outer radius, z: strength.
    spot: vec4<f32>,
};

@group(1) @binding(0) var<uniform> params: Params;
@group(1) @binding(1) var liquid_tex: texture_2d<f32>;
@group(1) @binding(2) var aux_tex: texture_2d<f32>;

@fragment
fn fs_main(v: FsIn) -> @location(0) vec4<f32> {
    let c = textureSampleLevel(liquid_tex, lin, v.uv, 0.0);
    if (c.a <= 1e-4) {
        return c;
    }
    let aux = textureSampleLevel(aux_tex, lin, v.uv, 0.0);
    let body = c.rgb / c.a;
    let d = length(aux.rg - vec2<f32>(0.5));
    let spot = (1.0 - smoothstep(params.spot.x, params.spot.y, d)) * params.spot.z;
    let streak = mix(body, vec3<f32>(1.0), 0.55);
    return vec4<f32>(mix(body, streak, spot) * c.a, c.a);
}
