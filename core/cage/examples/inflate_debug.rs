//! One model through the pipeline, every stage's cage written as OBJ (base, pre, final) to the
//! directory given, with the inflation log.
//! `cargo run -p cagelab-cage --example inflate_debug MODEL DIR [PATIENCE]`.

use cagelab_cage::pipeline::{auto_cage, AutoOptions};
use cagelab_cage::validity::{check, ValidityOptions};
use cagelab_mesh::query::MeshQuery;

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let name = a.first().map(|s| s.as_str()).unwrap_or("arm");
    let dir = a.get(1).map(|s| s.as_str()).unwrap_or("/tmp");
    let data = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/meshes");
    let mesh = cagelab_mesh::io::read_path(format!("{data}/{name}.obj")).unwrap();
    // Optional third argument: the inflation's patience (iterations without progress).
    let mut opts = AutoOptions::default();
    if let Some(p) = a.get(2).and_then(|s| s.parse().ok()) {
        opts.inflate.patience = p;
    }
    let r = match auto_cage(&mesh, &opts, &mut |_, _| {}, &|| false) {
        Ok(r) => r,
        Err(e) => return println!("{name}: {e}"),
    };
    let q = MeshQuery::new(&mesh);
    for (tag, c) in [("base", &r.base.cage), ("pre", &r.pre_inflated), ("final", &r.cage)] {
        std::fs::write(format!("{dir}/{name}_{tag}.obj"), c.to_obj()).unwrap();
        println!("{tag}: {}", check(c, &q, &ValidityOptions::default()).summary());
    }
    for (i, (n, mv)) in r.inflate_log.iter().enumerate() {
        println!("  iteration {i}: {n} violations, largest move {:.4} of the diagonal", mv / mesh.bbox_diagonal());
    }
    println!("path {}, {} iterations, {} blocked; stages {:?}", r.path.describe(), r.inflate_iterations, r.blocked_moves, r.stage_ms);
}
