//! Render-graph behaviour that needs a device but no golden image: pass selection by the
//! level's materials (GDC 2010 PixelJunk Shooter talk, Episode 2: solid / liquid / gas buffers),
//! the declared dataflow, the egui layer, size errors and the typed-sector vertex array.
//! Without a GPU adapter the tests print a message and pass, unless `CI=true`.

use magmaflow::render::passes;
use magmaflow::render::synthetic::{self, Blob, ROCK, SyntheticScene, WATER};
use magmaflow::render::{EguiLayer, OverlayVertex, Phase, RenderError, Renderer};

fn renderer(size: [u32; 2]) -> Option<Renderer> {
    match Renderer::new_headless(size) {
        Ok(r) => Some(r),
        Err(e) if std::env::var("CI").as_deref() == Ok("true") => {
            panic!("CI=true but no adapter: {e}")
        }
        Err(e) => {
            eprintln!("skipping render test: {e}");
            None
        }
    }
}

#[test]
fn only_the_passes_the_materials_need_run() {
    let Some(r) = renderer([128, 96]) else { return };
    let mut s = SyntheticScene::new(128, 96, 4, 1);
    assert_eq!(r.active_passes(&s.frame()), ["walls", "present"]);
    // Dry rock debris: solid buffer and blur only; nothing refracts, no lag, no flow.
    s.add_blob(Blob::still([40.0, 60.0], [10.0, 8.0], Phase::Solid, ROCK));
    assert_eq!(r.active_passes(&s.frame()), ["walls", "splat", "blur_solid", "composite", "present"]);
    // Water: the liquid chain including refraction, still no gas blur.
    s.add_blob(Blob::still([80.0, 60.0], [12.0, 10.0], Phase::Liquid, WATER));
    let active = r.active_passes(&s.frame());
    assert_eq!(
        active,
        [
            "walls",
            "splat",
            "image_lag",
            "blur_solid",
            "blur_liquid",
            "flow",
            "refraction",
            "composite",
            "present"
        ]
    );
    // The same water with a non-refracting palette entry drops refraction.
    s.palette[usize::from(WATER)].refraction = 0.0;
    assert!(!r.active_passes(&s.frame()).contains(&"refraction"));
    assert_eq!(r.pass_names().len(), 16);
}

#[test]
fn the_draft_look_draws_the_walls_flat_and_each_particle_as_a_square_of_its_colour() {
    let (w, h) = (128usize, 96usize);
    let Some(mut r) = renderer([w as u32, h as u32]) else { return };
    let mut s = SyntheticScene::new(w as u32, h as u32, 4, 1);
    s.push([64.0, 48.0], [0.0, 0.0], Phase::Liquid, WATER, 0.0);
    s.add_blob(Blob::still([30.0, 48.0], [8.0, 8.0], Phase::Solid, ROCK));
    let mut frame = s.frame();
    frame.draft = true;
    // Neither the fluid passes nor present: the draft draws straight into the output.
    assert_eq!(r.active_passes(&frame), ["draft"]);
    let rgba = r.render_to_rgba(&frame).expect("draft render");
    let px = |x: usize, y: usize| -> [u8; 4] { rgba[(y * w + x) * 4..][..4].try_into().unwrap() };
    let water = s.palette[usize::from(WATER)].rgba.map(|c| (c * 255.0).round() as u8);
    // The water particle is a square as wide as the particle spacing (half the splat radius each
    // side), in the palette's colour; the open cave around it is the background.
    for (x, y) in [(63, 47), (65, 49), (62, 46)] {
        assert_eq!(px(x, y)[..3], water[..3], "water at ({x}, {y})");
    }
    let background = px(70, 48);
    assert_ne!(background[..3], water[..3]);
    assert_eq!(px(70, 20), background, "the open cave is one flat colour");
    // The border is wall, flat and unlike the background; the rock blob is drawn in its colour.
    let wall = px(1, 1);
    assert_ne!(wall, background);
    assert_eq!(px(w - 2, h - 2), wall, "walls are one flat colour");
    let rock = s.palette[usize::from(ROCK)].rgba.map(|c| (c * 255.0).round() as u8);
    assert_eq!(px(30, 48)[..3], rock[..3]);
    // The same frame in the fluid look runs the fluid passes and looks different.
    frame.draft = false;
    assert!(!r.active_passes(&frame).contains(&"draft"));
    let full = r.render_to_rgba(&frame).expect("full render");
    assert_ne!(full, rgba);
    assert!(r.stats().wall_uploads >= 2, "each look keeps its own wall texture");
}

