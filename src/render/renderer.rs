//! The renderer's public face: one render graph plus its device, drawing a [`FrameScene`] into
//! a window surface view or into an offscreen `Rgba8Unorm` texture read back as RGBA8 bytes,
//! and PNG writing/reading for screenshots and golden images.
//!
//! Source: the GDC 2010 PixelJunk Shooter talk's fluid renderer (Episode 2), run headless for
//! tests like wgpu's own image tests: `copy_texture_to_buffer` with rows padded to
//! `COPY_BYTES_PER_ROW_ALIGNMENT` (256), `map_async`, `device.poll`.

use std::path::Path;

use super::gpu::{Gpu, RenderError};
use super::graph::{FrameTimings, GraphStats, RenderGraph};
use super::scene::FrameScene;
use super::settings::RenderSettings;

/// The headless target format (stable across hosts, unlike llvmpipe's sRGB encode).
pub const HEADLESS_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

pub struct Renderer {
    gpu: Gpu,
    graph: RenderGraph,
    size: [u32; 2],
    /// The offscreen target of a headless renderer.
    headless: Option<wgpu::Texture>,
}

impl Renderer {
    /// A renderer without a window, drawing `size` images (any adapter; lavapipe is fine).
    pub fn new_headless(size: [u32; 2]) -> Result<Renderer, RenderError> {
        let gpu = Gpu::headless()?;
        gpu.check_size(size)?;
        let mut r = Renderer::with_gpu(gpu, HEADLESS_FORMAT, size);
        r.headless = Some(r.make_target());
        Ok(r)
    }

    /// A renderer for the app's window: the app owns the surface and passes each frame's view.
    pub fn new_for_surface(
        gpu: Gpu,
        format: wgpu::TextureFormat,
        size: [u32; 2],
    ) -> Result<Renderer, RenderError> {
        gpu.check_size(size)?;
        Ok(Renderer::with_gpu(gpu, format, size))
    }

    fn with_gpu(gpu: Gpu, format: wgpu::TextureFormat, size: [u32; 2]) -> Renderer {
        let graph = RenderGraph::new(&gpu.device, format, size, RenderSettings::default());
        Renderer { gpu, graph, size, headless: None }
    }

    fn make_target(&self) -> wgpu::Texture {
        self.gpu.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("headless target"),
            size: wgpu::Extent3d { width: self.size[0], height: self.size[1], depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: HEADLESS_FORMAT,
            // COPY_DST: retained pictures are copied into it, as into the window's surface.
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::COPY_SRC
                | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        })
    }

    pub fn gpu(&self) -> &Gpu {
        &self.gpu
    }

    pub fn size(&self) -> [u32; 2] {
        self.size
    }

    /// Changes the output size (window resize); textures are reallocated on the next frame.
    pub fn resize(&mut self, size: [u32; 2]) -> Result<(), RenderError> {
        self.gpu.check_size(size)?;
        if size != self.size {
            self.size = size;
            if self.headless.is_some() {
                self.headless = Some(self.make_target());
            }
        }
        Ok(())
    }

    pub fn settings(&self) -> &RenderSettings {
        &self.graph.settings
    }

    pub fn settings_mut(&mut self) -> &mut RenderSettings {
        &mut self.graph.settings
    }

    /// Every pass of the graph, in order.
    pub fn pass_names(&self) -> Vec<&'static str> {
        self.graph.pass_names()
    }

    /// The passes that run for `scene` (the level's materials decide: no gas, no gas blur).
    pub fn active_passes(&self, scene: &FrameScene<'_>) -> Vec<&'static str> {
        self.graph.active_passes(scene)
    }

    pub fn stats(&self) -> GraphStats {
        self.graph.stats
    }

    /// The next frame starts without last frame's picture (no image lag / refraction feedback).
    pub fn reset_history(&mut self) {
        self.graph.reset_history();
    }

    /// Draws `scene` into `target` (a view of a texture of this renderer's format and size).
    pub fn render(&mut self, scene: &FrameScene<'_>, target: &wgpu::TextureView) {
        self.graph.render(&self.gpu, scene, target, self.size, false);
    }

    /// Like [`Renderer::render`] but measures each pass (stalls; benchmarks only).
    pub fn render_timed(
        &mut self,
        scene: &FrameScene<'_>,
        target: &wgpu::TextureView,
    ) -> Option<FrameTimings> {
        self.graph.render(&self.gpu, scene, target, self.size, true)
    }

    /// The headless target's view (for `render`/`render_timed` without reading back).
    pub fn headless_view(&self) -> Result<wgpu::TextureView, RenderError> {
        self.headless.as_ref().map(|t| t.create_view(&Default::default())).ok_or(RenderError::NotHeadless)
    }

    /// Draws `scene` offscreen and returns it as tightly packed RGBA8 rows, top row first.
    pub fn render_to_rgba(&mut self, scene: &FrameScene<'_>) -> Result<Vec<u8>, RenderError> {
        let view = self.headless_view()?;
        self.render(scene, &view);
        let texture = self.headless.as_ref().ok_or(RenderError::NotHeadless)?;
        self.read_texture(texture)
    }

    /// Reads a 4-byte-per-texel texture with `COPY_SRC` back as tightly packed rows, top row
    /// first, in the texture's own channel order (BGRA for `Bgra8*` formats).
    pub fn read_texture(&self, texture: &wgpu::Texture) -> Result<Vec<u8>, RenderError> {
        let (w, h) = (texture.width(), texture.height());
        let row = w * 4;
        let padded = row.next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
        let buffer = self.gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: u64::from(padded) * u64::from(h),
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut encoder = self.gpu.device.create_command_encoder(&Default::default());
        encoder.copy_texture_to_buffer(
            texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded),
                    rows_per_image: Some(h),
                },
            },
            texture.size(),
        );
        self.gpu.queue.submit([encoder.finish()]);
        let (tx, rx) = std::sync::mpsc::channel();
        buffer.map_async(wgpu::MapMode::Read, .., move |r| {
            let _ = tx.send(r);
        });
        self.gpu
            .device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        rx.recv()
            .map_err(|e| RenderError::Readback(e.to_string()))?
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        let mut out = Vec::with_capacity((row * h) as usize);
        {
            let data = buffer.get_mapped_range(..).map_err(|e| RenderError::Readback(e.to_string()))?;
            for y in 0..h as usize {
                let start = y * padded as usize;
                out.extend_from_slice(&data[start..start + row as usize]);
            }
        }
        buffer.unmap();
        Ok(out)
    }
}

