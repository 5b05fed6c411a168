//! `ParticleWorld`: the particle store, the walls and their distance field, and each stage's own
//! scratch, behind the API the game and renderer use: spawning
//! (refused and counted beyond capacity), interactors, laser and blast hooks, wall changes and
//! read-only views. The step itself is in `step.rs`.

use super::blast::{self, Blast};
use super::config::SimConfig;
use super::contact::Contacts;
use super::events::{Explosion, Foam, TickEvents};
use super::grid::Grid;
use super::heat::Heat;
use super::interactor::{InteractorContacts, Interactors};
use super::material::{MaterialId, MaterialTable, Phase};
use super::react::{React, ReactOutput};
use super::sleep;
use super::stage::StageTimes;
use super::state::SimState;
use super::store::{Handle, NewParticle, Particles, flag};
use crate::field::{Rect, SignedField, Tiles, WallMap};
use crate::rng::SplitMix64;
use glam::Vec2;
use std::fmt;

#[derive(Clone, Debug, PartialEq, Eq)]
pub enum SpawnError {
    /// The world holds `capacity` particles already (the refusal is counted).
    Full {
        capacity: usize,
    },
    UnknownMaterial(u8),
    /// Position or velocity is NaN or infinite.
    NotFinite,
    /// The table has no material of phase `Interactor`.
    NoInteractorMaterial,
}

impl fmt::Display for SpawnError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SpawnError::Full { capacity } => {
                write!(f, "particle world is full ({capacity} particles)")
            }
            SpawnError::UnknownMaterial(m) => write!(f, "material id {m} is not in the table"),
            SpawnError::NotFinite => write!(f, "spawn position or velocity is not finite"),
            SpawnError::NoInteractorMaterial => {
                write!(f, "material table has no interactor material")
            }
        }
    }
}

impl std::error::Error for SpawnError {}

pub struct ParticleWorld {
    /// Everything the state hash covers: a snapshot is a copy of it (state.rs).
    pub(crate) state: SimState,
    pub(crate) table: MaterialTable,
    pub(crate) config: SimConfig,
    // Derived from `state.walls`, rebuilt when a restore changes them.
    pub(crate) field: SignedField,
    /// The field's coarse clearance (the integrate stage's first wall test).
    pub(crate) tiles: Tiles,
    // Each stage's scratch, rebuilt from the state every step.
    pub(crate) grid: Grid,
    pub(crate) contacts: Contacts,
    pub(crate) heat: Heat,
    pub(crate) react: React,
    pub(crate) react_out: ReactOutput,
    pub(crate) times: StageTimes,
    /// Time spent recomputing the field where walls changed, since the last step began.
    pub(crate) field_time: std::time::Duration,
    /// The invariant checks after each stage (validate.rs).
    pub(crate) validation: super::validate::Validation,
}

/// The fixed flow-uv of the n-th spawned particle: the first SplitMix64 output seeded with n
/// (seeded, reproducible).
fn spawn_uv(n: u64) -> Vec2 {
    let z = SplitMix64::new(n).next_u64();
    Vec2::new((z & 0xFFFF) as f32 / 65536.0, ((z >> 16) & 0xFFFF) as f32 / 65536.0)
}

impl ParticleWorld {
    pub fn new(
        materials: MaterialTable,
        walls: WallMap,
        config: SimConfig,
        capacity: usize,
    ) -> ParticleWorld {
        let field = SignedField::exact(&walls);
        let tiles = Tiles::new(&field);
        let dt_prev = config.tick_dt() / config.substeps.max(1) as f32;
        let n = materials.len();
        let state = SimState {
            particles: Particles::with_capacity(capacity),
            walls: std::sync::Arc::new(walls),
            interactors: Interactors::default(),
            events: TickEvents::default(),
            counts: vec![0; n],
            tick: 0,
            dt_prev,
            refused: 0,
            spawned: 0,
            removed_nonfinite: 0,
            thermal_dirty: false,
            sleepers: 0,
        };
        ParticleWorld {
            state,
            table: materials,
            config,
            field,
            tiles,
            grid: Grid::default(),
            contacts: Contacts::default(),
            heat: Heat::default(),
            react: React::default(),
            react_out: ReactOutput::default(),
            times: StageTimes::default(),
            field_time: std::time::Duration::ZERO,
            validation: Default::default(),
        }
    }

