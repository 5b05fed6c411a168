// sprites.wgsl -- procedural entity shapes (ship, missile, survivor, enemy) as signed distance
// functions in the sprite's rotated local frame, anti-aliased with fwidth. Entities in the
// PixelJunk Shooter talk's game are drawn over the fluid; ours need no textures.

struct VOut {
    @builtin(position) pos: vec4<f32>,
    @location(0) local: vec2<f32>,
    @location(1) @interpolate(flat) kind: u32,
};

const MARGIN: f32 = 1.35;

@vertex
fn vs_main(@builtin(vertex_index) corner: u32, @location(0) centre: vec2<f32>,
           @location(1) angle_radius: vec2<f32>, @location(2) kind: u32) -> VOut {
    let c = (vec2<f32>(f32(corner & 1u), f32(corner >> 1u)) * 2.0 - 1.0) * MARGIN;
    let cs = vec2<f32>(cos(angle_radius.x), sin(angle_radius.x));
    let r = vec2<f32>(c.x * cs.x - c.y * cs.y, c.x * cs.y + c.y * cs.x);
    var o: VOut;
    o.pos = vec4<f32>(world_to_ndc(centre + r * angle_radius.y), 0.0, 1.0);
    o.local = c;
    o.kind = kind;
    return o;
}

fn sd_circle(p: vec2<f32>, r: f32) -> f32 {
    return length(p) - r;
}

fn sd_segment(p: vec2<f32>, a: vec2<f32>, b: vec2<f32>, r: f32) -> f32 {
    let pa = p - a;
    let ba = b - a;
    let h = clamp(dot(pa, ba) / dot(ba, ba), 0.0, 1.0);
    return length(pa - ba * h) - r;
}

fn sd_box(p: vec2<f32>, half: vec2<f32>, r: f32) -> f32 {
    let q = abs(p) - half + vec2<f32>(r);
    return length(max(q, vec2<f32>(0.0))) + min(max(q.x, q.y), 0.0) - r;
}

// Triangle (Inigo Quilez's exact 2D triangle distance).
fn sd_triangle(p: vec2<f32>, p0: vec2<f32>, p1: vec2<f32>, p2: vec2<f32>) -> f32 {
    let e0 = p1 - p0;
    let e1 = p2 - p1;
    let e2 = p0 - p2;
    let v0 = p - p0;
    let v1 = p - p1;
    let v2 = p - p2;
    let pq0 = v0 - e0 * clamp(dot(v0, e0) / dot(e0, e0), 0.0, 1.0);
    let pq1 = v1 - e1 * clamp(dot(v1, e1) / dot(e1, e1), 0.0, 1.0);
    let pq2 = v2 - e2 * clamp(dot(v2, e2) / dot(e2, e2), 0.0, 1.0);
    let s = sign(e0.x * e2.y - e0.y * e2.x);
    let d = min(min(vec2<f32>(dot(pq0, pq0), s * (v0.x * e0.y - v0.y * e0.x)),
                    vec2<f32>(dot(pq1, pq1), s * (v1.x * e1.y - v1.y * e1.x))),
                vec2<f32>(dot(pq2, pq2), s * (v2.x * e2.y - v2.y * e2.x)));
    return -sqrt(d.x) * sign(d.y);
}

fn coverage(d: f32) -> f32 {
    return clamp(0.5 - d / max(fwidth(d), 1e-4), 0.0, 1.0);
}

// Paints shape `d` with `color` over `acc` (straight alpha).
fn over(acc: vec4<f32>, color: vec3<f32>, a: f32) -> vec4<f32> {
    let out_a = a + acc.a * (1.0 - a);
    let rgb = (color * a + acc.rgb * acc.a * (1.0 - a)) / max(out_a, 1e-4);
    return vec4<f32>(rgb, out_a);
}

