//! Exact triangle tests: hand-made touching, coplanar-overlapping and near-degenerate pairs, and
//! random small-integer triangles (many coplanar / touching cases) against an independent exact
//! separating-axis test in i128 arithmetic.

use cagelab_cage::intersect::{adjacent_triangles_meet, segment_meets_triangle, segments_meet, triangles_meet};
use glam::DVec3;

fn v(x: f64, y: f64, z: f64) -> DVec3 {
    DVec3::new(x, y, z)
}

fn both(t: [DVec3; 3], s: [DVec3; 3]) -> bool {
    let a = triangles_meet(t, s);
    let b = triangles_meet(s, t);
    assert_eq!(a, b, "triangles_meet must be symmetric: {t:?} {s:?}");
    // Corner order and orientation must not matter either.
    assert_eq!(a, triangles_meet([t[1], t[2], t[0]], [s[2], s[1], s[0]]));
    a
}

const T: [DVec3; 3] = [DVec3::new(0.0, 0.0, 0.0), DVec3::new(1.0, 0.0, 0.0), DVec3::new(0.0, 1.0, 0.0)];

#[test]
fn crossing_and_separated() {
    // A vertical triangle piercing T.
    assert!(both(T, [v(0.2, 0.2, -1.0), v(0.3, 0.2, 1.0), v(0.25, 0.3, 1.0)]));
    // The same lifted above T.
    assert!(!both(T, [v(0.2, 0.2, 0.1), v(0.3, 0.2, 1.0), v(0.25, 0.3, 1.0)]));
    // Parallel planes, one ulp apart.
    let z = f64::MIN_POSITIVE;
    assert!(!both(T, [v(0.0, 0.0, z), v(1.0, 0.0, z), v(0.0, 1.0, z)]));
}

#[test]
fn touching_counts() {
    // A vertex of s on the interior of T.
    assert!(both(T, [v(0.25, 0.25, 0.0), v(0.3, 0.2, 1.0), v(0.2, 0.3, 1.0)]));
    // ... 1e-200 above it: apart (exact down to where products would underflow).
    let e = 1e-200;
    assert!(!both(T, [v(0.25, 0.25, e), v(0.3, 0.2, 1.0), v(0.2, 0.3, 1.0)]));
    // A vertex of s on an edge of T (the hypotenuse x + y = 1 at (0.5, 0.5)).
    assert!(both(T, [v(0.5, 0.5, 0.0), v(0.6, 0.6, 1.0), v(0.7, 0.5, 1.0)]));
    // ... nudged outward by one ulp in x.
    assert!(!both(T, [v(0.5f64.next_up(), 0.5, 0.0), v(0.6, 0.6, 1.0), v(0.7, 0.5, 1.0)]));
    // Edge against edge, crossing at one point, non-coplanar.
    assert!(both(T, [v(0.5, -0.5, 0.0), v(0.5, 0.5, 0.0), v(0.5, 0.0, 1.0)]));
    // Vertex on vertex.
    assert!(both(T, [v(1.0, 0.0, 0.0), v(2.0, 0.0, 1.0), v(2.0, 1.0, 1.0)]));
    // A point exactly on the plane x + y + z = 1 (binary fractions), touching the big triangle.
    let big = [v(1.0, 0.0, 0.0), v(0.0, 1.0, 0.0), v(0.0, 0.0, 1.0)];
    let p = v(0.5, 0.25, 0.25);
    assert!(segment_meets_triangle(p, p + v(1.0, 1.0, 1.0), big[0], big[1], big[2]));
    let p_out = v(0.5f64.next_up(), 0.25, 0.25);
    assert!(!segment_meets_triangle(p_out, p_out + v(1.0, 1.0, 1.0), big[0], big[1], big[2]));
}

