//! Grid stage: stable counting sort of the particles by cell, cell size = the largest interaction
//! diameter (NUMERICS "Speed reference": one diameter, not the seed's coarse 44x28 grid, which
//! costs about 5x). At the first substep of a tick the particle arrays themselves are reordered
//! by cell (and the handles repointed); later substeps sort an index permutation only, and the
//! contact stages read a compact, cell-ordered copy of what they need (`Body`), so the three
//! neighbour rows of a particle are contiguous ranges. All of it is deterministic: a stable sort
//! of integer keys.

use super::config::Parallelism;
use super::material::{MaterialTable, Phase};
use super::par::for_chunks;
use super::store::Particles;
use glam::Vec2;

/// What the contact, heat and interactor passes read of a particle, in cell order.
#[derive(Clone, Copy, Debug, Default)]
pub struct Body {
    pub pos: Vec2,
    /// Displacement over the last substep.
    pub vel: Vec2,
    /// Contact radius: material radius + bias.
    pub radius: f32,
    /// Geometric radius (material radius; an interactor's own radius).
    pub core: f32,
    /// Largest radius this particle can have (with the largest bias): heat kernel and search.
    pub reach: f32,
    pub temp: f32,
    /// Handle index: a stable id for tie-breaks.
    pub id: u32,
    pub mat: u8,
    pub pinned: bool,
}

/// Per-substep inputs of the grid build.
pub struct GridInput<'a> {
    pub table: &'a MaterialTable,
    pub width: f32,
    pub height: f32,
    /// Largest `reach` of any particle present.
    pub max_reach: f32,
    pub bias_max: f32,
    /// Where interactors are within their per-tick move (0..1].
    pub interactor_t: f32,
    pub substeps: u32,
    pub reorder: bool,
    pub par: Parallelism,
}

#[derive(Default)]
pub struct Grid {
    pub(crate) cell: f32,
    pub(crate) gw: usize,
    pub(crate) gh: usize,
    /// `start[c]..start[c + 1]`: the sorted indices in cell c.
    pub(crate) start: Vec<u32>,
    /// Sorted index -> slot.
    pub(crate) perm: Vec<u32>,
    /// Slot -> sorted index.
    pub(crate) inv: Vec<u32>,
    /// Cell of each sorted index.
    pub(crate) skey: Vec<u32>,
    pub(crate) bodies: Vec<Body>,
    keys: Vec<u32>,
    cursor: Vec<u32>,
    scratch: Reorder,
}

/// Spare arrays for reordering the store, one per element type (kept between ticks).
#[derive(Default)]
struct Reorder {
    v2: Vec<Vec2>,
    f: Vec<f32>,
    u8s: Vec<u8>,
    u32s: Vec<u32>,
    mats: Vec<super::material::MaterialId>,
}

fn permute<T: Copy + Send + Sync + Default>(
    par: Parallelism,
    data: &mut Vec<T>,
    perm: &[u32],
    spare: &mut Vec<T>,
) {
    spare.clear();
    spare.resize(data.len(), T::default());
    let src: &[T] = data;
    for_chunks(par, spare.as_mut_slice(), |s, out: &mut [T]| {
        for (k, o) in out.iter_mut().enumerate() {
            *o = src[perm[s + k] as usize];
        }
    });
    std::mem::swap(data, spare);
}

impl Grid {
    /// The three neighbour rows of sorted index `k`, as index ranges (empty outside the grid).
    #[inline]
    pub fn rows(&self, k: usize) -> [(usize, usize); 3] {
        let key = self.skey[k] as usize;
        let (cx, cy) = (key % self.gw, key / self.gw);
        let (x0, x1) = (cx.saturating_sub(1), (cx + 1).min(self.gw - 1));
        let row = |y: isize| {
            if y < 0 || y as usize >= self.gh {
                return (0, 0);
            }
            let base = y as usize * self.gw;
            (self.start[base + x0] as usize, self.start[base + x1 + 1] as usize)
        };
        [row(cy as isize - 1), row(cy as isize), row(cy as isize + 1)]
    }

    /// Cell of `p` (clamped onto the grid; NaN casts to 0).
    fn key_of(cell: f32, gw: usize, gh: usize, p: Vec2) -> u32 {
        let inv = 1.0 / cell;
        let cx = ((p.x * inv) as isize).clamp(0, gw as isize - 1) as usize;
        let cy = ((p.y * inv) as isize).clamp(0, gh as isize - 1) as usize;
        (cy * gw + cx) as u32
    }

