//! The plain-data frame description the renderer draws: walls bitmap, particle slices, material
//! palette, foam events, sprites, HUD values, camera and interpolation factor.
//!
//! Source: GDC 2010 "PixelJunk Shooter" talk, Episode 2 "Fluid rendering" -- the renderer only
//! needs per-particle position, phase (solid / liquid / gas), a fixed random UV and heat, plus the
//! step's "sudden change" foam notifications. The app fills a [`FrameScene`] from the simulation's
//! read-only views each frame, so `crate::render` never depends on simulation or ECS internals.
//! Everything is borrowed: filling a scene copies nothing.

/// Particle phase; each phase is splatted into its own offscreen buffer (talk: "three basic
/// particle types: solid, liquid, and gas; each is rendered to a different offscreen buffer").
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[repr(u8)]
pub enum Phase {
    Solid = 0,
    Liquid = 1,
    Gas = 2,
}

impl Phase {
    /// All phases in buffer order.
    pub const ALL: [Phase; 3] = [Phase::Solid, Phase::Liquid, Phase::Gas];

    /// Index into per-phase arrays.
    pub fn index(self) -> usize {
        self as usize
    }
}

/// How one material looks. Indexed by the particles' `material` byte.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MaterialLook {
    /// Body colour, sRGB-encoded 0..1. Alpha is the opacity of a gas; a liquid's
    /// see-through-ness follows its refraction strength (water is clear, magma opaque).
    pub rgba: [f32; 4],
    /// Refraction strength 0..1 (water and magma refract; 0 = none). Scales the offset derived
    /// from the particles' fixed UV (talk: "degree and direction depends on particles fixed UV").
    pub refraction: f32,
}

impl MaterialLook {
    /// A material from 8-bit sRGB colour and a refraction strength.
    pub fn from_rgba8(rgba: [u8; 4], refraction: f32) -> MaterialLook {
        MaterialLook { rgba: rgba.map(|c| f32::from(c) / 255.0), refraction }
    }
}

/// The level's wall bitmap (one byte per map pixel, non-zero = wall), row-major, top row first.
#[derive(Clone, Copy, Debug)]
pub struct WallImage<'a> {
    pub width: u32,
    pub height: u32,
    /// One byte a pixel: 0 open, else wall: 1 rock, 2 soft rock, 3 a gate.
    pub bytes: &'a [u8],
    /// Set by the app when the walls changed since the last frame (melting, level load). The wall
    /// texture is uploaded only then (and on the first frame or a size change).
    pub walls_changed: bool,
}

/// Per-particle slices, all the same length (the renderer draws the shortest common length).
#[derive(Clone, Copy, Debug, Default)]
pub struct ParticleSlices<'a> {
    /// Position this tick, world px.
    pub pos: &'a [[f32; 2]],
    /// Position the previous tick; drawn at `prev + (pos - prev) * alpha`.
    pub prev_pos: &'a [[f32; 2]],
    pub phase: &'a [Phase],
    /// Index into [`FrameScene::palette`]; unknown indices draw magenta.
    pub material: &'a [u8],
    /// Fixed random UV per particle, 0..1 (flow pattern and refraction direction).
    pub flow_uv: &'a [[f32; 2]],
    /// Heat glow 0..1 (magma glows, cooled rock does not).
    pub heat: &'a [f32],
}

impl ParticleSlices<'_> {
    /// Number of particles drawn: the shortest slice, so mismatched lengths never index out of
    /// bounds.
    pub fn len(&self) -> usize {
        self.pos
            .len()
            .min(self.prev_pos.len())
            .min(self.phase.len())
            .min(self.material.len())
            .min(self.flow_uv.len())
            .min(self.heat.len())
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// A "sudden change in liquid speed and direction" reported by the particle step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FoamEvent {
    pub pos: [f32; 2],
    /// 0..1; scales the foam blob's size and whiteness.
    pub strength: f32,
}

