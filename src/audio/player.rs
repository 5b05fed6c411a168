//! `Audio`: plays the per-tick sound cues through kira 0.12 on the sound card, or through kira's
//! mock backend when there is none (headless runs, CI, tests), keeping at most [`MAX_VOICES`]
//! effects alive and an optional music loop.
//!
//! Source: kira 0.12 (`AudioManager<CpalBackend>`, `AudioManager<MockBackend>`,
//! `StaticSoundData` from in-memory frames, `StaticSoundSettings::volume/playback_rate/
//! loop_region`); the events are the PixelJunk Shooter ones (GDC 2010 talk) aggregated by
//! [`super::mix::plan`]. Without a sound card cpal returns `DeviceNotAvailable`: one `log::warn!`
//! and the game continues silently.

use std::sync::Arc;

use kira::backend::mock::{MockBackend, MockBackendSettings};
use kira::sound::PlaybackState;
use kira::sound::static_sound::{StaticSoundData, StaticSoundHandle, StaticSoundSettings};
use kira::{AudioManager, AudioManagerSettings, DefaultBackend, Tween};

use super::mix::{Cue, MixState, SoundEvent, plan};
use super::synth::{self, SoundId};

/// The music loop's level under the effects, dB.
const MUSIC_DB: f32 = -6.0;
/// kira's silence.
const SILENT_DB: f32 = -60.0;

/// Effects playing at once at most (music not counted); new cues beyond it are dropped.
pub const MAX_VOICES: usize = 16;
/// The mock backend renders one 1/60 s tick per `process()` call at this rate
/// (128-frame internal buffer x 60 Hz), so silent sounds end on the game's clock.
const MOCK_SAMPLE_RATE: u32 = 128 * 60;

/// Where sound goes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AudioMode {
    /// The default sound card (falls back to `Silent` when there is none).
    Device,
    /// kira's mock backend: everything is mixed, nothing is heard.
    Silent,
}

// Boxed: the mock backend's manager is several KB and the enum lives for the whole game.
enum Manager {
    Device(Box<AudioManager<DefaultBackend>>),
    Silent(Box<AudioManager<MockBackend>>),
    /// Not even the mock backend started; every call is a no-op.
    Off,
}

pub struct Audio {
    manager: Manager,
    bank: Vec<(SoundId, StaticSoundData)>,
    state: MixState,
    voices: Vec<StaticSoundHandle>,
    music: Option<StaticSoundHandle>,
    /// The cues started on the last `play` call (for tests and debug overlays).
    pub last_cues: Vec<Cue>,
    /// Cues dropped because [`MAX_VOICES`] were busy.
    pub dropped: u64,
    /// The player's volumes, dB added to the music and to every effect.
    music_db: f32,
    effects_db: f32,
}

fn silent_manager() -> Manager {
    let settings = AudioManagerSettings {
        backend_settings: MockBackendSettings { sample_rate: MOCK_SAMPLE_RATE },
        ..AudioManagerSettings::default()
    };
    match AudioManager::<MockBackend>::new(settings) {
        Ok(mut m) => {
            m.backend_mut().on_start_processing();
            Manager::Silent(Box::new(m))
        }
        Err(()) => Manager::Off,
    }
}

impl Audio {
    /// Starts audio; `Device` without a usable sound card logs one warning and runs silent.
    pub fn new(mode: AudioMode) -> Audio {
        let manager = match mode {
            AudioMode::Silent => silent_manager(),
            AudioMode::Device => match AudioManager::<DefaultBackend>::new(AudioManagerSettings::default()) {
                Ok(m) => Manager::Device(Box::new(m)),
                Err(e) => {
                    log::warn!("no audio device ({e}); continuing without sound");
                    silent_manager()
                }
            },
        };
        let bank = SoundId::ALL
            .iter()
            .map(|&id| {
                let data = StaticSoundData {
                    sample_rate: synth::SAMPLE_RATE,
                    frames: Arc::from(synth::frames_of(id)),
                    settings: StaticSoundSettings::default(),
                    slice: None,
                };
                (id, data)
            })
            .collect();
        Audio {
            manager,
            bank,
            state: MixState::default(),
            voices: Vec::new(),
            music: None,
            last_cues: Vec::new(),
            dropped: 0,
            music_db: 0.0,
            effects_db: 0.0,
        }
    }

    /// The mode actually in use (`Silent` after a device fallback).
    pub fn mode(&self) -> AudioMode {
        match self.manager {
            Manager::Device(_) => AudioMode::Device,
            Manager::Silent(_) | Manager::Off => AudioMode::Silent,
        }
    }

