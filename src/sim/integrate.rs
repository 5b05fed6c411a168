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
//! "Maintaining the incompressibility of liquid"), and stays put within a dead band of it.
//!
//! Four consecutive particles of one free material, awake and clear of walls after the move (a
//! fluid not touching a wall: 98 % of the groups of the 32k dam break) take one set of vector
//! operations; the others go one by one through the same generic law (lanes.rs), so both paths
//! give the same bits (a test compares them). Cachegrind on 40 ticks of that dam break: 618 M ->
//! 410 M instructions in this stage.

use super::config::{Parallelism, SimConfig};
use super::contact::ContactSums;
use super::lanes::{Lane, Xy};
use super::material::{MAX_MATERIALS, MaterialId, MaterialTable};
use super::par::for_blocks;
use super::sleep;
use super::store::Particles;
use crate::field::{SignedField, Tiles};
use glam::{Vec2, Vec4};

pub struct IntegrateParams<'a> {
    pub dt: f32,
    pub dt_prev: f32,
    pub config: &'a SimConfig,
    pub field: &'a SignedField,
    pub tiles: &'a Tiles,
    /// Something sleeps (else no particle's flags need a look).
    pub sleepers: bool,
    pub par: Parallelism,
}

/// Particles per chunk of the stage: smaller than the other stages' (its cost per particle
/// varies most, with the walls near it, so smaller chunks share it out more evenly).
const CHUNK: usize = 256;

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
    let Some((px, py)) = pixel(size, x) else { return false };
    let margin = radius + 1.5;
    tiles.clear(px, py, margin) || field.distance_at(px, py) < -margin
}

/// The pixel under `x` if it lies inside the map (`size`: its width and height as floats; NaN
/// is outside).
#[inline(always)]
fn pixel(size: Vec2, x: Vec2) -> Option<(u32, u32)> {
    if !(x.x >= 0.0 && x.y >= 0.0 && x.x < size.x && x.y < size.y) {
        return None;
    }
    // Truncation is the floor for non-negative x (and a cast, where `floor` is a libm call on
    // baseline x86-64).
    // SAFETY: 0 <= x < size (checked above), far below 2^32, so both truncations fit a u32
    // (`as` adds saturation code to each).
    Some(unsafe { (x.x.to_int_unchecked::<u32>(), x.y.to_int_unchecked::<u32>()) })
}

/// Moves `x` out of the walls (a position `clear_of_walls` did not clear); returns the new
/// position and the walls touched. (Near a straight wall face the push-out takes the tiles'
/// short cut, `SignedField::push_out_flat`.)
#[inline]
pub fn resolve_walls(field: &SignedField, tiles: &Tiles, mut x: Vec2, radius: f32) -> (Vec2, WallHits) {
    let mut hits = WallHits::default();
    for _ in 0..WALL_PASSES {
        match field.push_out_flat(x, radius, tiles) {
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
    Xy::from(v).clamp_len(max).into()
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
    /// Largest radius bias (px), and the dead band of its lerp (px).
    bias_cap: f32,
    bias_band: f32,
}

/// What integrating a particle reads besides its own arrays: the step's factors, the
/// per-material constants, the contact sums and the walls (the same for every chunk).
struct Law<'a> {
    consts: [MatStep; MAX_MATERIALS],
    contacts: &'a [ContactSums],
    /// 1 / dt² (the contact sums hold the acceleration times dt², contact.rs), the Verlet
    /// acceleration factor dt (dt + dt_prev) / 2, and 1 / dt.
    inv_dt2: f32,
    accel_factor: f32,
    inv_dt: f32,
    /// Bias lerp rates per substep toward a larger and a smaller bias, and the bias gain.
    expand: f32,
    contract: f32,
    bias_gain: f32,
    sleep_after: u8,
    sleepers: bool,
    field: &'a SignedField,
    tiles: &'a Tiles,
    /// The map's width and height as floats.
    size: Vec2,
}

/// One chunk of the particle arrays, every slice of the same length.
struct Chunk<'c> {
    pos: &'c mut [Vec2],
    vel: &'c mut [Vec2],
    bias: &'c mut [f32],
    impact: &'c mut [f32],
    flags: &'c mut [u8],
    mats: &'c [MaterialId],
    /// Slot -> sorted index (where the contact sums are).
    inv: &'c [u32],
}

