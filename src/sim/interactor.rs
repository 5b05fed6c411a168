//! Interactors (seed: "One other (mis)use of the particle system"): characters, missiles and
//! so on are surrounded by dummy particles; whatever touches them is recorded here and becomes
//! the game's collision events, so there is no second collision system. An interactor is a
//! pinned particle of the `Interactor` material whose radius is its own (stored as the bias
//! over the material radius); the game moves it each tick and the step sweeps it from its old
//! to its new position over the substeps. Its heat gauge measures, it does not take heat from
//! the fluid: `heat` sums `k w (T_j - T_interactor) dt` over the contacts of every substep.

use super::grid::Grid;
use super::material::{MAX_MATERIALS, MaterialId, MaterialTable, Phase};
use super::store::{Handle, Particles};
use glam::Vec2;
use serde::{Deserialize, Serialize};

/// Particles of one material touching an interactor.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MaterialCount {
    pub material: MaterialId,
    /// Largest number touching at once during the tick.
    pub count: u32,
}

/// What touched an interactor during the last tick.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct InteractorContacts {
    pub touched: Vec<MaterialCount>,
    /// Heat received (positive when touching hotter particles).
    pub heat: f32,
    /// Other interactors it touched (their handle indices, ascending): how entities meet.
    pub interactors: Vec<u32>,
    /// The particles' push back on it over the tick: the momentum (mass px/s) the contacts gave
    /// the particles, reversed; what moves an entity with the fluid (two-way coupling).
    pub push: Vec2,
}

impl InteractorContacts {
    pub fn count(&self, m: MaterialId) -> u32 {
        self.touched.iter().find(|c| c.material == m).map_or(0, |c| c.count)
    }
}

/// Other interactors one interactor can report touching in a tick.
const MAX_TOUCHING: usize = 16;

#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
struct Acc {
    counts: [u32; MAX_MATERIALS],
    heat: f32,
    push: Vec2,
    /// Handle indices of the interactors touched, the first `n_touching` ascending.
    touching: [u32; MAX_TOUCHING],
    n_touching: u8,
}

impl Acc {
    const EMPTY: Acc = Acc {
        counts: [0; MAX_MATERIALS],
        heat: 0.0,
        push: Vec2::ZERO,
        touching: [0; MAX_TOUCHING],
        n_touching: 0,
    };

    /// Notes another interactor touched (kept sorted, each once, the first 16).
    fn touch(&mut self, index: u32) {
        let n = self.n_touching as usize;
        let at = self.touching[..n].partition_point(|&i| i < index);
        if (at < n && self.touching[at] == index) || n == MAX_TOUCHING {
            return;
        }
        self.touching.copy_within(at..n, at + 1);
        self.touching[at] = index;
        self.n_touching += 1;
    }
}

/// The live interactors (by handle index, ascending) and their per-tick contact sums.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct Interactors {
    list: Vec<(u32, Acc)>,
}

impl Interactors {
    pub fn add(&mut self, h: Handle) {
        let acc = Acc::EMPTY;
        let at = self.list.partition_point(|(i, _)| *i < h.index());
        self.list.insert(at, (h.index(), acc));
    }

    pub fn remove(&mut self, h: Handle) {
        self.list.retain(|(i, _)| *i != h.index());
    }

    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    /// Largest interactor radius.
    pub fn max_radius(&self, p: &Particles, table: &MaterialTable) -> f32 {
        let radius = |&(i, _): &(u32, Acc)| {
            let s = p.handles.slot_of_index(i);
            table.get(p.material[s]).radius + p.bias[s]
        };
        self.list.iter().map(radius).fold(0.0, f32::max)
    }

    /// Checks a read-back list: ascending, each a live particle of the interactor phase.
    pub(crate) fn check(&self, p: &Particles, table: &MaterialTable) -> Result<(), String> {
        if !self.list.windows(2).all(|w| w[0].0 < w[1].0) {
            return Err("the interactor list is not in handle order".into());
        }
        for (index, _) in &self.list {
            let live =
                p.handles.index_slot(*index).filter(|&s| table.get(p.material[s]).phase == Phase::Interactor);
            if live.is_none() {
                return Err(format!("interactor {index} is not a live interactor particle"));
            }
        }
        Ok(())
    }

    pub fn begin_tick(&mut self) {
        for (_, a) in &mut self.list {
            *a = Acc::EMPTY;
        }
    }

    /// Adds this substep's contacts of every interactor, and `reactions` (the contact stage's,
    /// in list order) as momentum.
    pub fn record(
        &mut self,
        p: &Particles,
        grid: &Grid,
        table: &MaterialTable,
        reactions: &[Vec2],
        (dt, bias_max): (f32, f32),
    ) {
        let widest = self.max_radius(p, table);
        for ((index, acc), reaction) in self.list.iter_mut().zip(reactions) {
            acc.push += *reaction / dt;
            let k = grid.inv[p.handles.slot_of_index(*index)] as usize;
            let (hi, size) = (grid.hot(k), grid.cold[k].core);
            let own = table.get(MaterialId(grid.cold[k].mat));
            let mut counts = [0u32; MAX_MATERIALS];
            let at = Vec2::new(hi.x, hi.y);
            for (a, b) in grid.rows_around(at, size + grid.cut_radius().max(widest)) {
                for (j, c) in (a..b).zip(&grid.cold[a..b]) {
                    let h = grid.hot(j);
                    let other = table.get(MaterialId(c.mat));
                    let d = Vec2::new(h.x, h.y).distance(at);
                    if other.phase == Phase::Interactor {
                        let them = p.handle[grid.perm[j] as usize];
                        if them != *index && d < size + c.core {
                            acc.touch(them);
                        }
                        continue;
                    }
                    let touching = d < size + h.radius;
                    if !touching {
                        continue;
                    }
                    counts[c.mat as usize] += 1;
                    let (ka, kb) = (own.conductivity, other.conductivity);
                    if ka > 0.0 && kb > 0.0 {
                        // (The grid holds reaches and temperatures on heat substeps only.)
                        let tj = p.temperature[grid.perm[j] as usize];
                        let w = 1.0 - d / (size + other.radius * (1.0 + bias_max));
                        acc.heat += 2.0 * ka * kb / (ka + kb) * w * (tj - own.temperature) * dt;
                    }
                }
            }
            for (c, n) in acc.counts.iter_mut().zip(counts) {
                *c = (*c).max(n);
            }
        }
    }

    /// The sorted indices of the interactors in `grid`, in handle order.
    pub(crate) fn sorted(&self, p: &Particles, grid: &Grid) -> Vec<usize> {
        self.list.iter().map(|(index, _)| grid.inv[p.handles.slot_of_index(*index)] as usize).collect()
    }

    pub fn contacts(&self, h: Handle) -> InteractorContacts {
        let Some((_, acc)) = self.list.iter().find(|(i, _)| *i == h.index()) else {
            return InteractorContacts::default();
        };
        let touched = (0..MAX_MATERIALS)
            .filter(|&m| acc.counts[m] > 0)
            .map(|m| MaterialCount { material: MaterialId(m as u8), count: acc.counts[m] })
            .collect();
        let interactors = acc.touching[..acc.n_touching as usize].to_vec();
        InteractorContacts { touched, heat: acc.heat, interactors, push: acc.push }
    }
}
