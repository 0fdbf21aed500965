// Screen-space point sprites (the point cloud): one instanced quad per point, a disc of a fixed
// pixel diameter with a dark rim, depth-tested at the point's depth brought 5 mm towards the eye
// (a measured point lies on the surface it measured, half of them just inside it).

// `Globals` and `g` come from globals.wgsl.

struct PointIn {
    @builtin(vertex_index) corner: u32,
    @location(0) position: vec3<f32>,
    @location(1) size_px: f32,
    @location(2) colour: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) offset: vec2<f32>,
    @location(1) colour: vec4<f32>,
};

@vertex
fn vs_main(p: PointIn) -> VertexOut {
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(-1.0, 1.0),
    );
    let c = corners[p.corner % 6u];
    let towards_eye = normalize(g.eye.xyz - p.position);
    let centre = g.view_proj * vec4<f32>(p.position + towards_eye * 0.005, 1.0);
    var out: VertexOut;
    out.clip = vec4<f32>(centre.xy + c * p.size_px / g.viewport.xy * centre.w, centre.z, centre.w);
    out.offset = c;
    out.colour = p.colour;
    return out;
}

@fragment
fn fs_main(i: VertexOut) -> @location(0) vec4<f32> {
    let r2 = dot(i.offset, i.offset);
    if (r2 > 1.0) {
        discard;
    }
    var rgb = i.colour.rgb;
    if (r2 > 0.55) {
        rgb = rgb * 0.25;
    }
    return target_colour(vec4<f32>(rgb, i.colour.a));
}
