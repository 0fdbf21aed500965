// Per-frame uniforms shared by the mesh, point and line shaders (`Globals` in src/render/gpu.rs);
// prepended to them when they are compiled (src/render/pipeline.rs).

struct Globals {
    view_proj: mat4x4<f32>,
    eye: vec4<f32>,
    // Direction towards the light; w: ambient share.
    light_dir: vec4<f32>,
    // Viewport width, height (pixels); z: far plane (m).
    viewport: vec4<f32>,
};

@group(0) @binding(0) var<uniform> g: Globals;
