//! Contact stage: for each particle, the pairs within reach in the three neighbour rows of the
//! grid (seed: "Collision job", "Keeping particles apart"). Repulsion in the overlap, summed
//! over contacts (so proportional to their number), scaled by the per-pair strength and the
//! mass share, with damping of the relative normal velocity (NUMERICS: pair damping is what
//! holds 100 layers); the largest ingression of a neighbour (radius-bias target, seed
//! "Maintaining the incompressibility of liquid"); the set of materials touched (reactions);
//! the conductance sum (the heat stage's rate clamp). Exactly coincident pairs get a direction
//! from their sorted indices (unique, and the same at any thread count), never NaN.
//!
//! Each pair is computed once inside a block and both sides take their share (halfshell.rs:
//! deterministic at any thread count); accelerations are summed in f64 (`ContactSums`).
//! Interactors are not in the half-shell: their pushes come after it, from a pass over the
//! cells within each one's reach (`Contacts::interactor_pairs`). Pairs of
//! two sleepers are skipped, and a touch fast enough wakes a sleeper (sleep.rs).

use super::config::Parallelism;
use super::grid::{Cold, Grid, Hot, HotView};
use super::halfshell::{self, PairKernel};
use super::material::{MAX_MATERIALS, MaterialId, MaterialTable};
use super::near4::PairGeometry;
use glam::{DVec2, Vec2};

pub struct ContactParams {
    pub stiffness: f32,
    pub damping: f32,
    pub viscosity: f32,
    pub heat: bool,
    /// A reaction's two sides are present: record the materials each particle touches.
    pub touched: bool,
    /// Something sleeps: skip pairs of two sleepers and record wake-ups.
    pub sleepers: bool,
    /// Squared relative displacement per substep (px²) of a touch that wakes a sleeper.
    pub wake_step2: f32,
    pub par: Parallelism,
}

