//! The particle world's persistent state, apart from each stage's scratch (DESIGN.md "State
//! apart from scratch", as Rapier keeps its pipeline apart from its sets): the particle arrays,
//! the walls, the interactor list, the last tick's events and the counters. It is what the state
//! hash covers, so a snapshot, a replay seek, a sync test's rollback and the editor's cancel are
//! a copy of it; the field and the stages' buffers are rebuilt from it.

use super::events::TickEvents;
use super::interactor::Interactors;
use super::material::{MaterialTable, Phase};
use super::store::Particles;
use super::world::ParticleWorld;
use crate::field::{SignedField, Tiles, WallMap};
use glam::Vec2;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::sync::Arc;

/// The most particles a restored state may hold (a file claiming more is refused before use).
pub const MAX_STATE_PARTICLES: usize = 1 << 22;

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SimState {
    pub(crate) particles: Particles,
    /// Shared between copies until one changes (a snapshot costs no copy of the map).
    #[serde(with = "packed_walls")]
    pub(crate) walls: Arc<WallMap>,
    pub(crate) interactors: Interactors,
    pub(crate) events: TickEvents,
    pub(crate) counts: Vec<u32>,
    pub(crate) tick: u64,
    pub(crate) dt_prev: f32,
    pub(crate) refused: u64,
    pub(crate) spawned: u64,
    /// Particles removed because a value of theirs stopped being finite (compact.rs).
    pub(crate) removed_nonfinite: u64,
    /// Enthalpy changed outside the heat stage (laser, blast): check phases next tick.
    pub(crate) thermal_dirty: bool,
    /// Particles asleep after the last tick (sleep.rs).
    pub(crate) sleepers: usize,
}

/// A state that cannot belong to this world (a damaged or foreign snapshot).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StateError(pub String);

impl fmt::Display for StateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "particle state: {}", self.0)
    }
}

impl std::error::Error for StateError {}

/// One part of the state that differs between two states.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct PartDiff {
    /// `particles.pos`, `walls`, `counters.tick`, …
    pub part: String,
    /// Slots (or pixels, or values) that differ.
    pub differing: usize,
    /// The first differing slot.
    pub first: usize,
}

impl fmt::Display for PartDiff {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {} differing (first at {})", self.part, self.differing, self.first)
    }
}

impl SimState {
    /// Checks that the state is whole and fits `table`: every array the same length, handles
    /// pointing back at their slots, materials in the table, counts matching.
    pub fn validate(&self, table: &MaterialTable) -> Result<(), StateError> {
        let p = &self.particles;
        if !(self.dt_prev.is_finite() && self.dt_prev > 0.0) {
            let why = format!("the last substep's length {} is not a positive number", self.dt_prev);
            return Err(StateError(why));
        }
        if p.len() > MAX_STATE_PARTICLES || p.capacity() > MAX_STATE_PARTICLES {
            return Err(StateError(format!(
                "{} particles is over the limit of {MAX_STATE_PARTICLES}",
                p.len()
            )));
        }
        p.check().map_err(StateError)?;
        let finite = |v: &Vec2| v.is_finite();
        if !p.pos.iter().all(finite) || !p.vel.iter().all(finite) || !p.uv.iter().all(finite) {
            return Err(StateError("a particle position, displacement or uv is not finite".into()));
        }
        let scalars = [&p.bias, &p.enthalpy, &p.temperature, &p.impact];
        if !scalars.iter().all(|xs| xs.iter().all(|x| x.is_finite())) || p.life.iter().any(|x| x.is_nan()) {
            return Err(StateError(
                "a particle's bias, enthalpy, temperature, impact or life is not finite".into(),
            ));
        }
        if let Some(m) = p.material.iter().find(|m| m.index() >= table.len()) {
            return Err(StateError(format!("material id {} is not in the table of {}", m.0, table.len())));
        }
        // Inside the map: a rigid particle outside it would stay there (nothing moves it).
        self.check_inside_map(table).map_err(StateError)?;
        let mut counts = vec![0u32; table.len()];
        p.material.iter().for_each(|m| counts[m.index()] += 1);
        if counts.len() != self.counts.len() {
            return Err(StateError("the material counts do not match the particles".into()));
        }
        if let Some(m) = counts.iter().zip(&self.counts).position(|(a, b)| a != b) {
            let name = &table.get(super::MaterialId(m as u8)).name;
            let (n, counted) = (counts[m], self.counts[m]);
            let why = format!(
                "the material counts do not match the particles: {n} {name} particles counted as {counted}"
            );
            return Err(StateError(why));
        }
        self.interactors.check(p, table).map_err(StateError)
    }

