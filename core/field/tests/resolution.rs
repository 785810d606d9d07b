//! Resolution adapts to the local radius of the part: every skeleton node of the shared rigs and
//! of a synthetic body with a thin tail gets ≥ 3 cells across its local radius (half the
//! narrowest chord through it in its cross-section, `embed::section_radius`), and lines from
//! the thin tail's bone reach the tail's own skin.
mod common;

use cagelab_field::{cross_section, Field, FieldOptions, TraceStatus};
use cagelab_mesh::{DVec3, TriMesh};
use cagelab_skeleton::Skeleton;

fn report(name: &str, field: &Field) -> (f64, f64) {
    let mut rows = common::cells_across(field);
    rows.sort_by(|a, b| a.2.total_cmp(&b.2));
    let (min, med) = (rows[0].2, rows[rows.len() / 2].2);
    let st = field.stats();
    println!(
        "{name}: {} nodes, cells across local radius min {min:.2} (node {}, r {:.4}) median {med:.2}; \
         unknowns {} + {} in {} patches, CG {} + {} it, Schwarz {} it",
        rows.len(),
        rows[0].0,
        rows[0].1,
        st.unknowns,
        st.patch_unknowns,
        st.patches,
        st.cg_iterations,
        st.patch_iterations,
        st.schwarz_iterations
    );
    (min, med)
}

#[test]
fn shared_rigs_get_three_cells_across_every_node() {
    for name in common::MODELS {
        let Some((mesh, skel)) = common::load_model(name) else { return };
        let field = Field::build(&mesh, &skel, &FieldOptions::default(), &mut |_| {}).unwrap();
        let (min, _) = report(name, &field);
        assert!(min >= 3.0, "{name}: only {min:.2} cells across the local radius");
        let st = field.stats();
        assert!(st.unknowns + st.patch_unknowns <= 600_000, "{name}: {} unknowns", st.unknowns + st.patch_unknowns);
    }
}

/// Surface of revolution about x: a unit sphere at the origin with a tail of radius `rt` from
/// the sphere to x = `x1`, closed by poles; `n` sides.
fn sphere_with_tail(rt: f64, x1: f64, n: usize) -> TriMesh {
    let phi0 = rt.asin(); // the sphere meets the tail where sin φ = rt (φ from +x)
    let x0 = phi0.cos();
    let mut rings: Vec<(f64, f64)> = Vec::new(); // (x, radius), from x = -1 to x1
    let m = 64;
    for k in 1..m {
        let phi = std::f64::consts::PI - (std::f64::consts::PI - phi0) * k as f64 / (m - 1) as f64;
        rings.push((phi.cos(), phi.sin()));
    }
    let steps = ((x1 - x0) / (rt * 0.5)).ceil() as usize;
    for k in 1..=steps {
        rings.push((x0 + (x1 - x0) * k as f64 / steps as f64, rt));
    }
    let mut v = vec![DVec3::new(-1.0, 0.0, 0.0)];
    for &(x, r) in &rings {
        for i in 0..n {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            v.push(DVec3::new(x, r * a.cos(), r * a.sin()));
        }
    }
    v.push(DVec3::new(x1, 0.0, 0.0));
    let id = |k: usize, i: usize| (1 + k * n + i % n) as u32;
    let last = (v.len() - 1) as u32;
    let mut f = Vec::new();
    for i in 0..n {
        f.push([0, id(0, i + 1), id(0, i)]);
        f.push([last, id(rings.len() - 1, i), id(rings.len() - 1, i + 1)]);
    }
    for k in 0..rings.len() - 1 {
        for i in 0..n {
            f.push([id(k, i), id(k, i + 1), id(k + 1, i + 1)]);
            f.push([id(k, i), id(k + 1, i + 1), id(k + 1, i)]);
        }
    }
    TriMesh::new(v, f)
}

/// (traces from tail nodes, reached, hits on the tail's own skin) for seeds at every skeleton
/// node inside the tail (x ∈ [1.15, x1 − 0.1]).
fn tail_lines(field: &Field, rt: f64, x1: f64) -> (usize, usize, usize) {
    let s = field.skeleton();
    let (mut n, mut reached, mut own) = (0, 0, 0);
    for i in 0..s.nodes.len() {
        let p = s.nodes[i];
        if !(p.x >= 1.15 && p.x <= x1 - 0.1) {
            continue;
        }
        for t in cross_section::sample(field, s, i, 0.2, 20).unwrap() {
            n += 1;
            if t.status == TraceStatus::Reached {
                reached += 1;
                let radial = DVec3::new(0.0, t.hit.y, t.hit.z).length();
                if t.hit.x > 1.0 && (radial - rt).abs() <= 0.05 * rt {
                    own += 1;
                }
            }
        }
    }
    (n, reached, own)
}

