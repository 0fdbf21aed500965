//! The point renderer: the point cloud as screen-space sprites of a fixed pixel size, one
//! instanced draw; see `shaders/points.wgsl`.

use super::common::{buffer, depth, encodes, render_pipeline, shader, PipelineSpec};
use super::gpu::PointInstance;

pub struct PointRenderer {
    pipeline: wgpu::RenderPipeline,
}

pub struct PointDrawData {
    instances: wgpu::Buffer,
    count: u32,
}

impl PointRenderer {
    pub fn new(
        device: &wgpu::Device,
        globals: &wgpu::BindGroupLayout,
        samples: u32,
        format: wgpu::TextureFormat,
    ) -> Self {
        let module = shader(device, "points.wgsl");
        let attrs = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32, 2 => Float32x4];
        let buffers = [Some(wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<PointInstance>() as u64,
            step_mode: wgpu::VertexStepMode::Instance,
            attributes: &attrs,
        })];
        let pipeline = render_pipeline(
            device,
            PipelineSpec {
                label: "points",
                shader: &module,
                layouts: &[Some(globals)],
                buffers: &buffers,
                topology: wgpu::PrimitiveTopology::TriangleList,
                depth: depth(true, true),
                blend: true,
                samples,
                entries: ("vs_main", "fs_main"),
                format,
                encode: encodes(format),
            },
        );
        Self { pipeline }
    }

    pub fn prepare(device: &wgpu::Device, points: &[PointInstance]) -> Option<PointDrawData> {
        (!points.is_empty()).then(|| PointDrawData {
            instances: buffer(device, "points", points, wgpu::BufferUsages::VERTEX),
            count: points.len() as u32,
        })
    }

    pub fn paint(&self, pass: &mut wgpu::RenderPass<'_>, data: &PointDrawData) {
        pass.set_pipeline(&self.pipeline);
        pass.set_vertex_buffer(0, data.instances.slice(..));
        pass.draw(0..6, 0..data.count);
    }
}
