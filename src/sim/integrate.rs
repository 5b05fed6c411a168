//! Integrate stage (seed: "Update job", "Verlet integration"; NUMERICS "Integration").
//! Position Verlet with the variable-step correction
//! `x' = x + (x - x_prev) dt/dt_prev + a dt (dt + dt_prev)/2` (exact for constant acceleration;
//! the slide's formula coded literally halves gravity). The store keeps the displacement
//! `x - x_prev` instead of `x_prev`: the same scheme, but the velocity is not re-derived from two
//! rounded positions every substep (in f32 that cancellation cost 7.6e-5 relative after 1 s of
//! free fall; the displacement form stays near 1e-7). The displacement per substep is clamped
//! below the particle radius so nothing tunnels through 1-px walls (NUMERICS "Tunnelling");
//! walls push out along the field's normal (nearest wall point, exact in concave corners); the
//! velocity loses its parts into the walls and the tangential part takes the wall friction. The radius
//! bias is lerped toward its target, contracting about 4x faster than it expands (seed
//! "Maintaining the incompressibility of liquid").

use super::config::{Parallelism, SimConfig};
use super::contact::ContactSums;
use super::material::{MAX_MATERIALS, MaterialTable};
use super::par::for_chunks;
use super::sleep;
use super::store::Particles;
use crate::field::{SignedField, Tiles};
use glam::Vec2;

pub struct IntegrateParams<'a> {
    pub dt: f32,
    pub dt_prev: f32,
    pub config: &'a SimConfig,
    pub field: &'a SignedField,
    pub tiles: &'a Tiles,
    pub par: Parallelism,
}

/// Push-out passes per substep: a second and third resolve corners where leaving one wall
/// touches another.
const WALL_PASSES: usize = 6;

/// Normals of the walls a particle touched this substep (one per push-out pass).
#[derive(Clone, Copy, Default)]
pub struct WallHits {
    normals: [Vec2; WALL_PASSES],
    n: usize,
}

impl WallHits {
    pub fn any(&self) -> bool {
        self.n > 0
    }

    /// Removes the parts of `v` that point into a touched wall (two rounds: in a V corner,
    /// leaving one wall can point into the other) and applies `friction` to the tangential
    /// part along the first wall (viscous: a Coulomb law made piles stick and slip). `v` is
    /// the displacement realised after the push-out; its outward part is capped at the
    /// intended displacement's, so the position correction itself never becomes a bounce.
    pub fn respond(&self, mut v: Vec2, intended: Vec2, friction: f32) -> Vec2 {
        for n in &self.normals[..self.n] {
            let excess = v.dot(*n) - intended.dot(*n).max(0.0);
            if excess > 0.0 {
                v -= *n * excess;
            }
        }
        for _ in 0..2 {
            for n in &self.normals[..self.n] {
                let vn = v.dot(*n);
                if vn < 0.0 {
                    v -= *n * vn;
                }
            }
        }
        if let Some(n) = self.normals[..self.n].first() {
            let vn = v.dot(*n);
            v = *n * vn + (v - *n * vn) * (1.0 - friction);
        }
        v
    }
}

/// True when the pixel under `x` is farther than `radius` plus a pixel diagonal from any
/// wall, so no push-out can be needed: first from the coarse tiles (they stay in cache), then,
/// near walls, from the pixel itself. The same answer as the pixel alone (a clear tile is clear
/// at every pixel).
#[inline]
fn clear_of_walls(field: &SignedField, tiles: &Tiles, size: Vec2, x: Vec2, radius: f32) -> bool {
    // Inside the map (`size`: its width and height as floats; NaN fails too).
    if !(x.x >= 0.0 && x.y >= 0.0 && x.x < size.x && x.y < size.y) {
        return false;
    }
    // Truncation is the floor for non-negative x (and a cast, where `floor` is a libm call on
    // baseline x86-64).
    // SAFETY: 0 <= x < size (checked above), far below 2^32, so both truncations fit a u32
    // (`as` adds saturation code to each).
    let (px, py) = unsafe { (x.x.to_int_unchecked::<u32>(), x.y.to_int_unchecked::<u32>()) };
    let margin = radius + 1.5;
    tiles.clear(px, py, margin) || field.distance_at(px, py) < -margin
}

/// Moves `x` out of the walls (a position `clear_of_walls` did not clear); returns the new
/// position and the walls touched.
#[inline]
pub fn resolve_walls(field: &SignedField, mut x: Vec2, radius: f32) -> (Vec2, WallHits) {
    let mut hits = WallHits::default();
    for _ in 0..WALL_PASSES {
        match field.push_out(x, radius) {
            Some(po) if po.depth > 0.0 => {
                x += po.normal * po.depth;
                hits.normals[hits.n] = po.normal;
                hits.n += 1;
            }
            _ => break,
        }
    }
    (x, hits)
}

