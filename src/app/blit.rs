//! Pictures the workbench draws itself (the 3-D view, the stereo images) shown inside the egui
//! frame through egui-wgpu's paint callback.
//!
//! How it works: a picture is a texture of sRGB-encoded bytes in a linear format, so that
//! sampling returns the bytes as they are — the gamma-space values egui's target expects; the
//! 3-D view is drawn straight into its picture by the interactive renderer, which writes such
//! bytes (`Renderer::interactive`). At paint time the callback draws one triangle covering the
//! viewport egui set to the widget's rectangle (clipped to the panel), sampling the texture
//! bilinearly: the project's image shader (`shaders/image.wgsl`), one texture fetch per pixel,
//! with no texture registered with egui.

use crate::render::common::{texture_layout, view_bind_group};
use crate::render::image_quad::ImageRenderer;
use eframe::egui;
use eframe::egui_wgpu;

/// The blit pipeline for egui's target format, kept in egui-wgpu's callback resources.
pub struct BlitPipeline {
    image: ImageRenderer,
    layout: wgpu::BindGroupLayout,
}

impl BlitPipeline {
    pub fn new(device: &wgpu::Device, target_format: wgpu::TextureFormat) -> Self {
        let layout = texture_layout(device);
        Self { image: ImageRenderer::without_depth(device, &layout, target_format), layout }
    }

    /// Installs the pipeline in `renderer`'s callback resources (once per renderer).
    pub fn install(renderer: &mut egui_wgpu::Renderer, device: &wgpu::Device, target_format: wgpu::TextureFormat) {
        if renderer.callback_resources.get::<BlitPipeline>().is_none() {
            renderer.callback_resources.insert(BlitPipeline::new(device, target_format));
        }
    }
}

/// The format of a picture: egui's gamma-space bytes, sampled undecoded (the interactive
/// renderer's target format).
pub const PICTURE_FORMAT: wgpu::TextureFormat = crate::render::renderer::INTERACTIVE_FORMAT;

/// A texture the workbench shows, with the bind group that samples it.
#[derive(Clone)]
pub struct Picture {
    pub texture: wgpu::Texture,
    group: wgpu::BindGroup,
    pub size: [u32; 2],
}

impl Picture {
    /// An empty picture of `size` (written by copies: `COPY_DST`).
    pub fn new(device: &wgpu::Device, renderer: &egui_wgpu::Renderer, size: [u32; 2], label: &str) -> Option<Self> {
        Self::make(device, renderer, size, label, wgpu::TextureUsages::COPY_DST)
    }

    /// An empty picture of `size` that a renderer draws into (`RENDER_ATTACHMENT`).
    pub fn target(device: &wgpu::Device, renderer: &egui_wgpu::Renderer, size: [u32; 2], label: &str) -> Option<Self> {
        Self::make(device, renderer, size, label, wgpu::TextureUsages::RENDER_ATTACHMENT)
    }

    fn make(
        device: &wgpu::Device,
        renderer: &egui_wgpu::Renderer,
        size: [u32; 2],
        label: &str,
        usage: wgpu::TextureUsages,
    ) -> Option<Self> {
        let pipeline = renderer.callback_resources.get::<BlitPipeline>()?;
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d { width: size[0], height: size[1], depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: PICTURE_FORMAT,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | usage,
            view_formats: &[],
        });
        let group = view_bind_group(device, &pipeline.layout, &texture.create_view(&Default::default()), false);
        Some(Self { texture, group, size })
    }

    /// A picture of `image` (sRGB bytes).
    pub fn from_image(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        renderer: &egui_wgpu::Renderer,
        image: &image::RgbaImage,
        label: &str,
    ) -> Option<Self> {
        let p = Self::new(device, renderer, [image.width().max(1), image.height().max(1)], label)?;
        if image.width() > 0 && image.height() > 0 {
            queue.write_texture(
                p.texture.as_image_copy(),
                image.as_raw(),
                wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(4 * image.width()), rows_per_image: None },
                wgpu::Extent3d { width: image.width(), height: image.height(), depth_or_array_layers: 1 },
            );
        }
        Some(p)
    }

    /// Paints the picture stretched over `rect`.
    pub fn paint(&self, painter: &egui::Painter, rect: egui::Rect) {
        painter.add(egui_wgpu::Callback::new_paint_callback(rect, Blit(self.group.clone())));
    }
}

struct Blit(wgpu::BindGroup);

impl egui_wgpu::CallbackTrait for Blit {
    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        pass: &mut wgpu::RenderPass<'static>,
        resources: &egui_wgpu::CallbackResources,
    ) {
        if let Some(p) = resources.get::<BlitPipeline>() {
            p.image.paint(pass, &self.0);
        }
    }
}
