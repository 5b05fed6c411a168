//! `crate::audio`: game sound with kira 0.12. Events from the simulation and the game (magma
//! meeting water, splashes, missiles, explosions, rescues, overheating, death) are aggregated
//! per tick ([`mix`]), played from sounds synthesised in code ([`synth`]) through the sound card
//! or, headless, kira's mock backend ([`player`]).
//!
//! Source: the events of the PixelJunk Shooter GDC 2010 talk's game; kira 0.12's API as
//! recorded in `../shared/notes/STACK.md` (mock backend fallback when cpal has no device).

pub mod mix;
pub mod player;
pub mod synth;

pub use mix::{Cue, SoundEvent};
pub use player::{Audio, AudioMode, MAX_VOICES};
pub use synth::SoundId;
