//! A picture kept from frame to frame: drawn again only when what it shows changed (its key),
//! and otherwise copied into the output, which on a software adapter costs a fraction of
//! shading it. The draft look keeps its walls this way and the egui pass the editor's panel.

use std::hash::{Hash, Hasher};

use super::graph::PassContext;

pub struct Retained {
    label: &'static str,
    picture: Option<wgpu::Texture>,
    key: Option<u64>,
}

impl Retained {
    pub fn new(label: &'static str) -> Retained {
        Retained { label, picture: None, key: None }
    }

    /// Whether `ctx`'s output can take a copy (its texture has `COPY_DST`).
    pub fn can_copy(ctx: &PassContext<'_, '_>) -> bool {
        ctx.output.texture().usage().contains(wgpu::TextureUsages::COPY_DST)
    }

    /// A key for egui primitives: their clip rects, textures and meshes (a paint callback
    /// never matches, so it is drawn every frame).
    pub fn key(primitives: &[egui::ClippedPrimitive], frame: u64) -> u64 {
        let mut h = xxhash_rust::xxh3::Xxh3::new();
        for p in primitives {
            for v in [p.clip_rect.min.x, p.clip_rect.min.y, p.clip_rect.max.x, p.clip_rect.max.y] {
                h.write_u32(v.to_bits());
            }
            match &p.primitive {
                egui::epaint::Primitive::Mesh(mesh) => {
                    mesh.texture_id.hash(&mut h);
                    h.write(bytemuck::cast_slice(&mesh.vertices));
                    h.write(bytemuck::cast_slice(&mesh.indices));
                }
                egui::epaint::Primitive::Callback(_) => h.write_u64(frame),
            }
        }
        h.finish()
    }

    /// The picture to draw into when it no longer shows `key` (or the output's size or format
    /// changed, or `force`); `None` when last frame's picture still holds.
    pub fn stale(&mut self, ctx: &PassContext<'_, '_>, key: u64, force: bool) -> Option<wgpu::TextureView> {
        let out = ctx.output.texture();
        let fits =
            self.picture.as_ref().is_some_and(|p| p.size() == out.size() && p.format() == out.format());
        if fits && !force && self.key == Some(key) {
            return None;
        }
        if !fits {
            self.picture = Some(ctx.gpu.device.create_texture(&wgpu::TextureDescriptor {
                label: Some(self.label),
                size: out.size(),
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: out.format(),
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
                view_formats: &[],
            }));
        }
        self.key = Some(key);
        self.picture.as_ref().map(|p| p.create_view(&Default::default()))
    }

    /// Copies the pixels `[x0, y0, x1, y1)` of the picture into the output.
    pub fn copy(&self, ctx: &mut PassContext<'_, '_>, rect: [u32; 4]) {
        let Some(picture) = &self.picture else { return };
        let [x0, y0, x1, y1] = rect;
        if x1 <= x0 || y1 <= y0 {
            return;
        }
        let at = |texture| wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: 0,
            origin: wgpu::Origin3d { x: x0, y: y0, z: 0 },
            aspect: wgpu::TextureAspect::All,
        };
        let size = wgpu::Extent3d { width: x1 - x0, height: y1 - y0, depth_or_array_layers: 1 };
        ctx.encoder.copy_texture_to_texture(at(picture), at(ctx.output.texture()), size);
    }
}
