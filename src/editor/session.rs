//! An editing session: the layout with its history and the file it saves to, the on/off
//! switches, the selection, and the flow simulation run from the layout. Running the flow
//! never touches the layout; cancel restores the game from the snapshot taken when the layout
//! was built, so the state is the layout's again exactly, and replays nothing. The window's
//! panels drive a session and tests drive it the same way without a window.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use super::bake::baked_pools;
use super::command::{Command, EditError, Item, Target, corners, item_at, list_len};
use super::debug::DebugView;
use super::history::Editor;
use super::layers::Layers;
use super::save::{save, to_ron};
use crate::game::{Game, GameState, TICK_HZ};
use crate::input::InputFrame;
use crate::level::{Level, LevelFile};
use crate::sim::MaterialTable;

/// How often unsaved work is written beside the level.
pub const AUTOSAVE_EVERY: Duration = Duration::from_secs(60);
/// The flow's speeds, × real time.
pub const SPEEDS: [f32; 6] = [0.25, 0.5, 1.0, 2.0, 4.0, 8.0];
/// Ticks one frame may run (8× real time at 60 frames a second); after a stall the flow
/// slows down instead of catching up.
const MAX_TICKS_PER_FRAME: f32 = 8.0;

/// How far into the open `open_point` moves a point it takes out of rock, px.
const CLEARANCE: f32 = 12.0;

const BLANK: &str = "(version: 2, name: \"New level\", size: (1280, 720), base: Solid,
    walls: [Carve(points: [(40, 40), (1240, 40), (1240, 680), (40, 680)])],
    ship_start: (200, 200), entities: [Exit(pos: (1100, 600))])";

/// The game built from the filtered layout, with its state at the layout's tick 0.
struct Flow {
    game: Game,
    layout: GameState,
    layout_hash: u64,
}

/// Whether the window may close.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quit {
    No,
    /// Asked with unsaved changes: the panels ask to save, discard or keep editing.
    Confirming,
    Yes,
}

pub struct Session {
    editor: Editor,
    path: PathBuf,
    materials: MaterialTable,
    layers: Layers,
    flow: Option<Flow>,
    running: bool,
    owed: f32,
    last_autosave: Option<Instant>,
    pub selected: Option<Target>,
    pub view: DebugView,
    /// The level drawn with the game's fluid look rather than the draft (flat walls, a square
    /// per particle), which costs a software adapter ten times as much.
    pub full_render: bool,
    /// Grid a moved item snaps to, px (0: none).
    pub snap: f32,
    /// Index into `SPEEDS`.
    pub speed: usize,
    /// Why the layout cannot be simulated (it breaks a level rule), or what the last action
    /// said.
    pub problem: Option<String>,
    pub notice: String,
    pub quit: Quit,
    /// The map point the view centres on (the right mouse button pans it).
    pub focus: glam::Vec2,
    /// Map px per window px; `None` fits the whole map (the mouse wheel zooms).
    pub zoom: Option<f32>,
    /// An item being dragged: it and the map points the drag started at and has reached.
    pub drag: Option<(Target, glam::Vec2, glam::Vec2)>,
    /// Counts the flows built: the window re-sends the walls when it changes.
    generation: u64,
    /// What can be placed (`place::kinds`).
    pub kinds: Vec<String>,
}

impl Session {
    /// Opens the level at `path` (every problem, as `check-level` reports them).
    pub fn open(path: &Path, materials: MaterialTable) -> Result<Session, String> {
        let level = Level::load(path, &materials).map_err(|e| e.to_string())?;
        Ok(Session::new(path, level.file, materials))
    }

    /// A new level to be saved at `path`: one cave carved out of rock, the ship's start and an
    /// exit.
    pub fn blank(path: &Path, materials: MaterialTable) -> Session {
        let layout = ron::from_str(BLANK).expect("the blank level is a level file");
        Session::new(path, layout, materials)
    }

    pub fn new(path: &Path, layout: LevelFile, materials: MaterialTable) -> Session {
        let mut session = Session {
            editor: Editor::new(layout.clone()),
            path: path.to_path_buf(),
            materials,
            layers: Layers::default(),
            flow: None,
            running: false,
            owed: 0.0,
            last_autosave: None,
            selected: None,
            view: DebugView::Off,
            full_render: false,
            snap: 8.0,
            speed: 2,
            problem: None,
            notice: String::new(),
            quit: Quit::No,
            focus: glam::Vec2::new(layout.ship_start.0, layout.ship_start.1),
            zoom: None,
            drag: None,
            generation: 0,
            kinds: super::place::kinds(&crate::level::Templates::standard().names()),
        };
        session.rebuild();
        session
    }

