//! Golden-image tests of the render graph: each scene isolates one pass of the GDC 2010
//! PixelJunk Shooter talk's fluid renderer (Episode 2), is compared with `tests/golden/<name>.png`
//! with a tolerance, and also asserts a number showing the pass had its effect (so a golden
//! re-blessed after a regression still fails).
//!
//! Re-bless with `MAGMAFLOW_BLESS=1 cargo test --test golden` (say why in the commit). On a
//! mismatch `<name>-actual.png` and `<name>-difference.png` are written next to the golden.
//! Without a GPU adapter the tests print a message and pass, unless `CI=true`.

use std::path::PathBuf;

use magmaflow::render::synthetic::{self, Blob, MAGMA, STEAM, SyntheticScene, TOXIC, WATER};
use magmaflow::render::{
    FoamEvent, Phase, RenderSettings, Renderer, Sprite, SpriteKind, read_png, write_png,
};

const W: u32 = 256;
const H: u32 = 160;

/// Pixels whose largest channel difference exceeds this count as different.
const PIXEL_THRESHOLD: u8 = 24;
/// At most this share of pixels may differ (llvmpipe vs a GPU, float rounding in blur chains).
const MAX_DIFFERING: f64 = 0.004;
/// And the whole picture may differ by at most this mean absolute channel difference (out of
/// 255), so many small shifts under the threshold fail too.
const MAX_MEAN_DIFF: f64 = 1.0;

fn renderer() -> Option<Renderer> {
    match Renderer::new_headless([W, H]) {
        Ok(r) => Some(r),
        Err(e) if std::env::var("CI").as_deref() == Ok("true") => {
            panic!("CI=true but no GPU adapter for golden tests: {e}")
        }
        Err(e) => {
            eprintln!("skipping golden test: {e}");
            None
        }
    }
}

fn golden_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

/// Compares with the stored golden (or blesses it).
fn check_golden(name: &str, rgba: &[u8]) {
    let dir = golden_dir();
    let path = dir.join(format!("{name}.png"));
    if std::env::var("MAGMAFLOW_BLESS").as_deref() == Ok("1") {
        std::fs::create_dir_all(&dir).expect("golden dir");
        write_png(&path, W, H, rgba).expect("bless golden");
        return;
    }
    let actual = dir.join(format!("{name}-actual.png"));
    let Ok((gw, gh, golden)) = read_png(&path) else {
        write_png(&actual, W, H, rgba).ok();
        panic!("missing golden {}; wrote {}; bless with MAGMAFLOW_BLESS=1", path.display(), actual.display());
    };
    assert_eq!((gw, gh), (W, H), "golden {name} has the wrong size");
    let differing = differing_pixels(rgba, &golden, PIXEL_THRESHOLD);
    let allowed = (f64::from(W * H) * MAX_DIFFERING) as usize;
    let mean = mean_diff(rgba, &golden, 0, 0, W, H);
    if differing > allowed || mean > MAX_MEAN_DIFF {
        write_png(&actual, W, H, rgba).ok();
        let diff: Vec<u8> = rgba
            .chunks_exact(4)
            .zip(golden.chunks_exact(4))
            .flat_map(|(a, b)| {
                let d = (0..3).map(|i| a[i].abs_diff(b[i])).max().unwrap_or(0);
                let v = d.saturating_mul(4);
                [v, v, v, 255]
            })
            .collect();
        write_png(&dir.join(format!("{name}-difference.png")), W, H, &diff).ok();
        panic!(
            "{name}: {differing} pixels differ by more than {PIXEL_THRESHOLD} (allowed {allowed}), \
             a mean difference of {mean:.2} (allowed {MAX_MEAN_DIFF}); \
             see {name}-actual.png and {name}-difference.png in {}; if the change is intended, \
             re-bless with MAGMAFLOW_BLESS=1 and say why in the commit",
            dir.display()
        );
    }
}

fn differing_pixels(a: &[u8], b: &[u8], threshold: u8) -> usize {
    a.chunks_exact(4)
        .zip(b.chunks_exact(4))
        .filter(|(p, q)| (0..3).any(|i| p[i].abs_diff(q[i]) > threshold))
        .count()
}

fn px(rgba: &[u8], x: u32, y: u32) -> [u8; 4] {
    let i = ((y * W + x) * 4) as usize;
    [rgba[i], rgba[i + 1], rgba[i + 2], rgba[i + 3]]
}

