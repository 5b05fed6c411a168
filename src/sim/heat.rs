//! Heat stage (seed: "Heat propagation ... same algorithm we use for force of repulsion";
//! NUMERICS "Heat"). Pairwise exchange `q_ij = k_ij w_ij (T_j - T_i) dt s_ij` with the harmonic
//! mean conductance `k_ij`, kernel weight `w_ij = 1 - d/reach`, and a rate clamp
//! `s_ij = min(s_i, s_j)`, `s_i = min(1, m_i c_i / (dt sum_j k_ij w_ij))`: symmetric, so every pair
//! is exactly antisymmetric (total heat kept to f32 rounding), and each particle's update is a
//! convex combination of its neighbours' temperatures (no new extremes). Enthalpy is stored;
//! temperature follows from it with the latent plateau (thermo.rs). `ambient_cooling` is the one
//! deliberately non-conservative term (steam condensing in air).

use super::config::Parallelism;
use super::contact::ContactSums;
use super::grid::{Grid, Hot, HotView};
use super::halfshell::{self, PairKernel};
use super::material::{MAX_MATERIALS, MaterialId, MaterialTable};
use super::near4::PairGeometry;
use super::par::for_chunks;
use super::store::Particles;

pub struct HeatParams {
    pub dt: f32,
    pub ambient: f32,
    pub par: Parallelism,
}

/// Scratch of the heat stage, by sorted index.
#[derive(Default)]
pub struct Heat {
    /// Rate clamp s_i.
    scale: Vec<f32>,
    /// Energy received over the exchange's step (the whole tick: step.rs runs heat once per tick).
    gain: Vec<f32>,
    /// Exchange sums (per dt) while the blocks run.
    sums: Vec<f64>,
    /// `kappa[a][b]`: the conductance of material a against b.
    kappa: Vec<[f32; MAX_MATERIALS]>,
}

/// Per-material constants of the heat stage, by material id.
#[derive(Clone, Copy, Default)]
struct MatHeat {
    /// Mass x heat capacity.
    capacity: f32,
    /// Fraction of the excess over ambient lost this substep (0: none).
    cooling: f32,
}

/// The pairwise exchange as a half-shell kernel (halfshell.rs): each pair's
/// `k_ij w_ij (T_j - T_i) min(s_i, s_j)` (per dt) is computed once, and the other side takes
/// exactly its negative; sums in f64, so a particle's total does not depend on the order its
/// pairs arrive in.
struct Exchange<'g> {
    grid: &'g Grid,
    scale: &'g [f32],
    kappa: &'g [[f32; MAX_MATERIALS]],
    mats: &'g [MatHeat; MAX_MATERIALS],
    dt: f32,
    ambient: f32,
}

/// A particle as the exchange kernel sees it.
struct Me<'g> {
    hot: Hot,
    /// In thermal equilibrium with all it reaches and all they reach (`Grid::quiet`).
    quiet: bool,
    temp: f32,
    scale: f32,
    kappa: &'g [f32; MAX_MATERIALS],
}

impl<'g> PairKernel for Exchange<'g> {
    type Acc = f64;
    /// Energy received over the exchange's step (the whole tick: step.rs runs heat once per tick).
    type Out = f32;
    type Me = Me<'g>;
    type Hit = f32;
    const BY_REACH: bool = true;
    const NORMALS: bool = false;

