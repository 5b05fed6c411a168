// hud.wgsl -- HUD rectangles in target pixels (gauge frames, fills, and the 5x7 pixel font's
// lit cells), straight-alpha colours.

struct VOut {
    @builtin(position) pos: vec4<f32>,
    @location(0) color: vec4<f32>,
};

@vertex
fn vs_main(@builtin(vertex_index) corner: u32, @location(0) rect: vec4<f32>,
           @location(1) color: vec4<f32>) -> VOut {
    let c = vec2<f32>(f32(corner & 1u), f32(corner >> 1u));
    let px = rect.xy + c * rect.zw;
    var o: VOut;
    o.pos = vec4<f32>(px.x / frame.target_size.x * 2.0 - 1.0, 1.0 - px.y / frame.target_size.y * 2.0, 0.0, 1.0);
    o.color = color;
    return o;
}

@fragment
fn fs_main(v: VOut) -> @location(0) vec4<f32> {
    return encode_output(v.color);
}
