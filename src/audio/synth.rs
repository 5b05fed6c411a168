//! Sound effects and the music loop synthesised in code: noise bursts (sizzle, splash,
//! explosion), chirps (missile launch, ship destroyed, a switch's clunk), square- and
//! triangle-wave beeps and arpeggios (overheat warning, rescue, pickups) and a short chiptune
//! loop. A seeded xorshift32 generator makes every sample
//! identical from run to run, so there are no binary assets to ship.
//!
//! Source: the PixelJunk Shooter talk (GDC 2010) names the events that make sound -- magma meeting
//! water, splashes from the step's sudden-change (foam) events, missiles, rescues, overheating; the
//! synthesis is classic subtractive/chip technique (one-pole filters, exponential envelopes,
//! square and triangle oscillators). xorshift32 is Marsaglia, "Xorshift RNGs" (JSS 2003).

use std::f32::consts::TAU;

use kira::Frame;

/// Sample rate of every synthesised sound.
pub const SAMPLE_RATE: u32 = 44_100;

/// Every sound the game can make.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum SoundId {
    Sizzle,
    Splash,
    MissileLaunch,
    Explosion,
    Rescue,
    OverheatWarning,
    ShipDestroyed,
    /// A gem, suit or checkpoint taken.
    Pickup,
    /// A switch thrown.
    Switch,
    Music,
}

impl SoundId {
    pub const ALL: [SoundId; 10] = [
        SoundId::Sizzle,
        SoundId::Splash,
        SoundId::MissileLaunch,
        SoundId::Explosion,
        SoundId::Rescue,
        SoundId::OverheatWarning,
        SoundId::ShipDestroyed,
        SoundId::Pickup,
        SoundId::Switch,
        SoundId::Music,
    ];

    /// Length in seconds of the synthesised sound.
    pub fn duration(self) -> f32 {
        match self {
            SoundId::Sizzle => 0.6,
            SoundId::Splash => 0.35,
            SoundId::MissileLaunch => 0.4,
            SoundId::Explosion => 0.9,
            SoundId::Rescue => 0.5,
            SoundId::OverheatWarning => 0.3,
            SoundId::ShipDestroyed => 1.2,
            SoundId::Pickup => 0.25,
            SoundId::Switch => 0.3,
            SoundId::Music => MUSIC_BARS as f32 * 4.0 * 60.0 / MUSIC_BPM,
        }
    }
}

const MUSIC_BPM: f32 = 120.0;
const MUSIC_BARS: usize = 4;

/// Marsaglia's xorshift32; never zero state.
struct Noise(u32);

impl Noise {
    fn new(seed: u32) -> Noise {
        Noise(seed.max(1))
    }

    /// Uniform in [-1, 1).
    fn next(&mut self) -> f32 {
        let mut x = self.0;
        x ^= x << 13;
        x ^= x >> 17;
        x ^= x << 5;
        self.0 = x;
        (x >> 8) as f32 / (1u32 << 23) as f32 - 1.0
    }
}

fn frames(seconds: f32) -> usize {
    (seconds * SAMPLE_RATE as f32).round() as usize
}

/// Attack-then-exponential-decay envelope at time `t` (seconds).
fn envelope(t: f32, attack: f32, decay: f32) -> f32 {
    if t < attack { t / attack } else { libm::expf(-(t - attack) / decay) }
}

fn square(phase: f32) -> f32 {
    if phase.fract() < 0.5 { 1.0 } else { -1.0 }
}

fn triangle(phase: f32) -> f32 {
    4.0 * (phase.fract() - 0.5).abs() - 1.0
}

/// Fades the last few ms so a sound never ends on a click.
fn fade_tail(samples: &mut [f32]) {
    let n = frames(0.01).min(samples.len());
    let len = samples.len();
    for (i, s) in samples[len - n..].iter_mut().enumerate() {
        *s *= 1.0 - i as f32 / n as f32;
    }
}

/// Scales to the given peak so every effect has a known loudness before gain is applied.
fn normalise(samples: &mut [f32], peak: f32) {
    let max = samples.iter().fold(0.0f32, |m, s| m.max(s.abs()));
    if max > 0.0 {
        samples.iter_mut().for_each(|s| *s *= peak / max);
    }
}

