//! Shared helper for the instanced-quad passes (particle splat, foam, sprites, HUD): a growable
//! instance buffer and a pipeline that expands each instance into a 4-vertex triangle strip.
//!
//! Source: GDC 2010 PixelJunk Shooter talk, Episode 2 -- "render particles in a vertex array";
//! the same mechanism draws foam blobs, entity sprites and HUD rectangles, so it lives here once.
//! Shaders provide a vertex entry `(@builtin(vertex_index) corner, instance attributes...)` and
//! a fragment entry; group 0 is the frame uniforms ([`super::graph::Shared`]).

use super::fullscreen::{Load, begin};
use super::graph::{PassContext, Shared, shader_module};

/// A vertex buffer that grows (never shrinks) to hold the largest upload so far.
pub struct GrowBuffer {
    label: &'static str,
    buffer: Option<wgpu::Buffer>,
    len: u64,
}

impl GrowBuffer {
    pub fn new(label: &'static str) -> GrowBuffer {
        GrowBuffer { label, buffer: None, len: 0 }
    }

    /// Copies `bytes` to the GPU, reallocating (to the next power of two) when too small.
    pub fn upload(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, bytes: &[u8]) {
        let need = (bytes.len() as u64).max(16).next_multiple_of(4);
        let cap = self.buffer.as_ref().map_or(0, |b| b.size());
        if need > cap {
            self.buffer = Some(device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(self.label),
                size: need.next_power_of_two(),
                usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }));
        }
        if let Some(buffer) = &self.buffer
            && !bytes.is_empty()
        {
            queue.write_buffer(buffer, 0, bytes);
        }
        self.len = bytes.len() as u64;
    }

    pub fn buffer(&self) -> Option<&wgpu::Buffer> {
        self.buffer.as_ref()
    }

    /// Bytes of the last upload.
    pub fn len(&self) -> u64 {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}

/// Standard alpha blending ("over") for sRGB-encoded colours with straight alpha.
pub const ALPHA_OVER: wgpu::BlendState = wgpu::BlendState::ALPHA_BLENDING;

/// What an instanced pipeline draws.
pub struct InstancedDesc<'a> {
    pub label: &'static str,
    /// Pass WGSL (common.wgsl is prepended).
    pub wgsl: &'a str,
    /// (vertex, fragment) entry points, so one shader can serve several target layouts.
    pub entries: (&'a str, &'a str),
    /// Bytes per instance.
    pub stride: u64,
    pub attributes: &'a [wgpu::VertexAttribute],
    pub targets: &'a [Option<wgpu::ColorTargetState>],
}

/// What one element of the buffer is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Geometry {
    /// An instance, expanded into a 4-vertex triangle strip.
    Quads,
    /// A vertex of a triangle list (a software adapter draws many small triangles from one
    /// list about twice as fast as from instances).
    Triangles,
}

/// A compiled instanced-quad (or triangle-list) pipeline.
pub struct InstancedPipeline {
    label: &'static str,
    pipeline: wgpu::RenderPipeline,
    geometry: Geometry,
}

impl InstancedPipeline {
    /// Builds the pipeline described by `desc`.
    pub fn new(device: &wgpu::Device, shared: &Shared, desc: &InstancedDesc<'_>) -> InstancedPipeline {
        InstancedPipeline::build(device, shared, desc, Geometry::Quads)
    }

    /// Like [`InstancedPipeline::new`], but each element of the buffer is a vertex of a
    /// triangle list, and `draw`'s range counts vertices.
    pub fn triangles(device: &wgpu::Device, shared: &Shared, desc: &InstancedDesc<'_>) -> InstancedPipeline {
        InstancedPipeline::build(device, shared, desc, Geometry::Triangles)
    }

    fn build(
        device: &wgpu::Device,
        shared: &Shared,
        desc: &InstancedDesc<'_>,
        geometry: Geometry,
    ) -> InstancedPipeline {
        let label = desc.label;
        let (step_mode, topology) = match geometry {
            Geometry::Quads => (wgpu::VertexStepMode::Instance, wgpu::PrimitiveTopology::TriangleStrip),
            Geometry::Triangles => (wgpu::VertexStepMode::Vertex, wgpu::PrimitiveTopology::TriangleList),
        };
        let module = shader_module(device, label, desc.wgsl);
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some(label),
            bind_group_layouts: &[Some(&shared.frame_layout)],
            immediate_size: 0,
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(label),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some(desc.entries.0),
                compilation_options: Default::default(),
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: desc.stride,
                    step_mode,
                    attributes: desc.attributes,
                })],
            },
            primitive: wgpu::PrimitiveState { topology, ..Default::default() },
            depth_stencil: None,
            multisample: wgpu::MultisampleState::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some(desc.entries.1),
                compilation_options: Default::default(),
                targets: desc.targets,
            }),
            multiview_mask: None,
            cache: None,
        });
        InstancedPipeline { label, pipeline, geometry }
    }

    /// Draws instances (or vertices) `range` of `instances` onto `targets`.
    pub fn draw(
        &self,
        ctx: &mut PassContext<'_, '_>,
        instances: &GrowBuffer,
        range: std::ops::Range<u32>,
        targets: &[&wgpu::TextureView],
        load: Load,
    ) {
        let mut pass = begin(ctx.encoder, self.label, targets, load);
        let Some(buffer) = instances.buffer() else {
            return;
        };
        if range.is_empty() {
            return;
        }
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &ctx.shared.frame_group, &[]);
        pass.set_vertex_buffer(0, buffer.slice(..));
        match self.geometry {
            Geometry::Quads => pass.draw(0..4, range),
            Geometry::Triangles => pass.draw(range, 0..1),
        }
    }
}
