//! Fills the renderer's plain-data `FrameScene` from the game each frame: the wall bitmap, the
//! particles as slices, the ship as a sprite, the HUD. Buffers are kept between frames so a
//! frame allocates nothing once the particle count has peaked.

use crate::game::{Game, SHIP_RADIUS};
use crate::render::{Camera, FrameScene, Hud, MaterialLook, Sprite, SpriteKind, WallImage};

#[derive(Default)]
pub struct SceneBuilder {
    walls: Vec<u8>,
    walls_sent: bool,
    sprites: Vec<Sprite>,
    palette: Vec<MaterialLook>,
}

impl SceneBuilder {
    /// The frame `alpha` of the way from the previous tick to the current one.
    pub fn build<'a>(&'a mut self, game: &mut Game, alpha: f32) -> FrameScene<'a> {
        let map = game.walls();
        let (w, h) = (map.width(), map.height());
        let walls_changed = !self.walls_sent;
        if walls_changed {
            self.walls.clear();
            self.walls.extend_from_slice(map.cells());
            self.walls_sent = true;
        }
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
        let paused = game.paused();
        let time = game.tick() as f32 / crate::game::TICK_HZ as f32;
        let mut scene = FrameScene::new(WallImage { width: w, height: h, bytes: &self.walls, walls_changed });
        scene.palette = &self.palette;
        scene.sprites = &self.sprites;
        scene.hud =
            Hud { visible: true, paused, message: if paused { "PAUSED" } else { "" }, ..Hud::default() };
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
