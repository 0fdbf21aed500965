//! One frame: a plain description ([`Frame`]) turned into draw calls into an offscreen target and
//! read back into an [`image::RgbaImage`] (and, for captures, a depth image).
//!
//! Draw order: background image, opaque meshes, depth-tested lines, points, translucent meshes
//! (depth-tested, not written: ghosts never hide each other), lines on top. Figures use 4×
//! multisampling where the adapter has it; captures use one sample and a second pass that writes
//! each pixel's camera depth Z as 24-bit fixed point (of the far plane) into an RGBA8 target —
//! GL backends cannot copy depth textures to buffers, colour targets they can.
//! Colour targets: the figures and captures draw into sRGB targets, which encode the shaders'
//! linear colours and blend translucent layers in linear light. A target in a linear format
//! (the workbench's pictures, [`Renderer::interactive`]) stores values as they are: the shaders
//! then encode to sRGB themselves (`ENCODE_SRGB` in `shaders/globals.wgsl`), so opaque pixels
//! come out within one code of the figures', while translucent layers blend on the encoded
//! values (somewhat darker ghosts over a light background). A software rasterizer (llvmpipe)
//! draws into such a target at 8 bits per channel, much faster than into an sRGB one.
//! Validation errors of a frame come back as [`RenderError`], not as a panic.
//! Vertex buffers are uploaded once per mesh or line set (`Arc`) and kept while it lives, so a
//! window that redraws the same robot, object and hand every frame uploads only the instances.

use super::camera::{to_gpu, view_proj};
use super::common::{buffer, encodes, globals_layout, image_bind_group, texture_layout};
use super::context::{RenderContext, RenderError};
use super::geometry::MeshData;
use super::gpu::{Globals, LineInstance, LineVertex, MeshInstance, PointInstance};
use super::image_quad::ImageRenderer;
use super::lines::LineRenderer;
use super::mesh::{GpuMesh, MeshRenderer};
use super::points::PointRenderer;
use crate::perception::Camera;
use nalgebra::Vector3;
use std::collections::HashMap;
use std::sync::{Arc, Mutex, Weak};

/// The colour format of [`Renderer::interactive`]: sRGB bytes in a linear format.
pub const INTERACTIVE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// Instances of one mesh.
#[derive(Debug, Clone)]
pub struct MeshBatch {
    pub mesh: Arc<MeshData>,
    pub instances: Vec<MeshInstance>,
    pub translucent: bool,
}

/// Instances of one line set.
#[derive(Debug, Clone)]
pub struct LineBatch {
    pub vertices: Arc<Vec<LineVertex>>,
    pub instances: Vec<LineInstance>,
    /// Drawn over everything (no depth test).
    pub on_top: bool,
}

/// Everything to draw in one image.
#[derive(Debug, Clone)]
pub struct Frame {
    pub camera: Camera,
    pub near: f64,
    pub far: f64,
    /// Linear RGBA.
    pub clear: [f64; 4],
    /// An image stretched over the whole frame, under everything else.
    pub background: Option<image::RgbaImage>,
    pub meshes: Vec<MeshBatch>,
    pub lines: Vec<LineBatch>,
    pub points: Vec<PointInstance>,
    /// Direction towards the light (world) and the ambient share of the shading.
    pub light_dir: Vector3<f64>,
    pub ambient: f64,
}

impl Frame {
    pub fn new(camera: Camera) -> Self {
        Self {
            camera,
            near: 0.01,
            far: 20.0,
            clear: [1.0, 1.0, 1.0, 1.0],
            background: None,
            meshes: vec![],
            lines: vec![],
            points: vec![],
            light_dir: Vector3::new(0.3, -0.4, 1.0),
            ambient: 0.35,
        }
    }
}

/// A rendered image, with camera depth (m, +∞ where nothing was drawn) when asked for.
#[derive(Debug, Clone)]
pub struct Rendered {
    pub image: image::RgbaImage,
    /// Row-major, width × height.
    pub depth: Option<Vec<f32>>,
}

/// The vertex buffers of the meshes and line sets drawn, by the address of their `Arc` (the
/// `Weak` keeps the address from being reused while the entry lives).
#[derive(Default)]
struct VertexCache {
    meshes: HashMap<usize, (Weak<MeshData>, GpuMesh)>,
    lines: HashMap<usize, (Weak<Vec<LineVertex>>, wgpu::Buffer)>,
}

