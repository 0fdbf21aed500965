//! Pieces every renderer shares: shader loading from `shaders/`, vertex layouts, blend and depth
//! states, the globals bind group layout.

use wgpu::util::DeviceExt;

/// The WGSL sources, compiled into the binary (validated by naga in the tests).
pub const SHADERS: [(&str, &str); 5] = [
    ("globals.wgsl", include_str!("../../shaders/globals.wgsl")),
    ("mesh.wgsl", include_str!("../../shaders/mesh.wgsl")),
    ("points.wgsl", include_str!("../../shaders/points.wgsl")),
    ("lines.wgsl", include_str!("../../shaders/lines.wgsl")),
    ("image.wgsl", include_str!("../../shaders/image.wgsl")),
];

/// The shaders that use the per-frame `Globals` (they get `globals.wgsl` prepended).
const WITH_GLOBALS: [&str; 3] = ["mesh.wgsl", "points.wgsl", "lines.wgsl"];

/// The complete WGSL of a bundled shader, as compiled.
pub fn source(name: &str) -> String {
    let file = |n: &str| SHADERS.iter().find(|(f, _)| *f == n).map(|(_, s)| *s).expect("a bundled shader");
    if WITH_GLOBALS.contains(&name) {
        format!("{}\n{}", file("globals.wgsl"), file(name))
    } else {
        file(name).to_string()
    }
}

pub fn shader(device: &wgpu::Device, name: &str) -> wgpu::ShaderModule {
    device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(name),
        source: wgpu::ShaderSource::Wgsl(source(name).into()),
    })
}

pub fn globals_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("globals"),
        entries: &[wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        }],
    })
}

pub fn texture_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("texture"),
        entries: &[
            wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: true },
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                count: None,
            },
            wgpu::BindGroupLayoutEntry {
                binding: 1,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                count: None,
            },
        ],
    })
}

/// A texture from an RGBA image (sRGB bytes) with a bind group for `layout`: decoded when sampled
/// (`decode`), or sampled as the bytes are (an image copied to a target that takes them so).
pub fn image_bind_group(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    layout: &wgpu::BindGroupLayout,
    image: &image::RgbaImage,
    repeat: bool,
    decode: bool,
) -> wgpu::BindGroup {
    let size = wgpu::Extent3d { width: image.width(), height: image.height(), depth_or_array_layers: 1 };
    let texture = device.create_texture_with_data(
        queue,
        &wgpu::TextureDescriptor {
            label: Some("image"),
            size,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: if decode { wgpu::TextureFormat::Rgba8UnormSrgb } else { wgpu::TextureFormat::Rgba8Unorm },
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        },
        wgpu::util::TextureDataOrder::LayerMajor,
        image.as_raw(),
    );
    view_bind_group(device, layout, &texture.create_view(&Default::default()), repeat)
}

/// A bind group for `layout` sampling `view` bilinearly (repeating, or clamped to the edge).
pub fn view_bind_group(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    view: &wgpu::TextureView,
    repeat: bool,
) -> wgpu::BindGroup {
    let mode = if repeat { wgpu::AddressMode::Repeat } else { wgpu::AddressMode::ClampToEdge };
    let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some("image"),
        address_mode_u: mode,
        address_mode_v: mode,
        mag_filter: wgpu::FilterMode::Linear,
        min_filter: wgpu::FilterMode::Linear,
        ..Default::default()
    });
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("image"),
        layout,
        entries: &[
            wgpu::BindGroupEntry { binding: 0, resource: wgpu::BindingResource::TextureView(view) },
            wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::Sampler(&sampler) },
        ],
    })
}

/// Per-instance model matrix (4 × vec4 at `first`) followed by `extra` vec4s.
pub fn instance_attributes(first: u32, extra: u32) -> Vec<wgpu::VertexAttribute> {
    (0..4 + extra)
        .map(|k| wgpu::VertexAttribute {
            format: wgpu::VertexFormat::Float32x4,
            offset: 16 * k as u64,
            shader_location: first + k,
        })
        .collect()
}

/// Depth test and write (or test only, for translucent draws; or neither, for backgrounds).
pub fn depth(write: bool, test: bool) -> Option<wgpu::DepthStencilState> {
    Some(wgpu::DepthStencilState {
        format: super::DEPTH_FORMAT,
        depth_write_enabled: Some(write),
        depth_compare: Some(if test { wgpu::CompareFunction::LessEqual } else { wgpu::CompareFunction::Always }),
        stencil: Default::default(),
        bias: Default::default(),
    })
}

pub fn colour_target(format: wgpu::TextureFormat, blend: bool) -> [Option<wgpu::ColorTargetState>; 1] {
    [Some(wgpu::ColorTargetState {
        format,
        blend: blend.then_some(wgpu::BlendState::ALPHA_BLENDING),
        write_mask: wgpu::ColorWrites::ALL,
    })]
}

pub fn buffer<T: bytemuck::Pod>(
    device: &wgpu::Device,
    label: &str,
    data: &[T],
    usage: wgpu::BufferUsages,
) -> wgpu::Buffer {
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(label),
        contents: bytemuck::cast_slice(data),
        usage,
    })
}

/// Everything a render pipeline needs but its shader, buffers and states.
pub struct PipelineSpec<'a> {
    pub label: &'a str,
    pub shader: &'a wgpu::ShaderModule,
    pub layouts: &'a [Option<&'a wgpu::BindGroupLayout>],
    pub buffers: &'a [Option<wgpu::VertexBufferLayout<'a>>],
    pub topology: wgpu::PrimitiveTopology,
    pub depth: Option<wgpu::DepthStencilState>,
    pub blend: bool,
    pub samples: u32,
    /// Vertex and fragment entry points.
    pub entries: (&'a str, &'a str),
    /// Colour target format.
    pub format: wgpu::TextureFormat,
    /// The shader encodes its colours to sRGB (`ENCODE_SRGB` in `globals.wgsl`): a target in a
    /// linear format that is shown as sRGB. Only for shaders with the globals.
    pub encode: bool,
}

/// Whether the colour pipelines for `format` encode to sRGB themselves (it does not).
pub fn encodes(format: wgpu::TextureFormat) -> bool {
    !format.is_srgb()
}

pub fn render_pipeline(device: &wgpu::Device, spec: PipelineSpec) -> wgpu::RenderPipeline {
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(spec.label),
        bind_group_layouts: spec.layouts,
        immediate_size: 0,
    });
    let constants: &[(&str, f64)] = if spec.encode { &[("ENCODE_SRGB", 1.0)] } else { &[] };
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(spec.label),
        layout: Some(&layout),
        vertex: wgpu::VertexState {
            module: spec.shader,
            entry_point: Some(spec.entries.0),
            compilation_options: wgpu::PipelineCompilationOptions { constants, ..Default::default() },
            buffers: spec.buffers,
        },
        primitive: wgpu::PrimitiveState { topology: spec.topology, cull_mode: None, ..Default::default() },
        depth_stencil: spec.depth,
        multisample: wgpu::MultisampleState { count: spec.samples, ..Default::default() },
        fragment: Some(wgpu::FragmentState {
            module: spec.shader,
            entry_point: Some(spec.entries.1),
            compilation_options: wgpu::PipelineCompilationOptions { constants, ..Default::default() },
            targets: &colour_target(spec.format, spec.blend),
        }),
        multiview_mask: None,
        cache: None,
    })
}
