//! Pass "walls": uploads the level's wall bitmap (only when it changed) and draws the cave:
//! background plus walls with a procedural rock texture from world position. Dynamic solids
//! (solid-phase particles) are drawn later by the composite pass in the same rock style.
//!
//! Source: GDC 2010 PixelJunk Shooter talk -- the fluid of Episode 2 flows over the level whose
//! wall picture Episode 3 turns into a distance field; here the wall bitmap is sampled bilinearly
//! so its 0.5 level is the exact pixel boundary (1 px walls stay 1 px wide).

use crate::render::fullscreen::{FullscreenPipeline, Load, params_buffer, target};
use crate::render::graph::{Pass, PassContext, Shared};
use crate::render::passes::names;
use crate::render::resources::COLOR_FORMAT;
use crate::render::scene::WallImage;
use crate::render::settings::Needs;

const WGSL: &str = include_str!("../shaders/walls.wgsl");

pub struct Walls {
    pipeline: FullscreenPipeline,
    params: wgpu::Buffer,
    mask: WallMask,
}

/// The level's wall bitmap on the GPU (`Rg8Unorm`: red wall, green its kind), re-sent only when
/// it changed; the walls pass and the editor's draft pass each keep one.
#[derive(Default)]
pub struct WallMask {
    mask: Option<(wgpu::Texture, wgpu::TextureView)>,
    /// Uploads so far: a picture drawn from the mask is stale when this moved on.
    pub uploads: u64,
}

impl Walls {
    pub fn new(device: &wgpu::Device, shared: &Shared) -> Walls {
        Walls {
            pipeline: FullscreenPipeline::new(
                device,
                shared,
                "walls",
                WGSL,
                "fs_main",
                1,
                &[target(COLOR_FORMAT, None)],
            ),
            params: params_buffer(device, "walls params", &[0; 16]),
            mask: WallMask::default(),
        }
    }
}

impl WallMask {
    /// The uploaded mask, once there is one.
    pub fn view(&self) -> Option<wgpu::TextureView> {
        self.mask.as_ref().map(|(_, view)| view.clone())
    }

    /// Uploads the scene's walls if they changed, counting the upload in the graph's stats.
    pub fn refresh(&mut self, ctx: &mut PassContext<'_, '_>) {
        if self.upload(&ctx.gpu.device, &ctx.gpu.queue, &ctx.scene.walls) {
            ctx.stats.wall_uploads += 1;
            self.uploads += 1;
        }
    }

    /// (Re)uploads the mask when the walls changed, the size changed, or on the first frame;
    /// returns whether it uploaded.
    fn upload(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, walls: &WallImage<'_>) -> bool {
        let w = walls.width.max(1);
        let h = walls.height.max(1);
        let same_size = self.mask.as_ref().is_some_and(|(t, _)| t.width() == w && t.height() == h);
        if same_size && !walls.walls_changed {
            return false;
        }
        if !same_size {
            let texture = device.create_texture(&wgpu::TextureDescriptor {
                label: Some("walls.mask"),
                size: wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: wgpu::TextureFormat::Rg8Unorm,
                usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
                view_formats: &[],
            });
            let view = texture.create_view(&Default::default());
            self.mask = Some((texture, view));
        }
        // Red: any non-zero byte is wall. Green: what kind (soft rock half, a gate full). A
        // short bitmap is padded with free space, never read past.
        let count = (w as usize) * (h as usize);
        let mut texels = vec![0u8; 2 * count];
        for (t, &b) in texels.chunks_exact_mut(2).zip(walls.bytes.iter()) {
            t[0] = if b != 0 { 255 } else { 0 };
            t[1] = match b {
                2 => 128,
                3 => 255,
                _ => 0,
            };
        }
        if let Some((texture, _)) = &self.mask {
            queue.write_texture(
                texture.as_image_copy(),
                &texels,
                wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(2 * w),
                    rows_per_image: Some(h),
                },
                texture.size(),
            );
        }
        true
    }
}

impl Pass for Walls {
    fn name(&self) -> &'static str {
        "walls"
    }

    fn reads(&self) -> &'static [&'static str] {
        &[names::WALL_MASK]
    }

    fn writes(&self) -> &'static [&'static str] {
        &[names::COLOR]
    }

    fn active(&self, needs: &Needs) -> bool {
        !needs.draft
    }

    fn encode(&mut self, ctx: &mut PassContext<'_, '_>) {
        self.mask.refresh(ctx);
        let Some(mask) = self.mask.view() else {
            return;
        };
        let out = ctx.res.flip(names::COLOR);
        self.pipeline.draw(ctx, &self.params, &[&mask], &[&out], Load::Clear);
    }
}
