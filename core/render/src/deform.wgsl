// Cage deformation on the GPU (WebGPU only): P' = W · K, then per-vertex normals.
//
// * cs_positions: one invocation per character vertex r; W is column-major (cols × rows, so the
//   invocations of a workgroup read consecutive weights of one column), K is the control list
//   (cage vertices for MVC; cage vertices then s_j n'_j per face for Green), one vec4 per control.
//   Writes the position into the interleaved vertex buffer (6 f32 per vertex: position, normal).
// * cs_normals: one invocation per vertex; sums the unnormalised normals of its faces (a
//   vertex → face CSR list, so no float atomics) and normalises, like the CPU path.

struct Params {
    rows: u32,
    cols: u32,
    // Invocations per row of the dispatch grid (workgroups in x × 64), for 2D dispatches.
    stride: u32,
    _pad: u32,
};

@group(0) @binding(0) var<uniform> p: Params;
@group(0) @binding(1) var<storage, read> w: array<f32>;
@group(0) @binding(2) var<storage, read> k: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read_write> vtx: array<f32>;
@group(0) @binding(4) var<storage, read> tris: array<u32>;
@group(0) @binding(5) var<storage, read> offsets: array<u32>;
@group(0) @binding(6) var<storage, read> faces: array<u32>;

@compute @workgroup_size(64)
fn cs_positions(@builtin(global_invocation_id) g: vec3<u32>) {
    let r = g.x + g.y * p.stride;
    if (r >= p.rows) {
        return;
    }
    var acc = vec3<f32>(0.0);
    var i = r;
    for (var c = 0u; c < p.cols; c++) {
        acc += w[i] * k[c].xyz;
        i += p.rows;
    }
    vtx[6u * r] = acc.x;
    vtx[6u * r + 1u] = acc.y;
    vtx[6u * r + 2u] = acc.z;
}

fn pos(v: u32) -> vec3<f32> {
    return vec3<f32>(vtx[6u * v], vtx[6u * v + 1u], vtx[6u * v + 2u]);
}

@compute @workgroup_size(64)
fn cs_normals(@builtin(global_invocation_id) g: vec3<u32>) {
    let r = g.x + g.y * p.stride;
    if (r >= p.rows) {
        return;
    }
    var n = vec3<f32>(0.0);
    for (var j = offsets[r]; j < offsets[r + 1u]; j++) {
        let f = faces[j];
        let a = pos(tris[3u * f]);
        let b = pos(tris[3u * f + 1u]);
        let c = pos(tris[3u * f + 2u]);
        n += cross(b - a, c - a);
    }
    let l = length(n);
    if (l > 0.0) {
        n = n / l;
    }
    vtx[6u * r + 3u] = n.x;
    vtx[6u * r + 4u] = n.y;
    vtx[6u * r + 5u] = n.z;
}