#[test]
fn declared_dataflow_is_consistent() {
    let Some(r) = renderer([64, 64]) else { return };
    // Every read has an earlier writer or comes from the scene / last frame.
    let gpu = r.gpu();
    let shared = magmaflow::render::graph::Shared::new(&gpu.device, wgpu::TextureFormat::Rgba8Unorm);
    let list = passes::standard_passes(&gpu.device, &shared);
    assert_eq!(passes::validate(&list), Ok(()));
    // Dropping the splat pass leaves the blur reading a texture nobody wrote.
    let without_splat: Vec<_> = list.into_iter().filter(|p| p.name() != "splat").collect();
    let err = passes::validate(&without_splat).expect_err("blur without splat");
    assert!(err.contains("image_lag") && err.contains("liquid"), "{err}");
}

#[test]
fn egui_layer_draws_over_the_scene() {
    let Some(mut r) = renderer([200, 120]) else {
        return;
    };
    let s = SyntheticScene::new(200, 120, 4, 2);
    let plain = r.render_to_rgba(&s.frame()).expect("render");
    let ctx = egui::Context::default();
    let input = egui::RawInput {
        screen_rect: Some(egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(200.0, 120.0))),
        ..Default::default()
    };
    let menu = |ui: &mut egui::Ui| {
        egui::Window::new("menu").fixed_pos((20.0, 20.0)).show(ui.ctx(), |ui| {
            ui.label("magmaflow");
        });
    };
    // egui lays windows out invisibly on their first frame; the second frame shows them.
    let first = ctx.run_ui(input.clone(), menu);
    let mut out = ctx.run_ui(input, menu);
    let mut deltas = first.textures_delta;
    deltas.append(std::mem::take(&mut out.textures_delta));
    let primitives = ctx.tessellate(out.shapes, out.pixels_per_point);
    let mut frame = s.frame();
    frame.egui = Some(EguiLayer {
        primitives: &primitives,
        textures_delta: &deltas,
        pixels_per_point: out.pixels_per_point,
        retained: None,
    });
    assert!(r.active_passes(&frame).contains(&"egui"));
    let ui = r.render_to_rgba(&frame).expect("render with egui");
    let changed = plain.chunks_exact(4).zip(ui.chunks_exact(4)).filter(|(a, b)| a != b).count();
    assert!(changed > 1000, "egui window covers {changed} pixels");
    // The top-left corner (outside the window) is untouched.
    assert_eq!(plain[..4 * 10], ui[..4 * 10]);
    // egui 0.37 insists the app marks the deltas handled once the renderer applied them.
    deltas.clear();
}

/// A right-hand side panel of `width` points holding `text`, tessellated for a `size` window:
/// (primitives, texture deltas).
fn panel(size: [f32; 2], width: f32, text: &str) -> (Vec<egui::ClippedPrimitive>, egui::TexturesDelta) {
    let ctx = egui::Context::default();
    let input = egui::RawInput {
        screen_rect: Some(egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(size[0], size[1]))),
        ..Default::default()
    };
    let ui = |ui: &mut egui::Ui| {
        egui::Panel::right("panel").exact_size(width).resizable(false).show(ui, |ui| {
            ui.label(text);
            let _ = ui.button("a button");
        });
    };
    let first = ctx.run_ui(input.clone(), ui);
    let mut out = ctx.run_ui(input, ui);
    let mut deltas = first.textures_delta;
    deltas.append(std::mem::take(&mut out.textures_delta));
    (ctx.tessellate(out.shapes, out.pixels_per_point), deltas)
}

