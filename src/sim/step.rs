//! One tick of the particle world, as the pipeline of the seed's job chain (collision and
//! repulsion, Verlet update, deletion, grid; DESIGN.md "The particle step"):
//! per substep grid -> contact -> integrate -> react, with heat after contact in the last
//! substep only (one exchange over the whole tick), then compact -> sleep -> events once per
//! tick, each under its own timer. Only what the scene needs runs (no heat pass without a
//! temperature spread among conducting materials, no reaction pass without a reactive pair).

use super::compact;
use super::config::Parallelism;
use super::contact::ContactParams;
use super::grid::{self, GridInput};
use super::heat::HeatParams;
use super::integrate::{self, IntegrateParams};
use super::material::{MAX_MATERIALS, Phase};
use super::react::ReactParams;
use super::sleep::{self, RestParams};
use super::stage::Stage;
use super::world::ParticleWorld;
use std::time::Instant;

/// Ticks between reorders of the particle arrays into cell order (the other substeps sort an
/// index permutation only). Particles move less than a cell per substep, so the arrays stay
/// nearly in cell order for a few ticks: reordering every fourth tick took the grid stage from
/// 1.30 to 0.91 ms a frame on the 32,768-particle column at 2 threads (interleaved runs of
/// `bench sim --quick`), and every eighth tick gained nothing more.
const REORDER_TICKS: u64 = 4;

impl ParticleWorld {
    /// Runs one 1/60 s tick (all substeps).
    pub fn step(&mut self) {
        self.step_dt(self.config.tick_dt());
    }

    /// Runs one tick of length `tick_dt` (variable steps use the Verlet dt correction).
    pub fn step_dt(&mut self, tick_dt: f32) {
        // On rayon, the whole tick runs on a worker of the pool: called from outside it, the
        // calling thread would sleep through every parallel stage while the workers spin
        // between them, three threads on two cores.
        if matches!(self.config.parallelism, Parallelism::Rayon { .. })
            && rayon::current_thread_index().is_none()
        {
            rayon::scope(|_| self.run_tick(tick_dt));
        } else {
            self.run_tick(tick_dt);
        }
    }

    fn run_tick(&mut self, tick_dt: f32) {
        self.times.clear();
        self.field_time = std::time::Duration::ZERO;
        self.begin_tick();
        let substeps = self.config.substeps.max(1);
        let dt = tick_dt / substeps as f32;
        let heat = self.needs_heat();
        let react = self.react_plan(dt, heat);
        for s in 0..substeps {
            // Heat moves slowly next to the contact forces, and the exchange is stable at any
            // step (its rate clamp): one exchange per tick, over the tick, in the last substep.
            let heat_now = heat && s + 1 == substeps;
            let reorder = s == 0 && self.state.tick.is_multiple_of(REORDER_TICKS);
            self.timed(Stage::Grid, |w| w.grid_pass(s, substeps, reorder, heat_now));
            self.timed(Stage::Contact, |w| w.contact_pass(dt, heat_now, react.reactions));
            if heat_now {
                self.timed(Stage::Heat, |w| w.heat_pass(tick_dt));
            }
            self.timed(Stage::Integrate, |w| w.integrate_pass(dt));
            if react.any() {
                self.timed(Stage::React, |w| w.react_pass(&react));
            }
            self.state.dt_prev = dt;
        }
        self.timed(Stage::Compact, |w| w.compact_pass());
        self.timed(Stage::Compact, |w| w.sleep_pass(dt));
        self.timed(Stage::Events, |w| w.events_pass());
        self.state.thermal_dirty = heat;
        self.state.tick += 1;
    }

    fn timed(&mut self, stage: Stage, f: impl FnOnce(&mut Self)) {
        let start = Instant::now();
        f(self);
        self.times.add(stage, start.elapsed());
        self.validate_after(stage);
    }

    fn begin_tick(&mut self) {
        self.state.particles.impact.iter_mut().for_each(|x| *x = 0.0);
        self.state.interactors.begin_tick();
        self.state.events.begin_tick(self.table.reactions().len());
    }

