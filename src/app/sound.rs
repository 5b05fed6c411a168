//! Turns each tick's simulation and game events into sound events: reactions named "sizzle"
//! in the material table (magma meeting water), the strongest splashes, explosions, the
//! ship's overheat warning, rescues, a ship destroyed, pickups, switches and bursting pods. The game knows nothing of audio; this reads what it reports.

use super::scene::FOAM_FULL;
use crate::audio::SoundEvent;
use crate::game::Game;

/// Heat gauge above which the warning beeps (the audio layer spaces the beeps out).
const OVERHEAT_AT: f32 = 0.8;
/// The size a missile's explosion sounds (world px, as the sim's explosions report theirs).
const MISSILE_BLAST_SOUND: f32 = 40.0;
/// An enemy going up sounds like a smaller blast.
const ENEMY_BLAST_SOUND: f32 = 28.0;
/// Splashes per tick worth a sound; the rest of a big splash is the same noise.
const SPLASHES_PER_TICK: usize = 3;

/// The sound events of the tick just run, appended to `out`.
pub fn tick_sounds(game: &mut Game, out: &mut Vec<SoundEvent>) {
    let world = game.particles();
    let sizzles: u32 = world
        .table()
        .reactions()
        .iter()
        .zip(world.reaction_counts())
        .filter(|(rule, _)| rule.name == "sizzle")
        .map(|(_, n)| *n)
        .sum();
    if sizzles > 0 {
        out.push(SoundEvent::Sizzle { count: sizzles });
    }
    let mut splashes: Vec<f32> = world.foam_events().iter().map(|f| f.strength).collect();
    splashes.sort_by(|a, b| b.total_cmp(a));
    out.extend(
        splashes
            .iter()
            .take(SPLASHES_PER_TICK)
            .map(|s| SoundEvent::Splash { strength: (s / FOAM_FULL).min(1.0) }),
    );
    out.extend(world.explosions().iter().map(|e| SoundEvent::Explosion { size: e.radius }));
    if game.ship_heat() > OVERHEAT_AT {
        out.push(SoundEvent::OverheatWarning);
    }
    let report = game.view().report;
    out.extend(std::iter::repeat_n(SoundEvent::Rescue, report.rescued as usize));
    out.extend(std::iter::repeat_n(SoundEvent::ShipDestroyed, report.ships_destroyed as usize));
    out.extend(std::iter::repeat_n(SoundEvent::MissileLaunch, report.missiles_launched as usize));
    out.extend(std::iter::repeat_n(SoundEvent::Pickup, report.pickups as usize));
    out.extend(std::iter::repeat_n(SoundEvent::SwitchThrown, report.switches_thrown as usize));
    out.extend(std::iter::repeat_n(SoundEvent::Splash { strength: 1.0 }, report.pods_burst as usize));
    out.extend(std::iter::repeat_n(
        SoundEvent::Explosion { size: MISSILE_BLAST_SOUND },
        report.missiles_exploded as usize,
    ));
    out.extend(std::iter::repeat_n(
        SoundEvent::Explosion { size: ENEMY_BLAST_SOUND },
        report.enemies_destroyed as usize,
    ));
}
