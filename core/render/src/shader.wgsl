// CageLab mesh shader: headlight + ambient, smooth / flat / unlit, and wireframe lines.

struct Uniforms {
    view_proj: mat4x4<f32>,
    eye: vec4<f32>,
    color: vec4<f32>,      // linear rgb, alpha = opacity
    wire: vec4<f32>,       // linear rgb
    params: vec4<f32>,     // x = shading (0 smooth, 1 flat, 2 unlit), y = ambient, z = weight view on, w = 1/max|weight|
    clip: vec4<f32>,       // clipping plane: points with dot(xyz, p) > w are cut away (when clip_on.x > 0.5)
    clip_on: vec4<f32>,
};

@group(0) @binding(0) var<uniform> u: Uniforms;

struct VOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) scalar: f32,
};

@vertex
fn vs_mesh(@location(0) pos: vec3<f32>, @location(1) nrm: vec3<f32>, @location(2) s: f32) -> VOut {
    var o: VOut;
    o.clip = u.view_proj * vec4<f32>(pos, 1.0);
    o.world = pos;
    o.normal = nrm;
    o.scalar = s;
    return o;
}

// Diverging map for weights: blue (negative) - white (0) - red (positive); t in [-1, 1].
fn diverging(t: f32) -> vec3<f32> {
    let a = clamp(abs(t), 0.0, 1.0);
    let white = vec3<f32>(0.86, 0.86, 0.86);
    if (t < 0.0) {
        return mix(white, vec3<f32>(0.02, 0.15, 0.75), a);
    }
    return mix(white, vec3<f32>(0.75, 0.02, 0.02), a);
}

@fragment
fn fs_mesh(i: VOut) -> @location(0) vec4<f32> {
    // Derivatives first: they must be taken in uniform control flow.
    let face_n = cross(dpdx(i.world), dpdy(i.world));
    if (u.clip_on.x > 0.5 && dot(u.clip.xyz, i.world) > u.clip.w) {
        discard;
    }
    let mode = u.params.x;
    var n = normalize(i.normal);
    if (mode > 0.5) {
        n = normalize(face_n);
    }
    let l = normalize(u.eye.xyz - i.world);
    // Two-sided headlight, so open meshes and back faces still read.
    let diff = abs(dot(n, l));
    let spec = pow(diff, 48.0) * 0.18;
    let amb = u.params.y;
    var base = u.color.rgb;
    if (u.params.z > 0.5) {
        base = diverging(i.scalar * u.params.w);
    }
    var rgb = base * (amb + (1.0 - amb) * diff) + vec3<f32>(spec);
    if (mode > 1.5) {
        rgb = base;
    }
    return vec4<f32>(rgb, u.color.a);
}

@vertex
fn vs_line(@location(0) pos: vec3<f32>, @location(1) nrm: vec3<f32>) -> @builtin(position) vec4<f32> {
    var c = u.view_proj * vec4<f32>(pos, 1.0);
    // Pull lines slightly toward the eye so they win the depth test against their own faces.
    c.z = c.z - 0.0004 * c.w;
    return c;
}

@fragment
fn fs_line() -> @location(0) vec4<f32> {
    return vec4<f32>(u.wire.rgb, 1.0);
}

// ---- overlays: coloured lines (cage wireframe, skeleton) and instanced spheres (handles) ----

struct LineOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec3<f32>,
};

@vertex
fn vs_colored(@location(0) pos: vec3<f32>, @location(1) color: vec3<f32>) -> LineOut {
    var o: LineOut;
    o.clip = u.view_proj * vec4<f32>(pos, 1.0);
    o.clip.z = o.clip.z - 0.0004 * o.clip.w;
    o.color = color;
    return o;
}

@fragment
fn fs_colored(i: LineOut) -> @location(0) vec4<f32> {
    return vec4<f32>(i.color, 1.0);
}

struct SphereOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec3<f32>,
};

@vertex
fn vs_sphere(
    @location(0) pos: vec3<f32>,
    @location(1) nrm: vec3<f32>,
    @location(2) center_radius: vec4<f32>,
    @location(3) color: vec4<f32>,
) -> SphereOut {
    var o: SphereOut;
    let w = center_radius.xyz + pos * center_radius.w;
    o.clip = u.view_proj * vec4<f32>(w, 1.0);
    o.world = w;
    o.normal = nrm;
    o.color = color.rgb;
    return o;
}

@fragment
fn fs_sphere(i: SphereOut) -> @location(0) vec4<f32> {
    let n = normalize(i.normal);
    let l = normalize(u.eye.xyz - i.world);
    let d = max(dot(n, l), 0.0);
    return vec4<f32>(i.color * (0.35 + 0.65 * d) + vec3<f32>(pow(d, 32.0) * 0.25), 1.0);
}
