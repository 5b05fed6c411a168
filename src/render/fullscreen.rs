//! Shared helper for the graph's many fullscreen passes (blur, image lag, flow, composite,
//! refraction, present): one triangle over the target, a small uniform of pass parameters and N
//! sampled input textures, writing M colour targets.
//!
//! Source: GDC 2010 PixelJunk Shooter talk, Episode 2 -- blur, upscale, threshold and
//! refraction are all "offscreen buffer" image passes; this file is the one place that builds
//! their pipelines and bind groups, so the passes contain only their own logic and WGSL.
//! Bind groups: group 0 = frame uniforms + bilinear sampler ([`super::graph::Shared`]),
//! group 1 = `binding 0` params uniform, `binding 1..=N` the input textures in order.

use wgpu::util::DeviceExt;

use super::graph::{PassContext, Shared, shader_module};

/// A colour target with optional blending and full write mask.
pub fn target(
    format: wgpu::TextureFormat,
    blend: Option<wgpu::BlendState>,
) -> Option<wgpu::ColorTargetState> {
    Some(wgpu::ColorTargetState { format, blend, write_mask: wgpu::ColorWrites::ALL })
}

/// A uniform buffer holding a pass's parameters (at least 16 bytes, as WGSL structs round up).
pub fn params_buffer(device: &wgpu::Device, label: &str, bytes: &[u8]) -> wgpu::Buffer {
    let mut contents = bytes.to_vec();
    contents.resize(bytes.len().max(16).next_multiple_of(16), 0);
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(label),
        contents: &contents,
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
    })
}

/// What happens to a target's old contents.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Load {
    /// Cleared to transparent black first.
    Clear,
    /// Drawn over (in-place passes, blending onto the previous picture).
    Keep,
}

/// Opens a render pass on `targets` (shared with the instanced passes).
pub fn begin<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    label: &str,
    targets: &[&wgpu::TextureView],
    load: Load,
) -> wgpu::RenderPass<'e> {
    let attachments: Vec<Option<wgpu::RenderPassColorAttachment<'_>>> = targets
        .iter()
        .map(|view| {
            Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: match load {
                        Load::Clear => wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                        Load::Keep => wgpu::LoadOp::Load,
                    },
                    store: wgpu::StoreOp::Store,
                },
            })
        })
        .collect();
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: &attachments,
        depth_stencil_attachment: None,
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

/// A compiled fullscreen pass.
pub struct FullscreenPipeline {
    label: &'static str,
    pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    inputs: usize,
}

impl FullscreenPipeline {
    /// Builds the pipeline for fragment entry `entry` of `wgsl` (common.wgsl is prepended and
    /// provides `vs_fullscreen`), sampling `inputs` textures and writing `targets`.
    pub fn new(
        device: &wgpu::Device,
        shared: &Shared,
        label: &'static str,
        wgsl: &str,
        entry: &str,
        inputs: usize,
        targets: &[Option<wgpu::ColorTargetState>],
    ) -> FullscreenPipeline {
        let module = shader_module(device, label, wgsl);
        let mut entries = vec![wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        }];
        entries.extend((0..inputs).map(|i| wgpu::BindGroupLayoutEntry {
            binding: i as u32 + 1,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: true },
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled: false,
            },
            count: None,
        }));
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some(label),
            entries: &entries,
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some(label),
            bind_group_layouts: &[Some(&shared.frame_layout), Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(label),
            layout: Some(&pipeline_layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_fullscreen"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: None,
            multisample: wgpu::MultisampleState::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some(entry),
                compilation_options: Default::default(),
                targets,
            }),
            multiview_mask: None,
            cache: None,
        });
        FullscreenPipeline { label, pipeline, layout, inputs }
    }

    /// Draws the pass: `inputs` bound in order after `params`, writing `targets`.
    pub fn draw(
        &self,
        ctx: &mut PassContext<'_, '_>,
        params: &wgpu::Buffer,
        inputs: &[&wgpu::TextureView],
        targets: &[&wgpu::TextureView],
        load: Load,
    ) {
        debug_assert_eq!(inputs.len(), self.inputs, "{}: input count", self.label);
        let mut entries = vec![wgpu::BindGroupEntry { binding: 0, resource: params.as_entire_binding() }];
        entries.extend(inputs.iter().enumerate().map(|(i, view)| wgpu::BindGroupEntry {
            binding: i as u32 + 1,
            resource: wgpu::BindingResource::TextureView(view),
        }));
        let group = ctx.gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(self.label),
            layout: &self.layout,
            entries: &entries,
        });
        let mut pass = begin(ctx.encoder, self.label, targets, load);
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &ctx.shared.frame_group, &[]);
        pass.set_bind_group(1, &group, &[]);
        pass.draw(0..3, 0..1);
    }
}
