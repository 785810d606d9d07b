//! Queries against closed-form answers: sphere distance, cube winding numbers (1 / 0 / ½ on a
//! face / ¼ on an edge / ⅛ at a corner), cube distance, rays against a plane and a cube.

use cagelab_mesh::query::MeshQuery;
use cagelab_mesh::{DVec3, TriMesh};
use std::collections::HashMap;

mod common;
use common::{Rng};

/// Axis-aligned box [lo, hi], 12 outward triangles.
fn cube(lo: DVec3, hi: DVec3) -> TriMesh {
    let p = |i: usize| DVec3::new([lo.x, hi.x][i & 1], [lo.y, hi.y][(i >> 1) & 1], [lo.z, hi.z][(i >> 2) & 1]);
    let quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
    let mut t = Vec::new();
    for q in quads {
        t.push([q[0], q[1], q[2]]);
        t.push([q[0], q[2], q[3]]);
    }
    TriMesh::new((0..8).map(p).collect(), t)
}

/// Icosphere with `levels` subdivisions, vertices on the unit sphere, outward.
fn icosphere(levels: usize) -> TriMesh {
    let g = (1.0 + 5f64.sqrt()) / 2.0;
    let mut v: Vec<DVec3> = [
        [-1.0, g, 0.0], [1.0, g, 0.0], [-1.0, -g, 0.0], [1.0, -g, 0.0],
        [0.0, -1.0, g], [0.0, 1.0, g], [0.0, -1.0, -g], [0.0, 1.0, -g],
        [g, 0.0, -1.0], [g, 0.0, 1.0], [-g, 0.0, -1.0], [-g, 0.0, 1.0],
    ]
    .iter()
    .map(|a| DVec3::from_array(*a).normalize())
    .collect();
    let mut f: Vec<[u32; 3]> = vec![
        [0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4], [11, 10, 2],
        [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9], [4, 9, 5],
        [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1],
    ];
    for _ in 0..levels {
        let mut mid: HashMap<(u32, u32), u32> = HashMap::new();
        let mut nf = Vec::new();
        for t in &f {
            let mut m = [0u32; 3];
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                let key = (a.min(b), a.max(b));
                m[k] = *mid.entry(key).or_insert_with(|| {
                    v.push(((v[a as usize] + v[b as usize]) * 0.5).normalize());
                    v.len() as u32 - 1
                });
            }
            nf.extend([[t[0], m[0], m[2]], [t[1], m[1], m[0]], [t[2], m[2], m[1]], [m[0], m[1], m[2]]]);
        }
        f = nf;
    }
    TriMesh::new(v, f)
}

#[test]
fn unit_sphere_distance_within_tessellation_error() {
    let m = icosphere(4);
    assert!(m.signed_volume() > 0.0);
    // The mesh lies in the shell 1−h ≤ |x| ≤ 1 (h from the face planes), so
    // | d(p) − |1−|p|| | ≤ h for every p.
    let h = (0..m.num_faces())
        .map(|f| {
            let [a, b, c] = m.tri(f);
            1.0 - a.dot((b - a).cross(c - a).normalize())
        })
        .fold(0.0f64, f64::max);
    assert!(h > 0.0 && h < 2e-3, "sagitta {h}");
    let q = MeshQuery::new(&m);
    let mut rng = Rng(42);
    for _ in 0..3000 {
        let r = 2.5 * rng.f();
        let p = rng.dir() * r;
        let d = q.distance(p);
        assert!((d - (1.0 - r).abs()).abs() <= h * (1.0 + 1e-9), "r={r} d={d}");
        let sd = q.signed_distance(p);
        if r < 1.0 - h - 1e-6 {
            assert!(sd < 0.0 && q.is_inside(p));
            assert!((q.winding_number(p) - 1.0).abs() < 1e-2);
        } else if r > 1.0 + 1e-6 {
            assert!(sd > 0.0 && !q.is_inside(p));
            assert!(q.winding_number(p).abs() < 1e-2);
        }
    }
}

