//! Named offscreen textures of the render graph, each a ping-pong pair.
//!
//! Source: GDC 2010 PixelJunk Shooter talk, Episode 2 -- "ping-pong between offscreen buffers
//! (tex feedback processing)" and the image-lag buffer that is "not fully cleared". Every logical
//! texture owns two physical textures: a pass reads the current one and writes the other
//! ([`Resources::flip`]), so a pass can read last frame's contents (feedback) or the previous
//! pass's output without aliasing a texture it samples.

use super::passes::names;

/// Which resolution a texture lives at.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    /// The render target's size.
    Full,
    /// Target size / `lowres_divisor` (the talk's low-res particle buffers).
    Low,
}

/// One declared texture.
#[derive(Clone, Copy, Debug)]
pub struct TexDecl {
    pub name: &'static str,
    pub scale: Scale,
    pub format: wgpu::TextureFormat,
}

/// The premultiplied colour + density format of the particle buffers. Float so additive splats
/// of many particles do not saturate, and blendable so they can be accumulated.
pub const PARTICLE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// The full-resolution colour chain (sRGB-encoded values in a linear format).
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// Every texture the graph's passes read or write.
pub const DECLS: &[TexDecl] = &[
    TexDecl { name: names::COLOR, scale: Scale::Full, format: COLOR_FORMAT },
    TexDecl { name: names::SOLID, scale: Scale::Low, format: PARTICLE_FORMAT },
    TexDecl { name: names::LIQUID, scale: Scale::Low, format: PARTICLE_FORMAT },
    TexDecl { name: names::GAS, scale: Scale::Low, format: PARTICLE_FORMAT },
    TexDecl { name: names::LIQUID_AUX, scale: Scale::Low, format: PARTICLE_FORMAT },
    TexDecl { name: names::LAG_HISTORY, scale: Scale::Low, format: PARTICLE_FORMAT },
    TexDecl { name: names::BLUR_TMP, scale: Scale::Low, format: PARTICLE_FORMAT },
    TexDecl { name: names::REFRACTION_FIELD, scale: Scale::Low, format: PARTICLE_FORMAT },
];

struct Slot {
    decl: TexDecl,
    views: [wgpu::TextureView; 2],
    current: usize,
}

/// The graph's textures at the current target size.
pub struct Resources {
    slots: Vec<Slot>,
    full: [u32; 2],
    low: [u32; 2],
}

impl Resources {
    /// Allocates every declared texture for a `full`-sized target; contents start cleared.
    pub fn new(device: &wgpu::Device, full: [u32; 2], divisor: u32) -> Resources {
        let low = low_size(full, divisor);
        let slots = DECLS
            .iter()
            .map(|decl| {
                let size = match decl.scale {
                    Scale::Full => full,
                    Scale::Low => low,
                };
                let make = |i: usize| {
                    device
                        .create_texture(&wgpu::TextureDescriptor {
                            label: Some(&format!("{}#{i}", decl.name)),
                            size: wgpu::Extent3d {
                                width: size[0],
                                height: size[1],
                                depth_or_array_layers: 1,
                            },
                            mip_level_count: 1,
                            sample_count: 1,
                            dimension: wgpu::TextureDimension::D2,
                            format: decl.format,
                            usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                                | wgpu::TextureUsages::TEXTURE_BINDING
                                | wgpu::TextureUsages::COPY_SRC,
                            view_formats: &[],
                        })
                        .create_view(&wgpu::TextureViewDescriptor::default())
                };
                Slot { decl: *decl, views: [make(0), make(1)], current: 0 }
            })
            .collect();
        Resources { slots, full, low }
    }

    pub fn full_size(&self) -> [u32; 2] {
        self.full
    }

    pub fn low_size(&self) -> [u32; 2] {
        self.low
    }

    fn slot(&self, name: &str) -> usize {
        // A missing name is a programmer error in a pass (the graph test walks every pass).
        self.slots
            .iter()
            .position(|s| s.decl.name == name)
            .unwrap_or_else(|| panic!("render texture {name:?} is not declared in resources::DECLS"))
    }

    /// The texture holding the latest contents of `name`.
    pub fn current(&self, name: &str) -> wgpu::TextureView {
        let s = &self.slots[self.slot(name)];
        s.views[s.current].clone()
    }

    /// Makes the other texture of the pair current and returns it for writing; the one that
    /// was current stays readable through views taken before the flip.
    pub fn flip(&mut self, name: &str) -> wgpu::TextureView {
        let i = self.slot(name);
        let s = &mut self.slots[i];
        s.current ^= 1;
        s.views[s.current].clone()
    }

    /// Whether a texture is declared (used by the graph's consistency check).
    pub fn is_declared(name: &str) -> bool {
        DECLS.iter().any(|d| d.name == name)
    }
}

/// Size of the low-res buffers for a target, never zero.
pub fn low_size(full: [u32; 2], divisor: u32) -> [u32; 2] {
    let d = divisor.max(1);
    [full[0].div_ceil(d).max(1), full[1].div_ceil(d).max(1)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn low_res_is_divided_and_never_zero() {
        assert_eq!(low_size([1280, 720], 2), [640, 360]);
        assert_eq!(low_size([1281, 721], 2), [641, 361]);
        assert_eq!(low_size([1, 1], 4), [1, 1]);
        assert_eq!(low_size([100, 50], 0), [100, 50]);
    }

    #[test]
    fn declared_names_are_unique() {
        for (i, a) in DECLS.iter().enumerate() {
            for b in &DECLS[i + 1..] {
                assert_ne!(a.name, b.name);
            }
        }
    }
}