/// The contact stage's output, indexed by sorted index.
#[derive(Default)]
pub struct Contacts {
    /// Each particle's sums, complete once both rounds of blocks have run (halfshell.rs).
    pub(crate) sums: Vec<ContactSums>,
    /// `pairs[a][b]`: the force constants of material a against b (a row for every id, so a
    /// particle's row is looked up unchecked; the table's materials fill theirs).
    pairs: Box<[PairRow; MAX_MATERIALS]>,
    /// Each material's mass (the table's), for the interactors' reactions.
    mass: [f32; MAX_MATERIALS],
    /// The push of the particles back on each interactor of the last `interactor_pairs` (in its
    /// order): minus the sum of mass times the push each particle got, in mass px (the momentum
    /// given, times dt).
    pub(crate) reactions: Vec<Vec2>,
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
/// antisymmetric (i and j get opposite directions). Rare, and kept out of line: inlined, its
/// hash of the particle's own id was hoisted out of the candidate loops and computed for every
/// range.
#[cold]
#[inline(never)]
pub fn tie_break(id_i: u32, id_j: u32) -> Vec2 {
    let (lo, hi) = if id_i < id_j { (id_i, id_j) } else { (id_j, id_i) };
    let h = (lo as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ (hi as u64).wrapping_mul(0xC2B2_AE3D_27D4_EB4F);
    let d = TIE_DIRS[(h >> 60) as usize];
    if id_i < id_j { d } else { -d }
}

/// The per-pair constants of the force, for one material against every other (precomputed per
/// substep from the material matrices and the config, so the inner loop does one lookup).
#[derive(Clone, Copy, Debug, Default)]
struct PairCoeff {
    /// stiffness x strength: acceleration per px of overlap (per dt²), before the mass share.
    push: f32,
    /// Harmonic-mean conductance of the pair (heat kernel sum).
    conductance: f32,
    /// Mass shares of the two sides: a (this row's material) against b, and b against a.
    share_ab: f32,
    share_ba: f32,
}

type PairRow = [PairCoeff; MAX_MATERIALS];

/// One particle as the pair kernel sees it.
pub struct Me<'g> {
    /// Sorted index: the tie-break id of exactly coincident pairs (unique and the same at any
    /// thread count).
    index: u32,
    hot: Hot,
    cold: Cold,
    row: &'g PairRow,
}

/// What one touching (or, with heat, heat-exchanging) pair gives the particle `me`.
pub struct PairHit {
    /// The pair's force (times dt²) times `me`'s mass share, and the reaction on the other side
    /// (minus the force times its share). Scaled here, as soon as the force is known, so the
    /// shares need not wait in registers until the sums are added.
    to_me: Vec2,
    to_other: Vec2,
    ingress: f32,
    /// Conductance x kernel weight (heat stage's rate clamp).
    conduct: f32,
    other_mat: u8,
    touching: bool,
    /// Relative motion fast enough to wake a sleeper.
    wakes: bool,
}

/// The pair law's global constants (the same for every pair).
#[derive(Clone, Copy)]
struct Law {
    /// Fraction of the relative normal velocity removed, less the viscous part (which the
    /// `rel visc` term already removes along the normal too).
    damping_less_visc: f32,
    /// Fraction of the relative velocity removed (viscosity).
    visc: f32,
    /// Squared relative displacement per substep of a touch that wakes a sleeper.
    wake_step2: f32,
}

impl Law {
    fn of(params: &ContactParams) -> Law {
        Law {
            damping_less_visc: params.damping - params.viscosity,
            visc: params.viscosity,
            wake_step2: params.wake_step2,
        }
    }
}

/// The pair law: repulsion in the overlap, `n push (touch - d)`, less damping of the relative
/// normal velocity and a viscous part (without it, shear modes of a resting pile have no
/// damping at all and creep for ever; the seed's per-pair repulsion; NUMERICS: pair damping is
/// what holds 100 layers), written as
/// `n (push (touch - d) - (damping - visc) rel_n) - visc rel`, which is
/// `n push (touch - d) - damping rel_n n - visc (rel - rel_n n)` with four fewer products.
/// Antisymmetric to the last bit (swapping the pair flips `n` and `rel` exactly and keeps
/// `rel_n`). Sleepers are looked at only while something sleeps (`SLEEP`). Only near
/// candidates come here (near4.rs filters them, four at a time, and gives their distance and
/// direction), so a pair that does not touch never reads its cold half.
///
/// # Safety
///
/// `j < cold.len() <= radius.len()` (`PairKernel::pair`).
#[inline(always)]
unsafe fn pair<'g, const HEAT: bool, const SLEEP: bool>(
    me: &Me,
    law: Law,
    j: usize,
    geo: PairGeometry,
    (radius, cold): (&'g [f32], &'g [Cold]),
) -> Option<PairHit> {
    debug_assert!(j < cold.len() && cold.len() <= radius.len());
    // The distance test's cut is the sum of radii, or with heat of reaches (then the radii are
    // read here).
    // SAFETY: j < cold.len() <= radius.len() (the contract).
    let (touch, cut) =
        if HEAT { (me.hot.radius + unsafe { radius.get_unchecked(j) }, geo.cut) } else { (geo.cut, geo.cut) };
    // SAFETY: as above.
    let c = unsafe { cold.get_unchecked(j) };
    // Two sleepers stay put: no force between them (with heat, only the conductance counts,
    // for the heat stage's rate clamp).
    let both_asleep = SLEEP && me.cold.asleep && c.asleep;
    if both_asleep && !HEAT {
        return None;
    }
    let pc = &me.row[c.mat as usize % MAX_MATERIALS];
    let d = geo.d;
    let conduct = if HEAT { pc.conductance * (1.0 - d / cut) } else { 0.0 };
    let other_mat = c.mat;
    if HEAT && (d >= touch || both_asleep) {
        return Some(PairHit {
            to_me: Vec2::ZERO,
            to_other: Vec2::ZERO,
            ingress: 0.0,
            conduct,
            other_mat,
            touching: false,
            wakes: false,
        });
    }
    let n = if d > 1e-6 { geo.n } else { tie_break(me.index, j as u32) };
    let rel = me.cold.vel - c.vel;
    let rel_n = rel.dot(n);
    let force = n * (pc.push * (touch - d) - law.damping_less_visc * rel_n) - rel * law.visc;
    let ingress = me.cold.core + c.core - d;
    let wakes = SLEEP && rel.length_squared() > law.wake_step2;
    let (to_me, to_other) = (force * pc.share_ab, force * -pc.share_ba);
    Some(PairHit { to_me, to_other, ingress, conduct, other_mat, touching: true, wakes })
}

/// A particle's contact sums: what the integrate, heat and react stages read of its contacts.
/// Accelerations are summed in f64: the sum of a particle's few f32 pair terms is then exact
/// (or nearly so), so it does not depend on the order the pairs come in. With f32 sums, the
/// fixed scan direction of the rows made rounding residuals of mirrored particles
/// systematically different, and a mirrored dam break drifted sideways. The sums are read as
/// they are (no pass turns them into another array after the blocks).
#[derive(Clone, Copy, Debug, Default)]
pub struct ContactSums {
    /// Sum of the pair terms: the acceleration from contacts times dt² of the substep (`accel`
    /// divides it out).
    push: DVec2,
    /// Largest geometric overlap with a neighbour (px).
    pub ingress: f32,
    /// Sum over neighbours of conductance x kernel weight.
    pub conduct: f32,
    /// Bit m set: touching a particle of material m.
    pub mask: u32,
    /// Touched by a particle moving faster than the wake speed relative to it (sleep.rs).
    pub wake: bool,
}

