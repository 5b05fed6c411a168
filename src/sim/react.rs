//! React stage (seed: "Shooter overview" — magma meets water and forms rock, ice melts, magnetic
//! liquid and water make toxic gas, explosion chain reactions). Per particle, from its own state
//! and the contact mask gathered this substep: mixing rules from `assets/materials.ron` (each
//! side converts itself, so both partners change without a scatter), phase changes when the
//! enthalpy leaves the latent band (thermo.rs), explosives going off on heat or impact, and gas
//! lifetimes. Detonations become blasts (blast.rs) that push and heat their neighbours, which is
//! how chains propagate: a heated explosive goes off at the next substep.

use super::blast::{Blast, apply_blasts};
use super::config::Parallelism;
use super::contact::ContactSums;
use super::material::{MaterialId, MaterialTable};
use super::par::for_chunks;
use super::sleep;
use super::store::{Particles, flag};
use glam::Vec2;

/// `fired` marker of a detonation (rules use their index + 1).
const EXPLODED: u8 = u8::MAX;
/// `fired` of a particle whose material changed by its enthalpy alone (a phase change).
const PHASED: u8 = u8::MAX - 1;

pub struct ReactParams {
    pub dt: f32,
    pub phases: bool,
    pub reactions: bool,
    pub lifetimes: bool,
    pub explosives: bool,
    pub par: Parallelism,
}

impl ReactParams {
    pub fn any(&self) -> bool {
        self.phases || self.reactions || self.lifetimes || self.explosives
    }
}

/// What the stage reports for the tick.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ReactOutput {
    pub rule_counts: Vec<u32>,
    pub explosions: Vec<Blast>,
    /// Particles whose phase changed (melting, freezing, boiling, condensing).
    pub phase_changes: u32,
}

/// Scratch of the react stage.
#[derive(Default)]
pub struct React {
    fired: Vec<u8>,
}

/// The new material of a particle, from mixing rules first, then its enthalpy.
fn next_material(
    table: &MaterialTable,
    mat: MaterialId,
    mask: u32,
    h: &mut f32,
    rp: &ReactParams,
) -> (MaterialId, u8) {
    let (mut mat, mut fired) = (mat, 0u8);
    if rp.reactions {
        let t = table.get(mat).temperature(*h);
        if let Some(side) = table.reaction_sides(mat).iter().find(|s| mask & (1 << s.partner.0) != 0) {
            mat = side.becomes;
            *h = table.get(mat).enthalpy_at(side.temperature.unwrap_or(t));
            fired = side.rule as u8 + 1;
        }
    }
    if rp.phases {
        // A chain has at most two links in one step (ice -> water -> steam under a big blast).
        for _ in 0..2 {
            match table.get(mat).phase_after(*h) {
                Some(next) => mat = next,
                None => break,
            }
        }
    }
    (mat, fired)
}

