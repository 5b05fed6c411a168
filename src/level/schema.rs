//! The level file format (RON), as serde reads it. Validation lives in `validate.rs`; this file
//! is only the shape, so the format reads in one place.
//!
//! ```ron
//! (
//!     version: 2,
//!     name: "Water cave",
//!     size: (1280, 720),
//!     base: Solid,                       // start from rock and carve the cave out of it
//!     materials: ["water"],              // what the level starts with (what it becomes is added)
//!     walls: [
//!         Carve(points: [(40, 40), (1240, 40), (1240, 680), (40, 680)]),
//!         Solid(points: [(600, 300), (700, 300), (650, 420)]),
//!         Soft(points: [(900, 600), (960, 600), (960, 680), (900, 680)]),  // breaks in a blast
//!         Gate(name: "east", points: [(1000, 500), (1010, 500), (1010, 680), (1000, 680)]),
//!         Template(template: "boulders", path: [(40, 680), (600, 680)], seed: 3, scale: 1.5),
//!     ],
//!     ship_start: (200, 150),
//!     pools: [(material: "water", shape: Rect(min: (800, 500), max: (1200, 670)), spacing: 4.0)],
//!     emitters: [(material: "water", pos: (100, 60), velocity: (30, 0), rate: 20.0,
//!                 name: Some("spring"), start_tick: 4294967295)],         // off until switched
//!     entities: [Survivor(pos: (900, 480)), Gem(pos: (640, 300)), Checkpoint(pos: (700, 200)),
//!                Turret(pos: (600, 200)), Crawler(pos: (400, 660)),
//!                Switch(pos: (300, 200), gates: ["east"], vents: ["spring"], magnets: ["coil"]),
//!                Magnet(pos: (560, 640), name: Some("coil"), on: false),
//!                Laser(pos: (500, 100), aim: (0, 1)),
//!                Exit(pos: (100, 120))],                             // format 2
//! )
//! ```

use serde::{Deserialize, Serialize};

/// The newest level format version this build reads (1 is read too: a sandbox with no goal).
pub const LEVEL_VERSION: u32 = 2;

#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct LevelFile {
    pub version: u32,
    pub name: String,
    /// Map size in pixels (world units).
    pub size: (u32, u32),
    /// What the map is before the wall shapes are applied.
    #[serde(default)]
    pub base: Base,
    /// The materials the level starts with or brings in; the table it runs with is these and
    /// everything they can turn into (`game::level_materials`). Empty: the whole table.
    #[serde(default)]
    pub materials: Vec<String>,
    /// Applied in order: later shapes paint over earlier ones.
    pub walls: Vec<WallShape>,
    pub ship_start: (f32, f32),
    #[serde(default)]
    pub pools: Vec<Pool>,
    #[serde(default)]
    pub emitters: Vec<Emitter>,
    /// Format 2: the survivors, the exit and the other things the game is played with.
    #[serde(default)]
    pub entities: Vec<EntitySpec>,
}

impl LevelFile {
    /// A format-1 level: a fluid sandbox with a ship and no goal.
    pub fn is_sandbox(&self) -> bool {
        self.version < 2
    }
}

/// Something placed in a format-2 level.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub enum EntitySpec {
    /// A survivor standing in the cave, to be carried out with the claw.
    Survivor { pos: (f32, f32) },
    /// Where the ship leaves once every survivor is rescued or lost.
    Exit { pos: (f32, f32) },
    /// A gem to collect for score.
    Gem { pos: (f32, f32) },
    /// Once the ship touches it, a lost ship restarts here.
    Checkpoint { pos: (f32, f32) },
    /// An enemy fixed in place that shoots at the ship when it is in sight.
    Turret { pos: (f32, f32) },
    /// An enemy that walks along the walls; it hurts the ship it touches.
    Crawler { pos: (f32, f32) },
    /// A laser mounted in the cave, always firing along `aim` (a direction; it need not be of
    /// unit length) until rock stops the beam.
    Laser { pos: (f32, f32), aim: (f32, f32) },
    /// Thrown once by the ship or a missile touching it: opens the gates it names and turns
    /// the vents and magnets it names on (or off, if they were running).
    Switch {
        pos: (f32, f32),
        #[serde(default)]
        gates: Vec<String>,
        #[serde(default)]
        vents: Vec<String>,
        #[serde(default)]
        magnets: Vec<String>,
    },
    /// An electromagnet: while on, it pulls the magnetic liquid within 160 px to itself.
    /// `name` lets a switch turn it over; `on: false` keeps it off until then.
    Magnet {
        pos: (f32, f32),
        #[serde(default)]
        name: Option<String>,
        #[serde(default = "switched_on")]
        on: bool,
    },
    /// A suit for the ship to put on by touching it: `suit: Magma`, `Water`, `Inverter` or
    /// `Magnetic`.
    Suit { pos: (f32, f32), suit: SuitKind },
    /// A pod for the claw to carry: it soaks up the water or magma it touches and bursts where
    /// it is dropped.
    Pod { pos: (f32, f32) },
}

fn switched_on() -> bool {
    true
}