    /// The substep length the stored displacements are measured in: the last substep's (the
    /// integrator rescales them to the next one's, so a velocity given now must be in its units,
    /// whatever the substeps or tick length are set to next).
    pub(crate) fn displacement_dt(&self) -> f32 {
        self.state.dt_prev
    }

    fn push(
        &mut self,
        material: MaterialId,
        pos: Vec2,
        vel: Vec2,
        bias: f32,
        temperature: f32,
    ) -> Result<Handle, SpawnError> {
        let m = self.table.get(material);
        let enthalpy = m.enthalpy_at(temperature);
        let new = NewParticle {
            pos,
            vel,
            bias,
            material,
            enthalpy,
            temperature: m.temperature(enthalpy),
            life: m.lifetime.unwrap_or(f32::INFINITY),
            uv: spawn_uv(self.state.spawned),
        };
        let Some(h) = self.state.particles.push(new) else {
            self.state.refused += 1;
            return Err(SpawnError::Full { capacity: self.state.particles.capacity() });
        };
        self.state.spawned += 1;
        self.state.counts[material.index()] += 1;
        Ok(h)
    }

    /// Spawns a particle at its material's temperature.
    pub fn spawn(&mut self, material: MaterialId, pos: Vec2, vel: Vec2) -> Result<Handle, SpawnError> {
        let t = self
            .table
            .materials
            .get(material.index())
            .ok_or(SpawnError::UnknownMaterial(material.0))?
            .temperature;
        self.spawn_hot(material, pos, vel, t)
    }

    /// Spawns a particle at `temperature` (clamped into its material's own range).
    pub fn spawn_hot(
        &mut self,
        material: MaterialId,
        pos: Vec2,
        vel: Vec2,
        temperature: f32,
    ) -> Result<Handle, SpawnError> {
        let m = self.table.materials.get(material.index()).ok_or(SpawnError::UnknownMaterial(material.0))?;
        if !(pos.is_finite() && vel.is_finite() && temperature.is_finite()) {
            return Err(SpawnError::NotFinite);
        }
        let dt = self.displacement_dt();
        // Consistent Verlet start (NUMERICS): x_prev = x0 - v0 dt + a dt² / 2, stored as the
        // displacement x0 - x_prev.
        let disp = if m.rigid {
            Vec2::ZERO
        } else {
            vel * dt - self.config.gravity * m.gravity_scale * (0.5 * dt * dt)
        };
        self.push(material, pos, disp, 0.0, temperature)
    }

    pub fn spawn_interactor(&mut self, pos: Vec2, radius: f32) -> Result<Handle, SpawnError> {
        let material = self.table.interactor().ok_or(SpawnError::NoInteractorMaterial)?;
        if !(pos.is_finite() && radius.is_finite() && radius > 0.0) {
            return Err(SpawnError::NotFinite);
        }
        let m = self.table.get(material);
        let (bias, t) = (radius - m.radius, m.temperature);
        let h = self.push(material, pos, Vec2::ZERO, bias, t)?;
        self.state.interactors.add(h);
        Ok(h)
    }

    /// A ring of `count` interactors of `radius` on a circle of `ring` around `centre`, plus one
    /// at the centre, so particles cannot slip between them into the hull: their offsets from
    /// the centre and the handles of those that fit.
    pub fn spawn_ring(
        &mut self,
        centre: Vec2,
        ring: f32,
        count: usize,
        radius: f32,
    ) -> (Vec<Vec2>, Vec<Handle>) {
        let mut offsets = vec![Vec2::ZERO];
        offsets.extend((0..count).map(|i| {
            let a = i as f32 / count as f32 * std::f32::consts::TAU;
            Vec2::new(libm::cosf(a), libm::sinf(a)) * ring
        }));
        let handles =
            offsets.iter().filter_map(|o| self.spawn_interactor(centre + *o, radius).ok()).collect();
        (offsets, handles)
    }

