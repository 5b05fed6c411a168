// Walls and ship in one full-screen pass: the level's wall bitmap as a texture, the ship as a
// signed-distance triangle. The fluid passes draw on top of this.

struct View {
    map_size: vec2<f32>,
    target_size: vec2<f32>,
    ship_pos: vec2<f32>,
    ship_angle: f32,
    ship_radius: f32,
};

@group(0) @binding(0) var<uniform> view: View;
@group(0) @binding(1) var walls: texture_2d<f32>;

struct VsOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
};

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> VsOut {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    var out: VsOut;
    out.clip = vec4<f32>(uv * vec2<f32>(2.0, -2.0) + vec2<f32>(-1.0, 1.0), 0.0, 1.0);
    out.uv = uv;
    return out;
}

fn hash(p: vec2<f32>) -> f32 {
    return fract(sin(dot(p, vec2<f32>(127.1, 311.7))) * 43758.5453);
}

// Distance from p to the ship's triangle (nose along +x in ship space).
fn ship_sdf(p: vec2<f32>) -> f32 {
    let c = cos(view.ship_angle);
    let s = sin(view.ship_angle);
    let d = p - view.ship_pos;
    let q = vec2<f32>(c * d.x + s * d.y, -s * d.x + c * d.y) / view.ship_radius;
    let a = max(abs(q.y) * 0.9 + q.x * 0.5, -q.x - 0.6);
    return (a - 0.55) * view.ship_radius;
}

@fragment
fn fs_main(in: VsOut) -> @location(0) vec4<f32> {
    // Letterbox the map into the target, keeping its aspect.
    let scale = min(view.target_size.x / view.map_size.x, view.target_size.y / view.map_size.y);
    let offset = (view.target_size - view.map_size * scale) * 0.5;
    let world = (in.uv * view.target_size - offset) / scale;
    if (any(world < vec2<f32>(0.0)) || any(world >= view.map_size)) {
        return vec4<f32>(0.0, 0.0, 0.0, 1.0);
    }
    let texel = vec2<i32>(world);
    let wall = textureLoad(walls, texel, 0).r;
    let grain = hash(floor(world / 3.0));
    var colour = vec3<f32>(0.03, 0.035, 0.06) + vec3<f32>(0.02) * grain;
    if (wall > 0.5) {
        colour = mix(vec3<f32>(0.30, 0.22, 0.16), vec3<f32>(0.42, 0.33, 0.24), grain);
    }
    let ship = ship_sdf(world);
    let edge = 1.0 - smoothstep(-0.75, 0.75, ship);
    colour = mix(colour, vec3<f32>(0.85, 0.9, 1.0), edge);
    return vec4<f32>(colour, 1.0);
}