    #[inline(always)]
    fn me(&self, hot: &HotView, k: usize) -> Me<'g> {
        let g = self.grid;
        Me {
            hot: hot.get(k),
            quiet: g.quiet(g.skey[k] as usize),
            temp: g.temp[k],
            scale: self.scale[k],
            kappa: &self.kappa[g.cold[k].mat as usize],
        }
    }

    #[inline(always)]
    fn hot<'m>(&self, me: &'m Me<'g>) -> &'m Hot {
        &me.hot
    }

    /// Sleepers exchange heat like everyone else; a particle in equilibrium with everything
    /// within two cells (`Grid::quiet`) skips the pairs it visits: each pair is still computed
    /// for both sides or for neither, so heat is kept, and what is left out is a difference
    /// under `QUIET_SPAN`.
    #[inline(always)]
    fn rests(&self, me: &Me<'g>, _: bool) -> bool {
        me.quiet
    }

    #[inline(always)]
    unsafe fn pair(&self, me: &Me<'g>, j: usize, geo: PairGeometry) -> Option<f32> {
        // The sum of reaches: the cut of the distance test (`BY_REACH`).
        let reach = geo.cut;
        let kappa = me.kappa[self.grid.cold[j].mat as usize % MAX_MATERIALS];
        if kappa == 0.0 {
            return None;
        }
        let w = 1.0 - geo.d / reach;
        Some(kappa * w * (self.grid.temp[j] - me.temp) * me.scale.min(self.scale[j]))
    }

    #[inline(always)]
    fn mine(&self, _: &Me<'g>, acc: &mut f64, q: &f32) {
        *acc += *q as f64;
    }

    #[inline(always)]
    fn theirs(&self, _: &Me<'g>, acc: &mut f64, q: &f32) {
        *acc -= *q as f64;
    }

    #[inline(always)]
    fn merge(&self, acc: &mut f64, mine: f64) {
        *acc += mine;
    }

    #[inline(always)]
    fn finish(&self, k: usize, sum: &f64) -> f32 {
        let mut q = *sum as f32 * self.dt;
        let m = self.mats[self.grid.cold[k].mat as usize % MAX_MATERIALS];
        if m.cooling > 0.0 {
            q -= m.cooling * m.capacity * (self.grid.temp[k] - self.ambient);
        }
        q
    }
}

impl Heat {
    pub fn run(
        &mut self,
        grid: &Grid,
        contacts: &[ContactSums],
        table: &MaterialTable,
        p: &mut Particles,
        hp: &HeatParams,
    ) {
        assert!(grid.heat_terms, "the grid of a heat pass holds the reaches and temperatures");
        self.scale.resize(grid.len(), 1.0);
        let dt = hp.dt;
        let mut mats = [MatHeat::default(); MAX_MATERIALS];
        for (id, m) in table.iter() {
            let cooling = if m.ambient_cooling > 0.0 { (m.ambient_cooling * dt).min(1.0) } else { 0.0 };
            mats[id.index()] = MatHeat { capacity: m.mass * m.heat_capacity, cooling };
        }
        let cold = &grid.cold;
        for_chunks(hp.par, self.scale.as_mut_slice(), |s, out: &mut [f32]| {
            for (k, o) in out.iter_mut().enumerate() {
                let cap = mats[cold[s + k].mat as usize % MAX_MATERIALS].capacity;
                let load = dt * contacts[s + k].conduct;
                *o = if load > cap { cap / load } else { 1.0 };
            }
        });
        self.kappa.resize(table.len(), [0.0; MAX_MATERIALS]);
        for (a, row) in self.kappa.iter_mut().enumerate() {
            for (b, k) in row.iter_mut().enumerate().take(table.len()) {
                *k = table.conductance(MaterialId(a as u8), MaterialId(b as u8));
            }
        }
        let kernel =
            Exchange { grid, scale: &self.scale, kappa: &self.kappa, mats: &mats, dt, ambient: hp.ambient };
        halfshell::run(grid, hp.par, &kernel, &mut self.sums, &mut self.gain);
        self.apply(grid, table, p, hp.par);
    }

    /// Adds each particle's gain to its enthalpy and updates its temperature.
    fn apply(&self, grid: &Grid, table: &MaterialTable, p: &mut Particles, par: Parallelism) {
        let (inv, gain, mats) = (&grid.inv, &self.gain, &p.material);
        for_chunks(
            par,
            (p.enthalpy.as_mut_slice(), p.temperature.as_mut_slice()),
            |s, (h, t): (&mut [f32], &mut [f32])| {
                for k in 0..h.len() {
                    let q = gain[inv[s + k] as usize];
                    if q != 0.0 {
                        let m = table.get(mats[s + k]);
                        h[k] += q / m.mass;
                        t[k] = m.temperature(h[k]);
                    }
                }
            },
        );
    }
}
