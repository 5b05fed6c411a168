// One jump-flooding pass (Rong & Tan 2006), signed: per pixel the nearest wall seed and the
// nearest free seed, packed as (x + 1) | (y + 1) << 16 in padded coordinates. The same
// arithmetic and tie rule as `pass` in jfa.rs (smaller squared distance, then smaller packed
// seed), so the CPU and the GPU agree bit for bit. Loaded by jfa_gpu.rs with include_str!.

struct Params {
    width: u32,
    height: u32,
    step: u32,
    pad: u32,
}

const NONE: u32 = 0xffffffffu;

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> src: array<vec2<u32>>;
@group(0) @binding(2) var<storage, read_write> dst: array<vec2<u32>>;

// Squared distance from pixel p to a packed seed (NONE is never nearer than anything).
fn dist2(p: vec2<i32>, seed: u32) -> u32 {
    if (seed == NONE) {
        return NONE;
    }
    let d = vec2<i32>(i32(seed & 0xffffu), i32(seed >> 16u)) - p;
    return u32(d.x * d.x + d.y * d.y);
}

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if (id.x >= params.width || id.y >= params.height) {
        return;
    }
    let p = vec2<i32>(id.xy);
    let k = i32(params.step);
    var best_w = NONE;
    var d2_w = NONE;
    var best_f = NONE;
    var d2_f = NONE;
    for (var dy = -1; dy <= 1; dy++) {
        for (var dx = -1; dx <= 1; dx++) {
            let q = p + vec2<i32>(dx, dy) * k;
            if (q.x < 0 || q.y < 0 || q.x >= i32(params.width) || q.y >= i32(params.height)) {
                continue;
            }
            let seeds = src[u32(q.y) * params.width + u32(q.x)];
            let dw = dist2(p, seeds.x);
            if (seeds.x != NONE && (dw < d2_w || (dw == d2_w && seeds.x < best_w))) {
                d2_w = dw;
                best_w = seeds.x;
            }
            let df = dist2(p, seeds.y);
            if (seeds.y != NONE && (df < d2_f || (df == d2_f && seeds.y < best_f))) {
                d2_f = df;
                best_f = seeds.y;
            }
        }
    }
    dst[u32(p.y) * params.width + u32(p.x)] = vec2<u32>(best_w, best_f);
}
