//! Pass "sprites": entities drawn over the fluid as procedural signed-distance shapes (ship now;
//! missiles, survivors and enemies as the game grows), rotated by their angle, anti-aliased.
//!
//! Source: GDC 2010 PixelJunk Shooter talk -- the ship, survivors and enemies fly through the
//! fluid; they need no textures here. Instances share the graph's instanced-quad helper.

use crate::render::fullscreen::{Load, target};
use crate::render::graph::{Pass, PassContext, Shared};
use crate::render::instanced::{ALPHA_OVER, GrowBuffer, InstancedDesc, InstancedPipeline};
use crate::render::passes::names;
use crate::render::scene::Sprite;
use crate::render::settings::Needs;

const WGSL: &str = include_str!("../shaders/sprites.wgsl");

#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct SpriteInstance {
    pub pos: [f32; 2],
    /// (angle radians, radius world px).
    pub angle_radius: [f32; 2],
    pub kind: u32,
}

impl SpriteInstance {
    /// Non-finite positions or sizes would draw garbage across the screen: they are skipped.
    pub fn from_sprite(s: &Sprite) -> Option<SpriteInstance> {
        let finite = s.pos.iter().all(|v| v.is_finite()) && s.angle.is_finite() && s.radius.is_finite();
        (finite && s.radius > 0.0).then_some(SpriteInstance {
            pos: s.pos,
            angle_radius: [s.angle, s.radius],
            kind: s.kind as u32,
        })
    }
}

pub struct Sprites {
    pipeline: InstancedPipeline,
    buffer: GrowBuffer,
}

impl Sprites {
    pub fn new(device: &wgpu::Device, shared: &Shared) -> Sprites {
        let attributes = wgpu::vertex_attr_array![0 => Float32x2, 1 => Float32x2, 2 => Uint32];
        Sprites {
            pipeline: InstancedPipeline::new(
                device,
                shared,
                &InstancedDesc {
                    label: "sprites",
                    wgsl: WGSL,
                    entries: ("vs_main", "fs_main"),
                    stride: std::mem::size_of::<SpriteInstance>() as u64,
                    attributes: &attributes,
                    targets: &[target(shared.output_format, Some(ALPHA_OVER))],
                },
            ),
            buffer: GrowBuffer::new("sprites"),
        }
    }
}

impl Pass for Sprites {
    fn name(&self) -> &'static str {
        "sprites"
    }

    fn reads(&self) -> &'static [&'static str] {
        &[names::SPRITES, names::OUTPUT]
    }

    fn writes(&self) -> &'static [&'static str] {
        &[names::OUTPUT]
    }

    fn active(&self, needs: &Needs) -> bool {
        needs.sprites
    }

    fn encode(&mut self, ctx: &mut PassContext<'_, '_>) {
        let instances: Vec<SpriteInstance> =
            ctx.scene.sprites.iter().filter_map(SpriteInstance::from_sprite).collect();
        self.buffer.upload(&ctx.gpu.device, &ctx.gpu.queue, bytemuck::cast_slice(&instances));
        let output = ctx.output.clone();
        self.pipeline.draw(ctx, &self.buffer, 0..instances.len() as u32, &[&output], Load::Keep);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::scene::SpriteKind;

    #[test]
    fn bad_sprites_are_skipped_and_kinds_keep_their_shader_ids() {
        let ok = Sprite { pos: [1.0, 2.0], angle: 0.5, kind: SpriteKind::Enemy, radius: 8.0 };
        let i = SpriteInstance::from_sprite(&ok).map(|i| (i.kind, i.angle_radius));
        assert_eq!(i, Some((3, [0.5, 8.0])));
        let nan = Sprite { pos: [f32::NAN, 2.0], ..ok };
        assert!(SpriteInstance::from_sprite(&nan).is_none());
        let tiny = Sprite { radius: 0.0, ..ok };
        assert!(SpriteInstance::from_sprite(&tiny).is_none());
        assert_eq!(SpriteKind::Ship as u32, 0);
        assert_eq!(SpriteKind::Missile as u32, 1);
        assert_eq!(SpriteKind::Survivor as u32, 2);
    }
}
