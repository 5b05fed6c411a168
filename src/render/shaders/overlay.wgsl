// overlay.wgsl -- the editor's debug views: flat-coloured triangles placed in target pixels.

struct OverlayOut {
    @builtin(position) pos: vec4<f32>,
    @location(0) color: vec4<f32>,
};

@vertex
fn vs_overlay(@location(0) pos: vec2<f32>, @location(1) color: vec4<f32>) -> OverlayOut {
    let t = pos / frame.target_size;
    var o: OverlayOut;
    o.pos = vec4<f32>(t.x * 2.0 - 1.0, 1.0 - t.y * 2.0, 0.0, 1.0);
    o.color = color;
    return o;
}

@fragment
fn fs_overlay(v: OverlayOut) -> @location(0) vec4<f32> {
    return encode_output(v.color);
}