impl VertexCache {
    /// Forgets the buffers of meshes and line sets no one holds any more.
    fn prune(&mut self) {
        self.meshes.retain(|_, (w, _)| w.strong_count() > 0);
        self.lines.retain(|_, (w, _)| w.strong_count() > 0);
    }

    fn mesh(&mut self, device: &wgpu::Device, mesh: &Arc<MeshData>) -> GpuMesh {
        let key = Arc::as_ptr(mesh) as usize;
        self.meshes.entry(key).or_insert_with(|| (Arc::downgrade(mesh), GpuMesh::new(device, &mesh.vertices))).1.clone()
    }

    fn lines(&mut self, device: &wgpu::Device, lines: &Arc<Vec<LineVertex>>) -> wgpu::Buffer {
        let key = Arc::as_ptr(lines) as usize;
        self.lines
            .entry(key)
            .or_insert_with(|| {
                (Arc::downgrade(lines), buffer(device, "line vertices", lines, wgpu::BufferUsages::VERTEX))
            })
            .1
            .clone()
    }
}

/// The long-lived renderers of one context, colour format and sample count.
pub struct Renderer {
    cache: Mutex<VertexCache>,
    /// The attachments of the last two frame sizes, most recent last.
    attachments: Mutex<Vec<(wgpu::Extent3d, Attachments)>>,
    samples: u32,
    format: wgpu::TextureFormat,
    globals_layout: wgpu::BindGroupLayout,
    texture_layout: wgpu::BindGroupLayout,
    object_texture: wgpu::BindGroup,
    mesh: MeshRenderer,
    points: PointRenderer,
    lines: LineRenderer,
    image: ImageRenderer,
}

/// A 4-byte-a-texel texture copied into a mappable buffer, its rows padded to wgpu's 256-byte
/// alignment; [`Readback::read`] returns the texels row after row without the padding.
pub(crate) struct Readback {
    buffer: wgpu::Buffer,
    row: u32,
    size: wgpu::Extent3d,
}

impl Readback {
    /// Queues the copy of `texture` (of `size`) on `encoder`.
    pub(crate) fn queue(
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        texture: &wgpu::Texture,
        size: wgpu::Extent3d,
        label: &str,
    ) -> Self {
        let row = (size.width * 4).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size: (row * size.height) as u64,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        encoder.copy_texture_to_buffer(
            texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(row),
                    rows_per_image: Some(size.height),
                },
            },
            size,
        );
        Self { buffer, row, size }
    }

    /// The texels, once the copy has been submitted: `4 · width · height` bytes.
    pub(crate) fn read(&self, ctx: &RenderContext) -> Result<Vec<u8>, RenderError> {
        let data = read_buffer(ctx, &self.buffer)?;
        let (w, row) = (self.size.width as usize * 4, self.row as usize);
        let mut out = Vec::with_capacity(w * self.size.height as usize);
        for y in 0..self.size.height as usize {
            out.extend_from_slice(&data[y * row..y * row + w]);
        }
        Ok(out)
    }
}

/// Begins a pass drawing into `colour` (resolved into `resolve` when multisampled), cleared to
/// `clear`, with the depth attachment `depth` cleared to 1 and kept or discarded (`store`).
pub(crate) fn begin_pass<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    label: &str,
    (colour, resolve): (&wgpu::TextureView, Option<&wgpu::TextureView>),
    clear: wgpu::Color,
    depth: Option<(&wgpu::TextureView, wgpu::StoreOp)>,
) -> wgpu::RenderPass<'e> {
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view: colour,
            depth_slice: None,
            resolve_target: resolve,
            ops: wgpu::Operations { load: wgpu::LoadOp::Clear(clear), store: wgpu::StoreOp::Store },
        })],
        depth_stencil_attachment: depth.map(|(view, store)| wgpu::RenderPassDepthStencilAttachment {
            view,
            depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(1.0), store }),
            stencil_ops: None,
        }),
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

/// What one frame's encoding keeps alive until submission.
struct Encoded {
    globals: wgpu::BindGroup,
    meshes: Vec<super::mesh::MeshDrawData>,
    depth_view: wgpu::TextureView,
    _buffers: Vec<wgpu::Buffer>,
}

