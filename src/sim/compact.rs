//! Compact stage (seed: "Particle delete job": very few deletions per frame; take valid
//! particles off the end and overwrite deleted ones as they are found). Handles of moved
//! particles are repointed, handles of deleted ones go stale (their generation moves on).

use super::config::Parallelism;
use super::material::MaterialId;
use super::par::for_chunks;
use super::store::{Particles, flag};
use std::sync::atomic::{AtomicU64, Ordering};

/// Flags `DEAD` every particle with a position, displacement or temperature that is not
/// finite (the grid already kept it out of every pair, so nothing spread); returns how many.
/// A count of particles: the same in any chunking.
pub fn flag_nonfinite(p: &mut Particles, par: Parallelism) -> u64 {
    let (pos, vel, temp) = (&p.pos, &p.vel, &p.temperature);
    let found = AtomicU64::new(0);
    for_chunks(par, p.flags.as_mut_slice(), |s, flags: &mut [u8]| {
        let mut n = 0;
        for (k, f) in flags.iter_mut().enumerate() {
            let i = s + k;
            if *f & flag::DEAD == 0 && !(pos[i].is_finite() && vel[i].is_finite() && temp[i].is_finite()) {
                *f |= flag::DEAD;
                n += 1;
            }
        }
        found.fetch_add(n, Ordering::Relaxed);
    });
    found.into_inner()
}

/// Removes every particle flagged `DEAD`; returns how many.
pub fn compact(p: &mut Particles) -> usize {
    let dead = |p: &Particles, i: usize| p.flags[i] & flag::DEAD != 0;
    // Most ticks delete nothing: one branch-free pass over the flags (vector code) says so
    // faster than the loop below, which branches on every particle.
    if !p.flags.iter().fold(false, |any, &f| any | (f & flag::DEAD != 0)) {
        return 0;
    }
    let (mut i, mut end, before) = (0, p.len(), p.len());
    while i < end {
        if !dead(p, i) {
            i += 1;
            continue;
        }
        p.handles.free(p.handle[i]);
        loop {
            end -= 1;
            if end == i {
                break;
            }
            if dead(p, end) {
                p.handles.free(p.handle[end]);
            } else {
                p.move_slot(end, i);
                break;
            }
        }
        i += 1;
    }
    p.truncate(end);
    before - end
}

/// Particles per material.
pub fn recount(p: &Particles, counts: &mut [u32]) {
    counts.iter_mut().for_each(|c| *c = 0);
    for &MaterialId(m) in &p.material {
        counts[m as usize] += 1;
    }
}

#[cfg(test)]
mod tests {
    use crate::field::WallMap;
    use crate::sim::{MaterialTable, ParticleWorld, SimConfig};
    use glam::Vec2;

    #[test]
    fn compaction_keeps_handles_valid() {
        let table = MaterialTable::shipped().unwrap();
        let steam = table.id("steam").unwrap();
        let water = table.id("water").unwrap();
        let mut w = ParticleWorld::new(table, WallMap::new(200, 100).unwrap(), SimConfig::serial(), 64);
        let mut keep = Vec::new();
        let mut gone = Vec::new();
        for i in 0..40 {
            // Steam rises from the top row, water falls from the bottom one: they never touch.
            let (m, list) = if i % 3 == 0 { (steam, &mut gone) } else { (water, &mut keep) };
            let pos = Vec2::new(10.0 + (i % 20) as f32 * 8.0, if m == steam { 20.0 } else { 70.0 });
            let h = w.spawn(m, pos, Vec2::ZERO).unwrap();
            list.push((h, m));
        }
        // Steam dissipates after its 6 s lifetime; water stays.
        for _ in 0..(6.5 * 60.0) as usize {
            w.step();
        }
        assert!(gone.iter().all(|(h, _)| w.slot(*h).is_none()), "dissipated particles' handles are stale");
        assert_eq!(w.len(), keep.len());
        for (h, m) in &keep {
            let s = w.slot(*h).expect("live handle");
            assert_eq!(w.material_ids()[s], *m);
            assert_eq!(w.handle_at(s), Some(*h));
        }
    }
}
