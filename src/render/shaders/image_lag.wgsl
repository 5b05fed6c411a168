// image_lag.wgsl -- the liquid buffer is "not fully cleared" (talk, Episode 2 "Cohesiveness"):
// last frame's low-res liquid picture, decayed by frame.lag_decay, stays wherever it is denser
// than this frame's splat, so free-falling liquid keeps one cohesive mass. Last frame's picture is
// re-projected through the camera move so scrolling does not smear it.

struct Params {
    unused: vec4<f32>,
};

@group(1) @binding(0) var<uniform> params: Params;
@group(1) @binding(1) var current_tex: texture_2d<f32>;
@group(1) @binding(2) var history_tex: texture_2d<f32>;

struct LagOut {
    @location(0) liquid: vec4<f32>,
    @location(1) history: vec4<f32>,
};

@fragment
fn fs_main(v: FsIn) -> LagOut {
    let current = textureSampleLevel(current_tex, lin, v.uv, 0.0);
    let world = view_uv_to_world(v.uv);
    let prev_uv = (world - frame.prev_view_min) / frame.view_size;
    var kept = vec4<f32>(0.0);
    if (all(prev_uv >= vec2<f32>(0.0)) && all(prev_uv <= vec2<f32>(1.0))) {
        kept = textureSampleLevel(history_tex, lin, prev_uv, 0.0) * (frame.lag_decay * frame.history);
    }
    // Whichever is denser wins, so resting liquid does not brighten frame after frame.
    let o = select(current, kept, kept.a > current.a);
    var out: LagOut;
    out.liquid = o;
    out.history = o;
    return out;
}