#[test]
fn a_retained_panel_is_drawn_once_and_copied_the_same_while_it_stays_the_same() {
    let (w, h) = (240u32, 120u32);
    let Some(mut r) = renderer([w, h]) else { return };
    let mut s = SyntheticScene::new(w, h, 4, 5);
    s.add_blob(Blob::still([60.0, 60.0], [20.0, 14.0], Phase::Liquid, WATER));
    let region = egui::Rect::from_min_max(egui::pos2(160.0, 0.0), egui::pos2(240.0, 120.0));
    let (primitives, mut deltas) = panel([w as f32, h as f32], 80.0, "tick 1");
    let draw = |r: &mut Renderer, retained: Option<egui::Rect>, deltas: &egui::TexturesDelta| {
        let mut frame = s.frame();
        frame.draft = true;
        frame.egui = Some(EguiLayer {
            primitives: &primitives,
            textures_delta: deltas,
            pixels_per_point: 1.0,
            retained,
        });
        r.render_to_rgba(&frame).expect("render")
    };
    let live = draw(&mut r, None, &deltas);
    let drawn = r.stats().retained_draws;
    let retained = draw(&mut r, Some(region), &deltas);
    assert_eq!(r.stats().retained_draws, drawn + 1, "the region is drawn the first time");
    assert_eq!(retained, live, "the copied panel is the panel");
    deltas.clear();
    let again = draw(&mut r, Some(region), &deltas);
    assert_eq!(r.stats().retained_draws, drawn + 1, "the same panel is copied, not drawn");
    assert_eq!(again, live);
    // A changed panel is drawn again.
    let (changed, mut changed_deltas) = panel([w as f32, h as f32], 80.0, "tick 2");
    let mut frame = s.frame();
    frame.draft = true;
    frame.egui = Some(EguiLayer {
        primitives: &changed,
        textures_delta: &changed_deltas,
        pixels_per_point: 1.0,
        retained: Some(region),
    });
    let other = r.render_to_rgba(&frame).expect("render");
    assert_eq!(r.stats().retained_draws, drawn + 2);
    assert_ne!(other, live);
    changed_deltas.clear();
}

#[test]
fn the_draft_draws_its_walls_again_only_when_they_or_the_camera_change() {
    let Some(mut r) = renderer([96, 64]) else { return };
    let mut s = SyntheticScene::new(96, 64, 4, 6);
    let draws = |r: &mut Renderer, s: &SyntheticScene| {
        let mut frame = s.frame();
        frame.draft = true;
        let image = r.render_to_rgba(&frame).expect("render");
        (r.stats().draft_wall_draws, image)
    };
    let (first, image) = draws(&mut r, &s);
    s.walls_changed = false;
    let (second, same) = draws(&mut r, &s);
    assert_eq!((first, second), (1, 1), "the second frame copies the walls");
    assert_eq!(same, image);
    s.camera.min[0] += 8.0;
    s.camera.max[0] += 8.0;
    let (third, panned) = draws(&mut r, &s);
    assert_eq!(third, 2, "a new camera draws them again");
    assert_ne!(panned, image);
    s.fill_walls(40, 20, 50, 30);
    s.walls_changed = true;
    let (fourth, _) = draws(&mut r, &s);
    assert_eq!(fourth, 3, "new walls draw them again");
}

#[test]
fn overlay_triangles_are_drawn_over_the_level_in_their_colour() {
    let (w, h) = (64usize, 48usize);
    let Some(mut r) = renderer([w as u32, h as u32]) else { return };
    let s = SyntheticScene::new(w as u32, h as u32, 4, 7);
    let red = [255, 0, 0, 255];
    let v = |x: f32, y: f32| OverlayVertex { pos: [x, y], color: red };
    let quad = [v(10.0, 10.0), v(30.0, 10.0), v(30.0, 20.0), v(10.0, 10.0), v(30.0, 20.0), v(10.0, 20.0)];
    let mut frame = s.frame();
    frame.overlay = &quad;
    assert!(r.active_passes(&frame).contains(&"overlay"));
    let rgba = r.render_to_rgba(&frame).expect("render");
    let px = |x: usize, y: usize| rgba[(y * w + x) * 4..][..4].to_vec();
    assert_eq!(px(20, 15), red);
    assert_eq!(px(11, 19), red);
    assert_ne!(px(35, 15), red, "nothing outside the quad");
    frame.overlay = &[];
    assert!(!r.active_passes(&frame).contains(&"overlay"));
}