impl ContactSums {
    /// Acceleration from contacts (px/s²), given 1 / dt² of the substep. Pinned particles'
    /// sums are never read for it (integrate skips rigid materials).
    #[inline(always)]
    pub fn accel(&self, inv_dt2: f32) -> Vec2 {
        self.push_f32() * inv_dt2
    }

    /// The summed pair terms in f32 (`accel` before the division by dt²).
    #[inline(always)]
    pub fn push_f32(&self) -> Vec2 {
        self.push.as_vec2()
    }
}

/// Only what the scene needs is summed: the touched materials with `TOUCHED`, wake-ups with
/// `SLEEP` (8 % off the contact stage of the one-liquid bench scenes, interleaved runs).
#[inline(always)]
fn add<const HEAT: bool, const TOUCHED: bool, const SLEEP: bool>(
    o: &mut ContactSums,
    hit: &PairHit,
    force: Vec2,
    other_mat: u8,
) {
    if HEAT {
        o.conduct += hit.conduct;
    }
    if !HEAT || hit.touching {
        o.push += force.as_dvec2();
        o.ingress = deeper(o.ingress, hit.ingress);
        if TOUCHED {
            o.mask |= 1 << (other_mat as u32 % 32);
        }
        if SLEEP {
            o.wake |= hit.wakes;
        }
    }
}

/// The larger ingression: a plain comparison (one `maxss`), where `f32::max`'s NaN rules cost
/// five more instructions per pair; ingressions are never NaN (positions are finite).
#[inline(always)]
fn deeper(a: f32, b: f32) -> f32 {
    if b > a { b } else { a }
}

/// The contact stage as a half-shell kernel (halfshell.rs), with heat conductances (`HEAT`),
/// touched materials (`TOUCHED`) and sleepers (`SLEEP`) only where the substep needs them.
struct Kernel<'g, const HEAT: bool, const TOUCHED: bool, const SLEEP: bool> {
    grid: &'g Grid,
    pairs: &'g [PairRow; MAX_MATERIALS],
    law: Law,
}

impl<'g, const HEAT: bool, const TOUCHED: bool, const SLEEP: bool> PairKernel
    for Kernel<'g, HEAT, TOUCHED, SLEEP>
{
    type Acc = ContactSums;
    /// The sums themselves are the output.
    type Out = ();
    type Me = Me<'g>;
    type Hit = PairHit;
    const BY_REACH: bool = HEAT;
    const NORMALS: bool = true;

    #[inline(always)]
    fn me(&self, hot: &HotView, k: usize) -> Me<'g> {
        let cold = self.grid.cold[k];
        Me { index: k as u32, hot: hot.get(k), cold, row: &self.pairs[cold.mat as usize % MAX_MATERIALS] }
    }

    #[inline(always)]
    fn hot<'m>(&self, me: &'m Me<'g>) -> &'m Hot {
        &me.hot
    }

    /// A sleeper with nothing awake near has no pairs to compute (with heat, it still has
    /// conductances to sum).
    #[inline(always)]
    fn rests(&self, me: &Me<'g>, dormant: bool) -> bool {
        SLEEP && !HEAT && dormant && me.cold.asleep
    }

    /// (The grid's radius lane is `HOT_PAD` longer than its cold array.)
    #[inline(always)]
    unsafe fn pair(&self, me: &Me<'g>, j: usize, geo: PairGeometry) -> Option<PairHit> {
        // SAFETY: j < the grid's length (the caller's contract), its cold array's.
        unsafe { pair::<HEAT, SLEEP>(me, self.law, j, geo, (&self.grid.hot.radius, &self.grid.cold)) }
    }

    #[inline(always)]
    fn mine(&self, _: &Me<'g>, acc: &mut ContactSums, hit: &PairHit) {
        add::<HEAT, TOUCHED, SLEEP>(acc, hit, hit.to_me, hit.other_mat);
    }

    #[inline(always)]
    fn theirs(&self, me: &Me<'g>, acc: &mut ContactSums, hit: &PairHit) {
        add::<HEAT, TOUCHED, SLEEP>(acc, hit, hit.to_other, me.cold.mat);
    }

    /// Only what the kernel sums (the others stay at their defaults).
    #[inline(always)]
    fn merge(&self, acc: &mut ContactSums, mine: ContactSums) {
        acc.push += mine.push;
        acc.ingress = deeper(acc.ingress, mine.ingress);
        if HEAT {
            acc.conduct += mine.conduct;
        }
        if TOUCHED {
            acc.mask |= mine.mask;
        }
        if SLEEP {
            acc.wake |= mine.wake;
        }
    }

    #[inline(always)]
    fn finish(&self, _: usize, _: &ContactSums) {}
}

