//! Harmonic coordinates: partition of unity, linear precision, the maximum principle, convergence
//! under grid refinement, and agreement with MVC where both are determined by linear precision.

mod common;
use cagelab_coords::harmonic::{harmonic_with, HarmonicOptions};
use cagelab_coords::{mvc, Cage};
use common::*;
use glam::DVec3;

fn opts(cells: usize) -> HarmonicOptions {
    HarmonicOptions { cells, max_unknowns: 400_000, tol: 1e-11, ..Default::default() }
}

fn uniform(cells: usize) -> HarmonicOptions {
    HarmonicOptions { refine: false, ..opts(cells) }
}

/// A box [−1, 1]³ with a thin square bar (half-width `w`) from x = 1 to x = 2.5: rings of 4 vertices
/// along x, quads between them and a quad at each end (14 quads, 16 vertices).
fn box_with_bar(w: f64) -> Cage {
    let rings = [(-1.0, 1.0), (1.0, 1.0), (1.0, w), (2.5, w)];
    let mut v = Vec::new();
    for &(x, r) in &rings {
        for (y, z) in [(-r, -r), (r, -r), (r, r), (-r, r)] {
            v.push(DVec3::new(x, y, z));
        }
    }
    let mut f: Vec<Vec<u32>> = vec![vec![0, 3, 2, 1], vec![12, 13, 14, 15]];
    for r in 0..3u32 {
        for j in 0..4u32 {
            let (a, b) = (r * 4 + j, r * 4 + (j + 1) % 4);
            f.push(vec![a, b, b + 4, a + 4]);
        }
    }
    let cage = Cage::new(v, f).unwrap();
    assert!(cage.signed_volume() > 0.0);
    cage
}

fn inside_box(rng: &mut Rng, n: usize, r: f64) -> Vec<DVec3> {
    (0..n).map(|_| DVec3::new(rng.range(-r, r), rng.range(-r, r), rng.range(-r, r))).collect()
}

#[test]
fn unity_linear_precision_and_maximum_principle() {
    let mut rng = Rng::new(51);
    // Jittered, and exactly axis-aligned (faces through grid lines, crossings at nodes, if unshifted).
    for jitter in [0.2, 0.0] {
        let cage = quad_cube(&mut rng, jitter);
        // Points up to the cage (the box [−0.78, 0.78]³ is inside whatever the jitter).
        let pts = inside_box(&mut rng, 400, 0.78);
        let (w, st) = harmonic_with(&cage, &pts, &opts(24), &mut |_| {}).unwrap();
        let nc = cage.num_vertices();
        let (e1, e2) = unity_and_precision(&w, nc, &cage.positions, &pts);
        let (lo, hi) = w.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
        eprintln!("harmonic 24 cells: {} unknowns, |Σh − 1| ≤ {e1:e}, |Σ h v − x| ≤ {e2:e}, h ∈ [{lo:e}, {hi}]", st.unknowns);
        // The embedded-boundary stencil, the ghost extrapolation and the fit are all exact for linear
        // functions: what is left is the CG tolerance and the f32 crossing distances.
        assert!(e1 < 1e-7 && e2 < 1e-6, "|Σh − 1| = {e1:e}, |Σ h v − x| = {e2:e}");
        assert_eq!(st.projected, 0);
        assert!(lo >= -1e-9 && hi <= 1.0 + 1e-9, "maximum principle: h ∈ [{lo:e}, {hi}]");
    }
}

#[test]
fn converges_under_refinement() {
    let mut rng = Rng::new(52);
    let cage = quad_cube(&mut rng, 0.2);
    let pts = inside_box(&mut rng, 40, 0.6);
    let nc = cage.num_vertices();
    let levels: Vec<Vec<f64>> = [12, 24, 48].iter().map(|&c| harmonic_with(&cage, &pts, &uniform(c), &mut |_| {}).unwrap().0).collect();
    let diff = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    let (d1, d2) = (diff(&levels[0], &levels[1]), diff(&levels[1], &levels[2]));
    let rate = (d1 / d2).log2();
    eprintln!("harmonic self-convergence: |h12 − h24| = {d1:e}, |h24 − h48| = {d2:e}, rate {rate:.2} (nc {nc})");
    assert!(rate > 1.0, "convergence rate {rate:.2} (differences {d1:e}, {d2:e})");
    assert!(d2 < 2e-2, "|h24 − h48| = {d2:e}");
}

#[test]
fn equals_mvc_on_a_tetrahedron() {
    // On a simplex, linear precision and partition of unity leave only the barycentric coordinates:
    // both are exact there.
    let cage = tetrahedron();
    let pts: Vec<DVec3> = [[0.4, 0.3, 0.25], [0.5, 0.2, 0.1], [0.35, 0.4, 0.4], [0.3, 0.25, 0.3]].iter().map(|p| DVec3::from_array(*p)).collect();
    let (h, _) = harmonic_with(&cage, &pts, &opts(32), &mut |_| {}).unwrap();
    let m = mvc::mvc(&cage, &pts, &mut |_| {}).unwrap();
    let err = h.iter().zip(&m).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(err < 1e-6, "max |harmonic − MVC| on a tetrahedron = {err:e}");
}