/// Procedurally drawn entity shapes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u32)]
pub enum SpriteKind {
    Ship = 0,
    Missile = 1,
    Survivor = 2,
    Enemy = 3,
    ExitOpen = 4,
    ExitClosed = 5,
    Gem = 6,
    CheckpointReached = 7,
    Checkpoint = 8,
    Turret = 9,
    /// An enemy's shot.
    Shot = 10,
    Switch = 11,
    SwitchThrown = 12,
    /// One dot of a laser beam.
    Beam = 13,
    /// Suits lying in the cave, one colour each.
    MagmaSuit = 14,
    WaterSuit = 15,
    InverterSuit = 16,
    MagneticSuit = 17,
    /// A pod the claw carries, empty and holding what it soaked up.
    Pod = 18,
    PodFull = 19,
    /// An electromagnet, on (glowing) and off.
    MagnetOn = 20,
    MagnetOff = 21,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sprite {
    /// Centre, world px.
    pub pos: [f32; 2],
    /// Radians; 0 points along +x, positive turns towards +y (down on screen).
    pub angle: f32,
    pub kind: SpriteKind,
    /// Half-size in world px.
    pub radius: f32,
}

/// Game-state values shown by the built-in HUD layer.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Hud<'a> {
    pub visible: bool,
    /// Ship heat 0..1; the gauge turns red and blinks above 0.8.
    pub heat: f32,
    /// Score and the rescued counter are drawn only on levels with survivors (total > 0).
    pub score: u32,
    pub rescued: u32,
    pub survivors_total: u32,
    pub paused: bool,
    /// One line centred at the bottom; empty = none.
    pub message: &'a str,
}

/// The world rectangle shown in the view (x right, y down, world px).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    pub min: [f32; 2],
    pub max: [f32; 2],
}

impl Camera {
    /// Shows the whole map.
    pub fn whole_map(width: u32, height: u32) -> Camera {
        Camera { min: [0.0, 0.0], max: [width as f32, height as f32] }
    }

    /// Size of the rectangle, never zero (a degenerate camera would divide by zero).
    pub fn size(&self) -> [f32; 2] {
        [(self.max[0] - self.min[0]).abs().max(1e-3), (self.max[1] - self.min[1]).abs().max(1e-3)]
    }
}

/// egui output already tessellated by the app: `ctx.tessellate(full_output.shapes, ppp)` plus
/// `full_output.textures_delta`. The renderer applies the deltas during `render`; afterwards the
/// app calls `textures_delta.clear()` (egui 0.37 asserts in debug builds that a delta is never
/// dropped unhandled).
#[derive(Clone, Copy)]
pub struct EguiLayer<'a> {
    pub primitives: &'a [egui::ClippedPrimitive],
    pub textures_delta: &'a egui::TexturesDelta,
    pub pixels_per_point: f32,
    /// An opaque part of the layer, in points (the editor's tool panel): the primitives clipped
    /// inside it are drawn once and copied while they stay the same.
    pub retained: Option<egui::Rect>,
}

/// A corner of an overlay triangle: target pixels, and an sRGB colour with straight alpha.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct OverlayVertex {
    pub pos: [f32; 2],
    pub color: [u8; 4],
}

/// Everything one frame draws. The target passed with it must have the renderer's size
/// (call `Renderer::resize` when the window changes).
#[derive(Clone, Copy)]
pub struct FrameScene<'a> {
    /// Map size in world px (the wall bitmap normally has the same size).
    pub map_size: [u32; 2],
    pub walls: WallImage<'a>,
    pub particles: ParticleSlices<'a>,
    pub palette: &'a [MaterialLook],
    pub foam: &'a [FoamEvent],
    pub sprites: &'a [Sprite],
    pub hud: Hud<'a>,
    pub camera: Camera,
    /// Interpolation factor 0..1 between the previous and the current tick.
    pub alpha: f32,
    /// Seconds of game time (tick * 1/60); animates heat shimmer and HUD blinking
    /// deterministically (never the wall clock, so goldens are reproducible).
    pub time: f32,
    pub egui: Option<EguiLayer<'a>>,
    /// Triangles drawn over the level, sprites and HUD, under egui: the editor's debug views.
    pub overlay: &'a [OverlayVertex],
    /// The draft look: flat walls and one square of its material's colour per particle, drawn
    /// straight into the target with none of the fluid passes (the editor's quick view).
    pub draft: bool,
}

impl<'a> FrameScene<'a> {
    /// A scene with the given walls and nothing else, camera on the whole map.
    pub fn new(walls: WallImage<'a>) -> FrameScene<'a> {
        FrameScene {
            map_size: [walls.width, walls.height],
            walls,
            particles: ParticleSlices::default(),
            palette: &[],
            foam: &[],
            sprites: &[],
            hud: Hud::default(),
            camera: Camera::whole_map(walls.width, walls.height),
            alpha: 1.0,
            time: 0.0,
            egui: None,
            overlay: &[],
            draft: false,
        }
    }
}
