//! The mesh renderer: lit triangle meshes, one instanced draw per mesh (a robot link, the table,
//! the object, or thousands of particle ghosts), opaque or translucent; see `shaders/mesh.wgsl`.

use super::common::{buffer, depth, encodes, instance_attributes, render_pipeline, shader, PipelineSpec};
use super::gpu::{MeshInstance, MeshVertex};

pub struct MeshRenderer {
    /// Indexed by [translucent][textured].
    lit: [[wgpu::RenderPipeline; 2]; 2],
    /// Packed camera depth into [`DEPTH_PACKED_FORMAT`] (captures; single sample).
    depth: wgpu::RenderPipeline,
}

/// Format of the packed-depth target (plain bytes: no sRGB conversion).
pub const DEPTH_PACKED_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// GPU buffers of one batch, ready to paint.
pub struct MeshDrawData {
    vertices: wgpu::Buffer,
    vertex_count: u32,
    instances: wgpu::Buffer,
    instance_count: u32,
    pub translucent: bool,
    /// Some instance is textured (the other batches take the untextured shader).
    textured: bool,
}

impl MeshRenderer {
    pub fn new(
        device: &wgpu::Device,
        globals: &wgpu::BindGroupLayout,
        texture: &wgpu::BindGroupLayout,
        samples: u32,
        format: wgpu::TextureFormat,
    ) -> Self {
        let module = shader(device, "mesh.wgsl");
        let vattrs = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];
        let iattrs = instance_attributes(2, 3);
        let buffers = [
            Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<MeshVertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &vattrs,
            }),
            Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<MeshInstance>() as u64,
                step_mode: wgpu::VertexStepMode::Instance,
                attributes: &iattrs,
            }),
        ];
        let make = |label, translucent: bool, entry, format, samples, encode| {
            render_pipeline(
                device,
                PipelineSpec {
                    label,
                    shader: &module,
                    layouts: &[Some(globals), Some(texture)],
                    buffers: &buffers,
                    topology: wgpu::PrimitiveTopology::TriangleList,
                    depth: depth(!translucent, true),
                    blend: translucent,
                    samples,
                    entry,
                    format,
                    encode,
                },
            )
        };
        let lit = |label, translucent, entry| make(label, translucent, entry, format, samples, encodes(format));
        Self {
            lit: [
                [lit("mesh", false, "fs_plain"), lit("mesh textured", false, "fs_main")],
                [lit("mesh translucent", true, "fs_plain"), lit("mesh translucent textured", true, "fs_main")],
            ],
            depth: make("mesh depth", false, "fs_depth", DEPTH_PACKED_FORMAT, 1, false),
        }
    }

    /// A draw of `instances` of the mesh whose `vertex_count` vertices are in `vertices` (a
    /// buffer the renderer keeps per mesh).
    pub fn prepare(
        device: &wgpu::Device,
        vertices: &wgpu::Buffer,
        vertex_count: usize,
        instances: &[MeshInstance],
        translucent: bool,
    ) -> Option<MeshDrawData> {
        if vertex_count == 0 || instances.is_empty() {
            return None;
        }
        Some(MeshDrawData {
            vertices: vertices.clone(),
            vertex_count: vertex_count as u32,
            instances: buffer(device, "mesh instances", instances, wgpu::BufferUsages::VERTEX),
            instance_count: instances.len() as u32,
            translucent,
            textured: instances.iter().any(|i| i.tex_min[3] > 0.5),
        })
    }

    pub fn paint(&self, pass: &mut wgpu::RenderPass<'_>, data: &MeshDrawData) {
        pass.set_pipeline(&self.lit[usize::from(data.translucent)][usize::from(data.textured)]);
        Self::draw(pass, data);
    }

    /// Paints packed camera depth (opaque batches only).
    pub fn paint_depth(&self, pass: &mut wgpu::RenderPass<'_>, data: &MeshDrawData) {
        pass.set_pipeline(&self.depth);
        Self::draw(pass, data);
    }

    fn draw(pass: &mut wgpu::RenderPass<'_>, data: &MeshDrawData) {
        pass.set_vertex_buffer(0, data.vertices.slice(..));
        pass.set_vertex_buffer(1, data.instances.slice(..));
        pass.draw(0..data.vertex_count, 0..data.instance_count);
    }
}
