// Cage deformation on the GPU (WebGPU only): P' = W · K, then per-vertex normals.
//
// * cs_positions: one invocation per four character vertices; W is column-major (cols × rows, so
//   the invocations of a workgroup read consecutive weights of one column), K is the control list
//   (cage vertices for MVC; cage vertices then s_j n'_j per face for Green), one vec4 per control.
//   Writes the positions into the interleaved vertex buffer (6 f32 per vertex: position, normal).
// * cs_delta: the same for the few controls that changed since the last pose (a drag), added to
//   the current positions: O(#V × changed) instead of O(#V × #controls).
// * cs_normals: one invocation per vertex; sums the unnormalised normals of its faces (a
//   vertex → face CSR list, so no float atomics) and normalises, like the CPU path.

struct Params {
    rows: u32,
    cols: u32,
    // Groups of four rows (rows rounded up to a multiple of 4, / 4).
    quads: u32,
    // Invocations per row of the 2D dispatch grid (workgroups in x × 64) of each pass.
    stride_positions: u32,
    stride_normals: u32,
    _p0: u32,
    _p1: u32,
    _p2: u32,
};

/// Most controls the uniform array holds (64 KiB, the WebGPU default uniform binding size).
const MAX_CONTROLS: u32 = 4096u;

@group(0) @binding(0) var<uniform> p: Params;
// Column-major weights, each column padded to a multiple of 4 rows: w[c * quads + q] holds rows
// 4q..4q+3 of column c.
@group(0) @binding(1) var<storage, read> w: array<vec4<f32>>;
// The controls are the same for every invocation: a uniform array is the cheap place for them.
@group(0) @binding(2) var<uniform> k: array<vec4<f32>, MAX_CONTROLS>;
@group(0) @binding(3) var<storage, read_write> vtx: array<f32>;
@group(0) @binding(4) var<storage, read> tris: array<u32>;
@group(0) @binding(5) var<storage, read> offsets: array<u32>;
@group(0) @binding(6) var<storage, read> faces: array<u32>;
// Delta updates: the columns of the changed controls (k[j] is then the change of control cidx[j]).
@group(0) @binding(7) var<uniform> cidx: array<vec4<u32>, 1024>;

// Four rows per invocation: one 16-byte load per weight column, consecutive across invocations.
@compute @workgroup_size(64)
fn cs_positions(@builtin(global_invocation_id) g: vec3<u32>) {
    let q = g.x + g.y * p.stride_positions;
    if (q >= p.quads) {
        return;
    }
    var ax = vec4<f32>(0.0);
    var ay = vec4<f32>(0.0);
    var az = vec4<f32>(0.0);
    var i = q;
    for (var c = 0u; c < p.cols; c++) {
        let wv = w[i];
        let kc = k[c];
        ax += wv * kc.x;
        ay += wv * kc.y;
        az += wv * kc.z;
        i += p.quads;
    }
    for (var j = 0u; j < 4u; j++) {
        let r = 4u * q + j;
        if (r < p.rows) {
            vtx[6u * r] = ax[j];
            vtx[6u * r + 1u] = ay[j];
            vtx[6u * r + 2u] = az[j];
        }
    }
}

// Delta update while dragging: add W[:, c] · δ_c for the p.cols changed controls only.
@compute @workgroup_size(64)
fn cs_delta(@builtin(global_invocation_id) g: vec3<u32>) {
    let q = g.x + g.y * p.stride_positions;
    if (q >= p.quads) {
        return;
    }
    var ax = vec4<f32>(0.0);
    var ay = vec4<f32>(0.0);
    var az = vec4<f32>(0.0);
    for (var j = 0u; j < p.cols; j++) {
        let wv = w[cidx[j / 4u][j % 4u] * p.quads + q];
        let kc = k[j];
        ax += wv * kc.x;
        ay += wv * kc.y;
        az += wv * kc.z;
    }
    for (var j = 0u; j < 4u; j++) {
        let r = 4u * q + j;
        if (r < p.rows) {
            vtx[6u * r] += ax[j];
            vtx[6u * r + 1u] += ay[j];
            vtx[6u * r + 2u] += az[j];
        }
    }
}

fn pos(v: u32) -> vec3<f32> {
    return vec3<f32>(vtx[6u * v], vtx[6u * v + 1u], vtx[6u * v + 2u]);
}

@compute @workgroup_size(64)
fn cs_normals(@builtin(global_invocation_id) g: vec3<u32>) {
    let r = g.x + g.y * p.stride_normals;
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