    /// Moves an interactor; the next step sweeps it from where it was. False if `h` is stale.
    pub fn move_interactor(&mut self, h: Handle, pos: Vec2) -> bool {
        match self.state.particles.handles.slot(h) {
            Some(s) if pos.is_finite() => {
                self.state.particles.vel[s] += pos - self.state.particles.pos[s];
                self.state.particles.pos[s] = pos;
                true
            }
            _ => false,
        }
    }

    pub fn contacts(&self, h: Handle) -> InteractorContacts {
        self.state.interactors.contacts(h)
    }

    /// Removes a particle now; other handles stay valid. False if `h` is stale.
    pub fn despawn(&mut self, h: Handle) -> bool {
        let Some(s) = self.state.particles.handles.slot(h) else {
            return false;
        };
        self.state.interactors.remove(h);
        self.state.counts[self.state.particles.material[s].index()] -= 1;
        self.state.particles.remove_now(s);
        true
    }

    /// Removes up to `max` live particles of `material` within `radius` of `centre`, nearest
    /// first (ties by handle index); returns how many (a pod soaking up fluid).
    pub fn absorb(&mut self, material: MaterialId, centre: Vec2, radius: f32, max: u32) -> u32 {
        let p = &self.state.particles;
        let r2 = radius * radius;
        let mut near: Vec<(f32, u32)> = (0..p.len())
            .filter(|&s| p.material[s] == material && p.flags[s] & flag::DEAD == 0)
            .map(|s| (p.pos[s].distance_squared(centre), p.handle[s]))
            .filter(|(d2, _)| *d2 < r2)
            .collect();
        near.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let handles: Vec<Handle> =
            near.iter().take(max as usize).map(|(_, i)| p.handles.handle_of_index(*i)).collect();
        handles.into_iter().filter(|h| self.despawn(*h)).count() as u32
    }

    /// How many live particles other than interactors lie in each of `discs` (centre, radius;
    /// a vent's nozzle: emitter.rs). One pass over the particles, the discs sorted by x; a
    /// count, so the same in any order.
    pub fn crowding(&self, discs: &[(Vec2, f32)]) -> Vec<u32> {
        let p = &self.state.particles;
        let interactor = self.table.interactor();
        let reach = discs.iter().map(|d| d.1).fold(0.0, f32::max);
        let mut by_x: Vec<(f32, usize)> = discs.iter().enumerate().map(|(i, d)| (d.0.x, i)).collect();
        by_x.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let mut counts = vec![0; discs.len()];
        for s in (0..p.len()).filter(|&s| p.flags[s] & flag::DEAD == 0 && Some(p.material[s]) != interactor) {
            let x = p.pos[s].x;
            let first = by_x.partition_point(|c| c.0 < x - reach);
            for &(_, i) in by_x[first..].iter().take_while(|c| c.0 <= x + reach) {
                let (centre, r) = discs[i];
                counts[i] += (p.pos[s].distance_squared(centre) <= r * r) as u32;
            }
        }
        counts
    }

    /// Sets a particle's temperature (scenes, the editor). False if `h` is stale.
    pub fn set_temperature(&mut self, h: Handle, temperature: f32) -> bool {
        let Some(s) = self.state.particles.handles.slot(h) else {
            return false;
        };
        let m = self.table.get(self.state.particles.material[s]);
        self.state.particles.enthalpy[s] = m.enthalpy_at(temperature);
        self.state.particles.temperature[s] = m.temperature(self.state.particles.enthalpy[s]);
        self.state.thermal_dirty = true;
        true
    }

    /// A laser spot: deposits `joules` nearest the centre first; returns what was absorbed.
    pub fn heat_disc(&mut self, centre: Vec2, radius: f32, joules: f32) -> f32 {
        self.state.thermal_dirty = true;
        blast::heat_disc(&mut self.state.particles, &self.table, centre, radius, joules)
    }

