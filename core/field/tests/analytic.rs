//! Analytic cases: a point skeleton in a sphere (annulus solution), an axis skeleton in a long
//! cylinder (log solution), radial integral lines, and convergence under refinement.
mod common;

use cagelab_field::{Field, FieldOptions, TraceStatus};
use cagelab_mesh::DVec3;
use cagelab_skeleton::Skeleton;

fn opts(h: f64) -> FieldOptions {
    FieldOptions { spacing: Some(h), max_unknowns: 2_000_000, ..Default::default() }
}

/// f of the annulus a < r < R with f(a) = 0, f(R) = 1.
fn annulus(r: f64, a: f64, big_r: f64) -> f64 {
    (1.0 / a - 1.0 / r) / (1.0 / a - 1.0 / big_r)
}

/// (max error over nodes with r ≥ R/4, max error over all nodes) vs the annulus solution with
/// a = the tube radius the field used.
fn sphere_errors(field: &Field) -> (f64, f64) {
    let a = field.stats().tube_radius;
    let (mut far, mut all) = (0.0f64, 0.0f64);
    for (p, v) in field.node_values() {
        let r = p.length();
        let e = (v - annulus(r, a, 1.0)).abs();
        all = all.max(e);
        if r >= 0.25 {
            far = far.max(e);
        }
    }
    (far, all)
}

fn fibonacci(n: usize) -> Vec<DVec3> {
    let g = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..n)
        .map(|i| {
            let y = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
            let r = (1.0 - y * y).sqrt();
            DVec3::new(r * (g * i as f64).cos(), y, r * (g * i as f64).sin())
        })
        .collect()
}

#[test]
fn sphere_point_source_matches_annulus_and_lines_are_radial() {
    let mesh = common::icosphere(DVec3::ZERO, 1.0, 5);
    let skel = Skeleton::new(vec![DVec3::new(0.013, -0.007, 0.004)], vec![]);
    // The analytic solution is centred at the skeleton point.
    let c = skel.nodes[0];
    let mesh = cagelab_mesh::TriMesh::new(mesh.positions.iter().map(|p| *p + c).collect(), mesh.triangles);
    // Default tube (ρ = 0.75h, sub-cell): report only; its effective radius differs from ρ by O(ρ).
    let coarse = Field::build(&mesh, &skel, &opts(1.0 / 20.0), &mut |_| {}).unwrap();
    let ac = coarse.stats().tube_radius;
    let ec = coarse.node_values().iter().map(|(p, v)| (v - annulus((*p - c).length(), ac, 1.0)).abs()).fold(0.0, f64::max);
    println!("sphere: default sub-cell tube a = {ac:.4}: max |f - f_exact| {ec:.2e}");
    assert!(ec < 0.15);
    // A resolved ball (3 cells) for the analytic comparison.
    let o = FieldOptions { tube_radius: Some(0.15), ..opts(1.0 / 20.0) };
    let field = Field::build(&mesh, &skel, &o, &mut |_| {}).unwrap();
    let st = field.stats();
    let a = st.tube_radius;
    let (mut far, mut all) = (0.0f64, 0.0f64);
    for (p, v) in field.node_values() {
        let r = (p - c).length();
        let e = (v - annulus(r, a, 1.0)).abs();
        all = all.max(e);
        if r >= 0.25 {
            far = far.max(e);
        }
    }
    println!(
        "sphere: h {:.4}, a = tube radius {:.4}, unknowns {}, CG {} it, residual {:.1e}; max |f - f_exact| {:.2e} (r >= R/4: {:.2e})",
        st.h, a, st.unknowns, st.cg_iterations, st.residual, all, far
    );
    assert!(st.residual <= 1e-8);
    assert!(far < 0.01, "far error {far}");
    assert!(all < 0.02, "max error {all}");

    let diag = mesh.bbox_diagonal();
    let mut worst = 0.0f64;
    let mut sum = 0.0;
    let dirs = fibonacci(60);
    for (k, d) in dirs.iter().enumerate() {
        let r0 = 0.2 + 0.6 * (k as f64 / dirs.len() as f64);
        let t = field.trace(c + *d * r0);
        assert_eq!(t.status, TraceStatus::Reached);
        let dist = field.mesh_query().distance(t.hit);
        assert!(dist <= 1e-6 * diag, "hit {dist} off the mesh");
        let ang = (t.hit - c).normalize().dot(*d).clamp(-1.0, 1.0).acos().to_degrees();
        worst = worst.max(ang);
        sum += ang;
    }
    println!("sphere: radial angle error of 60 lines: mean {:.3}°, max {:.3}°", sum / 60.0, worst);
    assert!(worst < 1.5, "angle error {worst}°");
}