    fn present(&self) -> impl Iterator<Item = &super::Material> + '_ {
        self.table.iter().filter(|(id, _)| self.state.counts[id.index()] > 0).map(|(_, m)| m)
    }

    /// Heat runs when conducting materials are present with a temperature spread, or a material
    /// that cools toward ambient is present.
    fn needs_heat(&self) -> bool {
        if self.present().any(|m| m.ambient_cooling > 0.0) {
            return true;
        }
        if !self.present().any(|m| m.conductivity > 0.0 && m.phase != Phase::Interactor) {
            return false;
        }
        // Any temperature unlike the first non-interactor's is a spread (one pass that stops
        // early, instead of a min/max over every particle). A scene at one temperature has
        // none, and finds out in a branch-free pass over the temperatures, in vector code
        // (the pass below branches per particle and stops only at a spread).
        let temps = &self.state.particles.temperature;
        if let Some(&t0) = temps.first()
            && temps.chunks(256).all(|c| c.iter().fold(true, |same, &t| same & (t == t0)))
        {
            return false;
        }
        let mut interactor = [false; MAX_MATERIALS];
        for (id, m) in self.table.iter() {
            interactor[id.index()] = m.phase == Phase::Interactor;
        }
        let p = &self.state.particles;
        let mut temps =
            p.temperature.iter().zip(&p.material).filter(|(_, m)| !interactor[m.index() % MAX_MATERIALS]);
        match temps.next() {
            Some((t0, _)) => temps.any(|(t, _)| t != t0),
            None => false,
        }
    }

    fn react_plan(&self, dt: f32, heat: bool) -> ReactParams {
        let present = |id: super::MaterialId| self.state.counts[id.index()] > 0;
        ReactParams {
            dt,
            phases: self.state.thermal_dirty || heat,
            reactions: self.table.reactions().iter().any(|r| present(r.a) && present(r.b)),
            lifetimes: self.present().any(|m| m.lifetime.is_some()),
            explosives: self.present().any(|m| m.explosive.is_some()),
            par: self.config.parallelism,
        }
    }

    /// The grid of a substep; `by_reach`: its pairs are tested by reach (heat), else by contact
    /// radius, which allows smaller cells.
    pub(super) fn grid_pass(&mut self, substep: u32, substeps: u32, reorder: bool, by_reach: bool) {
        let (bias_max, par) = (self.config.bias_max, self.config.parallelism);
        let (fluid, bounds) = if by_reach {
            let reach = self
                .present()
                .filter(|m| m.phase != Phase::Interactor)
                .map(|m| m.radius * (1.0 + bias_max))
                .fold(0.0, f32::max);
            (reach, grid::bounds(&self.state.particles, par))
        } else {
            grid::contact_extent(&self.state.particles, &self.table, par)
        };
        let input = GridInput {
            table: &self.table,
            width: self.state.walls.width() as f32,
            height: self.state.walls.height() as f32,
            // Interactors have a pass of their own (contact.rs): the cells fit the rest, unless
            // nothing else is there.
            bounds,
            cut_radius: if fluid > 0.0 {
                fluid
            } else {
                self.state.interactors.max_radius(&self.state.particles, &self.table)
            },
            bias_max,
            interactor_t: (substep + 1) as f32 / substeps as f32,
            substeps,
            reorder,
            sleep_after: self.config.sleep_after,
            sleepers: self.state.sleepers,
            heat_terms: by_reach,
            par: self.config.parallelism,
        };
        self.grid.build(&mut self.state.particles, &input);
    }

    fn contact_pass(&mut self, dt: f32, heat: bool, touched: bool) {
        let c = &self.config;
        let params = ContactParams {
            stiffness: c.stiffness,
            damping: c.pair_damping,
            viscosity: c.pair_viscosity,
            heat,
            touched,
            sleepers: self.state.sleepers > 0,
            wake_step2: (c.wake_speed * dt).powi(2),
            par: c.parallelism,
        };
        self.contacts.run(&self.grid, &self.table, &params);
        if !self.state.interactors.is_empty() {
            let sorted = self.state.interactors.sorted(&self.state.particles, &self.grid);
            self.contacts.interactor_pairs(&self.grid, &sorted, &params);
            let (p, reactions) = (&self.state.particles, &self.contacts.reactions);
            self.state.interactors.record(p, &self.grid, &self.table, reactions, (dt, c.bias_max));
        }
    }

    fn heat_pass(&mut self, dt: f32) {
        let hp = HeatParams { dt, ambient: self.config.ambient_temperature, par: self.config.parallelism };
        self.heat.run(&self.grid, &self.contacts.sums, &self.table, &mut self.state.particles, &hp);
    }

    fn integrate_pass(&mut self, dt: f32) {
        let ip = IntegrateParams {
            dt,
            dt_prev: self.state.dt_prev,
            config: &self.config,
            field: &self.field,
            tiles: &self.tiles,
            sleepers: self.state.sleepers > 0,
            par: self.config.parallelism,
        };
        integrate::run(&mut self.state.particles, &self.grid.inv, &self.contacts.sums, &self.table, &ip);
    }

    fn react_pass(&mut self, rp: &ReactParams) {
        self.react.run(
            &mut self.state.particles,
            &self.grid.inv,
            &self.contacts.sums,
            &self.table,
            rp,
            &mut self.react_out,
        );
        self.state.events.add_react(&mut self.react_out);
    }

    fn compact_pass(&mut self) {
        // Interactors end the tick at rest unless the game moves them again (a pass over every
        // particle, so only where some are present).
        if self.present().any(|m| m.phase == Phase::Interactor) {
            for (i, m) in self.state.particles.material.iter().enumerate() {
                if self.table.get(*m).phase == Phase::Interactor {
                    self.state.particles.vel[i] = glam::Vec2::ZERO;
                }
            }
        }
        // A value that stops being finite stays so, and the grid of the last substep saw it:
        // only then is there anything to look for.
        if self.grid.nonfinite > 0 {
            self.state.removed_nonfinite +=
                compact::flag_nonfinite(&mut self.state.particles, self.config.parallelism);
        }
        let dead = compact::compact(&mut self.state.particles);
        let events = &self.state.events;
        let changed = events.phase_changes > 0 || events.reactions.iter().any(|&c| c > 0);
        if dead > 0 || changed || !events.explosions.is_empty() {
            compact::recount(&self.state.particles, &mut self.state.counts);
        }
    }

    /// Counts still ticks; settled particles fall asleep (sleep.rs).
    fn sleep_pass(&mut self, dt: f32) {
        let mut present = [false; MAX_MATERIALS];
        for (id, _) in self.table.iter() {
            present[id.index()] = self.state.counts[id.index()] > 0;
        }
        let may_sleep = sleep::may_sleep(&self.table, &present);
        let rp = RestParams {
            sleep_after: self.config.sleep_after,
            still_step2: (self.config.still_speed * dt).powi(2),
            par: self.config.parallelism,
        };
        self.state.sleepers = sleep::count_rest(&mut self.state.particles, &may_sleep, &rp);
    }

    fn events_pass(&mut self) {
        self.state.events.collect_foam(&self.state.particles, &self.table, self.config.foam_threshold);
    }
}