    /// A beam's spots: `heat_disc` at `spots + 1` centres evenly spaced from `from` to `to`, in
    /// one pass over the particles; returns what was absorbed.
    pub fn heat_spots(&mut self, from: Vec2, to: Vec2, spots: u32, radius: f32, joules: f32) -> f32 {
        self.state.thermal_dirty = true;
        blast::heat_spots(&mut self.state.particles, &self.table, (from, to), spots, radius, joules)
    }

    /// Pushes free particles within `radius` away from `centre` (velocity change `impulse` px/s
    /// at the centre, falling linearly).
    pub fn blast(&mut self, centre: Vec2, radius: f32, impulse: f32) {
        self.push_within(&[Blast { centre, radius, impulse, heat: 0.0, only: None }]);
    }

    /// [`blast`](Self::blast) for the particles of `material` only, from each of `pushes`
    /// (centre, radius, impulse) in order, in one pass; a negative impulse pulls them toward its
    /// centre (magnets, applied each tick).
    pub fn push_material(&mut self, material: MaterialId, pushes: &[(Vec2, f32, f32)]) {
        let blasts: Vec<Blast> = pushes
            .iter()
            .map(|&(centre, radius, impulse)| Blast {
                centre,
                radius,
                impulse,
                heat: 0.0,
                only: Some(material),
            })
            .collect();
        self.push_within(&blasts);
    }

    fn push_within(&mut self, blasts: &[Blast]) {
        let fine = |b: &Blast| b.centre.is_finite() && b.radius > 0.0 && b.impulse.is_finite();
        let blasts: Vec<Blast> = blasts.iter().copied().filter(fine).collect();
        if blasts.is_empty() {
            return;
        }
        let dt = self.displacement_dt();
        blast::apply_blasts(&mut self.state.particles, &self.table, &blasts, dt, self.config.parallelism);
    }

    /// Clears the wall pixels in `rect` and, with `into`, fills them with particles of that
    /// material (a laser melting rock into magma); returns how many were spawned.
    pub fn melt_walls(&mut self, rect: Rect, into: Option<MaterialId>) -> usize {
        self.melt_walls_where(rect, into, |_, _| true).spawned
    }

    /// [`ParticleWorld::melt_walls`] for only the pixels of `rect` that `meltable` accepts
    /// (the soft rock within a blast, a gate's polygon). Nothing changes, and no field is
    /// recomputed, when no wall pixel there is meltable.
    pub fn melt_walls_where(
        &mut self,
        rect: Rect,
        into: Option<MaterialId>,
        meltable: impl Fn(u32, u32) -> bool,
    ) -> Melted {
        let r = into.map_or(2.0, |m| self.table.get(m).radius);
        let step = (2.0 * r).max(1.0) as u32;
        let mut melted = Melted::default();
        let (x1, y1) = (rect.x1.min(self.state.walls.width()), rect.y1.min(self.state.walls.height()));
        for by in (rect.y0..y1).step_by(step as usize) {
            for bx in (rect.x0..x1).step_by(step as usize) {
                let block = Rect { x0: bx, y0: by, x1: (bx + step).min(x1), y1: (by + step).min(y1) };
                let cleared = self.clear_block(block, &meltable);
                let had_wall = cleared > 0;
                melted.pixels += cleared;
                let centre =
                    Vec2::new((block.x0 + block.x1) as f32 * 0.5, (block.y0 + block.y1) as f32 * 0.5);
                if let Some(m) = into.filter(|_| had_wall)
                    && self.spawn(m, centre, Vec2::ZERO).is_ok()
                {
                    melted.spawned += 1;
                }
            }
        }
        if melted.pixels == 0 {
            return melted;
        }
        let start = std::time::Instant::now();
        self.field.update_window(&self.state.walls, rect);
        let (w, h) = (self.state.walls.width(), self.state.walls.height());
        self.tiles.update(&self.field, rect.grow_clipped(self.field.max_dist(), w, h));
        self.field_time += start.elapsed();
        self.wake_all();
        melted
    }

