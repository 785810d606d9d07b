//! The pseudo-normal side test ([`cagelab_cage::side`]) against plain solid-angle winding
//! numbers, on the shared beast and ogre cages (closed, no self-intersections) at points spread
//! through their box and at points very close to their faces, edges and vertices.

mod common;

use cagelab_cage::side::Sides;
use cagelab_coords::Cage;
use cagelab_mesh::query::MeshQuery;
use cagelab_mesh::DVec3;

#[test]
fn pseudo_normal_side_agrees_with_the_winding_number() {
    for name in ["beast_cage", "ogre_cage"] {
        let cage = Cage::read_path(format!("{}/cages/{name}.obj", common::DATA)).unwrap();
        let tm = cage.trimesh();
        let q = MeshQuery::new(&tm);
        let sides = Sides::new(&tm);
        let tris: Vec<[DVec3; 3]> = tm.triangles.iter().map(|t| t.map(|i| tm.positions[i as usize])).collect();
        let (lo, hi) = tm.positions.iter().fold((DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)), |(l, h), p| (l.min(*p), h.max(*p)));
        let diag = (hi - lo).length();
        // A fixed LCG: the same points every run.
        let mut s = 0x2545_f491_4f6c_dd1du64;
        let mut rnd = || {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut points = Vec::new();
        for _ in 0..3000 {
            points.push(lo + (hi - lo) * DVec3::new(rnd(), rnd(), rnd()));
        }
        // Near faces, edges and vertices: a surface point (barycentric, sometimes on an edge or a
        // corner) moved off along a random direction by 1e-6…1e-2 of the diagonal.
        for k in 0..3000 {
            let t = tris[(rnd() * tris.len() as f64) as usize % tris.len()];
            let (mut u, mut v) = (rnd(), rnd());
            if u + v > 1.0 {
                (u, v) = (1.0 - u, 1.0 - v);
            }
            match k % 3 {
                1 => v = 0.0,
                2 => (u, v) = (0.0, 0.0),
                _ => {}
            }
            let p = t[0] + (t[1] - t[0]) * u + (t[2] - t[0]) * v;
            let d = DVec3::new(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5).normalize();
            points.push(p + d * diag * 10f64.powf(-6.0 + 4.0 * rnd()));
        }
        let (mut decided, mut agree) = (0, 0);
        for &p in &points {
            let cp = q.closest_point(p);
            if let Some(out) = sides.outside(&tm, p, &cp) {
                decided += 1;
                let inside = common::winding(&tris, p) > 0.5;
                if out != inside {
                    agree += 1;
                } else {
                    panic!("{name}: {p:?} at {:.2e} of the diagonal: side says outside = {out}", cp.distance / diag);
                }
            }
        }
        println!("{name}: {decided} of {} points decided, all agree", points.len());
        assert_eq!(agree, decided);
        assert!(decided >= points.len() * 99 / 100, "{name}: only {decided} decided");
    }
}