pub fn run(
    p: &mut Particles,
    inv: &[u32],
    contacts: &[ContactSums],
    table: &MaterialTable,
    ip: &IntegrateParams,
) {
    let law = Law::new(contacts, table, ip);
    let mats = &p.material;
    let data = (
        p.pos.as_mut_slice(),
        (p.vel.as_mut_slice(), (p.bias.as_mut_slice(), (p.impact.as_mut_slice(), p.flags.as_mut_slice()))),
    );
    type Slices<'c> = (&'c mut [Vec2], (&'c mut [Vec2], (&'c mut [f32], (&'c mut [f32], &'c mut [u8]))));
    // `move`: the loop reads its constants from registers, not through references to them.
    for_blocks(ip.par, CHUNK, data, move |s, (pos, (vel, (bias, (impact, flags)))): Slices| {
        // Every slice cut to the chunk's length: one bounds check on `k` covers them all.
        let len = pos.len();
        let mut c = Chunk {
            pos,
            vel: &mut vel[..len],
            bias: &mut bias[..len],
            impact: &mut impact[..len],
            flags: &mut flags[..len],
            mats: &mats[s..s + len],
            inv: &inv[s..s + len],
        };
        // Four particles at a time where they can share one set of vector operations, else
        // one by one (the same bits either way, lanes.rs).
        let mut k = 0;
        while k + 4 <= len {
            if !law.four(&mut c, k) {
                (k..k + 4).for_each(|k| law.one(&mut c, k));
            }
            k += 4;
        }
        (k..len).for_each(|k| law.one(&mut c, k));
    });
}

/// The Verlet displacement of a substep before any wall: `(free, disp)`, the free flight
/// (inertia, drag and gravity) and that plus the contact acceleration, clamped to the
/// material's largest step.
#[inline(always)]
fn displace<L: Lane>(vel: Xy<L>, accel: Xy<L>, m: &MatStep, accel_factor: f32) -> (Xy<L>, Xy<L>) {
    let free = vel.scale(L::splat(m.carry)) + Xy::splat(m.fall);
    let disp = (free + accel.scale(L::splat(accel_factor))).clamp_len(L::splat(m.max_step));
    (free, disp)
}

/// After the move `v`: the substep's jolt kept if it is the tick's largest (foam events), and
/// the radius bias lerped toward its target from the deepest ingression (`(impact, bias)`).
#[inline(always)]
fn settle<L: Lane>(
    law: &Law,
    m: &MatStep,
    (free, v): (Xy<L>, Xy<L>),
    impact: L,
    ingress: L,
    bias: L,
) -> (L, L) {
    let jolt = (v - free).length_squared().sqrt() * L::splat(law.inv_dt);
    let impact = L::select(jolt.gt(impact), jolt, impact);
    // `clamp(0, cap)` (a NaN stays NaN).
    let (zero, cap) = (L::splat(0.0), L::splat(m.bias_cap));
    let target = L::splat(law.bias_gain) * ingress;
    let target = L::select(zero.gt(target), zero, target);
    let target = L::select(target.gt(cap), cap, target);
    // Within the dead band of its target the bias stays put (`SimConfig::bias_band`).
    let band = L::splat(m.bias_band);
    let shrink = L::select(bias.gt(target + band), L::splat(law.contract), zero);
    let rate = L::select(target.gt(bias + band), L::splat(law.expand), shrink);
    (impact, bias + rate * (target - bias))
}

