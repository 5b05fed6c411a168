//! Synthetic, owned scenes for golden images, the render benchmark and examples: cave walls,
//! blobs of particles on a jittered hexagonal lattice, a default palette (water, magma, rock,
//! ice, steam, toxic gas), foam, sprites and HUD values. A seeded SplitMix64 generator makes
//! every scene bit-identical from run to run.
//!
//! Source: the scenes mirror the situations the GDC 2010 PixelJunk Shooter talk shows in
//! Episode 2 (a liquid mass at rest, free-falling liquid, magma meeting water, gas); SplitMix64
//! is Steele, Lea and Flood, "Fast splittable pseudorandom number generators" (OOPSLA 2014).

use super::scene::{
    Camera, FoamEvent, FrameScene, Hud, MaterialLook, ParticleSlices, Phase, Sprite, WallImage,
};
use crate::rng::SplitMix64;

pub const WATER: u8 = 0;
pub const MAGMA: u8 = 1;
pub const ROCK: u8 = 2;
pub const ICE: u8 = 3;
pub const STEAM: u8 = 4;
pub const TOXIC: u8 = 5;

/// The palette the synthetic scenes use (water and magma refract).
pub fn default_palette() -> Vec<MaterialLook> {
    vec![
        MaterialLook::from_rgba8([40, 110, 230, 255], 1.0),
        MaterialLook::from_rgba8([200, 50, 20, 255], 0.5),
        MaterialLook::from_rgba8([120, 100, 85, 255], 0.0),
        MaterialLook::from_rgba8([170, 220, 245, 255], 0.0),
        MaterialLook::from_rgba8([225, 230, 235, 150], 0.0),
        MaterialLook::from_rgba8([120, 210, 60, 170], 0.0),
    ]
}

/// An owned scene; [`SyntheticScene::frame`] borrows it as a [`FrameScene`].
#[derive(Clone, Debug)]
pub struct SyntheticScene {
    pub map: [u32; 2],
    pub walls: Vec<u8>,
    pub pos: Vec<[f32; 2]>,
    pub prev: Vec<[f32; 2]>,
    pub phase: Vec<Phase>,
    pub material: Vec<u8>,
    pub uv: Vec<[f32; 2]>,
    pub heat: Vec<f32>,
    pub palette: Vec<MaterialLook>,
    pub foam: Vec<FoamEvent>,
    pub sprites: Vec<Sprite>,
    pub hud: Hud<'static>,
    pub message: String,
    pub camera: Camera,
    pub alpha: f32,
    pub time: f32,
    pub walls_changed: bool,
    pub rng: SplitMix64,
}

/// A blob of particles to add.
#[derive(Clone, Copy, Debug)]
pub struct Blob {
    pub centre: [f32; 2],
    /// Half extents of the filled ellipse, world px.
    pub radius: [f32; 2],
    /// Lattice spacing, world px.
    pub spacing: f32,
    pub phase: Phase,
    pub material: u8,
    /// Displacement since the previous tick (prev = pos - velocity).
    pub velocity: [f32; 2],
    pub heat: f32,
}

impl Blob {
    /// A resting blob on a 3 px lattice, cold.
    pub fn still(centre: [f32; 2], radius: [f32; 2], phase: Phase, material: u8) -> Blob {
        Blob { centre, radius, spacing: 3.0, phase, material, velocity: [0.0, 0.0], heat: 0.0 }
    }

    pub fn moving(self, velocity: [f32; 2]) -> Blob {
        Blob { velocity, ..self }
    }

    pub fn hot(self, heat: f32) -> Blob {
        Blob { heat, ..self }
    }

    pub fn spaced(self, spacing: f32) -> Blob {
        Blob { spacing, ..self }
    }
}

impl SyntheticScene {
    /// A closed cave: `border` px of wall on every side, nothing else.
    pub fn new(width: u32, height: u32, border: u32, seed: u64) -> SyntheticScene {
        let mut s = SyntheticScene {
            map: [width, height],
            walls: vec![0; (width * height) as usize],
            pos: Vec::new(),
            prev: Vec::new(),
            phase: Vec::new(),
            material: Vec::new(),
            uv: Vec::new(),
            heat: Vec::new(),
            palette: default_palette(),
            foam: Vec::new(),
            sprites: Vec::new(),
            hud: Hud::default(),
            message: String::new(),
            camera: Camera::whole_map(width, height),
            alpha: 1.0,
            time: 0.0,
            walls_changed: true,
            rng: SplitMix64::new(seed),
        };
        s.fill_walls(0, 0, width, border);
        s.fill_walls(0, height.saturating_sub(border), width, height);
        s.fill_walls(0, 0, border, height);
        s.fill_walls(width.saturating_sub(border), 0, width, height);
        s
    }

    /// Marks [x0, x1) x [y0, y1) as wall (clipped to the map).
    pub fn fill_walls(&mut self, x0: u32, y0: u32, x1: u32, y1: u32) {
        let [w, h] = self.map;
        for y in y0.min(h)..y1.min(h) {
            for x in x0.min(w)..x1.min(w) {
                self.walls[(y * w + x) as usize] = 1;
            }
        }
    }

    /// Adds one particle with a random flow UV.
    pub fn push(&mut self, pos: [f32; 2], velocity: [f32; 2], phase: Phase, material: u8, heat: f32) {
        let uv = [self.rng.unit(), self.rng.unit()];
        self.pos.push(pos);
        self.prev.push([pos[0] - velocity[0], pos[1] - velocity[1]]);
        self.phase.push(phase);
        self.material.push(material);
        self.uv.push(uv);
        self.heat.push(heat);
    }

