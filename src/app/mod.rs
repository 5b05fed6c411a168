//! The window: a winit `ApplicationHandler` that runs the game at a fixed 60 Hz and renders at
//! whatever rate the display allows, interpolating between the last two ticks.

use std::collections::VecDeque;
use std::fmt;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use winit::application::ApplicationHandler;
use winit::event::{ElementState, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::{KeyCode, PhysicalKey};
use winit::window::{Fullscreen, Window, WindowId};

mod camera;
pub mod edit_bench;
mod editing;
mod overlay;
mod playback;
mod scene;
mod sound;

pub use camera::follow;
pub use editing::EditorFrame;
pub use scene::SceneBuilder;
pub use sound::tick_sounds;

use crate::audio::{Audio, AudioMode, SoundEvent};
use crate::front::{Screen, Settings, Shell, decibels};
use crate::game::{Game, TICK_DT};
use crate::input::{Gamepads, InputFrame, KeyboardState, merge};
use crate::level::Level;
use crate::render::{Gpu, RenderError, Renderer};
use crate::replay::Player;
use crate::sim::MaterialTable;
use overlay::Overlay;

/// Never simulate more than this many ticks per rendered frame: after a stall the game slows
/// down instead of freezing in a catch-up spiral.
const MAX_TICKS_PER_FRAME: u32 = 5;

/// What the window runs: the game with its menus, a recorded replay, or the stage editor.
enum Mode {
    Play(Box<Shell>),
    Replay(Box<Replaying>),
    Edit(Box<editing::Editing>),
}

struct Replaying {
    game: Game,
    player: Player,
    level_name: String,
}

#[derive(Debug)]
pub enum AppError {
    NoDisplay(String),
    Render(RenderError),
    Window(String),
}

impl fmt::Display for AppError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AppError::NoDisplay(e) => {
                write!(f, "no display found ({e}); run without a window with `magmaflow play --headless`")
            }
            AppError::Render(e) => write!(f, "{e}"),
            AppError::Window(e) => write!(f, "window error: {e}"),
        }
    }
}

impl std::error::Error for AppError {}

struct Surface {
    window: Arc<Window>,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    renderer: Renderer,
}

/// How the window runs, beyond what it shows.
#[derive(Clone, Debug, Default)]
pub struct WindowOptions {
    /// Exit after this many rendered frames (smoke tests); `None` runs until closed.
    pub max_frames: Option<u64>,
    /// Write the last frame shown (with `max_frames`) to this PNG.
    pub screenshot: Option<PathBuf>,
    /// Input frames played one a tick before the devices take over (scripted menus and play).
    pub inputs: Vec<InputFrame>,
}

struct App {
    mode: Mode,
    opts: WindowOptions,
    /// The scripted frames not yet played.
    script: VecDeque<InputFrame>,
    surface: Option<Surface>,
    scene: SceneBuilder,
    overlay: Overlay,
    keyboard: KeyboardState,
    pads: Gamepads,
    audio: Audio,
    sounds: Vec<SoundEvent>,
    last: Option<Instant>,
    accumulator: f32,
    frames: u64,
    /// The shell's game generation last drawn: a new game re-sends its walls.
    drawn_generation: u64,
    /// The settings last applied to the keyboard, the sound and the window.
    applied: Option<Settings>,
    focused: bool,
    error: Option<AppError>,
}

/// Opens the window on the shell (its title screen, or the level it is playing) and runs until
/// the player quits or closes it (or `max_frames` have been shown).
pub fn play(shell: Shell, opts: WindowOptions) -> Result<(), AppError> {
    let mut app = App::new(Mode::Play(Box::new(shell)), opts);
    let result = app.run();
    if let Mode::Play(shell) = &mut app.mode {
        shell.close_run();
    }
    result
}

/// Opens the window on a replay of `inputs` on `level`, from frame `start`.
pub fn replay(
    level: &Level,
    materials: MaterialTable,
    inputs: Vec<InputFrame>,
    start: u64,
    opts: WindowOptions,
) -> Result<(), AppError> {
    let mut game = Game::new(level, materials);
    let mut player = Player::new(inputs, &mut game);
    player.seek(&mut game, start).map_err(AppError::Window)?;
    let replaying = Replaying { game, player, level_name: level.file.name.clone() };
    App::new(Mode::Replay(Box::new(replaying)), opts).run()
}