#[test]
fn close_to_mvc_on_a_convex_cage() {
    // On the octahedron both are smooth, positive and linear-precise; they differ by a little.
    let cage = octahedron();
    let mut rng = Rng::new(53);
    let pts: Vec<DVec3> = (0..100).map(|_| rng.unit() * rng.range(0.0, 0.5)).collect();
    let (h, _) = harmonic_with(&cage, &pts, &opts(40), &mut |_| {}).unwrap();
    let m = mvc::mvc(&cage, &pts, &mut |_| {}).unwrap();
    let err = h.iter().zip(&m).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    eprintln!("octahedron: max |harmonic − MVC| = {err:e}");
    assert!(err < 0.02, "max |harmonic − MVC| on an octahedron = {err:e}");
}

#[test]
fn bounded_grid_and_bad_input() {
    let mut rng = Rng::new(54);
    let cage = quad_cube(&mut rng, 0.1);
    let pts = inside_box(&mut rng, 10, 0.5);
    let o = HarmonicOptions { cells: 200, max_unknowns: 5_000, tol: 1e-10, refine: false, ..Default::default() };
    let (_, st) = harmonic_with(&cage, &pts, &o, &mut |_| {}).unwrap();
    assert!(st.unknowns <= 5_000, "{} unknowns over the budget", st.unknowns);
    let open = Cage::new(cage.positions.clone(), cage.polygons[1..].to_vec()).unwrap();
    assert!(harmonic_with(&open, &pts, &o, &mut |_| {}).unwrap_err().to_string().contains("open"));
}

#[test]
fn adaptive_grid_resolves_a_thin_bar_with_fewer_unknowns() {
    // The bar is 0.2 wide: a uniform grid of 24 cells (h = 0.146) has about one cell across it. The
    // adaptive grid adds a patch around it. Against a fine uniform grid (the reference, h = 0.036),
    // it is more accurate in the bar than a uniform grid with over four times its unknowns.
    let cage = box_with_bar(0.1);
    let mut rng = Rng::new(55);
    let mut pts: Vec<DVec3> = (0..40).map(|_| DVec3::new(rng.range(1.2, 2.3), rng.range(-0.08, 0.08), rng.range(-0.08, 0.08))).collect();
    let n_bar = pts.len();
    pts.extend(inside_box(&mut rng, 40, 0.8));
    let nc = cage.num_vertices();
    let run = |o: &HarmonicOptions| harmonic_with(&cage, &pts, o, &mut |_| {}).unwrap();
    let (reference, _) = run(&uniform(96));
    let err = |w: &[f64], range: std::ops::Range<usize>| {
        range.flat_map(|p| (0..nc).map(move |i| p * nc + i)).map(|k| (w[k] - reference[k]).abs()).fold(0.0, f64::max)
    };
    let (wu, su) = run(&uniform(64));
    let (wa, sa) = run(&HarmonicOptions { patch_unknowns: 10_000, ..opts(24) });
    let (eu, ea) = (err(&wu, 0..n_bar), err(&wa, 0..n_bar));
    let (nu, na) = (su.unknowns, sa.unknowns + sa.patch_unknowns);
    eprintln!(
        "thin bar: uniform 64 cells {nu} unknowns, max error in the bar {eu:.2e} (body {:.2e}); adaptive 24 cells + {} \
         patch(es) at h {:.3} → {:.3}, {na} unknowns, max error in the bar {ea:.2e} (body {:.2e})",
        err(&wu, n_bar..pts.len()),
        sa.patches,
        sa.h,
        sa.h_fine,
        err(&wa, n_bar..pts.len())
    );
    assert!(sa.patches >= 1 && sa.h_fine < 0.5 * sa.h, "no fine patch on the bar: {sa:?}");
    assert!(sa.patch_unknowns <= 10_000, "{} patch unknowns over the budget", sa.patch_unknowns);
    assert!(4 * na < nu && ea < 0.5 * eu, "adaptive: {na} unknowns, error {ea:e}; uniform: {nu}, {eu:e}");
    // Still a partition of unity, linear-precise and within [0, 1] (maximum principle).
    let (e1, e2) = unity_and_precision(&wa, nc, &cage.positions, &pts);
    let (lo, hi) = wa.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
    assert!(e1 < 1e-7 && e2 < 1e-6, "|Σh − 1| = {e1:e}, |Σ h v − x| = {e2:e}");
    assert!(lo >= -1e-9 && hi <= 1.0 + 1e-9, "maximum principle: h ∈ [{lo:e}, {hi}]");
    assert_eq!(sa.projected, 0);
}