#[test]
fn error_decreases_with_resolution() {
    let mesh = common::icosphere(DVec3::ZERO, 1.0, 5);
    let skel = Skeleton::new(vec![DVec3::ZERO], vec![]);
    let mut errs = Vec::new();
    for h in [1.0 / 8.0, 1.0 / 16.0, 1.0 / 32.0] {
        let o = FieldOptions { tube_radius: Some(0.25), ..opts(h) };
        let field = Field::build(&mesh, &skel, &o, &mut |_| {}).unwrap();
        assert!((field.stats().tube_radius - 0.25).abs() < 1e-12);
        let (_, all) = sphere_errors(&field);
        println!("convergence: h = 1/{:.0}: unknowns {:>7}, max error {:.3e}", 1.0 / h, field.stats().unknowns, all);
        errs.push(all);
    }
    for w in errs.windows(2) {
        println!("convergence: rate log2(e_h / e_h/2) = {:.2}", (w[0] / w[1]).log2());
        assert!(w[1] < w[0], "error did not decrease: {errs:?}");
    }
    assert!((errs[0] / errs[2]).log2() / 2.0 > 1.0, "less than first order: {errs:?}");
}

#[test]
fn cylinder_lines_radial_and_in_their_section() {
    let (r_cyl, len) = (1.0, 10.0);
    let mesh = common::cylinder(r_cyl, len, 96, 20);
    let skel = Skeleton::new(vec![DVec3::new(0.0, 0.0, -4.0), DVec3::new(0.0, 0.0, 4.0)], vec![[0, 1]]);
    let o = FieldOptions { tube_radius: Some(0.2), ..opts(0.1) };
    let field = Field::build(&mesh, &skel, &o, &mut |_| {}).unwrap();
    let st = field.stats();
    let a = st.tube_radius;
    let exact = |r: f64| (r / a).ln() / (r_cyl / a).ln();
    let mut err = 0.0f64;
    let mut n = 0;
    for (p, v) in field.node_values() {
        if p.z.abs() <= 1.0 + 1e-9 {
            let r = DVec3::new(p.x, p.y, 0.0).length();
            err = err.max((v - exact(r)).abs());
            n += 1;
        }
    }
    println!(
        "cylinder: h {:.3}, a {:.3}, unknowns {}, CG {} it; max |f - log solution| over {n} nodes with |z| <= 1: {err:.2e}",
        st.h, a, st.unknowns, st.cg_iterations
    );
    assert!(err < 0.015, "log-solution error {err}");
    let (mut worst_ang, mut worst_drift) = (0.0f64, 0.0f64);
    for zi in -2..=2 {
        for k in 0..24 {
            let th = std::f64::consts::TAU * k as f64 / 24.0 + 0.1;
            let d = DVec3::new(th.cos(), th.sin(), 0.0);
            let seed = d * 0.3 + DVec3::new(0.0, 0.0, zi as f64);
            let t = field.trace(seed);
            assert_eq!(t.status, TraceStatus::Reached);
            let radial = DVec3::new(t.hit.x, t.hit.y, 0.0).normalize();
            worst_ang = worst_ang.max(radial.dot(d).clamp(-1.0, 1.0).acos().to_degrees());
            worst_drift = worst_drift.max((t.hit.z - seed.z).abs() / r_cyl);
            assert!(field.mesh_query().distance(t.hit) <= 1e-6 * mesh.bbox_diagonal());
        }
    }
    println!("cylinder: 120 lines, max angle error {worst_ang:.3}°, max axial drift {worst_drift:.2e}·R");
    assert!(worst_ang < 1.0);
    assert!(worst_drift < 0.01);
}
