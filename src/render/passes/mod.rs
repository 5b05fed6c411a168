//! The render graph's passes, in order, and the names of the textures they exchange.
//!
//! Source: GDC 2010 PixelJunk Shooter talk, Episode 2 (walls, particle splat per phase, blur,
//! image lag, flow pattern, foam, refraction, composite), plus present, the editor's draft look
//! in their place, sprites, HUD, the editor's overlay and egui.
//! Adding or removing a pass is one line in [`standard_passes`]; each pass declares what it
//! reads and writes and [`validate`] checks every read has a writer before it (or is an input
//! from the app / last frame).

pub mod blur;
pub mod composite;
pub mod draft;
pub mod egui_layer;
pub mod flow;
pub mod foam;
pub mod font;
pub mod hud;
pub mod image_lag;
pub mod overlay;
pub mod present;
pub mod refraction;
pub mod splat;
pub mod sprites;
pub mod walls;

use super::graph::{Pass, Shared};
use super::scene::Phase;

/// Texture and input names shared by the passes and [`super::resources::DECLS`].
pub mod names {
    /// Full-resolution picture (walls, then fluid over them).
    pub const COLOR: &str = "color";
    pub const SOLID: &str = "solid";
    pub const LIQUID: &str = "liquid";
    pub const GAS: &str = "gas";
    /// Liquid mosaic: fixed UV (RG), heat, refraction strength.
    pub const LIQUID_AUX: &str = "liquid.aux";
    /// Last frame's lagged liquid picture.
    pub const LAG_HISTORY: &str = "liquid.history";
    pub const BLUR_TMP: &str = "blur.tmp";
    /// Refraction offsets, fed back frame to frame.
    pub const REFRACTION_FIELD: &str = "refraction.field";
    /// The final target (window surface or headless texture).
    pub const OUTPUT: &str = "output";
    // Inputs from the app's FrameScene, not textures.
    pub const WALL_MASK: &str = "scene.walls";
    pub const PARTICLES: &str = "scene.particles";
    pub const FOAM_EVENTS: &str = "scene.foam";
    pub const SPRITES: &str = "scene.sprites";
    pub const HUD_VALUES: &str = "scene.hud";
    pub const EGUI_PRIMITIVES: &str = "scene.egui";
    pub const OVERLAY: &str = "scene.overlay";

    /// Inputs that exist before the first pass: scene data, and textures that carry last
    /// frame's contents (feedback).
    pub const EXTERNAL: &[&str] = &[
        WALL_MASK,
        PARTICLES,
        FOAM_EVENTS,
        SPRITES,
        HUD_VALUES,
        EGUI_PRIMITIVES,
        OVERLAY,
        LAG_HISTORY,
        REFRACTION_FIELD,
    ];
}

/// The graph, one line per pass, in execution order.
pub fn standard_passes(device: &wgpu::Device, shared: &Shared) -> Vec<Box<dyn Pass>> {
    vec![
        Box::new(walls::Walls::new(device, shared)),
        Box::new(splat::Splat::new(device, shared)),
        Box::new(image_lag::ImageLag::new(device, shared)),
        Box::new(blur::Blur::new(device, shared, Phase::Solid)),
        Box::new(blur::Blur::new(device, shared, Phase::Liquid)),
        Box::new(blur::Blur::new(device, shared, Phase::Gas)),
        Box::new(flow::Flow::new(device, shared)),
        Box::new(foam::Foam::new(device, shared)),
        Box::new(refraction::Refraction::new(device, shared)),
        Box::new(composite::Composite::new(device, shared)),
        Box::new(present::Present::new(device, shared)),
        Box::new(draft::Draft::new(device, shared)),
        Box::new(sprites::Sprites::new(device, shared)),
        Box::new(hud::HudPass::new(device, shared)),
        Box::new(overlay::Overlay::new(device, shared)),
        Box::new(egui_layer::EguiPass::new(device, shared)),
    ]
}

/// Checks the declared dataflow: every read is external or written by an earlier pass, every
/// written texture is declared, and pass names are unique.
pub fn validate(passes: &[Box<dyn Pass>]) -> Result<(), String> {
    let mut written: Vec<&str> = Vec::new();
    let mut seen: Vec<&str> = Vec::new();
    for p in passes {
        if seen.contains(&p.name()) {
            return Err(format!("pass name {:?} is used twice", p.name()));
        }
        seen.push(p.name());
        for r in p.reads() {
            if !names::EXTERNAL.contains(r) && !written.contains(r) {
                return Err(format!("pass {:?} reads {r:?} before any pass writes it", p.name()));
            }
        }
        for w in p.writes() {
            if *w != names::OUTPUT && !super::resources::Resources::is_declared(w) {
                return Err(format!("pass {:?} writes undeclared texture {w:?}", p.name()));
            }
            written.push(w);
        }
    }
    Ok(())
}