/// Writes tightly packed RGBA8 rows as a PNG.
pub fn write_png(path: &Path, width: u32, height: u32, rgba: &[u8]) -> Result<(), RenderError> {
    let png_err = |reason: String| RenderError::Png { path: path.display().to_string(), reason };
    if rgba.len() as u64 != u64::from(width) * u64::from(height) * 4 || width == 0 || height == 0 {
        return Err(RenderError::BadImage { width, height, len: rgba.len() });
    }
    let file = std::fs::File::create(path).map_err(|e| png_err(e.to_string()))?;
    let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), width, height);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().map_err(|e| png_err(e.to_string()))?;
    writer.write_image_data(rgba).map_err(|e| png_err(e.to_string()))?;
    writer.finish().map_err(|e| png_err(e.to_string()))
}

/// Reads an 8-bit RGBA (or RGB, expanded) PNG: (width, height, rgba).
pub fn read_png(path: &Path) -> Result<(u32, u32, Vec<u8>), RenderError> {
    let png_err = |reason: String| RenderError::Png { path: path.display().to_string(), reason };
    let file = std::fs::File::open(path).map_err(|e| png_err(e.to_string()))?;
    let mut decoder = png::Decoder::new(std::io::BufReader::new(file));
    decoder.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut reader = decoder.read_info().map_err(|e| png_err(e.to_string()))?;
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).map_err(|e| png_err(e.to_string()))?;
    buf.truncate(info.buffer_size());
    let rgba = match info.color_type {
        png::ColorType::Rgba => buf,
        png::ColorType::Rgb => buf.chunks_exact(3).flat_map(|c| [c[0], c[1], c[2], 255]).collect(),
        png::ColorType::Grayscale => buf.iter().flat_map(|&g| [g, g, g, 255]).collect(),
        png::ColorType::GrayscaleAlpha => {
            buf.chunks_exact(2).flat_map(|c| [c[0], c[0], c[0], c[1]]).collect()
        }
        other => return Err(png_err(format!("unsupported PNG colour type {other:?}"))),
    };
    Ok((info.width, info.height, rgba))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn png_round_trips_and_rejects_wrong_lengths() {
        let dir = std::env::temp_dir().join(format!("magmaflow-png-{}", std::process::id()));
        std::fs::create_dir_all(&dir).ok();
        let path = dir.join("t.png");
        let rgba: Vec<u8> = (0..2 * 3 * 4).map(|i| (i * 10) as u8).collect();
        write_png(&path, 2, 3, &rgba).expect("write");
        let (w, h, back) = read_png(&path).expect("read");
        assert_eq!((w, h), (2, 3));
        assert_eq!(back, rgba);
        assert!(matches!(write_png(&path, 2, 2, &rgba), Err(RenderError::BadImage { len: 24, .. })));
        std::fs::remove_dir_all(&dir).ok();
    }
}
