//! Analytic closed shapes: a capped cylinder and a torus (outward, closed, manifold).

use cagelab_mesh::TriMesh;
use glam::DVec3;
use std::f64::consts::TAU;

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

/// Torus about z: major radius `big_r` (centre circle in the xy plane), minor radius `r`,
/// `nu` segments around z and `nv` around the tube. Genus 1; V: nu·nv, F: 2·nu·nv.
pub fn torus(big_r: f64, r: f64, nu: usize, nv: usize) -> TriMesh {
    let mut v = Vec::with_capacity(nu * nv);
    for i in 0..nu {
        let u = TAU * i as f64 / nu as f64;
        for j in 0..nv {
            let w = TAU * j as f64 / nv as f64;
            let rr = big_r + r * w.cos();
            v.push(DVec3::new(rr * u.cos(), rr * u.sin(), r * w.sin()));
        }
    }
    let id = |i: usize, j: usize| ((i % nu) * nv + j % nv) as u32;
    let mut f = Vec::with_capacity(2 * nu * nv);
    for i in 0..nu {
        for j in 0..nv {
            f.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            f.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    TriMesh::new(v, f)
}

#[cfg(test)]
mod tests {
    use super::*;
    use cagelab_mesh::topology::analyze;

    #[test]
    fn cylinder_and_torus_are_closed_outward_with_their_genus() {
        let c = cylinder(1.0, 4.0, 32, 8);
        let t = analyze(&c);
        assert!(t.closed && t.manifold && t.oriented && t.genus == Some(0));
        let vol = std::f64::consts::PI * 4.0 * (32.0 * (TAU / 32.0).sin() / (2.0 * std::f64::consts::PI));
        assert!((c.signed_volume() - vol).abs() < 1e-9, "{} vs {vol}", c.signed_volume());
        let tor = torus(3.0, 1.0, 48, 24);
        let t = analyze(&tor);
        assert!(t.closed && t.manifold && t.oriented && t.genus == Some(1));
        assert!(tor.signed_volume() > 0.0);
    }
}