#[test]
fn cube_winding_numbers() {
    let (lo, hi) = (DVec3::new(-1.0, -0.5, 0.0), DVec3::new(2.0, 1.5, 1.0));
    let m = cube(lo, hi);
    assert!(m.signed_volume() > 0.0);
    let q = MeshQuery::new(&m);
    let mut rng = Rng(8);
    let e = hi - lo;
    for _ in 0..2000 {
        let p = lo - e + 3.0 * e * rng.v();
        let inside = p.cmpgt(lo).all() && p.cmplt(hi).all();
        let want = if inside { 1.0 } else { 0.0 };
        let w = q.winding_number_exact(p);
        assert!((w - want).abs() < 1e-12, "p={p:?} exact w={w}");
        let w = q.winding_number(p);
        assert!((w - want).abs() < 1e-2, "p={p:?} fast w={w}");
        assert_eq!(q.is_inside(p), inside);
    }
    // On a face (including on the diagonal shared by its two triangles): ½.
    for _ in 0..200 {
        let u = rng.v();
        let mut p = lo + e * u;
        let axis = (rng.f() * 3.0) as usize % 3;
        p[axis] = if rng.f() < 0.5 { lo[axis] } else { hi[axis] };
        assert!((q.winding_number_exact(p) - 0.5).abs() < 1e-12, "face point {p:?}");
        assert!((q.winding_number(p) - 0.5).abs() < 1e-3, "face point {p:?}: {}", q.winding_number(p));
        assert!(q.distance(p) < 1e-12);
    }
    let centre_face = DVec3::new(0.5, 0.5, hi.z);
    assert!((q.winding_number_exact(centre_face) - 0.5).abs() < 1e-12);
    let diag_pt = lo.lerp(DVec3::new(hi.x, hi.y, lo.z), 0.3); // on the bottom face's diagonal
    assert!((q.winding_number_exact(diag_pt) - 0.5).abs() < 1e-12);
    // On an edge: ¼ (interior dihedral angle π/2); at a corner: ⅛.
    let edge = DVec3::new(0.3, lo.y, hi.z);
    assert!((q.winding_number_exact(edge) - 0.25).abs() < 1e-12);
    assert!((q.winding_number_exact(hi) - 0.125).abs() < 1e-12);
    assert!((q.winding_number(edge) - 0.25).abs() < 1e-3, "{}", q.winding_number(edge));
    assert!((q.winding_number(hi) - 0.125).abs() < 1e-3, "{}", q.winding_number(hi));
}

#[test]
fn cube_distance_is_analytic() {
    let (lo, hi) = (DVec3::new(0.0, 0.0, 0.0), DVec3::new(1.0, 2.0, 3.0));
    let q = MeshQuery::new(&cube(lo, hi));
    let mut rng = Rng(77);
    for _ in 0..2000 {
        let p = DVec3::splat(-2.0) + DVec3::new(5.0, 6.0, 7.0) * rng.v();
        let inside = p.cmpgt(lo).all() && p.cmplt(hi).all();
        let want = if inside {
            (p - lo).min(hi - p).min_element()
        } else {
            (p - p.clamp(lo, hi)).length()
        };
        assert!((q.distance(p) - want).abs() <= 1e-12 * (1.0 + want), "p={p:?}");
        assert_eq!(q.signed_distance(p) < 0.0, inside && want > 0.0);
    }
}

#[test]
fn rays_against_a_plane() {
    // Square [-10,10]² in z = 0.5 as two triangles; rays aimed at |x|,|y| < 9 hit at the
    // analytic t = (0.5 − o.z)/d.z, from both sides.
    let s = 10.0;
    let m = TriMesh::new(
        vec![DVec3::new(-s, -s, 0.5), DVec3::new(s, -s, 0.5), DVec3::new(s, s, 0.5), DVec3::new(-s, s, 0.5)],
        vec![[0, 1, 2], [0, 2, 3]],
    );
    let q = MeshQuery::new(&m);
    let mut rng = Rng(5);
    for _ in 0..1000 {
        let o = DVec3::new(20.0 * rng.f() - 10.0, 20.0 * rng.f() - 10.0, 10.0 * rng.f() - 5.0);
        let target = DVec3::new(18.0 * rng.f() - 9.0, 18.0 * rng.f() - 9.0, 0.5);
        let d = (target - o) * (0.5 + rng.f());
        let t = (0.5 - o.z) / d.z;
        let hit = q.ray_hit(o, d, f64::INFINITY).expect("ray aimed at the plane hits");
        assert!((hit.t - t).abs() <= 1e-12 * t.abs().max(1.0));
        assert!((hit.point - target).length() < 1e-9);
        assert!((hit.point.z - 0.5).abs() < 1e-12);
        assert!(q.ray_hit(o, -d, f64::INFINITY).is_none(), "ray pointing away");
        assert!(q.ray_hit(o, d, 0.999 * t).is_none(), "t_max before the plane");
        assert!(q.segment_intersects(o, o + d * 1.001 * t));
        assert!(!q.segment_intersects(o, o + d * 0.999 * t));
    }
    // Parallel to the plane: no hit.
    assert!(q.ray_hit(DVec3::new(0.0, 0.0, 1.0), DVec3::X, f64::INFINITY).is_none());
}

