//! The line renderer: instanced line lists — coordinate frames for thousands of particles in one
//! draw, principal axes, trails, outlines — depth-tested, or drawn on top; see
//! `shaders/lines.wgsl`.

use super::common::{buffer, depth, encodes, instance_attributes, render_pipeline, shader, PipelineSpec};
use super::gpu::{LineInstance, LineVertex};

pub struct LineRenderer {
    tested: wgpu::RenderPipeline,
    on_top: wgpu::RenderPipeline,
}

pub struct LineDrawData {
    vertices: wgpu::Buffer,
    vertex_count: u32,
    instances: wgpu::Buffer,
    instance_count: u32,
    pub on_top: bool,
}

impl LineRenderer {
    pub fn new(
        device: &wgpu::Device,
        globals: &wgpu::BindGroupLayout,
        samples: u32,
        format: wgpu::TextureFormat,
    ) -> Self {
        let module = shader(device, "lines.wgsl");
        let vattrs = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x4];
        let iattrs = instance_attributes(2, 1);
        let buffers = [
            Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<LineVertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &vattrs,
            }),
            Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<LineInstance>() as u64,
                step_mode: wgpu::VertexStepMode::Instance,
                attributes: &iattrs,
            }),
        ];
        let make = |label, on_top: bool| {
            render_pipeline(
                device,
                PipelineSpec {
                    label,
                    shader: &module,
                    layouts: &[Some(globals)],
                    buffers: &buffers,
                    topology: wgpu::PrimitiveTopology::LineList,
                    depth: depth(!on_top, !on_top),
                    blend: true,
                    samples,
                    entries: ("vs_main", "fs_main"),
                    format,
                    encode: encodes(format),
                },
            )
        };
        Self { tested: make("lines", false), on_top: make("lines on top", true) }
    }

    /// A draw of `instances` of the line set whose `vertex_count` vertices are in `vertices` (a
    /// buffer the renderer keeps per line set).
    pub fn prepare(
        device: &wgpu::Device,
        vertices: &wgpu::Buffer,
        vertex_count: usize,
        instances: &[LineInstance],
        on_top: bool,
    ) -> Option<LineDrawData> {
        if vertex_count == 0 || instances.is_empty() {
            return None;
        }
        Some(LineDrawData {
            vertices: vertices.clone(),
            vertex_count: vertex_count as u32,
            instances: buffer(device, "line instances", instances, wgpu::BufferUsages::VERTEX),
            instance_count: instances.len() as u32,
            on_top,
        })
    }

    pub fn paint(&self, pass: &mut wgpu::RenderPass<'_>, data: &LineDrawData) {
        pass.set_pipeline(if data.on_top { &self.on_top } else { &self.tested });
        pass.set_vertex_buffer(0, data.vertices.slice(..));
        pass.set_vertex_buffer(1, data.instances.slice(..));
        pass.draw(0..data.vertex_count, 0..data.instance_count);
    }
}