impl Contacts {
    pub fn run(&mut self, grid: &Grid, table: &MaterialTable, params: &ContactParams) {
        self.fill_pairs(table, params);
        let law = Law::of(params);
        let k = (grid, law, params.par);
        match (params.heat, params.touched, params.sleepers) {
            (false, false, false) => self.run_kernel::<false, false, false>(k),
            (false, false, true) => self.run_kernel::<false, false, true>(k),
            (false, true, false) => self.run_kernel::<false, true, false>(k),
            (false, true, true) => self.run_kernel::<false, true, true>(k),
            (true, false, false) => self.run_kernel::<true, false, false>(k),
            (true, false, true) => self.run_kernel::<true, false, true>(k),
            (true, true, false) => self.run_kernel::<true, true, false>(k),
            (true, true, true) => self.run_kernel::<true, true, true>(k),
        }
    }

    fn run_kernel<const HEAT: bool, const TOUCHED: bool, const SLEEP: bool>(
        &mut self,
        (grid, law, par): (&Grid, Law, Parallelism),
    ) {
        assert!(!HEAT || grid.heat_terms, "the grid of a heat substep holds the reaches");
        let kernel = Kernel::<HEAT, TOUCHED, SLEEP> { grid, pairs: &self.pairs, law };
        // The sums are the output (`Out` is empty: a vector of nothing allocates nothing).
        halfshell::run(grid, par, &kernel, &mut self.sums, &mut Vec::new());
    }

    /// The pairs of each interactor (sorted indices `interactors`, in handle order) with the
    /// particles within its reach, which may span several cells: the push on each particle
    /// (an interactor is pinned: nothing acts on it), added after the half-shell's sums one
    /// interactor at a time, so the order never depends on the thread count.
    pub fn interactor_pairs(&mut self, grid: &Grid, interactors: &[usize], params: &ContactParams) {
        let law = Law::of(params);
        match (params.touched, params.sleepers) {
            (false, false) => self.pairs_of::<false, false>(grid, interactors, law),
            (false, true) => self.pairs_of::<false, true>(grid, interactors, law),
            (true, false) => self.pairs_of::<true, false>(grid, interactors, law),
            (true, true) => self.pairs_of::<true, true>(grid, interactors, law),
        }
    }

    fn pairs_of<const TOUCHED: bool, const SLEEP: bool>(
        &mut self,
        grid: &Grid,
        interactors: &[usize],
        law: Law,
    ) {
        self.reactions.clear();
        for &k in interactors {
            let mut reaction = Vec2::ZERO;
            let (hk, size) = (grid.hot(k), grid.cold[k].core);
            let at = Vec2::new(hk.x, hk.y);
            for (a, b) in grid.rows_around(at, size + grid.cut_radius()) {
                for j in a..b {
                    let hj = grid.hot(j);
                    let (delta, cut) = (Vec2::new(hj.x, hj.y) - at, hj.radius + size);
                    let d = delta.length();
                    // Other interactors' radius is NaN: never near.
                    let near = d < cut;
                    if !near {
                        continue;
                    }
                    let cold = grid.cold[j];
                    let me = Me {
                        index: j as u32,
                        hot: hj,
                        cold,
                        row: &self.pairs[cold.mat as usize % MAX_MATERIALS],
                    };
                    let geo = PairGeometry { d, n: delta / d, cut };
                    // SAFETY: k is a sorted index of the grid (`Interactors::sorted`).
                    let hit =
                        unsafe { pair::<false, SLEEP>(&me, law, k, geo, (&grid.hot.radius, &grid.cold)) };
                    if let Some(hit) = hit {
                        add::<false, TOUCHED, SLEEP>(&mut self.sums[j], &hit, hit.to_me, hit.other_mat);
                        // (`other_mat` is the interactor's; the mass is the particle's.)
                        reaction -= hit.to_me * self.mass[cold.mat as usize % MAX_MATERIALS];
                    }
                }
            }
            self.reactions.push(reaction);
        }
    }

    fn fill_pairs(&mut self, t: &MaterialTable, p: &ContactParams) {
        let n = t.len();
        for (id, m) in t.iter() {
            self.mass[id.index()] = m.mass;
        }
        for (a, row) in self.pairs.iter_mut().enumerate().take(n) {
            for (b, pc) in row.iter_mut().enumerate().take(n) {
                let (ida, idb) = (MaterialId(a as u8), MaterialId(b as u8));
                *pc = PairCoeff {
                    push: p.stiffness * t.strength(ida, idb),
                    conductance: t.conductance(ida, idb),
                    share_ab: t.mass_factor(ida, idb),
                    share_ba: t.mass_factor(idb, ida),
                };
            }
        }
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