/// Clamps `v` to length `max`.
#[inline]
pub fn clamp_len(v: Vec2, max: f32) -> Vec2 {
    let l2 = v.length_squared();
    if l2 > max * max { v * (max / l2.sqrt()) } else { v }
}

/// Per-material constants of one substep, by material id (a fixed array: the loop reads a few
/// floats instead of walking a `Material`).
#[derive(Clone, Copy, Default)]
struct MatStep {
    rigid: bool,
    radius: f32,
    /// Velocity factor: the Verlet dt ratio times the drag.
    carry: f32,
    /// Gravity displacement of this substep.
    fall: Vec2,
    /// Largest displacement per substep (px).
    max_step: f32,
    wall_friction: f32,
    /// Largest radius bias (px).
    bias_cap: f32,
}

pub fn run(
    p: &mut Particles,
    inv: &[u32],
    contacts: &[ContactSums],
    table: &MaterialTable,
    ip: &IntegrateParams,
) {
    let (dt, dt_prev, cfg) = (ip.dt, ip.dt_prev, ip.config);
    let ratio = dt / dt_prev;
    let accel_factor = dt * (dt + dt_prev) * 0.5;
    let inv_dt = 1.0 / dt;
    // The contact sums hold the acceleration times dt² of the substep (contact.rs).
    let inv_dt2 = 1.0 / (dt * dt);
    let mut consts = [MatStep::default(); MAX_MATERIALS];
    for (id, m) in table.iter() {
        consts[id.index()] = MatStep {
            rigid: m.rigid,
            radius: m.radius,
            carry: ratio * (1.0 - m.drag * dt).max(0.0),
            fall: cfg.gravity * m.gravity_scale * accel_factor,
            max_step: cfg.max_step * m.radius,
            wall_friction: m.wall_friction,
            bias_cap: cfg.bias_max * m.radius,
        };
    }
    let (expand, contract) = ((cfg.bias_expand * dt).min(1.0), (cfg.bias_contract * dt).min(1.0));
    let (mats, sleep_after, bias_gain) = (&p.material, cfg.sleep_after, cfg.bias_gain);
    let (field, tiles) = (ip.field, ip.tiles);
    let size = Vec2::new(field.width() as f32, field.height() as f32);
    let data = (
        p.pos.as_mut_slice(),
        (p.vel.as_mut_slice(), (p.bias.as_mut_slice(), (p.impact.as_mut_slice(), p.flags.as_mut_slice()))),
    );
    type Chunk<'c> = (&'c mut [Vec2], (&'c mut [Vec2], (&'c mut [f32], (&'c mut [f32], &'c mut [u8]))));
    // `move`: the loop reads its constants from registers, not through references to them.
    for_chunks(ip.par, data, move |s, (pos, (vel, (bias, (impact, flags)))): Chunk| {
        // Every slice cut to the chunk's length: one bounds check on `k` covers them all.
        let len = pos.len();
        let (mats, inv) = (&mats[s..s + len], &inv[s..s + len]);
        let (vel, bias, impact, flags) =
            (&mut vel[..len], &mut bias[..len], &mut impact[..len], &mut flags[..len]);
        for k in 0..len {
            let m = consts[mats[k].index() % MAX_MATERIALS];
            if m.rigid {
                continue;
            }
            let c = contacts[inv[k] as usize];
            if sleep::asleep(flags[k], sleep_after) {
                // A sleeper stays put; touched hard, it moves from the next substep on, when
                // all its pairs count again (sleep.rs).
                if c.wake {
                    flags[k] = sleep::woken(flags[k]);
                }
                continue;
            }
            let x = pos[k];
            let free = vel[k] * m.carry + m.fall;
            let disp = clamp_len(free + c.accel(inv_dt2) * accel_factor, m.max_step);
            let v = if clear_of_walls(field, tiles, size, x + disp, m.radius) {
                // No wall within reach: the velocity is the displacement as computed
                // (re-deriving it from two rounded positions would bring back the
                // cancellation error).
                pos[k] = x + disp;
                disp
            } else {
                let (xn, wall) = resolve_walls(field, x + disp, m.radius);
                pos[k] = xn;
                // After a push-out the velocity is the realised displacement (a blocked
                // particle stops), less any bounce the correction added.
                let v = if wall.any() { wall.respond(xn - x, disp, m.wall_friction) } else { disp };
                clamp_len(v, m.max_step)
            };
            vel[k] = v;
            // A plain comparison: no NaN rules needed (positions are finite).
            let jolt = (v - free).length() * inv_dt;
            impact[k] = if jolt > impact[k] { jolt } else { impact[k] };
            let target = (bias_gain * c.ingress).clamp(0.0, m.bias_cap);
            let rate = if target > bias[k] { expand } else { contract };
            bias[k] += rate * (target - bias[k]);
        }
    });
}
