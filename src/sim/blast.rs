//! Blasts and laser heat: the hooks the game's rules call between ticks (lasers melting ice and
//! rock, seed "Shooter overview"; explosions) and the react stage's detonations. A blast is a
//! gather: every particle sums the blasts that reach it, in list order, so many explosions in one
//! substep stay deterministic. `heat_disc` fills particles nearest the centre first, each up to
//! its next event (completing a melt, or ignition), like a laser burning in: a block at its
//! melting point that absorbs Q melts Q/L of mass, within one particle.

use super::config::Parallelism;
use super::contact::tie_break;
use super::material::{MaterialId, MaterialTable, Phase};
use super::par::for_chunks;
use super::sleep;
use super::store::{Particles, flag};
use glam::Vec2;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Blast {
    pub centre: Vec2,
    pub radius: f32,
    /// Velocity change at the centre (px/s), falling linearly to 0 at the radius.
    pub impulse: f32,
    /// Enthalpy per unit mass added at the centre, falling off likewise.
    pub heat: f32,
    /// Only particles of this material feel it (a magnet); `None`: all.
    pub only: Option<MaterialId>,
}

/// Applies `blasts` to every live, non-interactor particle: pushes free ones, heats all.
pub fn apply_blasts(p: &mut Particles, table: &MaterialTable, blasts: &[Blast], dt: f32, par: Parallelism) {
    let (pos, mats, handle) = (&p.pos, &p.material, &p.handle);
    let data = (
        p.vel.as_mut_slice(),
        (p.enthalpy.as_mut_slice(), (p.temperature.as_mut_slice(), p.flags.as_mut_slice())),
    );
    type Chunk<'c> = (&'c mut [Vec2], (&'c mut [f32], (&'c mut [f32], &'c mut [u8])));
    for_chunks(par, data, |s, (vel, (h, (temp, flags))): Chunk| {
        for k in 0..vel.len() {
            let i = s + k;
            let m = table.get(mats[i]);
            if flags[k] & flag::DEAD != 0 || m.phase == Phase::Interactor {
                continue;
            }
            let mut heated = false;
            for b in blasts {
                if b.only.is_some_and(|only| only != mats[i]) {
                    continue;
                }
                let off = pos[i] - b.centre;
                let d = off.length();
                if d >= b.radius {
                    continue;
                }
                // A blast wakes what it reaches (sleep.rs).
                flags[k] = sleep::woken(flags[k]);
                let falloff = 1.0 - d / b.radius;
                if !m.rigid {
                    let dir = if d > 1e-6 { off / d } else { tie_break(handle[i], u32::MAX) };
                    vel[k] += dir * (b.impulse * falloff * dt);
                }
                if b.heat > 0.0 {
                    h[k] += b.heat * falloff;
                    heated = true;
                }
            }
            if heated {
                temp[k] = m.temperature(h[k]);
            }
        }
    });
}

/// Deposits up to `joules` into the particles within `radius` of `centre`, nearest first (ties
/// by handle), each up to its next event; returns the energy absorbed.
pub fn heat_disc(p: &mut Particles, table: &MaterialTable, centre: Vec2, radius: f32, joules: f32) -> f32 {
    if !(joules > 0.0 && radius > 0.0 && centre.is_finite()) {
        return 0.0;
    }
    let mut near: Vec<(u32, u32, usize)> = p
        .pos
        .iter()
        .enumerate()
        .filter(|&(i, x)| x.distance(centre) <= radius && heatable(p, table, i))
        .map(|(i, x)| (x.distance_squared(centre).to_bits(), p.handle[i], i))
        .collect();
    deposit(p, table, &mut near, joules)
}

/// [`heat_disc`] at `spots + 1` centres evenly spaced from `from` to `to` (`joules` each, in
/// order from `from`), the particles found in one pass: each joins the spot nearest it.
pub fn heat_spots(
    p: &mut Particles,
    table: &MaterialTable,
    (from, to): (Vec2, Vec2),
    spots: u32,
    radius: f32,
    joules: f32,
) -> f32 {
    if !(joules > 0.0 && radius > 0.0 && from.is_finite() && to.is_finite() && spots > 0) {
        return 0.0;
    }
    let gap = (to - from) / spots as f32;
    let along = gap.length_squared().max(f32::MIN_POSITIVE);
    let mut near: Vec<Vec<(u32, u32, usize)>> = vec![Vec::new(); spots as usize + 1];
    for (i, x) in p.pos.iter().enumerate() {
        let k = ((*x - from).dot(gap) / along).round().clamp(0.0, spots as f32);
        let centre = from + gap * k;
        if x.distance(centre) <= radius && heatable(p, table, i) {
            near[k as usize].push((x.distance_squared(centre).to_bits(), p.handle[i], i));
        }
    }
    near.iter_mut().map(|spot| deposit(p, table, spot, joules)).sum()
}

fn heatable(p: &Particles, table: &MaterialTable, i: usize) -> bool {
    p.flags[i] & flag::DEAD == 0 && table.get(p.material[i]).phase != Phase::Interactor
}

/// Deposits up to `joules` into `near` (squared distance bits, handle, slot), nearest first
/// (ties by handle), each up to its next event; returns the energy absorbed.
fn deposit(p: &mut Particles, table: &MaterialTable, near: &mut [(u32, u32, usize)], joules: f32) -> f32 {
    near.sort_unstable();
    let mut left = joules;
    for &(_, _, i) in near.iter() {
        if left <= 0.0 {
            break;
        }
        let m = table.get(p.material[i]);
        let need = m.enthalpy_to_next_event(p.enthalpy[i]) * m.mass;
        if need <= 0.0 {
            continue;
        }
        if need <= left {
            // Land exactly on the event so the phase switch is not lost to rounding.
            p.enthalpy[i] += need / m.mass;
            let reached = |h: f32| {
                m.phase_after(h).is_some() || m.explosive.is_some_and(|x| m.temperature(h) >= x.ignite_at)
            };
            for _ in 0..4 {
                if reached(p.enthalpy[i]) || (m.melt.is_none() && m.explosive.is_none()) {
                    break;
                }
                p.enthalpy[i] = p.enthalpy[i].next_up();
            }
            left -= need;
        } else {
            p.enthalpy[i] += left / m.mass;
            left = 0.0;
        }
        p.temperature[i] = m.temperature(p.enthalpy[i]);
    }
    joules - left
}
