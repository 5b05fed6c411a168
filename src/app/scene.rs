//! Fills the renderer's plain-data `FrameScene` from the game each frame: the wall bitmap, the
//! particles as slices, the ship as a sprite, the HUD. Buffers are kept between frames so a
//! frame allocates nothing once the particle count has peaked.

use crate::game::{
    CRAWLER_RADIUS, EnemyKind, Game, LevelResult, MAGNET_RADIUS, Outcome, POD_RADIUS, SHIP_RADIUS,
    SURVIVOR_RADIUS, SuitKind, TURRET_RADIUS,
};
use crate::render::{
    Camera, FoamEvent, FrameScene, Hud, MaterialLook, ParticleSlices, Phase, Sprite, SpriteKind, WallImage,
};
use crate::sim::{self, MaterialTable, ParticleWorld};

/// Temperatures (°C) between which a particle's heat glow rises from none to full: magma
/// (1200) glows, freshly formed rock (300) barely, cold rock not at all.
const GLOW_FROM: f32 = 400.0;
const GLOW_FULL: f32 = 1200.0;
/// Foam strength (velocity change, px/s) drawn at full size and heard at full volume.
pub(super) const FOAM_FULL: f32 = 400.0;

#[derive(Default)]
pub struct SceneBuilder {
    walls: Vec<u8>,
    walls_sent: bool,
    /// The wall pixel count sent: a game only ever clears walls (blasts, gates), so within one
    /// run, even seeking a replay back, a different set of walls has a different count.
    walls_counted: usize,
    sprites: Vec<Sprite>,
    palette: Vec<MaterialLook>,
    particles: ParticleBuffers,
    foam: Vec<FoamEvent>,
    /// The HUD's bottom line (the level's outcome, or how many survivors wait).
    message: String,
}

/// The drawn half-sizes of the exit, a missile, a gem and a checkpoint, px.
const EXIT_SPRITE_RADIUS: f32 = 14.0;
const MISSILE_SPRITE_RADIUS: f32 = 7.0;
const SHOT_SPRITE_RADIUS: f32 = 5.0;
const GEM_SPRITE_RADIUS: f32 = 7.0;
const CHECKPOINT_SPRITE_RADIUS: f32 = 12.0;
const SWITCH_SPRITE_RADIUS: f32 = 9.0;
const BEAM_DOT_RADIUS: f32 = 3.0;
const SUIT_SPRITE_RADIUS: f32 = 9.0;
const BEAM_DOT_STEP: f32 = 3.0;

/// A laser beam drawn as glowing dots a few px apart from the nose to where it ends.
fn beam_dots(from: glam::Vec2, to: glam::Vec2) -> impl Iterator<Item = Sprite> {
    let n = (from.distance(to) / BEAM_DOT_STEP).ceil().max(1.0) as u32;
    (0..=n).map(move |i| Sprite {
        pos: from.lerp(to, i as f32 / n as f32).to_array(),
        angle: 0.0,
        kind: SpriteKind::Beam,
        radius: BEAM_DOT_RADIUS,
    })
}

/// The suit sprite for `suit`.
fn suit_sprite(suit: SuitKind) -> SpriteKind {
    match suit {
        SuitKind::Magma => SpriteKind::MagmaSuit,
        SuitKind::Water => SpriteKind::WaterSuit,
        SuitKind::Inverter => SpriteKind::InverterSuit,
        SuitKind::Magnetic => SpriteKind::MagneticSuit,
    }
}

/// The HUD's bottom line: how the level stands, else the suit worn.
fn hud_message(result: Option<&LevelResult>, suit: Option<SuitKind>) -> String {
    let message = result_message(result);
    match suit {
        Some(suit) if message.is_empty() => format!("{} SUIT", format!("{suit:?}").to_uppercase()),
        _ => message,
    }
}

