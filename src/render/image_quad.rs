//! The image renderer: a full-screen image behind everything else (a captured camera image under
//! the stereo overlays); see `shaders/image.wgsl`.

use super::common::{depth, render_pipeline, shader, PipelineSpec};

pub struct ImageRenderer {
    pipeline: wgpu::RenderPipeline,
}

impl ImageRenderer {
    /// For a pass with a depth attachment (the renderer's frames).
    pub fn new(
        device: &wgpu::Device,
        texture: &wgpu::BindGroupLayout,
        samples: u32,
        format: wgpu::TextureFormat,
    ) -> Self {
        Self::build(device, texture, samples, format, true)
    }

    /// For a pass without depth (a picture inside egui's frame).
    pub fn without_depth(device: &wgpu::Device, texture: &wgpu::BindGroupLayout, format: wgpu::TextureFormat) -> Self {
        Self::build(device, texture, 1, format, false)
    }

    fn build(
        device: &wgpu::Device,
        texture: &wgpu::BindGroupLayout,
        samples: u32,
        format: wgpu::TextureFormat,
        with_depth: bool,
    ) -> Self {
        let module = shader(device, "image.wgsl");
        let pipeline = render_pipeline(
            device,
            PipelineSpec {
                label: "image",
                shader: &module,
                layouts: &[Some(texture)],
                buffers: &[],
                topology: wgpu::PrimitiveTopology::TriangleList,
                depth: if with_depth { depth(false, false) } else { None },
                blend: false,
                samples,
                entries: ("vs_main", "fs_main"),
                format,
                encode: false,
            },
        );
        Self { pipeline }
    }

    pub fn paint(&self, pass: &mut wgpu::RenderPass<'_>, image: &wgpu::BindGroup) {
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, image, &[]);
        pass.draw(0..3, 0..1);
    }
}
