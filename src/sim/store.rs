//! The particle store: structure-of-arrays, hot data (position, previous position, radius bias)
//! apart from warm (material, enthalpy, temperature, lifetime, impact) and cold (flow uv, flags,
//! handle), after the seed's "Heavy use of SoA" slide. Stable handles (generation + slot table,
//! with an intrusive free list) let entities refer to particles across reorders and deletions.
//! Capacity is fixed at creation: spawning beyond it is refused, never a reallocation.

use super::config::Parallelism;
use super::material::MaterialId;
use super::par::for_chunks;
use glam::Vec2;
use serde::{Deserialize, Serialize};
use std::mem::size_of;

/// Flag bits (`Particles::flags`).
pub mod flag {
    /// Deleted this tick; removed by the compact stage.
    pub const DEAD: u8 = 1;
    /// An explosive that went off this tick.
    pub const DETONATED: u8 = 2;
    /// The upper six bits count the ticks a particle has been still (sleep.rs), up to 63.
    const REST_SHIFT: u32 = 2;
    pub const REST_MAX: u8 = u8::MAX >> REST_SHIFT;

    /// Ticks still, from a particle's flags.
    pub fn rest(flags: u8) -> u8 {
        flags >> REST_SHIFT
    }

    /// `flags` with the still counter set to `ticks` (at most `REST_MAX`).
    pub fn with_rest(flags: u8, ticks: u8) -> u8 {
        (flags & (u8::MAX >> (8 - REST_SHIFT))) | (ticks.min(REST_MAX) << REST_SHIFT)
    }
}

/// A stable reference to a particle: valid until it is despawned or deleted.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Handle {
    index: u32,
    generation: u32,
}

impl Handle {
    pub fn index(self) -> u32 {
        self.index
    }
}

/// Set in a free entry's `slot`: the rest of the bits link to the next free entry.
const FREE: u32 = 1 << 31;
const END: u32 = FREE - 1;

#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
struct Entry {
    slot: u32,
    generation: u32,
}

/// Slot table: handle index -> current slot.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Handles {
    entries: Vec<Entry>,
    free_head: u32,
}

impl Handles {
    fn with_capacity(capacity: usize) -> Handles {
        Handles { entries: Vec::with_capacity(capacity), free_head: END }
    }

    fn alloc(&mut self, slot: u32) -> Handle {
        if self.free_head != END {
            let index = self.free_head;
            let e = &mut self.entries[index as usize];
            self.free_head = e.slot & !FREE;
            e.slot = slot;
            return Handle { index, generation: e.generation };
        }
        self.entries.push(Entry { slot, generation: 0 });
        Handle { index: self.entries.len() as u32 - 1, generation: 0 }
    }

    pub(crate) fn free(&mut self, index: u32) {
        let e = &mut self.entries[index as usize];
        e.generation = e.generation.wrapping_add(1);
        e.slot = FREE | self.free_head;
        self.free_head = index;
    }

    /// The slot of a live handle.
    pub fn slot(&self, h: Handle) -> Option<usize> {
        let e = self.entries.get(h.index as usize)?;
        (e.generation == h.generation && e.slot & FREE == 0).then_some(e.slot as usize)
    }

    /// The slot of a live handle index (read-back checks), `None` if free or out of range.
    pub(crate) fn index_slot(&self, index: u32) -> Option<usize> {
        let e = self.entries.get(index as usize)?;
        (e.slot & FREE == 0).then_some(e.slot as usize)
    }

    pub(crate) fn slot_of_index(&self, index: u32) -> usize {
        self.entries[index as usize].slot as usize
    }

    pub(crate) fn set_slot(&mut self, index: u32, slot: usize) {
        self.entries[index as usize].slot = slot as u32;
    }

    /// Repoints every live handle after the particles moved from slot i to slot `to[i]` (a
    /// gather over the entries, in parallel chunks).
    pub(crate) fn remap(&mut self, to: &[u32], par: Parallelism) {
        for_chunks(par, self.entries.as_mut_slice(), |_, entries: &mut [Entry]| {
            for e in entries.iter_mut().filter(|e| e.slot & FREE == 0) {
                e.slot = to[e.slot as usize];
            }
        });
    }

    /// Feeds the slot table (every entry's slot and generation, then the free list's head) to
    /// `put` (the state hash).
    pub(crate) fn hash_into(&self, put: &mut impl FnMut(u32)) {
        self.entries.iter().for_each(|e| {
            put(e.slot);
            put(e.generation);
        });
        put(self.free_head);
    }

    pub(crate) fn handle_of_index(&self, index: u32) -> Handle {
        Handle { index, generation: self.entries[index as usize].generation }
    }
}

