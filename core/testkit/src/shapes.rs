//! Analytic test shapes: a capped cylinder, a torus, a capsule, a sphere with tapering
//! tentacles, and a bar through a thin wide plate. Each is one closed, manifold, outward-oriented
//! surface (no overlapping shells), so topology and geodesics on it are meaningful.

use cagelab_mesh::TriMesh;
use glam::DVec3;
use std::collections::HashMap;
use std::f64::consts::{FRAC_PI_2, TAU};

/// Closed cylinder along z: radius r, z in [-l/2, l/2], `n` sides, `rings` segments along z,
/// each cap a fan about its centre. V: n·(rings + 1) + 2, F: 2n·rings + 2n.
pub fn cylinder(r: f64, l: f64, n: usize, rings: usize) -> TriMesh {
    let mut v = Vec::new();
    let mut f = Vec::new();
    for k in 0..=rings {
        let z = -l / 2.0 + l * k as f64 / rings as f64;
        for i in 0..n {
            let a = TAU * i as f64 / n as f64;
            v.push(DVec3::new(r * a.cos(), r * a.sin(), z));
        }
    }
    let id = |k: usize, i: usize| (k * n + i % n) as u32;
    for k in 0..rings {
        for i in 0..n {
            f.push([id(k, i), id(k, i + 1), id(k + 1, i + 1)]);
            f.push([id(k, i), id(k + 1, i + 1), id(k + 1, i)]);
        }
    }
    let c0 = v.len() as u32;
    v.push(DVec3::new(0.0, 0.0, -l / 2.0));
    let c1 = v.len() as u32;
    v.push(DVec3::new(0.0, 0.0, l / 2.0));
    for i in 0..n {
        f.push([c0, id(0, i + 1), id(0, i)]);
        f.push([c1, id(rings, i), id(rings, i + 1)]);
    }
    TriMesh::new(v, f)
}

