//! The wgpu instance, adapter, device and queue, for a window surface or fully offscreen.
//!
//! How it works: the backend comes from the caller's setting (`gl`, `vulkan`, …), else from
//! `WGPU_BACKEND`, else every backend built in (Vulkan and GL). No winit event loop is needed:
//! offscreen rendering uses GL through EGL (surfaceless) or Vulkan, which on a machine without a
//! GPU are Mesa's llvmpipe and lavapipe. When no adapter exists the error says what to install.

pub use crate::scene::Backend;
use std::fmt;

/// Why rendering cannot start or failed.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error(
        "no graphics adapter for backend(s) {backends}: on a machine without a GPU install Mesa's software \
         drivers (`apt-get install -y libegl1 libgl1-mesa-dri` for GL/llvmpipe, or `mesa-vulkan-drivers` for \
         Vulkan/lavapipe), or choose another backend with --backend or WGPU_BACKEND ({detail})"
    )]
    NoAdapter { backends: String, detail: String },
    #[error("the graphics device could not be created: {0}")]
    Device(String),
    #[error("reading the rendered image back failed: {0}")]
    Readback(String),
    #[error("{path}: cannot write the image: {detail}")]
    Write { path: String, detail: String },
    #[error("{0}")]
    Invalid(String),
}

/// A device to render with (a clone shares the device).
#[derive(Clone)]
pub struct RenderContext {
    pub instance: wgpu::Instance,
    pub adapter: wgpu::Adapter,
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
}

impl fmt::Debug for RenderContext {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.describe())
    }
}

/// wgpu's backends for a setting; `None`: `WGPU_BACKEND`, else all.
pub fn backends_for(setting: Option<Backend>) -> wgpu::Backends {
    match setting {
        Some(Backend::Gl) => wgpu::Backends::GL,
        Some(Backend::Vulkan) => wgpu::Backends::VULKAN,
        Some(Backend::All) => wgpu::Backends::GL | wgpu::Backends::VULKAN,
        None => wgpu::Backends::from_env().unwrap_or(wgpu::Backends::GL | wgpu::Backends::VULKAN),
    }
}

impl RenderContext {
    /// An offscreen context on the chosen backend (see [`backends_for`]).
    pub fn headless(backend: Option<Backend>) -> Result<Self, RenderError> {
        let backends = backends_for(backend);
        let desc = wgpu::InstanceDescriptor { backends, ..wgpu::InstanceDescriptor::new_without_display_handle() };
        let instance = wgpu::Instance::new(desc);
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            ..Default::default()
        }))
        .map_err(|e| RenderError::NoAdapter { backends: format!("{backends:?}"), detail: e.to_string() })?;
        Self::from_adapter(instance, adapter)
    }

    /// A context whose adapter presents to `window`, with that window's surface. `display` is the
    /// windowing system's display (winit's `OwnedDisplayHandle`; GL needs it to present).
    pub fn with_window(
        backend: Option<Backend>,
        display: impl wgpu::rwh::HasDisplayHandle + fmt::Debug + Send + Sync + 'static,
        window: impl Into<wgpu::SurfaceTarget<'static>>,
    ) -> Result<(Self, wgpu::Surface<'static>), RenderError> {
        let backends = backends_for(backend);
        let desc = wgpu::InstanceDescriptor {
            backends,
            ..wgpu::InstanceDescriptor::new_with_display_handle(Box::new(display))
        };
        let instance = wgpu::Instance::new(desc);
        let surface =
            instance.create_surface(window).map_err(|e| RenderError::Device(format!("no window surface: {e}")))?;
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            compatible_surface: Some(&surface),
            ..Default::default()
        }))
        .map_err(|e| RenderError::NoAdapter { backends: format!("{backends:?}"), detail: e.to_string() })?;
        Ok((Self::from_adapter(instance, adapter)?, surface))
    }

    /// A context on a given adapter (e.g. one compatible with a window's surface).
    pub fn from_adapter(instance: wgpu::Instance, adapter: wgpu::Adapter) -> Result<Self, RenderError> {
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("posegrasp"),
            required_features: wgpu::Features::empty(),
            required_limits: adapter.limits(),
            ..Default::default()
        }))
        .map_err(|e| RenderError::Device(e.to_string()))?;
        Ok(Self { instance, adapter, device, queue })
    }

    /// "backend: adapter name (driver)".
    pub fn describe(&self) -> String {
        let i = self.adapter.get_info();
        format!("{:?}: {} ({} {})", i.backend, i.name, i.driver, i.driver_info)
    }

    /// Largest MSAA sample count (≤ `wanted`) the colour and depth formats support.
    pub fn sample_count(&self, wanted: u32) -> u32 {
        let c = self.adapter.get_texture_format_features(super::COLOR_FORMAT).flags;
        let d = self.adapter.get_texture_format_features(super::DEPTH_FORMAT).flags;
        [wanted, 4, 2, 1]
            .into_iter()
            .filter(|&n| n <= wanted)
            .find(|&n| n == 1 || (c.sample_count_supported(n) && d.sample_count_supported(n)))
            .unwrap_or(1)
    }
}
