// composite.wgsl -- turns the blurred low-res particle buffers into fluid (talk, Episode 2:
// "scale up with bi-linear filter; use the resulting brightness to color the liquid"; "water
// surface AA: use a smooth step function; two thresholds used for water surface and for
// tinting"). Sampling the low-res buffers with the bilinear sampler is the upscale; the first
// smoothstep, one screen pixel wide (fwidth), anti-aliases the surface; above the second
// threshold the liquid takes its deep body tint, between the two a lighter surface band.

struct Params {
    // 1 where the phase is present this frame (absent buffers hold stale data).
    has: vec4<f32>,
};

@group(1) @binding(0) var<uniform> params: Params;
@group(1) @binding(1) var picture: texture_2d<f32>;
@group(1) @binding(2) var solid_tex: texture_2d<f32>;
@group(1) @binding(3) var liquid_tex: texture_2d<f32>;
@group(1) @binding(4) var aux_tex: texture_2d<f32>;
@group(1) @binding(5) var gas_tex: texture_2d<f32>;

fn aa_step(threshold: f32, d: f32, w: f32) -> f32 {
    return smoothstep(threshold - w, threshold + w, d);
}

@fragment
fn fs_main(v: FsIn) -> @location(0) vec4<f32> {
    var c = textureSampleLevel(picture, lin, v.uv, 0.0).rgb;
    let world = view_uv_to_world(v.uv);
    let s = textureSampleLevel(solid_tex, lin, v.uv, 0.0) * params.has.x;
    let l = textureSampleLevel(liquid_tex, lin, v.uv, 0.0) * params.has.y;
    let g = textureSampleLevel(gas_tex, lin, v.uv, 0.0) * params.has.z;
    let aux = textureSampleLevel(aux_tex, lin, v.uv, 0.0) * params.has.y;
    // Screen-space derivatives in uniform control flow: one pixel of anti-aliasing.
    let ws = max(fwidth(s.a), 1e-4);
    let wl = max(fwidth(l.a), 1e-4);

    // Gas: translucent wisps under the liquid; drifting noise breaks the cloud up.
    if (g.a > 1e-4) {
        let gc = g.rgb / g.a;
        let wisp = fbm(world * 0.04 + vec2<f32>(frame.time * 0.3, -frame.time * 0.2));
        let a = smoothstep(0.02, 1.2, g.a) * (0.25 + 0.6 * wisp);
        c = mix(c, gc, a);
    }

    // Dynamic solids: rock-textured chunks in their material colour.
    if (s.a > 1e-4) {
        let base = s.rgb / s.a;
        let grain = 0.75 + 0.45 * fbm(world * 0.3);
        let edge = 1.0 - aa_step(frame.tint, s.a, ws * 4.0);
        let sc = base * grain * (0.85 + 0.35 * edge);
        c = mix(c, sc, aa_step(frame.surface, s.a, ws));
    }

    // Liquid.
    if (l.a > 1e-4) {
        let body = l.rgb / l.a;
        let cover = aa_step(frame.surface, l.a, wl);
        let inner = aa_step(frame.tint, l.a, max(wl, 0.08));
        let depth = clamp((l.a - frame.tint) / (frame.tint * 2.0), 0.0, 1.0);
        let band = mix(body, vec3<f32>(1.0), 0.4);
        var lc = mix(band, body * (1.0 - 0.3 * depth), inner);
        let heat = aux.b;
        lc = lc + vec3<f32>(1.0, 0.5, 0.12) * heat * heat * 0.9;
        // Refracting liquids are see-through to the degree they refract (water clear, magma not).
        // Foam pushes the colour past white; froth is opaque.
        let froth = clamp(max(max(lc.r, lc.g), lc.b) - 1.0, 0.0, 1.0);
        let opacity = mix(mix(1.0, 0.62, aux.a * inner), 1.0, froth);
        c = mix(c, min(lc, vec3<f32>(1.0)), cover * opacity);
    }
    return vec4<f32>(c, 1.0);
}