/// Frequency sweep from `f0` to `f1` Hz (exponential) with a waveform.
fn chirp(out: &mut [f32], f0: f32, f1: f32, wave: fn(f32) -> f32) {
    let n = out.len() as f32;
    let mut phase = 0.0f32;
    for (i, s) in out.iter_mut().enumerate() {
        let f = f0 * libm::powf(f1 / f0, i as f32 / n);
        phase += f / SAMPLE_RATE as f32;
        *s += wave(phase);
    }
}

fn sizzle(out: &mut [f32], noise: &mut Noise) {
    // High-passed noise (first difference) with random crackles, swelling then dying.
    let mut last = 0.0;
    for (i, s) in out.iter_mut().enumerate() {
        let t = i as f32 / SAMPLE_RATE as f32;
        let n = noise.next();
        let hiss = n - last;
        last = n;
        let crackle = if noise.next() > 0.995 { noise.next() * 3.0 } else { 0.0 };
        *s = (hiss * 0.5 + crackle) * envelope(t, 0.03, 0.25);
    }
}

fn splash(out: &mut [f32], noise: &mut Noise) {
    // Low-passed noise burst plus a falling "bloop".
    let mut lp = 0.0;
    let mut bloop = vec![0.0; out.len()];
    chirp(&mut bloop, 420.0, 140.0, |p| libm::sinf(p * TAU));
    for (i, s) in out.iter_mut().enumerate() {
        let t = i as f32 / SAMPLE_RATE as f32;
        lp += 0.2 * (noise.next() - lp);
        *s = (lp * 1.5 + bloop[i] * 0.5) * envelope(t, 0.005, 0.08);
    }
}

fn explosion(out: &mut [f32], noise: &mut Noise) {
    // Brown noise (integrated, leaky) and a 55 Hz thump.
    let mut brown = 0.0;
    for (i, s) in out.iter_mut().enumerate() {
        let t = i as f32 / SAMPLE_RATE as f32;
        brown = brown * 0.995 + noise.next() * 0.1;
        let thump = libm::sinf(t * 55.0 * TAU) * envelope(t, 0.002, 0.15);
        *s = brown * envelope(t, 0.004, 0.3) + thump;
    }
}

fn launch(out: &mut [f32], noise: &mut Noise) {
    chirp(out, 200.0, 1200.0, square);
    for (i, s) in out.iter_mut().enumerate() {
        let t = i as f32 / SAMPLE_RATE as f32;
        *s = (*s * 0.35 + noise.next() * 0.4) * envelope(t, 0.01, 0.15);
    }
}

/// A heavy lever: a falling square chirp with a burst of noise, short.
fn clunk(out: &mut [f32], noise: &mut Noise) {
    chirp(out, 320.0, 110.0, square);
    for (i, s) in out.iter_mut().enumerate() {
        let t = i as f32 / SAMPLE_RATE as f32;
        *s = (*s * 0.6 + noise.next() * 0.3) * envelope(t, 0.002, 0.06);
    }
}

fn destroyed(out: &mut [f32], noise: &mut Noise) {
    chirp(out, 800.0, 80.0, square);
    for (i, s) in out.iter_mut().enumerate() {
        let t = i as f32 / SAMPLE_RATE as f32;
        *s = (*s * 0.5 + noise.next() * 0.5) * envelope(t, 0.005, 0.45);
    }
}

/// Adds a note sequence (MIDI numbers, 0 = rest), each note `len` seconds with a short
/// plucked decay, in waveform `wave` at `gain`.
fn sequence(out: &mut [f32], midi: &[u8], len: f32, wave: fn(f32) -> f32, gain: f32) {
    let per = frames(len);
    for (k, &m) in midi.iter().enumerate().filter(|(_, m)| **m != 0) {
        let f = 440.0 * libm::powf(2.0, (f32::from(m) - 69.0) / 12.0);
        for i in 0..per {
            let Some(s) = out.get_mut(k * per + i) else {
                return;
            };
            let t = i as f32 / SAMPLE_RATE as f32;
            *s += wave(t * f) * gain * envelope(t, 0.004, len * 0.55);
        }
    }
}