    pub fn level(&self) -> &LevelFile {
        self.editor.level()
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    pub fn materials(&self) -> &MaterialTable {
        &self.materials
    }

    pub fn is_dirty(&self) -> bool {
        self.editor.is_dirty()
    }

    /// The game drawn: the flow as it stands (at tick 0, the layout).
    pub fn game(&mut self) -> Option<&mut Game> {
        self.flow.as_mut().map(|f| &mut f.game)
    }

    /// The layout's state hash at tick 0, and the flow's now.
    pub fn hashes(&mut self) -> Option<(u64, u64)> {
        let flow = self.flow.as_mut()?;
        Some((flow.layout_hash, flow.game.state_hash()))
    }

    /// The flow's tick, the layout's hash and, while paused, the state's (hashing the whole
    /// state every frame of a running flow would cost it a frame in fifteen).
    pub fn readout(&mut self) -> Option<(u64, u64, Option<u64>)> {
        let tick = self.game()?.tick();
        let (layout, now) = if self.running {
            (self.flow.as_ref()?.layout_hash, None)
        } else {
            let (layout, now) = self.hashes()?;
            (layout, Some(now))
        };
        Some((tick, layout, now))
    }

    /// Runs an editor command; the flow is rebuilt from the new layout.
    pub fn apply(&mut self, cmd: &Command) -> Result<(), EditError> {
        let result = self.editor.run(cmd);
        self.edited(result)
    }

    /// `apply` as part of one continuing change to `target` (a value being dragged): one undo
    /// step until `end_amend`.
    pub fn amend(&mut self, target: Target, cmd: &Command) -> Result<(), EditError> {
        let result = self.editor.amend(target, cmd);
        self.edited(result)
    }

    pub fn end_amend(&mut self) {
        self.editor.end_amend();
    }

    fn edited(&mut self, result: Result<(), EditError>) -> Result<(), EditError> {
        match &result {
            Ok(()) => {
                self.notice.clear();
                self.keep_selection();
                self.rebuild();
            }
            Err(e) => self.notice = e.clone(),
        }
        result
    }

    /// Places `item` and selects it.
    pub fn add(&mut self, item: Item) -> Result<(), EditError> {
        let level = self.level();
        let target = match &item {
            Item::Wall(_) => Target::Wall(level.walls.len()),
            Item::Pool(_) => Target::Pool(level.pools.len()),
            Item::Emitter(_) => Target::Emitter(level.emitters.len()),
            Item::Entity(_) => Target::Entity(level.entities.len()),
        };
        self.apply(&Command::Add(item))?;
        self.selected = Some(target);
        Ok(())
    }

    /// `at`, or where it lies in rock the nearest open pixel (by rings around it) moved
    /// `CLEARANCE` px further into the open: where a new item goes when the middle of the view
    /// is rock.
    pub fn open_point(&mut self, at: (f32, f32)) -> (f32, f32) {
        let Some(game) = self.game() else { return at };
        let walls = game.walls();
        let (x, y) = (at.0.round() as i32, at.1.round() as i32);
        if !walls.is_wall_i(x, y) {
            return at;
        }
        let reach = walls.width().max(walls.height()) as i32;
        let ring = |r: i32| {
            (-r..=r).flat_map(move |d| [(x + d, y - r), (x + d, y + r), (x - r, y + d), (x + r, y + d)])
        };
        let Some((ox, oy)) = (1..=reach).flat_map(ring).find(|&(px, py)| !walls.is_wall_i(px, py)) else {
            return at;
        };
        let (from, to) = (glam::Vec2::new(at.0, at.1), glam::Vec2::new(ox as f32, oy as f32));
        let mut open = to + (to - from).normalize_or_zero() * CLEARANCE;
        if walls.is_wall_i(open.x.round() as i32, open.y.round() as i32) {
            open = to;
        }
        (open.x.round(), open.y.round())
    }

    /// The selected item as its list holds it (`None` for the ship's start or no selection).
    pub fn selected_item(&self) -> Option<Item> {
        item_at(self.level(), self.selected?).ok()
    }

    fn keep_selection(&mut self) {
        if let Some(t) = self.selected
            && t.index().is_some_and(|i| i >= list_len(self.level(), t).0)
        {
            self.selected = None;
        }
    }

    pub fn layers(&self) -> Layers {
        self.layers
    }

    /// Turns things on and off: a change of what is laid out rebuilds the flow.
    pub fn set_layers(&mut self, layers: Layers) {
        let rebuild = !self.layers.same_layout(&layers);
        self.layers = layers;
        if rebuild {
            self.rebuild();
        } else if let Some(f) = self.flow.as_mut() {
            f.game.set_particles_frozen(!layers.verlet);
        }
    }

    /// A fresh game from the filtered layout and its tick-0 snapshot. A layout that breaks a
    /// level rule keeps the last flow and says why.
    fn rebuild(&mut self) {
        self.running = false;
        let filtered = self.layers.filter(self.level(), &self.materials);
        let source = self.path.display().to_string();
        match Level::parse(&to_ron(&filtered), &source, &self.materials) {
            Ok(level) => {
                let mut game = Game::new(&level, self.materials.clone());
                game.set_particles_frozen(!self.layers.verlet);
                let layout = game.state();
                let layout_hash = game.state_hash();
                self.flow = Some(Flow { game, layout, layout_hash });
                self.generation += 1;
                self.problem = None;
            }
            // Named against the layout as it would be saved, whatever the switches hide.
            Err(e) => {
                let unfiltered = Level::parse(&to_ron(self.level()), &source, &self.materials);
                self.problem = Some(unfiltered.err().unwrap_or(e).to_string());
            }
        }
    }

    pub fn generation(&self) -> u64 {
        self.generation
    }

    pub fn running(&self) -> bool {
        self.running
    }

    pub fn play(&mut self) {
        self.running = self.flow.is_some();
        self.owed = 0.0;
    }

    pub fn pause(&mut self) {
        self.running = false;
    }

    /// One tick, paused.
    pub fn step(&mut self) {
        self.running = false;
        if let Some(f) = self.flow.as_mut() {
            f.game.step(InputFrame::default());
        }
    }

    /// Back to the layout exactly: the tick-0 snapshot restored.
    pub fn cancel(&mut self) {
        self.running = false;
        if let Some(f) = self.flow.as_mut()
            && let Err(e) = f.game.restore(&f.layout)
        {
            self.notice = format!("cannot restore the layout: {e}");
        }
    }

    /// The ticks `seconds` of real time owe at the flow's speed, run; how many.
    pub fn advance(&mut self, seconds: f32) -> u32 {
        if !self.running {
            return 0;
        }
        self.owed = (self.owed + seconds * SPEEDS[self.speed] * TICK_HZ as f32).min(MAX_TICKS_PER_FRAME);
        let ticks = self.owed.floor();
        self.owed -= ticks;
        if let Some(f) = self.flow.as_mut() {
            for _ in 0..ticks as u32 {
                f.game.step(InputFrame::default());
            }
        }
        ticks as u32
    }

    /// Makes the settled liquids the level's starting pools (one command: undo takes it back).
    pub fn bake(&mut self) -> Result<(), EditError> {
        let Some(f) = self.flow.as_ref() else { return Err("nothing runs to bake".into()) };
        let pools = baked_pools(self.editor.level(), f.game.particles())?;
        let n = pools.len();
        self.apply(&Command::SetPools(pools))?;
        self.notice = format!("baked the fluid into {n} pools");
        Ok(())
    }

    /// Validates and writes the level; the autosave beside it goes once saved.
    pub fn save(&mut self) -> Result<(), String> {
        let result = save(&self.path, self.level(), &self.materials);
        match &result {
            Ok(()) => {
                self.editor.mark_saved();
                let _ = std::fs::remove_file(self.autosave_path());
                self.notice = format!("saved {}", self.path.display());
            }
            Err(e) => self.notice = e.clone(),
        }
        result
    }

    /// `NAME.autosave.ron` beside the level.
    pub fn autosave_path(&self) -> PathBuf {
        let stem = self.path.file_stem().map_or("level".into(), |s| s.to_string_lossy().into_owned());
        self.path.with_file_name(format!("{stem}.autosave.ron"))
    }

    /// Writes unsaved work beside the level once every `AUTOSAVE_EVERY` (`now` is the window's
    /// clock); whether it wrote. The autosave is written as it stands, valid or not.
    pub fn autosave(&mut self, now: Instant) -> bool {
        let last = *self.last_autosave.get_or_insert(now);
        if !self.is_dirty() || now.duration_since(last) < AUTOSAVE_EVERY {
            return false;
        }
        self.last_autosave = Some(now);
        let path = self.autosave_path();
        match crate::files::write_atomically(&path, to_ron(self.level()).as_bytes()) {
            Ok(()) => true,
            Err(e) => {
                self.notice = format!("{}: cannot autosave: {e}", path.display());
                false
            }
        }
    }

    /// The window was asked to close: at once with nothing unsaved, else after a confirmation.
    pub fn request_quit(&mut self) {
        self.quit = if self.is_dirty() { Quit::Confirming } else { Quit::Yes };
    }

    /// The nearest item with a point within `radius` px of `at` (ship start, entities,
    /// emitters, pools, walls, in that order of preference at equal distance).
    pub fn pick(&self, at: (f32, f32), radius: f32) -> Option<Target> {
        let level = self.level();
        let mut best: Option<(f32, Target)> = None;
        let mut consider = |t: Target, p: (f32, f32)| {
            let d = ((p.0 - at.0).powi(2) + (p.1 - at.1).powi(2)).sqrt();
            if d <= radius && best.is_none_or(|(b, _)| d < b) {
                best = Some((d, t));
            }
        };
        consider(Target::ShipStart, level.ship_start);
        level.entities.iter().enumerate().for_each(|(i, e)| consider(Target::Entity(i), e.pos()));
        level.emitters.iter().enumerate().for_each(|(i, e)| consider(Target::Emitter(i), e.pos));
        for (i, p) in level.pools.iter().enumerate() {
            corners(&p.shape).into_iter().for_each(|q| consider(Target::Pool(i), q));
        }
        for (i, w) in level.walls.iter().enumerate() {
            w.points().iter().for_each(|q| consider(Target::Wall(i), *q));
        }
        best.map(|(_, t)| t)
    }
}