@fragment
fn fs_main(v: VOut) -> @location(0) vec4<f32> {
    let p = v.local;
    var acc = vec4<f32>(0.0);
    switch v.kind {
        case 0u: {
            // Ship: arrowhead along +x with a notched tail and a glowing cockpit.
            let hull = max(sd_triangle(p, vec2<f32>(1.0, 0.0), vec2<f32>(-0.8, 0.72), vec2<f32>(-0.8, -0.72)),
                           -sd_circle(p - vec2<f32>(-1.05, 0.0), 0.45));
            let glow = smoothstep(0.6, 0.0, hull) * 0.35;
            acc = over(acc, vec3<f32>(0.3, 0.8, 1.0), glow);
            acc = over(acc, vec3<f32>(0.82, 0.9, 0.95), coverage(hull));
            acc = over(acc, vec3<f32>(1.0, 0.55, 0.1), coverage(sd_circle(p - vec2<f32>(0.05, 0.0), 0.2)));
        }
        case 1u: {
            // Missile: capsule body, red tip, flame behind.
            let flame = sd_segment(p, vec2<f32>(-1.2, 0.0), vec2<f32>(-0.6, 0.0), 0.12);
            acc = over(acc, vec3<f32>(1.0, 0.7, 0.2), smoothstep(0.25, -0.05, flame));
            acc = over(acc, vec3<f32>(0.85, 0.85, 0.8), coverage(sd_segment(p, vec2<f32>(-0.6, 0.0), vec2<f32>(0.6, 0.0), 0.2)));
            acc = over(acc, vec3<f32>(0.9, 0.15, 0.1), coverage(sd_circle(p - vec2<f32>(0.65, 0.0), 0.2)));
        }
        case 2u: {
            // Survivor: little person with a rescue halo.
            let body = min(sd_circle(p - vec2<f32>(0.0, -0.55), 0.27), sd_box(p - vec2<f32>(0.0, 0.3), vec2<f32>(0.3, 0.5), 0.15));
            acc = over(acc, vec3<f32>(1.0, 0.95, 0.4), smoothstep(0.5, 0.0, body) * 0.35);
            acc = over(acc, vec3<f32>(0.35, 0.95, 0.45), coverage(body));
        }
        case 4u, 5u: {
            // Exit: a ring, glowing green once open (4), grey while survivors wait (5).
            let ring = abs(length(p) - 0.75) - 0.12;
            let open = v.kind == 4u;
            let color = select(vec3<f32>(0.5, 0.52, 0.58), vec3<f32>(0.35, 1.0, 0.55), open);
            acc = over(acc, color, smoothstep(0.5, 0.0, ring) * select(0.15, 0.5, open));
            acc = over(acc, color, coverage(ring));
        }
        case 6u: {
            // Gem: a cyan diamond with a glint.
            let r = vec2<f32>(p.x + p.y, p.y - p.x) * 0.7071;
            let gem = sd_box(r, vec2<f32>(0.55, 0.55), 0.05);
            acc = over(acc, vec3<f32>(0.4, 1.0, 1.0), smoothstep(0.45, 0.0, gem) * 0.4);
            acc = over(acc, vec3<f32>(0.3, 0.85, 0.95), coverage(gem));
            acc = over(acc, vec3<f32>(1.0, 1.0, 1.0), coverage(sd_circle(p - vec2<f32>(-0.2, -0.25), 0.12)));
        }
        case 7u, 8u: {
            // Checkpoint: a post with a flag, green once the ship has touched it (7).
            let post = sd_box(p - vec2<f32>(-0.4, 0.0), vec2<f32>(0.08, 0.9), 0.02);
            let flag = sd_triangle(p, vec2<f32>(-0.32, -0.85), vec2<f32>(0.7, -0.55), vec2<f32>(-0.32, -0.25));
            let color = select(vec3<f32>(0.6, 0.6, 0.65), vec3<f32>(0.35, 1.0, 0.55), v.kind == 7u);
            acc = over(acc, vec3<f32>(0.75, 0.75, 0.78), coverage(post));
            acc = over(acc, color, coverage(flag));
        }
        case 9u: {
            // Turret: an armoured dome with its barrel along +x (toward the ship).
            let dome = sd_circle(p, 0.62);
            let barrel = sd_segment(p, vec2<f32>(0.0, 0.0), vec2<f32>(1.0, 0.0), 0.16);
            acc = over(acc, vec3<f32>(0.45, 0.42, 0.45), coverage(barrel));
            acc = over(acc, vec3<f32>(0.7, 0.16, 0.18), coverage(dome));
            acc = over(acc, vec3<f32>(1.0, 0.85, 0.3), coverage(sd_circle(p, 0.22)));
        }
        case 11u, 12u: {
            // Switch: a lever on a plate, leaning left and amber until thrown (12: right, green).
            let thrown = v.kind == 12u;
            let tip = select(vec2<f32>(-0.55, -0.6), vec2<f32>(0.55, -0.6), thrown);
            let plate = sd_box(p - vec2<f32>(0.0, 0.55), vec2<f32>(0.75, 0.2), 0.05);
            let lever = sd_segment(p, vec2<f32>(0.0, 0.4), tip, 0.12);
            let color = select(vec3<f32>(1.0, 0.7, 0.2), vec3<f32>(0.35, 1.0, 0.55), thrown);
            acc = over(acc, vec3<f32>(0.55, 0.55, 0.6), coverage(plate));
            acc = over(acc, color, coverage(lever));
            acc = over(acc, color, coverage(sd_circle(p - tip, 0.2)));
        }
        case 13u: {
            // Laser beam dot: a white-hot core in a red glow.
            let dot = sd_circle(p, 0.3);
            acc = over(acc, vec3<f32>(1.0, 0.2, 0.15), smoothstep(1.0, 0.0, dot) * 0.5);
            acc = over(acc, vec3<f32>(1.0, 0.9, 0.85), coverage(dot));
        }
        case 14u, 15u, 16u, 17u: {
            // Suit: a capsule in a glowing ring, coloured by what it does (magma orange, water
            // blue, inverter white over blue, magnetic violet).
            let colors = array<vec3<f32>, 4>(
                vec3<f32>(1.0, 0.45, 0.1), vec3<f32>(0.3, 0.6, 1.0),
                vec3<f32>(0.9, 0.95, 1.0), vec3<f32>(0.7, 0.35, 0.95));
            let color = colors[v.kind - 14u];
            let ring = abs(length(p) - 0.82) - 0.08;
            let capsule = sd_segment(p, vec2<f32>(0.0, -0.3), vec2<f32>(0.0, 0.3), 0.32);
            acc = over(acc, color, smoothstep(0.5, 0.0, ring) * 0.35);
            acc = over(acc, color, coverage(ring));
            acc = over(acc, color, coverage(capsule));
            acc = over(acc, vec3<f32>(1.0, 1.0, 1.0), coverage(sd_circle(p - vec2<f32>(-0.1, -0.25), 0.09)));
        }
        case 18u, 19u: {
            // Pod: a grey shell, empty (18) or holding what it soaked up (19).
            let shell = sd_circle(p, 0.8);
            let inner = sd_circle(p, 0.6);
            acc = over(acc, vec3<f32>(0.62, 0.64, 0.7), coverage(shell));
            acc = over(acc, vec3<f32>(0.12, 0.13, 0.16), coverage(inner));
            if (v.kind == 19u) {
                acc = over(acc, vec3<f32>(0.35, 0.75, 1.0), coverage(max(inner, -p.y)));
            }
        }
        case 20u, 21u: {
            // Electromagnet: an iron core wound in copper, in a violet halo while on (20).
            let on = v.kind == 20u;
            let core = sd_box(p, vec2<f32>(0.35, 0.8), 0.08);
            let coil = sd_box(p, vec2<f32>(0.7, 0.5), 0.12);
            let bands = abs(fract(p.y * 3.0) - 0.5) - 0.2;
            if (on) {
                acc = over(acc, vec3<f32>(0.7, 0.35, 0.95), smoothstep(0.9, 0.0, coil) * 0.45);
            }
            acc = over(acc, vec3<f32>(0.5, 0.52, 0.58), coverage(core));
            acc = over(acc, select(vec3<f32>(0.55, 0.35, 0.2), vec3<f32>(0.95, 0.6, 0.3), on),
                coverage(max(coil, bands)));
        }
        case 10u: {
            // Enemy shot: a hot pink-orange ball with a glow.
            let ball = sd_circle(p, 0.45);
            acc = over(acc, vec3<f32>(1.0, 0.35, 0.5), smoothstep(0.55, 0.0, ball) * 0.6);
            acc = over(acc, vec3<f32>(1.0, 0.8, 0.6), coverage(ball));
        }
        default: {
            // Enemy (a crawler): spiky red blob with one eye.
            let a = atan2(p.y, p.x);
            let spiky = length(p) - (0.72 + 0.2 * cos(a * 8.0));
            acc = over(acc, vec3<f32>(0.85, 0.12, 0.2), coverage(spiky));
            acc = over(acc, vec3<f32>(1.0, 1.0, 0.9), coverage(sd_circle(p - vec2<f32>(0.2, 0.0), 0.25)));
            acc = over(acc, vec3<f32>(0.05, 0.0, 0.0), coverage(sd_circle(p - vec2<f32>(0.3, 0.0), 0.11)));
        }
    }
    if (acc.a <= 0.002) {
        discard;
    }
    return encode_output(acc);
}