fn luma(p: [u8; 4]) -> f32 {
    0.299 * f32::from(p[0]) + 0.587 * f32::from(p[1]) + 0.114 * f32::from(p[2])
}

/// Mean absolute channel difference over the pixels of a rectangle.
fn mean_diff(a: &[u8], b: &[u8], x0: u32, y0: u32, x1: u32, y1: u32) -> f64 {
    let mut sum = 0u64;
    for y in y0..y1 {
        for x in x0..x1 {
            let (p, q) = (px(a, x, y), px(b, x, y));
            sum += (0..3).map(|i| u64::from(p[i].abs_diff(q[i]))).sum::<u64>();
        }
    }
    sum as f64 / f64::from((x1 - x0) * (y1 - y0) * 3)
}

/// Settings with every optional effect off, so a scene shows one pass alone.
fn isolated() -> RenderSettings {
    RenderSettings {
        image_lag: false,
        flow_pattern: false,
        foam: false,
        refraction: false,
        ..RenderSettings::default()
    }
}

fn render(r: &mut Renderer, s: &SyntheticScene) -> Vec<u8> {
    r.render_to_rgba(&s.frame()).expect("render")
}

fn water_disc(s: &mut SyntheticScene, centre: [f32; 2], radius: f32) -> usize {
    s.add_blob(Blob::still(centre, [radius, radius], Phase::Liquid, WATER))
}

#[test]
fn surface_aa_has_intermediate_edge_pixels_and_a_tinted_band() {
    let Some(mut r) = renderer() else { return };
    *r.settings_mut() = isolated();
    let mut s = SyntheticScene::new(W, H, 6, 1);
    water_disc(&mut s, [128.0, 80.0], 40.0);
    let img = render(&mut r, &s);
    check_golden("surface_aa", &img);
    // Scan row 80 from the background into the blob: find the ramp up to the bright band.
    let row: Vec<f32> = (40..128).map(|x| luma(px(&img, x, 80))).collect();
    let bg = row[0];
    let peak = row.iter().cloned().fold(f32::MIN, f32::max);
    let interior = luma(px(&img, 128, 80));
    let hi = row.iter().position(|&l| l >= bg + 0.9 * (peak - bg)).expect("surface found");
    let lo = row[..hi].iter().rposition(|&l| l <= bg + 0.1 * (peak - bg)).expect("background before surface");
    let ramp = hi - lo - 1;
    assert!(
        (1..=3).contains(&ramp),
        "surface ramp {ramp} px (want 1..=3: anti-aliased but crisp), bg {bg} peak {peak}"
    );
    // Second threshold: the surface band is lighter than the deep body.
    assert!(peak > interior + 15.0, "band {peak} vs body {interior}");
}

/// A sparse column of falling particles: too far apart to merge on their own.
fn falling_stream(s: &mut SyntheticScene) {
    for k in 0..8 {
        for dx in [-1.5, 1.5] {
            s.push([128.0 + dx, 14.0 + 14.0 * k as f32], [0.0, 7.0], Phase::Liquid, WATER, 0.0);
        }
    }
}

fn column_coverage(img: &[u8], empty: &[u8], y0: u32, y1: u32) -> f64 {
    let covered =
        (y0..y1).filter(|&y| (0..3).any(|i| px(img, 128, y)[i].abs_diff(px(empty, 128, y)[i]) > 20)).count();
    covered as f64 / f64::from(y1 - y0)
}

#[test]
fn image_lag_keeps_a_falling_stream_cohesive() {
    let Some(mut r) = renderer() else { return };
    let empty = render(&mut r, &SyntheticScene::new(W, H, 6, 2));
    let run = |r: &mut Renderer, lag: bool| {
        *r.settings_mut() = RenderSettings { image_lag: lag, ..isolated() };
        r.reset_history();
        let mut s = SyntheticScene::new(W, H, 6, 2);
        falling_stream(&mut s);
        let mut img = Vec::new();
        for _ in 0..6 {
            img = render(r, &s);
            s.advance(0.0);
        }
        img
    };
    let with_lag = run(&mut r, true);
    let without = run(&mut r, false);
    check_golden("image_lag", &with_lag);
    // At the last frame the stream's particles sit at y = 49, 63, .., 147.
    let (on, off) = (column_coverage(&with_lag, &empty, 60, 140), column_coverage(&without, &empty, 60, 140));
    eprintln!("stream coverage with lag {on}, without {off}");
    assert!(on > 0.95, "with lag the stream is continuous: coverage {on}");
    assert!(off < on - 0.15, "without lag it breaks into drops: {off} vs {on}");
    // Behind the head of the stream (above its first particle) only the lag leaves liquid.
    let behind_on = column_coverage(&with_lag, &empty, 36, 43);
    let behind_off = column_coverage(&without, &empty, 36, 43);
    eprintln!("behind the head: with lag {behind_on}, without {behind_off}");
    assert!(behind_on > 0.5 && behind_off == 0.0, "trail {behind_on} vs {behind_off}");
}

