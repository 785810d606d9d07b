// Binding Mean Value (Ju, Schaefer, Warren 2005) and Green coordinates (Lipman, Levin, Cohen-Or 2008)
// in f32, one invocation per character vertex, the same closed forms as core/coords (mvc.rs,
// green.rs). Positions are in the cage's normalised frame (bbox centre at 0, unit diagonal:
// core/coords/src/gpu_tables.rs), so every difference v − x keeps ~7 digits.
//
// A point where f32 cannot be trusted — within eps_v of a cage vertex (both), a face nearly coplanar with
// it (MVC: a first-order error estimate of the normalised weights above near_det), within ~1e-3 ℓ of an edge (Green: r_a + r_b − ℓ < near_edge ℓ),
// outside the cage (Green: Σφ < 0.5, the exterior extension), or a sum that is not finite / not 1 —
// gets a nonzero flag saying why (1 vertex, 2 face plane, 3 edge, 4 sum, 5 outside) and its row is
// recomputed by the CPU code (f64, with its robust near-cage paths).
//
// Output w: this dispatch's rows column-major (column c of row r at c·count + r), MVC #C columns,
// Green #C φ then #F ψ columns; flags: one u32 per row.

struct Params {
  count: u32,     // rows in this dispatch
  offset: u32,    // index of its first point in pts
  nv: u32,
  nf: u32,
  diag: f32,      // ψ scale back to the cage's units
  eps_v: f32,
  near_det: f32,
  near_edge: f32,
  graze: f32,     // MVC: |h| / min d below this (and the face far) takes the quadrature
  pad0: f32,
  pad1: f32,
  pad2: f32,
}

@group(0) @binding(0) var<uniform> P: Params;
// Points and cage vertices as hi, lo pairs (two vec4 each): x = hi + lo to ~14 digits.
@group(0) @binding(1) var<storage, read> pts: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> cv: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> tri: array<vec4<u32>>;
@group(0) @binding(4) var<storage, read_write> w: array<f32>;
@group(0) @binding(5) var<storage, read_write> flags: array<u32>;
// Six vec4 per face (n, 2A | m_l, ℓ_l ×3 | lb | c), see gpu_tables.rs (MVC uses n, 2A, ℓ).
@group(0) @binding(6) var<storage, read> gf: array<vec4<f32>>;

const PI: f32 = 3.14159265358979;

fn sq(x: f32) -> f32 {
  return x * x;
}

// atan2(y, x) for y ≥ 0 (Cephes atanf after reduction to [0, 1]): ~1e-7 absolute, where WGSL's
// builtin atan2 only promises 4096 ULP.
fn atan2p(y: f32, x: f32) -> f32 {
  let ax = abs(x);
  let big = y > ax;
  let num = select(y, ax, big);
  let den = select(ax, y, big);
  var z = num / max(den, 1e-37);
  var base = 0.0;
  if (z > 0.41421356) {
    base = PI / 4.0;
    z = (z - 1.0) / (z + 1.0);
  }
  let zz = z * z;
  var r = base + ((((8.05374449538e-2 * zz - 1.38776856032e-1) * zz + 1.99777106478e-1) * zz - 3.33329491539e-1) * zz * z + z);
  r = select(r, PI / 2.0 - r, big);
  return select(r, PI - r, x < 0.0);
}

// A point, hi and lo parts.
struct Point {
  hi: vec3<f32>,
  lo: vec3<f32>,
}

// v_i − x: the hi parts cancel exactly near the cage (Sterbenz), so the difference keeps f32's
// relative precision.
fn rel(i: u32, x: Point) -> vec3<f32> {
  return (cv[2u * i].xyz - x.hi) + (cv[2u * i + 1u].xyz - x.lo);
}

// Face f's corners relative to x, and their distances.
struct Corners {
  a0: vec3<f32>,
  a1: vec3<f32>,
  a2: vec3<f32>,
  d: vec3<f32>,
}

fn corners(t: vec4<u32>, x: Point) -> Corners {
  let a0 = rel(t.x, x);
  let a1 = rel(t.y, x);
  let a2 = rel(t.z, x);
  return Corners(a0, a1, a2, vec3<f32>(length(a0), length(a1), length(a2)));
}

// x within eps_v of a corner: the row goes to the CPU (flag 1), for both kinds.
fn on_vertex(k: Corners) -> bool {
  return min(k.d.x, min(k.d.y, k.d.z)) < P.eps_v;
}

