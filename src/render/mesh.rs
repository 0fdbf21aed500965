//! The mesh renderer: lit triangle meshes, one instanced draw per mesh (a robot link, the table,
//! the object, or thousands of particle ghosts), opaque or translucent; see `shaders/mesh.wgsl`.
//!
//! A mesh is uploaded indexed ([`GpuMesh`]): its triangle list's vertices that are equal
//! (position and normal; +0 and −0 alike) become one, so the vertex shader runs once per distinct
//! vertex — a smooth sphere's vertex is shared by up to six triangles. The triangles, and so the
//! pixels, are the list's.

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

/// A mesh's distinct vertices and the triangle list's indices into them, on the GPU.
#[derive(Clone)]
pub struct GpuMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
}

impl GpuMesh {
    /// Uploads the triangle list `vertices` (three per triangle) indexed.
    pub fn new(device: &wgpu::Device, vertices: &[MeshVertex]) -> Self {
        let (distinct, indices) = index_triangles(vertices);
        Self {
            vertices: buffer(device, "mesh vertices", &distinct, wgpu::BufferUsages::VERTEX),
            indices: buffer(device, "mesh indices", &indices, wgpu::BufferUsages::INDEX),
            index_count: indices.len() as u32,
        }
    }
}

/// The distinct vertices of a triangle list (first occurrence order) and, for each list entry,
/// its index among them.
pub fn index_triangles(vertices: &[MeshVertex]) -> (Vec<MeshVertex>, Vec<u32>) {
    let mut seen = std::collections::HashMap::with_capacity(vertices.len());
    let mut distinct = Vec::new();
    let indices = vertices
        .iter()
        .map(|v| {
            // Adding 0.0 turns −0 into +0; equal values then have equal bits.
            let key: [u32; 6] = bytemuck::cast([v.position.map(|x| x + 0.0), v.normal.map(|x| x + 0.0)]);
            *seen.entry(key).or_insert_with(|| {
                distinct.push(*v);
                distinct.len() as u32 - 1
            })
        })
        .collect();
    (distinct, indices)
}

/// GPU buffers of one batch, ready to paint.
pub struct MeshDrawData {
    mesh: GpuMesh,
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

    /// A draw of `instances` of `mesh` (buffers the renderer keeps per mesh).
    pub fn prepare(
        device: &wgpu::Device,
        mesh: &GpuMesh,
        instances: &[MeshInstance],
        translucent: bool,
    ) -> Option<MeshDrawData> {
        if mesh.index_count == 0 || instances.is_empty() {
            return None;
        }
        Some(MeshDrawData {
            mesh: mesh.clone(),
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
        pass.set_vertex_buffer(0, data.mesh.vertices.slice(..));
        pass.set_vertex_buffer(1, data.instances.slice(..));
        pass.set_index_buffer(data.mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..data.mesh.index_count, 0, 0..data.instance_count);
    }
}