    /// Fills an ellipse with a jittered hexagonal lattice; returns how many were added.
    pub fn add_blob(&mut self, b: Blob) -> usize {
        let before = self.pos.len();
        let dy = b.spacing * 0.866;
        let rows = (b.radius[1] / dy).ceil() as i32;
        let cols = (b.radius[0] / b.spacing).ceil() as i32 + 1;
        for j in -rows..=rows {
            for i in -cols..=cols {
                let shift = if j % 2 == 0 { 0.0 } else { 0.5 };
                let jitter = [self.rng.unit() - 0.5, self.rng.unit() - 0.5];
                let x = (i as f32 + shift) * b.spacing + jitter[0] * 0.3 * b.spacing;
                let y = j as f32 * dy + jitter[1] * 0.3 * b.spacing;
                let e = (x / b.radius[0]).powi(2) + (y / b.radius[1]).powi(2);
                if e <= 1.0 {
                    let p = [b.centre[0] + x, b.centre[1] + y];
                    self.push(p, b.velocity, b.phase, b.material, b.heat);
                }
            }
        }
        self.pos.len() - before
    }

    pub fn len(&self) -> usize {
        self.pos.len()
    }

    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }

    /// The scene as the renderer takes it.
    pub fn frame(&self) -> FrameScene<'_> {
        FrameScene {
            map_size: self.map,
            walls: WallImage {
                width: self.map[0],
                height: self.map[1],
                bytes: &self.walls,
                walls_changed: self.walls_changed,
            },
            particles: ParticleSlices {
                pos: &self.pos,
                prev_pos: &self.prev,
                phase: &self.phase,
                material: &self.material,
                flow_uv: &self.uv,
                heat: &self.heat,
            },
            palette: &self.palette,
            foam: &self.foam,
            sprites: &self.sprites,
            hud: Hud { message: &self.message, ..self.hud },
            camera: self.camera,
            alpha: self.alpha,
            time: self.time,
            egui: None,
            overlay: &[],
            draft: false,
        }
    }

    /// Moves every particle one tick by its velocity (prev := pos, pos += velocity).
    pub fn advance(&mut self, gravity: f32) {
        for (p, q) in self.pos.iter_mut().zip(self.prev.iter_mut()) {
            let v = [p[0] - q[0], p[1] - q[1] + gravity];
            *q = *p;
            p[0] += v[0];
            p[1] += v[1];
        }
        self.time += 1.0 / 60.0;
        self.walls_changed = false;
    }
}

/// A cave the size of `size` with a pool of water, a falling water blob, a magma pool with
/// rock crust, ice chunks and a steam cloud, holding about `target` particles (the lattice
/// spacing adapts so big counts fill the same areas densely).
pub fn cave(size: [u32; 2], target: usize, seed: u64) -> SyntheticScene {
    let [w, h] = size;
    let (wf, hf) = (w as f32, h as f32);
    let mut s = SyntheticScene::new(w, h, (h / 24).max(4), seed);
    // A ledge and a pillar so walls have features.
    s.fill_walls(0, h * 55 / 100, w * 30 / 100, h * 60 / 100);
    s.fill_walls(w * 62 / 100, h * 35 / 100, w * 66 / 100, h);
    let blobs = [
        Blob::still([wf * 0.15, hf * 0.42], [wf * 0.11, hf * 0.1], Phase::Liquid, WATER),
        Blob::still([wf * 0.45, hf * 0.78], [wf * 0.14, hf * 0.14], Phase::Liquid, WATER).moving([1.0, 0.5]),
        Blob::still([wf * 0.42, hf * 0.3], [wf * 0.05, hf * 0.1], Phase::Liquid, WATER).moving([0.0, 6.0]),
        Blob::still([wf * 0.83, hf * 0.82], [wf * 0.14, hf * 0.1], Phase::Liquid, MAGMA).hot(1.0),
        Blob::still([wf * 0.83, hf * 0.7], [wf * 0.1, hf * 0.025], Phase::Solid, ROCK).hot(0.1),
        Blob::still([wf * 0.2, hf * 0.8], [wf * 0.05, hf * 0.08], Phase::Solid, ICE),
        Blob::still([wf * 0.8, hf * 0.2], [wf * 0.12, hf * 0.1], Phase::Gas, STEAM).moving([0.5, -0.5]),
    ];
    // Lattice spacing so the blobs' total ellipse area holds about `target` particles.
    let area: f32 = blobs.iter().map(|b| std::f32::consts::PI * b.radius[0] * b.radius[1]).sum();
    let spacing = (area / (target.max(1) as f32 * 0.866)).sqrt();
    for b in blobs {
        s.add_blob(b.spaced(spacing));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scenes_are_deterministic_and_hit_the_particle_target() {
        let a = cave([1280, 720], 131_072, 7);
        let b = cave([1280, 720], 131_072, 7);
        assert_eq!(a.pos, b.pos);
        assert_eq!(a.uv, b.uv);
        let n = a.len() as f32;
        assert!((n / 131_072.0 - 1.0).abs() < 0.1, "{n} particles");
        let f = a.frame();
        assert_eq!(f.particles.len(), a.len());
        assert!(f.walls.bytes[0] == 1 && f.walls.bytes.contains(&0));
    }

    #[test]
    fn advance_moves_by_velocity_and_keeps_prev() {
        let mut s = SyntheticScene::new(64, 64, 2, 1);
        s.push([10.0, 10.0], [1.0, 2.0], Phase::Liquid, WATER, 0.0);
        s.advance(0.5);
        assert_eq!(s.prev[0], [10.0, 10.0]);
        assert_eq!(s.pos[0], [11.0, 12.5]);
        assert!(!s.walls_changed);
    }
}
