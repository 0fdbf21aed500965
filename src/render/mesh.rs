//! The mesh renderer: lit triangle meshes, one instanced draw per mesh (a robot link, the table,
//! the object, or thousands of particle ghosts), opaque or translucent; see `shaders/mesh.wgsl`.
//!
//! A mesh is uploaded indexed ([`GpuMesh`]): its triangle list's vertices that are equal
//! (position and normal; +0 and −0 alike) become one, so the vertex shader runs once per distinct
//! vertex — a smooth sphere's vertex is shared by up to six triangles. The triangles, and so the
//! pixels, are the list's. A mesh whose every vertex normal is its triangle's (a box, the table)
//! is *faceted*: its untextured batches are shaded per vertex (`vs_flat`), which is exact for
//! it — the Lambert shade is constant over a flat triangle — and spares the fragments the
//! lighting and the sRGB encoding.

use super::common::{buffer, depth, encodes, instance_attributes, render_pipeline, shader, PipelineSpec};
use super::gpu::{MeshInstance, MeshVertex};

pub struct MeshRenderer {
    /// Indexed by [translucent][`Shading`].
    lit: [[wgpu::RenderPipeline; 3]; 2],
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
    /// See [`is_faceted`].
    faceted: bool,
}

impl GpuMesh {
    /// Uploads the triangle list `vertices` (three per triangle) indexed.
    pub fn new(device: &wgpu::Device, vertices: &[MeshVertex]) -> Self {
        let (distinct, indices) = index_triangles(vertices);
        Self {
            vertices: buffer(device, "mesh vertices", &distinct, wgpu::BufferUsages::VERTEX),
            indices: buffer(device, "mesh indices", &indices, wgpu::BufferUsages::INDEX),
            index_count: indices.len() as u32,
            faceted: is_faceted(vertices),
        }
    }
}

/// Whether every vertex normal of the triangle list is its triangle's own (within 0.1°), so that
/// per-vertex shading equals per-pixel shading. Triangles without area are passed over (they
/// cover no pixel).
pub fn is_faceted(vertices: &[MeshVertex]) -> bool {
    let v = |a: [f32; 3]| nalgebra::Vector3::new(a[0] as f64, a[1] as f64, a[2] as f64);
    vertices.chunks_exact(3).all(|t| {
        let face = (v(t[1].position) - v(t[0].position)).cross(&(v(t[2].position) - v(t[0].position)));
        let Some(face) = face.try_normalize(1e-12) else { return true };
        t.iter().all(|c| v(c.normal).try_normalize(1e-12).is_some_and(|n| n.dot(&face).abs() >= 1.0 - 1.5e-6))
    })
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

/// How a batch's fragments are shaded: per pixel ([`Shading::Plain`], `fs_plain`; with the
/// object texture, [`Shading::Textured`], `fs_main`) or per vertex for a faceted untextured mesh
/// ([`Shading::Flat`]).
#[derive(Clone, Copy)]
enum Shading {
    Plain = 0,
    Textured = 1,
    Flat = 2,
}

/// GPU buffers of one batch, ready to paint.
pub struct MeshDrawData {
    mesh: GpuMesh,
    instances: wgpu::Buffer,
    instance_count: u32,
    pub translucent: bool,
    shading: Shading,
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
        let make = |label, translucent: bool, entries, format, samples, encode| {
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
                    entries,
                    format,
                    encode,
                },
            )
        };
        let lit = |label, translucent, entries| make(label, translucent, entries, format, samples, encodes(format));
        let (plain, textured, flat) = (("vs_main", "fs_plain"), ("vs_main", "fs_main"), ("vs_flat", "fs_flat"));
        Self {
            lit: [
                [lit("mesh", false, plain), lit("mesh textured", false, textured), lit("mesh flat", false, flat)],
                [
                    lit("mesh translucent", true, plain),
                    lit("mesh translucent textured", true, textured),
                    lit("mesh translucent flat", true, flat),
                ],
            ],
            depth: make("mesh depth", false, ("vs_main", "fs_depth"), DEPTH_PACKED_FORMAT, 1, false),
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
            shading: if instances.iter().any(|i| i.tex_min[3] > 0.5) {
                Shading::Textured
            } else if mesh.faceted {
                Shading::Flat
            } else {
                Shading::Plain
            },
        })
    }

    pub fn paint(&self, pass: &mut wgpu::RenderPass<'_>, data: &MeshDrawData) {
        pass.set_pipeline(&self.lit[usize::from(data.translucent)][data.shading as usize]);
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
