//! Simulation settings: the fixed tick, substeps and the accuracy knobs of the repulsion model.
//! Defaults are the values that pass the hard cases (NUMERICS "Tunnelling and stacking": 4
//! substeps with pair damping hold 100 layers; displacement per substep below the radius).

use glam::Vec2;
use serde::Serialize;

/// The one switch between serial and parallel execution of every per-particle loop. Both give
/// bit-identical results: loops gather into their own slot in fixed-size chunks.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Parallelism {
    Serial,
    /// Rayon (the current pool; wrap calls in `ThreadPool::install` to choose the threads).
    Rayon {
        chunk: usize,
    },
}

impl Parallelism {
    pub const DEFAULT_CHUNK: usize = 1024;
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SimConfig {
    /// Ticks per second (the game runs a fixed 60 Hz tick).
    pub tick_hz: f32,
    /// Integration substeps per tick.
    pub substeps: u32,
    /// px/s², +y is down.
    pub gravity: Vec2,
    /// Fraction of a pair's overlap removed per substep (per-pair strength multiplies it).
    /// Explicit Verlet on a hex packing is stable while about 6 stiffness + 12 damping < 4.
    pub stiffness: f32,
    /// Fraction of the relative normal velocity of a touching pair removed per substep. Well
    /// inside the bound above on purpose: at 0.1 some 100-layer columns (19 wide) never came
    /// to rest but kept a steady oscillation of 1e-2 diameters per tick; at 0.08, with the bias
    /// dead band, every width tried from 14 to 30 settled.
    pub pair_damping: f32,
    /// Fraction of the relative tangential velocity of a touching pair removed per substep
    /// (viscosity; damps the shear modes of resting piles).
    pub pair_viscosity: f32,
    /// Desired radius bias = gain x the largest ingression of a neighbour (seed slide
    /// "Maintaining the incompressibility of liquid").
    pub bias_gain: f32,
    /// Largest bias, as a fraction of the particle radius.
    pub bias_max: f32,
    /// Lerp rate toward a larger bias, per second (expansion). Slow on purpose: the bias
    /// couples neighbouring pairs (a non-conservative force), and a fast bias pumps energy
    /// into the slow modes of a deep column (measured: rates above about 0.25/s boil it).
    pub bias_expand: f32,
    /// Lerp rate toward a smaller bias, per second; the seed: about 4x the expansion rate.
    pub bias_contract: f32,
    /// Dead band of the bias lerp, as a fraction of the particle radius: within it of its
    /// target the bias stays put. Without it the bias and the overlaps it sets chase each
    /// other (a larger bias pushes the pair apart, which lowers its target), a cycle that kept
    /// the 100-layer column slipping for good at most widths (tests/stability.rs).
    pub bias_band: f32,
    /// Largest displacement per substep as a fraction of the particle radius (< 1: no tunnel
    /// through 1-px walls, NUMERICS).
    pub max_step: f32,
    /// Velocity change in one substep (px/s) of a liquid particle that emits a foam event.
    pub foam_threshold: f32,
    /// Temperature the non-conservative `ambient_cooling` of a material pulls toward.
    pub ambient_temperature: f32,
    /// Ticks a particle must stay below `still_speed` before it sleeps (sleep.rs); 0: never.
    pub sleep_after: u8,
    /// Speed (px/s) below which a particle counts as still.
    pub still_speed: f32,
    /// Relative speed (px/s) of a touching neighbour that wakes a sleeping particle; a slower
    /// touch is held as a settled pile holds it. Well above gravity's pull on a woken particle
    /// in one substep (1.25 px/s), so a hit wakes what it reaches and not a chain behind it.
    pub wake_speed: f32,
    pub parallelism: Parallelism,
}

impl Default for SimConfig {
    fn default() -> Self {
        SimConfig {
            tick_hz: 60.0,
            substeps: 4,
            gravity: Vec2::new(0.0, 300.0),
            stiffness: 0.25,
            pair_damping: 0.08,
            pair_viscosity: 0.05,
            bias_gain: 0.5,
            bias_max: 0.5,
            bias_expand: 0.12,
            bias_contract: 0.48,
            bias_band: 0.03,
            max_step: 0.9,
            foam_threshold: 90.0,
            ambient_temperature: 20.0,
            sleep_after: 30,
            still_speed: 0.25,
            wake_speed: 12.0,
            parallelism: Parallelism::Rayon { chunk: Parallelism::DEFAULT_CHUNK },
        }
    }
}

impl SimConfig {
    pub fn serial() -> Self {
        SimConfig { parallelism: Parallelism::Serial, ..Self::default() }
    }

    pub fn tick_dt(&self) -> f32 {
        1.0 / self.tick_hz
    }

    /// The largest speed a particle can have (px/s): `max_step` radii per substep.
    pub fn max_speed(&self, radius: f32) -> f32 {
        self.max_step * radius * self.tick_hz * self.substeps as f32
    }
}