    /// Sorts `p` by cell; with `reorder`, moves the particle arrays into cell order.
    pub fn build(&mut self, p: &mut Particles, input: &GridInput) {
        let n = p.len();
        self.cell = (2.0 * input.max_reach).max(1.0);
        self.gw = ((input.width / self.cell).ceil() as usize).max(1);
        self.gh = ((input.height / self.cell).ceil() as usize).max(1);
        self.keys.resize(n, 0);
        let (cell, gw, gh, pos) = (self.cell, self.gw, self.gh, &p.pos);
        for_chunks(input.par, self.keys.as_mut_slice(), |s, out: &mut [u32]| {
            for (k, o) in out.iter_mut().enumerate() {
                *o = Self::key_of(cell, gw, gh, pos[s + k]);
            }
        });
        self.counting_sort(n);
        if input.reorder {
            self.reorder(p, input.par);
        }
        self.fill_bodies(p, input);
    }

    fn counting_sort(&mut self, n: usize) {
        let cells = self.gw * self.gh;
        self.start.clear();
        self.start.resize(cells + 1, 0);
        for &k in &self.keys {
            self.start[k as usize + 1] += 1;
        }
        for c in 0..cells {
            self.start[c + 1] += self.start[c];
        }
        self.cursor.clear();
        self.cursor.extend_from_slice(&self.start[..cells]);
        self.perm.resize(n, 0);
        self.inv.resize(n, 0);
        self.skey.resize(n, 0);
        for (i, &c) in self.keys.iter().enumerate() {
            let k = self.cursor[c as usize];
            self.cursor[c as usize] += 1;
            self.perm[k as usize] = i as u32;
            self.inv[i] = k;
            self.skey[k as usize] = c;
        }
    }

    /// Applies `perm` to every particle array; afterwards slot == sorted index.
    fn reorder(&mut self, p: &mut Particles, par: Parallelism) {
        let (perm, s) = (&self.perm, &mut self.scratch);
        permute(par, &mut p.pos, perm, &mut s.v2);
        permute(par, &mut p.vel, perm, &mut s.v2);
        permute(par, &mut p.uv, perm, &mut s.v2);
        permute(par, &mut p.bias, perm, &mut s.f);
        permute(par, &mut p.enthalpy, perm, &mut s.f);
        permute(par, &mut p.temperature, perm, &mut s.f);
        permute(par, &mut p.life, perm, &mut s.f);
        permute(par, &mut p.impact, perm, &mut s.f);
        permute(par, &mut p.flags, perm, &mut s.u8s);
        permute(par, &mut p.handle, perm, &mut s.u32s);
        permute(par, &mut p.material, perm, &mut s.mats);
        for (i, &h) in p.handle.iter().enumerate() {
            p.handles.set_slot(h, i);
        }
        for (i, (a, b)) in self.perm.iter_mut().zip(self.inv.iter_mut()).enumerate() {
            *a = i as u32;
            *b = i as u32;
        }
    }

    fn fill_bodies(&mut self, p: &Particles, input: &GridInput) {
        self.bodies.resize(p.len(), Body::default());
        let perm = &self.perm;
        let t = input.interactor_t;
        for_chunks(input.par, self.bodies.as_mut_slice(), |s, out: &mut [Body]| {
            for (k, o) in out.iter_mut().enumerate() {
                let i = perm[s + k] as usize;
                let m = input.table.get(p.material[i]);
                let (mut pos, mut vel) = (p.pos[i], p.vel[i]);
                let interactor = m.phase == Phase::Interactor;
                if interactor {
                    // Interactors sweep this tick's move (`vel`) over the substeps.
                    pos = p.pos[i] - p.vel[i] * (1.0 - t);
                    vel /= input.substeps as f32;
                } else if m.rigid {
                    vel = Vec2::ZERO;
                }
                let core = m.radius + if interactor { p.bias[i] } else { 0.0 };
                let reach = if interactor { core } else { m.radius * (1.0 + input.bias_max) };
                *o = Body {
                    pos,
                    vel,
                    radius: m.radius + p.bias[i],
                    core,
                    reach,
                    temp: p.temperature[i],
                    id: p.handle[i],
                    mat: p.material[i].0,
                    pinned: m.rigid,
                };
            }
        });
    }
}
