//! magmaflow: a 2D cave-rescue shooter whose world is particles, after the GDC 2010 talk on
//! PixelJunk Shooter's fluid and particle physics.
//!
//! Dependencies point one way: `app`/`main` → `front` → `game`, `render`, `input`, `audio` → `sim`,
//! `field`, `level`; `editor` → `level`; `field` imports only `rng`; `files` and `rng` import nothing of the project.

pub mod app;
pub mod audio;
pub mod editor;
pub mod field;
pub mod files;
pub mod front;
pub mod game;
pub mod input;
pub mod level;
pub mod plot;
pub mod render;
pub mod replay;
pub mod rng;
pub mod sim;