/// A frame's attachments besides its target.
#[derive(Clone)]
struct Attachments {
    msaa: Option<wgpu::Texture>,
    depth: wgpu::Texture,
}

impl Renderer {
    /// Renderers for offscreen images (`samples`: 1, or the MSAA count the context supports).
    pub fn new(ctx: &RenderContext, samples: u32) -> Self {
        Self::with_format(ctx, samples, super::COLOR_FORMAT)
    }

    /// Single-sample renderers for pictures shown inside egui's gamma-space frame: a linear-format
    /// target ([`INTERACTIVE_FORMAT`]) whose bytes are sRGB, blended as they are (see the module
    /// docs).
    pub fn interactive(ctx: &RenderContext) -> Self {
        Self::with_format(ctx, 1, INTERACTIVE_FORMAT)
    }

    /// Renderers for another colour format (a window surface's); for one that is not sRGB the
    /// shaders encode their colours themselves.
    pub fn with_format(ctx: &RenderContext, samples: u32, format: wgpu::TextureFormat) -> Self {
        let device = &ctx.device;
        let samples = ctx.sample_count(samples);
        let globals_layout = globals_layout(device);
        let texture_layout = texture_layout(device);
        let object_texture =
            image_bind_group(device, &ctx.queue, &texture_layout, &super::texture::object_texture(), true, true);
        Self {
            cache: Mutex::default(),
            attachments: Mutex::default(),
            samples,
            format,
            mesh: MeshRenderer::new(device, &globals_layout, &texture_layout, samples, format),
            points: PointRenderer::new(device, &globals_layout, samples, format),
            lines: LineRenderer::new(device, &globals_layout, samples, format),
            image: ImageRenderer::new(device, &texture_layout, samples, format),
            globals_layout,
            texture_layout,
            object_texture,
        }
    }

    pub fn samples(&self) -> u32 {
        self.samples
    }

    pub fn format(&self) -> wgpu::TextureFormat {
        self.format
    }

