//! Contact stage: for each particle, gather over the three neighbour rows of the grid (seed:
//! "Collision job", "Keeping particles apart"). Repulsion in the overlap, summed over contacts
//! (so proportional to their number), scaled by the per-pair strength and the mass share, with
//! damping of the relative normal velocity (NUMERICS: pair damping is what holds 100 layers);
//! the largest ingression of a neighbour (radius-bias target, seed "Maintaining the
//! incompressibility of liquid"); the set of materials touched (reactions); the conductance sum
//! (the heat stage's rate clamp). Each particle writes only its own slot: deterministic at any
//! thread count. Exactly coincident pairs get a direction from their stable ids, never NaN.

use super::config::Parallelism;
use super::grid::{Body, Grid};
use super::material::MaterialTable;
use super::par::for_chunks;
use glam::Vec2;

#[derive(Clone, Copy, Debug, Default)]
pub struct ContactOut {
    /// Acceleration from contacts (px/s²).
    pub accel: Vec2,
    /// Largest geometric overlap with a neighbour (px).
    pub ingress: f32,
    /// Sum over neighbours of conductance x kernel weight.
    pub conduct: f32,
    /// Bit m set: touching a particle of material m.
    pub mask: u32,
}

pub struct ContactParams {
    pub stiffness: f32,
    pub damping: f32,
    pub viscosity: f32,
    pub inv_dt2: f32,
    pub heat: bool,
    pub par: Parallelism,
}

/// The contact stage's output, indexed by sorted index.
#[derive(Default)]
pub struct Contacts {
    pub(crate) out: Vec<ContactOut>,
}

/// Sixteen unit directions for coincident pairs.
const TIE_DIRS: [Vec2; 16] = {
    let mut d = [Vec2::ZERO; 16];
    // cos/sin of k * 22.5 degrees, written out because const fn has no trig.
    let h = std::f32::consts::FRAC_1_SQRT_2;
    let c = [1.0, 0.92388, h, 0.38268, 0.0, -0.38268, -h, -0.92388];
    let mut k = 0;
    while k < 16 {
        let (cx, sx) = (c[k % 8], c[(k + 12) % 8]);
        let sign = if k < 8 { 1.0 } else { -1.0 };
        d[k] = Vec2::new(sign * cx, sign * sx);
        k += 1;
    }
    d
};

/// Direction from j to i for exactly coincident particles: hashed from the pair's ids,
/// antisymmetric (i and j get opposite directions).
#[inline]
pub fn tie_break(id_i: u32, id_j: u32) -> Vec2 {
    let (lo, hi) = if id_i < id_j { (id_i, id_j) } else { (id_j, id_i) };
    let h = (lo as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ (hi as u64).wrapping_mul(0xC2B2_AE3D_27D4_EB4F);
    let d = TIE_DIRS[(h >> 60) as usize];
    if id_i < id_j { d } else { -d }
}

#[inline]
fn gather(k: usize, bodies: &[Body], grid: &Grid, t: &MaterialTable, p: &ContactParams) -> ContactOut {
    let bi = bodies[k];
    let n_mat = t.len();
    let row = bi.mat as usize * n_mat;
    let (mut acc, mut ingress, mut conduct, mut mask) = (Vec2::ZERO, 0.0f32, 0.0f32, 0u32);
    for (a, b) in grid.rows(k) {
        for (j, bj) in bodies[a..b].iter().enumerate() {
            if a + j == k {
                continue;
            }
            let dv = bi.pos - bj.pos;
            let d2 = dv.length_squared();
            let reach = bi.reach + bj.reach;
            if d2 >= reach * reach {
                continue;
            }
            let d = d2.sqrt();
            let pair = row + bj.mat as usize;
            if p.heat {
                conduct += t.conductance[pair] * (1.0 - d / reach);
            }
            let touch = bi.radius + bj.radius;
            if d >= touch {
                continue;
            }
            mask |= 1 << bj.mat;
            ingress = ingress.max(bi.core + bj.core - d);
            if bi.pinned {
                continue;
            }
            let n = if d > 1e-6 { dv / d } else { tie_break(bi.id, bj.id) };
            let push = p.stiffness * t.strength[pair] * (touch - d);
            let rel = bi.vel - bj.vel;
            let rel_n = rel.dot(n);
            // Normal damping plus a tangential (viscous) part: without it, shear modes of a
            // resting pile have no damping at all and creep for ever.
            let damp = n * (p.damping * rel_n) + (rel - n * rel_n) * p.viscosity;
            acc += (n * push - damp) * t.mass_factor[pair];
        }
    }
    ContactOut { accel: acc * p.inv_dt2, ingress, conduct, mask }
}

impl Contacts {
    pub fn run(&mut self, grid: &Grid, table: &MaterialTable, params: &ContactParams) {
        let bodies = &grid.bodies;
        self.out.resize(bodies.len(), ContactOut::default());
        for_chunks(params.par, self.out.as_mut_slice(), |s, out: &mut [ContactOut]| {
            for (k, o) in out.iter_mut().enumerate() {
                *o = gather(s + k, bodies, grid, table, params);
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tie_break_is_unit_antisymmetric_and_finite() {
        for (i, j) in [(0, 1), (5, 3), (1000, 77), (u32::MAX - 1, 2)] {
            let a = tie_break(i, j);
            let b = tie_break(j, i);
            assert!(a.is_finite() && (a.length() - 1.0).abs() < 1e-4);
            assert_eq!(a, -b);
        }
    }
}