    /// Clears the meltable wall pixels of `block`; returns how many there were.
    fn clear_block(&mut self, block: Rect, meltable: &impl Fn(u32, u32) -> bool) -> usize {
        let pixels = |walls: &WallMap| {
            (block.y0..block.y1)
                .flat_map(move |y| (block.x0..block.x1).map(move |x| (x, y)))
                .filter(|&(x, y)| walls.is_wall(x, y) && meltable(x, y))
                .collect::<Vec<_>>()
        };
        let melt = pixels(&self.state.walls);
        if melt.is_empty() {
            return 0;
        }
        let walls = std::sync::Arc::make_mut(&mut self.state.walls);
        for &(x, y) in &melt {
            walls.set(x, y, false);
        }
        melt.len()
    }

    pub fn set_walls(&mut self, walls: WallMap) {
        self.field = SignedField::exact(&walls);
        self.tiles = Tiles::new(&self.field);
        self.state.walls = std::sync::Arc::new(walls);
        self.wake_all();
    }

    /// Collides against `field`, a field of the same walls computed another way (the field
    /// benchmark measures what each method's errors do to the particles).
    pub fn replace_field(&mut self, field: SignedField) {
        self.tiles = Tiles::new(&field);
        self.field = field;
        self.wake_all();
    }

    /// Wakes every sleeping particle (walls changed under them).
    fn wake_all(&mut self) {
        sleep::wake_all(&mut self.state.particles);
        self.state.sleepers = 0;
    }

    /// Particles asleep after the last tick (settled, and left out of most of the step).
    /// The size of the last substep's grid cells, px (the editor's grid view).
    pub fn grid_cell(&self) -> f32 {
        self.grid.cell
    }

    pub fn sleepers(&self) -> usize {
        self.state.sleepers
    }

    /// Per slot, whether the particle sleeps (debug views, tests).
    pub fn asleep(&self) -> Vec<bool> {
        let after = self.config.sleep_after;
        self.state.particles.flags.iter().map(|&f| sleep::asleep(f, after)).collect()
    }

    pub fn walls(&self) -> &WallMap {
        &self.state.walls
    }
    pub fn field(&self) -> &SignedField {
        &self.field
    }
    pub fn table(&self) -> &MaterialTable {
        &self.table
    }
    pub fn config(&self) -> &SimConfig {
        &self.config
    }
    /// Changes the settings between ticks (substeps, parallelism, knobs).
    pub fn config_mut(&mut self) -> &mut SimConfig {
        &mut self.config
    }
    pub fn tick(&self) -> u64 {
        self.state.tick
    }
    pub fn len(&self) -> usize {
        self.state.particles.len()
    }
    pub fn is_empty(&self) -> bool {
        self.state.particles.is_empty()
    }
    pub fn capacity(&self) -> usize {
        self.state.particles.capacity()
    }
    /// Particles removed so far because a value of theirs stopped being finite.
    pub fn removed_nonfinite(&self) -> u64 {
        self.state.removed_nonfinite
    }

    /// Spawns refused because the world was full.
    pub fn refused_spawns(&self) -> u64 {
        self.state.refused
    }
    pub fn count_by_material(&self) -> &[u32] {
        &self.state.counts
    }
    pub fn stage_times(&self) -> &StageTimes {
        &self.times
    }

    /// Time spent since the last step began recomputing the field where walls changed (soft
    /// rock broken, a gate opened, rock melted): the tick's field updates, measured apart from
    /// the step.
    pub fn field_update_time(&self) -> std::time::Duration {
        self.field_time
    }

