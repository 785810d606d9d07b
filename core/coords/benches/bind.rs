//! Bind and deformation timings (prints figures; single thread, native).
//! `cargo bench -p cagelab-coords --bench bind`. Best of a few runs (the machine may be shared).

use cagelab_coords::harmonic::{self, HarmonicOptions};
use cagelab_coords::{deform::DeformerF32, green, mvc, qmvc, Cage};
use glam::DVec3;
use std::time::Instant;

fn best<T>(runs: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut best = f64::INFINITY;
    let mut out = None;
    for _ in 0..runs {
        let t = Instant::now();
        let r = f();
        best = best.min(t.elapsed().as_secs_f64() * 1e3);
        out = Some(r);
    }
    (best, out.unwrap())
}

fn main() {
    let data = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/");
    let quick = std::env::args().any(|a| a == "--quick");
    // `cargo bench --bench bind -- green,qmvc` runs only those sections (mvc-reference, mvc,
    // green-reference, green, qmvc, outside, harmonic, harmonic-uniform, deform); no list: all.
    let filter: Option<Vec<String>> =
        std::env::args().skip(1).find(|a| !a.starts_with("--")).map(|f| f.split(',').map(String::from).collect());
    let run = |name: &str| filter.as_ref().is_none_or(|f| f.iter().any(|x| x == name));
    let mesh = match cagelab_mesh::io::read_path(format!("{data}meshes/beast.obj")) {
        Ok(m) => m,
        Err(e) => {
            panic!("beast not available ({e}); the test data is part of the repo (data/)");
        }
    };
    let cage = Cage::read_path(format!("{data}cages/beast_cage.obj")).unwrap();
    let pts = &mesh.positions;
    println!("beast: {} points, cage {} vertices / {} triangles", pts.len(), cage.num_vertices(), cage.num_triangles());
    let runs = if quick { 1 } else { 3 };
    let w_ref = run("mvc-reference").then(|| {
        let (t, w) = best(runs, || mvc::mvc_reference(&cage, pts, &mut |_| {}).unwrap());
        println!("bind MVC reference (scalar, paper pseudo-code): {t:8.1} ms");
        (t, w)
    });
    if run("mvc") {
        let (t_opt, w_opt) = best(runs, || mvc::mvc(&cage, pts, &mut |_| {}).unwrap());
        println!("bind MVC optimised (blocked, shared edges):     {t_opt:8.1} ms");
        if let Some((t_ref, w_ref)) = &w_ref {
            let diff = w_ref.iter().zip(&w_opt).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            println!("  speed-up {:.2}x, max |reference - optimised| = {diff:.2e}", t_ref / t_opt);
        }
    }
    let g_ref = run("green-reference").then(|| {
        let (t, w) = best(1, || green::green_reference(&cage, pts, &mut |_| {}).unwrap());
        println!("bind Green reference (scalar, paper Alg. 1):    {t:8.1} ms");
        (t, w)
    });
    if run("green") {
        let (t_green, g_opt) = best(runs, || green::green(&cage, pts, &mut |_| {}).unwrap());
        println!("bind Green optimised (f64x2, closed forms):     {t_green:8.1} ms");
        if let Some((t_ref, g_ref)) = &g_ref {
            let diff = g_ref.iter().zip(&g_opt).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            println!("  speed-up {:.2}x, max |reference - optimised| = {diff:.2e}", t_ref / t_green);
        }
    }
    if run("qmvc") {
        let poly = Cage::read_path(format!("{data}cages/beast_cage_poly.obj")).unwrap();
        let quads = poly.polygons.iter().filter(|p| p.len() == 4).count();
        let (t_q, _) = best(1, || qmvc::qmvc(&poly, pts, &mut |_| {}).unwrap());
        println!("bind QMVC (beast_cage_poly, {quads} quads + {} triangles): {t_q:8.1} ms", poly.polygons.len() - quads);
    }
    // Character points outside the cage (harmonic coordinates extrapolate there, or project).
    if run("outside") {
        let q = cagelab_mesh::query::MeshQuery::new(&cage.trimesh());
        let out: Vec<usize> = (0..pts.len()).filter(|&i| q.winding_number(pts[i]).abs() < 0.5).collect();
        let d: f64 = out.iter().map(|&i| q.distance(pts[i])).fold(0.0, f64::max);
        println!("outside the cage: {} points, max distance {d:.4}", out.len());
    }
    for (name, opts) in [
        ("harmonic", HarmonicOptions::default()),
        ("harmonic-uniform", HarmonicOptions { refine: false, ..Default::default() }),
    ] {
        if !run(name) {
            continue;
        }
        let t = Instant::now();
        let (_, st) = harmonic::harmonic_with(&cage, pts, &opts, &mut |_| {}).unwrap();
        println!(
            "bind {name} (grid {:?}, h {:.4}, {} unknowns + {} patches of {} at h ≥ {:.4}, {} CG iterations over {} \
             solves, {} projected points): {:8.1} ms, {:.1} MB",
            st.grid,
            st.h,
            st.unknowns,
            st.patches,
            st.patch_unknowns,
            st.h_fine,
            st.iterations,
            cage.num_vertices(),
            st.projected,
            t.elapsed().as_secs_f64() * 1e3,
            st.bytes as f64 / 1e6
        );
    }

    if !run("deform") {
        return;
    }
    // Per-frame deformation, 100k vertices × 200 controls, f32.
    let (rows, cols) = (100_000usize, 200usize);
    let mut s = 1u32;
    let wt: Vec<f32> = (0..rows * cols)
        .map(|_| {
            s ^= s << 13;
            s ^= s >> 17;
            s ^= s << 5;
            (s as f32 / u32::MAX as f32) / cols as f32
        })
        .collect();
    let d = DeformerF32::from_columns(rows, cols, wt).unwrap();
    let ctrl: Vec<f32> = (0..cols * 3).map(|i| (i as f32 * 0.37).sin()).collect();
    let mut out = vec![0f32; rows * 3];
    let (t_full, _) = best(10, || d.apply(&ctrl, &mut out).unwrap());
    println!("deform 100k × 200 f32, full product:            {t_full:8.2} ms/frame");
    let one = [(7u32, [0.01f32, 0.0, -0.02])];
    let (t_d1, _) = best(10, || d.apply_delta(&one, &mut out).unwrap());
    println!("deform 100k × 200 f32, delta, 1 handle moved:   {t_d1:8.2} ms/frame");
    let ten: Vec<(u32, [f32; 3])> = (0..10).map(|c| (c * 17, [0.01f32, 0.0, -0.02])).collect();
    let (t_d10, _) = best(10, || d.apply_delta(&ten, &mut out).unwrap());
    println!("deform 100k × 200 f32, delta, 10 handles moved: {t_d10:8.2} ms/frame");
    let _ = DVec3::ZERO;
}
