//! Pass "hud": the game-state overlay drawn from plain values -- heat gauge (blinking red when
//! overheating), score, survivors rescued / total, a pause overlay and a message line -- as
//! coloured rectangles and 5x7 pixel-font text, in target pixels.
//!
//! Source: the PixelJunk Shooter HUD elements the GDC 2010 talk's game shows (ship heat, score,
//! survivors); layout is ours. Text comes from [`super::font`].

use crate::render::fullscreen::{Load, target};
use crate::render::graph::{Pass, PassContext, Shared};
use crate::render::instanced::{ALPHA_OVER, GrowBuffer, InstancedDesc, InstancedPipeline};
use crate::render::passes::{font, names};
use crate::render::scene::Hud;
use crate::render::settings::Needs;

const WGSL: &str = include_str!("../shaders/hud.wgsl");

/// One HUD rectangle, target px, straight-alpha sRGB colour.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct HudRect {
    pub rect: [f32; 4],
    pub color: [f32; 4],
}

const TEXT: [f32; 4] = [0.95, 0.95, 0.9, 1.0];
const SHADOW: [f32; 4] = [0.0, 0.0, 0.0, 0.6];

/// Heat gauge colour: green when cool, yellow, then red; blinking when overheating.
pub fn heat_color(heat: f32, time: f32) -> [f32; 4] {
    let h = if heat.is_finite() { heat.clamp(0.0, 1.0) } else { 1.0 };
    let (r, g) = if h < 0.5 { (h * 2.0, 1.0) } else { (1.0, 2.0 - h * 2.0) };
    let blink = h > 0.8 && (time * 4.0).fract() >= 0.5;
    let k = if blink { 0.45 } else { 1.0 };
    [r * k, g * 0.85 * k, 0.15 * k, 1.0]
}

fn text(out: &mut Vec<HudRect>, s: &str, x: f32, y: f32, cell: f32, color: [f32; 4]) {
    let mut cells = Vec::new();
    let shadow = (cell * 0.5).max(1.0);
    font::layout(s, x + shadow, y + shadow, cell, &mut cells);
    out.extend(cells.drain(..).map(|rect| HudRect { rect, color: SHADOW }));
    font::layout(s, x, y, cell, &mut cells);
    out.extend(cells.into_iter().map(|rect| HudRect { rect, color }));
}

/// All HUD rectangles for a `size` target.
pub fn layout(hud: &Hud<'_>, size: [u32; 2], time: f32) -> Vec<HudRect> {
    let (w, h) = (size[0] as f32, size[1] as f32);
    let cell = (h / 240.0).round().max(1.0);
    let margin = 4.0 * cell;
    let mut out = Vec::new();

    // Heat gauge, top left.
    text(&mut out, "HEAT", margin, margin, cell, TEXT);
    let bar_x = margin + font::text_width("HEAT", cell) + 3.0 * cell;
    let bar_w = 40.0 * cell;
    let bar_h = font::HEIGHT * cell;
    out.push(HudRect {
        rect: [bar_x - cell, margin - cell, bar_w + 2.0 * cell, bar_h + 2.0 * cell],
        color: [0.0, 0.0, 0.0, 0.55],
    });
    let heat = if hud.heat.is_finite() { hud.heat.clamp(0.0, 1.0) } else { 1.0 };
    out.push(HudRect { rect: [bar_x, margin, bar_w * heat, bar_h], color: heat_color(heat, time) });

    // Score and survivors, top right, on levels that have survivors to rescue.
    if hud.survivors_total > 0 {
        let score = format!("SCORE {:06}", hud.score);
        let rescued = format!("RESCUED {}/{}", hud.rescued, hud.survivors_total);
        for (row, line) in [score, rescued].iter().enumerate() {
            let x = w - margin - font::text_width(line, cell);
            text(&mut out, line, x, margin + row as f32 * 10.0 * cell, cell, TEXT);
        }
    }

    // Message, bottom centre, on a dark band.
    if !hud.message.is_empty() {
        let tw = font::text_width(hud.message, cell);
        let x = ((w - tw) * 0.5).max(margin);
        let y = h - margin - bar_h;
        out.push(HudRect {
            rect: [x - 3.0 * cell, y - 3.0 * cell, tw + 6.0 * cell, bar_h + 6.0 * cell],
            color: [0.0, 0.0, 0.0, 0.5],
        });
        text(&mut out, hud.message, x, y, cell, [1.0, 0.85, 0.4, 1.0]);
    }

    // Pause: dim everything, big label in the middle.
    if hud.paused {
        out.push(HudRect { rect: [0.0, 0.0, w, h], color: [0.0, 0.0, 0.0, 0.45] });
        let big = cell * 3.0;
        let tw = font::text_width("PAUSED", big);
        text(&mut out, "PAUSED", (w - tw) * 0.5, (h - font::HEIGHT * big) * 0.5, big, TEXT);
    }
    out
}