#[test]
fn rays_against_a_cube() {
    let (lo, hi) = (DVec3::new(-1.0, -1.0, -1.0), DVec3::new(1.0, 2.0, 0.5));
    let q = MeshQuery::new(&cube(lo, hi));
    let mut rng = Rng(6);
    let mut hits = 0;
    for _ in 0..3000 {
        let o = DVec3::splat(-4.0) + 8.0 * rng.v();
        let d = if rng.f() < 0.5 { rng.dir() } else { (lo + (hi - lo) * rng.v() - o).normalize() };
        // Slab method: first t > 0 on the boundary.
        let t0 = (lo - o) / d;
        let t1 = (hi - o) / d;
        let tn = t0.min(t1).max_element();
        let tf = t0.max(t1).min_element();
        let want = if tn <= tf && tf > 0.0 { Some(if tn > 0.0 { tn } else { tf }) } else { None };
        let got = q.ray_hit(o, d, f64::INFINITY);
        match (want, got) {
            (None, None) => {}
            (Some(t), Some(h)) => {
                hits += 1;
                assert!((h.t - t).abs() <= 1e-9 * t.max(1.0), "t {} vs {t}", h.t);
            }
            // Grazing rays (|tn − tf| tiny) may go either way.
            (w, g) => assert!((tf - tn).abs() < 1e-9, "o={o:?} d={d:?}: want {w:?} got {g:?}"),
        }
    }
    assert!(hits > 1000, "{hits}");
}

#[test]
fn cube_box_queries() {
    let (lo, hi) = (DVec3::ZERO, DVec3::ONE);
    let q = MeshQuery::new(&cube(lo, hi));
    // A box strictly inside touches nothing; one around everything touches all 12 faces.
    assert!(q.triangles_intersecting_box(DVec3::splat(0.1), DVec3::splat(0.9)).is_empty());
    assert!(!q.box_intersects_surface(DVec3::splat(0.1), DVec3::splat(0.9)));
    let mut all = q.triangles_intersecting_box(DVec3::splat(-1.0), DVec3::splat(2.0));
    all.sort_unstable();
    assert_eq!(all, (0..12).collect::<Vec<u32>>());
    // A small box around the centre of the z = 1 face (on its diagonal): exactly its 2 triangles.
    let c = DVec3::new(0.5, 0.5, 1.0);
    let mut f = q.triangles_intersecting_box(c - 0.01, c + 0.01);
    f.sort_unstable();
    assert_eq!(f, vec![2, 3]);
    // Box beside the cube, not touching.
    assert!(!q.box_intersects_surface(DVec3::new(1.01, 0.0, 0.0), DVec3::new(2.0, 1.0, 1.0)));
    // Touching a face exactly counts (closed sets).
    assert!(q.box_intersects_surface(DVec3::new(1.0, 0.2, 0.2), DVec3::new(2.0, 0.8, 0.8)));
}

/// Sutherland–Hodgman: the triangle clipped to the box; empty iff they do not overlap.
fn clip_to_box(tri: [DVec3; 3], lo: DVec3, hi: DVec3) -> Vec<DVec3> {
    let mut poly: Vec<DVec3> = tri.to_vec();
    for axis in 0..3 {
        for (bound, keep_below) in [(lo[axis], false), (hi[axis], true)] {
            let inside = |p: &DVec3| if keep_below { p[axis] <= bound } else { p[axis] >= bound };
            let mut out = Vec::new();
            for i in 0..poly.len() {
                let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
                if inside(&a) {
                    out.push(a);
                }
                if inside(&a) != inside(&b) {
                    let t = (bound - a[axis]) / (b[axis] - a[axis]);
                    out.push(a + (b - a) * t);
                }
            }
            poly = out;
            if poly.is_empty() {
                return poly;
            }
        }
    }
    poly
}

#[test]
fn tri_box_overlap_agrees_with_clipping() {
    use cagelab_mesh::query::tri_box_overlap;
    let mut rng = Rng(31);
    let (mut hit, mut miss) = (0, 0);
    for i in 0..20000 {
        let c = rng.v();
        let h = DVec3::new(0.05 + 0.2 * rng.f(), 0.05 + 0.2 * rng.f(), 0.05 + 0.2 * rng.f());
        let mut tri = [rng.v() * 1.6 - 0.3, rng.v() * 1.6 - 0.3, rng.v() * 1.6 - 0.3];
        if i % 5 == 0 {
            tri[2] = tri[0].lerp(tri[1], rng.f()); // degenerate: a segment
        }
        let got = tri_box_overlap(c, h, tri[0], tri[1], tri[2]);
        let clipped = clip_to_box(tri, c - h, c + h);
        // Clipping is exact up to rounding at touching contacts: skip near-ties by shrinking and
        // growing the box a little.
        let inner = !clip_to_box(tri, c - h * 0.999, c + h * 0.999).is_empty();
        let outer = !clip_to_box(tri, c - h * 1.001, c + h * 1.001).is_empty();
        if inner {
            assert!(got, "overlap missed: {tri:?} box {c:?} ± {h:?}");
        }
        if !outer {
            assert!(!got, "false overlap: {tri:?} box {c:?} ± {h:?}");
        }
        if clipped.is_empty() { miss += 1 } else { hit += 1 }
    }
    assert!(hit > 2000 && miss > 2000, "hit {hit} miss {miss}");
}