/// Torus around the z axis with major radius `big`, minor radius `small`; `nu` × `nv` quads.
/// Returns V: #V×3 (nu·nv), F: #F×3 (2·nu·nv), genus 1.
pub fn torus(big: f64, small: f64, nu: usize, nv: usize) -> TriMesh {
    let mut p = Vec::new();
    for i in 0..nu {
        for j in 0..nv {
            let (u, v) = (TAU * i as f64 / nu as f64, TAU * j as f64 / nv as f64);
            p.push(DVec3::new((big + small * v.cos()) * u.cos(), (big + small * v.cos()) * u.sin(), small * v.sin()));
        }
    }
    let id = |i: usize, j: usize| ((i % nu) * nv + (j % nv)) as u32;
    let mut t = Vec::new();
    for i in 0..nu {
        for j in 0..nv {
            t.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            t.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    TriMesh::new(p, t)
}

/// Capsule along z: a cylinder of radius `r` from z = −half to z = +half with hemispherical caps
/// (ends at z = ±(half + r)). `n` segments around, `rings` rings per cap, `rows` rows along the
/// cylinder. Returns V: #V×3, F: #F×3, genus 0.
pub fn capsule(half: f64, r: f64, n: usize, rings: usize, rows: usize) -> TriMesh {
    // profile from the south pole to the north pole: (z, radius)
    let mut prof = Vec::new();
    for k in 1..=rings {
        let a = -FRAC_PI_2 + FRAC_PI_2 * k as f64 / rings as f64;
        prof.push((-half + r * a.sin(), r * a.cos()));
    }
    for k in 1..rows {
        prof.push((-half + 2.0 * half * k as f64 / rows as f64, r));
    }
    for k in 0..rings {
        let a = FRAC_PI_2 * k as f64 / rings as f64;
        prof.push((half + r * a.sin(), r * a.cos()));
    }
    revolve(DVec3::new(0.0, 0.0, -half - r), DVec3::new(0.0, 0.0, half + r), &prof, n)
}

/// Surface of revolution around z: a south pole `s`, rings (z, radius) of `n` vertices, a north pole `e`.
fn revolve(s: DVec3, e: DVec3, prof: &[(f64, f64)], n: usize) -> TriMesh {
    let mut p = vec![s];
    for &(z, rad) in prof {
        for j in 0..n {
            let a = TAU * j as f64 / n as f64;
            p.push(DVec3::new(rad * a.cos(), rad * a.sin(), z));
        }
    }
    p.push(e);
    let top = (p.len() - 1) as u32;
    let id = |k: usize, j: usize| (1 + k * n + j % n) as u32;
    let mut t = Vec::new();
    for j in 0..n {
        t.push([0, id(0, j + 1), id(0, j)]);
    }
    for k in 0..prof.len() - 1 {
        for j in 0..n {
            t.push([id(k, j), id(k, j + 1), id(k + 1, j + 1)]);
            t.push([id(k, j), id(k + 1, j + 1), id(k + 1, j)]);
        }
    }
    let k = prof.len() - 1;
    for j in 0..n {
        t.push([id(k, j), id(k, j + 1), top]);
    }
    TriMesh::new(p, t)
}

/// A sphere with tentacles: see [`tentacles`].
pub struct Tentacles {
    pub mesh: TriMesh,
    /// The apex of each tentacle (on the skin), #T×3.
    pub tips: Vec<DVec3>,
    /// Radius of each tentacle's rounded end (the same for all: `tip_frac` × bbox diagonal).
    pub tip_radius: f64,
}

/// The unit sphere with 8 tentacles, one toward each cube corner, each 1.6 long and bent a little
/// sideways, tapering quadratically from radius 0.3 at the sphere to `tip_frac` × the bbox
/// diagonal at a hemispherical end. One closed manifold genus-0 surface (the tentacles are
/// extruded from holes cut in an icosphere), ~20k faces.
pub fn tentacles(tip_frac: f64) -> Tentacles {
    // the diagonal depends (slightly) on the tip radius: build twice
    let first = tentacles_with(0.025);
    let r_tip = tip_frac * first.mesh.bbox_diagonal();
    tentacles_with(r_tip)
}

fn tentacles_with(r_tip: f64) -> Tentacles {
    let sphere = crate::icosphere(4);
    let dirs: Vec<DVec3> = (0..8)
        .map(|k| {
            DVec3::new(
                if k & 1 == 0 { 1.0 } else { -1.0 },
                if k & 2 == 0 { 1.0 } else { -1.0 },
                if k & 4 == 0 { 1.0 } else { -1.0 },
            )
            .normalize()
        })
        .collect();
    let alpha = 0.3f64.asin(); // hole half-angle: base radius 0.3
    let cut: Vec<Option<usize>> = sphere
        .triangles
        .iter()
        .map(|t| {
            let c = (t.map(|i| sphere.positions[i as usize]).iter().sum::<DVec3>() / 3.0).normalize();
            dirs.iter().position(|d| c.dot(*d) > alpha.cos())
        })
        .collect();
    let mut pos = sphere.positions.clone();
    let mut tris: Vec<[u32; 3]> =
        sphere.triangles.iter().zip(&cut).filter(|(_, c)| c.is_none()).map(|(t, _)| *t).collect();
    // directed boundary edges a→b of the kept faces around each hole
    let mut directed: HashMap<(u32, u32), ()> = HashMap::new();
    for t in &tris {
        for k in 0..3 {
            directed.insert((t[k], t[(k + 1) % 3]), ());
        }
    }
    let mut tips = Vec::new();
    for (h, &d) in dirs.iter().enumerate() {
        // boundary edges of hole h: edges of kept faces whose reverse is an edge of a face of hole h
        let mut next: HashMap<u32, u32> = HashMap::new();
        for (t, c) in sphere.triangles.iter().zip(&cut) {
            if *c != Some(h) {
                continue;
            }
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                if directed.contains_key(&(b, a)) {
                    next.insert(b, a); // kept-face edge b→a
                }
            }
        }
        let start = *next.keys().min().unwrap();
        let mut lp = vec![start];
        while let Some(&n) = next.get(lp.last().unwrap()) {
            if n == start {
                break;
            }
            lp.push(n);
        }
        assert_eq!(lp.len(), next.len(), "hole {h}: one boundary loop");
        // frame around d and the angle of each loop vertex
        let u = d.any_orthonormal_vector();
        let w = d.cross(u);
        let ang: Vec<f64> = lp
            .iter()
            .map(|&i| {
                let p = pos[i as usize];
                p.dot(w).atan2(p.dot(u))
            })
            .collect();
        let len = 1.6;
        let bend = w * 0.25; // sideways offset at the end, quadratic in s
        let centre = |s: f64| d * (alpha.cos() + s) + bend * (s / len).powi(2);
        let tangent = |s: f64| (d + bend * (2.0 * s / (len * len))).normalize();
        let radius = |s: f64| r_tip + (0.3 - r_tip) * (1.0 - s / len).powi(2);
        let frame = |s: f64| {
            let t = tangent(s);
            let a = (u - t * u.dot(t)).normalize();
            (a, t.cross(a), t)
        };
        // rings: along the tube (spacing ≤ a third of the local radius, at most 0.04), then the cap
        let mut rings: Vec<(DVec3, f64, DVec3, DVec3)> = Vec::new();
        let mut s = 0.0;
        while s < len {
            s = (s + (radius(s) / 3.0).min(0.04)).min(len);
            let (a, b, _) = frame(s);
            rings.push((centre(s), radius(s), a, b));
        }
        let (a, b, t) = frame(len);
        for k in 1..6 {
            let phi = FRAC_PI_2 * k as f64 / 6.0;
            rings.push((centre(len) + t * (r_tip * phi.sin()), r_tip * phi.cos(), a, b));
        }
        let apex = centre(len) + t * r_tip;
        let m = lp.len();
        let mut prev: Vec<u32> = lp.clone();
        for &(c, r, a, b) in &rings {
            let first = pos.len() as u32;
            for &th in &ang {
                pos.push(c + (a * th.cos() + b * th.sin()) * r);
            }
            let cur: Vec<u32> = (0..m as u32).map(|j| first + j).collect();
            for j in 0..m {
                let (pa, pb) = (prev[j], prev[(j + 1) % m]);
                let (ca, cb) = (cur[j], cur[(j + 1) % m]);
                // the loop runs along kept-face edges pa→pb: the tube uses them reversed
                tris.push([pb, pa, ca]);
                tris.push([pb, ca, cb]);
            }
            prev = cur;
        }
        let top = pos.len() as u32;
        pos.push(apex);
        for j in 0..m {
            tris.push([prev[(j + 1) % m], prev[j], top]);
        }
        tips.push(apex);
    }
    Tentacles { mesh: TriMesh::new(pos, tris), tips, tip_radius: r_tip }
}

/// A bar through a thin wide plate: see [`bar_with_plate`].
pub struct BarWithPlate {
    pub mesh: TriMesh,
    /// The two bar ends (centres of the end faces), 2×3.
    pub ends: [DVec3; 2],
    /// The plate: x ∈ [x0, x1], |y|, |z| ≤ half width.
    pub plate_x: [f64; 2],
    pub plate_half: f64,
    pub bar_half: f64,
}

/// A bar 1.2 long along x with a square cross-section of side 0.14, through a square plate at its
/// middle whose thickness is 1/100 and whose width is 1/4 of the bbox diagonal (a flange, like
/// the flat base of a sculpture or a wing seen edge-on). A polycube: closed, manifold, genus 0.
pub fn bar_with_plate() -> BarWithPlate {
    let (len, b) = (1.2, 0.14);
    // diag² = len² + 2 w², w = diag / 4 → diag² (1 − 1/8) = len²
    let diag = len / (1.0f64 - 0.125).sqrt();
    let (w, t) = (diag / 4.0, diag / 100.0);
    let (x0, x1) = (0.5 * (len - t), 0.5 * (len + t));
    // a fine grid (cells ≈ 0.02), so the surface has vertices all over the plate
    let mut xs = crate::even(0.0, x0, 30);
    xs.extend(crate::even(x1, len, 30));
    let mut ys = crate::even(-0.5 * w, -0.5 * b, 8);
    ys.extend(crate::even(-0.5 * b, 0.5 * b, 7).into_iter().skip(1));
    ys.extend(crate::even(0.5 * b, 0.5 * w, 8).into_iter().skip(1));
    let mid = |a: &[f64], i: usize| 0.5 * (a[i] + a[i + 1]);
    let mesh = crate::polycube(&xs, &ys, &ys, |i, j, k| {
        let (x, y, z) = (mid(&xs, i), mid(&ys, j), mid(&ys, k));
        (x > x0 && x < x1) || (y.abs() < 0.5 * b && z.abs() < 0.5 * b)
    });
    BarWithPlate {
        mesh,
        ends: [DVec3::ZERO, DVec3::new(len, 0.0, 0.0)],
        plate_x: [x0, x1],
        plate_half: 0.5 * w,
        bar_half: 0.5 * b,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(m: &TriMesh, genus: i64, what: &str) {
        let t = cagelab_mesh::topology::analyze(m);
        assert!(t.closed && t.manifold && t.oriented && t.components == 1 && t.genus == Some(genus), "{what}: {t:?}");
        assert!(m.signed_volume() > 0.0, "{what}: outward");
    }

    #[test]
    fn cylinder_is_closed_outward_with_its_volume() {
        let c = cylinder(1.0, 4.0, 32, 8);
        check(&c, 0, "cylinder");
        let vol = std::f64::consts::PI * 4.0 * (32.0 * (TAU / 32.0).sin() / (2.0 * std::f64::consts::PI));
        assert!((c.signed_volume() - vol).abs() < 1e-9, "{} vs {vol}", c.signed_volume());
    }

    #[test]
    fn shapes_are_closed_manifolds() {
        check(&torus(1.0, 0.3, 64, 24), 1, "torus");
        let c = capsule(1.0, 0.25, 32, 8, 16);
        check(&c, 0, "capsule");
        // volume of a capsule: π r² 2h + 4/3 π r³ (the polygon is a bit smaller)
        let v = std::f64::consts::PI * (0.0625 * 2.0 + 4.0 / 3.0 * 0.25f64.powi(3));
        assert!(c.signed_volume() < v && c.signed_volume() > 0.97 * v);
        let t = tentacles(1.0 / 200.0);
        check(&t.mesh, 0, "tentacles");
        let d = t.mesh.bbox_diagonal();
        assert!(
            (t.tip_radius - d / 200.0).abs() < 1e-2 * t.tip_radius,
            "tip radius {} vs diag/200 {}",
            t.tip_radius,
            d / 200.0
        );
        assert_eq!(t.tips.len(), 8);
        let p = bar_with_plate();
        check(&p.mesh, 0, "bar with plate");
        let d = p.mesh.bbox_diagonal();
        assert!(
            ((p.plate_x[1] - p.plate_x[0]) / d - 0.01).abs() < 1e-9 && (2.0 * p.plate_half / d - 0.25).abs() < 1e-9
        );
    }
}
