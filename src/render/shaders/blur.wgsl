// blur.wgsl -- separable Gaussian blur of a low-res particle buffer (talk, Episode 2: "blur the
// offscreen buffer"). params.dir is (1,0) or (0,1); 13 taps at low-res texel spacing.

struct Params {
    dir: vec2<f32>,
    sigma: f32,
    pad: f32,
};

@group(1) @binding(0) var<uniform> params: Params;
@group(1) @binding(1) var src: texture_2d<f32>;

@fragment
fn fs_main(v: FsIn) -> @location(0) vec4<f32> {
    let step = params.dir / frame.low_size;
    let s = max(params.sigma, 0.3);
    var acc = vec4<f32>(0.0);
    var wsum = 0.0;
    for (var i = -6; i <= 6; i = i + 1) {
        let x = f32(i);
        let w = exp(-x * x / (2.0 * s * s));
        acc = acc + w * textureSampleLevel(src, lin, v.uv + step * x, 0.0);
        wsum = wsum + w;
    }
    return acc / wsum;
}