/// Everything a particle is, one array per field.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Particles {
    // hot
    pub(crate) pos: Vec<Vec2>,
    /// Displacement over the last substep, `x - x_prev` (see integrate.rs for why this and
    /// not `x_prev`); for interactors, this tick's move.
    pub(crate) vel: Vec<Vec2>,
    pub(crate) bias: Vec<f32>,
    // warm
    pub(crate) material: Vec<MaterialId>,
    pub(crate) enthalpy: Vec<f32>,
    pub(crate) temperature: Vec<f32>,
    pub(crate) life: Vec<f32>,
    /// Largest velocity change of one substep this tick (px/s): foam events, explosive impact.
    pub(crate) impact: Vec<f32>,
    // cold
    pub(crate) uv: Vec<Vec2>,
    pub(crate) flags: Vec<u8>,
    pub(crate) handle: Vec<u32>,
    pub(crate) handles: Handles,
    capacity: usize,
}

/// Persistent bytes per particle: every array above plus its slot-table entry (NUMERICS /
/// issue target: at most 64). Scratch buffers of the stages are not state and not counted.
pub const BYTES_PER_PARTICLE: usize = 3 * size_of::<Vec2>() // pos, vel, uv
    + 4 * size_of::<f32>() // bias, enthalpy, temperature, life
    + size_of::<f32>() // impact
    + size_of::<MaterialId>()
    + size_of::<u8>() // flags (and the still counter)
    + size_of::<u32>() // handle index
    + size_of::<Entry>();

// The budget, checked at compile time as well as by the test below.
const _: () = assert!(BYTES_PER_PARTICLE <= 64);

/// The values of one new particle.
pub(crate) struct NewParticle {
    pub pos: Vec2,
    pub vel: Vec2,
    pub bias: f32,
    pub material: MaterialId,
    pub enthalpy: f32,
    pub temperature: f32,
    pub life: f32,
    pub uv: Vec2,
}

impl Particles {
    pub fn with_capacity(capacity: usize) -> Particles {
        Particles {
            pos: Vec::with_capacity(capacity),
            vel: Vec::with_capacity(capacity),
            bias: Vec::with_capacity(capacity),
            material: Vec::with_capacity(capacity),
            enthalpy: Vec::with_capacity(capacity),
            temperature: Vec::with_capacity(capacity),
            life: Vec::with_capacity(capacity),
            impact: Vec::with_capacity(capacity),
            uv: Vec::with_capacity(capacity),
            flags: Vec::with_capacity(capacity),
            handle: Vec::with_capacity(capacity),
            handles: Handles::with_capacity(capacity),
            capacity,
        }
    }