/// The HUD line for a result: what is left to do, or how the level ended.
fn result_message(result: Option<&LevelResult>) -> String {
    let Some(r) = result else { return String::new() };
    match r.outcome {
        Outcome::Completed => {
            format!("LEVEL COMPLETE  RESCUED {}  LOST {}  SCORE {}", r.rescued, r.lost, r.score)
        }
        Outcome::Failed => format!("LEVEL FAILED  {} SURVIVORS LOST", r.lost),
        Outcome::Playing if r.rescued.saturating_add(r.lost) >= r.survivors => "THE EXIT IS OPEN".to_string(),
        Outcome::Playing => String::new(),
    }
}

/// The visible particles (interactors are not drawn), in the renderer's layout.
#[derive(Default)]
struct ParticleBuffers {
    pos: Vec<[f32; 2]>,
    prev_pos: Vec<[f32; 2]>,
    phase: Vec<Phase>,
    material: Vec<u8>,
    flow_uv: Vec<[f32; 2]>,
    heat: Vec<f32>,
}

impl ParticleBuffers {
    fn fill(&mut self, world: &ParticleWorld) {
        let phases: Vec<Option<Phase>> = world.phases().into_iter().map(render_phase).collect();
        let prev = world.previous_positions();
        self.pos.clear();
        self.prev_pos.clear();
        self.phase.clear();
        self.material.clear();
        self.flow_uv.clear();
        self.heat.clear();
        let per_particle = world.positions().iter().zip(&prev).zip(world.material_ids()).zip(world.uvs());
        for (i, (((p, q), m), uv)) in per_particle.enumerate() {
            let Some(phase) = phases[m.index()] else { continue };
            self.pos.push(p.to_array());
            self.prev_pos.push(q.to_array());
            self.phase.push(phase);
            self.material.push(m.0);
            self.flow_uv.push(uv.to_array());
            let t = world.temperatures()[i];
            self.heat.push(((t - GLOW_FROM) / (GLOW_FULL - GLOW_FROM)).clamp(0.0, 1.0));
        }
    }

    fn slices(&self) -> ParticleSlices<'_> {
        ParticleSlices {
            pos: &self.pos,
            prev_pos: &self.prev_pos,
            phase: &self.phase,
            material: &self.material,
            flow_uv: &self.flow_uv,
            heat: &self.heat,
        }
    }
}

fn render_phase(phase: sim::Phase) -> Option<Phase> {
    match phase {
        sim::Phase::Solid => Some(Phase::Solid),
        sim::Phase::Liquid => Some(Phase::Liquid),
        sim::Phase::Gas => Some(Phase::Gas),
        sim::Phase::Interactor => None,
    }
}

/// Each material's look: its table colour, and how strongly it refracts what is behind it.
fn palette(table: &MaterialTable) -> Vec<MaterialLook> {
    table.iter().map(|(_, m)| MaterialLook { rgba: m.colour, refraction: m.refraction }).collect()
}

