//! Pass "draft": the editor's quick look, in place of the fluid passes when the scene asks for
//! it ([`crate::render::FrameScene::draft`]). The walls are drawn flat from the wall bitmap and
//! each particle as a square of its material's colour, straight into the output: two passes
//! where the fluid look takes ten. The walls' picture is kept and copied while the walls and
//! the camera stay put (where the output takes copies).
//! Sprites, HUD and egui then draw over it as they do over `present`.

use crate::render::fullscreen::{FullscreenPipeline, Load, params_buffer, target};
use crate::render::graph::{Pass, PassContext, Shared};
use crate::render::instanced::{ALPHA_OVER, GrowBuffer, InstancedDesc, InstancedPipeline};
use crate::render::passes::names;
use crate::render::passes::walls::WallMask;
use crate::render::retained::Retained;
use crate::render::scene::FrameScene;
use crate::render::sectors::rgba8;
use crate::render::settings::Needs;

const WGSL: &str = include_str!("../shaders/draft.wgsl");

/// One corner of a particle's square, in world px.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, bytemuck::Pod, bytemuck::Zeroable)]
struct Corner {
    pos: [f32; 2],
    color: [u8; 4],
}

const ATTRIBUTES: [wgpu::VertexAttribute; 2] = wgpu::vertex_attr_array![0 => Float32x2, 1 => Unorm8x4];

pub struct Draft {
    walls: FullscreenPipeline,
    params: wgpu::Buffer,
    mask: WallMask,
    picture: Retained,
    particles: InstancedPipeline,
    corners: Vec<Corner>,
    buffer: GrowBuffer,
}

impl Draft {
    pub fn new(device: &wgpu::Device, shared: &Shared) -> Draft {
        let output = [target(shared.output_format, Some(ALPHA_OVER))];
        let particles = InstancedDesc {
            label: "draft particles",
            wgsl: WGSL,
            entries: ("vs_corner", "fs_particle"),
            stride: std::mem::size_of::<Corner>() as u64,
            attributes: &ATTRIBUTES,
            targets: &output,
        };
        Draft {
            walls: FullscreenPipeline::new(
                device,
                shared,
                "draft walls",
                WGSL,
                "fs_walls",
                1,
                &[target(shared.output_format, None)],
            ),
            params: params_buffer(device, "draft params", &[0; 16]),
            mask: WallMask::default(),
            picture: Retained::new("draft.walls"),
            particles: InstancedPipeline::triangles(device, shared, &particles),
            corners: Vec::new(),
            buffer: GrowBuffer::new("draft particles"),
        }
    }

    /// What the walls' picture shows: the walls as last uploaded, seen by this camera.
    fn walls_key(&self, ctx: &PassContext<'_, '_>) -> u64 {
        let c = &ctx.scene.camera;
        let bits = [c.min[0], c.min[1], c.max[0], c.max[1]].map(f32::to_bits);
        let mut h = xxhash_rust::xxh3::Xxh3::new();
        h.update(bytemuck::cast_slice(&bits));
        h.update(bytemuck::cast_slice(&ctx.scene.map_size));
        h.update(&self.mask.uploads.to_le_bytes());
        h.digest()
    }
}

/// Two triangles per particle: a square `half` world px each side of where it is this frame
/// (between the previous and the current tick), as wide as the particle spacing at the default
/// splat radius, so a pool reads as one body.
fn squares(out: &mut Vec<Corner>, scene: &FrameScene<'_>, half: f32) {
    let p = &scene.particles;
    let alpha = scene.alpha.clamp(0.0, 1.0);
    out.clear();
    for i in 0..p.len() {
        let color = rgba8(scene.palette, p.material[i]);
        let [x0, y0] = p.prev_pos[i];
        let [x1, y1] = p.pos[i];
        let (x, y) = (x0 + (x1 - x0) * alpha, y0 + (y1 - y0) * alpha);
        let at = |dx: f32, dy: f32| Corner { pos: [x + dx * half, y + dy * half], color };
        let (a, b, c, d) = (at(-1.0, -1.0), at(1.0, -1.0), at(-1.0, 1.0), at(1.0, 1.0));
        out.extend([a, b, c, b, d, c]);
    }
}

impl Pass for Draft {
    fn name(&self) -> &'static str {
        "draft"
    }

    fn reads(&self) -> &'static [&'static str] {
        &[names::WALL_MASK, names::PARTICLES]
    }

    fn writes(&self) -> &'static [&'static str] {
        &[names::OUTPUT]
    }

    fn active(&self, needs: &Needs) -> bool {
        needs.draft
    }

    fn encode(&mut self, ctx: &mut PassContext<'_, '_>) {
        self.mask.refresh(ctx);
        let Some(mask) = self.mask.view() else {
            return;
        };
        let output = ctx.output.clone();
        if Retained::can_copy(ctx) {
            if let Some(picture) = self.picture.stale(ctx, self.walls_key(ctx), false) {
                self.walls.draw(ctx, &self.params, &[&mask], &[&picture], Load::Clear);
                ctx.stats.draft_wall_draws += 1;
            }
            let [w, h] = ctx.output_size;
            self.picture.copy(ctx, [0, 0, w, h]);
        } else {
            self.walls.draw(ctx, &self.params, &[&mask], &[&output], Load::Clear);
            ctx.stats.draft_wall_draws += 1;
        }
        squares(&mut self.corners, ctx.scene, ctx.settings.splat_radius * 0.5);
        self.buffer.upload(&ctx.gpu.device, &ctx.gpu.queue, bytemuck::cast_slice(&self.corners));
        let count = self.corners.len() as u32;
        self.particles.draw(ctx, &self.buffer, 0..count, &[&output], Load::Keep);
    }
}