/// Opens the stage editor on `session` and runs until the author quits (confirming unsaved
/// changes) or `max_frames` have been shown.
pub fn edit(session: crate::editor::Session, opts: WindowOptions) -> Result<(), AppError> {
    App::new(Mode::Edit(Box::new(editing::Editing::new(session))), opts).run()
}

impl App {
    fn new(mode: Mode, opts: WindowOptions) -> App {
        let mut audio = Audio::new(AudioMode::Device);
        audio.set_music(true);
        App {
            mode,
            script: opts.inputs.iter().copied().collect(),
            opts,
            surface: None,
            scene: SceneBuilder::default(),
            overlay: Overlay::default(),
            keyboard: KeyboardState::default(),
            pads: Gamepads::new(),
            audio,
            sounds: Vec::new(),
            last: None,
            accumulator: 0.0,
            frames: 0,
            drawn_generation: 0,
            applied: None,
            focused: false,
            error: None,
        }
    }

    fn run(&mut self) -> Result<(), AppError> {
        let event_loop = EventLoop::new().map_err(|e| AppError::NoDisplay(e.to_string()))?;
        event_loop.set_control_flow(ControlFlow::Poll);
        event_loop.run_app(self).map_err(|e| AppError::Window(e.to_string()))?;
        match self.error.take() {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    fn title(&self) -> String {
        match &self.mode {
            Mode::Play(_) => "magmaflow".to_string(),
            Mode::Replay(r) => format!("magmaflow - replay of {}", r.level_name),
            Mode::Edit(e) => format!("magmaflow - editing {}", e.session.path().display()),
        }
    }

    fn open_window(&mut self, event_loop: &ActiveEventLoop) -> Result<Surface, AppError> {
        let attrs = Window::default_attributes()
            .with_title(self.title())
            .with_inner_size(winit::dpi::LogicalSize::new(1280.0, 720.0));
        let window = Arc::new(event_loop.create_window(attrs).map_err(|e| AppError::Window(e.to_string()))?);
        let instance = Gpu::instance();
        let surface = instance
            .create_surface(window.clone())
            .map_err(|e| AppError::Render(RenderError::DeviceCreation(e.to_string())))?;
        let (gpu, adapter) = Gpu::for_surface(&instance, &surface).map_err(AppError::Render)?;
        let size = window.inner_size();
        let mut config = surface
            .get_default_config(&adapter, size.width.max(1), size.height.max(1))
            .ok_or_else(|| AppError::Window("the graphics adapter cannot present to this window".into()))?;
        // The render graph's goldens are made on a linear (non-sRGB) target; use the same here,
        // where the surface offers it, so the window shows exactly what `render-frame` writes.
        let linear = config.format.remove_srgb_suffix();
        if surface.get_capabilities(&adapter).formats.contains(&linear) {
            config.format = linear;
        }
        if self.opts.screenshot.is_some() {
            config.usage |= wgpu::TextureUsages::COPY_SRC;
        }
        // Retained pictures (the editor's panel, the draft's walls) are copied into the surface
        // where it allows that, instead of drawn again.
        if surface.get_capabilities(&adapter).usages.contains(wgpu::TextureUsages::COPY_DST) {
            config.usage |= wgpu::TextureUsages::COPY_DST;
        }
        surface.configure(&gpu.device, &config);
        let renderer = Renderer::new_for_surface(gpu, config.format, [config.width, config.height])
            .map_err(AppError::Render)?;
        self.scene.walls_dirty();
        self.applied = None;
        if let Mode::Edit(e) = &mut self.mode {
            e.window_opened(&self.overlay, &window);
        }
        Ok(Surface { window, surface, config, renderer })
    }

    fn fail(&mut self, event_loop: &ActiveEventLoop, e: AppError) {
        self.error = Some(e);
        event_loop.exit();
    }

    /// Runs the ticks that real time owes, then returns the interpolation factor.
    fn advance(&mut self) -> f32 {
        let now = Instant::now();
        let elapsed = self.last.map_or(0.0, |t| (now - t).as_secs_f32());
        self.last = Some(now);
        let shell = match &mut self.mode {
            Mode::Replay(r) => {
                if r.player.advance(&mut r.game, elapsed) > 0 {
                    self.sounds.clear();
                    tick_sounds(&mut r.game, &mut self.sounds);
                    self.audio.play(&self.sounds);
                }
                return r.player.alpha();
            }
            Mode::Edit(e) => {
                e.advance(elapsed);
                return 1.0;
            }
            Mode::Play(shell) => shell,
        };
        self.accumulator = (self.accumulator + elapsed).min(TICK_DT * MAX_TICKS_PER_FRAME as f32);
        self.pads.poll();
        while self.accumulator >= TICK_DT {
            let live = merge(self.pads.frame(), self.keyboard.frame());
            let input = self.script.pop_front().unwrap_or(live);
            self.accumulator -= TICK_DT;
            self.sounds.clear();
            if shell.tick(input)
                && let Some(game) = shell.game_mut()
            {
                tick_sounds(game, &mut self.sounds);
            }
            // Called every tick, even silent, so the mock backend's clock keeps up.
            self.audio.play(&self.sounds);
        }
        if shell.screen() == Screen::Playing { self.accumulator / TICK_DT } else { 1.0 }
    }

    /// Brings the keyboard, the sound and the window in line with the player's settings.
    fn apply_settings(&mut self) {
        let Mode::Play(shell) = &self.mode else { return };
        let settings = shell.settings();
        if self.applied.as_ref() == Some(settings) {
            return;
        }
        self.keyboard.set_bindings(settings.keys.clone());
        self.audio.set_volumes(decibels(settings.music_volume), decibels(settings.effects_volume));
        if let Some(s) = self.surface.as_ref() {
            s.window.set_fullscreen(settings.fullscreen.then_some(Fullscreen::Borderless(None)));
        }
        self.applied = Some(settings.clone());
    }

    fn redraw(&mut self, event_loop: &ActiveEventLoop) {
        let alpha = self.advance();
        self.apply_settings();
        if let Mode::Play(shell) = &self.mode {
            if shell.quit_requested() {
                event_loop.exit();
                return;
            }
            if shell.generation() != self.drawn_generation {
                self.drawn_generation = shell.generation();
                self.scene.walls_dirty();
            }
        }
        let Some(s) = self.surface.as_mut() else { return };
        let texture = match s.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t) | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                s.surface.configure(&s.renderer.gpu().device, &s.config);
                return;
            }
            _ => return,
        };
        let view = texture.texture.create_view(&wgpu::TextureViewDescriptor::default());
        let size = [s.config.width, s.config.height];
        let ppp = overlay::pixels_per_point(size[1], s.window.scale_factor() as f32);
        let editing = matches!(self.mode, Mode::Edit(_));
        let (game, shell_view, status, in_run) = match &mut self.mode {
            Mode::Edit(e) => {
                e.draw(&s.window, &mut s.renderer, &mut self.overlay, &mut self.scene, &view, size);
                if e.wants_exit() {
                    event_loop.exit();
                }
                (None, None, None, false)
            }
            Mode::Play(shell) => {
                let view = shell.view();
                let in_run = view.screen.in_run();
                (shell.game_mut(), Some(view), None, in_run)
            }
            Mode::Replay(r) => {
                let status = format!("Replay: {}   {}", r.player.status(), playback::HELP);
                (Some(&mut r.game), None, Some(status), true)
            }
        };
        let tick = match game {
            Some(game) => {
                let tick = game.tick();
                self.overlay.update(shell_view.as_ref(), status.as_deref(), size, ppp);
                let focus = game.ship().map_or(glam::Vec2::NAN, |ship| ship.prev_pos.lerp(ship.pos, alpha));
                let map = [game.walls().width(), game.walls().height()];
                let mut frame = self.scene.build(game, alpha);
                frame.camera = camera::follow(map, size, focus);
                frame.hud.visible = in_run;
                frame.egui = self.overlay.layer();
                s.renderer.render(&frame, &view);
                self.overlay.rendered();
                tick
            }
            None if editing => 0,
            None => return,
        };
        self.frames += 1;
        let last = self.opts.max_frames.is_some_and(|n| self.frames >= n);
        if last
            && let Some(path) = &self.opts.screenshot
            && let Err(e) = screenshot(&s.renderer, &texture.texture, path)
        {
            self.error = Some(AppError::Render(e));
        }
        s.window.pre_present_notify();
        s.renderer.gpu().queue.present(texture);
        if last {
            log::info!("shown {} frames, {tick} ticks; exiting", self.frames);
            event_loop.exit();
        }
    }

    fn key(&mut self, code: KeyCode, state: ElementState, repeat: bool) {
        let pressed = state == ElementState::Pressed && !repeat;
        match &mut self.mode {
            // The editor's keys reach it through egui.
            Mode::Edit(_) => {}
            Mode::Replay(r) => {
                if pressed {
                    playback::key(&mut r.player, &mut r.game, code);
                }
            }
            Mode::Play(shell) if pressed && shell.wants_key() => shell.bind_key(code),
            Mode::Play(shell) if pressed && code == KeyCode::F11 => shell.toggle_fullscreen(),
            Mode::Play(_) => match state {
                ElementState::Pressed if !repeat => self.keyboard.key_down(code),
                ElementState::Pressed => {}
                ElementState::Released => self.keyboard.key_up(code),
            },
        }
    }
}

