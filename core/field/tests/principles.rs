//! Definitional properties: the discrete maximum principle (0 ≤ f ≤ 1 at every solved node and
//! at random points of fully interior cells), f = 0 near the skeleton / → 1 at the skin, and
//! strict increase of f along traced lines.
mod common;

use cagelab_field::{Field, FieldOptions, TraceStatus};
use cagelab_mesh::DVec3;

/// Small deterministic generator (xorshift) so the test needs no crate.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn check_max_principle(field: &Field, label: &str) {
    let nv = field.node_values();
    let (lo, hi) = nv.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), (_, v)| (a.min(*v), b.max(*v)));
    println!("{label}: {} nodes, f in [{lo:.3e}, {hi:.9}]", nv.len());
    // Exact for the discrete solution (an M-matrix); CG stops at ‖r‖ ≤ 1e-8‖b‖, so allow 1e-5.
    assert!(lo >= -1e-5 && hi <= 1.0 + 1e-5, "{label}: node values outside [0,1]: {lo} {hi}");
    // Random points whose 8 cell corners are all solved nodes.
    let g = field.grid().clone();
    let mut rng = Rng(0x9e3779b97f4a7c15);
    let (mut tested, mut bad) = (0, 0);
    for _ in 0..20000 {
        let p = g.lo + DVec3::new(rng.next(), rng.next(), rng.next()) * (DVec3::new(g.n[0] as f64, g.n[1] as f64, g.n[2] as f64) - 1.0) * g.h;
        let Some((c, _)) = g.cell(p) else { continue };
        let all = (0..8).all(|k| field.node_value([c[0] + (k & 1), c[1] + ((k >> 1) & 1), c[2] + ((k >> 2) & 1)]).is_some());
        if !all {
            continue;
        }
        tested += 1;
        let v = field.value(p);
        if !(-1e-5..=1.0 + 1e-5).contains(&v) {
            bad += 1;
        }
    }
    println!("{label}: {tested} random interior points, {bad} outside [0,1]");
    assert!(tested > 100);
    assert_eq!(bad, 0);
}

#[test]
fn maximum_principle_sphere_and_cheburashka() {
    let mesh = common::icosphere(DVec3::ZERO, 1.0, 4);
    let skel = cagelab_skeleton::Skeleton::new(
        vec![DVec3::new(-0.4, 0.0, 0.0), DVec3::new(0.4, 0.1, 0.0), DVec3::new(0.0, 0.5, 0.2)],
        vec![[0, 1], [1, 2]],
    );
    let f = Field::build(&mesh, &skel, &FieldOptions { spacing: Some(0.05), ..Default::default() }, &mut |_| {}).unwrap();
    check_max_principle(&f, "sphere");
    if let Some((mesh, skel)) = common::load_model("cheburashka") {
        let f = Field::build(&mesh, &skel, &FieldOptions { max_unknowns: 100_000, ..Default::default() }, &mut |_| {})
            .unwrap();
        check_max_principle(&f, "cheburashka");
    }
}

#[test]
fn f_increases_strictly_along_lines_and_ends_at_one() {
    let Some((mesh, skel)) = common::load_model("arm") else { return };
    let field = Field::build(&mesh, &skel, &FieldOptions { max_unknowns: 100_000, ..Default::default() }, &mut |_| {})
        .unwrap();
    let g = field.grid().clone();
    let mut rng = Rng(12345);
    let mut n = 0;
    while n < 300 {
        let p = g.lo + DVec3::new(rng.next(), rng.next(), rng.next()) * (DVec3::new(g.n[0] as f64, g.n[1] as f64, g.n[2] as f64) - 1.0) * g.h;
        if field.mesh_query().winding_number(p) < 0.9 || field.value(p).is_nan() {
            continue;
        }
        n += 1;
        let t = field.trace(p);
        assert_eq!(t.status, TraceStatus::Reached, "from {p:?}");
        // an inside seed: leaving out the inside test changes nothing
        assert_eq!(field.trace_inside(p), t, "trace_inside from {p:?}");
        let vals: Vec<f64> = t.path[..t.path.len() - 1].iter().map(|&q| field.value(q)).collect();
        assert!(vals.windows(2).all(|w| w[1] > w[0]), "f not increasing from {p:?}: {vals:?}");
        assert!(field.mesh_query().distance(t.hit) <= 1e-6 * field.bbox_diagonal());
    }
}

#[test]
fn deterministic_and_progress_is_bounded_and_monotone() {
    let mesh = common::icosphere(DVec3::ZERO, 1.0, 3);
    let skel = cagelab_skeleton::Skeleton::new(vec![DVec3::new(-0.3, 0.0, 0.0), DVec3::new(0.3, 0.0, 0.0)], vec![[0, 1]]);
    let o = FieldOptions { spacing: Some(0.04), ..Default::default() };
    let mut calls = Vec::new();
    let a = Field::build(&mesh, &skel, &o, &mut |f| calls.push(f)).unwrap();
    let b = Field::build(&mesh, &skel, &o, &mut |_| {}).unwrap();
    assert_eq!(a.node_values(), b.node_values(), "two builds differ");
    println!("progress: {} calls", calls.len());
    assert!(calls.len() <= 110);
    assert!(calls.windows(2).all(|w| w[1] >= w[0]));
    assert_eq!(*calls.last().unwrap(), 1.0);
    let p = DVec3::new(0.1, 0.4, 0.2);
    assert_eq!(a.trace(p), b.trace(p));
}
