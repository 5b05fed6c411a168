//! The particle world (DESIGN.md "The particle step", after the GDC 2010 PixelJunk Shooter
//! talk, Episode 1): a structure-of-arrays store of particles of many materials, a cell grid,
//! and the stages of the step — grid, contact, heat, integrate, react, compact, events — plus
//! materials loaded from `assets/materials.ron`, named scenes and a benchmark.
//! Imports only `crate::field` and `crate::files`; no ECS, no GPU.

pub mod bench;
pub mod bench_physics;
mod blast;
mod compact;
pub mod config;
mod contact;
mod counting_sort;
mod emitter;
pub mod events;
mod grid;
mod halfshell;
mod hash;
mod heat;
mod integrate;
pub mod interactor;
mod lanes;
pub mod material;
mod material_load;
mod material_subset;
mod measure;
mod near4;
mod par;
mod react;
pub mod scenes;
mod sleep;
pub mod stage;
mod state;
mod step;
pub mod store;
mod thermo;
mod validate;
mod world;

pub use config::{Parallelism, SimConfig};
pub use emitter::{Emitter, emit_all};
pub use events::{Explosion, Foam, TickEvents};
pub use interactor::{InteractorContacts, MaterialCount};
pub use material::{Explosive, Material, MaterialId, MaterialTable, Phase, Reaction, Transition};
pub use material_load::MaterialError;
pub use material_subset::MaterialSet;
pub use stage::{Stage, StageTimes};
pub use state::{MAX_STATE_PARTICLES, PartDiff, SimState, StateError};
pub use store::{BYTES_PER_PARTICLE, Handle};
pub use validate::{MAX_WALL_PENETRATION, Violation};
pub use world::{Melted, ParticleWorld, SpawnError};