    pub fn len(&self) -> usize {
        self.pos.len()
    }

    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }

    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// Appends a particle; `None` when full (the vectors never grow past `capacity`).
    pub(crate) fn push(&mut self, p: NewParticle) -> Option<Handle> {
        if self.len() >= self.capacity {
            return None;
        }
        let h = self.handles.alloc(self.len() as u32);
        self.pos.push(p.pos);
        self.vel.push(p.vel);
        self.bias.push(p.bias);
        self.material.push(p.material);
        self.enthalpy.push(p.enthalpy);
        self.temperature.push(p.temperature);
        self.life.push(p.life);
        self.impact.push(0.0);
        self.uv.push(p.uv);
        self.flags.push(0);
        self.handle.push(h.index);
        Some(h)
    }

    /// Moves particle `from` into slot `to` (overwriting it) and repoints its handle.
    pub(crate) fn move_slot(&mut self, from: usize, to: usize) {
        self.pos[to] = self.pos[from];
        self.vel[to] = self.vel[from];
        self.bias[to] = self.bias[from];
        self.material[to] = self.material[from];
        self.enthalpy[to] = self.enthalpy[from];
        self.temperature[to] = self.temperature[from];
        self.life[to] = self.life[from];
        self.impact[to] = self.impact[from];
        self.uv[to] = self.uv[from];
        self.flags[to] = self.flags[from];
        self.handle[to] = self.handle[from];
        self.handles.set_slot(self.handle[to], to);
    }

    pub(crate) fn truncate(&mut self, n: usize) {
        self.pos.truncate(n);
        self.vel.truncate(n);
        self.bias.truncate(n);
        self.material.truncate(n);
        self.enthalpy.truncate(n);
        self.temperature.truncate(n);
        self.life.truncate(n);
        self.impact.truncate(n);
        self.uv.truncate(n);
        self.flags.truncate(n);
        self.handle.truncate(n);
    }

    /// Grows every array's allocation back to `capacity` (a clone or a read-back holds only
    /// its length), so spawning never reallocates.
    pub(crate) fn reserve_to_capacity(&mut self) {
        let more = self.capacity.saturating_sub(self.len());
        self.pos.reserve_exact(more);
        self.vel.reserve_exact(more);
        self.bias.reserve_exact(more);
        self.material.reserve_exact(more);
        self.enthalpy.reserve_exact(more);
        self.temperature.reserve_exact(more);
        self.life.reserve_exact(more);
        self.impact.reserve_exact(more);
        self.uv.reserve_exact(more);
        self.flags.reserve_exact(more);
        self.handle.reserve_exact(more);
    }

    /// Checks a read-back store: every array as long as `pos`, within capacity, every live
    /// handle pointing at the slot that names it, and the free list ending.
    pub(crate) fn check(&self) -> Result<(), String> {
        let n = self.len();
        let lens = [
            ("vel", self.vel.len()),
            ("bias", self.bias.len()),
            ("material", self.material.len()),
            ("enthalpy", self.enthalpy.len()),
            ("temperature", self.temperature.len()),
            ("life", self.life.len()),
            ("impact", self.impact.len()),
            ("uv", self.uv.len()),
            ("flags", self.flags.len()),
            ("handle", self.handle.len()),
        ];
        if let Some((name, len)) = lens.iter().find(|(_, len)| *len != n) {
            return Err(format!("particles.{name} holds {len} entries, particles.pos {n}"));
        }
        if n > self.capacity {
            return Err(format!("{n} particles over a capacity of {}", self.capacity));
        }
        let entries = &self.handles.entries;
        for (slot, &index) in self.handle.iter().enumerate() {
            match entries.get(index as usize) {
                Some(e) if e.slot as usize == slot => {}
                _ => return Err(format!("the handle of slot {slot} does not point back at it")),
            }
        }
        let live = entries.iter().filter(|e| e.slot & FREE == 0).count();
        let mut free = self.handles.free_head;
        for _ in 0..=entries.len() {
            if free == END {
                return if live == n {
                    Ok(())
                } else {
                    Err(format!("{live} live handles for {n} particles"))
                };
            }
            free = match entries.get(free as usize) {
                Some(e) if e.slot & FREE != 0 => e.slot & !FREE,
                _ => return Err("the handles' free list is broken".into()),
            };
        }
        Err("the handles' free list loops".into())
    }

    /// Removes slot `i` now (last particle into the hole) and frees its handle.
    pub(crate) fn remove_now(&mut self, i: usize) {
        self.handles.free(self.handle[i]);
        let last = self.len() - 1;
        if i != last {
            self.move_slot(last, i);
        }
        self.truncate(last);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn new_at(x: f32) -> NewParticle {
        NewParticle {
            pos: Vec2::new(x, 0.0),
            vel: Vec2::ZERO,
            bias: 0.0,
            material: MaterialId(0),
            enthalpy: 0.0,
            temperature: 0.0,
            life: 0.0,
            uv: Vec2::ZERO,
        }
    }

    /// Bytes per particle of every per-particle array, from the struct itself: it is taken
    /// apart whole, so a new field does not compile until it is counted here.
    fn bytes_per_particle_of(p: &Particles) -> usize {
        fn per<T>(_: &Vec<T>) -> usize {
            size_of::<T>()
        }
        let Particles {
            pos,
            vel,
            bias,
            material,
            enthalpy,
            temperature,
            life,
            impact,
            uv,
            flags,
            handle,
            handles: Handles { entries, free_head: _ },
            capacity: _,
        } = p;
        per(pos)
            + per(vel)
            + per(bias)
            + per(material)
            + per(enthalpy)
            + per(temperature)
            + per(life)
            + per(impact)
            + per(uv)
            + per(flags)
            + per(handle)
            + per(entries)
    }

    #[test]
    fn persistent_state_fits_64_bytes_per_particle() {
        // (The 64-byte budget is asserted at compile time beside the constant.)
        assert_eq!(BYTES_PER_PARTICLE, bytes_per_particle_of(&Particles::with_capacity(1)));
    }

    #[test]
    fn removal_keeps_other_handles_valid_and_stales_the_removed() {
        let mut p = Particles::with_capacity(4);
        let hs: Vec<Handle> = (0..4).map(|i| p.push(new_at(i as f32)).unwrap()).collect();
        assert!(p.push(new_at(9.0)).is_none(), "capacity is a hard limit");
        p.remove_now(p.handles.slot(hs[1]).unwrap());
        assert_eq!(p.handles.slot(hs[1]), None);
        for &h in [hs[0], hs[2], hs[3]].iter() {
            let s = p.handles.slot(h).unwrap();
            assert_eq!(p.pos[s].x, hs.iter().position(|x| *x == h).unwrap() as f32);
        }
        let again = p.push(new_at(7.0)).unwrap();
        assert_eq!(again.index(), hs[1].index(), "freed entries are reused");
        assert_ne!(again, hs[1], "with a new generation");
    }
}
