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

// Whether the colour target stores values as they are (a linear format, as the workbench's
// pictures, shown in egui's gamma-space frame): the shaders then encode their colours to sRGB
// themselves, and translucent layers blend on the encoded values. An sRGB target encodes, and
// blends in linear light, by itself (the figures). Set per pipeline (src/render/common.rs).
override ENCODE_SRGB: bool = false;

// A fragment's colour as the target takes it (see ENCODE_SRGB). The sRGB curve is approximated
// with three square roots above its linear toe: within a quarter of an 8-bit code of the exact
// curve everywhere, so at most one code from an sRGB target's own encoding.
fn target_colour(c: vec4<f32>) -> vec4<f32> {
    if (!ENCODE_SRGB) {
        return c;
    }
    let x = clamp(c.rgb, vec3<f32>(0.0), vec3<f32>(1.0));
    let s1 = sqrt(x);
    let s2 = sqrt(s1);
    let s3 = sqrt(s2);
    let curve = 0.662002687 * s1 + 0.684122060 * s2 - 0.323583601 * s3 - 0.0225411470 * x;
    return vec4<f32>(select(curve, x * 12.92, x <= vec3<f32>(0.0031308)), c.a);
}
