//! Per-tick aggregation of game sound events into cues: one sizzle per tick whose volume grows
//! with the number of magma-water reactions, the strongest few splashes, explosions pitched by
//! size, rate-limited overheat beeps, and a cap on the voices started per tick.
//!
//! Source: the PixelJunk Shooter talk (GDC 2010) has thousands of particles reacting each frame
//! (magma + water -> rock and steam); one sound per reaction would be noise, so reactions are
//! counted per tick and mapped to a loudness on a logarithmic scale (perceived loudness follows
//! the log of the event rate). Pure functions, so the mapping is unit-tested without a device.

use super::synth::SoundId;

/// Something that makes a sound this tick (plain data, filled by the game from the step).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SoundEvent {
    /// Magma-water reactions this tick.
    Sizzle {
        count: u32,
    },
    /// A foam / sudden-change event, strength 0..1.
    Splash {
        strength: f32,
    },
    MissileLaunch,
    /// Blast radius in world px.
    Explosion {
        size: f32,
    },
    Rescue,
    OverheatWarning,
    ShipDestroyed,
    /// A gem, suit or checkpoint taken.
    Pickup,
    SwitchThrown,
}

/// One sound to start now.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cue {
    pub sound: SoundId,
    /// Linear amplitude 0..1 (converted to decibels for kira).
    pub gain: f32,
    /// Playback rate (1 = as synthesised; bigger explosions play lower).
    pub rate: f32,
}

impl Cue {
    /// The gain in decibels, floored at kira's silence level.
    pub fn decibels(&self) -> f32 {
        if self.gain <= 0.0 { -60.0 } else { (20.0 * libm::log10f(self.gain)).max(-60.0) }
    }
}

/// Sizzle reactions at which the sizzle reaches full volume.
pub const SIZZLE_FULL: u32 = 64;
/// Splash cues per tick (the strongest win).
pub const MAX_SPLASHES: usize = 3;
/// Explosion cues per tick (the biggest win).
pub const MAX_EXPLOSIONS: usize = 4;
/// Cues started per tick at most.
pub const MAX_CUES_PER_TICK: usize = 8;
/// Ticks between overheat beeps (0.5 s at 60 Hz).
pub const OVERHEAT_INTERVAL: u64 = 30;

/// 1 reaction -> 0.2, growing with log(count), full at [`SIZZLE_FULL`] and capped there.
pub fn sizzle_gain(count: u32) -> f32 {
    if count == 0 {
        return 0.0;
    }
    let t = libm::logf(count as f32) / libm::logf(SIZZLE_FULL as f32);
    (0.2 + 0.8 * t).min(1.0)
}

/// Splash loudness from foam strength (non-finite counts as none).
pub fn splash_gain(strength: f32) -> f32 {
    if strength.is_finite() { 0.15 + 0.85 * strength.clamp(0.0, 1.0) } else { 0.0 }
}

/// Bigger blasts are louder and lower.
pub fn explosion_cue(size: f32) -> Cue {
    let size = if size.is_finite() { size.max(0.0) } else { 0.0 };
    Cue {
        sound: SoundId::Explosion,
        gain: (0.35 + size / 48.0).min(1.0),
        rate: (1.3 - size / 100.0).clamp(0.6, 1.3),
    }
}

/// State carried between ticks.
#[derive(Clone, Debug, Default)]
pub struct MixState {
    pub tick: u64,
    last_overheat: Option<u64>,
}

/// Same-kind events within a tick merge into one cue whose gain grows a little with the count.
fn repeated(sound: SoundId, n: usize, base: f32) -> Option<Cue> {
    (n > 0).then(|| Cue { sound, gain: (base + 0.1 * (n as f32 - 1.0)).min(1.0), rate: 1.0 })
}

