//! The game's state, registered once: every component that is game state is a
//! `StateComponent`, and `StateRegistry` holds one column per component type. The state hash,
//! the non-finite check, snapshots, the divergence locator and `--stats-json` all read the
//! registry, so none of them can miss a new component.

use std::collections::BTreeMap;

use bevy_ecs::prelude::*;
use serde::Serialize;
use serde::de::DeserializeOwned;

use super::hash::StateHasher;
use super::particles::Particles;
use super::resources::StableId;
use super::scene::Scene;
use crate::sim::{ParticleWorld, SimState};

/// A component that is game state: hashed, snapshotted and checked for non-finite values.
pub trait StateComponent: Component + Clone + Serialize + DeserializeOwned {
    /// The column's name in snapshots, diffs and stats.
    const NAME: &'static str;
    /// Its floats, for the non-finite check (none by default).
    fn floats(&self) -> Vec<f32> {
        Vec::new()
    }
    /// Whether a component read back from a file fits this particle world (material ids in
    /// the table, and so on).
    fn check(&self, _sim: &ParticleWorld) -> Result<(), String> {
        Ok(())
    }
}

/// A column's rows: each entity's stable id and its component's bytes.
type Rows = Vec<(StableId, Vec<u8>)>;

/// One component type's type-erased access.
#[derive(Clone, Copy)]
struct Column {
    name: &'static str,
    save: fn(&mut World) -> Rows,
    load: fn(&mut World, Entity, &[u8]) -> Result<(), String>,
    json: fn(&[u8]) -> serde_json::Value,
    nonfinite: fn(&mut World) -> u64,
}

/// The registered component columns, in registration order.
#[derive(Resource, Clone, Default)]
pub struct StateRegistry {
    columns: Vec<Column>,
}

impl StateRegistry {
    /// Registers `T` (once per type; a second registration is a programmer error).
    pub fn register<T: StateComponent>(&mut self) {
        debug_assert!(self.columns.iter().all(|c| c.name != T::NAME), "{} registered twice", T::NAME);
        self.columns.push(Column {
            name: T::NAME,
            save: save_column::<T>,
            load: load_component::<T>,
            json: to_json::<T>,
            nonfinite: nonfinite_column::<T>,
        });
    }

    /// Every registered component of every entity, entities in stable-id order.
    pub fn save(&self, world: &mut World) -> Vec<ColumnSnapshot> {
        self.columns
            .iter()
            .map(|c| ColumnSnapshot { name: c.name.to_string(), rows: (c.save)(world) })
            .collect()
    }

    /// Non-finite floats in every registered component.
    pub fn nonfinite(&self, world: &mut World) -> u64 {
        self.columns.iter().map(|c| (c.nonfinite)(world)).sum()
    }

    /// Replaces every entity that has a `StableId` with those of `columns` (ids up to
    /// `last_id`, columns all registered: checked before anything is replaced).
    pub fn load(&self, world: &mut World, columns: &[ColumnSnapshot], last_id: u32) -> Result<(), String> {
        for col in columns {
            self.column(&col.name)?;
        }
        let mut ids: Vec<u32> = columns.iter().flat_map(|c| c.rows.iter().map(|(id, _)| id.0)).collect();
        ids.sort_unstable();
        ids.dedup();
        if let Some(id) = ids.iter().find(|&&id| id == 0 || id > last_id) {
            return Err(format!("entity {id} is outside the ids handed out (1..={last_id})"));
        }
        let old: Vec<Entity> = world.query_filtered::<Entity, With<StableId>>().iter(world).collect();
        for e in old {
            world.despawn(e);
        }
        let entities: BTreeMap<u32, Entity> =
            ids.iter().map(|&id| (id, world.spawn(StableId(id)).id())).collect();
        for col in columns {
            let c = self.column(&col.name)?;
            for (id, bytes) in &col.rows {
                (c.load)(world, entities[&id.0], bytes)
                    .map_err(|e| format!("{} of entity {}: {e}", c.name, id.0))?;
            }
        }
        Ok(())
    }

    /// The columns as JSON values per entity: `{id: {component: value}}` (stats, dumps).
    pub fn json(&self, columns: &[ColumnSnapshot]) -> BTreeMap<u32, BTreeMap<String, serde_json::Value>> {
        let mut out: BTreeMap<u32, BTreeMap<String, serde_json::Value>> = BTreeMap::new();
        for col in columns {
            let Ok(c) = self.column(&col.name) else { continue };
            for (id, bytes) in &col.rows {
                out.entry(id.0).or_default().insert(col.name.clone(), (c.json)(bytes));
            }
        }
        out
    }