impl SceneBuilder {
    /// The frame `alpha` of the way from the previous tick to the current one.
    pub fn build<'a>(&'a mut self, game: &mut Game, alpha: f32) -> FrameScene<'a> {
        let map = game.walls();
        let (w, h) = (map.width(), map.height());
        let count = map.wall_count();
        let walls_changed = !self.walls_sent || count != self.walls_counted;
        if walls_changed {
            game.wall_looks(&mut self.walls);
            (self.walls_sent, self.walls_counted) = (true, count);
        }
        let world = game.particles();
        if self.palette.len() != world.table().len() {
            self.palette = palette(world.table());
        }
        self.particles.fill(world);
        self.foam.clear();
        self.foam.extend(
            world
                .foam_events()
                .iter()
                .map(|f| FoamEvent { pos: f.pos.to_array(), strength: (f.strength / FOAM_FULL).min(1.0) }),
        );
        let heat = game.ship_heat();
        self.sprites.clear();
        if let Some(ship) = game.ship() {
            let pos = ship.prev_pos.lerp(ship.pos, alpha);
            self.sprites.push(Sprite {
                pos: pos.to_array(),
                angle: ship.angle,
                kind: SpriteKind::Ship,
                radius: SHIP_RADIUS,
            });
        }
        let view = game.view();
        self.sprites.extend(view.survivors.iter().map(|p| Sprite {
            pos: p.to_array(),
            angle: 0.0,
            kind: SpriteKind::Survivor,
            radius: SURVIVOR_RADIUS * 1.6,
        }));
        self.sprites.extend(view.exits.iter().map(|(p, open)| Sprite {
            pos: p.to_array(),
            angle: 0.0,
            kind: if *open { SpriteKind::ExitOpen } else { SpriteKind::ExitClosed },
            radius: EXIT_SPRITE_RADIUS,
        }));
        self.sprites.extend(view.gems.iter().map(|p| Sprite {
            pos: p.to_array(),
            angle: 0.0,
            kind: SpriteKind::Gem,
            radius: GEM_SPRITE_RADIUS,
        }));
        self.sprites.extend(view.checkpoints.iter().map(|(p, reached)| Sprite {
            pos: p.to_array(),
            angle: 0.0,
            kind: if *reached { SpriteKind::CheckpointReached } else { SpriteKind::Checkpoint },
            radius: CHECKPOINT_SPRITE_RADIUS,
        }));
        self.sprites.extend(view.switches.iter().map(|(p, thrown)| Sprite {
            pos: p.to_array(),
            angle: 0.0,
            kind: if *thrown { SpriteKind::SwitchThrown } else { SpriteKind::Switch },
            radius: SWITCH_SPRITE_RADIUS,
        }));
        self.sprites.extend(view.missiles.iter().map(|(p, angle)| Sprite {
            pos: p.to_array(),
            angle: *angle,
            kind: SpriteKind::Missile,
            radius: MISSILE_SPRITE_RADIUS,
        }));
        self.sprites.extend(view.enemies.iter().map(|(kind, p, angle)| Sprite {
            pos: p.to_array(),
            angle: *angle,
            kind: match kind {
                EnemyKind::Turret => SpriteKind::Turret,
                EnemyKind::Crawler => SpriteKind::Enemy,
            },
            radius: match kind {
                EnemyKind::Turret => TURRET_RADIUS * 1.3,
                EnemyKind::Crawler => CRAWLER_RADIUS * 1.3,
            },
        }));
        self.sprites.extend(view.shots.iter().map(|p| Sprite {
            pos: p.to_array(),
            angle: 0.0,
            kind: SpriteKind::Shot,
            radius: SHOT_SPRITE_RADIUS,
        }));
        for (from, to) in &view.lasers {
            self.sprites.extend(beam_dots(*from, *to));
        }
        self.sprites.extend(view.pods.iter().map(|(p, full)| Sprite {
            pos: p.to_array(),
            angle: 0.0,
            kind: if *full > 0.0 { SpriteKind::PodFull } else { SpriteKind::Pod },
            radius: POD_RADIUS * 1.4,
        }));
        self.sprites.extend(view.magnets.iter().map(|(p, on)| Sprite {
            pos: p.to_array(),
            angle: 0.0,
            kind: if *on { SpriteKind::MagnetOn } else { SpriteKind::MagnetOff },
            radius: MAGNET_RADIUS * 1.4,
        }));
        self.sprites.extend(view.suits.iter().map(|(p, suit)| Sprite {
            pos: p.to_array(),
            angle: 0.0,
            kind: suit_sprite(*suit),
            radius: SUIT_SPRITE_RADIUS,
        }));
        let paused = game.paused();
        let time = game.tick() as f32 / crate::game::TICK_HZ as f32;
        let mut scene = FrameScene::new(WallImage { width: w, height: h, bytes: &self.walls, walls_changed });
        scene.palette = &self.palette;
        scene.particles = self.particles.slices();
        scene.foam = &self.foam;
        scene.sprites = &self.sprites;
        self.message = hud_message(view.result.as_ref(), view.suit);
        let (score, rescued, total) = view.result.map_or((0, 0, 0), |r| (r.score, r.rescued, r.survivors));
        scene.hud = Hud {
            visible: true,
            heat,
            paused,
            score,
            rescued,
            survivors_total: total,
            message: &self.message,
        };
        scene.camera = Camera::whole_map(w, h);
        scene.alpha = alpha;
        scene.time = time;
        scene
    }

    /// The next frame re-sends the walls (a new renderer, or walls that changed).
    pub fn walls_dirty(&mut self) {
        self.walls_sent = false;
    }
}
