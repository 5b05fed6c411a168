//! `crate::render`: the fluid renderer, a small wgpu 30 render graph after the GDC 2010
//! PixelJunk Shooter talk, Episode 2 "Rendering".
//!
//! The app fills a plain-data [`FrameScene`] (walls bitmap, particle slices, palette, foam
//! events, sprites, HUD values, camera, interpolation alpha, optional egui output) and calls
//! [`Renderer::render`] with a surface view, or [`Renderer::render_to_rgba`] headless. Passes:
//! walls -> splat (one typed-sector vertex array into low-res solid/liquid/gas buffers) ->
//! image_lag -> blur_* -> flow -> foam -> refraction -> composite (bilinear upscale, smoothstep
//! surface AA and tint) -> present -> sprites -> hud -> overlay -> egui (or, for the editor's
//! draft look, draft in place of walls to present); only the passes the frame needs run.

pub mod bench;
pub mod fullscreen;
pub mod gpu;
pub mod graph;
pub mod instanced;
pub mod passes;
pub mod renderer;
pub mod resources;
pub mod retained;
pub mod scene;
pub mod sectors;
pub mod settings;
pub mod synthetic;

pub use gpu::{Gpu, RenderError};
pub use graph::{FrameTimings, GraphStats, RenderGraph, TimingMode};
pub use renderer::{HEADLESS_FORMAT, Renderer, read_png, write_png};
pub use scene::{
    Camera, EguiLayer, FoamEvent, FrameScene, Hud, MaterialLook, OverlayVertex, ParticleSlices, Phase,
    Sprite, SpriteKind, WallImage,
};
pub use settings::{Needs, RenderSettings};