    fn column(&self, name: &str) -> Result<&Column, String> {
        self.columns.iter().find(|c| c.name == name).ok_or_else(|| format!("unknown component {name:?}"))
    }
}

/// Hashes the particle world's hash, then every column (entities in stable-id order, each
/// component by its serialised bytes).
pub fn hash_world(h: &mut StateHasher, sim_hash: u64, columns: &[ColumnSnapshot]) {
    h.u64(sim_hash);
    for column in columns {
        h.bytes(column.name.as_bytes());
        for (id, bytes) in &column.rows {
            h.u64(id.0 as u64);
            h.bytes(bytes);
        }
    }
}

/// One component type's rows: (entity, postcard bytes), entities in stable-id order.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct ColumnSnapshot {
    pub name: String,
    pub rows: Vec<(StableId, Vec<u8>)>,
}

/// The whole game state at a tick boundary: what `Game::state_hash` covers.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct GameState {
    pub tick: u64,
    pub paused: bool,
    /// The last stable id handed out.
    pub last_id: u32,
    pub sim: SimState,
    pub columns: Vec<ColumnSnapshot>,
    /// The scene a lost ship restarts (format-2 levels, once the first tick has run).
    pub scene: Option<Box<Scene>>,
}

/// One differing part of two game states (the divergence locator's answer).
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct StateDiff {
    /// `particles.pos`, `entity 3 Body`, `tick`, …
    pub part: String,
    /// Slots (particles, pixels) or values that differ.
    pub differing: usize,
}

impl std::fmt::Display for StateDiff {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} ({} differing)", self.part, self.differing)
    }
}

impl GameState {
    /// What differs from `other`: the particle arrays with their slot counts, then each entity's
    /// components.
    pub fn diff(&self, other: &GameState) -> Vec<StateDiff> {
        let mut out: Vec<StateDiff> = Vec::new();
        if (self.tick, self.paused, self.last_id) != (other.tick, other.paused, other.last_id) {
            out.push(StateDiff { part: "game counters (tick, pause, ids)".into(), differing: 1 });
        }
        let scene_hash = |s: &GameState| s.scene.as_ref().map(|s| s.hash);
        if scene_hash(self) != scene_hash(other) {
            out.push(StateDiff { part: "saved scene".into(), differing: 1 });
        }
        out.extend(
            self.sim.diff(&other.sim).into_iter().map(|d| StateDiff { part: d.part, differing: d.differing }),
        );
        let rows = |s: &GameState| -> BTreeMap<(String, u32), Vec<u8>> {
            s.columns
                .iter()
                .flat_map(|c| c.rows.iter().map(|(id, b)| ((c.name.clone(), id.0), b.clone())))
                .collect()
        };
        let (a, b) = (rows(self), rows(other));
        let keys: std::collections::BTreeSet<_> = a.keys().chain(b.keys()).collect();
        for key in keys {
            if a.get(key) != b.get(key) {
                out.push(StateDiff { part: format!("entity {} {}", key.1, key.0), differing: 1 });
            }
        }
        out
    }
}

fn sorted<T: StateComponent>(world: &mut World) -> Vec<(StableId, T)> {
    let mut q = world.query::<(&StableId, &T)>();
    let mut rows: Vec<(StableId, T)> = q.iter(world).map(|(id, c)| (*id, c.clone())).collect();
    rows.sort_by_key(|(id, _)| *id);
    rows
}

fn save_column<T: StateComponent>(world: &mut World) -> Vec<(StableId, Vec<u8>)> {
    sorted::<T>(world)
        .into_iter()
        .map(|(id, c)| (id, postcard::to_stdvec(&c).expect("game components serialise to memory")))
        .collect()
}

fn load_component<T: StateComponent>(world: &mut World, e: Entity, bytes: &[u8]) -> Result<(), String> {
    let c: T = postcard::from_bytes(bytes).map_err(|e| e.to_string())?;
    if c.floats().iter().any(|v| !v.is_finite()) {
        return Err("holds a NaN or infinite value".into());
    }
    c.check(&world.resource::<Particles>().0)?;
    world.entity_mut(e).insert(c);
    Ok(())
}

fn to_json<T: StateComponent>(bytes: &[u8]) -> serde_json::Value {
    postcard::from_bytes::<T>(bytes)
        .ok()
        .and_then(|c| serde_json::to_value(c).ok())
        .unwrap_or(serde_json::Value::Null)
}

fn nonfinite_column<T: StateComponent>(world: &mut World) -> u64 {
    let mut q = world.query::<&T>();
    q.iter(world).flat_map(|c| c.floats()).filter(|v| !v.is_finite()).count() as u64
}
