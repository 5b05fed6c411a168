// present.wgsl -- copies the finished low-level picture to the output target (window surface
// or headless texture), decoding sRGB first when the target encodes it again.

struct Params {
    unused: vec4<f32>,
};

@group(1) @binding(0) var<uniform> params: Params;
@group(1) @binding(1) var picture: texture_2d<f32>;

@fragment
fn fs_main(v: FsIn) -> @location(0) vec4<f32> {
    return encode_output(textureSampleLevel(picture, lin, v.uv, 0.0));
}