// Adds v to row r's columns of the face's corners t.
fn add_corners(t: vec4<u32>, r: u32, v: vec3<f32>) {
  let n = P.count;
  w[t.x * n + r] += v.x;
  w[t.y * n + r] += v.y;
  w[t.z * n + r] += v.z;
}

// Zeroes row r's #C vertex columns; returns its point.
fn start_row(r: u32) -> Point {
  for (var i = 0u; i < P.nv; i++) {
    w[i * P.count + r] = 0.0;
  }
  let k = 2u * (P.offset + r);
  return Point(pts[k].xyz, pts[k + 1u].xyz);
}

@compute @workgroup_size(64)
fn mvc(@builtin(global_invocation_id) gid: vec3<u32>) {
  let r = gid.x;
  let n = P.count;
  if (r >= n) {
    return;
  }
  let x = start_row(r);
  var sum = 0.0;
  var err = 0.0;
  var code = 0u;
  for (var f = 0u; f < P.nf; f++) {
    let t = tri[f];
    let k = corners(t, x);
    if (on_vertex(k)) {
      code = 1u;
      break;
    }
    // A face seen edge-on from afar: the formula below divides two small numbers (det → 0), while its
    // true weights h ∫ b_k / r⁴ dA are O(h) and smooth; the edge-midpoint rule (degree 2) gives them.
    let nrm = gf[6u * f];
    let h = dot(k.a0, nrm.xyz);
    let dmin = min(k.d.x, min(k.d.y, k.d.z));
    let lmax = max(gf[6u * f + 1u].w, max(gf[6u * f + 2u].w, gf[6u * f + 3u].w));
    if (abs(h) < P.graze * dmin && dmin > 2.0 * lmax) {
      let g01 = h / sq(dot(k.a0 + k.a1, k.a0 + k.a1) * 0.25);
      let g12 = h / sq(dot(k.a1 + k.a2, k.a1 + k.a2) * 0.25);
      let g20 = h / sq(dot(k.a2 + k.a0, k.a2 + k.a0) * 0.25);
      let k6 = nrm.w / 12.0; // area / 3 · ½ (b_k = ½ at the two midpoints of its edges)
      let w0 = k6 * (g01 + g20);
      let w1 = k6 * (g01 + g12);
      let w2 = k6 * (g12 + g20);
      add_corners(t, r, vec3<f32>(w0, w1, w2));
      sum += w0 + w1 + w2;
      continue;
    }
    let u0 = k.a0 / k.d.x;
    let u1 = k.a1 / k.d.y;
    let u2 = k.a2 / k.d.z;
    // Edge k is opposite corner k: (u_{k+1}, u_{k+2}).
    let q0 = cross(u1, u2);
    let q1 = cross(u2, u0);
    let q2 = cross(u0, u1);
    let s0 = length(q0);
    let s1 = length(q1);
    let s2 = length(q2);
    let det = dot(u0, q0);
    if (abs(det) < 1e-12 || min(s0, min(s1, s2)) < 1e-6) {
      code = 2u;
      break;
    }
    let t0 = atan2p(s0, dot(u1, u2));
    let t1 = atan2p(s1, dot(u2, u0));
    let t2 = atan2p(s2, dot(u0, u1));
    let n0 = q0 / s0;
    let n1 = q1 / s1;
    let n2 = q2 / s2;
    let c01 = dot(n0, n1);
    let c12 = dot(n1, n2);
    let c20 = dot(n2, n0);
    // The mean-vector form (mvc.rs): w_k = sinθ_k (θ_k + θ_j n_j·n_k + θ_l n_l·n_k) / (2 det d_k).
    let hd = 0.5 / det;
    let w0 = s0 * (t0 + t1 * c01 + t2 * c20) * hd / k.d.x;
    let w1 = s1 * (t1 + t2 * c12 + t0 * c01) * hd / k.d.y;
    let w2 = s2 * (t2 + t0 * c20 + t1 * c12) * hd / k.d.z;
    add_corners(t, r, vec3<f32>(w0, w1, w2));
    sum += w0 + w1 + w2;
    // First-order error of w = A⁻¹ m for unit-rounding errors in A = [u0 u1 u2] and m: row k of A⁻¹
    // has norm s_k/|det|, so |δw_k| ≲ ε s_k (|m| + |A w|) / (|det| d_k); summed over the faces, in units of ε.
    let mw = t0 + t1 + t2 + abs(w0 * k.d.x) + abs(w1 * k.d.y) + abs(w2 * k.d.z);
    err += (s0 / k.d.x + s1 / k.d.y + s2 / k.d.z) * mw / abs(det);
  }
  if (code == 0u && !(abs(sum) > 1e-30 && abs(sum) < 1e30)) {
    code = 4u;
  }
  // A face nearly coplanar with the point (det → 0) makes A ill-conditioned: the estimated error of
  // the normalised weights, ε·err/|Σw|, above near_det sends the row to the CPU.
  if (code == 0u && !(6e-8 * err <= P.near_det * abs(sum))) {
    code = 2u;
  }
  if (code != 0u) {
    flags[r] = code;
    return;
  }
  let inv = 1.0 / sum;
  for (var i = 0u; i < P.nv; i++) {
    w[i * n + r] *= inv;
  }
  flags[r] = 0u;
}