    fn check_size(ctx: &RenderContext, frame: &Frame) -> Result<wgpu::Extent3d, RenderError> {
        let (w, h) = (frame.camera.intrinsics.width, frame.camera.intrinsics.height);
        let max = ctx.device.limits().max_texture_dimension_2d;
        if w == 0 || h == 0 || w > max || h > max {
            return Err(RenderError::Invalid(format!("image size {w}×{h}: allowed 1 to {max} pixels per side")));
        }
        Ok(wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 })
    }

    /// A 2-D texture of `size` with one mip level.
    pub(crate) fn texture(
        ctx: &RenderContext,
        size: wgpu::Extent3d,
        label: &str,
        format: wgpu::TextureFormat,
        samples: u32,
        usage: wgpu::TextureUsages,
    ) -> wgpu::Texture {
        ctx.device.create_texture(&wgpu::TextureDescriptor {
            label: Some(label),
            size,
            mip_level_count: 1,
            sample_count: samples,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage,
            view_formats: &[],
        })
    }

    /// Encodes the frame's main pass into `target` (single-sample, this renderer's format, the
    /// frame's size).
    fn encode(
        &self,
        ctx: &RenderContext,
        encoder: &mut wgpu::CommandEncoder,
        frame: &Frame,
        size: wgpu::Extent3d,
        target: &wgpu::TextureView,
    ) -> Encoded {
        let device = &ctx.device;
        let (w, h) = (size.width, size.height);
        let Attachments { msaa, depth } = self.attachments(ctx, size);
        let msaa_view = msaa.as_ref().map(|t| t.create_view(&Default::default()));
        let depth_view = depth.create_view(&Default::default());

        let eye = frame.camera.centre();
        let l = frame.light_dir.try_normalize(1e-12).unwrap_or(Vector3::z());
        let globals = Globals {
            view_proj: to_gpu(&view_proj(&frame.camera, frame.near, frame.far)),
            eye: [eye.x as f32, eye.y as f32, eye.z as f32, 1.0],
            light_dir: [l.x as f32, l.y as f32, l.z as f32, frame.ambient as f32],
            viewport: [w as f32, h as f32, frame.far as f32, 0.0],
        };
        let globals_buffer =
            buffer(device, "globals", &[globals], wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST);
        let globals_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("globals"),
            layout: &self.globals_layout,
            entries: &[wgpu::BindGroupEntry { binding: 0, resource: globals_buffer.as_entire_binding() }],
        });
        // The background's bytes reach a linear-format target as they are, an sRGB one decoded.
        let decode = !encodes(self.format);
        let background = frame
            .background
            .as_ref()
            .map(|img| image_bind_group(device, &ctx.queue, &self.texture_layout, img, false, decode));
        let mut cache = self.cache.lock().unwrap_or_else(|e| e.into_inner());
        cache.prune();
        let meshes: Vec<_> = frame
            .meshes
            .iter()
            .filter(|b| !b.mesh.vertices.is_empty() && !b.instances.is_empty())
            .filter_map(|b| {
                let m = cache.mesh(device, &b.mesh);
                MeshRenderer::prepare(device, &m, &b.instances, b.translucent)
            })
            .collect();
        let lines: Vec<_> = frame
            .lines
            .iter()
            .filter(|b| !b.vertices.is_empty() && !b.instances.is_empty())
            .filter_map(|b| {
                let v = cache.lines(device, &b.vertices);
                LineRenderer::prepare(device, &v, b.vertices.len(), &b.instances, b.on_top)
            })
            .collect();
        drop(cache);
        let points = PointRenderer::prepare(device, &frame.points);
        {
            // Cleared to the frame's linear colour; a linear-format target takes it encoded.
            let c = frame.clear;
            let encode = super::linear_to_srgb;
            let c = if encodes(self.format) { [encode(c[0]), encode(c[1]), encode(c[2]), c[3]] } else { c };
            let (view, resolve) = match &msaa_view {
                Some(m) => (m, Some(target)),
                None => (target, None),
            };
            let clear = wgpu::Color { r: c[0], g: c[1], b: c[2], a: c[3] };
            let mut pass =
                begin_pass(encoder, "frame", (view, resolve), clear, Some((&depth_view, wgpu::StoreOp::Store)));
            if let Some(bg) = &background {
                self.image.paint(&mut pass, bg);
            }
            pass.set_bind_group(0, &globals_group, &[]);
            pass.set_bind_group(1, &self.object_texture, &[]);
            for m in meshes.iter().filter(|m| !m.translucent) {
                self.mesh.paint(&mut pass, m);
            }
            for l in lines.iter().filter(|l| !l.on_top) {
                self.lines.paint(&mut pass, l);
            }
            if let Some(p) = &points {
                self.points.paint(&mut pass, p);
            }
            for m in meshes.iter().filter(|m| m.translucent) {
                self.mesh.paint(&mut pass, m);
            }
            for l in lines.iter().filter(|l| l.on_top) {
                self.lines.paint(&mut pass, l);
            }
        }
        Encoded { globals: globals_group, meshes, depth_view, _buffers: vec![globals_buffer] }
    }

    /// The multisampled colour and the depth attachment for frames of `size`: kept for the last
    /// two sizes drawn (a window's view at full and at half resolution), since a software
    /// rasterizer pays for every fresh allocation in page faults. Every pass clears them.
    fn attachments(&self, ctx: &RenderContext, size: wgpu::Extent3d) -> Attachments {
        let mut kept = self.attachments.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(k) = kept.iter().position(|(s, _)| *s == size) {
            let entry = kept.remove(k);
            kept.push(entry);
        } else {
            let msaa = (self.samples > 1).then(|| {
                Self::texture(
                    ctx,
                    size,
                    "colour msaa",
                    self.format,
                    self.samples,
                    wgpu::TextureUsages::RENDER_ATTACHMENT,
                )
            });
            let usage = wgpu::TextureUsages::RENDER_ATTACHMENT;
            let depth = Self::texture(ctx, size, "depth", super::DEPTH_FORMAT, self.samples, usage);
            if kept.len() == 2 {
                kept.remove(0);
            }
            kept.push((size, Attachments { msaa, depth }));
        }
        kept.last().map(|(_, a)| a.clone()).expect("just kept")
    }

    /// Draws `frame` into `target` — e.g. a window surface's texture, whose format this renderer
    /// was made for — and submits; nothing is read back.
    pub fn paint(&self, ctx: &RenderContext, frame: &Frame, target: &wgpu::TextureView) -> Result<(), RenderError> {
        let size = Self::check_size(ctx, frame)?;
        let scope = ctx.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        let encoded = self.encode(ctx, &mut encoder, frame, size, target);
        ctx.queue.submit([encoder.finish()]);
        drop(encoded);
        match pollster::block_on(scope.pop()) {
            Some(e) => Err(RenderError::Invalid(format!("the GPU rejected the frame: {e}"))),
            None => Ok(()),
        }
    }

    /// Renders `frame` offscreen and reads it back; with `want_depth` (one sample only) also the
    /// camera depth of every pixel.
    pub fn render(&self, ctx: &RenderContext, frame: &Frame, want_depth: bool) -> Result<Rendered, RenderError> {
        let device = &ctx.device;
        let size = Self::check_size(ctx, frame)?;
        let (w, h) = (size.width, size.height);
        if want_depth && self.samples != 1 {
            return Err(RenderError::Invalid("depth is read back from single-sample renders only".into()));
        }
        let resolved = Self::texture(
            ctx,
            size,
            "colour",
            self.format,
            1,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        );
        let resolved_view = resolved.create_view(&Default::default());
        let packed = want_depth.then(|| {
            Self::texture(
                ctx,
                size,
                "packed depth",
                super::mesh::DEPTH_PACKED_FORMAT,
                1,
                wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            )
        });
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let mut encoder = device.create_command_encoder(&Default::default());
        let encoded = self.encode(ctx, &mut encoder, frame, size, &resolved_view);
        let colour_buf = Readback::queue(device, &mut encoder, &resolved, size, "colour readback");
        let packed_buf = packed.as_ref().map(|t| {
            let view = t.create_view(&Default::default());
            {
                let depth = Some((&encoded.depth_view, wgpu::StoreOp::Discard));
                let mut pass = begin_pass(&mut encoder, "depth", (&view, None), wgpu::Color::TRANSPARENT, depth);
                pass.set_bind_group(0, &encoded.globals, &[]);
                pass.set_bind_group(1, &self.object_texture, &[]);
                for m in encoded.meshes.iter().filter(|m| !m.translucent) {
                    self.mesh.paint_depth(&mut pass, m);
                }
            }
            Readback::queue(device, &mut encoder, t, size, "depth readback")
        });
        ctx.queue.submit([encoder.finish()]);
        drop(encoded);
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(RenderError::Invalid(format!("the GPU rejected the frame: {e}")));
        }
        let mut image = image::RgbaImage::from_raw(w, h, colour_buf.read(ctx)?)
            .ok_or_else(|| RenderError::Readback("the colour read back is short".into()))?;
        if matches!(self.format, wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Bgra8UnormSrgb) {
            for p in image.pixels_mut() {
                p.0.swap(0, 2);
            }
        }
        let depth = match packed_buf {
            Some(b) => {
                let raw = b.read(ctx)?;
                let texel = |px: &[u8]| {
                    let v = px[0] as u32 | (px[1] as u32) << 8 | (px[2] as u32) << 16;
                    if px[3] == 0 {
                        f32::INFINITY
                    } else {
                        (v as f64 / 16_777_215.0 * frame.far) as f32
                    }
                };
                Some(raw.chunks_exact(4).map(texel).collect())
            }
            None => None,
        };
        Ok(Rendered { image, depth })
    }
}

fn read_buffer(ctx: &RenderContext, buffer: &wgpu::Buffer) -> Result<Vec<u8>, RenderError> {
    let (tx, rx) = std::sync::mpsc::channel();
    buffer.map_async(wgpu::MapMode::Read, .., move |r| {
        let _ = tx.send(r);
    });
    // wgpu's GL backend bounds even an indefinite wait (2.1 s, glClientWaitSync's limit); a loaded
    // software rasterizer can take longer, so a timed-out wait is waited again, up to half a minute.
    let mut waits = 0;
    loop {
        match ctx.device.poll(wgpu::PollType::wait_indefinitely()) {
            Ok(_) => break,
            Err(wgpu::PollError::Timeout) if waits < 15 => waits += 1,
            Err(e) => return Err(RenderError::Readback(e.to_string())),
        }
    }
    rx.recv().map_err(|e| RenderError::Readback(e.to_string()))?.map_err(|e| RenderError::Readback(e.to_string()))?;
    let data = buffer.get_mapped_range(..).map_err(|e| RenderError::Readback(e.to_string()))?.to_vec();
    buffer.unmap();
    Ok(data)
}