    /// Every live particle with finite values is inside the map, but interactors, which are
    /// where their entities put them (an entity's ring may reach past the edge).
    pub(crate) fn check_inside_map(&self, table: &MaterialTable) -> Result<(), String> {
        let p = &self.particles;
        let (w, h) = (self.walls.width() as f32, self.walls.height() as f32);
        let outside = |i: usize| {
            let q = p.pos[i];
            p.flags[i] & super::store::flag::DEAD == 0
                && q.is_finite()
                && table.get(p.material[i]).phase != Phase::Interactor
                && !((0.0..=w).contains(&q.x) && (0.0..=h).contains(&q.y))
        };
        match (0..p.len()).find(|&i| outside(i)) {
            Some(i) => Err(format!("particle {i} at {} is outside the {w} x {h} map", p.pos[i])),
            None => Ok(()),
        }
    }

    /// Every part that differs from `other`, in a fixed order (the divergence locator).
    pub fn diff(&self, other: &SimState) -> Vec<PartDiff> {
        let (a, b) = (&self.particles, &other.particles);
        let mut out = Vec::new();
        let bits = |v: &f32| v.to_bits();
        let vbits = |v: &Vec2| (v.x.to_bits(), v.y.to_bits());
        push_diff(&mut out, "particles.len", &[a.len()], &[b.len()], |x| *x);
        push_diff(&mut out, "particles.pos", &a.pos, &b.pos, vbits);
        push_diff(&mut out, "particles.vel", &a.vel, &b.vel, vbits);
        push_diff(&mut out, "particles.bias", &a.bias, &b.bias, bits);
        push_diff(&mut out, "particles.material", &a.material, &b.material, |m| m.0);
        push_diff(&mut out, "particles.enthalpy", &a.enthalpy, &b.enthalpy, bits);
        push_diff(&mut out, "particles.temperature", &a.temperature, &b.temperature, bits);
        push_diff(&mut out, "particles.life", &a.life, &b.life, bits);
        push_diff(&mut out, "particles.impact", &a.impact, &b.impact, bits);
        push_diff(&mut out, "particles.uv", &a.uv, &b.uv, vbits);
        push_diff(&mut out, "particles.flags", &a.flags, &b.flags, |f| *f);
        push_diff(&mut out, "particles.handle", &a.handle, &b.handle, |h| *h);
        if !Arc::ptr_eq(&self.walls, &other.walls) {
            push_diff(&mut out, "walls", self.walls.bits(), other.walls.bits(), |w| *w);
        }
        push_diff(&mut out, "counts", &self.counts, &other.counts, |c| *c);
        push_diff(&mut out, "events.reactions", &self.events.reactions, &other.events.reactions, |c| *c);
        let blast = |e: &super::events::Explosion| (e.pos.x.to_bits(), e.pos.y.to_bits(), e.radius.to_bits());
        push_diff(&mut out, "events.explosions", &self.events.explosions, &other.events.explosions, blast);
        let counters = |s: &SimState| {
            [
                s.tick,
                s.refused,
                s.spawned,
                s.removed_nonfinite,
                s.sleepers as u64,
                s.thermal_dirty as u64,
                s.dt_prev.to_bits() as u64,
            ]
        };
        push_diff(&mut out, "counters", &counters(self), &counters(other), |c| *c);
        out
    }

    /// The particles' positions, slot order (the editor moves particles; tests perturb them).
    pub fn positions_mut(&mut self) -> &mut [Vec2] {
        &mut self.particles.pos
    }

    pub fn tick(&self) -> u64 {
        self.tick
    }

    /// The counters, then one line per particle slot with every value exactly (`{:?}` floats
    /// round-trip), so two dumps diff line by line.
    pub fn dump(&self) -> String {
        use std::fmt::Write as _;
        let p = &self.particles;
        let mut s = format!(
            "sim tick {} particles {} refused {} spawned {} removed_nonfinite {} sleepers {} thermal_dirty {} dt_prev {:?}\n",
            self.tick,
            p.len(),
            self.refused,
            self.spawned,
            self.removed_nonfinite,
            self.sleepers,
            self.thermal_dirty,
            self.dt_prev
        );
        s += "slot handle material pos vel bias enthalpy temperature life impact uv flags\n";
        for i in 0..p.len() {
            let _ = writeln!(
                s,
                "{i} {} {} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {}",
                p.handle[i],
                p.material[i].0,
                p.pos[i].x,
                p.pos[i].y,
                p.vel[i].x,
                p.vel[i].y,
                p.bias[i],
                p.enthalpy[i],
                p.temperature[i],
                p.life[i],
                p.impact[i],
                p.uv[i].x,
                p.uv[i].y,
                p.flags[i]
            );
        }
        s
    }
}

/// Adds a `PartDiff` when `a` and `b` differ (by `key`) anywhere, or in length.
fn push_diff<T, K: PartialEq>(out: &mut Vec<PartDiff>, part: &str, a: &[T], b: &[T], key: impl Fn(&T) -> K) {
    let mut differing = a.len().abs_diff(b.len());
    let mut first = a.len().min(b.len());
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        if key(x) != key(y) {
            first = first.min(i);
            differing += 1;
        }
    }
    if differing > 0 {
        out.push(PartDiff { part: part.to_string(), differing, first });
    }
}