/// Writes the window's frame `texture` (BGRA or RGBA) to `path` as an RGBA PNG.
fn screenshot(
    renderer: &Renderer,
    texture: &wgpu::Texture,
    path: &std::path::Path,
) -> Result<(), RenderError> {
    let mut pixels = renderer.read_texture(texture)?;
    if matches!(texture.format(), wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Bgra8UnormSrgb) {
        pixels.chunks_exact_mut(4).for_each(|p| p.swap(0, 2));
    }
    crate::render::write_png(path, texture.width(), texture.height(), &pixels)
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.surface.is_some() {
            return;
        }
        match self.open_window(event_loop) {
            Ok(s) => self.surface = Some(s),
            Err(e) => self.fail(event_loop, e),
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        if let (Mode::Edit(e), Some(s)) = (&mut self.mode, self.surface.as_ref())
            && let Some(egui) = e.egui.as_mut()
        {
            let _ = egui.on_window_event(&s.window, &event);
        }
        match event {
            WindowEvent::CloseRequested => {
                let close = match &mut self.mode {
                    Mode::Edit(e) => e.close_requested(),
                    _ => true,
                };
                if close {
                    event_loop.exit();
                }
            }
            WindowEvent::Resized(size) => {
                if let Some(s) = self.surface.as_mut() {
                    s.config.width = size.width.max(1);
                    s.config.height = size.height.max(1);
                    s.surface.configure(&s.renderer.gpu().device, &s.config);
                    if let Err(e) = s.renderer.resize([s.config.width, s.config.height]) {
                        log::warn!("cannot resize the renderer: {e}");
                    }
                }
            }
            WindowEvent::Focused(true) => self.focused = true,
            // Only a window that had focus loses it: some systems report a new window unfocused.
            WindowEvent::Focused(false) if self.focused => {
                self.focused = false;
                self.keyboard.release_all();
                if let Mode::Play(shell) = &mut self.mode {
                    shell.focus_lost();
                }
            }
            WindowEvent::KeyboardInput { event, .. } => {
                if let PhysicalKey::Code(code) = event.physical_key {
                    self.key(code, event.state, event.repeat);
                }
            }
            WindowEvent::RedrawRequested => self.redraw(event_loop),
            _ => {}
        }
    }

    fn about_to_wait(&mut self, _event_loop: &ActiveEventLoop) {
        if let Some(s) = self.surface.as_ref() {
            s.window.request_redraw();
        }
    }
}
