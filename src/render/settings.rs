//! Renderer tuning knobs and the per-frame "which passes does this scene need" analysis.
//!
//! Source: GDC 2010 PixelJunk Shooter talk, Episode 2 -- the effect thresholds (surface and tint
//! smoothsteps, image-lag decay, flow-pattern spot, refraction degree) are the talk's techniques;
//! the values are ours. Only the passes a level's materials need run: no gas buffer or blur
//! without gas, no refraction without refracting materials ([`Needs`]).

use super::scene::{FrameScene, Phase};

/// Tuning for the fluid look. `Default` is the game's look; tests switch single effects off to
/// measure what they do.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderSettings {
    /// Low-resolution offscreen buffers are the target size divided by this (talk: "render
    /// particles to a low-res offscreen buffer").
    pub lowres_divisor: u32,
    /// Radius of each particle's splat, world px (about twice the physical radius so neighbours
    /// overlap into one mass).
    pub splat_radius: f32,
    /// Gaussian sigma of the blur, low-res px.
    pub blur_sigma: f32,
    /// Density at which the liquid surface sits (first smoothstep threshold).
    pub surface_threshold: f32,
    /// Density above which the liquid body gets its deep tint (second threshold).
    pub tint_threshold: f32,
    /// Image lag: fraction of last frame's liquid buffer kept (0 = buffer fully cleared).
    pub lag_decay: f32,
    pub image_lag: bool,
    pub flow_pattern: bool,
    pub foam: bool,
    pub refraction: bool,
    /// Largest refraction offset, target px.
    pub refraction_px: f32,
}

impl Default for RenderSettings {
    fn default() -> Self {
        RenderSettings {
            lowres_divisor: 2,
            splat_radius: 4.0,
            blur_sigma: 1.5,
            surface_threshold: 0.22,
            tint_threshold: 0.9,
            lag_decay: 0.75,
            image_lag: true,
            flow_pattern: true,
            foam: true,
            refraction: true,
            refraction_px: 6.0,
        }
    }
}

impl RenderSettings {
    /// The divisor clamped to something usable (0 would divide by zero).
    pub fn divisor(&self) -> u32 {
        self.lowres_divisor.clamp(1, 16)
    }
}

/// What the current frame contains, deciding which passes run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Needs {
    /// Particles of each phase exist (indexed by [`Phase::index`]).
    pub phases: [bool; 3],
    /// Some liquid particle's material refracts (water, magma).
    pub refraction: bool,
    /// Liquid present and foam enabled.
    pub foam: bool,
    /// The step reported foam events this frame.
    pub foam_events: bool,
    pub flow: bool,
    pub image_lag: bool,
    pub sprites: bool,
    pub hud: bool,
    pub egui: bool,
    pub overlay: bool,
    /// The scene asks for the draft look ([`FrameScene::draft`]): the fluid passes stand aside.
    pub draft: bool,
}

impl Needs {
    /// Scans the scene once (O(particles)); settings can switch effects off.
    pub fn of(scene: &FrameScene<'_>, settings: &RenderSettings) -> Needs {
        let p = &scene.particles;
        let n = p.len();
        let mut phases = [false; 3];
        let mut refracts = false;
        for i in 0..n {
            let phase = p.phase[i];
            phases[phase.index()] = true;
            if phase == Phase::Liquid && !refracts {
                refracts = scene.palette.get(usize::from(p.material[i])).is_some_and(|m| m.refraction > 0.0);
            }
        }
        let draft = scene.draft;
        let liquid = phases[Phase::Liquid.index()] && !draft;
        Needs {
            phases,
            refraction: refracts && settings.refraction && !draft,
            foam: liquid && settings.foam,
            foam_events: !scene.foam.is_empty(),
            flow: liquid && settings.flow_pattern,
            image_lag: liquid && settings.image_lag,
            sprites: !scene.sprites.is_empty(),
            hud: scene.hud.visible,
            egui: scene.egui.is_some_and(|e| !e.primitives.is_empty() || !e.textures_delta.is_empty()),
            overlay: !scene.overlay.is_empty(),
            draft,
        }
    }

    pub fn phase(&self, phase: Phase) -> bool {
        self.phases[phase.index()]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::scene::{FoamEvent, MaterialLook, ParticleSlices, WallImage};

    fn scene_with<'a>(
        phase: &'a [Phase],
        material: &'a [u8],
        pos: &'a [[f32; 2]],
        uv: &'a [[f32; 2]],
        heat: &'a [f32],
        palette: &'a [MaterialLook],
    ) -> FrameScene<'a> {
        let mut s = FrameScene::new(WallImage { width: 4, height: 4, bytes: &[0; 16], walls_changed: true });
        s.particles = ParticleSlices { pos, prev_pos: pos, phase, material, flow_uv: uv, heat };
        s.palette = palette;
        s
    }

    #[test]
    fn gas_free_level_needs_no_gas_buffer_and_dry_rock_no_refraction() {
        let palette = [
            MaterialLook::from_rgba8([90, 80, 70, 255], 0.0),
            MaterialLook::from_rgba8([40, 90, 220, 200], 1.0),
        ];
        let pos = [[1.0, 1.0]; 2];
        let uv = [[0.5, 0.5]; 2];
        let heat = [0.0; 2];
        let solid_only = scene_with(&[Phase::Solid, Phase::Solid], &[0, 0], &pos, &uv, &heat, &palette);
        let n = Needs::of(&solid_only, &RenderSettings::default());
        assert_eq!(n.phases, [true, false, false]);
        assert!(!n.refraction && !n.flow && !n.image_lag);

        let mut water = scene_with(&[Phase::Liquid, Phase::Solid], &[1, 0], &pos, &uv, &heat, &palette);
        let foam = [FoamEvent { pos: [1.0, 1.0], strength: 1.0 }];
        water.foam = &foam;
        let n = Needs::of(&water, &RenderSettings::default());
        assert_eq!(n.phases, [true, true, false]);
        assert!(n.refraction && n.flow && n.image_lag && n.foam && n.foam_events);

        let off = RenderSettings { refraction: false, foam: false, ..RenderSettings::default() };
        let n = Needs::of(&water, &off);
        assert!(!n.refraction && !n.foam);
    }

    #[test]
    fn mismatched_slices_use_the_shortest_and_unknown_materials_do_not_refract() {
        let pos = [[1.0, 1.0]; 3];
        let uv = [[0.5, 0.5]; 3];
        let heat = [0.0; 1];
        let s = scene_with(&[Phase::Gas; 3], &[7; 3], &pos, &uv, &heat, &[]);
        assert_eq!(s.particles.len(), 1);
        let n = Needs::of(&s, &RenderSettings::default());
        assert_eq!(n.phases, [false, false, true]);
        assert!(!n.refraction);
    }
}