fn pool(seed: u64) -> SyntheticScene {
    let mut s = SyntheticScene::new(W, H, 6, seed);
    s.add_blob(Blob::still([128.0, 115.0], [110.0, 36.0], Phase::Liquid, WATER));
    s
}

#[test]
fn foam_whitens_liquid_only_where_the_events_are() {
    let Some(mut r) = renderer() else { return };
    let mut s = pool(3);
    let plain = render(&mut r, &s);
    for k in 0..6 {
        s.foam.push(FoamEvent { pos: [50.0 + 30.0 * k as f32, 84.0 + (k % 2) as f32 * 6.0], strength: 1.0 });
    }
    *r.settings_mut() = RenderSettings { foam: true, ..isolated() };
    r.reset_history();
    assert!(r.active_passes(&s.frame()).contains(&"foam"));
    let foamy = render(&mut r, &s);
    check_golden("foam", &foamy);
    let whiter = plain
        .chunks_exact(4)
        .zip(foamy.chunks_exact(4))
        .filter(|(a, b)| {
            b.iter().take(3).min() > a.iter().take(3).min().map(|m| m.saturating_add(25)).as_ref()
        })
        .count();
    assert!(whiter > 60, "foam whitened {whiter} pixels");
    // Air above the pool is untouched: foam never paints where there is no liquid.
    assert!(mean_diff(&plain, &foamy, 10, 10, 246, 60) < 0.05);
}

#[test]
fn flow_pattern_adds_lighter_spots_that_follow_particle_uv() {
    let Some(mut r) = renderer() else { return };
    *r.settings_mut() = isolated();
    let s = pool(4);
    let plain = render(&mut r, &s);
    *r.settings_mut() = RenderSettings { flow_pattern: true, ..isolated() };
    let flow = render(&mut r, &s);
    check_golden("flow_pattern", &flow);
    let changed: Vec<(f32, f32)> = plain
        .chunks_exact(4)
        .zip(flow.chunks_exact(4))
        .filter(|(a, b)| (0..3).any(|i| a[i].abs_diff(b[i]) > 20))
        .map(|(a, b)| (luma([a[0], a[1], a[2], 255]), luma([b[0], b[1], b[2], 255])))
        .collect();
    assert!(changed.len() > 200, "flow spots cover {} pixels", changed.len());
    let lighter = changed.iter().filter(|(a, b)| b > a).count();
    assert!(lighter as f64 > 0.95 * changed.len() as f64, "spots are lighter: {lighter}/{}", changed.len());
    // The same particles with other UVs give another pattern: the spots follow the UV.
    // (Shifting each UV by a half wraps those near the centre, where the spots are, to the
    // corners; a rotation about the centre would keep every spot.)
    let mut other = pool(4);
    other.uv.iter_mut().for_each(|uv| *uv = [(uv[0] + 0.5).fract(), (uv[1] + 0.5).fract()]);
    let moved = render(&mut r, &other);
    let moved = differing_pixels(&flow, &moved, 20);
    assert!(moved > 200, "only {moved} pixels moved");
}

fn striped_water(s: &mut SyntheticScene) {
    // Thin vertical rock stripes behind the water make any displacement visible.
    for x in (40..216).step_by(8) {
        s.fill_walls(x, 30, x + 2, 130);
    }
    water_disc(s, [128.0, 80.0], 42.0);
}

#[test]
fn refraction_bends_what_is_seen_through_water() {
    let Some(mut r) = renderer() else { return };
    let mut s = SyntheticScene::new(W, H, 6, 6);
    striped_water(&mut s);
    *r.settings_mut() = isolated();
    let straight = render(&mut r, &s);
    *r.settings_mut() = RenderSettings { refraction: true, ..isolated() };
    r.reset_history();
    assert!(r.active_passes(&s.frame()).contains(&"refraction"));
    let bent = render(&mut r, &s);
    check_golden("refraction", &bent);
    let inside = mean_diff(&straight, &bent, 100, 55, 156, 105);
    let outside = mean_diff(&straight, &bent, 10, 10, 60, 25);
    assert!(inside > 4.0, "refraction moved the stripes by mean {inside} levels");
    assert!(outside < 0.05, "nothing bends outside the water: {outside}");
}