/// What a suit does to the ship that wears it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Deserialize, Serialize)]
pub enum SuitKind {
    /// Fire sprays magma (for ice levels).
    Magma,
    /// Fire sprays water.
    Water,
    /// Magma is safe and cold is deadly: the gauge measures cold.
    Inverter,
    /// Magnetic liquid is pushed away instead of pulled in.
    Magnetic,
}

/// Every entity's `pos` field, borrowed as `$e` is (one list for `pos` and `pos_mut`).
macro_rules! entity_pos {
    ($e:expr) => {
        match $e {
            EntitySpec::Survivor { pos }
            | EntitySpec::Exit { pos }
            | EntitySpec::Gem { pos }
            | EntitySpec::Checkpoint { pos }
            | EntitySpec::Turret { pos }
            | EntitySpec::Crawler { pos }
            | EntitySpec::Switch { pos, .. }
            | EntitySpec::Suit { pos, .. }
            | EntitySpec::Pod { pos }
            | EntitySpec::Magnet { pos, .. }
            | EntitySpec::Laser { pos, .. } => pos,
        }
    };
}

impl EntitySpec {
    pub fn pos(&self) -> (f32, f32) {
        *entity_pos!(self)
    }

    pub fn pos_mut(&mut self) -> &mut (f32, f32) {
        entity_pos!(self)
    }

    /// The names it gives or refers to, each with its field (`name`, `gates[0]`, …).
    pub fn names(&self) -> Vec<(String, &str)> {
        match self {
            EntitySpec::Switch { gates, vents, magnets, .. } => {
                [("gates", gates), ("vents", vents), ("magnets", magnets)]
                    .into_iter()
                    .flat_map(|(field, names)| {
                        names.iter().enumerate().map(move |(i, n)| (format!("{field}[{i}]"), n.as_str()))
                    })
                    .collect()
            }
            EntitySpec::Magnet { name: Some(name), .. } => vec![("name".to_string(), name.as_str())],
            _ => Vec::new(),
        }
    }
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
pub enum Base {
    /// Solid rock everywhere; caves are carved out.
    #[default]
    Solid,
    /// Open space everywhere; walls are added.
    Open,
}

#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub enum WallShape {
    /// A polygon filled with wall.
    Solid { points: Vec<(f32, f32)> },
    /// A polygon cleared to open space.
    Carve { points: Vec<(f32, f32)> },
    /// A polygon of soft rock: wall until a blast (a missile, an explosive) or a spin breaks it
    /// away, or a laser melts it into magma.
    Soft { points: Vec<(f32, f32)> },
    /// A polygon of wall that vanishes when a switch naming it is thrown.
    Gate { name: String, points: Vec<(f32, f32)> },
    /// A wall template's parts (`assets/templates/NAME.ron`, templates.rs) laid along `path`
    /// and painted as `paint`; `seed` picks and reverses the parts, `scale` sizes them.
    Template {
        template: String,
        path: Vec<(f32, f32)>,
        #[serde(default)]
        paint: Paint,
        #[serde(default)]
        seed: u64,
        #[serde(default = "unit_scale")]
        scale: f32,
    },
}

fn unit_scale() -> f32 {
    1.0
}

/// What a template's parts paint.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
pub enum Paint {
    #[default]
    Solid,
    Soft,
    Carve,
}

/// A wall shape's points (a template's path), borrowed as `$w` is.
macro_rules! wall_points {
    ($w:expr) => {
        match $w {
            WallShape::Solid { points }
            | WallShape::Carve { points }
            | WallShape::Soft { points }
            | WallShape::Gate { points, .. } => points,
            WallShape::Template { path, .. } => path,
        }
    };
}

impl WallShape {
    pub fn points(&self) -> &[(f32, f32)] {
        wall_points!(self)
    }

    pub fn points_mut(&mut self) -> &mut Vec<(f32, f32)> {
        wall_points!(self)
    }

    /// Whether the shape paints wall (every kind but `Carve` and carving templates).
    pub fn is_wall(&self) -> bool {
        !matches!(self, WallShape::Carve { .. } | WallShape::Template { paint: Paint::Carve, .. })
    }

    /// Whether what it paints is soft rock.
    pub fn is_soft(&self) -> bool {
        matches!(self, WallShape::Soft { .. } | WallShape::Template { paint: Paint::Soft, .. })
    }
}

#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub enum Shape {
    Rect { min: (f32, f32), max: (f32, f32) },
    Polygon { points: Vec<(f32, f32)> },
}

/// A region filled with particles of one material on a square lattice.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Pool {
    pub material: String,
    pub shape: Shape,
    /// Lattice spacing in pixels.
    pub spacing: f32,
}

/// A point that spawns particles at a steady rate.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Emitter {
    pub material: String,
    pub pos: (f32, f32),
    /// Initial velocity in pixels per second.
    pub velocity: (f32, f32),
    /// Particles per second.
    pub rate: f32,
    #[serde(default)]
    pub start_tick: u32,
    #[serde(default)]
    pub stop_tick: Option<u32>,
    /// A name a switch can turn it on or off by (format 2).
    #[serde(default)]
    pub name: Option<String>,
}