fn music(out: &mut [f32]) {
    // Four bars of A minor: triangle bass on quarter notes, square lead on eighths.
    let beat = 60.0 / MUSIC_BPM;
    let bass: [u8; 16] = [45, 45, 52, 45, 41, 41, 48, 41, 43, 43, 50, 43, 40, 40, 47, 40];
    let lead: [u8; 32] = [
        69, 72, 76, 72, 69, 72, 76, 79, 65, 69, 72, 69, 65, 69, 72, 77, 67, 71, 74, 71, 67, 71, 74, 79, 64,
        68, 71, 68, 64, 68, 71, 76,
    ];
    sequence(out, &bass, beat, triangle, 0.6);
    sequence(out, &lead, beat / 2.0, square, 0.18);
}

/// The mono samples of one sound, peak-normalised (music quieter than effects).
pub fn samples(id: SoundId) -> Vec<f32> {
    let mut out = vec![0.0f32; frames(id.duration())];
    let mut noise = Noise::new(0x9E37_79B9 ^ id as u32);
    match id {
        SoundId::Sizzle => sizzle(&mut out, &mut noise),
        SoundId::Splash => splash(&mut out, &mut noise),
        SoundId::MissileLaunch => launch(&mut out, &mut noise),
        SoundId::Explosion => explosion(&mut out, &mut noise),
        SoundId::Rescue => sequence(&mut out, &[72, 76, 79, 84], 0.125, square, 1.0),
        SoundId::OverheatWarning => sequence(&mut out, &[81, 0, 81], 0.1, square, 1.0),
        SoundId::ShipDestroyed => destroyed(&mut out, &mut noise),
        SoundId::Pickup => sequence(&mut out, &[84, 91], 0.1, triangle, 1.0),
        SoundId::Switch => clunk(&mut out, &mut noise),
        SoundId::Music => music(&mut out),
    }
    if id != SoundId::Music {
        fade_tail(&mut out);
    }
    normalise(&mut out, if id == SoundId::Music { 0.5 } else { 0.9 });
    out
}

/// The stereo frames kira plays.
pub fn frames_of(id: SoundId) -> Vec<Frame> {
    samples(id).into_iter().map(|s| Frame { left: s, right: s }).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rms(s: &[f32]) -> f32 {
        (s.iter().map(|x| x * x).sum::<f32>() / s.len() as f32).sqrt()
    }

    #[test]
    fn every_sound_is_audible_finite_and_as_long_as_declared() {
        for id in SoundId::ALL {
            let s = samples(id);
            let secs = s.len() as f32 / SAMPLE_RATE as f32;
            assert!((secs - id.duration()).abs() < 1e-3, "{id:?}: {secs} s");
            assert!(s.iter().all(|x| x.is_finite()), "{id:?} has non-finite samples");
            let peak = s.iter().fold(0.0f32, |m, x| m.max(x.abs()));
            assert!(peak <= 0.9 + 1e-6, "{id:?} peak {peak}");
            assert!(rms(&s) > 0.02, "{id:?} is near silent: rms {}", rms(&s));
        }
        assert!((SoundId::Music.duration() - 8.0).abs() < 1e-6);
    }

    #[test]
    fn synthesis_is_deterministic_and_sounds_differ() {
        assert_eq!(samples(SoundId::Sizzle), samples(SoundId::Sizzle));
        let a = samples(SoundId::Splash);
        let b = samples(SoundId::Explosion);
        assert_ne!(a[..1000], b[..1000]);
    }

    #[test]
    fn effects_end_silently_and_explosions_are_low() {
        for id in SoundId::ALL.into_iter().filter(|&i| i != SoundId::Music) {
            let s = samples(id);
            assert!(s[s.len() - 1].abs() < 0.01, "{id:?} ends with a click");
        }
        // Zero crossings per second: the explosion rumbles far lower than the sizzle hisses.
        let crossings = |s: &[f32]| s.windows(2).filter(|w| (w[0] < 0.0) != (w[1] < 0.0)).count();
        let boom = samples(SoundId::Explosion);
        let hiss = samples(SoundId::Sizzle);
        let per_s = |s: &[f32]| crossings(s) as f32 / (s.len() as f32 / SAMPLE_RATE as f32);
        assert!(per_s(&boom) * 5.0 < per_s(&hiss), "{} vs {}", per_s(&boom), per_s(&hiss));
    }
}
