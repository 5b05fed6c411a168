//! Rendering with wgpu: the GPU context and the passes. Gameplay never depends on it.

mod gpu;
mod preview;

pub use gpu::{Gpu, RenderError};
pub use preview::{PreviewFrame, PreviewPass};