impl<'a> Law<'a> {
    fn new(contacts: &'a [ContactSums], table: &MaterialTable, ip: &IntegrateParams<'a>) -> Self {
        let (dt, dt_prev, cfg) = (ip.dt, ip.dt_prev, ip.config);
        let ratio = dt / dt_prev;
        let accel_factor = dt * (dt + dt_prev) * 0.5;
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
                bias_band: cfg.bias_band * m.radius,
            };
        }
        Law {
            consts,
            contacts,
            inv_dt2: 1.0 / (dt * dt),
            accel_factor,
            inv_dt: 1.0 / dt,
            expand: (cfg.bias_expand * dt).min(1.0),
            contract: (cfg.bias_contract * dt).min(1.0),
            bias_gain: cfg.bias_gain,
            sleep_after: cfg.sleep_after,
            sleepers: ip.sleepers,
            field: ip.field,
            tiles: ip.tiles,
            size: Vec2::new(ip.field.width() as f32, ip.field.height() as f32),
        }
    }

    /// Integrates particle `k` of the chunk.
    #[inline(always)]
    fn one(&self, c: &mut Chunk, k: usize) {
        let m = self.consts[c.mats[k].index() % MAX_MATERIALS];
        if m.rigid {
            return;
        }
        let sums = &self.contacts[c.inv[k] as usize];
        if sleep::asleep(c.flags[k], self.sleep_after) {
            // A sleeper stays put; touched hard, it moves from the next substep on, when all
            // its pairs count again (sleep.rs).
            if sums.wake {
                c.flags[k] = sleep::woken(c.flags[k]);
            }
            return;
        }
        let x = c.pos[k];
        let (free, disp) = displace(c.vel[k].into(), sums.accel(self.inv_dt2).into(), &m, self.accel_factor);
        let disp = Vec2::from(disp);
        let v = if clear_of_walls(self.field, self.tiles, self.size, x + disp, m.radius) {
            // No wall within reach: the velocity is the displacement as computed (re-deriving
            // it from two rounded positions would bring back the cancellation error).
            c.pos[k] = x + disp;
            disp
        } else {
            let (xn, wall) = resolve_walls(self.field, self.tiles, x + disp, m.radius);
            c.pos[k] = xn;
            // After a push-out the velocity is the realised displacement (a blocked particle
            // stops), less any bounce the correction added.
            let v = if wall.any() { wall.respond(xn - x, disp, m.wall_friction) } else { disp };
            clamp_len(v, m.max_step)
        };
        c.vel[k] = v;
        let (impact, bias) = settle(self, &m, (free, v.into()), c.impact[k], sums.ingress, c.bias[k]);
        (c.impact[k], c.bias[k]) = (impact, bias);
    }

    /// Integrates particles `k..k + 4` of the chunk in vector lanes, where all four are of one
    /// free material, awake, and clear of walls after the move (the usual case: a fluid away
    /// from walls); returns false, having changed nothing, where they are not.
    #[inline(always)]
    fn four(&self, c: &mut Chunk, k: usize) -> bool {
        #[cfg(test)]
        if tests::SCALAR_ONLY.load(std::sync::atomic::Ordering::Relaxed) {
            return false;
        }
        let r = k..k + 4;
        let mat = c.mats[k];
        if c.mats[r.clone()].iter().any(|&m| m != mat) {
            return false;
        }
        let m = self.consts[mat.index() % MAX_MATERIALS];
        if m.rigid {
            // Pinned: nothing moves.
            return true;
        }
        if self.sleepers && c.flags[r.clone()].iter().any(|&f| sleep::asleep(f, self.sleep_after)) {
            return false;
        }
        let inv: &[u32; 4] = c.inv[r.clone()].try_into().expect("four lanes");
        let sums = inv.map(|i| &self.contacts[i as usize]);
        // `accel` of each lane, its multiplication in one vector operation.
        let accel = Xy::gather(sums.map(ContactSums::push_f32)).scale(Vec4::splat(self.inv_dt2));
        let vel: &mut [Vec2; 4] = (&mut c.vel[r.clone()]).try_into().expect("four lanes");
        let (free, disp) = displace(Xy::load(vel), accel, &m, self.accel_factor);
        let pos: &mut [Vec2; 4] = (&mut c.pos[r.clone()]).try_into().expect("four lanes");
        let to = Xy::load(pos) + disp;
        if !self.clear4(to, m.radius) {
            return false;
        }
        to.store(pos);
        disp.store(vel);
        let ingress = Vec4::from_array(sums.map(|s| s.ingress));
        let (impact, bias) = (Vec4::from_slice(&c.impact[r.clone()]), Vec4::from_slice(&c.bias[r.clone()]));
        let (impact, bias) = settle(self, &m, (free, disp), impact, ingress, bias);
        impact.write_to_slice(&mut c.impact[r.clone()]);
        bias.write_to_slice(&mut c.bias[r]);
        true
    }

    /// `clear_of_walls` of four positions: true when all four are clear. First by their tiles
    /// at once; where a tile near a wall does not clear them, by each one's own pixel. (Most of
    /// a fluid in a tile by a wall is clear of it, and such groups used to take the one-by-one
    /// path, which gives the same bits at several times the cost: cachegrind on
    /// `bench sim --quick --threads 1 --particles 8192`, 712 M -> 649 M instructions here.)
    #[inline(always)]
    fn clear4(&self, to: Xy<Vec4>, radius: f32) -> bool {
        let (zero, size) = (Vec4::ZERO, Xy::<Vec4>::splat(self.size));
        // As `pixel` tests it: inside the map, NaN outside.
        let inside = to.x.cmpge(zero) & to.y.cmpge(zero) & to.x.cmplt(size.x) & to.y.cmplt(size.y);
        if !inside.all() {
            return false;
        }
        self.tiles.clear4(to.x, to.y, radius + 1.5)
            || (0..4).all(|k| {
                let x = Vec2::new(to.x[k], to.y[k]);
                clear_of_walls(self.field, self.tiles, self.size, x, radius)
            })
    }
}

#[cfg(test)]
mod tests {
    use crate::sim::scenes;
    use std::sync::atomic::{AtomicBool, Ordering};

    /// Makes integrate take the one-by-one path only (a test running meanwhile still gets the
    /// same bits, only from the other path).
    pub(super) static SCALAR_ONLY: AtomicBool = AtomicBool::new(false);

    #[test]
    fn four_lanes_and_one_by_one_give_the_same_state() {
        // Every path: the mixing cave has walls, rigid ice, sleepers' flags, several materials
        // and interactors; the dam break is mostly four lanes at a time.
        for (name, mut make) in [
            ("mixing", Box::new(|| scenes::mixing(3000)) as Box<dyn FnMut() -> scenes::Scene>),
            ("dam_break", Box::new(|| scenes::dam_break(3000))),
        ] {
            let run = |scalar: bool, s: &mut scenes::Scene| {
                SCALAR_ONLY.store(scalar, Ordering::Relaxed);
                for _ in 0..40 {
                    s.world.step();
                }
                SCALAR_ONLY.store(false, Ordering::Relaxed);
                s.world.state_hash()
            };
            let (mut a, mut b) = (make(), make());
            assert_eq!(run(true, &mut a), run(false, &mut b), "{name}");
        }
    }
}