    fn data(&self, id: SoundId) -> Option<StaticSoundData> {
        self.bank.iter().find(|(i, _)| *i == id).map(|(_, d)| d.clone())
    }

    fn start(&mut self, data: StaticSoundData) -> Option<StaticSoundHandle> {
        match &mut self.manager {
            Manager::Device(m) => m.play(data).ok(),
            Manager::Silent(m) => m.play(data).ok(),
            Manager::Off => None,
        }
    }

    /// Effects still sounding.
    pub fn active_voices(&self) -> usize {
        self.voices.len()
    }

    /// Plays one tick's events (call once per 60 Hz tick, even with no events, so the silent
    /// backend advances). Returns the cues started.
    pub fn play(&mut self, events: &[SoundEvent]) -> &[Cue] {
        if let Manager::Silent(m) = &mut self.manager {
            // One tick of mixing: finished sounds report Stopped and free their voice.
            m.backend_mut().on_start_processing();
            m.backend_mut().process();
        }
        self.voices.retain(|h| h.state() != PlaybackState::Stopped);
        let cues = plan(events, &mut self.state);
        self.last_cues.clear();
        for cue in cues {
            if self.voices.len() >= MAX_VOICES {
                self.dropped += 1;
                continue;
            }
            let Some(data) = self.data(cue.sound) else {
                continue;
            };
            let volume = (cue.decibels() + self.effects_db).max(SILENT_DB);
            let data = data.volume(volume).playback_rate(f64::from(cue.rate));
            if let Some(handle) = self.start(data) {
                self.voices.push(handle);
                self.last_cues.push(cue);
            }
        }
        &self.last_cues
    }

    /// Starts or stops the music loop.
    pub fn set_music(&mut self, on: bool) {
        if !on {
            if let Some(mut h) = self.music.take() {
                h.stop(Tween::default());
            }
            return;
        }
        if self.music.is_some() {
            return;
        }
        if let Some(data) = self.data(SoundId::Music) {
            self.music = self.start(data.loop_region(..).volume(self.music_volume()));
        }
    }

    /// The player's music and effects volumes, dB (0 as mixed, -60 silent).
    pub fn set_volumes(&mut self, music_db: f32, effects_db: f32) {
        (self.music_db, self.effects_db) = (music_db, effects_db);
        let volume = self.music_volume();
        if let Some(h) = self.music.as_mut() {
            h.set_volume(volume, Tween::default());
        }
    }

    fn music_volume(&self) -> f32 {
        (MUSIC_DB + self.music_db).max(SILENT_DB)
    }

    /// Whether the music loop is playing.
    pub fn music_playing(&self) -> bool {
        self.music.as_ref().is_some_and(|h| h.state() != PlaybackState::Stopped)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn device_mode_without_a_sound_card_falls_back_without_panicking() {
        let mut a = Audio::new(AudioMode::Device);
        // On this machine there is no card; on a desktop Device stays. Both must play.
        let cues = a.play(&[SoundEvent::Rescue]).to_vec();
        assert_eq!(cues.len(), 1);
        assert_eq!(cues[0].sound, SoundId::Rescue);
    }

    #[test]
    fn silent_backend_caps_voices_and_frees_them_as_sounds_end() {
        let mut a = Audio::new(AudioMode::Silent);
        assert_eq!(a.mode(), AudioMode::Silent);
        let burst = [
            SoundEvent::Explosion { size: 40.0 },
            SoundEvent::Explosion { size: 20.0 },
            SoundEvent::MissileLaunch,
            SoundEvent::Sizzle { count: 12 },
            SoundEvent::Splash { strength: 1.0 },
        ];
        for _ in 0..4 {
            a.play(&burst);
        }
        assert_eq!(a.active_voices(), MAX_VOICES);
        assert_eq!(a.dropped, 4 * 5 - MAX_VOICES as u64);
        // The longest effect (explosion at rate 0.9, 1 s) is over after 90 ticks.
        for _ in 0..90 {
            a.play(&[]);
        }
        assert_eq!(a.active_voices(), 0);
        assert_eq!(a.play(&[SoundEvent::Sizzle { count: 50 }]).len(), 1);
    }

    #[test]
    fn music_loops_until_switched_off() {
        let mut a = Audio::new(AudioMode::Silent);
        a.set_music(true);
        a.set_music(true);
        // Ten seconds of ticks: longer than the 8 s loop, still playing.
        for _ in 0..600 {
            a.play(&[]);
        }
        assert!(a.music_playing());
        a.set_music(false);
        assert!(!a.music_playing());
    }
}