#[test]
fn gas_is_a_translucent_cloud_and_only_gas_levels_blur_gas() {
    let Some(mut r) = renderer() else { return };
    *r.settings_mut() = isolated();
    let mut s = SyntheticScene::new(W, H, 6, 7);
    for x in (40..216).step_by(16) {
        s.fill_walls(x, 40, x + 6, 120);
    }
    let empty = render(&mut r, &s);
    assert!(!r.active_passes(&s.frame()).contains(&"blur_gas"));
    for (centre, material) in [([100.0, 80.0], STEAM), ([165.0, 75.0], TOXIC)] {
        s.add_blob(Blob::still(centre, [40.0, 28.0], Phase::Gas, material).spaced(5.0).moving([0.5, -0.3]));
    }
    let active = r.active_passes(&s.frame());
    assert!(active.contains(&"blur_gas") && !active.contains(&"blur_liquid"), "{active:?}");
    let gas = render(&mut r, &s);
    check_golden("gas", &gas);
    let changed = differing_pixels(&empty, &gas, 12);
    assert!(changed > 2500, "gas covers {changed} pixels");
    // Translucent: the rock stripes still show through the cloud (they differ from the gaps).
    let stripe = luma(px(&gas, 90, 80));
    let gap = luma(px(&gas, 100, 80));
    assert!((stripe - gap).abs() > 8.0, "stripe {stripe} vs gap {gap} under the cloud");
}

#[test]
fn walls_are_textured_and_one_pixel_walls_survive() {
    let Some(mut r) = renderer() else { return };
    let mut s = SyntheticScene::new(W, H, 8, 8);
    // A round boulder, a slope and a 1 px thin wall.
    for y in 0..H {
        for x in 0..W {
            let (dx, dy) = (x as f32 - 70.0, y as f32 - 90.0);
            if dx * dx + dy * dy < 900.0 || (x > 120 && x < 180 && y as i32 > 200 - x as i32) {
                s.walls[(y * W + x) as usize] = 1;
            }
        }
    }
    s.fill_walls(215, 20, 216, 140);
    let img = render(&mut r, &s);
    check_golden("walls", &img);
    let thin = luma(px(&img, 215, 80));
    let left = luma(px(&img, 212, 80));
    let right = luma(px(&img, 218, 80));
    assert!(thin > left + 15.0 && thin > right + 15.0, "1 px wall {thin} vs {left}/{right}");
    // Rock texture: luminance varies inside the boulder (std dev of a 20x20 patch).
    let lum: Vec<f32> =
        (80..100).flat_map(|y| (60..80).map(move |x| (x, y))).map(|(x, y)| luma(px(&img, x, y))).collect();
    let mean = lum.iter().sum::<f32>() / lum.len() as f32;
    let sd = (lum.iter().map(|l| (l - mean).powi(2)).sum::<f32>() / lum.len() as f32).sqrt();
    assert!(sd > 6.0, "rock texture std dev {sd}");
    // Walls upload once; an unchanged bitmap is not re-uploaded.
    s.walls_changed = false;
    render(&mut r, &s);
    assert_eq!(r.stats().wall_uploads, 1);
    s.walls_changed = true;
    render(&mut r, &s);
    assert_eq!(r.stats().wall_uploads, 2);
}

