//! The state as plain data for `--stats-json`, traces and regression assertions: per material
//! the count, bounding box and centroid; every entity with its kind and components.

use std::collections::BTreeMap;

use glam::Vec2;
use serde::Serialize;

use crate::sim::ParticleWorld;

#[derive(Clone, Debug, Serialize)]
pub struct Stats {
    pub tick: u64,
    pub state_hash: String,
    pub particles: ParticleStats,
    pub nonfinite: u64,
    /// Particles the world removed because a value of theirs stopped being finite.
    pub removed_nonfinite: u64,
    pub ship: Option<[f32; 2]>,
    pub ship_heat: f32,
    pub refused_spawns: u64,
    /// Wall pixels standing (blasts break soft rock, switches open gates).
    pub wall_pixels: u64,
    pub paused: bool,
    /// The level's result so far; `None` on a sandbox level (format 1).
    pub result: Option<super::LevelResult>,
    /// The simulation settings picked for the level (`settings.rs`).
    pub settings: super::Settings,
    pub entities: Vec<EntityStats>,
}

#[derive(Clone, Debug, Default, Serialize)]
pub struct ParticleStats {
    pub total: u64,
    pub by_material: BTreeMap<String, MaterialStats>,
    /// Settled particles asleep (left out of most of the step).
    pub sleeping: u64,
}

/// Where one material's particles are (every material of the table is listed, so an absent
/// one reads as count 0).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct MaterialStats {
    pub count: u64,
    /// `[min_x, min_y, max_x, max_y]`, px; `None` when there are none.
    pub bbox: Option<[f32; 4]>,
    pub centroid: Option<[f32; 2]>,
}

impl ParticleStats {
    /// Counts, boxes and centroids of every material (slot order, in f64: the same on
    /// any thread count).
    pub fn of(sim: &ParticleWorld) -> ParticleStats {
        let n = sim.table().len();
        let mut acc = vec![(0u64, Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY), [0f64; 2]); n];
        for (m, p) in sim.material_ids().iter().zip(sim.positions()) {
            let a = &mut acc[m.index()];
            a.0 += 1;
            a.1 = a.1.min(*p);
            a.2 = a.2.max(*p);
            a.3[0] += p.x as f64;
            a.3[1] += p.y as f64;
        }
        let by_material = sim
            .table()
            .iter()
            .zip(acc)
            .map(|((_, m), (count, lo, hi, sum))| {
                let any = count > 0;
                let c = [(sum[0] / count as f64) as f32, (sum[1] / count as f64) as f32];
                let stats = MaterialStats {
                    count,
                    bbox: any.then_some([lo.x, lo.y, hi.x, hi.y]),
                    centroid: any.then_some(c),
                };
                (m.name.clone(), stats)
            })
            .collect();
        ParticleStats { total: sim.len() as u64, by_material, sleeping: sim.sleepers() as u64 }
    }

    /// Particles of `name` (0 when none).
    pub fn count(&self, name: &str) -> u64 {
        self.by_material.get(name).map_or(0, |m| m.count)
    }
}

/// One entity: its stable id, its kind and every registered component as JSON.
#[derive(Clone, Debug, Serialize)]
pub struct EntityStats {
    pub id: u32,
    pub kind: String,
    pub components: BTreeMap<String, serde_json::Value>,
}

impl EntityStats {
    pub fn new(id: u32, components: BTreeMap<String, serde_json::Value>) -> EntityStats {
        let kind = components
            .get("EntityKind")
            .and_then(|k| k.as_str())
            .map_or("unknown".to_string(), |k| k.to_lowercase());
        EntityStats { id, kind, components }
    }
}
