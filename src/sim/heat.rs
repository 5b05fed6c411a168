//! Heat stage (seed: "Heat propagation ... same algorithm we use for force of repulsion";
//! NUMERICS "Heat"). Pairwise exchange `q_ij = k_ij w_ij (T_j - T_i) dt s_ij` with the harmonic
//! mean conductance `k_ij`, kernel weight `w_ij = 1 - d/reach`, and a rate clamp
//! `s_ij = min(s_i, s_j)`, `s_i = min(1, m_i c_i / (dt sum_j k_ij w_ij))`: symmetric, so every pair
//! is exactly antisymmetric (total heat kept to f32 rounding), and each particle's update is a
//! convex combination of its neighbours' temperatures (no new extremes). Enthalpy is stored;
//! temperature follows from it with the latent plateau (thermo.rs). `ambient_cooling` is the one
//! deliberately non-conservative term (steam condensing in air).

use super::config::Parallelism;
use super::contact::ContactOut;
use super::grid::Grid;
use super::material::MaterialTable;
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
    /// Energy received this substep.
    gain: Vec<f32>,
}

impl Heat {
    pub fn run(
        &mut self,
        grid: &Grid,
        contacts: &[ContactOut],
        table: &MaterialTable,
        p: &mut Particles,
        hp: &HeatParams,
    ) {
        let bodies = &grid.bodies;
        let n = bodies.len();
        self.scale.resize(n, 1.0);
        self.gain.resize(n, 0.0);
        let dt = hp.dt;
        for_chunks(hp.par, self.scale.as_mut_slice(), |s, out: &mut [f32]| {
            for (k, o) in out.iter_mut().enumerate() {
                let m = table.get(super::material::MaterialId(bodies[s + k].mat));
                let load = dt * contacts[s + k].conduct;
                let cap = m.mass * m.heat_capacity;
                *o = if load > cap { cap / load } else { 1.0 };
            }
        });
        let scale = &self.scale;
        let n_mat = table.len();
        for_chunks(hp.par, self.gain.as_mut_slice(), |s, out: &mut [f32]| {
            for (kk, o) in out.iter_mut().enumerate() {
                let k = s + kk;
                let bi = bodies[k];
                let mut q = 0.0f32;
                if contacts[k].conduct > 0.0 {
                    for (a, b) in grid.rows(k) {
                        for (j, bj) in bodies[a..b].iter().enumerate() {
                            let reach = bi.reach + bj.reach;
                            let d2 = (bi.pos - bj.pos).length_squared();
                            if a + j == k || d2 >= reach * reach {
                                continue;
                            }
                            let kappa = table.conductance[bi.mat as usize * n_mat + bj.mat as usize];
                            let w = 1.0 - d2.sqrt() / reach;
                            q += kappa * w * (bj.temp - bi.temp) * dt * scale[k].min(scale[a + j]);
                        }
                    }
                }
                let m = table.get(super::material::MaterialId(bi.mat));
                if m.ambient_cooling > 0.0 {
                    let rate = (m.ambient_cooling * dt).min(1.0);
                    q -= rate * m.mass * m.heat_capacity * (bi.temp - hp.ambient);
                }
                *o = q;
            }
        });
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