// ∫_e 1/r / 4π over the edge a → b (a, b relative to the point): ln((r_a + r_b + ℓ) / (r_a + r_b − ℓ)) / 4π,
// with r_a + r_b − ℓ = 2|a×b|² / ((r_a r_b − a·b)(r_a + r_b + ℓ)) when the edge is seen at more than
// 90° (no cancellation near the edge). Returns (L/4π, (r_a + r_b − ℓ) / ℓ).
fn edge_log(a: vec3<f32>, b: vec3<f32>, ra: f32, rb: f32, l: f32) -> vec2<f32> {
  let s = ra + rb;
  let ab = dot(a, b);
  var den = s - l;
  if (ab < 0.0) {
    let c = cross(a, b);
    den = 2.0 * dot(c, c) / ((ra * rb - ab) * (s + l));
  }
  return vec2<f32>(log((s + l) / max(den, 1e-37)) / (4.0 * PI), den / l);
}

@compute @workgroup_size(64)
fn green(@builtin(global_invocation_id) gid: vec3<u32>) {
  let r = gid.x;
  let n = P.count;
  if (r >= n) {
    return;
  }
  let x = start_row(r);
  var code = 0u;
  for (var f = 0u; f < P.nf; f++) {
    let t = tri[f];
    let nrm = gf[6u * f];
    let m0 = gf[6u * f + 1u];
    let m1 = gf[6u * f + 2u];
    let m2 = gf[6u * f + 3u];
    let lb = gf[6u * f + 4u].xyz;
    let c = gf[6u * f + 5u].xyz;
    let k = corners(t, x);
    if (on_vertex(k)) {
      code = 1u;
      break;
    }
    // Edge l runs from corner l to corner l + 1.
    let e0 = edge_log(k.a0, k.a1, k.d.x, k.d.y, m0.w);
    let e1 = edge_log(k.a1, k.a2, k.d.y, k.d.z, m1.w);
    let e2 = edge_log(k.a2, k.a0, k.d.z, k.d.x, m2.w);
    if (min(e0.y, min(e1.y, e2.y)) < P.near_edge) {
      code = 3u;
      break;
    }
    let l0 = e0.x;
    let l1 = e1.x;
    let l2 = e2.x;
    let h = dot(k.a0, nrm.xyz);
    // Solid angle (Van Oosterom–Strackee), Ω/4π.
    let den = k.d.x * k.d.y * k.d.z + dot(k.a0, k.a1) * k.d.z + dot(k.a1, k.a2) * k.d.x + dot(k.a2, k.a0) * k.d.y;
    let det = nrm.w * h;
    let half = atan2p(abs(det), den);
    let om = select(half, -half, det < 0.0) / (2.0 * PI);
    let d0 = dot(k.a0, m0.xyz);
    let d1 = dot(k.a1, m1.xyz);
    let d2 = dot(k.a2, m2.xyz);
    w[(P.nv + f) * n + r] = (d0 * l0 + d1 * l1 + d2 * l2 - h * om) * P.diag;
    let s0 = l0 + c.x * l1 + c.z * l2;
    let s1 = l1 + c.y * l2 + c.x * l0;
    let s2 = l2 + c.z * l0 + c.y * l1;
    add_corners(t, r, lb * vec3<f32>(d1 * om + h * s1, d2 * om + h * s2, d0 * om + h * s0));
  }
  var sum = 0.0;
  for (var i = 0u; i < P.nv; i++) {
    sum += w[i * n + r];
  }
  // Σφ ≈ 0 outside the cage (the CPU adds the exterior extension); far from 1 inside: not trusted.
  if (code == 0u && !(abs(sum - 1.0) < 1e-3)) {
    code = select(4u, 5u, abs(sum) < 0.5);
  }
  flags[r] = code;
}
