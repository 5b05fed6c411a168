//! The validation mode: the particle state's invariants checked after each stage of the step
//! (`magmaflow play --headless --validate`, `replay --validate`; always on in debug builds, so
//! every test checks them). The first broken one is kept, naming the tick, the stage, the
//! particle and the value; a debug build stops there.

use super::material::Phase;
use super::stage::Stage;
use super::store::flag;
use super::world::ParticleWorld;
use std::fmt;

/// Deepest a free particle may be inside a wall after the integrate stage's push-out (px): a
/// tenth of the smallest radius in use.
pub const MAX_WALL_PENETRATION: f32 = 0.2;

/// An invariant found broken.
#[derive(Clone, Debug, PartialEq)]
pub struct Violation {
    pub tick: u64,
    pub stage: Stage,
    pub what: String,
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "tick {}, after the {} stage: {}", self.tick, self.stage.name(), self.what)
    }
}

impl std::error::Error for Violation {}

impl ParticleWorld {
    /// Turns the checks on or off; turned on here, a broken invariant is kept for
    /// `violation` rather than stopping a debug build (which checks, and stops, by default).
    pub fn set_validation(&mut self, on: bool) {
        self.validation = Validation { on, stops: false, first: None };
    }

    /// The first invariant found broken since validation was turned on.
    pub fn violation(&self) -> Option<&Violation> {
        self.validation.first.as_ref()
    }

    /// Checks what must hold after `stage`, keeping the first problem (a debug build panics).
    pub(super) fn validate_after(&mut self, stage: Stage) {
        if !self.validation.on || self.validation.first.is_some() {
            return;
        }
        if let Err(what) = self.check(stage) {
            let v = Violation { tick: self.state.tick, stage, what };
            if self.validation.stops {
                panic!("particle state invalid: {v}");
            }
            self.validation.first = Some(v);
        }
    }

    fn check(&self, stage: Stage) -> Result<(), String> {
        match stage {
            // Where the walls and the map's edge have pushed every particle out (a spawn may
            // start anywhere).
            Stage::Integrate => {
                self.state.particles.check()?;
                self.state.check_inside_map(&self.table)?;
                self.check_clear_of_walls()
            }
            // The tick's deletions done: the whole state as a restored snapshot is checked
            // (arrays, handles, finite values, inside the map, counts).
            Stage::Compact => self.state.validate(&self.table).map_err(|e| e.0),
            // Arrays of one length, handles pointing back, the free list whole.
            _ => self.state.particles.check(),
        }
    }

    /// Free particles (not rigid, not interactors) are out of the walls, but for the push-out's
    /// tolerance.
    fn check_clear_of_walls(&self) -> Result<(), String> {
        let p = &self.state.particles;
        for i in 0..p.len() {
            let m = self.table.get(p.material[i]);
            if m.rigid
                || m.phase == Phase::Interactor
                || p.flags[i] & flag::DEAD != 0
                || !p.pos[i].is_finite()
            {
                continue;
            }
            if let Some(po) = self.field.push_out(p.pos[i], m.radius)
                && po.depth > MAX_WALL_PENETRATION
            {
                let (pos, depth) = (p.pos[i], po.depth);
                return Err(format!("particle {i} ({}) at {pos} is {depth} px inside a wall", m.name));
            }
        }
        Ok(())
    }
}

/// Whether validation is on, whether a problem stops the program, and the first one found.
#[derive(Clone, Debug)]
pub(crate) struct Validation {
    pub on: bool,
    pub stops: bool,
    pub first: Option<Violation>,
}

impl Default for Validation {
    fn default() -> Self {
        Validation { on: cfg!(debug_assertions), stops: cfg!(debug_assertions), first: None }
    }
}

#[cfg(test)]
mod tests {
    use crate::sim::scenes;
    use crate::sim::stage::Stage;

    #[test]
    fn a_clean_run_is_valid_and_a_broken_state_is_named_at_its_stage() {
        let mut s = scenes::mixing(2000);
        s.world.set_validation(true);
        for _ in 0..30 {
            s.world.step();
        }
        assert_eq!(s.world.violation(), None, "every material mixing for 30 ticks is valid");
        // A count that no longer matches the particles (in a still column, where nothing
        // recounts them): found after the compact stage.
        let mut s = scenes::column(10, 10);
        s.world.set_validation(true);
        for _ in 0..30 {
            s.world.step();
        }
        s.world.state.counts[0] += 1;
        s.world.step();
        let v = s.world.violation().expect("the count is found").clone();
        assert_eq!((v.tick, v.stage), (30, Stage::Compact), "{v}");
        assert!(v.what.contains("water particles counted as"), "{v}");
        s.world.step();
        assert_eq!(s.world.violation(), Some(&v), "the first violation is the one kept");
        // A handle pointing at another slot: found after the first stage.
        let mut s = scenes::mixing(500);
        s.world.set_validation(true);
        s.world.state.particles.handle.swap(3, 4);
        s.world.step();
        let v = s.world.violation().expect("the handle is found");
        assert_eq!((v.tick, v.stage), (0, Stage::Grid), "{v}");
        assert!(v.what.contains("does not point back"), "{v}");
    }
}