#[test]
fn coplanar_pairs() {
    // Overlapping.
    assert!(both(T, [v(0.5, 0.1, 0.0), v(1.5, 0.1, 0.0), v(0.5, 1.1, 0.0)]));
    // One inside the other (no edge crossings at all).
    assert!(both(T, [v(0.1, 0.1, 0.0), v(0.2, 0.1, 0.0), v(0.1, 0.2, 0.0)]));
    // Disjoint, across the hypotenuse.
    assert!(!both(T, [v(0.6, 0.6, 0.0), v(1.0, 1.0, 0.0), v(0.6, 1.0, 0.0)]));
    // Touching at a point of the hypotenuse only.
    assert!(both(T, [v(0.5, 0.5, 0.0), v(1.0, 1.0, 0.0), v(0.6, 1.0, 0.0)]));
    // Sharing a full edge (as geometry, not as indices): they meet.
    assert!(both(T, [v(1.0, 0.0, 0.0), v(0.0, 1.0, 0.0), v(1.0, 1.0, 0.0)]));
    // Coplanar collinear segments (degenerate triangles) overlapping / disjoint.
    assert!(segments_meet(v(0.0, 0.0, 0.0), v(1.0, 1.0, 1.0), v(0.5, 0.5, 0.5), v(2.0, 2.0, 2.0)));
    assert!(!segments_meet(v(0.0, 0.0, 0.0), v(1.0, 1.0, 1.0), v(1.5, 1.5, 1.5), v(2.0, 2.0, 2.0)));
    // Collinear along a coordinate axis (every projection but one collapses them).
    assert!(!segments_meet(v(0.0, 0.0, 0.0), v(0.0, 0.0, 1.0), v(0.0, 0.0, 2.0), v(0.0, 0.0, 3.0)));
    assert!(segments_meet(v(0.0, 0.0, 0.0), v(0.0, 0.0, 1.0), v(0.0, 0.0, 1.0), v(0.0, 0.0, 3.0)));
}

#[test]
fn near_degenerate() {
    // A sliver 1e-12 high, pierced exactly through its thin middle and just beside it.
    let s = [v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(0.5, 1e-12, 0.0)];
    assert!(segment_meets_triangle(v(0.5, 0.5e-12, -1.0), v(0.5, 0.5e-12, 1.0), s[0], s[1], s[2]));
    assert!(!segment_meets_triangle(v(0.5, 1.1e-12, -1.0), v(0.5, 1.1e-12, 1.0), s[0], s[1], s[2]));
    // A fully collinear "triangle" crossing T, and one beside it.
    assert!(both(T, [v(0.2, 0.2, -1.0), v(0.2, 0.2, 0.0), v(0.2, 0.2, 1.0)]));
    assert!(!both(T, [v(0.6, 0.6, -1.0), v(0.6, 0.6, 0.0), v(0.6, 0.6, 1.0)]));
    // Huge and tiny coordinates together.
    let k = 1e12;
    let big = [v(-k, -k, 0.0), v(k, -k, 0.0), v(0.0, k, 0.0)];
    assert!(both(big, [v(1e-9, 1e-9, -1e-20), v(2e-9, 1e-9, 1e-20), v(1e-9, 2e-9, 1e-20)]));
    assert!(!both(big, [v(1e-9, 1e-9, 1e-300), v(2e-9, 1e-9, 1e-20), v(1e-9, 2e-9, 1e-20)]));
}

#[test]
fn adjacent_pairs() {
    let (a, b, c, d) = (v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(0.0, 1.0, 0.0), v(1.0, 1.0, 0.5));
    // Shared edge b-c, bent: only the edge.
    assert!(!adjacent_triangles_meet([0, 1, 2], [a, b, c], [2, 1, 3], [c, b, d]));
    // Shared edge, coplanar, opposite sides (a flat quad): only the edge.
    let d_flat = v(1.0, 1.0, 0.0);
    assert!(!adjacent_triangles_meet([0, 1, 2], [a, b, c], [2, 1, 3], [c, b, d_flat]));
    // Shared edge, coplanar, same side (folded over): overlap.
    let d_fold = v(0.2, 0.2, 0.0);
    assert!(adjacent_triangles_meet([0, 1, 2], [a, b, c], [2, 1, 3], [c, b, d_fold]));
    // Shared vertex a only, apart elsewhere.
    let (e, f) = (v(-1.0, 0.0, 0.2), v(0.0, -1.0, 0.3));
    assert!(!adjacent_triangles_meet([0, 1, 2], [a, b, c], [0, 4, 5], [a, e, f]));
    // Shared vertex a, s's far edge pierces T.
    let (e, f) = (v(0.3, 0.3, -1.0), v(0.3, 0.3, 1.0));
    assert!(adjacent_triangles_meet([0, 1, 2], [a, b, c], [0, 4, 5], [a, e, f]));
    // Shared vertex a, coplanar, s inside T's angle: overlap near a.
    let (e, f) = (v(0.2, 0.1, 0.0), v(0.1, 0.2, 0.0));
    assert!(adjacent_triangles_meet([0, 1, 2], [a, b, c], [0, 4, 5], [a, e, f]));
    // Shared vertex a, coplanar, s in the opposite quadrant: only a.
    let (e, f) = (v(-0.2, -0.1, 0.0), v(-0.1, -0.2, 0.0));
    assert!(!adjacent_triangles_meet([0, 1, 2], [a, b, c], [0, 4, 5], [a, e, f]));
    // Shared vertex a, s's edge from a runs along T's edge ab: they share a segment.
    let (e, f) = (v(0.5, 0.0, 0.0), v(0.5, -0.5, 1.0));
    assert!(adjacent_triangles_meet([0, 1, 2], [a, b, c], [0, 4, 5], [a, e, f]));
    // Duplicate face.
    assert!(adjacent_triangles_meet([0, 1, 2], [a, b, c], [2, 0, 1], [c, a, b]));
}