    // Read-only views for rendering and audio (slot order; stable within a tick).
    pub fn positions(&self) -> &[Vec2] {
        &self.state.particles.pos
    }
    /// Positions one tick earlier, extrapolated from the last substep's displacement (for
    /// interpolating between ticks).
    pub fn previous_positions(&self) -> Vec<Vec2> {
        let ticks = self.config.substeps.max(1) as f32;
        self.state.particles.pos.iter().zip(&self.state.particles.vel).map(|(p, v)| *p - *v * ticks).collect()
    }
    /// Displacement over the last substep (px); interactors: this tick's move.
    pub fn displacements(&self) -> &[Vec2] {
        &self.state.particles.vel
    }
    pub fn material_ids(&self) -> &[MaterialId] {
        &self.state.particles.material
    }
    /// Phase of each material id (index with `material_ids()`).
    pub fn phases(&self) -> Vec<Phase> {
        self.table.iter().map(|(_, m)| m.phase).collect()
    }
    pub fn temperatures(&self) -> &[f32] {
        &self.state.particles.temperature
    }
    pub fn enthalpies(&self) -> &[f32] {
        &self.state.particles.enthalpy
    }
    pub fn biases(&self) -> &[f32] {
        &self.state.particles.bias
    }
    pub fn uvs(&self) -> &[Vec2] {
        &self.state.particles.uv
    }
    pub fn events(&self) -> &TickEvents {
        &self.state.events
    }
    pub fn foam_events(&self) -> &[Foam] {
        &self.state.events.foam
    }
    pub fn reaction_counts(&self) -> &[u32] {
        &self.state.events.reactions
    }
    pub fn explosions(&self) -> &[Explosion] {
        &self.state.events.explosions
    }
    pub fn slot(&self, h: Handle) -> Option<usize> {
        self.state.particles.handles.slot(h)
    }
    pub fn position(&self, h: Handle) -> Option<Vec2> {
        self.slot(h).map(|s| self.state.particles.pos[s])
    }
    pub fn material_of(&self, h: Handle) -> Option<MaterialId> {
        self.slot(h).map(|s| self.state.particles.material[s])
    }
    /// The handle of the particle now in `slot`.
    pub fn handle_at(&self, slot: usize) -> Option<Handle> {
        self.state.particles.handle.get(slot).map(|&i| self.state.particles.handles.handle_of_index(i))
    }
}

/// What [`ParticleWorld::melt_walls_where`] did: wall pixels cleared, particles spawned.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Melted {
    pub pixels: usize,
    pub spawned: usize,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn world_with_block() -> ParticleWorld {
        let mut walls = WallMap::new(96, 64).expect("a small map");
        walls.fill_rect(Rect::new(30, 20, 60, 44), true);
        ParticleWorld::new(
            MaterialTable::shipped().expect("the shipped table"),
            walls,
            SimConfig::serial(),
            256,
        )
    }

    #[test]
    fn a_masked_melt_clears_only_the_accepted_pixels_and_keeps_the_field_exact() {
        let mut w = world_with_block();
        let checker = |x: u32, y: u32| (x + y).is_multiple_of(2) && x < 45;
        let rock = w.table().id("rock");
        let melted = w.melt_walls_where(Rect::new(0, 0, 96, 64), rock, checker);
        assert_eq!(melted.pixels, 15 * 24 / 2, "half of the block's left half");
        assert!(melted.spawned > 0 && melted.spawned <= melted.pixels);
        for (x, y) in (20..44).flat_map(|y| (30..60).map(move |x| (x, y))) {
            assert_eq!(w.walls().is_wall(x, y), !checker(x, y), "pixel ({x}, {y})");
        }
        assert!(*w.field() == SignedField::exact(w.walls()), "the windowed update matches a full recompute");
        assert!(w.field_update_time() > std::time::Duration::ZERO, "the recompute was timed");
        w.step();
        assert_eq!(w.field_update_time(), std::time::Duration::ZERO, "a step starts the count again");
    }

    #[test]
    fn a_melt_with_nothing_to_melt_changes_nothing() {
        let mut w = world_with_block();
        let before = w.state_hash();
        let melted = w.melt_walls_where(Rect::new(0, 0, 96, 64), None, |x, _| x < 30);
        assert_eq!(melted, Melted::default());
        assert_eq!(w.state_hash(), before);
        assert_eq!(w.field_update_time(), std::time::Duration::ZERO, "no recompute, nothing timed");
    }
}
