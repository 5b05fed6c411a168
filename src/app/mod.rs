//! The window: a winit `ApplicationHandler` that runs the game at a fixed 60 Hz and renders at
//! whatever rate the display allows, interpolating between the last two ticks.

use std::fmt;
use std::sync::Arc;
use std::time::Instant;

use winit::application::ApplicationHandler;
use winit::event::{ElementState, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::PhysicalKey;
use winit::window::{Window, WindowId};

mod overlay;
mod playback;
mod scene;
mod sound;

pub use scene::SceneBuilder;
pub use sound::tick_sounds;

use crate::audio::{Audio, AudioMode, SoundEvent};
use crate::game::{Game, TICK_DT};
use crate::input::{Gamepads, KeyboardState, merge};
use crate::level::Level;
use crate::render::{Gpu, RenderError, Renderer};
use crate::replay::{Player, Recorder, header_for};
use crate::sim::MaterialTable;
use overlay::Overlay;

/// Never simulate more than this many ticks per rendered frame: after a stall the game slows
/// down instead of freezing in a catch-up spiral.
const MAX_TICKS_PER_FRAME: u32 = 5;

pub struct PlayOptions {
    pub level: Level,
    pub materials: MaterialTable,
    /// Exit after this many rendered frames (smoke tests); `None` runs until closed.
    pub max_frames: Option<u64>,
    /// Record what is played as a replay to this file.
    pub record: Option<std::path::PathBuf>,
    /// Play these recorded frames instead of live input, from the given frame on.
    pub replay: Option<(Vec<crate::input::InputFrame>, u64)>,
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

struct App {
    opts: PlayOptions,
    game: Game,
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
    recorder: Option<Recorder>,
    /// Replaying instead of live play.
    player: Option<Player>,
    error: Option<AppError>,
}

/// Opens the window and plays until it is closed (or `max_frames` have been shown).
pub fn run(mut opts: PlayOptions) -> Result<(), AppError> {
    let event_loop = EventLoop::new().map_err(|e| AppError::NoDisplay(e.to_string()))?;
    event_loop.set_control_flow(ControlFlow::Poll);
    let mut game = Game::new(&opts.level, opts.materials.clone());
    let player = match opts.replay.take() {
        Some((inputs, start)) => {
            let mut player = Player::new(inputs, &mut game);
            player.seek(&mut game, start).map_err(AppError::Window)?;
            Some(player)
        }
        None => None,
    };
    let recorder = match &opts.record {
        Some(path) => {
            let header = header_for(&opts.level, &opts.materials, game.particles().config());
            Some(
                Recorder::create(path, &header)
                    .map_err(|e| AppError::Window(format!("cannot record to {}: {e}", path.display())))?,
            )
        }
        None => None,
    };
    let mut audio = Audio::new(AudioMode::Device);
    audio.set_music(true);
    let mut app = App {
        opts,
        game,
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
        recorder,
        player,
        error: None,
    };
    event_loop.run_app(&mut app).map_err(|e| AppError::Window(e.to_string()))?;
    if let Some(r) = app.recorder.take() {
        let path = r
            .finish(&mut app.game)
            .map_err(|e| AppError::Window(format!("cannot finish the recording: {e}")))?;
        log::info!("recorded {}", path.display());
    }
    match app.error {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

impl App {
    fn open_window(&mut self, event_loop: &ActiveEventLoop) -> Result<Surface, AppError> {
        let attrs = Window::default_attributes()
            .with_title(match self.player {
                Some(_) => format!("magmaflow - replay of {}", self.opts.level.file.name),
                None => format!("magmaflow - {}", self.opts.level.file.name),
            })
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
        surface.configure(&gpu.device, &config);
        let renderer = Renderer::new_for_surface(gpu, config.format, [config.width, config.height])
            .map_err(AppError::Render)?;
        self.scene.walls_dirty();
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
        if self.player.is_some() {
            if self.player.as_mut().map_or(0, |p| p.advance(&mut self.game, elapsed)) > 0 {
                self.play_tick_sounds();
            }
            return self.player.as_ref().map_or(1.0, Player::alpha);
        }
        self.accumulator = (self.accumulator + elapsed).min(TICK_DT * MAX_TICKS_PER_FRAME as f32);
        self.pads.poll();
        while self.accumulator >= TICK_DT {
            let input = merge(self.pads.frame(), self.keyboard.frame());
            let tick = self.game.tick();
            self.game.step(input);
            self.accumulator -= TICK_DT;
            if let Some(r) = self.recorder.as_mut()
                && let Err(e) = r.record(input, &mut self.game)
            {
                log::warn!("recording stopped: {e}");
                self.recorder = None;
            }
            if self.game.tick() != tick {
                self.play_tick_sounds();
            }
        }
        if self.game.paused() { 1.0 } else { self.accumulator / TICK_DT }
    }

    fn play_tick_sounds(&mut self) {
        self.sounds.clear();
        tick_sounds(&mut self.game, &mut self.sounds);
        self.audio.play(&self.sounds);
    }

    fn redraw(&mut self, event_loop: &ActiveEventLoop) {
        let alpha = self.advance();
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
        let status = self.player.as_ref().map(|p| format!("Replay: {}   {}", p.status(), playback::HELP));
        self.overlay.update(
            self.game.paused(),
            &self.opts.level.file.name,
            [s.config.width, s.config.height],
            status.as_deref(),
        );
        let mut frame = self.scene.build(&mut self.game, alpha);
        frame.egui = self.overlay.layer();
        s.renderer.render(&frame, &view);
        self.overlay.rendered();
        s.window.pre_present_notify();
        s.renderer.gpu().queue.present(texture);
        self.frames += 1;
        if self.opts.max_frames.is_some_and(|n| self.frames >= n) {
            log::info!("shown {} frames, {} ticks; exiting", self.frames, self.game.tick());
            event_loop.exit();
        }
    }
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
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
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
            WindowEvent::KeyboardInput { event, .. } => {
                if let PhysicalKey::Code(code) = event.physical_key {
                    if let Some(player) = self.player.as_mut() {
                        if event.state == ElementState::Pressed && !event.repeat {
                            playback::key(player, &mut self.game, code);
                        }
                        return;
                    }
                    match event.state {
                        ElementState::Pressed if !event.repeat => self.keyboard.key_down(code),
                        ElementState::Pressed => {}
                        ElementState::Released => self.keyboard.key_up(code),
                    }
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
