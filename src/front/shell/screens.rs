//! What each screen of the shell lists and says: its items (what confirming each does, and
//! whether it can be chosen) and its heading lines.

use super::{Action, Item, Screen, Shell};
use crate::game::Outcome;
use crate::input::KeyAction;

impl Shell {
    pub(super) fn items(&self) -> Vec<Item> {
        match self.screen {
            Screen::Title => vec![
                Item::new("Play", Action::Campaign),
                Item::new("Settings", Action::Settings),
                Item::new("Quit", Action::Quit),
            ],
            Screen::LevelSelect => {
                let mut items: Vec<Item> = (0..self.campaign.stages.len())
                    .map(|i| Item {
                        label: self.stage_label(i),
                        enabled: self.unlocked(i),
                        action: Action::Start(i),
                    })
                    .collect();
                items.push(Item::new("Back", Action::Back));
                items
            }
            Screen::Settings => self.settings_items(),
            Screen::Paused => {
                let mut items = vec![
                    Item::new("Resume", Action::Resume),
                    Item::new("Restart the level", Action::Restart),
                ];
                items.extend(self.has_level_select().then(|| Item::new("Level select", Action::LevelSelect)));
                items.push(Item::new("Quit", Action::Quit));
                items
            }
            Screen::Ended => self.end_items(),
            Screen::Playing => Vec::new(),
        }
    }

    fn settings_items(&self) -> Vec<Item> {
        let s = &self.settings;
        let mut items = vec![
            Item::new(format!("Music volume: {} %", s.music_volume), Action::Music),
            Item::new(format!("Effects volume: {} %", s.effects_volume), Action::Effects),
            Item::new(format!("Fullscreen: {}", if s.fullscreen { "on" } else { "off" }), Action::Fullscreen),
        ];
        items.extend(KeyAction::ALL.iter().map(|&a| {
            let keys =
                if self.rebinding == Some(a) { "press a key…".to_string() } else { s.keys.describe(a) };
            Item::new(format!("Key for {}: {keys}", a.label()), Action::Rebind(a))
        }));
        items.push(Item::new("Back", Action::Back));
        items
    }

    fn end_items(&self) -> Vec<Item> {
        let mut items = Vec::new();
        let run = self.run.as_ref();
        if let Some(next) = self.next_stage() {
            let name = &self.campaign.stages[next].level.file.name;
            items.push(Item {
                label: format!("Next level: {name}"),
                enabled: self.unlocked(next),
                action: Action::Next,
            });
        }
        items.push(Item::new("Retry", Action::Restart));
        let can_save = run.is_some_and(|r| r.recorder.is_some());
        let saved = run.is_some_and(|r| r.saved.is_some());
        let label = if saved { "Replay saved" } else { "Save the replay" };
        items.push(Item { label: label.into(), enabled: can_save, action: Action::SaveReplay });
        // A level played on its own, with no campaign to choose from, ends by quitting.
        items.push(match self.has_level_select() {
            true => Item::new("Level select", Action::LevelSelect),
            false => Item::new("Quit", Action::Quit),
        });
        items
    }

    /// Whether there is a campaign to choose a level from (a level named on the command line
    /// is played on its own when the campaign file is missing).
    pub(super) fn has_level_select(&self) -> bool {
        !self.campaign.stages.is_empty()
    }

    fn stage_label(&self, i: usize) -> String {
        let stage = &self.campaign.stages[i];
        let status = match self.progress.best(&stage.key) {
            Some(b) => format!(
                "best: {}/{} rescued, {}/{} gems, {:.1} s, {} points",
                b.rescued, b.survivors, b.gems, b.gems_total, b.time, b.score
            ),
            None if self.unlocked(i) => "not completed yet".into(),
            None => format!("locked: {}", self.lock_reason(i)),
        };
        format!("{}. {}  —  {status}", i + 1, stage.level.file.name)
    }

    /// What opens a locked stage.
    pub(super) fn lock_reason(&self, i: usize) -> String {
        let prev = &self.campaign.stages[i - 1];
        let mut needs = Vec::new();
        if !self.progress.completed(&prev.key) {
            needs.push(format!("complete {}", prev.level.file.name));
        }
        let gems = self.campaign.stages[i].gems;
        if self.progress.gems() < gems {
            let plural = if gems == 1 { "" } else { "s" };
            needs.push(format!("hold {gems} gem{plural} (you have {})", self.progress.gems()));
        }
        needs.join(" and ")
    }

    pub(super) fn why_disabled(&self, action: Action) -> String {
        let stage = match action {
            Action::Start(i) => Some(i),
            Action::Next => self.next_stage(),
            _ => None,
        };
        match (action, stage) {
            (_, Some(i)) => {
                format!("{} is locked: {}", self.campaign.stages[i].level.file.name, self.lock_reason(i))
            }
            (Action::SaveReplay, _) => "this run is not recorded (no data folder)".into(),
            _ => String::new(),
        }
    }

    pub(super) fn heading(&self) -> (String, Vec<String>) {
        match self.screen {
            Screen::Title => ("magmaflow".into(), vec!["A cave rescue in a world of fluid".into()]),
            Screen::LevelSelect => {
                ("Choose a level".into(), vec![format!("{} gems collected", self.progress.gems())])
            }
            Screen::Settings => {
                let line = match self.rebinding {
                    Some(a) => format!("Press the key for {} (Escape cancels)", a.label()),
                    None => "Left and right change a setting; fire on a key to rebind it".into(),
                };
                ("Settings".into(), vec![line])
            }
            Screen::Paused => ("Paused".into(), vec![self.level_name().to_string()]),
            Screen::Ended => self.result_heading(),
            Screen::Playing => (String::new(), Vec::new()),
        }
    }

    fn result_heading(&self) -> (String, Vec<String>) {
        let Some(r) = self.run.as_ref().and_then(|r| r.result) else { return (String::new(), Vec::new()) };
        let title = if r.outcome == Outcome::Completed { "Level complete" } else { "Level failed" };
        let mut lines = vec![
            self.level_name().to_string(),
            format!("Rescued {} of {}, lost {}", r.rescued, r.survivors, r.lost),
            format!("Gems {} of {}, enemies destroyed {}", r.gems, r.gems_total, r.enemies_destroyed),
            format!("Time {:.1} s, ships lost {}", r.time, r.ships_lost),
            format!("Score {}", r.score),
        ];
        if let Some(best) = self
            .run
            .as_ref()
            .and_then(|run| run.stage)
            .and_then(|i| self.progress.best(&self.campaign.stages[i].key))
        {
            lines.push(format!("Best: {} points, {:.1} s", best.score, best.time));
        }
        (title.into(), lines)
    }
}
