//! Benchmark table: per shared model, build time, grid, unknowns, CG iterations, memory, and
//! tracing time for 20 seeds × 30 nodes. `cargo run --release -p cagelab-field --example field_bench [models…]`
#[path = "../tests/common/mod.rs"]
mod common;

use cagelab_field::{cross_section, Field, FieldOptions};
use std::time::Instant;

/// Process CPU time (user + system) in seconds, from /proc (Linux); 0 elsewhere. The machine the
/// figures come from is shared, so CPU time is the fairer build-time figure.
fn cpu_s() -> f64 {
    let Ok(s) = std::fs::read_to_string("/proc/self/stat") else { return 0.0 };
    let Some(rest) = s.rsplit_once(')').map(|x| x.1) else { return 0.0 };
    let f: Vec<&str> = rest.split_whitespace().collect();
    let t = |i: usize| f.get(i).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
    (t(11) + t(12)) / 100.0
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let models: Vec<String> =
        if args.is_empty() { common::MODELS.iter().map(|s| s.to_string()).collect() } else { args };
    let mut opts = FieldOptions::default();
    if let Some(m) = std::env::var("FIELD_MAXU").ok().and_then(|v| v.parse().ok()) {
        opts.max_unknowns = m;
    }
    if let Some(m) = std::env::var("FIELD_SCHWARZ").ok().and_then(|v| v.parse().ok()) {
        opts.schwarz_iters = m;
    }
    if let Some(m) = std::env::var("FIELD_TOL").ok().and_then(|v| v.parse().ok()) {
        opts.tol = m;
    }
    opts.refine = std::env::var("FIELD_REFINE").map_or(opts.refine, |v| v != "0");
    println!(
        "{:<12} {:>6} {:>11} {:>14} {:>9} {:>8} {:>5} {:>8} {:>7} {:>8} {:>9} {:>7} {:>7}",
        "model", "faces", "wall/cpu_s", "dims", "h", "unknowns", "iters", "resid", "mem_MB", "trace_ms w/c", "reach%", "own%", "maxd/dg"
    );
    for name in models {
        // `name@k`: the model subdivided k times (4^k × the faces, same surface).
        let (base, k) = name.split_once('@').map_or((name.as_str(), 0), |(b, k)| (b, k.parse().unwrap_or(0)));
        let Some((mut mesh, skel)) = common::load_model(base) else { return };
        for _ in 0..k {
            mesh = cagelab_testkit::subdivide(&mesh);
        }
        let c0 = cpu_s();
        let t0 = Instant::now();
        let mut marks: Vec<(f64, f64)> = Vec::new();
        let field = Field::build(&mesh, &skel, &opts, &mut |f| marks.push((f, t0.elapsed().as_secs_f64()))).unwrap();
        if std::env::var("STAGES").is_ok() {
            let mut last = -1.0;
            for (f, t) in &marks {
                if *f >= last + 0.04 || *f >= 0.99 || *f < 0.3 {
                    println!("  stage {f:.2} at {t:.3}s");
                    last = *f;
                }
            }
        }
        let tb = t0.elapsed().as_secs_f64();
        let cb = cpu_s() - c0;
        // DUMP_F=dir: f at every solved node of every level (f64 LE, grid order), to compare two
        // builds' values (max |Δf|) when only the solver changed.
        if let Ok(dir) = std::env::var("DUMP_F") {
            let b: Vec<u8> = field.node_values().iter().flat_map(|(_, v)| v.to_le_bytes()).collect();
            std::fs::write(format!("{dir}/{name}.f64"), b).unwrap();
        }
        let st = field.stats().clone();
        for w in field.warnings() {
            println!("  warning: {w}");
        }
        let s = field.skeleton();
        let n = s.nodes.len();
        let nodes: Vec<usize> = (0..30).map(|k| k * n / 30).collect();
        // 10 repetitions so the 10 ms CPU clock resolves it; figures are per repetition.
        let t1 = Instant::now();
        let c1 = cpu_s();
        let mut cnt = 0;
        for _ in 0..10 {
            cnt = 0;
            for &i in &nodes {
                cnt += cross_section::sample(&field, s, i, 0.2, 20).unwrap().len();
            }
        }
        let tt = t1.elapsed().as_secs_f64() * 1e2;
        let ct = (cpu_s() - c1) * 1e2;
        let rep = common::limb_check(&field, 0.2, 20);
        let mut cells: Vec<f64> = common::cells_across(&field).iter().map(|r| r.2).collect();
        cells.sort_by(|a, b| a.total_cmp(b));
        println!(
            "{:<12} total unknowns {} (coarse {} + {} in {} patches, h_fine {:.4}); cells across local radius min {:.2} median {:.2}; CG {} coarse + {} patch it, Schwarz {} it",
            name,
            st.unknowns + st.patch_unknowns,
            st.unknowns,
            st.patch_unknowns,
            st.patches,
            st.h_fine,
            cells[0],
            cells[cells.len() / 2],
            st.cg_iterations,
            st.patch_iterations,
            st.schwarz_iterations
        );
        println!(
            "{:<12} {:>6} {:>11} {:>14} {:>9.4} {:>8} {:>5} {:>8.1e} {:>7.1} {:>12} {:>9.2} {:>7.2} {:>7.1e}   ({} traces timed; {} nodes, r_thin {:.4}, h_wanted {:.4}, mono viol {}; patches {} with {} unknowns, {} it, h_fine {:.4})",
            name,
            mesh.num_faces(),
            format!("{tb:.2}/{cb:.2}"),
            format!("{}x{}x{}", st.dims[0], st.dims[1], st.dims[2]),
            st.h,
            st.unknowns,
            st.cg_iterations,
            st.residual,
            st.memory_bytes.max(st.solver_bytes) as f64 / 1e6,
            format!("{tt:.1}/{ct:.1}"),
            100.0 * rep.reached as f64 / rep.traces as f64,
            100.0 * rep.own_limb as f64 / rep.reached.max(1) as f64,
            rep.max_surface_dist / field.bbox_diagonal(),
            cnt,
            rep.nodes,
            st.r_thin,
            st.h_wanted,
            rep.monotone_violations,
            st.patches,
            st.patch_unknowns,
            st.patch_iterations,
            st.h_fine
        );
    }
}