#[test]
fn thin_tail_is_refined_and_its_lines_reach_its_own_skin() {
    let (rt, x1) = (1.0 / 20.0, 1.6);
    let mesh = sphere_with_tail(rt, x1, 48);
    assert!(mesh.signed_volume() > 4.0, "{}", mesh.signed_volume());
    // A spine through the body and a bone along the tail.
    let skel = Skeleton::new(
        vec![DVec3::new(-0.6, 0.0, 0.0), DVec3::new(0.0, 0.0, 0.0), DVec3::new(0.6, 0.0, 0.0), DVec3::new(x1 - 0.05, 0.0, 0.0)],
        vec![[0, 1], [1, 2], [2, 3]],
    );
    let uniform = Field::build(&mesh, &skel, &FieldOptions { refine: false, ..Default::default() }, &mut |_| {}).unwrap();
    let (umin, _) = report("tail, uniform grid", &uniform);
    let (n, r, o) = tail_lines(&uniform, rt, x1);
    println!("tail, uniform grid: {n} lines from the tail: reached {r}, own skin {o}");
    let field = Field::build(&mesh, &skel, &FieldOptions::default(), &mut |_| {}).unwrap();
    let (min, _) = report("tail, refined", &field);
    let (n, r, o) = tail_lines(&field, rt, x1);
    println!("tail, refined: {n} lines from the tail: reached {r}, own skin {o}");
    assert!(umin < 3.0, "the uniform grid already resolves the tail ({umin:.2} cells)");
    assert!(min >= 3.0, "only {min:.2} cells across the tail");
    assert!(n >= 100);
    assert!(r as f64 >= 0.99 * n as f64, "reached {r} of {n}");
    assert!(o as f64 >= 0.99 * n as f64, "own skin {o} of {n}");
}

/// Max |f − f_exact| over points of tail cross-sections (x ∈ [1.2, 1.4], r ∈ [0.6, 0.8]·rt) with
/// f_exact = ln(r/ρ)/ln(rt/ρ), the long-cylinder solution for a tube of radius ρ on the axis.
fn tail_error(field: &Field, rt: f64, rho: f64) -> f64 {
    let mut worst = 0.0f64;
    for xi in 0..5 {
        for ri in 0..3 {
            for k in 0..12 {
                let (x, r) = (1.2 + 0.05 * xi as f64, rt * (0.6 + 0.1 * ri as f64));
                let a = std::f64::consts::TAU * k as f64 / 12.0 + 0.1;
                let p = DVec3::new(x, r * a.cos(), r * a.sin());
                let exact = (r / rho).ln() / (rt / rho).ln();
                worst = worst.max((field.value(p) - exact).abs());
            }
        }
    }
    worst
}

#[test]
fn thin_tail_field_matches_the_cylinder_solution_only_when_refined() {
    let (rt, x1) = (1.0 / 20.0, 1.6);
    let mesh = sphere_with_tail(rt, x1, 48);
    let skel = Skeleton::new(vec![DVec3::new(0.0, 0.0, 0.0), DVec3::new(x1 - 0.05, 0.0, 0.0)], vec![[0, 1]]);
    // A fixed tube radius (0.4·rt), the same on the coarse grid and in the patch.
    let rho = 0.4 * rt;
    let o = FieldOptions { tube_radius: Some(rho), ..Default::default() };
    let uniform = Field::build(&mesh, &skel, &FieldOptions { refine: false, ..o.clone() }, &mut |_| {}).unwrap();
    let refined = Field::build(&mesh, &skel, &o, &mut |_| {}).unwrap();
    let (eu, er) = (tail_error(&uniform, rt, rho), tail_error(&refined, rt, rho));
    println!(
        "tail log solution: max error uniform (h {:.4}, {:.2} cells across) {eu:.3e}, refined (h_fine {:.4}, {:.2} cells) {er:.3e}",
        uniform.stats().h,
        uniform.stats().min_cells_across,
        refined.stats().h_fine,
        refined.stats().min_cells_across
    );
    assert!(er < 0.05, "refined error {er}");
    assert!(er < 0.5 * eu, "refinement did not help: {er} vs {eu}");
}
