//! The game around the levels as a state machine: title, level select, settings, playing,
//! paused and the end of a level. It owns the run being played (and a live preview of a level
//! behind the menus), the player's progress and settings, and each run's recording. It is
//! driven one 60 Hz tick at a time by the `InputFrame`s the game takes, so a test drives it
//! exactly as a player does; the window draws its `ShellView`.

use std::path::PathBuf;

use super::campaign::{Campaign, key_of};
use super::menu::{Nav, NavReader};
use super::progress::Progress;
use super::settings::{Settings, step_volume};
use super::store::{self, DataDir};
use crate::game::{Game, LevelResult, Outcome};
use crate::input::{InputFrame, KeyAction, button};
use crate::level::Level;
use crate::replay::{Recorder, header_for};
use crate::sim::MaterialTable;
use winit::keyboard::KeyCode;

mod screens;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Screen {
    Title,
    LevelSelect,
    Settings,
    Playing,
    Paused,
    Ended,
}

impl Screen {
    /// Whether the screen shows a run of a level (playing it, paused or at its end) rather
    /// than the menus in front of the preview.
    pub fn in_run(self) -> bool {
        matches!(self, Screen::Playing | Screen::Paused | Screen::Ended)
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Action {
    Campaign,
    Settings,
    Quit,
    Start(usize),
    Back,
    Resume,
    Restart,
    LevelSelect,
    Next,
    SaveReplay,
    Music,
    Effects,
    Fullscreen,
    Rebind(KeyAction),
}

struct Item {
    label: String,
    enabled: bool,
    action: Action,
}

impl Item {
    fn new(label: impl Into<String>, action: Action) -> Item {
        Item { label: label.into(), enabled: true, action }
    }
}

/// What the window draws of the shell: plain data.
#[derive(Clone, Debug, PartialEq)]
pub struct ShellView {
    pub screen: Screen,
    pub title: String,
    pub lines: Vec<String>,
    /// Label and whether it can be chosen.
    pub items: Vec<(String, bool)>,
    pub focus: usize,
    /// The last thing the shell has to tell (a saved replay, a locked level, a file problem).
    pub notice: Option<String>,
}

pub struct ShellOptions {
    pub materials: MaterialTable,
    pub campaign: Campaign,
    /// Where progress, settings and saved replays live; `None` keeps nothing.
    pub data: Option<DataDir>,
    /// Record every run to this file (`play --record`) instead of offering to save it.
    pub record: Option<PathBuf>,
}

/// One attempt at a level.
struct Run {
    stage: Option<usize>,
    level: Level,
    game: Game,
    recorder: Option<Recorder>,
    saved: Option<PathBuf>,
    result: Option<LevelResult>,
}

pub struct Shell {
    materials: MaterialTable,
    campaign: Campaign,
    data: Option<DataDir>,
    record: Option<PathBuf>,
    progress: Progress,
    settings: Settings,
    screen: Screen,
    focus: usize,
    rebinding: Option<KeyAction>,
    run: Option<Run>,
    /// The level shown, live, behind the title and the level select.
    backdrop: Option<(usize, Game)>,
    nav: NavReader,
    notice: Option<String>,
    /// Counts the games shown: the window re-sends the walls when it changes.
    generation: u64,
    quit: bool,
}

impl Shell {
    /// Opens on the title screen, with the progress and settings found in the data folder
    /// (damaged ones are replaced by defaults; `warnings` says so).
    pub fn new(opts: ShellOptions) -> (Shell, Vec<String>) {
        let mut warnings = Vec::new();
        let (progress, settings) = match &opts.data {
            Some(d) => {
                let (progress, w1) = store::load_or_default(&d.progress(), Progress::check);
                let (settings, w2) = store::load_or_default(&d.settings(), Settings::check);
                warnings.extend(w1.into_iter().chain(w2));
                (progress, settings)
            }
            None => (Progress::default(), Settings::default()),
        };
        let mut shell = Shell {
            materials: opts.materials,
            campaign: opts.campaign,
            data: opts.data,
            record: opts.record,
            progress,
            settings,
            screen: Screen::Title,
            focus: 0,
            rebinding: None,
            run: None,
            backdrop: None,
            nav: NavReader::default(),
            notice: warnings.last().cloned(),
            generation: 0,
            quit: false,
        };
        shell.show_backdrop(0);
        (shell, warnings)
    }

    pub fn screen(&self) -> Screen {
        self.screen
    }

    pub fn progress(&self) -> &Progress {
        &self.progress
    }

    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    pub fn campaign(&self) -> &Campaign {
        &self.campaign
    }

    pub fn quit_requested(&self) -> bool {
        self.quit
    }

    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// The game on screen: the run's, or the preview behind the menus.
    pub fn game_mut(&mut self) -> Option<&mut Game> {
        if self.in_run() {
            self.run.as_mut().map(|r| &mut r.game)
        } else {
            self.backdrop.as_mut().map(|(_, g)| g)
        }
    }

    /// The name of the level being played, or of the one previewed.
    pub fn level_name(&self) -> &str {
        match (&self.run, &self.backdrop) {
            (Some(run), _) if self.in_run() => &run.level.file.name,
            (_, Some((i, _))) => &self.campaign.stages[*i].level.file.name,
            _ => "",
        }
    }

    fn in_run(&self) -> bool {
        self.screen.in_run()
    }

    /// Plays `level` now (from the command line); `stage` when the campaign has it.
    pub fn play(&mut self, level: Level, stage: Option<usize>) {
        self.close_run();
        let game = Game::new(&level, self.materials.clone());
        let recorder = self.start_recording(&level, &game);
        self.run = Some(Run { stage, level, game, recorder, saved: None, result: None });
        self.generation += 1;
        self.screen = Screen::Playing;
        self.focus = 0;
    }

    /// One 60 Hz tick. True when the run's game advanced (its sounds are due).
    pub fn tick(&mut self, input: InputFrame) -> bool {
        let navs = self.nav.read(input);
        if self.screen == Screen::Playing {
            if navs.contains(&Nav::Restart) {
                self.restart();
                return false;
            }
            return self.step_run(InputFrame { buttons: input.buttons & !button::RESTART, ..input });
        }
        for nav in navs {
            self.navigate(nav);
        }
        let previewing = !self.in_run();
        if let Some((_, game)) = self.backdrop.as_mut().filter(|_| previewing) {
            game.step(InputFrame::NEUTRAL);
        }
        false
    }

    /// The window lost focus: a level being played pauses.
    pub fn focus_lost(&mut self) {
        if self.screen == Screen::Playing {
            self.step_run(InputFrame { buttons: button::PAUSE, ..InputFrame::NEUTRAL });
        }
    }

    /// Whether the next key pressed is to be bound (`bind_key`) rather than played.
    pub fn wants_key(&self) -> bool {
        self.rebinding.is_some()
    }

    /// Binds `key` to the action being rebound; Escape cancels.
    pub fn bind_key(&mut self, key: KeyCode) {
        let Some(action) = self.rebinding.take() else { return };
        if key == KeyCode::Escape {
            return;
        }
        self.settings.keys.bind(action, key);
        self.save_settings();
    }

    pub fn toggle_fullscreen(&mut self) {
        self.settings.fullscreen = !self.settings.fullscreen;
        self.save_settings();
    }

    /// What the window shows of the shell.
    pub fn view(&self) -> ShellView {
        let (title, lines) = self.heading();
        ShellView {
            screen: self.screen,
            title,
            lines,
            items: self.items().into_iter().map(|i| (i.label, i.enabled)).collect(),
            focus: self.focus,
            notice: self.notice.clone(),
        }
    }

    /// Steps the run with `frame`, recording it, and follows it into pause or its end. True
    /// when the game's clock advanced (a pausing tick does not).
    fn step_run(&mut self, frame: InputFrame) -> bool {
        let Some(run) = self.run.as_mut() else { return false };
        let before = run.game.tick();
        run.game.step(frame);
        let advanced = run.game.tick() != before;
        if let Some(r) = run.recorder.as_mut()
            && let Err(e) = r.record(frame, &mut run.game)
        {
            self.notice = Some(format!("recording stopped: {e}"));
            run.recorder = None;
        }
        let result = run.game.result();
        if run.game.paused() {
            self.enter(Screen::Paused, 0);
        } else if let Some(r) = result.filter(|r| r.outcome != Outcome::Playing) {
            self.end(r);
        } else {
            self.screen = Screen::Playing;
        }
        advanced
    }

    fn end(&mut self, result: LevelResult) {
        let Some(run) = self.run.as_mut() else { return };
        run.result = Some(result);
        if let Some(stage) = run.stage
            && self.progress.record(&self.campaign.stages[stage].key, &result)
        {
            self.save_progress();
        }
        self.enter(Screen::Ended, 0);
    }

    fn enter(&mut self, screen: Screen, focus: usize) {
        self.screen = screen;
        self.focus = focus;
    }

    fn navigate(&mut self, nav: Nav) {
        if self.rebinding.is_some() {
            if nav == Nav::Back {
                self.rebinding = None;
            }
            return;
        }
        let items = self.items();
        let n = items.len().max(1);
        match nav {
            Nav::Up => self.move_focus((self.focus + n - 1) % n),
            Nav::Down => self.move_focus((self.focus + 1) % n),
            Nav::Left | Nav::Right => {
                if let Some(item) = items.get(self.focus) {
                    self.adjust(item.action, nav == Nav::Right, false);
                }
            }
            Nav::Confirm => match items.get(self.focus) {
                Some(item) if item.enabled => self.act(item.action),
                Some(item) => self.notice = Some(self.why_disabled(item.action)),
                None => {}
            },
            Nav::Back => self.back(),
            Nav::Restart if self.in_run() => self.restart(),
            Nav::Restart => {}
        }
    }

    fn move_focus(&mut self, focus: usize) {
        self.focus = focus;
        if self.screen == Screen::LevelSelect && focus < self.campaign.stages.len() {
            self.show_backdrop(focus);
        }
    }

    fn back(&mut self) {
        match self.screen {
            Screen::LevelSelect | Screen::Settings => self.enter(Screen::Title, 0),
            Screen::Paused => self.act(Action::Resume),
            Screen::Ended if self.has_level_select() => self.act(Action::LevelSelect),
            Screen::Ended => {}
            Screen::Title | Screen::Playing => {}
        }
    }

    fn act(&mut self, action: Action) {
        match action {
            Action::Campaign => {
                let open = (0..self.campaign.stages.len()).rev().find(|&i| self.unlocked(i)).unwrap_or(0);
                self.enter(Screen::LevelSelect, 0);
                self.move_focus(open);
            }
            Action::Settings => self.enter(Screen::Settings, 0),
            Action::Quit => {
                self.close_run();
                self.quit = true;
            }
            Action::Start(i) => self.play(self.campaign.stages[i].level.clone(), Some(i)),
            Action::Back => self.back(),
            Action::Resume => {
                self.step_run(InputFrame { buttons: button::PAUSE, ..InputFrame::NEUTRAL });
            }
            Action::Restart => self.restart(),
            Action::LevelSelect => {
                let stage = self.run.as_ref().and_then(|r| r.stage);
                self.close_run();
                self.enter(Screen::LevelSelect, 0);
                self.move_focus(stage.unwrap_or(0));
            }
            Action::Next => {
                if let Some(next) = self.next_stage() {
                    self.act(Action::Start(next));
                }
            }
            Action::SaveReplay => self.save_replay(),
            Action::Music | Action::Effects => self.adjust(action, true, true),
            Action::Fullscreen => self.toggle_fullscreen(),
            Action::Rebind(key) => self.rebinding = Some(key),
        }
    }

    /// Left or right on a setting: volumes step (confirm steps up, wrapping past the top),
    /// switches flip.
    fn adjust(&mut self, action: Action, up: bool, wrap: bool) {
        let s = &mut self.settings;
        let step = |v: u8| if wrap && v == 100 { 0 } else { step_volume(v, up) };
        match action {
            Action::Music => s.music_volume = step(s.music_volume),
            Action::Effects => s.effects_volume = step(s.effects_volume),
            Action::Fullscreen => s.fullscreen = !s.fullscreen,
            _ => return,
        }
        self.save_settings();
    }

    fn restart(&mut self) {
        let Some(run) = self.run.as_ref() else { return };
        let (level, stage) = (run.level.clone(), run.stage);
        self.play(level, stage);
    }

    fn next_stage(&self) -> Option<usize> {
        let run = self.run.as_ref()?;
        let completed = run.result.is_some_and(|r| r.outcome == Outcome::Completed);
        let next = run.stage? + 1;
        (completed && next < self.campaign.stages.len()).then_some(next)
    }

    fn unlocked(&self, i: usize) -> bool {
        self.campaign.unlocked(i, &self.progress)
    }

    fn show_backdrop(&mut self, stage: usize) {
        if self.backdrop.as_ref().is_some_and(|(i, _)| *i == stage) || stage >= self.campaign.stages.len() {
            return;
        }
        let game = Game::new(&self.campaign.stages[stage].level, self.materials.clone());
        self.backdrop = Some((stage, game));
        self.generation += 1;
    }

    /// Ends the run on screen (restart, level select, quit, the window closing): its recording
    /// is kept when it goes to `--record`'s file, else thrown away unless it was saved.
    pub fn close_run(&mut self) {
        let Some(mut run) = self.run.take() else { return };
        self.generation += 1;
        let Some(recorder) = run.recorder.take() else { return };
        if self.record.is_some() {
            if let Err(e) = recorder.finish(&mut run.game) {
                log::warn!("cannot finish the recording: {e}");
            }
        } else if let Err(e) = std::fs::remove_file(recorder.part_path()) {
            log::warn!("cannot remove {}: {e}", recorder.part_path().display());
        }
    }

    fn save_replay(&mut self) {
        let Some(run) = self.run.as_mut() else { return };
        let Some(recorder) = run.recorder.take() else { return };
        self.notice = Some(match recorder.finish(&mut run.game) {
            Ok(path) => {
                let line = format!("replay saved to {}", path.display());
                run.saved = Some(path);
                line
            }
            Err(e) => format!("cannot save the replay: {e}"),
        });
    }

    /// A recorder for a new run of `level`: to `--record`'s file, else to the next free
    /// `replays/KEY-NNN.replay` in the data folder.
    fn start_recording(&mut self, level: &Level, game: &Game) -> Option<Recorder> {
        let path = match &self.record {
            Some(p) => p.clone(),
            None => next_replay_path(self.data.as_ref()?, &key_of(std::path::Path::new(&level.source)))?,
        };
        let header = header_for(level, &self.materials, game.particles().config());
        match Recorder::create(&path, &header) {
            Ok(r) => Some(r),
            Err(e) => {
                self.notice = Some(format!("cannot record to {}: {e}", path.display()));
                None
            }
        }
    }

    fn save_progress(&mut self) {
        if let Some(d) = &self.data
            && let Err(e) = store::save(&d.progress(), &self.progress)
        {
            self.notice = Some(format!("cannot save progress to {}: {e}", d.progress().display()));
        }
    }

    fn save_settings(&mut self) {
        if let Some(d) = &self.data
            && let Err(e) = store::save(&d.settings(), &self.settings)
        {
            self.notice = Some(format!("cannot save settings to {}: {e}", d.settings().display()));
        }
    }
}

/// `replays/KEY-NNN.replay`, the first number not taken.
fn next_replay_path(data: &DataDir, key: &str) -> Option<PathBuf> {
    let dir = data.replays();
    if let Err(e) = std::fs::create_dir_all(&dir) {
        log::warn!("cannot create {}: {e}; runs are not recorded", dir.display());
        return None;
    }
    (1..10_000).map(|n| dir.join(format!("{key}-{n:03}.replay"))).find(|p| {
        let mut part = p.as_os_str().to_owned();
        part.push(".part");
        !p.exists() && !PathBuf::from(part).exists()
    })
}
