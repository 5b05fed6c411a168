//! Events stage (seed: "Update job ... PPU notification of interesting events, like abrupt
//! changes in fluid direction, triggering effects"): per tick, liquid particles whose velocity
//! changed abruptly in one substep become foam/splash events for the renderer; reaction counts
//! (magma + water sizzles) and explosions are kept for audio. Events are listed in slot order,
//! which the cell sort makes deterministic.

use super::material::{MaterialTable, Phase};
use super::react::ReactOutput;
use super::store::{Particles, flag};
use glam::Vec2;
use serde::{Deserialize, Serialize};

/// Most foam events kept per tick (the first in slot order); the rest are counted.
pub const MAX_FOAM: usize = 4096;

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Foam {
    pub pos: Vec2,
    /// Velocity change that caused it (px/s).
    pub strength: f32,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Explosion {
    pub pos: Vec2,
    pub radius: f32,
}

/// Everything the last tick reported.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TickEvents {
    pub foam: Vec<Foam>,
    pub foam_dropped: u32,
    /// Per reaction rule of the table (same order as `MaterialTable::reactions`): particles
    /// converted this tick.
    pub reactions: Vec<u32>,
    pub explosions: Vec<Explosion>,
    /// Particles whose phase changed this tick (the material counts are recounted).
    pub phase_changes: u32,
}

impl TickEvents {
    pub fn begin_tick(&mut self, rules: usize) {
        self.foam.clear();
        self.foam_dropped = 0;
        self.reactions.clear();
        self.reactions.resize(rules, 0);
        self.explosions.clear();
        self.phase_changes = 0;
    }

    /// Takes one substep's reactions and detonations.
    pub fn add_react(&mut self, out: &mut ReactOutput) {
        for (a, b) in self.reactions.iter_mut().zip(&out.rule_counts) {
            *a += b;
        }
        out.rule_counts.iter_mut().for_each(|c| *c = 0);
        self.phase_changes += std::mem::take(&mut out.phase_changes);
        self.explosions.extend(out.explosions.iter().map(|b| Explosion { pos: b.centre, radius: b.radius }));
    }

    /// Lists the tick's splashes.
    pub fn collect_foam(&mut self, p: &Particles, table: &MaterialTable, threshold: f32) {
        for i in 0..p.len() {
            let strength = p.impact[i];
            if strength < threshold
                || p.flags[i] & flag::DEAD != 0
                || table.get(p.material[i]).phase != Phase::Liquid
            {
                continue;
            }
            if self.foam.len() < MAX_FOAM {
                self.foam.push(Foam { pos: p.pos[i], strength });
            } else {
                self.foam_dropped += 1;
            }
        }
    }
}
