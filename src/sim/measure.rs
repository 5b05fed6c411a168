//! Measurements of a world's state for the hard cases and the benchmark (NUMERICS "Tunnelling
//! and stacking": rms speed at rest, minimum pair distance, penetration into walls, energy).
//! Read-only; sums in f64 in slot order; used by tests and `bench.rs`, never by the step.

use super::material::Phase;
use super::world::ParticleWorld;
use crate::field::Rect;
use glam::Vec2;

impl ParticleWorld {
    /// Indices of free (integrated) particles.
    fn free(&self) -> impl Iterator<Item = usize> + '_ {
        let p = &self.state.particles;
        (0..p.len()).filter(|&i| !self.table.get(p.material[i]).rigid)
    }

    /// Velocity of slot `i` in px per tick.
    pub fn velocity_per_tick(&self, i: usize) -> Vec2 {
        self.state.particles.vel[i] * (self.config.tick_dt() / self.state.dt_prev)
    }

    /// Root-mean-square speed of free particles, in particle diameters per tick.
    pub fn rms_speed(&self) -> f64 {
        let (mut sum, mut n) = (0.0f64, 0usize);
        for i in self.free() {
            let d = 2.0 * self.table.get(self.state.particles.material[i]).radius;
            sum += ((self.velocity_per_tick(i).length() / d) as f64).powi(2);
            n += 1;
        }
        if n == 0 { 0.0 } else { (sum / n as f64).sqrt() }
    }

    /// Largest speed of a free particle, px per substep.
    pub fn max_step_length(&self) -> f32 {
        self.free().map(|i| self.state.particles.vel[i].length()).fold(0.0, f32::max)
    }

    /// Smallest centre distance between two non-interactor particles, in diameters of the pair.
    pub fn min_pair_distance(&self) -> f32 {
        let p = &self.state.particles;
        let cell = 8.0f32;
        let key = |v: Vec2| ((v.x / cell).floor() as i64, (v.y / cell).floor() as i64);
        let mut ids: Vec<(i64, i64, usize)> = (0..p.len())
            .filter(|&i| self.table.get(p.material[i]).phase != Phase::Interactor)
            .map(|i| {
                let (x, y) = key(p.pos[i]);
                (y, x, i)
            })
            .collect();
        ids.sort_unstable();
        let range = |y: i64, x0: i64, x1: i64| {
            let lo = ids.partition_point(|e| (e.0, e.1) < (y, x0));
            let hi = ids.partition_point(|e| (e.0, e.1) <= (y, x1));
            lo..hi
        };
        let mut best = f32::INFINITY;
        for (a, &(y, x, i)) in ids.iter().enumerate() {
            let ri = self.table.get(p.material[i]).radius;
            // Later entries of this cell and the next, then the three cells of the next row.
            let same = range(y, x, x + 1);
            for &(_, _, j) in
                ids[(a + 1).max(same.start)..same.end].iter().chain(&ids[range(y + 1, x - 1, x + 1)])
            {
                let rj = self.table.get(p.material[j]).radius;
                best = best.min(p.pos[i].distance(p.pos[j]) / (ri + rj));
            }
        }
        best
    }

    /// Deepest overlap of a particle with the walls (px).
    pub fn max_wall_penetration(&self) -> f32 {
        let p = &self.state.particles;
        self.free()
            .filter_map(|i| self.field.push_out(p.pos[i], self.table.get(p.material[i]).radius))
            .map(|po| po.depth)
            .fold(0.0, f32::max)
    }

    /// Kinetic + potential energy of free particles (potential measured from y = 0 down).
    pub fn mechanical_energy(&self) -> f64 {
        let p = &self.state.particles;
        let dt = self.state.dt_prev as f64;
        self.free()
            .map(|i| {
                let m = self.table.get(p.material[i]);
                let v = p.vel[i].as_dvec2() / dt;
                let g = (self.config.gravity * m.gravity_scale).as_dvec2();
                m.mass as f64 * (0.5 * v.length_squared() - g.dot(p.pos[i].as_dvec2()))
            })
            .sum()
    }

    /// Sum of mass x enthalpy over non-interactor particles.
    pub fn total_heat(&self) -> f64 {
        let p = &self.state.particles;
        (0..p.len())
            .filter(|&i| self.table.get(p.material[i]).phase != Phase::Interactor)
            .map(|i| self.table.get(p.material[i]).mass as f64 * p.enthalpy[i] as f64)
            .sum()
    }

    /// How high the fluid in `interior` stands above its floor (px): the median over columns
    /// two diameters wide of the top of each column's highest particle (one stray particle
    /// does not count).
    pub fn fluid_height(&self, interior: Rect) -> f32 {
        let p = &self.state.particles;
        let bin = 8.0;
        let bins = ((interior.x1 - interior.x0) as f32 / bin).ceil().max(1.0) as usize;
        let mut top = vec![f32::INFINITY; bins];
        for i in self.free() {
            let r = self.table.get(p.material[i]).radius;
            let k = ((p.pos[i].x - interior.x0 as f32) / bin).floor();
            if k >= 0.0 && (k as usize) < bins {
                top[k as usize] = top[k as usize].min(p.pos[i].y - r);
            }
        }
        let mut tops: Vec<f32> = top.into_iter().filter(|t| t.is_finite()).collect();
        if tops.is_empty() {
            return 0.0;
        }
        tops.sort_by(f32::total_cmp);
        interior.y1 as f32 - tops[tops.len() / 2]
    }

    /// Smallest and largest temperature of non-interactor particles.
    pub fn temperature_range(&self) -> (f32, f32) {
        let p = &self.state.particles;
        (0..p.len())
            .filter(|&i| self.table.get(p.material[i]).phase != Phase::Interactor)
            .fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), i| {
                (lo.min(p.temperature[i]), hi.max(p.temperature[i]))
            })
    }
}

/// Where every particle was, by handle (for measuring motion over ticks).
pub struct Snapshot(Vec<(super::Handle, Vec2)>);

impl ParticleWorld {
    pub fn snapshot(&self) -> Snapshot {
        Snapshot(
            (0..self.len())
                .filter_map(|i| self.handle_at(i).map(|h| (h, self.state.particles.pos[i])))
                .collect(),
        )
    }

    /// Root-mean-square distance moved since `before` by the particles still alive, in
    /// diameters per tick over `ticks` ticks (motion actually made, not the stored velocity).
    pub fn rms_motion_since(&self, before: &Snapshot, ticks: u32) -> f64 {
        let (mut sum, mut n) = (0.0f64, 0usize);
        for (h, p) in &before.0 {
            if let Some(s) = self.slot(*h) {
                let d = 2.0 * self.table.get(self.state.particles.material[s]).radius;
                sum += ((self.state.particles.pos[s].distance(*p) / d / ticks.max(1) as f32) as f64).powi(2);
                n += 1;
            }
        }
        if n == 0 { 0.0 } else { (sum / n as f64).sqrt() }
    }
}
