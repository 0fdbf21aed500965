// Lit, instanced triangle meshes: robot links, table, object (optionally textured within a box
// of the model frame, by triplanar projection), translucent ghosts. Two-sided lighting: the
// normal is turned towards the viewer, so winding and culling do not matter.

// `Globals` and `g` come from globals.wgsl.
@group(1) @binding(0) var tex: texture_2d<f32>;
@group(1) @binding(1) var samp: sampler;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) m0: vec4<f32>,
    @location(3) m1: vec4<f32>,
    @location(4) m2: vec4<f32>,
    @location(5) m3: vec4<f32>,
    @location(6) colour: vec4<f32>,
    @location(7) tex_min: vec4<f32>,
    @location(8) tex_max: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) local: vec3<f32>,
    @location(3) local_normal: vec3<f32>,
    @location(4) colour: vec4<f32>,
    @location(5) tex_min: vec4<f32>,
    @location(6) tex_max: vec4<f32>,
    // Camera depth Z: clip.w under the pinhole projection (see render/camera.rs).
    @location(7) view_depth: f32,
};

// A vertex placed by its instance's model matrix: clip and world positions, world normal.
struct Placed {
    clip: vec4<f32>,
    world: vec3<f32>,
    normal: vec3<f32>,
};

fn place(v: VertexIn) -> Placed {
    let model = mat4x4<f32>(v.m0, v.m1, v.m2, v.m3);
    let world = model * vec4<f32>(v.position, 1.0);
    return Placed(g.view_proj * world, world.xyz, (model * vec4<f32>(v.normal, 0.0)).xyz);
}

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    let p = place(v);
    var out: VertexOut;
    out.clip = p.clip;
    out.world = p.world;
    out.normal = p.normal;
    out.local = v.position;
    out.local_normal = v.normal;
    out.colour = v.colour;
    out.tex_min = v.tex_min;
    out.tex_max = v.tex_max;
    out.view_depth = out.clip.w;
    return out;
}

// Lambert shading with the ambient share, the normal turned towards the viewer.
fn shade(base: vec3<f32>, alpha: f32, normal: vec3<f32>, world: vec3<f32>) -> vec4<f32> {
    var n = normalize(normal);
    if (dot(n, g.eye.xyz - world) < 0.0) {
        n = -n;
    }
    let ambient = g.light_dir.w;
    let diffuse = max(dot(n, normalize(g.light_dir.xyz)), 0.0);
    return target_colour(vec4<f32>(base * (ambient + (1.0 - ambient) * diffuse), alpha));
}

// Faceted meshes (every vertex normal its triangle's: boxes, the table): the shading is the same
// at every point of a triangle — the normal, the light and the side the eye is on are — so it is
// computed per vertex, exactly, and a fragment only takes it.
struct FlatOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) @interpolate(flat, either) colour: vec4<f32>,
};

@vertex
fn vs_flat(v: VertexIn) -> FlatOut {
    let p = place(v);
    return FlatOut(p.clip, shade(v.colour.rgb, v.colour.a, p.normal, p.world));
}

@fragment
fn fs_flat(i: FlatOut) -> @location(0) vec4<f32> {
    return i.colour;
}

// What the untextured entry reads: a software rasterizer interpolates only these.
struct PlainIn {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(4) colour: vec4<f32>,
};

// Batches without a textured instance (robot links, table, ghosts): no texture fetch.
@fragment
fn fs_plain(i: PlainIn) -> @location(0) vec4<f32> {
    return shade(i.colour.rgb, i.colour.a, i.normal, i.world);
}

@fragment
fn fs_main(i: VertexOut) -> @location(0) vec4<f32> {
    // Triplanar texture coordinates from the dominant axis of the model-frame normal.
    let an = abs(i.local_normal);
    var uv = i.local.xy;
    if (an.x >= an.y && an.x >= an.z) {
        uv = i.local.yz;
    } else if (an.y >= an.z) {
        uv = i.local.xz;
    }
    let texel = textureSample(tex, samp, uv * i.tex_max.w).rgb;
    let inside = all(i.local >= i.tex_min.xyz) && all(i.local <= i.tex_max.xyz);
    var base = i.colour.rgb;
    if (i.tex_min.w > 0.5 && inside) {
        base = texel;
    }
    return shade(base, i.colour.a, i.normal, i.world);
}

// Depth pass of the captures: camera depth Z as a 24-bit fixed-point fraction of the far plane
// (g.viewport.z) packed into r, g, b of an Rgba8Unorm target; a = 1 marks a hit.
@fragment
fn fs_depth(i: VertexOut) -> @location(0) vec4<f32> {
    let v = u32(round(clamp(i.view_depth / g.viewport.z, 0.0, 1.0) * 16777215.0));
    return vec4<f32>(f32(v & 255u), f32((v >> 8u) & 255u), f32((v >> 16u) & 255u), 255.0) / 255.0;
}