pub struct HudPass {
    pipeline: InstancedPipeline,
    buffer: GrowBuffer,
}

impl HudPass {
    pub fn new(device: &wgpu::Device, shared: &Shared) -> HudPass {
        let attributes = wgpu::vertex_attr_array![0 => Float32x4, 1 => Float32x4];
        HudPass {
            pipeline: InstancedPipeline::new(
                device,
                shared,
                &InstancedDesc {
                    label: "hud",
                    wgsl: WGSL,
                    entries: ("vs_main", "fs_main"),
                    stride: std::mem::size_of::<HudRect>() as u64,
                    attributes: &attributes,
                    targets: &[target(shared.output_format, Some(ALPHA_OVER))],
                },
            ),
            buffer: GrowBuffer::new("hud rects"),
        }
    }
}

impl Pass for HudPass {
    fn name(&self) -> &'static str {
        "hud"
    }

    fn reads(&self) -> &'static [&'static str] {
        &[names::HUD_VALUES, names::OUTPUT]
    }

    fn writes(&self) -> &'static [&'static str] {
        &[names::OUTPUT]
    }

    fn active(&self, needs: &Needs) -> bool {
        needs.hud
    }

    fn encode(&mut self, ctx: &mut PassContext<'_, '_>) {
        let rects = layout(&ctx.scene.hud, ctx.output_size, ctx.scene.time);
        self.buffer.upload(&ctx.gpu.device, &ctx.gpu.queue, bytemuck::cast_slice(&rects));
        let output = ctx.output.clone();
        self.pipeline.draw(ctx, &self.buffer, 0..rects.len() as u32, &[&output], Load::Keep);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauge_fill_follows_heat_and_turns_red_when_hot() {
        let hud = |heat| Hud { visible: true, heat, ..Hud::default() };
        let fill = |heat| {
            let color = heat_color(heat, 0.0);
            layout(&hud(heat), [640, 360], 0.0).iter().find(|r| r.color == color).map(|r| r.rect[2])
        };
        let cell = (360.0f32 / 240.0).round();
        let half = fill(0.5).unwrap_or(-1.0);
        assert!((half - 20.0 * cell).abs() < 1e-3, "half-heat fill {half}");
        assert_eq!(heat_color(0.0, 0.0)[0], 0.0);
        assert_eq!(heat_color(1.0, 0.0)[0], 1.0);
        assert!(heat_color(0.9, 0.0)[0] > heat_color(0.9, 0.13)[0], "blinks when overheating");
        assert_eq!(heat_color(f32::NAN, 0.0), heat_color(1.0, 0.0));
    }

    #[test]
    fn pause_and_message_add_rectangles() {
        let base = Hud { visible: true, score: 42, rescued: 1, survivors_total: 3, ..Hud::default() };
        let n = layout(&base, [640, 360], 0.0).len();
        let paused = layout(&Hud { paused: true, ..base }, [640, 360], 0.0);
        assert!(paused.len() > n);
        assert!(paused.iter().any(|r| r.rect == [0.0, 0.0, 640.0, 360.0]));
        let msg = layout(&Hud { message: "GO", ..base }, [640, 360], 0.0);
        assert!(msg.len() > n);
    }

    #[test]
    fn score_and_rescue_counter_show_only_on_levels_with_survivors() {
        let with = Hud { visible: true, survivors_total: 3, ..Hud::default() };
        let without = Hud { survivors_total: 0, ..with };
        let right_half =
            |hud: &Hud| layout(hud, [640, 360], 0.0).iter().filter(|r| r.rect[0] > 320.0).count();
        assert_eq!(right_half(&without), 0, "nothing top right without survivors");
        assert!(right_half(&with) > 20, "SCORE and RESCUED text drawn");
    }
}
