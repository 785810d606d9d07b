// CageLab mesh shader: headlight + ambient, smooth / flat / unlit, and wireframe lines.

struct Uniforms {
    view_proj: mat4x4<f32>,
    eye: vec4<f32>,
    color: vec4<f32>,      // linear rgb, alpha = opacity
    wire: vec4<f32>,       // linear rgb
    params: vec4<f32>,     // x = shading (0 smooth, 1 flat, 2 unlit), y = ambient
};

@group(0) @binding(0) var<uniform> u: Uniforms;

struct VOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
};

@vertex
fn vs_mesh(@location(0) pos: vec3<f32>, @location(1) nrm: vec3<f32>) -> VOut {
    var o: VOut;
    o.clip = u.view_proj * vec4<f32>(pos, 1.0);
    o.world = pos;
    o.normal = nrm;
    return o;
}

@fragment
fn fs_mesh(i: VOut) -> @location(0) vec4<f32> {
    // Derivatives first: they must be taken in uniform control flow.
    let face_n = cross(dpdx(i.world), dpdy(i.world));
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
    var rgb = u.color.rgb * (amb + (1.0 - amb) * diff) + vec3<f32>(spec);
    if (mode > 1.5) {
        rgb = u.color.rgb;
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
