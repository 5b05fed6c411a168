//! Sleeping of settled particles (the particle-world issue: "settled regions may sleep, as long
//! as the result stays deterministic"; DESIGN.md: model only what a scene needs).
//!
//! A free particle that has moved slower than `still_speed` for `sleep_after` ticks in a row
//! falls asleep: it stops (zero velocity), and the integrate stage leaves it where it is. Pairs of
//! two sleepers are not computed, and a sleeper whose 3x3 cells hold no awake particle skips the
//! contact stage altogether, so a settled pool costs its grid pass and little else. Sleepers
//! still touch, heat and change phase, and hold up what rests on them: to an awake particle a
//! sleeper is a fixed support, as a settled pile is.
//!
//! A sleeper wakes when a touching particle moves faster than `wake_speed` relative to it (a
//! splash, the ship), when its material changes, and when a blast or a wall change reaches it.
//! Woken by a touch, it stays put for the rest of that substep and moves from the next one on,
//! when all its pairs are computed again: it never moves with the forces of part of its
//! neighbours only. Only materials that nothing in the scene can change by touch sleep: no
//! gases, explosives, interactors, rigid or short-lived materials, and no material with a
//! reaction partner present (a reaction needs the contact that sleeping pairs skip).
//!
//! Every decision is a function of the particle state, so the result is deterministic at any
//! thread count. The still counter lives in the upper six bits of the particle's flags: no new
//! state per particle.

use super::config::Parallelism;
use super::material::{MAX_MATERIALS, MaterialTable, Phase};
use super::par::for_chunks;
use super::store::{Particles, flag};
use glam::Vec2;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Whether `flags` say asleep, with sleeping after `after` still ticks (0: never).
#[inline]
pub fn asleep(flags: u8, after: u8) -> bool {
    after > 0 && flag::rest(flags) >= after.min(flag::REST_MAX)
}

/// The flags of a woken particle.
#[inline]
pub fn woken(flags: u8) -> u8 {
    flag::with_rest(flags, 0)
}

/// Which materials may sleep in a scene whose present materials are `present`.
pub fn may_sleep(table: &MaterialTable, present: &[bool; MAX_MATERIALS]) -> [bool; MAX_MATERIALS] {
    let mut reacts = [false; MAX_MATERIALS];
    for r in table.reactions() {
        if present[r.a.index()] && present[r.b.index()] {
            reacts[r.a.index()] = true;
            reacts[r.b.index()] = true;
        }
    }
    let mut out = [false; MAX_MATERIALS];
    for (id, m) in table.iter() {
        out[id.index()] = matches!(m.phase, Phase::Liquid | Phase::Solid)
            && !m.rigid
            && m.explosive.is_none()
            && m.lifetime.is_none()
            && !reacts[id.index()];
    }
    out
}

/// Per-tick constants of the still counter.
pub struct RestParams {
    pub sleep_after: u8,
    /// Squared displacement per substep (px²) below which a particle is still.
    pub still_step2: f32,
    pub par: Parallelism,
}

/// Counts each particle's still ticks (once per tick, after the substeps); a particle that
/// reaches `sleep_after` stops. Returns how many particles sleep.
pub fn count_rest(p: &mut Particles, may_sleep: &[bool; MAX_MATERIALS], rp: &RestParams) -> usize {
    if rp.sleep_after == 0 {
        return 0;
    }
    let after = rp.sleep_after.min(flag::REST_MAX);
    let mats = &p.material;
    let data = (p.flags.as_mut_slice(), p.vel.as_mut_slice());
    // Each chunk counts its sleepers as it goes (a sum of integers: the same in any order);
    // a serial count over every particle afterwards cost as much as the parallel pass.
    let sleepers = AtomicUsize::new(0);
    for_chunks(rp.par, data, |s, (flags, vel): (&mut [u8], &mut [Vec2])| {
        let mut asleep_here = 0;
        for (k, (f, v)) in flags.iter_mut().zip(vel.iter_mut()).enumerate() {
            let rest = flag::rest(*f);
            if !may_sleep[mats[s + k].index() % MAX_MATERIALS] || *f & flag::DEAD != 0 {
                *f = woken(*f);
            } else if rest >= after {
                // Asleep: stays so until something wakes it.
            } else if v.length_squared() < rp.still_step2 {
                *f = flag::with_rest(*f, rest + 1);
                if rest + 1 >= after {
                    *v = Vec2::ZERO;
                }
            } else {
                *f = woken(*f);
            }
            asleep_here += asleep(*f, after) as usize;
        }
        sleepers.fetch_add(asleep_here, Ordering::Relaxed);
    });
    sleepers.into_inner()
}

/// Wakes every particle (after a change the sleepers cannot see, such as new walls).
pub fn wake_all(p: &mut Particles) {
    p.flags.iter_mut().for_each(|f| *f = woken(*f));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_counter_keeps_the_other_flags() {
        let f = flag::DEAD | flag::DETONATED;
        let g = flag::with_rest(f, 40);
        assert_eq!(flag::rest(g), 40);
        assert_eq!(g & 3, f);
        assert_eq!(flag::rest(flag::with_rest(f, 200)), flag::REST_MAX);
        assert!(asleep(g, 30) && !asleep(g, 41) && !asleep(g, 0));
        assert_eq!(woken(g), f);
    }
}