// ---- independent reference: separating axis theorem in exact integers ----

type I3 = [i128; 3];

fn sub(a: I3, b: I3) -> I3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn cross(a: I3, b: I3) -> I3 {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
fn dot(a: I3, b: I3) -> i128 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Closed triangles (possibly degenerate) meet iff no candidate axis separates them strictly:
/// both normals, the 9 edge×edge directions, and each normal × own edges (in-plane normals,
/// needed when coplanar); for degenerate triangles, edge × each coordinate axis as well.
fn sat_meet(t: [I3; 3], s: [I3; 3]) -> bool {
    let et = [sub(t[1], t[0]), sub(t[2], t[1]), sub(t[0], t[2])];
    let es = [sub(s[1], s[0]), sub(s[2], s[1]), sub(s[0], s[2])];
    let nt = cross(et[0], et[1]);
    let ns = cross(es[0], es[1]);
    let mut axes = vec![nt, ns];
    for a in et {
        for b in es {
            axes.push(cross(a, b));
        }
        axes.push(cross(nt, a));
        axes.push(cross(ns, a));
        for k in 0..3 {
            let mut u = [0; 3];
            u[k] = 1;
            axes.push(cross(a, u));
        }
    }
    for b in es {
        axes.push(cross(nt, b));
        axes.push(cross(ns, b));
        for k in 0..3 {
            let mut u = [0; 3];
            u[k] = 1;
            axes.push(cross(b, u));
        }
    }
    for k in 0..3 {
        let mut u = [0; 3];
        u[k] = 1;
        axes.push(u);
    }
    for ax in axes {
        if ax == [0, 0, 0] {
            continue;
        }
        let pt: Vec<i128> = t.iter().map(|p| dot(*p, ax)).collect();
        let ps: Vec<i128> = s.iter().map(|p| dot(*p, ax)).collect();
        let (t0, t1) = (*pt.iter().min().unwrap(), *pt.iter().max().unwrap());
        let (s0, s1) = (*ps.iter().min().unwrap(), *ps.iter().max().unwrap());
        if t1 < s0 || s1 < t0 {
            return false;
        }
    }
    true
}

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn int(&mut self, n: i64) -> i64 {
        (self.next() % (2 * n as u64 + 1)) as i64 - n
    }
}

#[test]
fn random_integer_triangles_match_exact_sat() {
    let mut rng = Rng(0x1234_5678_9abc_def1);
    let (mut meet, mut apart, mut coplanar) = (0, 0, 0);
    for round in 0..60_000 {
        // Small coordinates make many coincidences; a flat z = 0 batch makes coplanar pairs.
        let n = if round % 3 == 0 { 2 } else { 4 };
        let flat = round % 4 == 0;
        let mut pt = || [rng.int(n), rng.int(n), if flat { 0 } else { rng.int(n) }];
        let t: [[i64; 3]; 3] = [pt(), pt(), pt()];
        let s: [[i64; 3]; 3] = [pt(), pt(), pt()];
        let ti = t.map(|p| p.map(|x| x as i128));
        let si = s.map(|p| p.map(|x| x as i128));
        // The SAT axis set is complete for non-degenerate triangles; skip degenerate ones here
        // (segments are covered by the hand-made tests).
        if cross(sub(ti[1], ti[0]), sub(ti[2], ti[0])) == [0, 0, 0] || cross(sub(si[1], si[0]), sub(si[2], si[0])) == [0, 0, 0] {
            continue;
        }
        // An exact power-of-two scale and a binary offset: fractional inputs, same answer.
        let f = |p: [i64; 3]| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64) * (1.0 / 1024.0) + DVec3::splat(1.5);
        let want = sat_meet(ti, si);
        let got = triangles_meet(t.map(f), s.map(f));
        assert_eq!(got, want, "t = {t:?}, s = {s:?}");
        if flat {
            coplanar += 1;
        }
        if want {
            meet += 1;
        } else {
            apart += 1;
        }
    }
    println!("random pairs: {meet} meet, {apart} apart, {coplanar} coplanar");
    assert!(meet > 5000 && apart > 5000 && coplanar > 5000);
}