/// Turns one tick's events into cues, most important first, at most [`MAX_CUES_PER_TICK`].
pub fn plan(events: &[SoundEvent], state: &mut MixState) -> Vec<Cue> {
    let tick = state.tick;
    state.tick += 1;
    let mut sizzles = 0u32;
    let mut splashes: Vec<f32> = Vec::new();
    let mut blasts: Vec<f32> = Vec::new();
    let (mut launches, mut rescues, mut deaths, mut overheat) = (0, 0, 0, false);
    let (mut pickups, mut switches) = (0, 0);
    for e in events {
        match *e {
            SoundEvent::Sizzle { count } => sizzles = sizzles.saturating_add(count),
            SoundEvent::Splash { strength } => splashes.push(splash_gain(strength)),
            SoundEvent::Explosion { size } => blasts.push(if size.is_finite() { size } else { 0.0 }),
            SoundEvent::MissileLaunch => launches += 1,
            SoundEvent::Rescue => rescues += 1,
            SoundEvent::ShipDestroyed => deaths += 1,
            SoundEvent::OverheatWarning => overheat = true,
            SoundEvent::Pickup => pickups += 1,
            SoundEvent::SwitchThrown => switches += 1,
        }
    }
    let mut cues = Vec::new();
    cues.extend(repeated(SoundId::ShipDestroyed, deaths, 1.0));
    cues.extend(repeated(SoundId::Rescue, rescues, 0.8));
    cues.extend(repeated(SoundId::Switch, switches, 0.8));
    cues.extend(repeated(SoundId::Pickup, pickups, 0.6));
    if overheat && state.last_overheat.is_none_or(|t| tick - t >= OVERHEAT_INTERVAL) {
        state.last_overheat = Some(tick);
        cues.push(Cue { sound: SoundId::OverheatWarning, gain: 0.7, rate: 1.0 });
    }
    // Sorting by value with total_cmp is deterministic (no NaN reached here).
    blasts.sort_by(|a, b| b.total_cmp(a));
    cues.extend(blasts.iter().take(MAX_EXPLOSIONS).map(|&s| explosion_cue(s)));
    cues.extend(repeated(SoundId::MissileLaunch, launches, 0.6));
    if sizzles > 0 {
        cues.push(Cue { sound: SoundId::Sizzle, gain: sizzle_gain(sizzles), rate: 1.0 });
    }
    splashes.sort_by(|a, b| b.total_cmp(a));
    cues.extend(splashes.iter().filter(|&&g| g > 0.0).take(MAX_SPLASHES).map(|&gain| Cue {
        sound: SoundId::Splash,
        gain,
        rate: 1.0,
    }));
    cues.truncate(MAX_CUES_PER_TICK);
    cues
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one(e: SoundEvent) -> Vec<Cue> {
        plan(&[e], &mut MixState::default())
    }

    #[test]
    fn each_event_kind_maps_to_its_sound_at_its_volume() {
        let cases = [
            (SoundEvent::Sizzle { count: 3 }, SoundId::Sizzle, sizzle_gain(3)),
            (SoundEvent::Splash { strength: 0.5 }, SoundId::Splash, 0.575),
            (SoundEvent::MissileLaunch, SoundId::MissileLaunch, 0.6),
            (SoundEvent::Explosion { size: 12.0 }, SoundId::Explosion, 0.6),
            (SoundEvent::Rescue, SoundId::Rescue, 0.8),
            (SoundEvent::OverheatWarning, SoundId::OverheatWarning, 0.7),
            (SoundEvent::ShipDestroyed, SoundId::ShipDestroyed, 1.0),
            (SoundEvent::Pickup, SoundId::Pickup, 0.6),
            (SoundEvent::SwitchThrown, SoundId::Switch, 0.8),
        ];
        for (event, sound, gain) in cases {
            let cues = one(event);
            assert_eq!(cues.len(), 1, "{event:?}");
            assert_eq!(cues[0].sound, sound);
            assert!((cues[0].gain - gain).abs() < 1e-6, "{event:?}: gain {} want {gain}", cues[0].gain);
        }
        assert!(one(SoundEvent::Sizzle { count: 0 }).is_empty());
        // Three launches in one tick are one louder cue, not three.
        let cues = plan(&[SoundEvent::MissileLaunch; 3], &mut MixState::default());
        assert_eq!(cues.len(), 1);
        assert!((cues[0].gain - 0.8).abs() < 1e-6);
    }

    #[test]
    fn sizzles_aggregate_to_one_cue_louder_with_count_and_capped() {
        let g1 = sizzle_gain(1);
        let g50 = sizzle_gain(50);
        assert!((g1 - 0.2).abs() < 1e-6);
        assert!((g50 - (0.2 + 0.8 * libm::logf(50.0) / libm::logf(64.0))).abs() < 1e-6);
        assert!(g50 > g1 + 0.7, "{g1} vs {g50}");
        assert_eq!(sizzle_gain(64), 1.0);
        assert_eq!(sizzle_gain(u32::MAX), 1.0);
        // Fifty one-reaction events in a tick are one cue at the 50-reaction volume.
        let events = vec![SoundEvent::Sizzle { count: 1 }; 50];
        let cues = plan(&events, &mut MixState::default());
        assert_eq!(cues.len(), 1);
        assert_eq!(cues[0].gain, g50);
        assert!((Cue { gain: 1.0, ..cues[0] }.decibels()).abs() < 1e-6);
        assert!((Cue { gain: 0.1, ..cues[0] }.decibels() + 20.0).abs() < 1e-4);
    }

    #[test]
    fn voices_per_tick_are_capped_and_the_loudest_win() {
        let mut events: Vec<SoundEvent> =
            (0..40).map(|i| SoundEvent::Splash { strength: i as f32 / 40.0 }).collect();
        events.extend((0..10).map(|i| SoundEvent::Explosion { size: i as f32 * 10.0 }));
        events.push(SoundEvent::Sizzle { count: 5 });
        let cues = plan(&events, &mut MixState::default());
        assert_eq!(cues.len(), MAX_CUES_PER_TICK);
        let booms: Vec<&Cue> = cues.iter().filter(|c| c.sound == SoundId::Explosion).collect();
        assert_eq!(booms.len(), MAX_EXPLOSIONS);
        assert_eq!(booms[0].gain, 1.0, "the biggest blast comes first");
        assert!(booms[0].rate < booms[3].rate, "bigger blasts play lower");
        let splashes = cues.iter().filter(|c| c.sound == SoundId::Splash).count();
        assert!(splashes <= MAX_SPLASHES);
        assert!(cues.iter().any(|c| c.sound == SoundId::Sizzle));
    }

    #[test]
    fn overheat_beeps_at_most_every_half_second() {
        let mut state = MixState::default();
        let beeps = (0..120).filter(|_| !plan(&[SoundEvent::OverheatWarning], &mut state).is_empty()).count();
        assert_eq!(beeps, 4, "120 ticks of overheating beep at ticks 0, 30, 60, 90");
    }

    #[test]
    fn bad_numbers_do_not_make_noise() {
        assert!(one(SoundEvent::Splash { strength: f32::NAN }).is_empty());
        let c = explosion_cue(f32::INFINITY);
        assert!(c.gain.is_finite() && c.rate.is_finite());
        assert_eq!(one(SoundEvent::Explosion { size: f32::NAN })[0].gain, 0.35);
    }
}
