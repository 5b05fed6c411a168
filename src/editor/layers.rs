//! The editor's on/off switches, the talk's list: each hides one kind of thing so the author
//! sees the level without it. The layout itself never changes; the flow simulation runs on
//! the filtered copy, and the Verlet and particle switches act on the running game and the
//! drawing.

use crate::level::{Base, EntitySpec, LevelFile};
use crate::sim::{MaterialTable, Phase};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Layers {
    pub walls: bool,
    /// Soft rock walls, and pools and vents of solid materials (rock, ice, powder).
    pub rock: bool,
    /// Pools and vents of liquids and gases.
    pub fluid: bool,
    pub enemies: bool,
    /// Switches, lasers, magnets, pods and suits.
    pub gimmicks: bool,
    /// Gems and checkpoints.
    pub items: bool,
    pub survivors: bool,
    /// The particles' Verlet update: off, they hold still while everything else runs.
    pub verlet: bool,
    /// Whether the particles are drawn.
    pub particles: bool,
}

impl Default for Layers {
    fn default() -> Layers {
        Layers {
            walls: true,
            rock: true,
            fluid: true,
            enemies: true,
            gimmicks: true,
            items: true,
            survivors: true,
            verlet: true,
            particles: true,
        }
    }
}

impl Layers {
    /// Each switch with its name, as the panel lists them.
    pub fn switches(&mut self) -> [(&'static str, &mut bool); 9] {
        [
            ("walls", &mut self.walls),
            ("rock", &mut self.rock),
            ("fluid", &mut self.fluid),
            ("enemies", &mut self.enemies),
            ("gimmicks", &mut self.gimmicks),
            ("items", &mut self.items),
            ("survivors", &mut self.survivors),
            ("Verlet update", &mut self.verlet),
            ("particles", &mut self.particles),
        ]
    }

    /// Whether two settings give different layouts to simulate (the last two do not).
    pub fn same_layout(&self, other: &Layers) -> bool {
        Layers { verlet: true, particles: true, ..*self }
            == Layers { verlet: true, particles: true, ..*other }
    }

    /// The layout with everything switched off taken out; a switch keeps only the gates,
    /// vents and magnets that are still there.
    pub fn filter(&self, level: &LevelFile, materials: &MaterialTable) -> LevelFile {
        let mut out = level.clone();
        let solid = |name: &str| materials.id(name).is_some_and(|id| materials.get(id).phase == Phase::Solid);
        let shown = |name: &str| if solid(name) { self.rock } else { self.fluid };
        if !self.walls {
            out.base = Base::Open;
            out.walls.clear();
        }
        if !self.rock {
            out.walls.retain(|w| !w.is_soft());
        }
        out.pools.retain(|p| shown(&p.material));
        out.emitters.retain(|e| shown(&e.material));
        out.entities.retain(|e| self.shows(e));
        let gates: Vec<String> = out.walls.iter().filter_map(gate_name).collect();
        let vents: Vec<String> = out.emitters.iter().filter_map(|e| e.name.clone()).collect();
        let magnets: Vec<String> = out.entities.iter().filter_map(magnet_name).collect();
        for e in &mut out.entities {
            if let EntitySpec::Switch { gates: g, vents: v, magnets: m, .. } = e {
                g.retain(|n| gates.contains(n));
                v.retain(|n| vents.contains(n));
                m.retain(|n| magnets.contains(n));
            }
        }
        out
    }

    fn shows(&self, e: &EntitySpec) -> bool {
        match e {
            EntitySpec::Survivor { .. } => self.survivors,
            EntitySpec::Exit { .. } => true,
            EntitySpec::Gem { .. } | EntitySpec::Checkpoint { .. } => self.items,
            EntitySpec::Turret { .. } | EntitySpec::Crawler { .. } => self.enemies,
            EntitySpec::Laser { .. }
            | EntitySpec::Switch { .. }
            | EntitySpec::Magnet { .. }
            | EntitySpec::Suit { .. }
            | EntitySpec::Pod { .. } => self.gimmicks,
        }
    }
}

fn gate_name(w: &crate::level::WallShape) -> Option<String> {
    match w {
        crate::level::WallShape::Gate { name, .. } => Some(name.clone()),
        _ => None,
    }
}

fn magnet_name(e: &EntitySpec) -> Option<String> {
    match e {
        EntitySpec::Magnet { name, .. } => name.clone(),
        _ => None,
    }
}