impl React {
    pub fn run(
        &mut self,
        p: &mut Particles,
        inv: &[u32],
        contacts: &[ContactSums],
        table: &MaterialTable,
        rp: &ReactParams,
        out: &mut ReactOutput,
    ) {
        let n = p.len();
        self.fired.clear();
        self.fired.resize(n, 0);
        let impact = &p.impact;
        let data = (
            p.material.as_mut_slice(),
            (
                p.enthalpy.as_mut_slice(),
                (
                    p.temperature.as_mut_slice(),
                    (
                        p.life.as_mut_slice(),
                        (
                            p.flags.as_mut_slice(),
                            (p.vel.as_mut_slice(), (p.bias.as_mut_slice(), self.fired.as_mut_slice())),
                        ),
                    ),
                ),
            ),
        );
        type Chunk<'c> = (
            &'c mut [MaterialId],
            (
                &'c mut [f32],
                (
                    &'c mut [f32],
                    (&'c mut [f32], (&'c mut [u8], (&'c mut [Vec2], (&'c mut [f32], &'c mut [u8])))),
                ),
            ),
        );
        for_chunks(rp.par, data, |s, (mat, (h, (temp, (life, (flags, (vel, (bias, fired))))))): Chunk| {
            for k in 0..mat.len() {
                if flags[k] & flag::DEAD != 0 {
                    continue;
                }
                let mask = contacts[inv[s + k] as usize].mask;
                let old = mat[k];
                let (new, f) = next_material(table, old, mask, &mut h[k], rp);
                fired[k] = if f == 0 && new != old { PHASED } else { f };
                let m = table.get(new);
                if new != old {
                    mat[k] = new;
                    flags[k] = sleep::woken(flags[k]);
                    temp[k] = m.temperature(h[k]);
                    life[k] = m.lifetime.unwrap_or(f32::INFINITY);
                    if m.rigid || table.get(old).rigid {
                        // Solidified particles stop where they are; melted ones start at rest.
                        vel[k] = Vec2::ZERO;
                        bias[k] = 0.0;
                    }
                }
                if let Some(x) = m.explosive
                    && rp.explosives
                    && (temp[k] >= x.ignite_at || impact[s + k] >= x.impact_speed)
                {
                    flags[k] |= flag::DEAD | flag::DETONATED;
                    fired[k] = EXPLODED;
                }
                if rp.lifetimes && m.lifetime.is_some() {
                    life[k] -= rp.dt;
                    if life[k] <= 0.0 {
                        flags[k] |= flag::DEAD;
                    }
                }
            }
        });
        self.report(p, table, out);
        if !out.explosions.is_empty() {
            apply_blasts(p, table, &out.explosions, rp.dt, rp.par);
        }
    }

    /// Counts rules and lists this substep's detonations in slot order (deterministic).
    fn report(&self, p: &Particles, table: &MaterialTable, out: &mut ReactOutput) {
        out.rule_counts.resize(table.reactions().len(), 0);
        out.explosions.clear();
        for (i, &f) in self.fired.iter().enumerate() {
            match f {
                0 => {}
                PHASED => out.phase_changes += 1,
                EXPLODED => {
                    if let Some(x) = table.get(p.material[i]).explosive {
                        out.explosions.push(Blast {
                            centre: p.pos[i],
                            radius: x.radius,
                            impulse: x.impulse,
                            heat: x.heat,
                            only: None,
                        });
                    }
                }
                rule => out.rule_counts[rule as usize - 1] += 1,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::sim::scenes::{self, hex_block, mat};
    use crate::sim::{MaterialId, ParticleWorld, SimConfig};
    use glam::Vec2;

    fn world() -> ParticleWorld {
        scenes::empty("react", 200, 120, SimConfig::serial(), 2000).world
    }

    fn count(w: &ParticleWorld, m: MaterialId) -> usize {
        w.material_ids().iter().filter(|&&x| x == m).count()
    }

    fn run(w: &mut ParticleWorld, ticks: usize) {
        (0..ticks).for_each(|_| w.step());
    }

    #[test]
    fn magma_meets_water_and_forms_rock_and_steam() {
        let mut w = world();
        hex_block(&mut w, mat("water"), 40.0, 114.0, 10, 4, None);
        hex_block(&mut w, mat("magma"), 84.0, 114.0, 10, 4, None);
        let mut sizzles = 0;
        for _ in 0..30 {
            w.step();
            sizzles += w.reaction_counts()[0];
        }
        assert!(
            count(&w, mat("rock")) > 0 && sizzles > 0,
            "rock {} sizzles {sizzles}",
            count(&w, mat("rock"))
        );
        assert!(count(&w, mat("steam")) > 0);
    }

    #[test]
    fn laser_melts_ice_into_water_and_rock_into_magma() {
        let mut w = world();
        hex_block(&mut w, mat("ice"), 20.0, 114.0, 8, 4, None);
        hex_block(&mut w, mat("rock"), 120.0, 114.0, 8, 4, None);
        assert!(w.heat_disc(Vec2::new(34.0, 108.0), 10.0, 5_000.0) > 0.0);
        assert!(w.heat_disc(Vec2::new(134.0, 108.0), 10.0, 20_000.0) > 0.0);
        run(&mut w, 2);
        assert!(count(&w, mat("water")) > 0, "ice melted");
        assert!(count(&w, mat("magma")) > 0, "rock melted");
    }

    #[test]
    fn heated_water_boils_to_steam_and_steam_condenses_on_ice() {
        let mut w = world();
        hex_block(&mut w, mat("water"), 40.0, 114.0, 6, 2, None);
        w.heat_disc(Vec2::new(46.0, 112.0), 20.0, 20_000.0);
        run(&mut w, 2);
        assert!(count(&w, mat("steam")) > 0, "water boiled");
        let mut w = world();
        // A cold ice ceiling with steam rising into it.
        hex_block(&mut w, mat("ice"), 10.0, 20.0, 45, 3, Some(-50.0));
        hex_block(&mut w, mat("steam"), 20.0, 30.0, 20, 1, None);
        run(&mut w, 60);
        assert!(count(&w, mat("water")) > 0, "steam condensed against cold ice");
    }

    #[test]
    fn ice_melts_next_to_magma_which_cools_to_rock() {
        let mut w = world();
        hex_block(&mut w, mat("ice"), 20.0, 114.0, 20, 6, Some(-5.0));
        hex_block(&mut w, mat("magma"), 24.0, 90.0, 18, 3, Some(720.0));
        run(&mut w, 120);
        assert!(count(&w, mat("water")) > 0, "ice melted");
        assert!(count(&w, mat("rock")) > 0, "magma cooled to rock");
    }

    #[test]
    fn magnetic_liquid_and_water_make_toxic_gas() {
        let mut w = world();
        hex_block(&mut w, mat("water"), 40.0, 114.0, 10, 3, None);
        hex_block(&mut w, mat("magnetic_liquid"), 82.0, 114.0, 10, 3, None);
        run(&mut w, 20);
        assert!(count(&w, mat("toxic_gas")) > 0);
        assert!(w.reaction_counts()[1] > 0 || count(&w, mat("toxic_gas")) > 0);
    }

    #[test]
    fn magma_boils_magnetic_liquid_away() {
        let mut w = world();
        hex_block(&mut w, mat("magma"), 40.0, 114.0, 10, 3, None);
        hex_block(&mut w, mat("magnetic_liquid"), 82.0, 114.0, 10, 3, None);
        let (magnetic, magma) = (count(&w, mat("magnetic_liquid")), count(&w, mat("magma")));
        let scorch = w.table().reactions().iter().position(|r| r.name == "scorch").unwrap();
        let mut scorched = 0;
        for _ in 0..60 {
            w.step();
            scorched += w.reaction_counts()[scorch];
        }
        assert!(scorched > 0, "through the scorch rule");
        assert!(count(&w, mat("magnetic_liquid")) < magnetic, "magnetic liquid destroyed");
        assert_eq!(count(&w, mat("magma")), magma, "the magma stays magma");
    }

    #[test]
    fn explosives_detonate_on_heat_and_chain() {
        let mut w = world();
        hex_block(&mut w, mat("explosive"), 20.0, 114.0, 30, 1, None);
        hex_block(&mut w, mat("water"), 150.0, 114.0, 5, 2, None);
        let n0 = count(&w, mat("explosive"));
        w.heat_disc(Vec2::new(20.0, 114.0), 3.0, 1_000.0);
        let mut explosions = 0;
        for _ in 0..60 {
            w.step();
            explosions += w.explosions().len();
        }
        assert_eq!(count(&w, mat("explosive")), 0, "chain reached the far end of {n0}");
        assert_eq!(explosions, n0);
    }

    #[test]
    fn explosive_detonates_on_impact() {
        let mut w = world();
        hex_block(&mut w, mat("explosive"), 100.0, 114.0, 1, 1, None);
        let h = w.spawn_interactor(Vec2::new(60.0, 112.0), 3.0).unwrap();
        for k in 0..10 {
            // A missile: 10 px per tick (600 px/s).
            w.move_interactor(h, Vec2::new(70.0 + 10.0 * k as f32, 112.0));
            w.step();
        }
        assert_eq!(count(&w, mat("explosive")), 0, "hit by a fast interactor");
    }

    #[test]
    fn gas_rises_and_dissipates() {
        let mut w = world();
        let h = w.spawn(mat("toxic_gas"), Vec2::new(100.0, 100.0), Vec2::ZERO).unwrap();
        run(&mut w, 60);
        assert!(w.position(h).unwrap().y < 95.0, "gas rose");
        run(&mut w, 8 * 60);
        assert!(w.position(h).is_none() && w.is_empty(), "gas dissipated after its lifetime");
    }

    #[test]
    fn splash_emits_foam_events() {
        let mut w = world();
        hex_block(&mut w, mat("water"), 10.0, 114.0, 45, 3, None);
        for i in 0..20 {
            w.spawn(mat("water"), Vec2::new(60.0 + 4.0 * i as f32, 20.0), Vec2::new(0.0, 200.0)).unwrap();
        }
        let mut foam = 0;
        for _ in 0..40 {
            w.step();
            foam += w.foam_events().len();
        }
        assert!(foam > 0 && w.foam_events().iter().all(|f| f.strength > 0.0));
    }

    #[test]
    fn spawning_beyond_capacity_is_refused_and_counted() {
        let mut w = scenes::empty("cap", 100, 100, SimConfig::serial(), 3).world;
        for i in 0..5 {
            let r = w.spawn(mat("water"), Vec2::new(20.0 + 5.0 * i as f32, 50.0), Vec2::ZERO);
            assert_eq!(r.is_ok(), i < 3);
        }
        assert_eq!((w.len(), w.refused_spawns()), (3, 2));
        run(&mut w, 1);
        assert_eq!(w.len(), 3);
    }
}