#[test]
fn sprites_draw_each_kind_in_its_colours() {
    let Some(mut r) = renderer() else { return };
    let mut s = SyntheticScene::new(W, H, 6, 9);
    let empty = render(&mut r, &s);
    let kinds = [SpriteKind::Ship, SpriteKind::Missile, SpriteKind::Survivor, SpriteKind::Enemy];
    for (i, kind) in kinds.into_iter().enumerate() {
        s.sprites.push(Sprite { pos: [40.0 + 58.0 * i as f32, 80.0], angle: 0.0, kind, radius: 16.0 });
    }
    let img = render(&mut r, &s);
    check_golden("sprites", &img);
    let at = |i: u32, fx: f32, fy: f32| {
        px(&img, (40.0 + 58.0 * i as f32 + fx * 16.0) as u32, (80.0 + fy * 16.0) as u32)
    };
    let ship_hull = at(0, -0.4, 0.0);
    let cockpit = at(0, 0.05, 0.0);
    assert!(ship_hull[0] > 180 && ship_hull[2] > 180, "ship hull {ship_hull:?}");
    assert!(cockpit[0] > 200 && cockpit[2] < 100, "cockpit {cockpit:?}");
    let tip = at(1, 0.7, 0.0);
    assert!(tip[0] > 180 && tip[1] < 80, "missile tip {tip:?}");
    let survivor = at(2, 0.0, 0.3);
    assert!(survivor[1] > 180 && survivor[0] < 140, "survivor {survivor:?}");
    let enemy = at(3, -0.4, 0.0);
    assert!(enemy[0] > 160 && enemy[1] < 60, "enemy {enemy:?}");
    // Outside the sprites nothing changed.
    assert!(mean_diff(&empty, &img, 10, 110, 246, 150) < 0.01);
}

#[test]
fn hud_shows_heat_score_and_pause() {
    let Some(mut r) = renderer() else { return };
    let mut s = SyntheticScene::new(W, H, 6, 10);
    s.hud.visible = true;
    s.hud.heat = 0.5;
    s.hud.score = 4321;
    s.hud.rescued = 2;
    s.hud.survivors_total = 7;
    s.message = "OVERHEAT!".into();
    let img = render(&mut r, &s);
    check_golden("hud", &img);
    // The gauge row: count fill-coloured pixels (yellow at half heat).
    let fill = (0..W).filter(|&x| {
        let p = px(&img, x, 7);
        p[0] > 200 && p[1] > 170 && p[2] < 80
    });
    let n = fill.count();
    assert_eq!(n, 20, "half-heat gauge fill is 20 px (40 px gauge at cell 1)");
    s.hud.paused = true;
    let paused = render(&mut r, &s);
    let dim = luma(px(&paused, 20, 120));
    let lit = luma(px(&img, 20, 120));
    assert!(dim < lit * 0.7 + 0.5, "pause dims the picture: {dim} vs {lit}");
}

#[test]
fn cave_overview_runs_every_fluid_pass() {
    let Some(mut r) = renderer() else { return };
    let mut s = synthetic::cave([W, H], 3000, 12);
    // A splash of loose droplets, so merging and lone drops both show.
    for _ in 0..120 {
        let (a, b) = (s.rng.unit(), s.rng.unit());
        s.push([95.0 + 40.0 * a, 20.0 + 50.0 * b], [0.0, 3.0], Phase::Liquid, WATER, 0.0);
    }
    s.add_blob(Blob::still([215.0, 128.0], [14.0, 8.0], Phase::Liquid, MAGMA).hot(0.9));
    s.foam.push(FoamEvent { pos: [115.0, 112.0], strength: 1.0 });
    s.sprites.push(Sprite { pos: [128.0, 60.0], angle: 0.3, kind: SpriteKind::Ship, radius: 9.0 });
    let active = r.active_passes(&s.frame());
    let all = r.pass_names();
    let skipped: Vec<_> = all.iter().filter(|p| !active.contains(p)).collect();
    assert_eq!(
        skipped,
        [&"draft", &"hud", &"overlay", &"egui"],
        "everything but the editor's, HUD and egui runs"
    );
    let mut img = Vec::new();
    for _ in 0..3 {
        img = render(&mut r, &s);
        s.advance(0.3);
    }
    // Each fluid where the scene puts it: the magma glows, the water is blue, the foam whitens
    // it, the gas is a lighter cloud over the dark cave, the walls are drawn round it all.
    let (magma, water, foam, gas, cave, wall) = (
        px(&img, 215, 128),
        px(&img, 37, 68),
        px(&img, 115, 112),
        px(&img, 205, 30),
        px(&img, 20, 100),
        px(&img, 2, 80),
    );
    assert!(magma[0] > 200 && magma[1] > 80 && magma[2] < 120, "magma {magma:?}");
    assert!(water[2] > water[0] + 60, "water {water:?}");
    assert!(luma(foam) > luma(water) + 60.0, "foam {foam:?} on water {water:?}");
    assert!(luma(gas) > luma(cave) + 40.0, "gas {gas:?} over the cave {cave:?}");
    assert!(luma(wall) > luma(cave) + 20.0, "wall {wall:?} beside the cave {cave:?}");
    check_golden("cave", &img);
}