impl ParticleWorld {
    /// The persistent state (a snapshot is `state().clone()`).
    pub fn state(&self) -> &SimState {
        &self.state
    }

    /// Replaces the state with `state` (checked first); the field is rebuilt if the walls
    /// differ and every stage's scratch is rebuilt by the next step. Continuing from a
    /// restored state gives exactly the hashes of the run it was taken from.
    pub fn restore(&mut self, mut state: SimState) -> Result<(), StateError> {
        state.validate(&self.table)?;
        if state.particles.capacity() != self.state.particles.capacity() {
            let (got, want) = (state.particles.capacity(), self.state.particles.capacity());
            return Err(StateError(format!("a capacity of {got} particles, this world's is {want}")));
        }
        if (state.walls.width(), state.walls.height())
            != (self.state.walls.width(), self.state.walls.height())
        {
            return Err(StateError(format!(
                "walls are {}x{}, this world's {}x{}",
                state.walls.width(),
                state.walls.height(),
                self.state.walls.width(),
                self.state.walls.height()
            )));
        }
        if !Arc::ptr_eq(&state.walls, &self.state.walls) && state.walls != self.state.walls {
            let start = std::time::Instant::now();
            self.field = SignedField::exact(&state.walls);
            self.tiles = Tiles::new(&self.field);
            self.field_time += start.elapsed();
        }
        state.particles.reserve_to_capacity();
        self.state = state;
        Ok(())
    }
}

/// Walls as width, height and one bit per pixel (a level's map is about 1 Mpx).
mod packed_walls {
    use crate::field::WallMap;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};
    use std::sync::Arc;

    #[derive(Serialize, Deserialize)]
    struct Packed {
        width: u32,
        height: u32,
        bits: Vec<u8>,
    }

    pub fn serialize<S: Serializer>(walls: &Arc<WallMap>, s: S) -> Result<S::Ok, S::Error> {
        let mut bits = vec![0u8; walls.bits().len().div_ceil(8)];
        for (i, _) in walls.bits().iter().enumerate().filter(|(_, w)| **w) {
            bits[i / 8] |= 1 << (i % 8);
        }
        Packed { width: walls.width(), height: walls.height(), bits }.serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Arc<WallMap>, D::Error> {
        let p = Packed::deserialize(d)?;
        if p.width > crate::field::MAX_SIDE || p.height > crate::field::MAX_SIDE {
            let why = format!("walls of {}x{} are over the largest map", p.width, p.height);
            return Err(serde::de::Error::custom(why));
        }
        let n = p.width as usize * p.height as usize;
        if p.bits.len() != n.div_ceil(8) {
            return Err(serde::de::Error::custom(format!(
                "walls of {}x{} need {} bytes, found {}",
                p.width,
                p.height,
                n.div_ceil(8),
                p.bits.len()
            )));
        }
        let bits = (0..n).map(|i| p.bits[i / 8] & (1 << (i % 8)) != 0).collect();
        WallMap::from_bits(p.width, p.height, bits).map(Arc::new).map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::scenes;

    #[test]
    fn a_restored_state_continues_with_the_same_hashes() {
        let mut s = scenes::mixing(2_000);
        for _ in 0..30 {
            s.world.step();
        }
        let saved = s.world.state().clone();
        let later: Vec<u64> = (0..40)
            .map(|_| {
                s.world.step();
                s.world.state_hash()
            })
            .collect();
        s.world.restore(saved).expect("a state of this world restores");
        let again: Vec<u64> = (0..40)
            .map(|_| {
                s.world.step();
                s.world.state_hash()
            })
            .collect();
        assert_eq!(later, again);
    }

    #[test]
    fn a_state_round_trips_through_postcard_and_names_what_differs() {
        let mut s = scenes::mixing(1_000);
        for _ in 0..10 {
            s.world.step();
        }
        let bytes = postcard::to_stdvec(s.world.state()).expect("the state serialises");
        let back: SimState = postcard::from_bytes(&bytes).expect("and reads back");
        assert!(back.diff(s.world.state()).is_empty());
        let mut nudged = back.clone();
        nudged.positions_mut()[7].x = nudged.positions_mut()[7].x.next_up();
        let diff = nudged.diff(&back);
        assert_eq!(diff, vec![PartDiff { part: "particles.pos".into(), differing: 1, first: 7 }]);
    }

    #[test]
    fn a_damaged_state_is_refused_with_a_reason() {
        let mut s = scenes::mixing(500);
        s.world.step();
        let mut bad = s.world.state().clone();
        bad.particles.flags.pop();
        let e = s.world.restore(bad).unwrap_err();
        assert!(e.0.contains("flags"), "{e}");
        let mut bad = s.world.state().clone();
        bad.counts[0] += 1;
        assert!(s.world.restore(bad).unwrap_err().0.contains("counts"));
        let mut bad = s.world.state().clone();
        bad.positions_mut()[9].y = -2.0;
        assert!(s.world.restore(bad).unwrap_err().0.contains("particle 9 at ["), "outside the map");
    }
}