#[test]
fn bad_sizes_are_errors_not_panics() {
    let Some(mut r) = renderer([32, 32]) else {
        return;
    };
    assert!(matches!(r.resize([0, 10]), Err(RenderError::BadSize { width: 0, .. })));
    assert!(matches!(r.resize([1 << 20, 10]), Err(RenderError::BadSize { .. })));
    assert!(matches!(
        Renderer::new_headless([0, 0]),
        Err(RenderError::BadSize { .. }) | Err(RenderError::NoAdapter(_))
    ));
    // Resizing works and the next frame has the new size.
    r.resize([48, 20]).expect("resize");
    let s = SyntheticScene::new(48, 20, 2, 3);
    assert_eq!(r.render_to_rgba(&s.frame()).expect("render").len(), 48 * 20 * 4);
}

#[test]
fn sectors_follow_the_particle_count() {
    let Some(mut r) = renderer([160, 90]) else {
        return;
    };
    let s = synthetic::cave([160, 90], 5000, 4);
    r.render_to_rgba(&s.frame()).expect("render");
    let per_phase: usize = [Phase::Solid, Phase::Liquid, Phase::Gas]
        .iter()
        .map(|&p| s.phase.iter().filter(|&&q| q == p).count().div_ceil(512))
        .sum();
    assert_eq!(r.stats().sectors, per_phase);
}

/// Renders `s` through `new_for_surface` into a texture of `format` and returns it as RGBA.
fn through_surface(s: &SyntheticScene, format: wgpu::TextureFormat) -> Vec<u8> {
    let gpu = magmaflow::render::Gpu::headless().expect("device");
    let mut surface = Renderer::new_for_surface(gpu.clone(), format, [96, 64]).expect("surface renderer");
    let texture = gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("fake surface"),
        size: wgpu::Extent3d { width: 96, height: 64, depth_or_array_layers: 1 },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    surface.render(&s.frame(), &texture.create_view(&Default::default()));
    assert!(matches!(surface.render_to_rgba(&s.frame()), Err(RenderError::NotHeadless)));
    let bgra = surface.read_texture(&texture).expect("read back");
    bgra.chunks_exact(4).flat_map(|p| [p[2], p[1], p[0], p[3]]).collect()
}

fn worst_difference(a: &[u8], b: &[u8]) -> u8 {
    a.iter().zip(b).map(|(x, y)| x.abs_diff(*y)).max().unwrap_or(255)
}

#[test]
fn window_surface_formats_look_like_the_headless_image() {
    let Some(mut headless) = renderer([96, 64]) else {
        return;
    };
    let mut s = synthetic::cave([96, 64], 1500, 5);
    let fluid = headless.render_to_rgba(&s.frame()).expect("headless");
    // Bgra8UnormSrgb: the picture is decoded before the hardware re-encodes, so it round-trips.
    let srgb = through_surface(&s, wgpu::TextureFormat::Bgra8UnormSrgb);
    assert!(worst_difference(&fluid, &srgb) <= 3, "sRGB surface: {}", worst_difference(&fluid, &srgb));
    // Bgra8Unorm (what egui-wgpu prefers): the same bytes, channels swapped, sprites included.
    // (On an sRGB target translucent sprite edges blend in linear light and differ slightly.)
    s.sprites.push(magmaflow::render::Sprite {
        pos: [48.0, 30.0],
        angle: 0.0,
        kind: magmaflow::render::SpriteKind::Ship,
        radius: 8.0,
    });
    headless.reset_history();
    let reference = headless.render_to_rgba(&s.frame()).expect("headless");
    let unorm = through_surface(&s, wgpu::TextureFormat::Bgra8Unorm);
    assert!(
        worst_difference(&reference, &unorm) <= 1,
        "Bgra8Unorm: {}",
        worst_difference(&reference, &unorm)
    );
}
